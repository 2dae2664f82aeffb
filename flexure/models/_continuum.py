"""Shared pieces of the plate and solid pivot models: mesh preparation, symmetry, results.

Boundary conditions of both continuum models (the same as the beam model's): every
base pad is clamped and the output pad is turned as a rigid body about the design's
fixed axis (the x axis through the origin).  Both pads are therefore *fully
prescribed*, which the mesh preparation exploits twice:

* **Pads out of the unknowns and mostly out of the mesh.**  A pad cell all of whose
  nodes are prescribed and which moves rigidly has zero strain (the linearised rotation
  ``theta a x r`` has zero small strain, the exact rotation zero Green strain), so it
  carries no stress and adds nothing to the reaction torque or to the equations of the
  free nodes.  Only one ring of pad triangles, those sharing a vertex with a flexible
  triangle, is kept: it tells the solvers which interface nodes are prescribed.
* **Mirror-image branches.**  The flexible cells split into connected components that
  touch each other only through the prescribed pads, so each component is an independent
  problem.  The two branches of a two-branch :class:`~flexure.SerpentinePivot` are
  congruent by a map that commutes with rotations about the x axis (centred layout,
  beams across the axis: the reflection x -> -x; centred along the axis and the offset
  layout: the reflection in y followed by the sheet's own symmetry z -> -z, i.e. a
  half turn about the x axis), so under the same pad rotation they carry the same
  torque, also geometrically nonlinearly.  Only the branch on the positive side is
  solved and its torque doubled; the congruence of the two meshed branches is checked
  (area and mirrored centroid) before it is used.

Nodal stresses are patch averages over the cells around a node (``fem``); at the
interface nodes those include the stress-free pad cells, which would dilute the
recovered stress at the roots of the beams.  :func:`free_cell_average` undoes that
exactly: the average over the flexible cells only is the all-cell average times
``W_all / W_free`` (``W``: summed cell measures at the node), since the pad cells
contribute exactly zero.
"""

from __future__ import annotations

import math
import os
import weakref
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.sparse.csgraph import connected_components

from flexure import fem, geometry
from flexure._errors import DesignError
from flexure.design._layout import layout
from flexure.design._pivots import PivotDesign
from flexure.design._summary import outline
from flexure.io._export import default_mesh_size, fillet_refinement, mesh_regions
from flexure.models._options import ContinuumModelOptions
from flexure.models._resources import check_model_resources
from flexure.models._results import PivotAnalysis, StressField
from flexure.models._symmetry import mirror_normal

__all__ = ["FieldSource", "PivotMesh", "attach_fields", "fem_material", "field_source",
           "free_cell_average", "prepare_mesh", "safety_factors", "stress_picture",
           "write_fields"]

#: Relative tolerance of the mirror-congruence check of the two meshed branches.
SYMMETRY_RTOL = 2e-3


@dataclass(frozen=True, eq=False)
class PivotMesh:
    """The part of a pivot's sheet mesh that is solved, with its boundary tags.

    Attributes
    ----------
    tri : geometry.TriMesh2D
        Triangles of the solved part: flexible cells (tag 0) plus one ring of pad cells.
    clamped_tags : tuple of int
        Tags (in ``tri.cell_tags``) of the clamped base pads present in ``tri``.
    driven_tag : int
        Tag of the output pad.
    copies : int
        How many congruent copies of ``tri`` the pivot has (2 when one of two mirror
        branches is solved, else 1); torques and stiffnesses are multiplied by it.
    mirror : (2,) float
        Sign map of sheet coordinates from the solved branch to its copy
        (e.g. ``(-1, 1)`` for x -> -x); ``(1, 1)`` when ``copies == 1``.
    mesh_size : float, m
        Requested largest element edge.
    full_tri : geometry.TriMesh2D
        The whole sheet mesh (pads included), for pictures.
    notes : dict
        How the mesh was reduced (cells kept, symmetry check).
    """

    tri: geometry.TriMesh2D
    clamped_tags: tuple[int, ...]
    driven_tag: int
    copies: int
    mirror: NDArray[np.float64]
    mesh_size: float
    full_tri: geometry.TriMesh2D
    notes: dict[str, Any] = field(default_factory=dict)

    @property
    def is_pad(self) -> NDArray[np.bool_]:
        """(e,) bool: True for the pad cells of :attr:`tri`."""
        return np.asarray(self.tri.cell_tags != 0)


