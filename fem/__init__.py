"""Generic finite-element solvers on arrays and meshes.

``fem`` knows nothing of pivots: it takes nodes, elements, sections,
materials, supports and loads (beam networks), or scikit-fem meshes (plates
and solids), and returns displacements, reactions, stresses and modes.
All quantities are SI (m, N, Pa, kg, rad, s).

Beam networks
    3D frame elements (6 DOF per node), linear and co-rotational
    geometrically nonlinear statics, stress recovery and modal analysis.
Plates and solids
    Reissner-Mindlin plates and quadratic solids on scikit-fem.
"""

from __future__ import annotations

from fem._errors import ConvergenceError, ModelError

__all__ = ["ConvergenceError", "ModelError"]
