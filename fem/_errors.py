"""Exceptions of the finite-element solvers."""

from __future__ import annotations

__all__ = ["ConvergenceError", "ModelError", "SingularMatrixError"]


class ModelError(ValueError):
    """The finite-element model is inconsistent (bad shapes, singular supports, ...)."""


class SingularMatrixError(ModelError):
    """A stiffness matrix is singular to working precision (a mechanism, missing supports,
    or a tangent that has lost definiteness at a limit point on a nonlinear path)."""


class ConvergenceError(RuntimeError):
    """A nonlinear or iterative solve did not converge; no result is returned.

    Attributes
    ----------
    last_converged : float or None
        The last load (or displacement) factor that did converge, if any.
    """

    def __init__(self, message: str, *, last_converged: float | None = None) -> None:
        super().__init__(message)
        self.last_converged = last_converged