def _vertex_graph_components(tri: NDArray[np.int64], n_points: int) -> tuple[int, NDArray[Any]]:
    """Connected components of triangles linked through shared vertices: ``(count, (e,)
    label)``, labelled 0, 1, ... in the order of each component's first triangle.

    The weak components of the graph from each triangle to its three vertices (nodes
    0..e-1 the triangles, then the vertices): the same labels as the components of the
    triangles' adjacency ``I I^T`` (``I`` the triangle-vertex incidence), for a quarter
    of the work."""
    e = len(tri)
    n = e + n_points
    rows = np.repeat(np.arange(e), 3)
    graph = sp.csr_matrix((np.ones(3 * e, dtype=np.int8), (rows, tri.ravel() + e)),
                          shape=(n, n))
    _, label = connected_components(graph, directed=True, connection="weak")
    label = label[:e]  # the triangles come first: their components are numbered first
    return (int(label.max()) + 1 if e else 0), label


def _submesh(full: geometry.TriMesh2D, keep: NDArray[np.bool_]) -> geometry.TriMesh2D:
    tri = full.triangles[keep]
    used = np.unique(tri)
    new = np.full(len(full.points), -1, dtype=np.int64)
    new[used] = np.arange(len(used))
    return geometry.TriMesh2D(points=full.points[used], triangles=new[tri],
                              cell_tags=full.cell_tags[keep], tag_names=dict(full.tag_names))


def prepare_mesh(design: PivotDesign, mesh_size: float | None = None, *,
                 symmetry: bool = True, fillet_mesh_size: float | None = None,
                 refine_fillets: bool = True,
                 resources: ContinuumModelOptions | None = None) -> PivotMesh:
    """Mesh a pivot's sheet and reduce it to what has to be solved.

    Parameters
    ----------
    design : PivotDesign
    mesh_size : float, m, optional
        Largest element edge (default: a quarter of the narrowest beam or gap,
        :func:`flexure.io._export.default_mesh_size`).
    fillet_mesh_size : float, m, optional
        Element edge on the fillets, graded to ``mesh_size`` away from them
        (default :func:`flexure.io._export.default_fillet_mesh_size`).
    refine_fillets : bool
        False: a uniform mesh (``fillet_mesh_size`` ignored).
    symmetry : bool
        Solve one of two congruent branches only (when the design has them and the
        meshed branches pass the congruence check).
    resources : PlateModelOptions or SolidModelOptions, optional
        Check the analysis fits before meshing
        (:func:`flexure.models._resources.check_model_resources`).

    Returns
    -------
    PivotMesh
    """
    h = default_mesh_size(design) if mesh_size is None else float(mesh_size)
    if not (math.isfinite(h) and h > 0):
        raise DesignError(f"mesh_size = {mesh_size!r} must be a finite length > 0",
                          field="mesh_size")
    arc_edge, arc_radius = fillet_refinement(design, h, fillet_mesh_size, refine_fillets)
    lay = layout(design)  # once per mesh
    sheet = outline(design, lay=lay)
    if resources is not None:
        check_model_resources(design, resources, lay=lay, sheet=sheet)
    full = geometry.mesh_outline(sheet, h, regions=mesh_regions(lay),
                                 arc_edge=arc_edge, arc_radius_max=arc_radius)
    names = full.tag_names
    driven = names["output"]
    clamped = tuple(v for k, v in names.items() if k.startswith("base"))
    tags = full.cell_tags
    free = tags == 0
    n_pts = len(full.points)
    ncomp, label = _vertex_graph_components(full.triangles[free], n_pts)
    comp_of_cell = np.full(len(tags), -1)
    comp_of_cell[free] = label
    notes: dict[str, Any] = {"flexible_components": int(ncomp),
                             "fillet_mesh_size_m": arc_edge}
    keep_free = free.copy()
    copies, mirror = 1, np.ones(2)
    sign = mirror_normal(design) if symmetry else None
    if sign is not None and ncomp == 2:
        cent = full.centroids
        area = full.areas
        stats = []
        for c in range(2):
            sel = comp_of_cell == c
            a = float(area[sel].sum())
            stats.append((a, (cent[sel] * area[sel, None]).sum(axis=0) / a))
        axis_idx = 0 if sign[0] < 0 else 1
        first = 0 if stats[0][1][axis_idx] > 0 else 1
        (a0, c0), (a1, c1) = stats[first], stats[1 - first]
        scale = float(np.ptp(full.points, axis=0).max())
        area_dev = abs(a0 - a1) / a0
        centre_dev = float(np.linalg.norm(c0 * sign - c1)) / scale
        notes.update(symmetry_area_deviation=area_dev, symmetry_centroid_deviation=centre_dev)
        if area_dev < SYMMETRY_RTOL and centre_dev < SYMMETRY_RTOL:
            keep_free = comp_of_cell == first
            copies, mirror = 2, sign
    # One ring of pad cells around the kept flexible cells.
    touched = np.zeros(n_pts, dtype=bool)
    touched[full.triangles[keep_free].ravel()] = True
    ring = (~free) & touched[full.triangles].any(axis=1)
    sub = _submesh(full, keep_free | ring)
    present = set(np.unique(sub.cell_tags).tolist())
    if driven not in present:
        raise DesignError("the output pad does not touch the flexible part of the mesh")
    clamped_present = tuple(t for t in clamped if t in present)
    if not clamped_present:
        raise DesignError("no base pad touches the flexible part of the mesh")
    notes.update(cells_full=len(tags), cells_solved=len(sub.triangles),
                 pad_ring_cells=int(ring.sum()))
    return PivotMesh(tri=sub, clamped_tags=clamped_present, driven_tag=driven, copies=copies,
                     mirror=mirror, mesh_size=h, full_tri=full, notes=notes)


