"""Energy balance over a steady-state period (eq. 1 and eq. 4)."""

from __future__ import annotations

import math

from flexure.dynamics import PitchParameters, StrokeParameters, steady_state
from tests.dynamics._reference import eq1_rhs, integrate


def test_stroke_input_work_equals_dissipation(paper_stroke):
    # Multiply eq. (1) by θ̇ and integrate over a period: d/dt(½Iθ̇² + ½k_tθ²) =
    # Q_drive θ̇ − b L_w² θ̇², Q_drive = −b L_w ż cos θ − m_r L cos θ z̈. On a periodic orbit
    # the stored energy returns, so ∮ Q_drive θ̇ dt = ∮ b L_w² θ̇² dt (1e-6 relative).
    sol = paper_stroke
    bal = sol.energy_balance()
    assert bal.source == "steady_state"
    assert bal.dissipated_work > 0
    assert bal.relative_error < 1e-6
    # independent quadrature with the test's own eq. (1) (work integrals as extra states)
    p = sol.parameters
    omega = 2 * math.pi * sol.frequency
    f = eq1_rhs(p.z_max, p.mass, p.arm, p.stiffness, p.wing_arm, p.damping_coefficient,
                omega, with_work=True)
    ref = integrate(f, [*sol.initial_state, 0.0, 0.0], 2 * math.pi / omega,
                    atol=[1e-14, 1e-11, 1e-20, 1e-20])
    w_in, w_d = ref.y[2, -1], ref.y[3, -1]
    assert abs(w_in - w_d) < 1e-6 * w_d
    assert abs(bal.input_work - w_in) < 1e-6 * w_d
    assert abs(bal.dissipated_work - w_d) < 1e-6 * w_d


def test_dissipation_is_wing_damping_times_rate_squared(paper_stroke):
    # ∮ b L_w² θ̇² dt by the trapezoid rule on the (periodic, uniformly sampled) orbit
    sol = paper_stroke
    p = sol.parameters
    approx = p.damping_coefficient * p.wing_arm**2 * float((sol.rate**2).mean()) / sol.frequency
    assert abs(approx - sol.dissipated_work) < 1e-8 * sol.dissipated_work


def test_pitch_with_structural_damping_balances():
    # eq. (4) + c_s φ̇: the aerodynamic and centrifugal torques' work equals ∮ c_s φ̇² dt
    sol = steady_state(PitchParameters(damping_ratio=0.05))
    bal = sol.energy_balance()
    assert bal.dissipated_work > 0
    assert bal.relative_error < 1e-6


def test_stroke_energy_independent_of_damping_source():
    # same b given explicitly or through eq. (2) -> identical orbit and work
    p = StrokeParameters()
    a = steady_state(p)
    b = steady_state(StrokeParameters(damping=p.damping_coefficient))
    assert abs(a.dissipated_work - b.dissipated_work) < 1e-12 * a.dissipated_work
