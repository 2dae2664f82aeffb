"""Generic finite-element solvers on arrays and meshes.

``fem`` knows nothing of pivots: it takes nodes, elements, sections,
materials, supports and loads (beam networks), or scikit-fem meshes (plates
and solids), and returns displacements, reactions, stresses and modes.
All quantities are SI (m, N, Pa, kg, rad, s).

Beam networks (:mod:`fem._frame`)
    3D frame elements (6 DOF per node), linear and co-rotational
    geometrically nonlinear statics, stress recovery, modal analysis and buckling.
Plates and solids (:mod:`fem._continuum`)
    Reissner-Mindlin plates and quadratic solids on scikit-fem.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from flexure.fem._lazy import lazy_exports

if TYPE_CHECKING:
    from flexure.fem._continuum import *  # noqa: F403
    from flexure.fem._errors import ConvergenceError, ModelError, SingularMatrixError
    from flexure.fem._frame import *  # noqa: F403
else:
    from flexure.fem import _continuum, _frame  # their own lazy exports: cheap

    #: Module -> the names it exports here (imported on first use).
    _EXPORTS = {
        "flexure.fem._errors": ("ConvergenceError", "ModelError", "SingularMatrixError"),
        "flexure.fem._frame": _frame.__all__,
        "flexure.fem._continuum": _continuum.__all__,
    }
    __all__, __getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
