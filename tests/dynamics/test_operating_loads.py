"""Operating loads on the output pad (flexure.dynamics.operating_loads / pad_loads).

References: the closed-form accelerations of a point mass on a rotating arm carried by a
translating base (rigid-body kinematics, e.g. Meriam & Kraige, Dynamics, relative motion
a = a_O + α × r − ω² r), the component formulas written out here by hand for a prescribed
θ(t) = θ0 sin ωt, and paper eq. (1) (Bhushan & Tomlin): the moment of the pad loads about
the axis must equal the spring torque k_t θ at every phase.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexure import DesignError
from flexure.dynamics import StrokeParameters, operating_loads, pad_loads

M, L, LW, Z0, F = 2e-6, 2.5e-3, 4.4e-3, 0.8e-3, 200.0
W = 2 * math.pi * F
TH0 = math.radians(60.0)
B = 4.0e-3  # N s/m, a round value (paper eq. 2 gives 3.7e-3 here)


def _prescribed(mounting: str, n: int = 64):
    params = StrokeParameters(z_max=Z0, mass=M, arm=L, wing_arm=LW, damping=B, frequency=F)
    t = np.arange(n) / (n * F)
    th, v, a = TH0 * np.sin(W * t), TH0 * W * np.cos(W * t), -TH0 * W**2 * np.sin(W * t)
    return pad_loads(params, t, th, v, a, mounting=mounting), t, th, v, a


@pytest.mark.parametrize("mounting", ["drive-normal", "drive-in-plane"])
def test_prescribed_sinusoid_closed_form(mounting):
    loads, t, th, v, a = _prescribed(mounting)
    c, s = np.cos(th), np.sin(th)
    zd, zdd = Z0 * W * np.cos(W * t), -Z0 * W**2 * np.sin(W * t)
    vw = LW * v + zd * c  # speed of the wing's centre of pressure normal to the wing
    cent, tang = M * L * v**2, M * L * a
    if mounting == "drive-normal":  # arm (0, cos, sin), drive +z
        fy = cent * c + tang * s + B * vw * s
        fz = cent * s - tang * c - M * zdd - B * vw * c
    else:  # arm (0, sin, -cos), drive +y
        fy = cent * s - tang * c - M * zdd - B * vw * c
        fz = -cent * c - tang * s - B * vw * s
    scale = M * L * (TH0 * W) ** 2
    np.testing.assert_allclose(loads.force[:, 0], 0.0, atol=1e-15 * scale)
    np.testing.assert_allclose(loads.force[:, 1], fy, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(loads.force[:, 2], fz, rtol=0, atol=1e-12 * scale)
    # Paper eq. (1), its right-hand side without the spring: the moment about the axis.
    mx = -M * L**2 * a - M * L * c * zdd - B * LW**2 * v - B * LW * zd * c
    np.testing.assert_allclose(loads.moment[:, 0], mx, rtol=0, atol=1e-12 * scale * L)
    np.testing.assert_allclose(loads.moment[:, 1:], 0.0, atol=1e-15 * scale * L)


def test_centripetal_pull_at_mid_stroke():
    """θ = 0 at t = 0: the radial load is m_r L (θ0 ω)² = 8.66 mN (the issue's "about 9 mN")."""
    loads, *_ = _prescribed("drive-normal")
    radial = loads.mass_force[0] @ np.array([0.0, 1.0, 0.0])  # arm along +y at θ = 0
    assert radial == pytest.approx(M * L * (TH0 * W) ** 2, rel=1e-13)
    assert radial == pytest.approx(8.66e-3, rel=2e-3)


def _spectral_second_derivative(x, period):
    n = x.shape[0]
    k = np.fft.fftfreq(n, d=1.0 / n)
    k[np.abs(k) > n // 4] = 0.0  # drop the noise-dominated top half of the spectrum
    return np.real(np.fft.ifft(-(2 * np.pi * k / period)[:, None] ** 2 * np.fft.fft(x, axis=0),
                               axis=0))


@pytest.mark.parametrize("mounting", ["drive-normal", "drive-in-plane"])
def test_steady_state_equilibrium_and_momentum(paper_stroke, mounting):
    """Along the paper's steady state (linear k_t = 20 µN m): pad moment about the axis = k_t θ
    (eq. 1) to 1e-10, and the mass's d'Alembert force = −m_r × (its position differentiated
    twice in time, spectrally) to 1e-7 (measured 3e-9: the integration tolerance 1e-11 amplified
    by the differentiation)."""
    loads = operating_loads(paper_stroke, mounting)
    p = paper_stroke.parameters
    torque = p.stiffness * loads.angle
    np.testing.assert_allclose(loads.moment[:, 0], torque, rtol=0,
                               atol=1e-10 * np.max(np.abs(torque)))
    e_r = (np.cos(loads.angle)[:, None] * loads.arm_direction
           + np.sin(loads.angle)[:, None] * loads.drive_direction)
    pos = loads.drive[:, None] * loads.drive_direction + p.arm * e_r
    acc = _spectral_second_derivative(pos, 1.0 / loads.frequency)
    scale = np.max(np.abs(loads.mass_force))
    np.testing.assert_allclose(loads.mass_force, -p.mass * acc, rtol=0, atol=1e-7 * scale)
    # The wing's force is normal to the arm (along e_theta): no radial part.
    np.testing.assert_allclose(np.einsum("ij,ij->i", loads.wing_force, e_r), 0.0,
                               atol=1e-15 * scale)


def test_peaks_and_worst_phase(paper_stroke):
    loads = operating_loads(paper_stroke)
    np.testing.assert_array_equal(loads.peak_force, np.max(np.abs(loads.force), axis=0))
    i = loads.worst_phase()
    assert np.linalg.norm(loads.force[i]) == loads.peak_force_magnitude
    force, moment, angle = loads.worst_load()
    np.testing.assert_array_equal(force, loads.force[i])
    assert angle == loads.angle[i] and moment.shape == (3,)
    # The paper's magnitudes (§II-A): inertial force m_r ω² L ≈ 8 mN dominates the wing's.
    assert 5e-3 < loads.peak_force_magnitude < 15e-3


def test_gravity_and_axial_offset():
    p = StrokeParameters(z_max=Z0, mass=M, arm=L, wing_arm=LW, damping=0.0, frequency=F)
    t = np.array([0.0, 1e-3])
    th = np.array([0.3, -0.2])
    zero = np.zeros(2)
    g = np.array([0.0, 0.0, -9.81])
    static = pad_loads(p, t, th, zero, zero, gravity=g, axial_offset=0.0)
    moved = pad_loads(p, t, th, zero, zero, gravity=g, axial_offset=1e-3)
    zdd = -Z0 * W**2 * np.sin(W * t)
    # Weight plus drive reaction (drive-normal: drive along +z); arm at rest, no damping.
    np.testing.assert_allclose(static.force, np.outer(-M * zdd, [0, 0, 1]) + M * g, rtol=1e-14)
    # Moving the loads by x0 along the axis adds x0 e_x × F.
    extra = np.cross([1e-3, 0.0, 0.0], static.force)
    np.testing.assert_allclose(moved.moment - static.moment, extra, rtol=1e-12, atol=1e-22)


def test_validation():
    p = StrokeParameters(frequency=F)
    t = np.zeros(3)
    with pytest.raises(DesignError) as exc:
        pad_loads(p, t, t, t, t, mounting="sideways")
    assert exc.value.field == "mounting"
    with pytest.raises(DesignError) as exc:
        pad_loads(p, t, t, t, t, gravity=[0.0, 9.81])
    assert exc.value.field == "gravity"
    with pytest.raises(DesignError):
        pad_loads(p, t, t[:2], t, t)
