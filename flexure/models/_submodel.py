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
  away from it), anywhere else in the disc (the disc's centre, a coarse global
  model's peak, may be an element away from the fillet's).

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
from flexure.design._pivots import PivotDesign
from flexure.models._continuum import (
    fem_material,
    field_source,
    free_cell_average,
    prepare_mesh,
)
from flexure.models._results import PivotAnalysis
from flexure.models._solid import build_solid

__all__ = ["Disc", "PadMotion", "SubmodelDriver", "SubmodelResult", "cut_disc",
           "solid_submodel", "solve_disc", "submodel_driver", "submodel_sheet"]


@dataclass(frozen=True, eq=False)
class PadMotion:
    """A small rigid motion of the output pad: ``u(x) = displacement + rotation x (x -
    centre)`` (linearised, as the linear solid's pad rotation).

    Attributes
    ----------
    displacement : (3,) float, m
        Of the point ``centre``.
    rotation : (3,) float, rad
        Rotation vector (the stroke's turn about the x axis and any tilt).
    centre : (3,) float, m
        The reference point.
    """

    displacement: NDArray[np.float64]
    rotation: NDArray[np.float64]
    centre: NDArray[np.float64]

    def __post_init__(self) -> None:
        for name in ("displacement", "rotation", "centre"):
            v = np.asarray(getattr(self, name), dtype=float)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise DesignError(f"{name} must be 3 finite numbers, got {v!r}", field=name)
            object.__setattr__(self, name, v)

    @classmethod
    def turn(cls, theta: float) -> PadMotion:
        """The pure stroke: ``theta`` (rad) about the x axis through the origin."""
        return cls(np.zeros(3), np.array([float(theta), 0.0, 0.0]), np.zeros(3))

    def values(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Displacements (k, 3) m at ``points`` (k, 3) m."""
        x = np.asarray(points, dtype=float)
        return np.asarray(self.displacement + np.cross(self.rotation, x - self.centre),
                          dtype=float)

    def mirrored(self, q: NDArray[np.float64]) -> PadMotion:
        """The motion seen through the orthogonal map ``q`` (3, 3): the motion ``u'``
        with ``u'(q x) = q u(x)`` (a rotation vector maps as an axial vector)."""
        q = np.asarray(q, dtype=float)
        return PadMotion(q @ self.displacement, np.linalg.det(q) * (q @ self.rotation),
                         q @ self.centre)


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
        Largest nodal von Mises at least ``radius / 2`` (in the sheet plane) from the
        cut.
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


def _probes(basis: Any, x: NDArray[np.float64]) -> Any:
    """The matrix evaluating a field of ``basis`` at the points ``x`` ((3, n) m), as
    ``basis.probes(x)``, also for points just outside the mesh: a fine submodel's nodes
    on a curved edge (a fillet, a hole) lie on the true arc, up to a chord's sagitta
    outside the coarser global mesh.  Those are evaluated in the nearest element, the
    element's polynomial extended the sagitta's distance (its barycentric coordinates
    may be down to -0.25); farther points raise DesignError.

    Each point is looked for among the 12 elements of nearest centroid: memory linear
    in the points.  (scikit-fem's own finder maps every point into every candidate
    element at once, and into every element of the mesh when one point is outside it:
    3 x elements x points floats, tens of GB for a submodel's cut on a global solid.)
    The element taken is the one of those whose least barycentric coordinate is the
    largest: one that holds the point where there is one among them, so that inside the
    mesh the values are ``basis.probes``' (the field is continuous across faces)."""
    import scipy.sparse as sp

    mesh, mapping = basis.mesh, basis.mapping
    centroids = mesh.p[:, mesh.t].mean(axis=1).T
    from scipy.spatial import cKDTree

    k = min(12, mesh.t.shape[1])
    near = cKDTree(centroids).query(x.T, k)[1]  # (n, k)
    cells = np.empty(x.shape[1], dtype=np.int64)
    worst = np.empty(x.shape[1])
    for j in range(k):
        X = mapping.invF(x[:, :, None], tind=near[:, j])[:, :, 0]  # (3, n)
        lam = np.vstack([X, 1 - X.sum(axis=0)]).min(axis=0)
        better = (j == 0) | (lam > worst)
        cells[better] = near[better, j]
        worst[better] = lam[better]
    if worst.min() < -0.25:
        raise DesignError("a submodel cut node lies outside the global solid's mesh "
                          f"(barycentric {worst.min():.3g}): the disc reaches past it")
    pts = mapping.invF(x[:, :, None], tind=cells)
    phis = np.array([basis.elem.gbasis(mapping, pts, i, tind=cells)[0]
                     for i in range(basis.Nbfun)]).flatten()
    comp = int(np.prod(basis._base_tensor_order))
    rows = np.tile(np.arange(comp * x.shape[1], dtype=np.int32), basis.Nbfun)
    cols = basis.element_dofs[:, np.tile(cells, comp)].flatten()
    return sp.coo_matrix((phis, (rows, cols)), shape=(comp * x.shape[1], basis.N))


def _edges(tri: NDArray[np.int64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    e = np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [0, 2]]]), axis=1)
    u, count = np.unique(e, axis=0, return_counts=True)
    return u, count


