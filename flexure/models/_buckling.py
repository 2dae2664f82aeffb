"""Buckling load factor of a pivot under a load on its output pad.

The pivot's beam network (:func:`~flexure.models.build_beam_model`) has its base pads
clamped and its output pad turned to the stroke angle about the fixed axis: the pad's
rotation component about the axis is held (the drive and the inertia of the resonant
mass supply that torque), its three translations and two other rotations are free. The
pad's reference node (on the axis) then carries a dead force and moment. The critical
factor on that load comes from :func:`flexure.fem.frame_buckling`:

* at ``angle = 0`` with linear prebuckling from the flat, unstressed pivot;
* otherwise as a perturbation of the nonlinear equilibrium turned to ``angle`` (no load):
  the tangent there, pre-stress included, plus the geometric stiffness of the load's
  linearised increment.

In both cases the deformation the load itself causes before buckling is neglected.
That is the classical linear estimate; a flexure pivot is compliant enough for the
difference to matter (the paper's pivot under an in-plane pad force: the nonlinear
critical factor is 12 % above the linear one at 0 deg, and at 60 deg the path stiffens
past 5 times the linear estimate). ``method="nonlinear"`` follows the nonlinear path under
the turn and ``lambda`` times the load together (:func:`flexure.fem.frame_critical_load`)
to the factor where its consistent tangent loses positive definiteness.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexure import fem
from flexure._errors import DesignError
from flexure.design._pivots import PivotDesign
from flexure.models._beam import _axis_frame
from flexure.models._beam_model import BeamModel, build_beam_model
from flexure.models._options import BeamModelOptions

__all__ = ["PivotBuckling", "pivot_buckling"]

_F = NDArray[np.float64]

#: ``"nonlinear"`` gives up above this factor on the load (ConvergenceError): far beyond
#: any stress the material takes.
_MAX_FACTOR = 1e3


@dataclass(frozen=True, eq=False)
class PivotBuckling:
    """Result of :func:`pivot_buckling`.

    Attributes
    ----------
    load_factors : (k,) float
        Lowest critical factors on the given pad load, ascending (> 0).
    modes : (k, n, 6) float, m and rad
        Buckling modes on the nodes of ``beam_model.model`` (global axes), scaled to a
        largest translation of 1.
    angle : float, rad
        Stroke angle of the output pad.
    method : {"linear", "nonlinear"}
        ``"linear"``: the eigenvalue estimate (several factors); ``"nonlinear"``: the
        critical factor of the nonlinear path (one factor, its mode at the last stable
        state).
    linear_estimate : float
        The eigenvalue estimate of the lowest factor (equal to ``load_factors[0]`` for
        ``"linear"``).
    critical_peak_von_mises : float or None, Pa
        ``"nonlinear"``: the peak von Mises stress (element ends and mid-points) at the
        last stable state, just below the critical factor -- above the material's yield
        strength the elastic critical factor is not reached in practice. None for
        ``"linear"``.
    pad_force : (3,) float, N
        The load's force, global axes (as applied).
    pad_moment : (3,) float, N m
        The load's moment about the axis point, global axes (as applied).
    beam_model : BeamModel
        The frame model the modes belong to.
    """

    load_factors: _F
    modes: _F
    angle: float
    method: str
    linear_estimate: float
    critical_peak_von_mises: float | None
    pad_force: _F
    pad_moment: _F
    beam_model: BeamModel

    @property
    def load_factor(self) -> float:
        """The lowest critical factor (the buckling margin of the load)."""
        return float(self.load_factors[0])


def _vector3(name: str, value: ArrayLike) -> _F:
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise DesignError(f"{name} must be 3 numbers, got {value!r}", field=name) from None
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise DesignError(f"{name} must be 3 finite numbers, got {value!r}", field=name)
    return v


def pivot_buckling(
    design: PivotDesign,
    pad_force_N: ArrayLike,
    pad_moment_N_m: ArrayLike,
    angle: float = 0.0,
    *,
    frame: Literal["pivot", "pad"] = "pivot",
    method: Literal["linear", "nonlinear"] = "linear",
    n_modes: int = 3,
    rtol: float = 1e-3,
    model_options: BeamModelOptions | None = None,
    newton: fem.FrameNewtonOptions | None = None,
) -> PivotBuckling:
    """Critical factor on a force and moment applied to the output pad at a stroke angle.

    Parameters
    ----------
    design : PivotDesign
    pad_force_N : (3,) float, N
        Force on the output pad, applied at its reference node on the rotation axis.
    pad_moment_N_m : (3,) float, N m
        Moment on the output pad about that point. Its component along the axis is taken
        by the held stroke rotation and has no effect.
    angle : float, rad
        Stroke angle (rotation of the output pad about the axis), in [-2 pi, 2 pi].
    frame : {"pivot", "pad"}
        Axes of the components: ``"pivot"`` the fixed pivot frame (columns: the axis,
        the in-plane normal ``z x axis``, their cross product; for the built-in designs
        the global x, y, z), ``"pad"`` the same frame turned with the pad by ``angle``.
    method : {"linear", "nonlinear"}
        Eigenvalue estimate about the unloaded, turned pivot, or the critical factor of
        the nonlinear path (see the module docstring; one factor, about 5-20 nonlinear
        solves).
    n_modes : int
        Number of critical factors wanted (1 to 50; ``"linear"`` only).
    rtol : float
        Relative tolerance of the ``"nonlinear"`` factor, in [1e-6, 0.1].
    model_options : BeamModelOptions, optional
        Discretisation of the beam network.
    newton : fem.FrameNewtonOptions, optional
        Tolerances of the nonlinear path to ``angle``.

    Returns
    -------
    PivotBuckling

    Raises
    ------
    DesignError
        Bad arguments (named by ``field``).
    fem.ModelError
        No positive critical factor (the load does not destabilise the pivot) or the
        turned pivot is already unstable.
    fem.ConvergenceError
        The nonlinear path to ``angle`` or the eigensolver did not converge; for
        ``"nonlinear"`` also when no critical point is found below 1000 times the load
        (the pivot keeps stiffening under it: ``last_converged`` is the largest factor
        verified stable).
    """
    f_in = _vector3("pad_force_N", pad_force_N)
    m_in = _vector3("pad_moment_N_m", pad_moment_N_m)
    if (
        isinstance(angle, bool)
        or not isinstance(angle, (int, float))
        or not (math.isfinite(angle) and abs(angle) <= 2 * math.pi)
    ):
        raise DesignError(
            f"angle = {angle!r} must be a finite number in [-2 pi, 2 pi] rad", field="angle"
        )
    if frame not in ("pivot", "pad"):
        raise DesignError(f"frame = {frame!r} must be 'pivot' or 'pad'", field="frame")
    if method not in ("linear", "nonlinear"):
        raise DesignError(f"method = {method!r} must be 'linear' or 'nonlinear'", field="method")
    if isinstance(rtol, bool) or not isinstance(rtol, (int, float)) or not 1e-6 <= rtol <= 0.1:
        raise DesignError(f"rtol = {rtol!r} must be a number in [1e-6, 0.1]", field="rtol")
    if isinstance(n_modes, bool) or not isinstance(n_modes, int) or not 1 <= n_modes <= 50:
        raise DesignError(f"n_modes = {n_modes!r} must be an integer in [1, 50]", field="n_modes")
    bm = build_beam_model(design, model_options)
    m, out, a = bm.model, bm.output_node, bm.axis_direction
    q = _axis_frame(a)
    if frame == "pad":
        q = fem.rotvec_to_matrix(angle * a) @ q
    force, moment = q @ f_in, q @ m_in
    j = int(np.argmax(np.abs(a)))
    if not np.isclose(abs(a[j]), 1.0, rtol=0.0, atol=1e-12):
        raise DesignError("the rotation axis must be a global axis", field="design")
    held = np.full(6, np.nan)
    held[3 + j] = angle * a[j]
    turn = bm.clamped_loads(prescribed={out: held})
    reference = fem.FrameLoadCase(
        turn.fixed,
        np.zeros_like(turn.prescribed),
        bm.clamped_loads(forces={out: np.concatenate([force, moment])}).forces,
    )
    n_steps = max(1, math.ceil(abs(angle) / math.radians(5.0)))
    if method == "nonlinear":
        crit = fem.frame_critical_load(
            m, reference, state_loads=None if angle == 0.0 else turn,
            n_steps=max(n_steps, 4), rtol=rtol, max_factor=_MAX_FACTOR, options=newton,
        )  # fmt: skip
        factors, modes = np.array([crit.load_factor]), crit.mode[None]
        estimate = crit.linear_estimate
        peak: float | None = float(fem.frame_stresses(m, crit.state, 3).peak_value)
    else:
        if angle == 0.0:
            res = fem.frame_buckling(m, reference, n_modes)
        else:
            path = fem.solve_frame_nonlinear(m, turn, n_steps=n_steps, options=newton)
            res = fem.frame_buckling(m, reference, n_modes, state=path.steps[-1], state_loads=turn)
        factors, modes = res.load_factors, res.modes
        estimate = float(factors[0])
        peak = None
    return PivotBuckling(
        load_factors=factors,
        modes=modes,
        angle=float(angle),
        method=method,
        linear_estimate=estimate,
        critical_peak_von_mises=peak,
        pad_force=force,
        pad_moment=moment,
        beam_model=bm,
    )
