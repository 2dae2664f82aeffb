"""Reduced-order stroke model (flexure.dynamics.reduced_stroke, flexure.models.pad_spring).

References: (1) paper eq. (1) (Bhushan & Tomlin), the ideal hinge, as solved by
``steady_state`` (itself checked against an independent transcription of eq. 1 in
tests/dynamics/test_paper_stroke.py); (2) the closed-form steady-state frequency response
of the linearised eq. (1), and of the linear two-degree-of-freedom system (θ, u_z) written
out by hand below (Lagrange's equations of a point mass on an arm of a translating, spring-
mounted pad; e.g. Meirovitch, *Fundamentals of Vibrations*, §4, harmonic response
X = (K − ω²M + iωC)⁻¹ F); (3) the quasi-static beam network of
``flexure.models.operating_response`` under the pad loads of the same stroke; (4) the work
theorem: on a periodic orbit of a system with a conservative spring the drive's work
equals the dissipated work; (5) the implicit-function theorem on the free rotation path,
S_wθ = −K dw₀/dθ.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexure import DesignError
from flexure.design import preset
from flexure.dynamics import (
    StrokeParameters,
    pad_loads,
    reduced_frequency_response,
    reduced_pad_response,
    reduced_stroke,
    steady_state,
    torque_curve,
)
from flexure.models import PadSpring, analyze, operating_response, pad_spring
from flexure.models._operating import OperatingCheckOptions
from flexure.models._options import BeamModelOptions

MOUNTINGS = ("drive-normal", "drive-in-plane")


_SETUPS: dict[str, tuple] = {}


def _setup(name: str) -> tuple:
    """A preset: design, stroke parameters with its T(θ) and inertia, pad spring (±75°)."""
    if name not in _SETUPS:
        d = preset(name)
        a = analyze(d)
        params = StrokeParameters(stiffness=torque_curve(a),
                                  extra_inertia=a.rotary_inertia or 0.0)
        _SETUPS[name] = (d, params, pad_spring(d, math.radians(75.0)))
    return _SETUPS[name]


@pytest.fixture(scope="module")
def paper():
    """The paper's pivot: design, stroke parameters with its T(θ), its pad spring (±75°)."""
    return _setup("bhushan-tomlin")


DESIGNS = ("bhushan-tomlin", "bending-leaf")


def test_pad_spring_obeys_the_tangent(paper):
    """The tabulated drift and the tangent agree: S_wθ = −K dw₀/dθ (implicit-function
    theorem on the free path) to 1e-5 of |S_wθ| (measured 3e-8 with 13 Chebyshev angles)."""
    _, _, spring = paper
    assert spring.consistency() < 1e-5


@pytest.mark.parametrize("design", DESIGNS)
@pytest.mark.parametrize("mounting", MOUNTINGS)
def test_rigid_hinge_is_eq1(design, mounting):
    """Axis held (no drift), parasitic stiffness x 1e6: eq. (1)'s amplitude to 1e-6
    (measured 3e-9 / 3e-8 on the paper's pivot), the axis fixed to 1 nm, the drive's work
    to 1e-6; the paper's pivot (±57°) and the bending leaf (±12°)."""
    _, params, spring = _setup(design)
    ref = steady_state(params)
    r = reduced_stroke(None, params, mounting, spring=spring.rigid(1e6))
    assert r.stroke_amplitude == pytest.approx(ref.amplitude, rel=1e-6, abs=0.0)
    assert r.peak_wander < 1e-9
    assert r.input_work == pytest.approx(ref.input_work, rel=1e-6, abs=0.0)


def _stiff_spring(k_z: float = 1e9) -> PadSpring:
    """Uniform pad tangent: stiff in every parasitic direction but u_z (N/m, N m/rad)."""
    return PadSpring.uniform(np.diag([1e9, 1e9, k_z, 0.0, 1e3, 1e3]))


