"""Harmonic balance (the default steady-state solver) against the reference shooting.

The reference is the solve_ivp shooting path (``IntegrationOptions(solver="shooting")``:
DOP853 at rtol 1e-11 with the variational equations for the monodromy, Newton to
1e-10 rad), which the other dynamics tests check against independent integrations of
the paper's equations.  Harmonic balance must reproduce it within 1e-6 (relative to
the amplitude, the largest rate, the largest multiplier, the work) on the paper's
eq. (1) and eq. (4) set-ups and on a strongly stiffening torque curve.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from scipy.optimize import brentq

from flexure._errors import DesignError
from flexure.dynamics import (
    IntegrationOptions,
    PitchParameters,
    StrokeParameters,
    TorqueCurve,
    steady_state,
    tune_amplitude,
)
from tests.dynamics._reference import linear_closed_form, paper_b

SHOOTING = IntegrationOptions(solver="shooting")
TOL = 1e-6

#: T(θ) = k (θ + 2 θ³): at the ±0.6 rad reached here the cubic term adds 72 % to the
#: linear torque (a strongly hardening spring; backbone frequency up ~25 %).
STIFFENING = TorqueCurve.from_function(lambda a: 20e-6 * (a + 2.0 * a**3), 1.5, n=61)

CASES = {
    "eq1 paper": StrokeParameters(),
    "eq4 paper": PitchParameters(),
    "eq1 stiffening": StrokeParameters(stiffness=STIFFENING),
    "eq4 stiffening, damped": PitchParameters(stiffness=STIFFENING, damping_ratio=0.05),
}


@pytest.mark.parametrize("name", list(CASES))
def test_harmonic_balance_agrees_with_shooting(name: str) -> None:
    params = CASES[name]
    new = steady_state(params)
    ref = steady_state(params, SHOOTING)
    assert new.solver == "harmonic_balance" and ref.solver == "shooting"
    amp = ref.amplitude
    assert abs(new.amplitude - amp) <= TOL * amp
    assert abs(new.peak_to_peak - ref.peak_to_peak) <= TOL * amp
    assert abs(new.harmonic_amplitude - ref.harmonic_amplitude) <= TOL * amp
    assert abs(math.remainder(new.harmonic_phase - ref.harmonic_phase, 2 * math.pi)) <= TOL
    # the whole orbit, sampled at the same 256 phases
    rate = float(np.max(np.abs(ref.rate)))
    assert np.max(np.abs(new.angle - ref.angle)) <= TOL * amp
    assert np.max(np.abs(new.rate - ref.rate)) <= TOL * rate
    assert abs(new.initial_state[0] - ref.initial_state[0]) <= TOL * amp
    assert abs(new.initial_state[1] - ref.initial_state[1]) <= TOL * rate
    # Floquet: the monodromy (state (rad, rad/s)) and its multipliers
    mu = float(np.max(np.abs(ref.multipliers)))
    omega = 2 * math.pi * ref.frequency
    unit = np.array([[1.0, omega], [1.0 / omega, 1.0]])  # Φ of (θ, θ̇/ω): dimensionless
    size = float(np.max(np.abs(ref.monodromy * unit)))
    assert np.max(np.abs((new.monodromy - ref.monodromy) * unit)) <= TOL * size
    got = np.sort_complex(new.multipliers)
    want = np.sort_complex(ref.multipliers)
    assert np.max(np.abs(got - want)) <= TOL * mu
    assert new.stability == ref.stability
    # work integrals (zero input and dissipation for the undamped pitch model)
    work = max(abs(ref.dissipated_work), 0.5 * ref.parameters.inertia * rate**2 / ref.frequency)
    assert abs(new.input_work - ref.input_work) <= TOL * work
    assert abs(new.dissipated_work - ref.dissipated_work) <= TOL * work
    assert new.residual <= 1e-9


def test_stiffening_case_is_strongly_nonlinear() -> None:
    # The stiffening case is far from the linear one: the amplitude differs from the
    # constant-k_t steady state (same small-angle k_t) by more than 10 %.
    nonlinear = steady_state(CASES["eq1 stiffening"])
    linear = steady_state(StrokeParameters())
    assert nonlinear.amplitude < 0.9 * linear.amplitude


def test_vectorised_torque_curve_matches_the_scalar_one() -> None:
    # the harmonic balance evaluates T and dT/dθ on arrays; the scalar method is the
    # per-angle reference (same polynomial pieces): equal to 1e-15 relative, odd,
    # extrapolated with the end tangent, and refusing angles beyond the table.
    curve = TorqueCurve.from_function(lambda a: 20e-6 * (a + 0.5 * a**3), 1.0, n=21,
                                      extrapolate=True)
    x = np.linspace(-1.4, 1.4, 1001)
    torque, slope = curve.torque_and_slope_array(x)
    ref = np.array([curve.torque_and_slope(float(v)) for v in x])
    assert np.max(np.abs(torque - ref[:, 0])) <= 1e-15 * np.max(np.abs(ref[:, 0]))
    assert np.max(np.abs(slope - ref[:, 1])) <= 1e-15 * np.max(np.abs(ref[:, 1]))
    bounded = TorqueCurve(curve.angles, curve.torques)
    with pytest.raises(DesignError, match="outside the tabulated range"):
        bounded.torque_and_slope_array(np.array([0.5, 1.2]))


def test_options_reject_an_unknown_solver() -> None:
    with pytest.raises(DesignError, match="solver"):
        IntegrationOptions(solver="euler")


# -- tuning -----------------------------------------------------------------------------

def _linear_amplitudes(p: StrokeParameters, masses: np.ndarray) -> np.ndarray:
    """Closed-form amplitude of eq. (1) linearised (cos θ ≈ 1), b and ω held fixed.

    I θ̈ + b L_w² θ̇ + k θ = m L z ω² sin ωt − b L_w z ω cos ωt (paper eq. 1 with
    z = z_max sin ωt), I = m L²; b from paper eq. (2) at the original ω_n.
    """
    omega = 2 * math.pi * p.natural_frequency
    b = paper_b(p.wing_arm, p.z_max, omega)
    return np.array([linear_closed_form(p.stiffness, m * p.arm**2, b * p.wing_arm**2,
                                        m * p.arm * p.z_max * omega**2,
                                        -b * p.wing_arm * p.z_max * omega, omega)[0]
                     for m in masses])


#: A small drive (z_max = 20 µm): the stroke stays below 2.5°, where cos θ ≈ 1 holds
#: to 1e-3 and the linear closed form is an independent reference for the tuning.
SMALL = StrokeParameters(z_max=0.02e-3)


def test_unreachable_target_is_reported_at_once_with_the_linear_maximum() -> None:
    masses = np.geomspace(0.25 * SMALL.mass, 4.0 * SMALL.mass, 20001)
    best = float(np.max(_linear_amplitudes(SMALL, masses)))
    target = 1.01 * best  # 1 % above the largest amplitude any mass in the range gives
    with pytest.raises(DesignError, match="not reached") as err:
        tune_amplitude(SMALL, target, "mass")
    message = str(err.value)
    found = float(re.search(r"largest steady-state amplitude found is ([0-9.e+-]+) deg",
                            message).group(1))
    # the search found the top of the resonance curve: the linear maximum within 0.1 %
    # (the cos θ ≈ 1 linearisation error at 2.3° is ~2e-4)
    assert abs(math.radians(found) - best) <= 1e-3 * best
    # "at once": a maximisation of a dozen or so steady states, not a scan of the range
    # (the grid scan it replaces solved 66 steady states here)
    solves = int(re.search(r"after (\d+) steady states", message).group(1))
    assert solves <= 20


def test_reachable_target_gives_both_linear_crossings() -> None:
    masses = np.geomspace(0.25 * SMALL.mass, 4.0 * SMALL.mass, 20001)
    amps = _linear_amplitudes(SMALL, masses)
    target = 0.8 * float(np.max(amps))
    res = tune_amplitude(SMALL, target, "mass")
    assert len(res.candidates) == 2

    def mismatch(log_m: float) -> float:
        return float(_linear_amplitudes(SMALL, np.array([math.exp(log_m)]))[0]) - target

    k = int(np.argmax(amps))
    lo = math.exp(brentq(mismatch, math.log(masses[0]), math.log(masses[k])))
    hi = math.exp(brentq(mismatch, math.log(masses[k]), math.log(masses[-1])))
    # the nonlinear crossings sit within 1e-3 of the linear ones (cos θ ≈ 1 at 2°)
    assert res.candidates[0] == pytest.approx(lo, rel=1e-3)
    assert res.candidates[1] == pytest.approx(hi, rel=1e-3)


def test_tuned_mass_agrees_with_the_shooting_reference() -> None:
    # the tuning on harmonic-balance solves and on the reference shooting solves give
    # the same mass within 1e-6, and the shooting steady state at the tuned mass has the
    # target amplitude within 1e-8 rad.  (Stiffening spring at 30°: past the peak the
    # hardening response jumps between branches, so the crossing below it is the one.)
    p = StrokeParameters(stiffness=STIFFENING, z_max=0.5e-3)
    target = math.radians(30.0)
    new = tune_amplitude(p, target, "mass")
    ref = tune_amplitude(p, target, "mass", options=SHOOTING)
    assert new.solution.solver == "harmonic_balance" and ref.solution.solver == "shooting"
    assert new.value == pytest.approx(ref.value, rel=TOL)
    assert new.candidates[0] == pytest.approx(ref.candidates[0], rel=TOL)
    check = steady_state(StrokeParameters(stiffness=STIFFENING, z_max=0.5e-3, mass=new.value,
                                          damping=p.damping_coefficient,
                                          frequency=p.natural_frequency), SHOOTING)
    assert abs(check.amplitude - target) <= 1e-8


def test_rough_spring_falls_back_to_shooting_and_is_still_an_orbit() -> None:
    # A table extrapolated past its end (0.6 rad) has a jump in T'' there: the orbit's
    # harmonics decay only algebraically (~k^-4), 512 points do not resolve it to 1e-10
    # rad, and the answer comes from the shooting -- still a periodic orbit of eq. (1):
    # the paper's equation integrated independently (test's own RHS, DOP853 rtol 1e-12)
    # over one period returns to the start within 1e-9 rad.
    from tests.dynamics._reference import eq1_rhs, integrate

    base = TorqueCurve.linear(20e-6, 0.6, n=5)
    rough = TorqueCurve(base.angles, base.torques * np.array([1.0, 1.01, 1.03, 1.06, 1.1]),
                        extrapolate=True)
    p = StrokeParameters(stiffness=rough)
    sol = steady_state(p)
    assert sol.solver == "shooting"
    assert sol.amplitude > 0.6  # the orbit does cross the end of the table
    omega = 2 * math.pi * sol.frequency

    def torque(theta: float) -> float:
        return float(rough.torque(theta))

    def f(t, y):
        # eq. (1) with k_t = 0 (drive and damping) plus the curve's restoring torque
        acc_lin = eq1_rhs(p.z_max, p.mass, p.arm, 0.0, p.wing_arm, p.damping_coefficient,
                          omega)(t, y)[1]
        return [y[1], acc_lin - torque(y[0]) / (p.mass * p.arm**2)]

    end = integrate(f, sol.initial_state, 2 * math.pi / omega).y[:, -1]
    assert abs(end[0] - sol.initial_state[0]) <= 1e-9
    assert abs(end[1] - sol.initial_state[1]) / omega <= 1e-9