@dataclass(frozen=True, eq=False)
class SubmodelDriver:
    """What drives submodels: a linear global solid rebuilt node for node.

    Attributes
    ----------
    analysis : PivotAnalysis or None
        The global linear solid analysis (None: a global solid built under a pad motion,
        :func:`flexure.models._submodel_study.motion_global_solid`).
    model : fem.SolidModel
        Its model, rebuilt (for interpolating its displacement at any point).
    displacement : (n, 3) float, m
        Its nodal displacement at ``theta``.
    theta : float, rad
        The output pad's rotation of the fields (about the x axis).
    mesh_size : float, m
        Its far-field in-plane element edge (the submodels' too).
    symmetry : bool
        One of two mirror branches solved (the submodels' sheet alike).
    fillet_mesh_size : float, m
        Its fillet element edge (the fillet radius if its mesh is uniform).
    design : PivotDesign
    global_peak_von_mises : float, Pa
        The global solid's peak.
    pad_motion : PadMotion
        The output pad's motion (the turn ``theta`` about the x axis, or a phase of the
        operating loads).
    """

    analysis: PivotAnalysis | None
    model: Any
    displacement: NDArray[np.float64]
    theta: float
    mesh_size: float
    symmetry: bool
    fillet_mesh_size: float
    design: PivotDesign
    global_peak_von_mises: float
    pad_motion: PadMotion


def submodel_driver(global_analysis: PivotAnalysis) -> SubmodelDriver:
    """Rebuild the global linear solid of ``global_analysis`` to drive submodels.

    Raises
    ------
    DesignError
        Not a linear solid analysis of this process, or no fillets.
    """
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
    f_global = gmesh.get("fillet_mesh_size_m") or design.fillet_radius
    return SubmodelDriver(analysis=a, model=model_g,
                          displacement=np.asarray(res.displacement, dtype=float),
                          theta=theta, mesh_size=float(gmesh["mesh_size_m"]),
                          symmetry=src.mesh.copies == 2, fillet_mesh_size=float(f_global),
                          design=design, global_peak_von_mises=a.peak_von_mises,
                          pad_motion=PadMotion.turn(theta))


def submodel_sheet(driver: SubmodelDriver, fillet_mesh_size: float,
                   mesh_size: float | None = None) -> Any:
    """The sheet meshed again with the fillets refined to ``fillet_mesh_size`` (m), the
    far field ``mesh_size`` (m; default the global model's) and the global model's
    branch (a :class:`~flexure.models._continuum.PivotMesh`: the 2D mesh every submodel
    disc of that size is cut from)."""
    h = driver.mesh_size if mesh_size is None else float(mesh_size)
    return prepare_mesh(driver.design, h, symmetry=driver.symmetry,
                        fillet_mesh_size=fillet_mesh_size, refine_fillets=True)


@dataclass(frozen=True, eq=False)
class Disc:
    """The 2D mesh of one submodel's disc, cut from a sheet mesh (:func:`cut_disc`).

    Attributes
    ----------
    centre : (2,) float, m
    radius : float, m
    mesh : geometry.TriMesh2D
        The sheet's triangles whose centroid lies within ``radius`` of ``centre``.
    cut_vertices : (k,) int
        Its vertices on the cut (edges on its boundary that are interior to the sheet).
    """

    centre: NDArray[np.float64]
    radius: float
    mesh: Any
    cut_vertices: NDArray[np.int64]

    def size(self, layers: int) -> tuple[int, int]:
        """(tetrahedra, unknowns) of its submodel with ``layers`` layers, before it is
        extruded.

        Prisms split in three tetrahedra add no interior edge, so the 10-node
        tetrahedra have ``(V + E)(2 L + 1)`` nodes for a 2D mesh of ``V`` vertices and
        ``E`` edges extruded to ``L`` layers (vertices and in-plane edges on ``L + 1``
        levels, a vertical edge per vertex and a face diagonal per edge in each layer):
        3 DOF each; and ``3 L T`` tetrahedra for ``T`` triangles.
        """
        edges, _ = _edges(self.mesh.triangles)
        return (3 * layers * len(self.mesh.triangles),
                3 * (len(self.mesh.points) + len(edges)) * (2 * layers + 1))


