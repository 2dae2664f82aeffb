"""The pad spring's interpolant, the reduced model's collocation Jacobian, and its
sweeps' warm starts.

References: (1) the tables the interpolant is built on (a polynomial through the
Chebyshev–Lobatto nodes reproduces its nodes) and NumPy's own Chebyshev series
(``numpy.polynomial.chebyshev.chebval``/``chebder``, Clenshaw's recurrence, an
independent summation of the same series); (2) central differences of the whole
collocation residual, unknown by unknown, against the Jacobian that
``flexure.dynamics._reduced._jacobian`` assembles from pointwise partials with the
θ-only terms evaluated once per distinct angle; (3) each frequency of a sweep solved
alone from eq. (1)'s orbit.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.polynomial.chebyshev as cheb
import pytest

from flexure.dynamics import StrokeParameters
from flexure.dynamics._reduced import _derivatives, _jacobian, _System
from flexure.models import PadSpring

MAX_ANGLE = math.radians(70.0)


def _spring(n: int = 11) -> PadSpring:
    """Smooth synthetic tables: drift and a symmetric positive stiffness varying with θ."""
    angles = MAX_ANGLE * np.cos(np.pi * np.arange(n) / (n - 1))
    x = angles / MAX_ANGLE
    drift = np.stack([1e-6 * x**2, 2e-6 * np.sin(x), -3e-7 * x**3, 1e-3 * x, 5e-4 * x**2],
                     axis=1)
    base = np.diag([5e4, 8e4, 2e3, 1e-5, 3e-3, 2e-3])
    k = np.repeat(base[None], n, axis=0)
    k[:, 2, 2] *= 1.0 + 0.5 * x**2
    k[:, 0, 4] = k[:, 4, 0] = 0.3 * np.sqrt(base[0, 0] * base[4, 4]) * x
    torque = 2e-5 * angles
    return PadSpring(angles=angles, torque=torque, drift=drift, stiffness=k,
                     max_angle=MAX_ANGLE, source="synthetic")


def test_spring_interpolant_reproduces_its_tables_and_numpy_series() -> None:
    s = _spring()
    w0, _, k, _ = s.evaluate(s.angles)
    assert np.allclose(w0, s.drift, rtol=1e-12, atol=1e-12 * np.abs(s.drift).max())
    kp = s.parasitic_stiffness
    assert np.allclose(k, kp, rtol=1e-12, atol=1e-12 * np.abs(kp).max())
    # NumPy's Clenshaw summation of the same series, at angles off the nodes (any shape)
    th = np.linspace(-MAX_ANGLE, MAX_ANGLE, 24).reshape(4, 6)
    x = th.ravel() / MAX_ANGLE
    c_w = cheb.chebfit(s.angles / MAX_ANGLE, s.drift, s.angles.size - 1)
    c_k = cheb.chebfit(s.angles / MAX_ANGLE, kp.reshape(-1, 25), s.angles.size - 1)
    ref = (cheb.chebval(x, c_w).T, cheb.chebval(x, cheb.chebder(c_w)).T / MAX_ANGLE,
           cheb.chebval(x, c_k).T, cheb.chebval(x, cheb.chebder(c_k)).T / MAX_ANGLE)
    got = s.evaluate(th)
    assert [g.shape for g in got] == [(4, 6, 5), (4, 6, 5), (4, 6, 5, 5), (4, 6, 5, 5)]
    for g, r in zip(got, ref, strict=True):
        g = g.reshape(r.shape)
        assert np.abs(g - r).max() <= 1e-13 * np.abs(r).max()


@pytest.mark.parametrize("mounting", ["drive-normal", "drive-in-plane"])
def test_collocation_jacobian_matches_central_differences(mounting: str) -> None:
    """At an arbitrary orbit (16 phases, 96 unknowns), each column of the assembled
    Jacobian against the central difference of the whole residual (step 1e-6): 1e-6 of the
    Jacobian's largest entry (central differences' truncation and round-off: ~1e-9)."""
    params = StrokeParameters(stiffness=2e-5, extra_inertia=3e-13)
    sys = _System(params, _spring(), mounting, quasi_static=False)
    n = 16
    tau = np.arange(n) * (2 * np.pi / n)
    rng = np.random.default_rng(7)
    y = np.zeros((n, 6))
    y[:, 0] = 0.9 * np.sin(tau + 0.3)
    y[:, 1:4] = 0.02 * np.sin(tau[:, None] * np.array([1, 2, 3]))
    y[:, 4:] = 1e-3 * rng.standard_normal((n, 2))

    def res(v: np.ndarray) -> np.ndarray:
        yy = v.reshape(n, 6)
        yd, ydd = _derivatives(yy, sys.omega)
        return sys.residual(tau, yy, yd, ydd).ravel()

    yd, ydd = _derivatives(y, sys.omega)
    jac = _jacobian(sys, tau, y, yd, ydd)
    h = 1e-6
    fd = np.empty_like(jac)
    flat = y.ravel()
    for j in range(flat.size):
        e = np.zeros_like(flat)
        e[j] = h
        fd[:, j] = (res(flat + e) - res(flat - e)) / (2 * h)
    assert np.abs(jac - fd).max() <= 1e-6 * np.abs(fd).max()


def test_a_sweeps_warm_solves_are_the_cold_solves() -> None:
    """A frequency sweep starts each solve from its neighbour's orbit, at its number of
    points, with its last Jacobian, and its peak search keeps only the orbit and the
    amplitude: the reference is each frequency solved alone from eq. (1)'s orbit
    (:func:`reduced_stroke` without a guess).  The amplitudes agree to the orbit's
    resolution tolerance (``RESOLUTION_TOL``, 1e-6: a warm solve may stop at the
    neighbour's 128 points where a cold one is resolved with 64), the peak's amplitude too
    (measured: 5e-13 at the sweep's frequencies, 4e-12 at the peak, all at 64 points)."""
    from flexure.dynamics import reduced_frequency_response, reduced_stroke
    from flexure.dynamics._reduced import RESOLUTION_TOL

    s = _spring()
    base = StrokeParameters(stiffness=2e-5, extra_inertia=3e-13).resolved()
    f0 = base.drive_frequency
    fr = reduced_frequency_response(s, base, np.linspace(0.85, 1.15, 7) * f0, xtol=1e-3)
    for f, warm in zip(fr.frequencies, fr.solutions, strict=True):
        cold = reduced_stroke(None, base.with_frequency(float(f)), spring=s)
        assert warm.stroke_amplitude == pytest.approx(cold.stroke_amplitude,
                                                      rel=RESOLUTION_TOL, abs=0.0)
    cold = reduced_stroke(None, base.with_frequency(fr.peak_frequency), spring=s)
    assert fr.peak_amplitude == pytest.approx(cold.stroke_amplitude, rel=RESOLUTION_TOL,
                                              abs=0.0)
    assert fr.peak_amplitude >= np.max(fr.stroke_amplitude)


@pytest.mark.parametrize("from_start", [True, False], ids=["from-a-solved-orbit", "cold"])
def test_the_peak_search_without_a_sweep_finds_the_sweeps_peaks(from_start: bool) -> None:
    """:func:`reduced_resonance` (brackets walked from a solved orbit, or from eq. (1)'s
    peak, then Brent) against :func:`reduced_frequency_response` (a 7-point sweep, then
    Brent): both end with each peak bracketed within 2 xtol / 3 + 2 sqrt(eps) f of the
    maximum, so their frequencies agree within twice that; the amplitudes to the orbits'
    resolution (RESOLUTION_TOL), as warm and cold solves do."""
    from flexure.dynamics import reduced_frequency_response, reduced_resonance, reduced_stroke
    from flexure.dynamics._reduced import RESOLUTION_TOL

    s = _spring()
    base = StrokeParameters(stiffness=2e-5, extra_inertia=3e-13).resolved()
    f0, xtol = base.drive_frequency, 1e-3
    sweep = reduced_frequency_response(s, base, np.linspace(0.85, 1.15, 7) * f0, xtol=xtol)
    start = reduced_stroke(None, base, spring=s) if from_start else None
    peak = reduced_resonance(s, base, start=start, xtol=xtol)
    for got, ref in ((peak.peak_frequency, sweep.peak_frequency),
                     (peak.ideal_peak_frequency, sweep.ideal_peak_frequency)):
        assert abs(got - ref) <= 2 * (2 * xtol / 3 + 2 * math.sqrt(np.finfo(float).eps) * ref)
    assert peak.peak_amplitude == pytest.approx(sweep.peak_amplitude, rel=RESOLUTION_TOL,
                                                abs=0.0)
    assert peak.ideal_peak_amplitude == pytest.approx(sweep.ideal_peak_amplitude, rel=1e-9)
    # fewer solves than the sweep's 14 (7 samples and 7 of Brent's): measured 8 and 9
    assert 0 < peak.solves <= 10


def test_the_peak_search_refuses_bad_steps_and_tolerances() -> None:
    from flexure import DesignError
    from flexure.dynamics import reduced_resonance

    base = StrokeParameters(stiffness=2e-5, extra_inertia=3e-13).resolved()
    for kw, field in (({"step": 0.0}, "step"), ({"step": 0.2}, "step"),
                      ({"xtol": -1.0}, "xtol"), ({"xtol": math.nan}, "xtol")):
        with pytest.raises(DesignError, match=field) as err:
            reduced_resonance(_spring(), base, **kw)  # type: ignore[arg-type]
        assert err.value.field == field
    with pytest.raises(DesignError, match="start"):
        reduced_resonance(_spring(), base, start="orbit")  # type: ignore[arg-type]