def free_cell_average(cells: NDArray[np.int64], measures: NDArray[np.float64],
                      is_pad: NDArray[np.bool_], n_nodes: int) -> NDArray[np.float64]:
    """Factor turning all-cell nodal averages into flexible-cell averages.

    Parameters
    ----------
    cells : (e, k) int
        Nodes of each cell (those the averaging used).
    measures : (e,) float
        Cell areas or volumes (the averaging weights).
    is_pad : (e,) bool
        Stress-free (rigidly moving) cells.
    n_nodes : int

    Returns
    -------
    (n_nodes,) float
        ``W_all / W_free`` at nodes touching a flexible cell, 0 at pad-only nodes.
    """
    k = cells.shape[1]
    w = np.repeat(np.abs(measures)[:, None], k, axis=1)
    w_all = np.bincount(cells.ravel(), weights=w.ravel(), minlength=n_nodes)
    w_free = np.bincount(cells[~is_pad].ravel(), weights=w[~is_pad].ravel(), minlength=n_nodes)
    out = np.zeros(n_nodes)
    ok = w_free > 0
    out[ok] = w_all[ok] / w_free[ok]
    return out


def stress_picture(pm: PivotMesh, vertex_values: NDArray[np.float64], angle: float
                   ) -> StressField:
    """Von Mises over the whole sheet for pictures, from values at ``pm.tri``'s vertices.

    The solved part is drawn with its values, its congruent copy (if any) mirrored with
    the same values, and the rest of the pads (stress-free) with zeros.

    Parameters
    ----------
    pm : PivotMesh
    vertex_values : (n,) float, Pa
        Values at the vertices of ``pm.tri``.
    angle : float, rad
    """
    pts = [pm.tri.points]
    tris = [pm.tri.triangles]
    vals = [np.asarray(vertex_values, dtype=float)]
    n = len(pm.tri.points)
    if pm.copies == 2:
        pts.append(pm.tri.points * pm.mirror)
        tris.append(pm.tri.triangles[:, ::-1] + n)
        vals.append(vals[0])
        n *= 2
    pad = pm.full_tri.cell_tags != 0
    pad_tri = pm.full_tri.triangles[pad]
    used = np.unique(pad_tri)
    new = np.full(len(pm.full_tri.points), -1, dtype=np.int64)
    new[used] = np.arange(len(used)) + n
    pts.append(pm.full_tri.points[used])
    tris.append(new[pad_tri])
    vals.append(np.zeros(len(used)))
    return StressField(angle=float(angle), values=np.concatenate(vals),
                       points=np.vstack(pts), triangles=np.vstack(tris).astype(np.int64))


