"""3D submodel of a critical fillet, driven on its cut boundary by a global solid solution.

The peak stress of a pivot sits at a few fillets, but a solid refined there in-plane and
through the thickness over the whole pivot does not fit in memory
(``bench/RESULTS.md``).  The submodel (cut-boundary displacement method; e.g. Cormier,
Smallwood, Sinclair & Meda, Int. J. Numer. Meth. Eng. 46 (1999) 889) solves only a disc
of the sheet around the fillet:

* the sheet is meshed again with the fillets refined to ``fillet_mesh_size`` (in 2D,
  cheap), the triangles whose centroid lies within ``radius`` of ``centre`` are kept and
  extruded to ``layers`` layers (graded by ``layer_grading``);
* on the cut (the lateral faces of the disc that are inside the sheet) the displacement
  is the global quadratic-tetrahedron solution interpolated at the submodel's nodes;
  the pad cells in the disc move as in the global model (clamped, or the linearised
  rotation of the output pad); the rest of the outline is free;
* the linear elastic problem on the disc is solved and its peak von Mises taken at
  least ``radius / 2`` from the cut (St Venant: the cut's interpolation error decays
  away from it).

With the global model's own mesh (same fillet elements and layers) the submodel is the
global model restricted to the disc and reproduces its field exactly (uniqueness of the
Dirichlet problem): tests/flexure/test_submodel.py checks that, and the refined
submodel against the fully refined solid.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexure import fem, geometry
from flexure._errors import DesignError
from flexure.models._continuum import (
    fem_material,
    field_source,
    free_cell_average,
    prepare_mesh,
)
from flexure.models._results import PivotAnalysis
from flexure.models._solid import build_solid

__all__ = ["SubmodelResult", "solid_submodel"]


@dataclass(frozen=True, eq=False)
class SubmodelResult:
    """Peak stress of a 3D submodel.

    Attributes
    ----------
    centre : (2,) float, m
        Centre of the disc in the sheet plane.
    radius : float, m
    fillet_mesh_size : float, m
        In-plane element edge on the fillets.
    layers : int
    layer_grading : float
    dof : int
        Unknowns of the submodel (prescribed included).
    peak_von_mises : float, Pa
        Largest nodal von Mises at least ``radius / 2`` inside the cut.
    peak_location : (3,) float, m
    global_peak_von_mises : float, Pa
        The global model's peak (anywhere), for comparison.
    details : dict
        ``cut_nodes``, ``triangles``, ``wall_time_s``.
    """

    centre: NDArray[np.float64]
    radius: float
    fillet_mesh_size: float
    layers: int
    layer_grading: float
    dof: int
    peak_von_mises: float
    peak_location: NDArray[np.float64]
    global_peak_von_mises: float
    details: dict[str, Any] = field(default_factory=dict)


def _edges(tri: NDArray[np.int64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    e = np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [0, 2]]]), axis=1)
    u, count = np.unique(e, axis=0, return_counts=True)
    return u, count


def solid_submodel(global_analysis: PivotAnalysis, *,
                   centre: NDArray[np.float64] | None = None, radius: float | None = None,
                   fillet_mesh_size: float | None = None, layers: int = 8,
                   layer_grading: float = 1.0) -> SubmodelResult:
    """Solve a refined 3D submodel of the disc around ``centre``, driven by the global solid.

    Parameters
    ----------
    global_analysis : PivotAnalysis
        A *linear* solid analysis (``SolidModelOptions(nonlinear=False)``) run in this
        process (its fem result is attached).
    centre : (2,) float, m, optional
        Default: the global peak's (x, y).
    radius : float, m, optional
        Default: five fillet radii.
    fillet_mesh_size : float, m, optional
        Default: a quarter of the global model's fillet element size (or of the fillet
        radius if the global mesh was uniform).
    layers : int
        Layers through the thickness, in [1, 16] (default 8).
    layer_grading : float
        Thickest / thinnest layer (:func:`geometry.layer_levels`).

    Returns
    -------
    SubmodelResult

    Raises
    ------
    DesignError
        Not a linear solid analysis of this process, no fillets, or no cut (the disc
        holds the whole solved part).
    """
    import time

    t0 = time.perf_counter()
    a = global_analysis
    src = field_source(a)
    if a.model != "solid" or a.nonlinear or src is None or src.mesh is None:
        raise DesignError("the submodel needs a linear solid analysis run in this process "
                          "(SolidModelOptions(nonlinear=False))")
    design = a.design
    if design.fillet_radius <= 0:
        raise DesignError("the submodel refines fillets: the design has none",
                          field="fillet_radius")
    gmesh = a.details["mesh"]
    theta = float(a.details["fields_angle_rad"])
    model_g, _ = build_solid(design, src.mesh, int(gmesh["layers"]), theta,
                             layer_grading=float(gmesh.get("layer_grading", 1.0)))
    res = src.result
    if model_g.points.shape != res.points.shape or not np.allclose(model_g.points, res.points):
        raise DesignError("the global solid could not be rebuilt node for node")
    c = np.asarray(a.peak_location[:2] if centre is None else centre, dtype=float)
    rad = 5 * design.fillet_radius if radius is None else float(radius)
    f_global = gmesh.get("fillet_mesh_size_m") or design.fillet_radius
    f = float(f_global) / 4 if fillet_mesh_size is None else float(fillet_mesh_size)
    pm = prepare_mesh(design, float(gmesh["mesh_size_m"]), symmetry=src.mesh.copies == 2,
                      fillet_mesh_size=f, refine_fillets=True)
    tri = pm.tri
    keep = np.linalg.norm(tri.centroids - c, axis=1) < rad
    used = np.unique(tri.triangles[keep])
    if len(used) == 0:
        raise DesignError("the submodel disc holds no part of the solved mesh",
                          field="centre")
    new = np.full(len(tri.points), -1, dtype=np.int64)
    new[used] = np.arange(len(used))
    loc = geometry.TriMesh2D(points=tri.points[used], triangles=new[tri.triangles[keep]],
                             cell_tags=tri.cell_tags[keep], tag_names=dict(tri.tag_names))
    # Cut edges: boundary edges of the disc mesh that are interior edges of the sheet's.
    le, lcount = _edges(loc.triangles)
    ge, gcount = _edges(tri.triangles)
    interior = {(int(i), int(j)) for i, j in ge[gcount == 2]}
    lb = le[lcount == 1]
    gb = np.sort(used[lb], axis=1)
    on_cut = np.array([(int(i), int(j)) in interior for i, j in gb], dtype=bool)
    if not on_cut.any():
        raise DesignError("the submodel disc has no cut: it holds the whole solved part",
                          field="radius")
    cut_vertices = np.unique(lb[on_cut])
    tet = geometry.extrude_mesh(loc, design.thickness, layers=layers, grading=layer_grading)
    import skfem

    mesh = skfem.MeshTet(tet.points.T.copy(), tet.tets.T.copy())
    bf = mesh.boundary_facets()
    fv = mesh.facets[:, bf]
    n2 = len(loc.points)
    lateral = np.ptp(mesh.p[2, fv], axis=0) > 0
    cut_facets = bf[np.isin(fv % n2, cut_vertices).all(axis=0) & lateral]
    tags = tet.cell_tags
    present = set(np.unique(tags).tolist())
    pads = tuple(t for t in (*pm.clamped_tags, pm.driven_tag) if t in present)
    probe = fem.SolidModel(mesh, fem_material(design), cell_tags=tags,
                           clamped_facets=cut_facets)
    cut_nodes = probe.clamped_nodes
    interp = model_g.basis.probes(probe.points[cut_nodes].T)
    u_cut = np.column_stack([interp @ res.displacement[:, i] for i in range(3)])
    nodes, values = [cut_nodes], [u_cut]
    if pm.driven_tag in present:  # the output pad's linearised rotation about x
        dn = np.unique(probe.edofs[:, tags == pm.driven_tag])
        nodes.append(dn)
        values.append(theta * np.cross([1.0, 0.0, 0.0], probe.points[dn]))
    clamped = tuple(t for t in pads if t != pm.driven_tag)
    pn = np.concatenate(nodes)
    pv = np.vstack(values)
    last = np.unique(pn[::-1], return_index=True)[1]  # pads win over the interpolation
    idx = len(pn) - 1 - last
    model = fem.SolidModel(mesh, fem_material(design), cell_tags=tags,
                           clamped_regions=clamped, prescribed=(pn[idx], pv[idx]))
    sol = fem.solve_solid(model)
    cells = np.asarray(model.edofs.T)
    fix = free_cell_average(cells, np.asarray(model.volumes), tags != 0, model.nnodes)
    vm = np.asarray(sol.von_mises) * fix
    inner = np.linalg.norm(sol.points[:, :2] - c, axis=1) <= rad / 2
    if not inner.any():  # pragma: no cover - the disc's centre region is meshed
        raise DesignError("no submodel node within radius / 2 of the centre", field="radius")
    i = int(np.argmax(np.where(inner, vm, -np.inf)))
    return SubmodelResult(
        centre=c, radius=rad, fillet_mesh_size=f, layers=layers,
        layer_grading=layer_grading, dof=int(sol.ndof), peak_von_mises=float(vm[i]),
        peak_location=np.array(sol.points[i]), global_peak_von_mises=a.peak_von_mises,
        details={"cut_nodes": len(cut_nodes), "triangles": len(loc.triangles),
                 "wall_time_s": time.perf_counter() - t0})
