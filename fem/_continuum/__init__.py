"""Plate (Reissner–Mindlin, Arnold–Falk triangle) and quadratic 3D-solid finite elements.

Private implementation package; public names are re-exported by :mod:`fem`.

Meshes are scikit-fem meshes (``MeshTri`` for plates, ``MeshTet``/``MeshHex`` for solids)
or ``(points, cells)`` arrays, SI units; regions are selected by integer cell tags.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from flexure.fem._lazy import lazy_exports

#: Module -> the names it exports here (imported on first use).
_EXPORTS = {
    "flexure.fem._continuum._common": ("IsotropicMaterial", "RigidRotation", "rotation_matrix"),
    "flexure.fem._continuum._convergence": (
        "DiscretisationUncertainty", "RichardsonResult", "convergence_study",
        "discretisation_uncertainty", "richardson",
    ),
    "flexure.fem._continuum._io": ("write_mesh_fields", "write_plate_result", "write_solid_result"),
    "flexure.fem._continuum._plate": ("PlateOptions", "PlateResult", "as_mesh_tri", "solve_plate"),
    "flexure.fem._continuum._solid": (
        "SolidModel", "SolidOptions", "SolidResult", "solve_solid", "von_mises"
    ),
    "flexure.fem._continuum._solid_nonlinear": (
        "NonlinearOptions", "NonlinearSolidResult", "solve_solid_nonlinear"
    ),
    "flexure.fem._continuum._solvers": (
        "SolverOptions", "available_solvers", "rigid_body_modes", "solve_spd"
    ),
}

if TYPE_CHECKING:
    from flexure.fem._continuum._common import IsotropicMaterial, RigidRotation, rotation_matrix
    from flexure.fem._continuum._convergence import (
        DiscretisationUncertainty,
        RichardsonResult,
        convergence_study,
        discretisation_uncertainty,
        richardson,
    )
    from flexure.fem._continuum._io import write_mesh_fields, write_plate_result, write_solid_result
    from flexure.fem._continuum._plate import PlateOptions, PlateResult, as_mesh_tri, solve_plate
    from flexure.fem._continuum._solid import (
        SolidModel,
        SolidOptions,
        SolidResult,
        solve_solid,
        von_mises,
    )
    from flexure.fem._continuum._solid_nonlinear import (
        NonlinearOptions,
        NonlinearSolidResult,
        solve_solid_nonlinear,
    )
    from flexure.fem._continuum._solvers import (
        SolverOptions,
        available_solvers,
        rigid_body_modes,
        solve_spd,
    )
else:
    __all__, __getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
