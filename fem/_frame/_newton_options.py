"""The settings of the frame's Newton-Raphson path (:func:`.solve_frame_nonlinear`), in a
module of their own: the options of a model carry them without importing the solver."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

__all__ = ["FrameNewtonOptions"]


@dataclass(frozen=True)
class FrameNewtonOptions:
    """Newton-Raphson and step-control settings.

    Parameters
    ----------
    force_tol : float
        Relative residual tolerance (see module docstring).
    disp_tol : float
        Tolerance on the Newton correction from the accepted state, translations relative
        to the model size, rotations in rad.
    max_iterations : int
        Newton iterations per (sub)step before the step is cut.
    min_step : float
        Smallest load-factor increment tried before giving up.
    predictor : {"secant", "tangent", "none"}
        Starting guess of each increment: ``"tangent"`` (default) solves with the converged
        tangent and the prescribed increments, then places the translations by the finite
        rotations of the element chords (without it, each chord turned by ``w`` is stretched
        by ``|w|^2/2``: on axially stiff flexure networks with rigid bodies, Newton from that
        guess diverges at 10 deg steps; with it, 60 deg take one step of a few iterations);
        ``"secant"`` repeats the previous converged increment of each node, turned by that
        node's rotation increment (exact for rigid rotation about a fixed axis; linearised
        tangent for the first increment; in practice it needs more iterations on flexure
        networks); ``"none"`` moves only the prescribed DOFs.
    """

    force_tol: float = 1e-9
    disp_tol: float = 1e-9
    max_iterations: int = 25
    min_step: float = 1e-6
    predictor: Literal["secant", "tangent", "none"] = "tangent"
