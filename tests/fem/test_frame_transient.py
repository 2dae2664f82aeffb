"""Transient dynamics of frames (fem.FrameTransient, generalized-alpha).

References
----------
* The parameters of the generalized-alpha method: J. Chung and G. M. Hulbert, J. Appl.
  Mech. 60 (1993) 371-375, eqs. 25-27 (rho_inf = 1 is the trapezoidal rule,
  alpha_m = alpha_f = gamma = 1/2, beta = 1/4; rho_inf = 0 gives alpha_m = -1,
  alpha_f = 0, gamma = 3/2, beta = 1).
* A single-DOF base-excited oscillator with the dashpot to fixed space,
  ``m x'' + c x' + k (x - z) = 0``, ``z = z0 sin wt``: steady amplitude
  ``|X| = k z0 / sqrt((k - m w^2)^2 + (c w)^2)`` (e.g. Rao, Mechanical Vibrations, §3.6).
  Here k = 3 EI / L^3, the tip stiffness of a massless cantilever (exact for the cubic
  beam elements), m a tip point mass.
* Energy balance of a periodic steady state: the work of the support over a period equals
  the work dissipated by the dashpot (kinetic and strain energies return to their values).
* Second-order accuracy of the scheme (Chung & Hulbert 1993, §3): halving the step divides
  the amplitude error by 4.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexure import fem

E, L, W, T = 200e9, 0.01, 1e-3, 1e-4
K = 3 * E * (W * T**3 / 12) / L**3
M = 1e-4
WN = math.sqrt(K / M)
ZETA = 0.2
C = 2 * ZETA * math.sqrt(K * M)
Z0 = 1e-6
N_EL = 4
CYCLES = 8


def _cantilever():
    nodes = np.zeros((N_EL + 1, 3))
    nodes[:, 0] = np.linspace(0.0, L, N_EL + 1)
    els = np.array([(i, i + 1) for i in range(N_EL)])
    model = fem.FrameModel(nodes=nodes, elements=els,
                           sections=fem.RectangularSection(width=W, thickness=T),
                           E=E, G=E / 2.6, rho=0.0)
    drive = np.zeros(6)
    drive[2] = Z0  # transverse (thickness direction, bending about local y)
    return model, fem.FrameLoadCase.create(N_EL + 1, prescribed={0: drive})


def _run(omega: float, steps: int, rho_inf: float = 0.9):
    model, loads = _cantilever()
    period = 2 * math.pi / omega
    tr = fem.FrameTransient(
        model, loads, fem.TransientOptions(time_step=period / steps, spectral_radius=rho_inf),
        motion=fem.sine_history(1.0, omega), point_masses=[fem.FramePointMass(N_EL, M)],
        dashpots=[fem.FrameDashpot(N_EL, C, [0.0, 0.0, 1.0], body_fixed=False)])
    tip, p_in, p_d = [], [], []
    for _ in range(CYCLES):
        tip.clear(), p_in.clear(), p_d.clear()
        for _ in range(steps):
            tr.step()
            tip.append(tr.positions[N_EL, 2])
            p_in.append(tr.support_power())
            p_d.append(tr.dissipated_power())
    amp = 2.0 * abs(np.fft.rfft(np.array(tip))[1]) / steps  # first harmonic
    return amp, float(np.sum(p_in)), float(np.sum(p_d))


def _closed_form(omega: float) -> float:
    return K * Z0 / math.sqrt((K - M * omega**2) ** 2 + (C * omega) ** 2)


@pytest.fixture(scope="module")
def convergence():
    omega = 0.9 * WN
    return {n: _run(omega, n) for n in (25, 50, 100)}, _closed_form(omega)


def test_single_dof_frequency_response(convergence):
    """Tip amplitude at 0.9 w_n within 0.5 % of the closed form (100 steps per cycle)."""
    runs, ref = convergence
    assert runs[100][0] == pytest.approx(ref, rel=5e-3)
    # Above resonance as well (phase and amplitude of the other branch).
    omega = 1.5 * WN
    assert _run(omega, 100)[0] == pytest.approx(_closed_form(omega), rel=5e-3)


def test_time_step_convergence_second_order(convergence):
    """Amplitude error falls as h^2: observed order within [1.8, 2.2] on two halvings."""
    runs, ref = convergence
    err = {n: abs(runs[n][0] / ref - 1.0) for n in runs}
    for coarse, fine in ((25, 50), (50, 100)):
        order = math.log2(err[coarse] / err[fine])
        assert 1.8 <= order <= 2.2, (coarse, fine, err)


def test_energy_balance_over_a_period(convergence):
    """Support work = dashpot work over the last period, within 0.1 %."""
    runs, _ = convergence
    _, w_in, w_d = runs[100]
    assert w_d > 0.0
    assert w_in == pytest.approx(w_d, rel=1e-3)


@pytest.mark.parametrize(("rho", "expected"), [
    (1.0, (0.5, 0.5, 0.5, 0.25)),
    (0.0, (-1.0, 0.0, 1.5, 1.0)),
])
def test_generalized_alpha_parameters(rho, expected):
    assert fem.generalized_alpha(rho) == pytest.approx(expected, abs=1e-15)


def test_unconverged_step_raises():
    """One Newton iteration cannot meet the tolerances: ConvergenceError, no state change."""
    model, loads = _cantilever()
    tr = fem.FrameTransient(model, loads, fem.TransientOptions(time_step=1e-4,
                                                                max_iterations=1),
                            motion=fem.sine_history(1.0, WN),
                            point_masses=[fem.FramePointMass(N_EL, M)])
    with pytest.raises(fem.ConvergenceError):
        tr.step()
    assert tr.time == 0.0 and tr.steps == 0


def test_bad_inputs():
    model, loads = _cantilever()
    with pytest.raises(fem.ModelError):
        fem.TransientOptions(time_step=0.0)
    with pytest.raises(fem.ModelError):
        fem.TransientOptions(time_step=1e-4, spectral_radius=1.5)
    with pytest.raises(fem.ModelError):
        fem.FrameDashpot(0, -1.0)
    with pytest.raises(fem.ModelError):  # g(t0) = 1 with a non-zero prescribed motion
        fem.FrameTransient(model, loads, fem.TransientOptions(time_step=1e-4))


def test_step_load_critically_damped():
    """Tip force F applied at t = 0 on the critically damped oscillator (zeta = 1): the
    closed form x(t) = F/k [1 - (1 + w_n t) exp(-w_n t)] (step response of a critically
    damped oscillator, e.g. Rao, Mechanical Vibrations, ch. 4) within
    1 % of F/k at every step (200 steps per natural period)."""
    model, _ = _cantilever()
    f = 1e-3
    loads = fem.FrameLoadCase.create(N_EL + 1, clamped=[0], forces={N_EL: [0, 0, f, 0, 0, 0]})
    c = 2.0 * math.sqrt(K * M)
    h = 2 * math.pi / WN / 200
    tr = fem.FrameTransient(model, loads, fem.TransientOptions(time_step=h),
                            point_masses=[fem.FramePointMass(N_EL, M)],
                            dashpots=[fem.FrameDashpot(N_EL, c, [0.0, 0.0, 1.0])])
    worst = 0.0
    for _ in range(400):
        tr.step()
        t = tr.time
        ref = f / K * (1.0 - (1.0 + WN * t) * math.exp(-WN * t))
        worst = max(worst, abs(tr.positions[N_EL, 2] - ref) / (f / K))
    assert worst < 1e-2
