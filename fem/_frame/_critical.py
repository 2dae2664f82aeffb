"""Critical load factor of the nonlinear equilibrium path (prebuckling deformation included).

Updated linearised buckling (K.-J. Bathe, *Finite Element Procedures*, 2nd ed. 2014,
§6.8.2: the linearised buckling analysis, repeated at load levels closer to the
critical one): starting from the estimate of :func:`frame_buckling` on the base state,
the nonlinear equilibrium under ``lambda_k`` times the reference load is solved, the
perturbation factor ``d_k`` of :func:`frame_buckling` on that state is added,
``lambda_{k+1} = lambda_k + d_k``, until ``d_k <= rtol lambda_k``. At a critical point
the lowest eigenvalue of the consistent tangent reaches zero, so ``d_k -> 0`` and the
iteration converges to it (near-linearly for a bifurcation). A trial factor at which the
path cannot be followed (no convergence) or whose tangent is no longer positive
definite lies past the critical point: the step is halved from the last stable factor.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flexure.fem._errors import ConvergenceError, ModelError
from flexure.fem._frame._buckling import _NO_FACTOR, _buckle
from flexure.fem._frame._model import FrameLoadCase, FrameModel
from flexure.fem._frame._nonlinear import FrameNewtonOptions, FrameState, solve_frame_nonlinear

__all__ = ["FrameCriticalLoad", "frame_critical_load"]

_F = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class FrameCriticalLoad:
    """Result of :func:`frame_critical_load`.

    Attributes
    ----------
    load_factor : float
        Critical factor on the reference load (nonlinear path, within ``rtol``).
    linear_estimate : float
        The first estimate (perturbation of the base state, :func:`frame_buckling`).
    mode : (n, 6) float, m and rad
        Buckling mode at the last stable state (largest translation 1).
    state : FrameState
        The last converged, stable state (at a factor within ``rtol`` below
        ``load_factor``).
    iterations : int
        Nonlinear solves used.
    """

    load_factor: float
    linear_estimate: float
    mode: _F
    state: FrameState
    iterations: int


def _combined(base: FrameLoadCase | None, ref: FrameLoadCase, lam: float) -> FrameLoadCase:
    pre = np.zeros_like(ref.prescribed) if base is None else base.prescribed
    frc = np.zeros_like(ref.forces) if base is None else base.forces
    return FrameLoadCase(ref.fixed, pre + lam * ref.prescribed, frc + lam * ref.forces)


def frame_critical_load(
    model: FrameModel,
    loads: FrameLoadCase,
    *,
    state_loads: FrameLoadCase | None = None,
    n_steps: int = 10,
    rtol: float = 1e-3,
    max_factor: float = 1e6,
    max_iterations: int = 40,
    options: FrameNewtonOptions | None = None,
) -> FrameCriticalLoad:
    """Lowest critical factor ``lambda`` of the path under ``state_loads + lambda loads``.

    Parameters
    ----------
    model : FrameModel
    loads : FrameLoadCase
        Supports and the reference load (forces, moments, prescribed values).
    state_loads : FrameLoadCase, optional
        A base load applied in full together with the reference (e.g. a prescribed
        rotation); same fixed DOFs. Each equilibrium is solved proportionally from the
        undeformed state (``n_steps`` increments), which for an elastic structure is the
        state reached by any loading path that passes no critical point.
    n_steps : int
        Increments of each nonlinear solve.
    rtol : float
        Relative tolerance on the critical factor (the last perturbation step).
    max_factor : float
        Give up (ConvergenceError) when the factor exceeds this.
    max_iterations : int
        Nonlinear solves before giving up.
    options : FrameNewtonOptions, optional

    Returns
    -------
    FrameCriticalLoad

    Raises
    ------
    ModelError
        Bad inputs, the base state is not stable, or the reference load does not
        destabilise the base state (no positive linear estimate).
    ConvergenceError
        No critical point found within ``max_iterations`` or below ``max_factor``
        (``last_converged``: the largest factor verified stable), e.g. a load under which
        the structure keeps stiffening.
    """
    if not (0.0 < rtol < 0.5):
        raise ModelError(f"rtol must be in (0, 0.5), got {rtol}")
    if state_loads is not None and not np.array_equal(state_loads.fixed, loads.fixed):
        raise ModelError("loads and state_loads must fix the same DOFs")
    base_state = None
    if state_loads is not None:
        base_state = solve_frame_nonlinear(
            model, state_loads, n_steps=n_steps, options=options
        ).steps[-1]
    first = _buckle(model, loads, 1, base_state, state_loads, 600)
    if first is None:
        raise ModelError(_NO_FACTOR)
    estimate = float(first.load_factors[0])
    lam_ok, mode = 0.0, first.modes[0]
    good_state = base_state
    lam = estimate
    for it in range(1, max_iterations + 1):
        combined = _combined(state_loads, loads, lam)
        try:
            state = solve_frame_nonlinear(model, combined, n_steps=n_steps, options=options)
            res = _buckle(model, loads, 1, state.steps[-1], combined, 600)
        except (ConvergenceError, ModelError):
            res, state = None, None
            stable = False
        else:
            stable = True
        if not stable:  # past the critical point: halve the step from the last stable factor
            if lam - lam_ok <= rtol * lam:
                break
            lam = lam_ok + 0.5 * (lam - lam_ok)
            continue
        assert state is not None
        if res is None:
            raise ConvergenceError(
                f"no critical point: at factor {lam:.6g} the reference load no longer "
                "destabilises the structure",
                last_converged=lam,
            )
        lam_ok, good_state, mode = lam, state.steps[-1], res.modes[0]
        step = float(res.load_factors[0])
        if step <= rtol * lam:
            return FrameCriticalLoad(lam + step, estimate, mode, good_state, it)
        lam = lam + step
        if lam > max_factor:
            raise ConvergenceError(
                f"no critical point below factor {max_factor:.6g}", last_converged=lam_ok
            )
    else:
        raise ConvergenceError(
            f"no critical point within {max_iterations} nonlinear solves", last_converged=lam_ok
        )
    if good_state is None:
        raise ConvergenceError(
            "the path cannot be followed even at a small fraction of the first estimate",
            last_converged=0.0,
        )
    # Bracketed: stable at lam_ok, unstable (or unreachable) at lam within rtol.
    return FrameCriticalLoad(0.5 * (lam_ok + lam), estimate, mode, good_state, it)
