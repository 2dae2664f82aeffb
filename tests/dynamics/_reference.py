"""Independent references for the dynamics tests: the paper's equations written out independently.

These right-hand sides are transcribed directly from the paper (Bhushan & Tomlin,
eq. 1 and eq. 4, in real time t) and share no code with flexure.dynamics, so the
tests compare the library against an independent implementation.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

# Paper §II-A values
Z_MAX, M_R, L, K_T, L_W = 0.8e-3, 2e-6, 2.5e-3, 20e-6, 4.4e-3


def paper_b(l_w: float, z_max: float, omega: float) -> float:
    """Paper eq. (2)."""
    return 1.5e-3 / (l_w * omega * math.pi / 3 + z_max * omega)


def eq1_rhs(z_max, m_r, arm, k_t, l_w, b, omega, inertia=None, with_work=False):
    """Paper eq. (1) in t; optionally with the work integrals appended to the state."""
    i_x = m_r * arm**2 if inertia is None else inertia

    def f(t, y):
        th, v = y[0], y[1]
        zd = z_max * omega * math.cos(omega * t)
        zdd = -z_max * omega**2 * math.sin(omega * t)
        q_drive = -b * l_w * zd * math.cos(th) - m_r * arm * math.cos(th) * zdd
        acc = (-k_t * th - b * l_w**2 * v + q_drive) / i_x
        out = [v, acc]
        if with_work:
            out += [q_drive * v, b * l_w**2 * v * v]
        return out

    return f


def integrate(f, y0, t_end, rtol=1e-12, atol=1e-14, **kw):
    sol = solve_ivp(f, (0.0, t_end), y0, method="DOP853", rtol=rtol, atol=atol, **kw)
    assert sol.status == 0
    return sol


def linear_closed_form(k, inertia, c, f_sin, f_cos, omega):
    """Steady state of I θ̈ + c θ̇ + k θ = f_sin sin ωt + f_cos cos ωt.

    Returns (amplitude, phase) with θ = amplitude · sin(ωt + phase).
    """
    theta = complex(f_sin, f_cos) / complex(k - inertia * omega**2, c * omega)
    return abs(theta), float(np.angle(theta))
