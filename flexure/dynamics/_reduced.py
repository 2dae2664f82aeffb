"""Reduced-order stroke model: the pivot as a 6-DOF nonlinear spring carrying the mass.

Eq. (1) of the paper treats the pivot as an ideal hinge.  Here the output pad is a rigid
body with six coordinates q = (θ, u_x, u_y, u_z, φ_y, φ_z) relative to the base, which
is driven by z(t) = z_max sin ωt along the mounting's drive direction ê_d
(:func:`~flexure.dynamics.mounting_directions`; pivot frame x = axis, y in the sheet,
z = sheet normal).  θ is the stroke about x, u the translation of the pad's reference
point on the axis (the axis wander), φ_y, φ_z the pad's tilts.

Kinematics (pad rotation exp(φ̂) Rx(θ), to first order in the small tilts): the
resonant mass m_r sits at

    r = u + L ê_r(θ) + L (φ × ê_r(θ)) = u + L ê_r + L a x̂,   a = φ_y e_rz − φ_z e_ry,

with ê_r = cos θ ê_r0 + sin θ ê_d and ê_θ = dê_r/dθ (``_loads`` module docstring);
the wing's centre of pressure sits on the same arm at L_w.

Equations of motion (Lagrange; the base frame translates, so the mass's absolute
acceleration is r̈ + z̈ ê_d):

    m_r Jᵀ (r̈ + z̈ ê_d) + I_extra θ̈ e_θ + ∂V/∂q + b v_n J_wᵀ ê_θ = 0,

with J = ∂r/∂q (3×6), J_w the same at L_w, and the wing force of eq. (1) along the wing
normal ê_θ, −b v_n ê_θ, v_n = L_w θ̇ + u̇·ê_θ + ż cos θ (the normal speed of the centre
of pressure).  The spring is :class:`~flexure.models.PadSpring`'s
V(θ, w) = ∫T dθ + ½ δᵀ K(θ) δ, δ = w − w₀(θ), w = (u, φ_y, φ_z), with T(θ) the
torque of ``params.stiffness`` (the same as in eq. 1, e.g. the analysed pivot's
:func:`~flexure.dynamics.torque_curve`) and the drift w₀ and the parasitic stiffness K
from the pivot's frame model.  With w ≡ 0 the θ row is eq. (1) exactly.

The parasitic coordinates couple to θ through the mass's inertia (the centripetal pull
m_r L θ̇² ê_r and the tangential and drive inertia load the pad, whose motion ü feeds
back into the θ row) and through the spring (the drift and K(θ)).  The mass matrix has
rank 4 (a point mass and the axis inertia), so some parasitic coordinates are massless
(algebraic), which the harmonic balance takes as they come.

``quasi_static=True`` drops the parasitic motion from the mass's and the wing's
kinematics (ü, ä and u̇ in v_n): the parasitic equations become the static equilibrium
K δ = pad loads of :func:`~flexure.dynamics.pad_loads` along θ(t) -- the quasi-static
check of :func:`~flexure.models.operating_response` on the tabulated spring.

Periodic steady state: harmonic balance (Fourier collocation at n phases, the spectral
derivative matrices of :mod:`~flexure.dynamics._harmonic`) with Newton on the 6n
unknowns; the pointwise partials by central differences (the residual at a phase
depends only on q, q̇, q̈ there), the convergence test on the Newton correction
(exact for the collocation equations whatever the Jacobian's accuracy), n doubled
(64 → 256) until the harmonics above n/4 carry less than :data:`RESOLUTION_TOL`.

Energy (dynamic model): with the drive split as eq. (1) splits it, the input work
∮ (−m_r z̈ ê_d·ṙ − b ż cos θ (v_n − ż cos θ)) dt equals the dissipated work
∮ b (v_n − ż cos θ)² dt on a periodic orbit (the spring is conservative).

Limits: the pivot's own mass enters only as ``extra_inertia`` about the axis (the pad and
the beams carry no translational or tilt inertia); m_r is a point mass (a rotary inertia
of it about the axis belongs in ``extra_inertia``); no Floquet stability is computed;
the spring is quadratic in the parasitic coordinates about the free rotation path and
the tilt kinematics are first order, which the result's ``note`` flags when stretched.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexure._errors import DesignError
from flexure.design._pivots import PivotDesign
from flexure.dynamics._curve import TorqueCurve
from flexure.dynamics._harmonic import FourierOrbit, _fourier_matrices
from flexure.dynamics._loads import mounting_directions
from flexure.dynamics._options import IntegrationOptions
from flexure.dynamics._peak_search import refine_maximum
from flexure.dynamics._shooting import steady_state
from flexure.dynamics._stroke import StrokeParameters
from flexure.fem import ConvergenceError
from flexure.models._operating import OperatingCheckOptions, OperatingResponse
from flexure.models._options import BeamModelOptions
from flexure.models._pad_spring import PadSpring

__all__ = ["ReducedFrequencyResponse", "ReducedStroke", "reduced_frequency_response",
           "reduced_pad_response", "reduced_stroke"]

_F = NDArray[np.float64]
TWO_PI = 2.0 * math.pi
#: Collocation points of the first and of the finest resolution.
FIRST_POINTS, MAX_POINTS = 64, 256
#: Resolution: the harmonics above n/4 of every scaled coordinate (θ, φ in rad, u / L)
#: sum below this (with L = 2.5 mm, 2.5 nm of wander; 1e-6 rad of stroke).
RESOLUTION_TOL = 1e-6
#: Peak tilt (rad) and peak wander (in units of L) beyond which a result carries a note.
TILT_LIMIT, WANDER_LIMIT = 0.1, 0.1
#: Default table range: the eq. (1) amplitude times this, at least 30°, at most 90°.
RANGE_MARGIN = 1.3


@dataclass(frozen=True, eq=False)
class ReducedStroke:
    """Periodic steady state of the reduced-order stroke model (module docstring), SI.

    Attributes
    ----------
    model : str
        ``"reduced"`` (or ``"reduced-quasi-static"``).
    mounting : str
    parameters : StrokeParameters
        Resolved (b and the drive frequency as numbers).
    frequency : float, Hz
        Drive frequency.
    stroke_amplitude : float, rad
        max |θ| over the orbit.
    ideal_pivot_amplitude : float, rad
        Eq. (1)'s steady-state amplitude with the same parameters (ideal hinge).
    ideal_pivot_amplitude_error : float
        ideal_pivot_amplitude / stroke_amplitude − 1: how far eq. (1) is off (relative).
    time : (m,) float, s
        Sample times over one period, [0, T).
    angle, rate, acceleration : (m,) float, rad, rad/s, rad/s²
        θ, θ̇, θ̈ at ``time`` (e.g. for :func:`~flexure.dynamics.pad_loads`).
    orbit : (m, 3) float, m
        Pad reference-point displacement u (the axis orbit) at ``time``, pivot frame.
    tilt : (m, 2) float, rad
        φ_y, φ_z at ``time``.
    peak_wander : float, m
        max |u| over the samples.
    force, moment : (m, 3) float, N and N·m
        Load of the mass and the wing on the pad at ``time`` (pivot frame, moment about
        the pad's reference point), the pad's own acceleration included: what the
        pivot carries; e.g. for the stresses by :func:`~flexure.models.operating_response`
        with ``angle``.  ``moment[:, 0]`` is the axis torque.
    input_work, dissipated_work : float, J
        Over one period (module docstring); equal on a periodic orbit of the dynamic model.
    residual : float
        max(last Newton correction, spectral tail) in the scaled coordinates
        (θ, φ in rad, u / L).
    iterations : int
        Newton iterations over all resolutions.
    points : int
        Collocation points of the converged orbit.
    spring : PadSpring
    note : str
        Empty, or why the figures are doubtful: a peak tilt above :data:`TILT_LIMIT`
        (the tilt kinematics are first order) or a peak wander above
        :data:`WANDER_LIMIT` times L (the spring is quadratic about the free path: on
        the paper's pivot the beam network's quasi-static wander differs by 3.7 % at
        0.05 L).
    """

    model: str
    mounting: str
    parameters: StrokeParameters
    frequency: float
    stroke_amplitude: float
    ideal_pivot_amplitude: float
    ideal_pivot_amplitude_error: float
    time: _F
    angle: _F
    rate: _F
    acceleration: _F
    orbit: _F
    tilt: _F
    peak_wander: float
    force: _F
    moment: _F
    input_work: float
    dissipated_work: float
    residual: float
    iterations: int
    points: int
    spring: PadSpring
    note: str = ""


class _System:
    """The pointwise collocation residual in scaled coordinates y = (θ, u/L, φ_y, φ_z)."""

    def __init__(self, params: StrokeParameters, spring: PadSpring, mounting: str,
                 quasi_static: bool) -> None:
        p = params
        self.m, self.big_l, self.lw = p.mass, p.arm, p.wing_arm
        self.b = p.damping_coefficient
        self.i_x = p.extra_inertia
        self.z_max = p.z_max
        self.omega = TWO_PI * p.drive_frequency
        self.torque = p.stiffness
        self.spring = spring
        self.e0, self.d = mounting_directions(mounting)
        self.quasi = quasi_static
        self.scale = np.array([1.0, self.big_l, self.big_l, self.big_l, 1.0, 1.0])
        self.ref = p.inertia * self.omega**2     # N·m: the rows are divided by I ω²

    def _torque(self, th: _F) -> _F:
        if isinstance(self.torque, TorqueCurve):
            return np.asarray(self.torque.torque_and_slope_array(th)[0])
        return self.torque * th

    def kinematics(self, th: _F) -> tuple[_F, _F]:
        c, s = np.cos(th)[..., None], np.sin(th)[..., None]
        return c * self.e0 + s * self.d, -s * self.e0 + c * self.d

    def parts(self, tau: _F, y: _F, yd: _F, ydd: _F) -> dict[str, _F]:
        """Accelerations, velocities and forces at phases τ (…,) for y, ẏ, ÿ (…, 6)."""
        q, qd, qdd = y * self.scale, yd * self.scale, ydd * self.scale
        th, phy, phz = q[..., 0], q[..., 4], q[..., 5]
        v, ud, phyd, phzd = qd[..., 0], qd[..., 1:4], qd[..., 4], qd[..., 5]
        acc, udd, phydd, phzdd = qdd[..., 0], qdd[..., 1:4], qdd[..., 4], qdd[..., 5]
        big_l, w = self.big_l, self.omega
        e, t = self.kinematics(th)
        a_e = phy * e[..., 2] - phz * e[..., 1]
        a_t = phy * t[..., 2] - phz * t[..., 1]
        zd = self.z_max * w * np.cos(tau)
        zdd = -self.z_max * w * w * np.sin(tau)
        cos = np.cos(th)
        a_mass = (big_l * acc)[..., None] * t - (big_l * v * v)[..., None] * e
        v_rel = (self.lw * v)
        rdot_d = big_l * v * cos
        if not self.quasi:
            a_dd = (phydd * e[..., 2] - phzdd * e[..., 1]
                    + 2.0 * v * (phyd * t[..., 2] - phzd * t[..., 1]) + acc * a_t - v * v * a_e)
            a_mass = a_mass + udd
            a_mass[..., 0] += big_l * a_dd
            v_rel = v_rel + np.sum(ud * t, axis=-1)
            rdot_d = rdot_d + np.sum(ud * self.d, axis=-1)
        a_abs = a_mass + zdd[..., None] * self.d
        return {"th": th, "w": q[..., 1:], "a_abs": a_abs, "e": e, "t": t, "a_t": a_t,
                "acc": acc, "v_rel": v_rel, "zd": zd, "zdd": zdd, "cos": cos,
                "rdot_d": rdot_d}

    def theta_terms(self, th: _F) -> tuple[_F, _F, _F, _F, _F]:
        """The terms of the residual that depend on θ alone, at angles ``th`` (…,): the
        spring's w₀, dw₀/dθ, K, dK/dθ (:meth:`PadSpring.evaluate`) and the torque T(θ)."""
        return (*self.spring.evaluate(th), self._torque(th))

    def residual(self, tau: _F, y: _F, yd: _F, ydd: _F,
                 at: tuple[_F, _F, _F, _F, _F] | None = None) -> _F:
        """Generalised-force residual (…, 6) in the scaled coordinates, over I ω².

        ``at``: :meth:`theta_terms` at these θ, when the caller has them."""
        p = self.parts(tau, y, yd, ydd)
        m, big_l = self.m, self.big_l
        a, e, t = p["a_abs"], p["e"], p["t"]
        r = np.empty(y.shape)
        # inertia: m Jᵀ a (J columns: θ: L t + L a_t x̂; u: I; φ_y: L e_z x̂; φ_z: −L e_y x̂)
        r[..., 0] = m * big_l * (np.sum(t * a, axis=-1) + p["a_t"] * a[..., 0]) \
            + self.i_x * p["acc"]
        r[..., 1:4] = m * a
        r[..., 4] = m * big_l * e[..., 2] * a[..., 0]
        r[..., 5] = -m * big_l * e[..., 1] * a[..., 0]
        # wing: + b v_n J_wᵀ ê_θ, J_wᵀ ê_θ = (L_w, ê_θ, 0, 0)
        vn = p["v_rel"] + p["zd"] * p["cos"]
        r[..., 0] += self.b * vn * self.lw
        r[..., 1:4] += (self.b * vn)[..., None] * t
        # spring
        w0, dw0, k, dk, torque = self.theta_terms(p["th"]) if at is None else at
        delta = p["w"] - w0
        kd = np.einsum("...ab,...b->...a", k, delta)
        r[..., 1:] += kd
        r[..., 0] += (torque - np.sum(kd * dw0, axis=-1)
                      + 0.5 * np.einsum("...a,...ab,...b->...", delta, dk, delta))
        return r * self.scale / self.ref

    def pad_loads(self, tau: _F, y: _F, yd: _F, ydd: _F) -> tuple[_F, _F]:
        """(force (…, 3) N, moment (…, 3) N·m) the mass and the wing exert on the pad.

        The mass's absolute acceleration includes the pad's own motion (unless
        quasi-static); moments about the pad's reference point, with the arms turned by
        the tilts (first order), as in :func:`~flexure.dynamics.pad_loads`.
        """
        p = self.parts(tau, y, yd, ydd)
        f_mass = -self.m * p["a_abs"]
        vn = p["v_rel"] + p["zd"] * p["cos"]
        f_wing = -(self.b * vn)[..., None] * p["t"]
        q = y * self.scale
        a_e = q[..., 4] * p["e"][..., 2] - q[..., 5] * p["e"][..., 1]
        arm = p["e"].copy()
        arm[..., 0] += a_e
        moment = np.cross(self.big_l * arm, f_mass) + np.cross(self.lw * arm, f_wing)
        return f_mass + f_wing, moment

    def powers(self, tau: _F, y: _F, yd: _F, ydd: _F) -> tuple[_F, _F]:
        """(input power, dissipated power) in W at phases τ (module docstring)."""
        p = self.parts(tau, y, yd, ydd)
        p_in = -self.m * p["zdd"] * p["rdot_d"] - self.b * p["zd"] * p["cos"] * p["v_rel"]
        return p_in, self.b * p["v_rel"] ** 2


def _derivatives(y: _F, omega: float) -> tuple[_F, _F]:
    d1, d2 = _fourier_matrices(y.shape[0])
    return omega * (d1 @ y), omega**2 * (d2 @ y)


def _jacobian(sys: _System, tau: _F, y: _F, yd: _F, ydd: _F) -> _F:
    """Dense (6n, 6n) Jacobian of the collocation residual (central differences pointwise)."""
    n, nd = y.shape
    omega = sys.omega
    eye = np.eye(nd)
    h_y, h_v = 1e-6, 1e-6 * omega
    # all perturbed evaluations in one batch: (3·2·nd, n, nd)
    ys = np.concatenate([y + h_y * eye[:, None, :], y - h_y * eye[:, None, :],
                         np.broadcast_to(y, (4 * nd, n, nd))])
    yds = np.concatenate([np.broadcast_to(yd, (2 * nd, n, nd)), yd + h_v * eye[:, None, :],
                          yd - h_v * eye[:, None, :], np.broadcast_to(yd, (2 * nd, n, nd))])
    ydds = np.concatenate([np.broadcast_to(ydd, (4 * nd, n, nd)), ydd + eye[:, None, :],
                           ydd - eye[:, None, :]])
    # θ is perturbed in two of the 6 nd evaluations only (rows 0 and nd): the θ-only terms
    # (spring tables, torque) at the three distinct angle sets, spread over the batch
    th = y[:, 0] * sys.scale[0]
    terms = sys.theta_terms(np.stack([th, th + h_y * sys.scale[0], th - h_y * sys.scale[0]]))
    which = np.zeros(6 * nd, dtype=np.intp)
    which[0], which[nd] = 1, 2
    r = sys.residual(np.broadcast_to(tau, (6 * nd, n)), ys, yds, ydds,
                     at=tuple(t[which] for t in terms))  # type: ignore[arg-type]
    a = (r[:nd] - r[nd:2 * nd]) / (2 * h_y)           # (b, n, a): ∂r_a/∂y_b
    b = (r[2 * nd:3 * nd] - r[3 * nd:4 * nd]) / (2 * h_v)
    c = (r[4 * nd:5 * nd] - r[5 * nd:]) / 2.0         # exact: r is linear in ÿ
    a, b, c = (np.transpose(x, (1, 2, 0)) for x in (a, b, c))   # (n, a, b)
    d1, d2 = _fourier_matrices(n)
    jac = (omega * d1[:, None, :, None] * b[:, :, None, :]
           + omega**2 * d2[:, None, :, None] * c[:, :, None, :])
    idx = np.arange(n)
    jac[idx, :, idx, :] += a
    return jac.reshape(n * nd, n * nd)


class _Chord:
    """The last factorised Jacobian of a sequence of solves (a frequency sweep), by
    number of points: the next solve's chord steps start with it instead of a fresh one
    (they converge to the same orbit: only the path of the iterations differs)."""

    def __init__(self) -> None:
        self.lu: dict[int, Any] = {}


def _newton(sys: _System, y: _F, options: IntegrationOptions, chord: _Chord | None = None
            ) -> tuple[_F, int, float]:
    """Newton (chord steps with the last factorised Jacobian while they contract by 4x),
    starting from ``chord``'s factorisation for this number of points if there is one
    (and again from a fresh one if that fails); ``chord`` keeps the last one."""
    lu = None if chord is None else chord.lu.get(y.shape[0])
    try:
        y, it, step, lu = _newton_from(sys, y, options, lu)
    except ConvergenceError:
        if lu is None:
            raise
        y, it, step, lu = _newton_from(sys, y, options, None)
    if chord is not None:
        chord.lu[y.shape[0]] = lu
    return y, it, step


def _newton_from(sys: _System, y: _F, options: IntegrationOptions, lu: Any
                 ) -> tuple[_F, int, float, Any]:
    import scipy.linalg as sla

    n = y.shape[0]
    tau = np.arange(n) * (TWO_PI / n)
    y = y.copy()
    step, previous = math.inf, math.inf
    for it in range(1, options.max_newton + 1):
        yd, ydd = _derivatives(y, sys.omega)
        r = sys.residual(tau, y, yd, ydd).ravel()
        fresh = lu is None
        if lu is None:
            jac = _jacobian(sys, tau, y, yd, ydd)
            if not np.all(np.isfinite(jac)):
                break
            lu = sla.lu_factor(jac, check_finite=False)
        delta = sla.lu_solve(lu, -r, check_finite=False).reshape(y.shape)
        step = float(np.max(np.abs(delta)))
        if not math.isfinite(step):
            break
        if not fresh and step > 0.25 * previous:  # the chord stalls: a new Jacobian here
            lu = None
            yd, ydd = _derivatives(y, sys.omega)
            jac = _jacobian(sys, tau, y, yd, ydd)
            lu = sla.lu_factor(jac, check_finite=False)
            delta = sla.lu_solve(lu, -r, check_finite=False).reshape(y.shape)
            step = float(np.max(np.abs(delta)))
            if not math.isfinite(step):
                break
        if step > 0.5:  # damp large steps (0.5 rad), as the 1-DOF harmonic balance does
            delta *= 0.5 / step
        y += delta
        previous = step
        if step <= options.newton_tol:
            return y, it, step, lu
    raise ConvergenceError(
        f"reduced stroke model: harmonic balance did not converge at "
        f"{sys.omega / TWO_PI:.6g} Hz with {n} points (last correction {step:.3g}, "
        f"tolerance {options.newton_tol:.3g})")


def _resample(y: _F, omega: float, n: int) -> _F:
    return np.stack([FourierOrbit(omega, y[:, a]).resampled(n).samples
                     for a in range(y.shape[1])], axis=1)


def _tail(y: _F, omega: float) -> float:
    return max(FourierOrbit(omega, y[:, a]).tail() for a in range(y.shape[1]))


def _peak(orbit: FourierOrbit) -> float:
    """max |θ| (rad) of a Fourier orbit: grid maximum refined by Newton on dθ/dτ = 0."""
    m = 8 * orbit.points
    tau = np.arange(m) * (TWO_PI / m)
    th = orbit.grid(m, 0)[0]
    best = 0.0
    for k in (int(np.argmax(th)), int(np.argmin(th))):
        t = float(tau[k])
        for _ in range(8):
            d = orbit.derivatives(t, 2)[:, 0]
            if d[2] == 0.0:
                break
            dt = -d[1] / d[2]
            t += dt
            if abs(dt) < 1e-14:
                break
        best = max(best, abs(float(orbit.derivatives(t, 0)[0, 0])))
    return best


def reduced_stroke(design: PivotDesign | None, params: StrokeParameters,
                   mounting: str = "drive-normal", *, spring: PadSpring | None = None,
                   quasi_static: bool = False,
                   options: IntegrationOptions | None = None,
                   guess: ReducedStroke | None = None) -> ReducedStroke:
    """Periodic steady state of the reduced-order stroke model (module docstring).

    Parameters
    ----------
    design : PivotDesign or None
        The pivot; its pad spring is tabulated with :func:`flexure.models.pad_spring`
        over ±max(30°, 1.3 × eq. 1's amplitude) (capped at 90°) unless ``spring`` is given
        (then ``design`` may be None).  Tabulate once and pass ``spring`` for sweeps.
    params : StrokeParameters
        m_r, L, L_w, b, z_max, the drive frequency, the extra axis inertia and the torque
        T(θ) (``stiffness``; e.g. :func:`~flexure.dynamics.torque_curve` of the analysis,
        as :func:`~flexure.dynamics.resonance` builds them).
    mounting : {"drive-normal", "drive-in-plane"}
    spring : PadSpring, optional
    quasi_static : bool
        Drop the parasitic motion from the inertia and wing kinematics (module docstring).
    options : IntegrationOptions, optional
        ``newton_tol`` (on the scaled coordinates), ``max_newton`` and ``samples``.
    guess : ReducedStroke, optional
        Start from this orbit (e.g. the neighbour in a sweep), at its number of points,
        instead of eq. (1)'s.
        Without one, where Newton from eq. (1)'s orbit fails, the drive amplitude is
        raised in steps (:data:`CONTINUATION` × z_max, then z_max), each solve starting
        from the last.

    Returns
    -------
    ReducedStroke

    Raises
    ------
    fem.ConvergenceError
        Newton failed, the orbit is not resolved (:data:`RESOLUTION_TOL`) with 256
        points, or eq. (1) (the reference and the start) failed; no number is returned.
    DesignError
        Bad inputs, or the orbit left the spring's tabulated range.
    """
    out = _reduced_stroke(design, params, mounting, spring=spring, quasi_static=quasi_static,
                          options=options, guess=guess)
    assert isinstance(out, ReducedStroke)
    return out


@dataclass(frozen=True, eq=False)
class _Orbit:
    """What a sweep's next solve starts from, and the stroke amplitude: the part of a
    :class:`ReducedStroke` a peak search needs (:func:`_reduced_stroke`'s ``orbit_only``).
    ``angle`` (ms,) rad, ``orbit`` (ms, 3) m, ``tilt`` (ms, 2) rad, as there."""

    angle: _F
    orbit: _F
    tilt: _F
    points: int
    stroke_amplitude: float


def _reduced_stroke(design: PivotDesign | None, params: StrokeParameters,
                    mounting: str = "drive-normal", *, spring: PadSpring | None = None,
                    quasi_static: bool = False,
                    options: IntegrationOptions | None = None,
                    guess: ReducedStroke | _Orbit | None = None,
                    chord: _Chord | None = None,
                    orbit_only: bool = False) -> ReducedStroke | _Orbit:
    """:func:`reduced_stroke`, its Newton solves starting from ``chord``'s Jacobian; with
    ``orbit_only`` (and a ``guess``), only its :class:`_Orbit` (the same numbers: eq. (1)'s
    steady state, the pad loads and the works are not computed)."""
    if not isinstance(params, StrokeParameters):
        raise DesignError(f"params must be StrokeParameters, got {params!r}", field="params")
    if not isinstance(quasi_static, bool):
        raise DesignError(f"quasi_static = {quasi_static!r} must be True or False",
                          field="quasi_static")
    mounting_directions(mounting)  # validates
    opts = options or IntegrationOptions()
    p = params.resolved()
    ideal = None if orbit_only and guess is not None and spring is not None \
        else steady_state(p, opts)
    if spring is None:
        assert ideal is not None
        if not isinstance(design, PivotDesign):
            raise DesignError("give a PivotDesign or a PadSpring", field="design")
        from flexure.models._pad_spring import pad_spring
        span = min(max(RANGE_MARGIN * ideal.amplitude, math.radians(30.0)), math.pi / 2)
        spring = pad_spring(design, span)
    elif not isinstance(spring, PadSpring):
        raise DesignError(f"spring must be a PadSpring, got {spring!r}", field="spring")
    sys = _System(p, spring, mounting, quasi_static)
    omega = sys.omega
    if guess is not None:
        if not isinstance(guess, (ReducedStroke, _Orbit)):
            raise DesignError(f"guess must be a ReducedStroke, got {guess!r}", field="guess")
        start = np.concatenate([guess.angle[:, None], guess.orbit, guess.tilt], axis=1)
        # at the guess's resolution: a neighbour's orbit needs about as many harmonics
        y = _resample(start / sys.scale, omega, max(FIRST_POINTS, guess.points))
    else:
        # start: eq. (1)'s orbit with the parasitic coordinates on the drift path
        assert ideal is not None
        theta = FourierOrbit(omega, ideal.angle).resampled(FIRST_POINTS).samples
        w0 = spring.evaluate(theta)[0]
        y = np.concatenate([theta[:, None], w0 / sys.scale[1:]], axis=1)
    total = 0
    while True:
        try:
            y, it, step = _newton(sys, y, opts, chord)
        except ConvergenceError as exc:
            if guess is not None or y.shape[0] > FIRST_POINTS:
                raise
            return _continued(p, spring, mounting, quasi_static, opts, exc)
        total += it
        tail = _tail(y, omega)
        if tail <= max(opts.newton_tol, RESOLUTION_TOL):
            break
        if y.shape[0] >= MAX_POINTS:
            raise ConvergenceError(
                f"reduced stroke model: orbit not resolved with {y.shape[0]} points "
                f"(harmonics above n/4 carry {tail:.3g}, tolerance {RESOLUTION_TOL:.3g})")
        y = _resample(y, omega, 2 * y.shape[0])
    theta_orbit = FourierOrbit(omega, y[:, 0])
    amp = _peak(theta_orbit)
    if amp > spring.max_angle:
        raise DesignError(
            f"the orbit reaches {math.degrees(amp):.4g} deg, beyond the pad spring's table "
            f"(+-{math.degrees(spring.max_angle):.4g} deg): tabulate a wider spring",
            field="spring")
    # samples and works on fine grids by FFT of the interpolant
    ms = opts.samples
    grid = np.stack([FourierOrbit(omega, y[:, a]).grid(ms, 0)[0] for a in range(6)], axis=1)
    q = grid * sys.scale
    if orbit_only:
        return _Orbit(q[:, 0].copy(), q[:, 1:4].copy(), q[:, 4:6].copy(), int(y.shape[0]), amp)
    assert ideal is not None
    th_d = FourierOrbit(omega, y[:, 0]).grid(ms, 2)
    samples = [FourierOrbit(omega, y[:, a]).grid(ms, 2) for a in range(6)]
    ys, yds, ydds = (np.stack([f[i] for f in samples], axis=1) * omega**i for i in range(3))
    force, moment = sys.pad_loads(np.arange(ms, dtype=np.float64) * (TWO_PI / ms), ys, yds,
                                  ydds)
    mw = 4 * y.shape[0]
    fine = [FourierOrbit(omega, y[:, a]).grid(mw, 2) for a in range(6)]
    yf = np.stack([f[0] for f in fine], axis=1)
    ydf = np.stack([f[1] for f in fine], axis=1) * omega
    yddf = np.stack([f[2] for f in fine], axis=1) * omega**2
    p_in, p_d = sys.powers(np.arange(mw) * (TWO_PI / mw), yf, ydf, yddf)
    period = TWO_PI / omega
    orbit = q[:, 1:4]
    wander = float(np.max(np.linalg.norm(orbit, axis=1)))
    tilt = float(np.max(np.abs(q[:, 4:6])))
    notes = []
    if tilt > TILT_LIMIT:
        notes.append(f"peak tilt {tilt:.3g} rad > {TILT_LIMIT:g} rad: the tilt kinematics are "
                     "first order")
    if wander > WANDER_LIMIT * p.arm:
        notes.append(f"peak wander {wander * 1e6:.4g} um > {WANDER_LIMIT:g} L: the spring is "
                     "quadratic about the free rotation path; check with the frame model")
    return ReducedStroke(
        model="reduced-quasi-static" if quasi_static else "reduced", mounting=mounting,
        parameters=p, frequency=p.drive_frequency, stroke_amplitude=amp,
        ideal_pivot_amplitude=ideal.amplitude,
        ideal_pivot_amplitude_error=ideal.amplitude / amp - 1.0,
        time=np.arange(ms, dtype=np.float64) * (period / ms), angle=q[:, 0].copy(),
        rate=th_d[1] * omega, acceleration=th_d[2] * omega**2, orbit=orbit.copy(),
        tilt=q[:, 4:6].copy(), peak_wander=wander, force=force, moment=moment,
        input_work=float(np.mean(p_in)) * period, dissipated_work=float(np.mean(p_d)) * period,
        residual=max(step, tail), iterations=total, points=int(y.shape[0]), spring=spring,
        note="; ".join(notes))


def reduced_pad_response(design: PivotDesign, stroke: ReducedStroke, phases: int = 32, *,
                         model_options: BeamModelOptions | None = None,
                         max_step: float | None = None) -> OperatingResponse:
    """The pivot's beam network under the reduced model's dynamic pad loads (stresses).

    The pad is massless in the reduced model, so at each instant the pivot carries the
    load of the mass and the wing (:attr:`ReducedStroke.force`, ``moment``)
    quasi-statically; :func:`~flexure.models.operating_response` at ``phases`` of the
    period (rotation prescribed, the other five pad DOFs free and loaded) gives the
    peak von Mises stress, the network's own wander (which reproduces the ROM's orbit to a
    few %, tests/dynamics/test_reduced.py) and k_t under load.

    Parameters
    ----------
    design : PivotDesign
        The pivot whose pad spring ``stroke`` used.
    stroke : ReducedStroke
    phases : int
        Phases picked evenly from the result's samples.
    model_options : BeamModelOptions, optional
        Default 4 elements per beam (as :func:`~flexure.models.pad_spring`).
    max_step : float, rad, optional
        Largest rotation increment of each phase's path from the flat sheet (default
        :class:`~flexure.models.OperatingCheckOptions`'); the equilibrium each phase
        converges to does not depend on it.

    Raises
    ------
    fem.ConvergenceError
        A phase of the beam network did not converge.
    """
    from flexure.models._operating import operating_response

    if not isinstance(stroke, ReducedStroke):
        raise DesignError(f"stroke must be a ReducedStroke, got {stroke!r}", field="stroke")
    opt = OperatingCheckOptions(phases=phases, unloaded=False)
    if max_step is not None:
        opt = replace(opt, max_step=max_step)
    return operating_response(
        design, stroke.angle, stroke.force, stroke.moment, time=stroke.time,
        options=opt,
        model_options=model_options or BeamModelOptions(elements_per_beam=4))


#: Fractions of z_max of the continuation where Newton from eq. (1)'s orbit fails.
CONTINUATION = (0.25, 0.5, 0.75)


def _continued(params: StrokeParameters, spring: PadSpring, mounting: str, quasi_static: bool,
               options: IntegrationOptions, first: ConvergenceError) -> ReducedStroke:
    """Natural-parameter continuation in the drive amplitude z_max (b held), warm-started."""
    guess: ReducedStroke | None = None
    for frac in (*CONTINUATION, 1.0):
        try:
            guess = reduced_stroke(None, replace(params, z_max=frac * params.z_max), mounting,
                                   spring=spring, quasi_static=quasi_static, options=options,
                                   guess=guess)
        except ConvergenceError as exc:
            raise ConvergenceError(
                f"{first}; the continuation in z_max failed at {frac:g} z_max: {exc}") from exc
    assert guess is not None
    return guess


def _refined_peak(fun: Callable[[float], float], x: Sequence[float] | _F,
                 y: Sequence[float] | _F, i: int, xtol: float) -> tuple[float, float]:
    """:func:`._peak_search.refine_maximum` of a resonance curve (Hz -> rad) bracketed by
    ``x[i - 1] < x[i] < x[i + 1]``: the peak's frequency and amplitude, a search that
    does not converge raised as :class:`fem.ConvergenceError` naming the bracket."""
    try:
        xm, ym, _ = refine_maximum(fun, x, y, i, xtol)
    except ValueError as exc:  # a curve that is not smooth there: no peak is given
        raise ConvergenceError(f"the resonance peak between {x[i - 1]:.6g} and "
                               f"{x[i + 1]:.6g} Hz: {exc}") from exc
    return xm, ym


@dataclass(frozen=True, eq=False)
class ReducedFrequencyResponse:
    """Stroke against drive frequency, reduced model and eq. (1) (ideal hinge), SI.

    Attributes
    ----------
    mounting : str
    frequencies : (k,) float, Hz
    stroke_amplitude, ideal_pivot_amplitude : (k,) float, rad
        Reduced model and eq. (1) at each frequency.
    peak_wander : (k,) float, m
    peak_frequency, peak_amplitude : float, Hz and rad
        Maximum of the reduced model's stroke (Brent's method between the grid
        neighbours of the largest sample, to ``xtol`` Hz).
    ideal_peak_frequency, ideal_peak_amplitude : float, Hz and rad
        The same for eq. (1).
    solutions : tuple of ReducedStroke
        At ``frequencies``.
    """

    mounting: str
    frequencies: _F
    stroke_amplitude: _F
    ideal_pivot_amplitude: _F
    peak_wander: _F
    peak_frequency: float
    peak_amplitude: float
    ideal_peak_frequency: float
    ideal_peak_amplitude: float
    solutions: tuple[ReducedStroke, ...]


def reduced_frequency_response(spring: PadSpring, params: StrokeParameters,
                               frequencies: NDArray[np.float64] | list[float],
                               mounting: str = "drive-normal", *, xtol: float = 1e-3,
                               options: IntegrationOptions | None = None
                               ) -> ReducedFrequencyResponse:
    """Sweep the drive frequency (b held, as :meth:`StrokeParameters.with_frequency`).

    Each solve starts from its neighbour's orbit; the peaks of the reduced model and of
    eq. (1) are refined by Brent's method between the neighbours of the largest sample,
    started on those three samples (:func:`._peak_search.refine_maximum`), to ``xtol``.
    ``frequencies`` (k >= 3, Hz) must be increasing and the peak must lie inside them.

    Raises
    ------
    DesignError
        Bad frequencies, or the largest stroke at an end of the sweep.
    fem.ConvergenceError
        A steady state failed, or a peak's search did not converge.
    """
    f = np.asarray(frequencies, dtype=float)
    if f.ndim != 1 or f.size < 3 or not np.all(np.isfinite(f)) or np.any(f <= 0) \
            or np.any(np.diff(f) <= 0):
        raise DesignError("frequencies must be >= 3 increasing positive values in Hz",
                          field="frequencies")
    opts = options or IntegrationOptions()
    base = params.resolved()
    sols: list[ReducedStroke] = []
    chord = _Chord()  # each solve starts from its neighbour's orbit and Jacobian
    for fi in f:
        sol = _reduced_stroke(None, base.with_frequency(float(fi)), mounting, spring=spring,
                              options=opts, guess=sols[-1] if sols else None, chord=chord)
        assert isinstance(sol, ReducedStroke)
        sols.append(sol)
    amp = np.array([s.stroke_amplitude for s in sols])
    ideal = np.array([s.ideal_pivot_amplitude for s in sols])

    def refine(values: _F, solve: Callable[[float], float]) -> tuple[float, float]:
        i = int(np.argmax(values))
        if i in (0, f.size - 1):
            raise DesignError("the largest stroke lies at an end of the sweep: widen it",
                              field="frequencies")
        return _refined_peak(solve, f, values, i, xtol)

    nearest: dict[str, ReducedStroke | _Orbit] = {"sol": sols[int(np.argmax(amp))]}

    def rom(fr: float) -> float:  # only the amplitude and the next start are needed
        s = _reduced_stroke(None, base.with_frequency(float(fr)), mounting, spring=spring,
                            options=opts, guess=nearest["sol"], chord=chord,
                            orbit_only=True)
        nearest["sol"] = s
        return s.stroke_amplitude

    def eq1(fr: float) -> float:
        return steady_state(base.with_frequency(float(fr)), opts).amplitude

    pf, pa = refine(amp, rom)
    qf, qa = refine(ideal, eq1)
    return ReducedFrequencyResponse(
        mounting=mounting, frequencies=f, stroke_amplitude=amp, ideal_pivot_amplitude=ideal,
        peak_wander=np.array([s.peak_wander for s in sols]), peak_frequency=pf,
        peak_amplitude=pa, ideal_peak_frequency=qf, ideal_peak_amplitude=qa,
        solutions=tuple(sols))
