"""Shooting: residual by re-integration, transient convergence, Floquet, linear limit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexure.dynamics import IntegrationOptions, StrokeParameters, steady_state, transient
from flexure.fem import ConvergenceError
from tests.dynamics._reference import eq1_rhs, integrate, linear_closed_form


def _eq1_for(p: StrokeParameters, omega: float, **kw):
    return eq1_rhs(p.z_max, p.mass, p.arm, p.stiffness, p.wing_arm, p.damping_coefficient,
                   omega, inertia=p.inertia, **kw)


def test_orbit_integrates_back_onto_itself(paper_stroke):
    # Independent check: eq. (1) re-integrated in real time (test's own RHS, DOP853
    # rtol 1e-12, atol 1e-14) over one period returns to the start within 1e-9 rad.
    sol = paper_stroke
    omega = 2 * math.pi * sol.frequency
    ref = integrate(_eq1_for(sol.parameters, omega), sol.initial_state, 2 * math.pi / omega)
    end = ref.y[:, -1]
    assert abs(end[0] - sol.initial_state[0]) <= 1e-9
    assert abs(end[1] - sol.initial_state[1]) / omega <= 1e-9
    assert sol.residual <= 1e-9
    # the reported samples lie on the independent trajectory
    dense = integrate(_eq1_for(sol.parameters, omega), sol.initial_state, 2 * math.pi / omega,
                      dense_output=True)
    assert np.max(np.abs(dense.sol(sol.time)[0] - sol.angle)) < 1e-9


def test_transient_from_rest_converges_to_the_steady_state(paper_stroke):
    # With damping every Floquet multiplier has |μ| < 1, so the distance of the transient
    # from the orbit at period boundaries shrinks like max|μ|^n (here 0.546^n).
    sol = paper_stroke
    spp = 64
    tr = transient(StrokeParameters(), periods=40, samples_per_period=spp)
    assert tr.source == "transient"
    omega = 2 * math.pi * sol.frequency
    def dist(n: int) -> float:
        i = n * spp
        return max(abs(tr.angle[i] - sol.initial_state[0]),
                   abs(tr.rate[i] - sol.initial_state[1]) / omega)
    mu = float(np.max(np.abs(sol.multipliers)))
    assert dist(10) > dist(20) > dist(30)
    assert dist(20) <= dist(10) * mu**10 * 10  # contraction at the Floquet rate (x10 slack)
    assert dist(40) < 1e-8
    assert abs(tr.amplitude_last_period - sol.amplitude) < 1e-8


def test_monodromy_determinant_is_liouville(paper_stroke):
    # Liouville: det Φ(T) = exp(∮ tr J dt) = exp(−b L_w² T / I) exactly for eq. (1),
    # because ∂θ̈/∂θ̇ = −b L_w²/I is constant.
    sol = paper_stroke
    p = sol.parameters
    expected = math.exp(-p.damping_coefficient * p.wing_arm**2 / p.inertia / sol.frequency)
    assert abs(np.linalg.det(sol.monodromy) - expected) < 1e-8 * expected
    assert abs(np.prod(sol.multipliers) - expected) < 1e-8 * expected


def test_monodromy_matches_finite_differences(paper_stroke):
    # Φ from the variational equations against central differences of the
    # independent period map (step 1e-6 rad, 1e-6 ω rad/s; error O(h²) ~ 1e-10 + noise)
    sol = paper_stroke
    omega = 2 * math.pi * sol.frequency
    f = _eq1_for(sol.parameters, omega)
    period = 2 * math.pi / omega
    fd = np.empty((2, 2))
    for j, h in enumerate((1e-6, 1e-6 * omega)):
        e = np.zeros(2)
        e[j] = h
        plus = integrate(f, sol.initial_state + e, period).y[:, -1]
        minus = integrate(f, sol.initial_state - e, period).y[:, -1]
        fd[:, j] = (plus - minus) / (2 * h)
    scale = np.array([[1, 1 / omega], [omega, 1]])
    assert np.max(np.abs((sol.monodromy - fd) / scale)) < 1e-6


@pytest.mark.parametrize("ratio", [1.0, 0.8, 1.3])
def test_linear_limit_matches_closed_form(ratio):
    # z_max = 0.5 µm keeps θ ≲ 1e-3 rad so cos θ = 1 − O(1e-7): eq. (1) becomes
    # I θ̈ + b L_w² θ̇ + k_t θ = m_r L z_max ω² sin ωt − b L_w z_max ω cos ωt,
    # whose steady state is the textbook closed form (conftest). Tolerance 1e-6 relative
    # in amplitude and 1e-6 rad in phase (the brief).
    base = StrokeParameters(z_max=0.5e-6)
    p = base.with_frequency(ratio * base.natural_frequency)
    opts = IntegrationOptions(rtol=1e-12, atol=1e-16, newton_tol=1e-14)
    sol = steady_state(p, opts)
    omega = 2 * math.pi * p.drive_frequency
    b = p.damping_coefficient
    amp, phase = linear_closed_form(p.stiffness, p.inertia, b * p.wing_arm**2,
                                    p.mass * p.arm * p.z_max * omega**2,
                                    -b * p.wing_arm * p.z_max * omega, omega)
    assert abs(sol.harmonic_amplitude - amp) < 1e-6 * amp
    assert abs(sol.amplitude - amp) < 1e-6 * amp
    assert abs(math.remainder(sol.harmonic_phase - phase, 2 * math.pi)) < 1e-6


def test_shooting_raises_instead_of_returning_unconverged():
    # one Newton iteration from a bad guess cannot reach 1e-10 rad -> ConvergenceError
    opts = IntegrationOptions(max_newton=1)
    with pytest.raises(ConvergenceError, match="did not converge"):
        steady_state(StrokeParameters(), opts, initial_state=np.array([1.5, 0.0]))
