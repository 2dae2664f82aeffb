"""Plate (Reissner–Mindlin, Arnold–Falk triangle) and quadratic 3D-solid finite elements.

Private implementation package; public names are re-exported by :mod:`fem`.

Meshes are scikit-fem meshes (``MeshTri`` for plates, ``MeshTet``/``MeshHex`` for solids)
or ``(points, cells)`` arrays, SI units; regions are selected by integer cell tags.
"""

from __future__ import annotations

from flexure.fem._continuum._common import IsotropicMaterial, RigidRotation, rotation_matrix
from flexure.fem._continuum._convergence import RichardsonResult, convergence_study, richardson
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

__all__ = [
    "IsotropicMaterial",
    "NonlinearOptions",
    "NonlinearSolidResult",
    "PlateOptions",
    "PlateResult",
    "RichardsonResult",
    "RigidRotation",
    "SolidModel",
    "SolidOptions",
    "SolidResult",
    "SolverOptions",
    "as_mesh_tri",
    "available_solvers",
    "convergence_study",
    "richardson",
    "rigid_body_modes",
    "rotation_matrix",
    "solve_plate",
    "solve_solid",
    "solve_solid_nonlinear",
    "solve_spd",
    "von_mises",
    "write_mesh_fields",
    "write_plate_result",
    "write_solid_result",
]
