"""Planar outlines, extrusion, meshing and file export (DXF, SVG, STL, meshes, PNG).

Generic sheet-part geometry, independent of what the part is for.

Conventions
-----------
* SI metres everywhere in the API.  (Internally manifold3d works in µm: it
  rounds boolean/offset results to ~5e-9 units.)
* The sheet lies in the xy plane; solids and volume meshes span
  ``z ∈ [−t/2, t/2]`` (mid-plane z = 0).
* Contours keep the material on their left: outer contours counter-clockwise,
  holes clockwise.  Arcs are DXF bulges: ``bulge = tan(sweep/4)``, positive
  for counter-clockwise arcs.
* Kerf: ``build_outline(..., kerf=k)`` grows the material by ``k/2``; the
  contours are then the laser path, which leaves the designed part when the
  beam removes ``k/2`` on each side.
* Region tags: 0 = ``"free"``, named regions 1, 2, ... in the order given.

Pipeline
--------
``build_outline`` → :class:`Outline` → ``extrude`` (trimesh solid) /
``mesh_outline`` (:class:`TriMesh2D`) → ``extrude_mesh`` (:class:`TetMesh`,
``to_quadratic()`` → :class:`Tet10Mesh`) / ``extrude_prisms``
(:class:`PrismMesh`), layers through the thickness uniform or graded toward the
surfaces (``layer_levels``); writers ``write_dxf``, ``write_svg``, ``write_solid``,
``write_mesh``, ``write_png`` (all atomic: ``atomic_path``, ``atomic_write_bytes``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from flexure.geometry._lazy import lazy_exports

#: Module -> the names it exports here (imported on first use).
_EXPORTS = {
    "flexure.geometry._atomic": ("atomic_path", "atomic_write_bytes"),
    "flexure.geometry._build": ("Circle", "HoleSpec", "build_outline"),
    "flexure.geometry._drawing": ("Dimension", "write_png"),
    "flexure.geometry._errors": ("GeometryError",),
    "flexure.geometry._estimate": ("MeshEstimate", "estimate_mesh", "mesh_bound"),
    "flexure.geometry._extrude": ("DEFAULT_SAGITTA", "extrude"),
    "flexure.geometry._layers": (
        "MAX_LAYERS", "MAX_LAYER_GRADING", "layer_levels", "layer_thicknesses"
    ),
    "flexure.geometry._mesh2d": ("FREE_TAG", "TriMesh2D", "mesh_outline"),
    "flexure.geometry._mesh3d": (
        "PrismMesh", "Tet10Mesh", "TetMesh", "extrude_mesh", "extrude_prisms"
    ),
    "flexure.geometry._mesh_export": ("AnyMesh", "region_arrays", "write_mesh", "write_solid"),
    "flexure.geometry._outline": ("Contour", "Outline"),
    "flexure.geometry._vector_export": ("dxf_bytes", "remember_dxf", "write_dxf", "write_svg"),
}

if TYPE_CHECKING:
    from flexure.geometry._atomic import atomic_path, atomic_write_bytes
    from flexure.geometry._build import Circle, HoleSpec, build_outline
    from flexure.geometry._drawing import Dimension, write_png
    from flexure.geometry._errors import GeometryError
    from flexure.geometry._estimate import MeshEstimate, estimate_mesh, mesh_bound
    from flexure.geometry._extrude import DEFAULT_SAGITTA, extrude
    from flexure.geometry._layers import (
        MAX_LAYER_GRADING,
        MAX_LAYERS,
        layer_levels,
        layer_thicknesses,
    )
    from flexure.geometry._mesh2d import FREE_TAG, TriMesh2D, mesh_outline
    from flexure.geometry._mesh3d import PrismMesh, Tet10Mesh, TetMesh, extrude_mesh, extrude_prisms
    from flexure.geometry._mesh_export import AnyMesh, region_arrays, write_mesh, write_solid
    from flexure.geometry._outline import Contour, Outline
    from flexure.geometry._vector_export import dxf_bytes, remember_dxf, write_dxf, write_svg
else:
    __all__, __getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