@pytest.mark.parametrize("ratio", [0.6, 1.0, 1.4])
def test_linear_single_dof_frequency_response(ratio):
    """Small drive (z_max = 10 nm), linear T = k θ, rigid pad: the amplitude is the closed
    form |Z (m L ω² − i b L_w ω) / (k − I ω² + i b L_w² ω)| to 1e-6 (θ ~ 1e-5 rad: the
    cos θ and centripetal terms are O(θ²); measured 7e-10)."""
    k, m, arm, lw, b, z0, i_x = 20e-6, 2e-6, 2.5e-3, 4.4e-3, 4e-3, 1e-8, 3e-13
    inertia = m * arm**2 + i_x
    f = ratio * math.sqrt(k / inertia) / (2 * math.pi)
    params = StrokeParameters(z_max=z0, mass=m, arm=arm, stiffness=k, wing_arm=lw, damping=b,
                              frequency=f, extra_inertia=i_x)
    w = 2 * math.pi * f
    closed = abs(z0 * complex(m * arm * w**2, -b * lw * w)
                 / complex(k - inertia * w**2, b * lw**2 * w))
    r = reduced_stroke(None, params, "drive-normal", spring=_stiff_spring())
    assert r.stroke_amplitude == pytest.approx(closed, rel=1e-6, abs=0.0)
    assert r.frequency == pytest.approx(f, rel=1e-14)


@pytest.mark.parametrize("ratio", [0.7, 1.0, 1.3])
def test_linear_two_dof_frequency_response(ratio):
    """Drive normal to the sheet, pad soft along the drive (u_z, k_z with the parasitic
    resonance ~2.4x the stroke's): linearised at θ = 0 the mass sits at z = u_z + L θ, so
    M = m [[L², L], [L, 1]] + diag(I_x, 0), C = b [[L_w², L_w], [L_w, 1]], K = diag(k, k_z),
    F = Z (m ω² L − i b ω L_w, m ω² − i b ω); θ and u_z first-harmonic amplitudes to 1e-5
    (measured 1e-12 and 1e-9)."""
    k, m, arm, lw, b, z0, i_x = 20e-6, 2e-6, 2.5e-3, 4.4e-3, 4e-3, 1e-8, 3e-13
    k_z = 20.0  # N/m
    inertia = m * arm**2 + i_x
    f = ratio * math.sqrt(k / inertia) / (2 * math.pi)
    w = 2 * math.pi * f
    mm = m * np.array([[arm**2, arm], [arm, 1.0]]) + np.diag([i_x, 0.0])
    cc = b * np.array([[lw**2, lw], [lw, 1.0]])
    kk = np.diag([k, k_z])
    force = z0 * (m * w**2 * np.array([arm, 1.0]) - 1j * w * b * np.array([lw, 1.0]))
    x = np.linalg.solve(kk - w**2 * mm + 1j * w * cc, force)
    params = StrokeParameters(z_max=z0, mass=m, arm=arm, stiffness=k, wing_arm=lw, damping=b,
                              frequency=f, extra_inertia=i_x)
    r = reduced_stroke(None, params, "drive-normal", spring=_stiff_spring(k_z))
    assert r.stroke_amplitude == pytest.approx(abs(x[0]), rel=1e-5, abs=0.0)
    first = 2.0 * abs(np.fft.rfft(r.orbit[:, 2])[1]) / r.orbit.shape[0]  # first harmonic
    assert first == pytest.approx(abs(x[1]), rel=1e-5, abs=0.0)
    # without the coupling (eq. 1) the amplitude would be off by more than the tolerance
    assert abs(r.ideal_pivot_amplitude_error) > 1e-3


@pytest.mark.parametrize("design", DESIGNS)
@pytest.mark.parametrize("mounting", MOUNTINGS)
def test_energy_balance(design, mounting):
    """Full coupling: input work = dissipated work to 1e-7 (measured 9e-13 on the paper's
    pivot, 1.5e-8 on the bending leaf, whose orbit is resolved to 1e-6 only)."""
    _, params, spring = _setup(design)
    r = reduced_stroke(None, params, mounting, spring=spring)
    assert r.dissipated_work > 0
    assert r.input_work == pytest.approx(r.dissipated_work, rel=1e-7, abs=0.0)


