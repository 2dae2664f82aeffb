"""The pivot as a nonlinear 6-DOF spring at its output pad, tabulated along the stroke.

The beam network of the pivot (:func:`~flexure.models.build_beam_model`, base clamped)
is turned to each angle θ_k of a table by prescribing the pad's rotation about the axis
(global x), with the five other pad DOFs free and unloaded -- the *free rotation path*
of :func:`~flexure.models.operating_response` with zero loads.  At each angle it gives

* the pad's kinematic drift w₀(θ) = (u_x, u_y, u_z, φ_y, φ_z): the displacement of the
  pad's reference point (m) and its tilts (rad, the y, z components of
  ``log(R Rx(θ)ᵀ)``) -- the axis wander of an unloaded pivot;
* the moment about the axis that holds the angle, T_free(θ) (N·m);
* the condensed 6×6 tangent S(θ) of the pad at that state (global axes, spins;
  :func:`fem.frame_condensed_stiffness`), symmetrised.

The table angles are the Chebyshev–Lobatto points θ_k = θ_max cos(πk/(N−1)) and the
tables are interpolated by the polynomial through them (Trefethen, *Approximation Theory
and Approximation Practice*, SIAM 2013, ch. 2-8: for a smooth function the interpolant
converges geometrically in N, and it is infinitely smooth, so a harmonic-balance orbit
through it keeps a geometrically decaying spectrum).

The spring's potential to second order in the parasitic coordinates w about the free
path is V(θ, w) = V₀(θ) + ½ δᵀ K(θ) δ, δ = w − w₀(θ), with K the 5×5 block of S on
(u_x, u_y, u_z, ω_y, ω_z).  It is consistent with the tangent: along the free path the
parasitic forces vanish, so (implicit-function theorem) S_wθ = −K dw₀/dθ, which
:meth:`PadSpring.consistency` measures.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
from numpy.polynomial import chebyshev as cheb
from numpy.typing import ArrayLike, NDArray

from flexure import fem
from flexure._errors import DesignError
from flexure._validate import check_int
from flexure.design._pivots import PivotDesign
from flexure.models._operating import OperatingCheckOptions, operating_response
from flexure.models._options import BeamModelOptions

__all__ = ["PARASITIC_DOFS", "PadSpring", "pad_spring"]

_F = NDArray[np.float64]

#: Indices of the parasitic coordinates (u_x, u_y, u_z, φ_y, φ_z) in the pad's six DOFs.
PARASITIC_DOFS = (0, 1, 2, 4, 5)


@dataclass(frozen=True, eq=False)
class PadSpring:
    """The output pad's nonlinear spring along the stroke (module docstring), SI.

    Pivot frame: x = rotation axis, y in the sheet, z = sheet normal; the pad's
    reference point lies on the axis.

    Attributes
    ----------
    angles : (N,) float, rad
        Chebyshev–Lobatto table angles over [−max_angle, max_angle] (descending).
    torque : (N,) float, N·m
        T_free(θ_k): axis moment along the free rotation path.
    drift : (N, 5) float, m and rad
        w₀(θ_k) = (u_x, u_y, u_z, φ_y, φ_z).
    stiffness : (N, 6, 6) float
        Symmetrised condensed pad tangent S(θ_k) (blocks N/m, N/rad, N·m/m, N·m/rad).
    max_angle : float, rad
    source : str
        Where the tables come from (model and mesh).
    """

    angles: _F
    torque: _F
    drift: _F
    stiffness: _F
    max_angle: float
    source: str

    def __post_init__(self) -> None:
        n = self.angles.shape[0] if self.angles.ndim == 1 else -1
        if n < 2 or self.torque.shape != (n,) or self.drift.shape != (n, 5) \
                or self.stiffness.shape != (n, 6, 6):
            raise DesignError("PadSpring tables must be angles (N,), torque (N,), "
                              "drift (N, 5), stiffness (N, 6, 6), N >= 2", field="angles")
        x = self.angles / self.max_angle
        lobatto = np.cos(np.pi * np.arange(n) / (n - 1))
        if not np.allclose(x, lobatto, atol=1e-12):
            raise DesignError("PadSpring angles must be the Chebyshev-Lobatto points "
                              "max_angle cos(pi k / (N - 1))", field="angles")

    @property
    def parasitic_stiffness(self) -> _F:
        """(N, 5, 5) float: K(θ_k), the block of :attr:`stiffness` on (u_x, u_y, u_z, φ_y, φ_z)."""
        i = np.array(PARASITIC_DOFS)
        return np.asarray(self.stiffness[:, i[:, None], i[None, :]], dtype=float)

    @cached_property
    def _coefficients(self) -> _F:
        """(N, 60) float: the Chebyshev coefficients of w₀, dw₀/dθ, K and dK/dθ, side by
        side (the derivatives' last row zero)."""
        x = self.angles / self.max_angle
        deg = x.size - 1
        c_w = cheb.chebfit(x, self.drift, deg)                        # (N, 5)
        c_k = cheb.chebfit(x, self.parasitic_stiffness.reshape(x.size, 25), deg)  # (N, 25)
        scale = 1.0 / self.max_angle
        out = np.zeros((x.size, 60))
        out[:, :5] = c_w
        out[:-1, 5:10] = cheb.chebder(c_w) * scale
        out[:, 10:35] = c_k
        out[:-1, 35:] = cheb.chebder(c_k) * scale
        return out

    def evaluate(self, theta: ArrayLike) -> tuple[_F, _F, _F, _F]:
        """w₀, dw₀/dθ, K, dK/dθ at angles ``theta`` (any shape s), by the Chebyshev interpolant.

        Returns arrays of shapes s+(5,) (m, rad), s+(5,) (m/rad, 1), s+(5, 5), s+(5, 5)
        (stiffness units, per rad).  Beyond ±max_angle the polynomial is extrapolated:
        callers check that their angles stay in range.  The series are summed as one
        product of the Chebyshev polynomials T_j(θ / max_angle) (three-term recurrence)
        with the coefficients, for the four quantities at once.
        """
        th = np.asarray(theta, dtype=float)
        x = th.ravel() / self.max_angle
        c = self._coefficients
        basis = np.empty((x.size, c.shape[0]))
        basis[:, 0] = 1.0
        if c.shape[0] > 1:
            basis[:, 1] = x
        for j in range(2, c.shape[0]):
            basis[:, j] = 2.0 * x * basis[:, j - 1] - basis[:, j - 2]
        v = basis @ c
        s = th.shape
        return (v[:, :5].reshape(*s, 5), v[:, 5:10].reshape(*s, 5),
                v[:, 10:35].reshape(*s, 5, 5), v[:, 35:].reshape(*s, 5, 5))

    @classmethod
    def uniform(cls, stiffness: ArrayLike, max_angle: float = math.pi / 2,
                torque_stiffness: float = 0.0) -> PadSpring:
        """A spring with the same 6×6 tangent ``stiffness`` at every angle and no drift.

        For linear studies and tests; ``torque`` is ``torque_stiffness`` · θ (the dynamics
        take T(θ) from the stroke parameters, not from here).
        """
        s = np.asarray(stiffness, dtype=float)
        if s.shape != (6, 6) or not np.all(np.isfinite(s)):
            raise DesignError("stiffness must be a finite (6, 6) array", field="stiffness")
        angles = float(max_angle) * np.cos(np.pi * np.arange(3) / 2)
        angles[1] = 0.0
        return cls(angles=angles, torque=torque_stiffness * angles, drift=np.zeros((3, 5)),
                   stiffness=np.repeat(0.5 * (s + s.T)[None], 3, axis=0),
                   max_angle=float(max_angle), source="uniform (given tangent)")

    def rigid(self, factor: float = 1e6) -> PadSpring:
        """A rigid-hinge limit: the axis held fixed (no drift), parasitic stiffness × ``factor``.

        The cross terms S_θw are dropped with the drift (they are −K dw₀/dθ on the free
        path); the axis torque is kept.
        """
        if not (isinstance(factor, (int, float)) and math.isfinite(factor) and factor >= 1.0):
            raise DesignError(f"factor = {factor!r} must be a finite number >= 1",
                              field="factor")
        s = self.stiffness * factor
        s[:, 3, :] = 0.0
        s[:, :, 3] = 0.0
        s[:, 3, 3] = self.stiffness[:, 3, 3]
        return replace(self, drift=np.zeros_like(self.drift), stiffness=s,
                       source=f"{self.source}; rigid hinge (parasitic x {factor:g}, no drift)")

    def consistency(self) -> float:
        """max_k |S_wθ + K dw₀/dθ| / max_k |S_wθ|: how well the tables obey S_wθ = −K w₀'.

        0 for exact tables; the error of the interpolated drift derivative otherwise.
        """
        i = np.array(PARASITIC_DOFS)
        s_wt = self.stiffness[:, i, 3]
        _, dw0, k, _ = self.evaluate(self.angles)
        r = s_wt + np.einsum("kab,kb->ka", k, dw0)
        # translations (N/rad) and tilts (N·m/rad) compared in N/rad over the arm 1 mm
        w = np.array([1.0, 1.0, 1.0, 1e3, 1e3])
        den = float(np.max(np.abs(s_wt * w)))
        return float(np.max(np.abs(r * w))) / den if den > 0 else float(np.max(np.abs(r * w)))


#: Every table angle in one increment (Newton halves one that does not converge), to
#: tolerances 1e-12 instead of 1e-9: from one increment the default tolerances leave the
#: drift 1e-6 of its largest value from the converged table, these 9e-11, as close as
#: 15-degree increments at the default tolerances come (6e-11), in 0.4 x their time
#: (the paper's pivot to 90 deg; bench/RESULTS.md, "Session 18").
_TABLE_OPTIONS = OperatingCheckOptions(
    phases=None, unloaded=False, max_step=math.pi / 2,
    newton=fem.FrameNewtonOptions(force_tol=1e-12, disp_tol=1e-12))
#: Where those do not converge (a residual floor above them): 15-degree increments.
_FALLBACK_OPTIONS = OperatingCheckOptions(phases=None, unloaded=False)


def pad_spring(design: PivotDesign, max_angle: float = math.radians(70.0), points: int = 13,
               *, model_options: BeamModelOptions | None = None) -> PadSpring:
    """Tabulate the output pad's spring of ``design`` along the free rotation path.

    Parameters
    ----------
    design : PivotDesign
        A design whose rotation axis is x (every layout's).
    max_angle : float, rad
        Table range ±max_angle, in (0, π/2] (default 70°: beyond the paper's ±60°).
    points : int
        Number N of Chebyshev–Lobatto angles, 3..33 (default 13).
    model_options : BeamModelOptions, optional
        Mesh of the beam network (default 4 elements per beam, which agrees with 8 and 16
        to the printed digits on the pad loads, bench/RESULTS.md "operating loads").

    Returns
    -------
    PadSpring

    Raises
    ------
    fem.ConvergenceError
        The beam network did not converge at a table angle.
    """
    if (isinstance(max_angle, bool) or not isinstance(max_angle, (int, float))
            or not 0.0 < max_angle <= math.pi / 2):
        raise DesignError(f"max_angle = {max_angle!r} rad is outside (0, pi/2]",
                          field="max_angle")
    check_int("points", points, minimum=3, maximum=33)
    mopt = model_options or BeamModelOptions(elements_per_beam=4)
    angles = float(max_angle) * np.cos(np.pi * np.arange(points) / (points - 1))
    angles[np.abs(angles) < 1e-15 * max_angle] = 0.0
    zero = np.zeros((points, 3))
    try:
        res = operating_response(design, angles, zero, zero, options=_TABLE_OPTIONS,
                                 model_options=mopt)
    except fem.ConvergenceError:
        res = operating_response(design, angles, zero, zero, options=_FALLBACK_OPTIONS,
                                 model_options=mopt)
    drift = np.concatenate([res.pad_displacement, res.pad_rotation[:, 1:]], axis=1)
    s = 0.5 * (res.pad_stiffness + np.transpose(res.pad_stiffness, (0, 2, 1)))
    return PadSpring(angles=angles, torque=res.axis_torque.copy(), drift=drift, stiffness=s,
                     max_angle=float(max_angle),
                     source=f"beam network, {mopt.elements_per_beam} elements per beam, "
                            f"free rotation path at {points} Chebyshev angles")