def safety_factors(design: PivotDesign, peak: float) -> tuple[float | None, float | None]:
    """(yield, fatigue) safety factors: strength / peak von Mises (None if unknown)."""
    mat = design.material
    ys, fs = mat.design_yield_strength, mat.fatigue_strength
    return (None if ys is None or peak <= 0 else ys / peak,
            None if fs is None or peak <= 0 else fs / peak)


def fem_material(design: PivotDesign) -> fem.IsotropicMaterial:
    """The design's material as a :class:`fem.IsotropicMaterial`."""
    m = design.material
    return fem.IsotropicMaterial(E=m.youngs_modulus, nu=m.poissons_ratio)


# --------------------------------------------------------------------------------------
# Mesh convergence
# --------------------------------------------------------------------------------------


# --------------------------------------------------------------------------------------
# Field output
# --------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class FieldSource:
    """The fem result behind a plate or solid analysis, with what its peak was taken from.

    Attributes
    ----------
    result : fem.PlateResult, fem.SolidResult or fem.NonlinearSolidResult
        At ``details["fields_angle_rad"]`` of the analysis.
    mesh : PivotMesh or None
        The solved part of the sheet mesh (mirror, pads, the whole sheet).
    von_mises : (n,) float, Pa, or None
        The nodal von Mises the analysis took its peak from (flexible-cell averages,
        :func:`free_cell_average`; the plate's the larger of top and bottom surface),
        at ``details["fields_angle_rad"]``.
    node_factor : (n,) float or None
        The :func:`free_cell_average` factor of ``result``'s nodes.
    cell_tags : (e,) int or None
        Region tags of ``result``'s cells (the solid's tetrahedra).
    """

    result: Any
    mesh: PivotMesh | None = None
    von_mises: NDArray[np.float64] | None = None
    node_factor: NDArray[np.float64] | None = None
    cell_tags: NDArray[np.int64] | None = None


#: fem results of the plate and solid analyses, kept beside (not in) the JSON-ready
#: PivotAnalysis.details for :func:`write_fields`; dropped with the analysis.
_FIELDS: weakref.WeakKeyDictionary[PivotAnalysis, FieldSource] = weakref.WeakKeyDictionary()


def attach_fields(analysis: PivotAnalysis, result: Any, *, mesh: PivotMesh | None = None,
                  von_mises: NDArray[np.float64] | None = None,
                  node_factor: NDArray[np.float64] | None = None,
                  cell_tags: NDArray[np.int64] | None = None) -> PivotAnalysis:
    """Remember the fem result behind ``analysis`` for :func:`write_fields`; return it.

    The keywords (see :class:`FieldSource`) let
    :func:`flexure.write_pivot_fields` write the whole pivot.
    """
    _FIELDS[analysis] = FieldSource(result, mesh, von_mises, node_factor, cell_tags)
    return analysis


def field_source(analysis: PivotAnalysis) -> FieldSource | None:
    """The :class:`FieldSource` attached to ``analysis`` in this process, or None."""
    return _FIELDS.get(analysis)


def write_fields(analysis: PivotAnalysis, path: str | os.PathLike[str]) -> Path:
    """Write the plate or solid fields of an analysis for ParaView (``.vtu`` or ``.xdmf``).

    Parameters
    ----------
    analysis : PivotAnalysis
        From the plate or solid model, in this process (the fem result is kept with it).
    path : path-like
        Destination; the suffix ``.vtu`` or ``.xdmf`` selects the format.  Written
        atomically by :func:`fem.write_plate_result` / :func:`fem.write_solid_result`:
        displacement (m) and von Mises stress (Pa) at the nodes of the solved part
        (one branch when a mirror branch was not solved, see ``details["mesh"]``); the
        solid at ``details["fields_angle_rad"]``, the plate for a unit rotation (1 rad,
        linear: scale by the angle).  The raw fem result: for the whole pivot at the
        analysed angle (what ``flexure report`` writes as ``fields.vtu``) see
        :func:`flexure.write_pivot_fields`.

    Returns
    -------
    Path
    """
    src = _FIELDS.get(analysis)
    if src is None:
        raise DesignError(f"the {analysis.model} analysis carries no fields to write "
                          "(only the plate and solid models do)")
    res = src.result
    if isinstance(res, fem.PlateResult):
        return fem.write_plate_result(path, res)
    return fem.write_solid_result(path, res)