@pytest.mark.parametrize("mounting", MOUNTINGS)
def test_quasi_static_limit_is_operating_response(paper, mounting):
    """Parasitic inertia dropped: the orbit is the beam network's quasi-static wander under
    the pad loads of the same stroke (operating_response, 16 phases), to 5 % of the peak
    wander (the spring is quadratic in the wander about the free path, the network
    stiffens under load: ~2.5 % at 90 um; measured 1.6 % drive-normal, 3.7 % in-plane)."""
    d, params, spring = paper
    r = reduced_stroke(None, params, mounting, spring=spring, quasi_static=True)
    idx = np.arange(0, r.time.size, r.time.size // 16)
    loads = pad_loads(r.parameters, r.time[idx], r.angle[idx], r.rate[idx],
                      r.acceleration[idx], mounting=mounting)
    ref = operating_response(d, loads.angle, loads.force, loads.moment,
                             options=OperatingCheckOptions(phases=None, unloaded=False),
                             model_options=BeamModelOptions(elements_per_beam=4))
    err = np.max(np.linalg.norm(r.orbit[idx] - ref.pad_displacement, axis=1))
    assert ref.peak_wander > 50e-6
    assert err <= 0.05 * ref.peak_wander


def test_orbit_beyond_the_table_is_refused():
    """A spring tabulated to ±20° does not answer for a ±57° stroke."""
    params = StrokeParameters()
    spring = PadSpring.uniform(np.diag([1e9, 1e9, 1e9, 0.0, 1e3, 1e3]), math.radians(20.0))
    with pytest.raises(DesignError, match="table"):
        reduced_stroke(None, params, spring=spring)


def test_bad_inputs():
    params = StrokeParameters()
    with pytest.raises(DesignError) as exc:
        reduced_stroke(None, params, "sideways", spring=_stiff_spring())
    assert exc.value.field == "mounting"
    with pytest.raises(DesignError) as exc:
        reduced_stroke(None, params)
    assert exc.value.field == "design"
    with pytest.raises(DesignError) as exc:
        pad_spring(preset("bhushan-tomlin"), max_angle=2.0)
    assert exc.value.field == "max_angle"


def _spectral_derivatives(x: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray]:
    """First and second time derivatives of periodic samples x (m, ...) over one period."""
    m = x.shape[0]
    k = np.fft.rfftfreq(m, d=1.0 / m) * (2 * math.pi / period)
    spec = np.fft.rfft(x, axis=0)
    shape = (-1,) + (1,) * (x.ndim - 1)
    kk = k.reshape(shape)
    d1 = 1j * kk * spec
    d1[-1] = 0.0  # Nyquist
    return np.fft.irfft(d1, m, axis=0), np.fft.irfft(-(kk**2) * spec, m, axis=0)


@pytest.mark.parametrize("mounting", MOUNTINGS)
def test_large_stroke_obeys_newton_euler(mounting):
    """±60°-class stroke on a soft, coupled, uniform pad spring (no drift): the orbit obeys
    the Newton-Euler equations of the pad + point mass written independently here,
    m a = −K_uu u + F_wing and (L ê_r × m a)_x + I_x θ̈ = −k θ + (L_w ê_r × F_wing)_x,
    with a = ü + L (θ̈ ê_θ − θ̇² ê_r) + z̈ ê_d and F_wing = −b (v_w · ê_θ) ê_θ, to 3e-6 of
    m L ω² (force) and k (torque per rad), the orbit's resolution (harmonics above n/4
    below 1e-6; measured 4e-7 / 1e-8; the pad's own acceleration m ü is 7 / 16 % of
    m L ω²); the tilts are held stiff."""
    k_uu = np.array([[1500.0, 0.0, 0.0], [0.0, 1000.0, 250.0], [0.0, 250.0, 300.0]])  # N/m
    stiff = np.zeros((6, 6))
    stiff[:3, :3] = k_uu
    stiff[4, 4] = stiff[5, 5] = 1e3
    i_x = 3e-13
    params = StrokeParameters(extra_inertia=i_x).resolved()
    r = reduced_stroke(None, params, mounting, spring=PadSpring.uniform(stiff))
    assert r.stroke_amplitude > math.radians(45.0)
    assert np.max(np.abs(r.tilt)) < 1e-9
    period = 1.0 / r.frequency
    th, u = r.angle, r.orbit
    th_d, th_dd = _spectral_derivatives(th, period)
    u_d, u_dd = _spectral_derivatives(u, period)
    if mounting == "drive-normal":
        e0, d = np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])
    else:
        e0, d = np.array([0.0, 0.0, -1.0]), np.array([0.0, 1.0, 0.0])
    c, s = np.cos(th)[:, None], np.sin(th)[:, None]
    e_r, e_t = c * e0 + s * d, -s * e0 + c * d
    w = 2 * math.pi * r.frequency
    z_d = params.z_max * w * np.cos(w * r.time)
    z_dd = -params.z_max * w**2 * np.sin(w * r.time)
    m, arm, lw, b, k = params.mass, params.arm, params.wing_arm, params.damping, params.stiffness
    a = u_dd + arm * (th_dd[:, None] * e_t - th_d[:, None] ** 2 * e_r) + z_dd[:, None] * d
    v_w = u_d + lw * th_d[:, None] * e_t + z_d[:, None] * d
    f_w = -b * np.sum(v_w * e_t, axis=1)[:, None] * e_t
    force = m * a + u @ k_uu.T - f_w
    torque = (np.cross(arm * e_r, m * a)[:, 0] + i_x * th_dd + k * th
              - np.cross(lw * e_r, f_w)[:, 0])
    assert np.max(np.abs(force)) < 3e-6 * m * arm * w**2
    assert np.max(np.abs(torque)) < 3e-6 * k


