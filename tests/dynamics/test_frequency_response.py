"""Continuation in frequency: linear closed form, the peak, and folds of a softening branch."""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize_scalar

from flexure.dynamics import (
    IntegrationOptions,
    StrokeParameters,
    TorqueCurve,
    frequency_response,
)
from tests.dynamics._reference import linear_closed_form


def _closed_form_amp(p: StrokeParameters, f: float) -> float:
    omega = 2 * math.pi * f
    b = p.damping_coefficient
    return linear_closed_form(p.stiffness, p.inertia, b * p.wing_arm**2,
                              p.mass * p.arm * p.z_max * omega**2,
                              -b * p.wing_arm * p.z_max * omega, omega)[0]


def test_linear_limit_curve_and_peak_match_closed_form():
    # z_max = 0.5 µm (cos θ ≈ 1): each continued point against the closed form (1e-6
    # relative) and the marked peak against the closed form's maximum found by bounded
    # Brent (1e-5 relative in frequency: the peak is flat, amplitude errors of 1e-12
    # move it by ~1e-6).
    p = StrokeParameters(z_max=0.5e-6).resolved()
    opts = IntegrationOptions(rtol=1e-12, atol=1e-16, newton_tol=1e-14)
    f_n = p.natural_frequency
    resp = frequency_response(p, 0.8 * f_n, 1.25 * f_n, opts, step=0.05)
    assert resp.source == "steady_state"
    ref = np.array([_closed_form_amp(p, f) for f in resp.frequencies])
    assert np.max(np.abs(resp.amplitudes - ref) / ref) < 1e-6
    assert resp.frequencies[-1] >= 1.25 * f_n
    assert abs(resp.frequencies[0] - 0.8 * f_n) < 1e-12 * f_n
    best = minimize_scalar(lambda f: -_closed_form_amp(p, f), bounds=(0.9 * f_n, 1.1 * f_n),
                           method="bounded", options={"xatol": 1e-9 * f_n})
    assert resp.peak_refined
    assert abs(resp.peak_frequency - best.x) < 1e-5 * best.x
    assert abs(resp.peak_amplitude - (-best.fun)) < 1e-6 * (-best.fun)
    assert np.all(resp.stable)


def test_softening_branch_is_followed_round_its_folds():
    # Light damping (b/10) and a softening pivot: the response folds. Pseudo-arclength
    # must turn at both folds, and the middle branch between them is unstable (a real
    # Floquet multiplier crosses +1 at each saddle-node fold; standard Duffing result).
    k = 20e-6
    curve = TorqueCurve.from_function(lambda a: k * 0.8 * np.tanh(a / 0.8), 2.0)
    base = StrokeParameters()
    p = StrokeParameters(stiffness=curve, damping=base.damping_coefficient / 10, z_max=0.1e-3)
    resp = frequency_response(p, 150.0, 215.0, step=0.03)
    df = np.diff(resp.frequencies)
    turns = np.where(np.sign(df[1:]) != np.sign(df[:-1]))[0] + 1
    assert len(turns) == 2
    unstable = np.where(~resp.stable)[0]
    assert unstable.size > 0
    # unstable exactly between the folds (±1 point at the fold itself)
    assert abs(unstable[0] - turns[0]) <= 1 and abs(unstable[-1] - turns[1]) <= 1
    assert np.all(~resp.stable[turns[0] + 1:turns[1] - 1])
    # the folded peak lies below the small-angle natural frequency (softening)
    assert resp.peak_frequency < p.natural_frequency
    assert resp.frequencies[-1] >= 215.0