def cut_disc(pm: Any, centre: NDArray[np.float64], radius: float) -> Disc:
    """The disc of ``radius`` (m) around ``centre`` ((2,) m) cut from the sheet mesh ``pm``
    (:func:`submodel_sheet`).

    Raises
    ------
    DesignError
        The disc holds no triangle, or has no cut (it holds the whole solved part).
    """
    c = np.asarray(centre, dtype=float)
    tri = pm.tri
    keep = np.linalg.norm(tri.centroids - c, axis=1) < radius
    used = np.unique(tri.triangles[keep])
    if len(used) == 0:
        raise DesignError("the submodel disc holds no part of the solved mesh",
                          field="centre")
    new = np.full(len(tri.points), -1, dtype=np.int64)
    new[used] = np.arange(len(used))
    loc = geometry.TriMesh2D(points=tri.points[used], triangles=new[tri.triangles[keep]],
                             cell_tags=tri.cell_tags[keep], tag_names=dict(tri.tag_names))
    # Cut edges: boundary edges of the disc mesh that are not boundary edges of the
    # sheet's (every edge of the disc is an edge of the sheet: interior there, or not).
    le, lcount = _edges(loc.triangles)
    ge, gcount = _edges(tri.triangles)
    n = len(tri.points)
    sheet_boundary = ge[gcount == 1] @ np.array([n, 1])
    lb = le[lcount == 1]
    on_cut = ~np.isin(np.sort(used[lb], axis=1) @ np.array([n, 1]), sheet_boundary)
    if not on_cut.any():
        raise DesignError("the submodel disc has no cut: it holds the whole solved part",
                          field="radius")
    return Disc(centre=c, radius=float(radius), mesh=loc, cut_vertices=np.unique(lb[on_cut]))


def solve_disc(driver: SubmodelDriver, pm: Any, disc: Disc, fillet_mesh_size: float,
               layers: int, layer_grading: float) -> SubmodelResult:
    """The submodel of ``disc``, cut from ``pm`` (:func:`submodel_sheet` at
    ``fillet_mesh_size``), driven by ``driver``; see :func:`solid_submodel`."""
    import time

    import skfem

    t0 = time.perf_counter()
    design = driver.design
    c, radius, loc, cut_vertices = disc.centre, disc.radius, disc.mesh, disc.cut_vertices
    tet = geometry.extrude_mesh(loc, design.thickness, layers=layers, grading=layer_grading)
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
    # The cut's nodes in pad cells move with their pad (below): not interpolated, since a
    # coarse global mesh may not reach where the finer disc's pad cells do.
    in_pads = np.unique(probe.edofs[:, np.isin(tags, pads)]) if pads else np.zeros(0, int)
    cut_nodes = np.setdiff1d(probe.clamped_nodes, in_pads)
    interp = _probes(driver.model.basis, np.ascontiguousarray(probe.points[cut_nodes].T))
    u_cut = np.column_stack([interp @ driver.displacement[:, i] for i in range(3)])
    nodes, values = [cut_nodes], [u_cut]
    if pm.driven_tag in present:  # the output pad's (linearised) rigid motion
        dn = np.unique(probe.edofs[:, tags == pm.driven_tag])
        nodes.append(dn)
        values.append(driver.pad_motion.values(probe.points[dn]))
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
    from scipy.spatial import cKDTree

    cut_xy = loc.points[cut_vertices]
    inner = cKDTree(cut_xy).query(sol.points[:, :2])[0] >= radius / 2
    if not inner.any():  # pragma: no cover - a disc reaches radius / 2 inside its cut
        raise DesignError("no submodel node radius / 2 inside the cut", field="radius")
    i = int(np.argmax(np.where(inner, vm, -np.inf)))
    return SubmodelResult(
        centre=c, radius=radius, fillet_mesh_size=fillet_mesh_size, layers=layers,
        layer_grading=layer_grading, dof=int(sol.ndof), peak_von_mises=float(vm[i]),
        peak_location=np.array(sol.points[i]),
        global_peak_von_mises=driver.global_peak_von_mises,
        details={"cut_nodes": len(cut_nodes), "triangles": len(loc.triangles),
                 "wall_time_s": time.perf_counter() - t0})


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
    driver = submodel_driver(global_analysis)
    design = global_analysis.design
    c = np.asarray(global_analysis.peak_location[:2] if centre is None else centre,
                   dtype=float)
    rad = 5 * design.fillet_radius if radius is None else float(radius)
    f = driver.fillet_mesh_size / 4 if fillet_mesh_size is None else float(fillet_mesh_size)
    pm = submodel_sheet(driver, f)
    out = solve_disc(driver, pm, cut_disc(pm, c, rad), f, layers, layer_grading)
    out.details["wall_time_s"] = time.perf_counter() - t0
    return out