@pytest.mark.parametrize("mounting", MOUNTINGS)
def test_dynamic_pad_loads_give_the_orbit(paper, mounting):
    """The pad is massless, so at each instant the pivot carries the mass's and the wing's
    dynamic load (force, moment) quasi-statically: the beam network under the ROM's loads
    at the ROM's angles (operating_response, 16 phases) wanders as the ROM does, to 5 % of
    the peak wander (the quadratic spring, as in the quasi-static test; measured 1.5 / 4.0 %),
    and its axis moment is the ROM's axis torque to 1 % of the peak (measured 0.4 %)."""
    d, params, spring = paper
    r = reduced_stroke(None, params, mounting, spring=spring)
    idx = np.arange(0, r.time.size, r.time.size // 16)
    ref = reduced_pad_response(d, r, phases=16)
    np.testing.assert_array_equal(ref.index, idx)
    err = np.max(np.linalg.norm(r.orbit[idx] - ref.pad_displacement, axis=1))
    assert err <= 0.05 * ref.peak_wander
    peak = np.max(np.abs(r.moment[:, 0]))
    assert np.max(np.abs(ref.axis_torque - r.moment[idx, 0])) <= 0.01 * peak


def test_frequency_response_peak_is_the_closed_form_peak():
    """The linear two-DOF system of test_linear_two_dof_frequency_response, lightly damped
    (b = 0.4 mN s/m): the swept peak of the stroke lies at the closed form's peak
    frequency (Brent on |X_θ(ω)|) to 1e-5, its amplitude to 1e-6, and eq. (1)'s peak at the
    single-DOF closed form's (measured 2e-9, 3e-14, 5e-8); the pad's compliance moves the
    peak by far more than that (−7 %)."""
    from scipy.optimize import minimize_scalar

    k, m, arm, lw, b, z0, i_x, k_z = 20e-6, 2e-6, 2.5e-3, 4.4e-3, 4e-4, 1e-8, 3e-13, 20.0
    inertia = m * arm**2 + i_x
    f_n = math.sqrt(k / inertia) / (2 * math.pi)

    def closed(f: float, two_dof: bool) -> float:
        w = 2 * math.pi * f
        if not two_dof:
            return abs(z0 * complex(m * arm * w**2, -b * lw * w)
                       / complex(k - inertia * w**2, b * lw**2 * w))
        mm = m * np.array([[arm**2, arm], [arm, 1.0]]) + np.diag([i_x, 0.0])
        cc = b * np.array([[lw**2, lw], [lw, 1.0]])
        force = z0 * (m * w**2 * np.array([arm, 1.0]) - 1j * w * b * np.array([lw, 1.0]))
        return float(abs(np.linalg.solve(np.diag([k, k_z]) - w**2 * mm + 1j * w * cc,
                                         force)[0]))

    peaks = [minimize_scalar(lambda f, t=t: -closed(f, t), bounds=(0.7 * f_n, 1.3 * f_n),
                             method="bounded", options={"xatol": 1e-8}) for t in (True, False)]
    params = StrokeParameters(z_max=z0, mass=m, arm=arm, stiffness=k, wing_arm=lw, damping=b,
                              frequency=f_n, extra_inertia=i_x)
    fr = reduced_frequency_response(_stiff_spring(k_z), params,
                                    np.linspace(0.8, 1.2, 9) * f_n, xtol=1e-5)
    assert fr.peak_frequency == pytest.approx(peaks[0].x, rel=1e-5, abs=0.0)
    assert fr.peak_amplitude == pytest.approx(-peaks[0].fun, rel=1e-6, abs=0.0)
    assert fr.ideal_peak_frequency == pytest.approx(peaks[1].x, rel=1e-5, abs=0.0)
    assert abs(peaks[0].x / peaks[1].x - 1.0) > 1e-3
