"""The whole pivot's result field for ParaView (``fields.vtu``), from a plate or solid analysis.

The plate and solid models solve only part of the sheet (:mod:`flexure.models._continuum`):
the flexible cells and one ring of pad cells, and of two congruent branches only one.
:func:`write_pivot_fields` completes that to the whole part, at the analysed angle:

* **The solved branch** carries the fem result kept with the analysis
  (:func:`~flexure.models._continuum.attach_fields`), scaled to the analysed angle when
  the model is linear (the plate is solved for 1 rad; displacement and stress are
  proportional to the angle).
* **Its mirror image**, when one of two branches was solved: points mapped by the
  congruence ``S`` the model used (the reflection x -> -x, ``S = diag(-1, 1, 1)``, or
  the half turn about the x axis, ``S = diag(1, -1, -1)``), displacements by
  ``u'(S p) = S u(p)`` (``S`` commutes with the rotation of the output pad, so the image
  is the other branch's solution), von Mises unchanged (the half turn turns the sheet
  over, but the plate's top and bottom von Mises are equal: pure bending).
* **The rest of the pads**, which the solvers leave out because they are prescribed and
  stress-free: base pads at rest, the output pad turned about the fixed axis (the x axis
  through the origin) by the analysed angle, linearised ``theta a x r`` for the plate
  and the linear solid, the exact rotation for the nonlinear solid; von Mises 0.  Pad
  cells crossing the symmetry plane are cut at it, so that the two halves meet there
  and share their nodes on the plane.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from flexure import fem, geometry
from flexure._errors import DesignError
from flexure.models._continuum import FieldSource, PivotMesh, field_source
from flexure.models._results import PivotAnalysis

if TYPE_CHECKING:
    import meshio

__all__ = ["has_pivot_fields", "pivot_fields", "write_pivot_fields"]

#: Node order of a cell's mirror image (orientation kept positive), meshio / VTK order.
_FLIP = {"triangle": np.array([0, 2, 1]),
         "tetra10": np.array([0, 2, 1, 3, 6, 5, 4, 7, 9, 8]),
         "wedge": np.array([0, 2, 1, 3, 5, 4])}

#: (cell type, cells (e, k), region tag (e,), 1 on the mirrored copy (e,)).
_Block = tuple[str, NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]

#: Nodes closer than this (relative to the part's size) to the symmetry plane lie on it.
_PLANE_RTOL = 1e-9


@dataclass(frozen=True)
class _Half:
    """The solved side of the sheet in 2D: the solved mesh plus the pads left out of it.

    ``points[:n_sub]`` are the nodes of ``PivotMesh.tri`` in its order; ``pad_tris``
    the other pad triangles of the solved side (cut at the symmetry plane), CCW.
    """

    points: NDArray[np.float64]
    n_sub: int
    pad_tris: NDArray[np.int64]
    pad_tags: NDArray[np.int64]
    node_tag: NDArray[np.int64]
    axis: int | None


def _rows(a: NDArray[np.float64]) -> NDArray[np.void]:
    """Each row of ``a`` as one comparable (bytewise) item."""
    c = np.ascontiguousarray(a)
    return c.view(np.dtype((np.void, c.dtype.itemsize * c.shape[1]))).ravel()


def _half(pm: PivotMesh) -> _Half:
    full, sub = pm.full_tri, pm.tri
    n_sub, nf = len(sub.points), len(full.points)
    # The solved mesh is a submesh of the whole sheet's: exact copies of its points.
    fk, sk = _rows(full.points), _rows(sub.points)
    order = np.argsort(fk)
    of_sub = order[np.minimum(np.searchsorted(fk[order], sk), nf - 1)]
    if not np.array_equal(fk[of_sub], sk):  # pragma: no cover - prepare_mesh builds it so
        raise DesignError("the solved mesh is not part of the sheet mesh")

    def key(t: NDArray[np.int64]) -> NDArray[np.int64]:
        s = np.sort(t, axis=1)
        return (s[:, 0] * nf + s[:, 1]) * nf + s[:, 2]

    solved = np.isin(key(full.triangles), key(of_sub[sub.triangles]))
    rest = (full.cell_tags != 0) & ~solved
    tris, tags = full.triangles[rest], np.asarray(full.cell_tags[rest], dtype=np.int64)
    coords = full.points.copy()
    axis = None
    if pm.copies == 2:
        axis = 0 if pm.mirror[0] < 0 else 1
        flexible = sub.cell_tags == 0
        side = math.copysign(1.0, float(np.mean(sub.centroids[flexible, axis])))
        s = full.points[:, axis] * side
        on_plane = np.abs(s) <= _PLANE_RTOL * float(np.ptp(full.points, axis=0).max())
        s[on_plane] = 0.0
        coords[on_plane, axis] = 0.0
        sv = s[tris]
        keep = (sv >= 0).all(axis=1) & (sv > 0).any(axis=1)
        cross = (sv > 0).any(axis=1) & (sv < 0).any(axis=1)
        new_pts: list[NDArray[np.float64]] = []
        edge_node: dict[tuple[int, int], int] = {}

        def cut(a: int, b: int) -> int:
            k = (min(a, b), max(a, b))
            if k not in edge_node:
                p = coords[a] + s[a] / (s[a] - s[b]) * (coords[b] - coords[a])
                p[axis] = 0.0
                edge_node[k] = nf + len(new_pts)
                new_pts.append(p)
            return edge_node[k]

        cut_tris, cut_tags = [], []
        for t, tag in zip(tris[cross].tolist(), tags[cross].tolist(), strict=True):
            poly = []  # Sutherland-Hodgman against the half-plane s >= 0, order kept
            for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
                if s[a] >= 0:
                    poly.append(a)
                if s[a] * s[b] < 0:
                    poly.append(cut(a, b))
            for k in range(1, len(poly) - 1):
                cut_tris.append((poly[0], poly[k], poly[k + 1]))
                cut_tags.append(tag)
        tris = np.vstack([tris[keep], np.array(cut_tris, dtype=np.int64).reshape(-1, 3)])
        tags = np.concatenate([tags[keep], np.array(cut_tags, dtype=np.int64)])
        if new_pts:
            coords = np.vstack([coords, np.array(new_pts)])
    # Node numbering: the solved mesh's nodes first, then the other nodes used.
    index = np.full(len(coords), -1, dtype=np.int64)
    index[of_sub] = np.arange(n_sub)
    others = np.setdiff1d(np.unique(tris), of_sub)
    index[others] = n_sub + np.arange(len(others))
    points = np.vstack([sub.points, coords[others]])
    pad_tris = index[tris]
    node_tag = np.full(len(points), -1, dtype=np.int64)
    node_tag[pad_tris.ravel()] = np.repeat(tags, 3)
    return _Half(points=points, n_sub=n_sub, pad_tris=pad_tris, pad_tags=tags,
                 node_tag=node_tag, axis=axis)


def _pad_motion(points: NDArray[np.float64], moving: NDArray[np.bool_], angle: float,
                exact: bool) -> NDArray[np.float64]:
    """Displacement of the pads: 0, or the output pad's rotation about the x axis."""
    u = np.zeros((len(points), 3))
    y, z = points[moving, 1], points[moving, 2]
    if exact:
        c, s = math.cos(angle), math.sin(angle)
        u[moving, 1] = y * (c - 1) - z * s
        u[moving, 2] = y * s + z * (c - 1)
    else:  # theta a x r with a = (1, 0, 0)
        u[moving, 1] = -angle * z
        u[moving, 2] = angle * y
    return u


def _image_tags(full: geometry.TriMesh2D, sign: NDArray[np.float64]) -> NDArray[np.int64]:
    """Tag of the region each region's mirror image lies in (base-0 <-> base-1 etc.).

    Flexible cells map to flexible cells; a pad to the pad nearest to its mirrored
    centroid (the pads are far apart compared with the meshes' asymmetry).
    """
    tags = np.asarray(full.cell_tags)
    area, cent = full.areas, full.centroids
    pads = np.unique(tags[tags != 0])
    centre = np.array([(cent[tags == t] * area[tags == t, None]).sum(axis=0)
                       / area[tags == t].sum() for t in pads])
    out = np.arange(int(tags.max()) + 1, dtype=np.int64)
    for t, c in zip(pads, centre, strict=True):
        out[t] = pads[np.argmin(np.linalg.norm(centre - c * sign, axis=1))]
    return out


def _mirror(points: NDArray[np.float64], blocks: list[_Block],
            data: dict[str, NDArray[np.float64]],
            mirrored: Callable[[str, NDArray[np.float64]], NDArray[np.float64]],
            sign: NDArray[np.float64], axis: int, image_tag: NDArray[np.int64]
            ) -> tuple[NDArray[np.float64], list[_Block], dict[str, NDArray[np.float64]]]:
    """Add the mirror image ``p -> sign * p`` of a mesh, sharing the nodes on the plane.

    ``blocks``: (cell type, cells, region tags, copy flags); the image's cells get the
    tag ``image_tag[tag]`` of the region they land in and copy flag 1.
    ``mirrored(name, values)``: the image's point data.
    """
    n = len(points)
    image = points * sign + 0.0  # + 0.0: no negative zeros on the plane
    scale = float(np.ptp(points, axis=0).max())
    seam = np.flatnonzero(np.abs(points[:, axis]) <= _PLANE_RTOL * scale)
    target = np.full(n, -1, dtype=np.int64)
    if len(seam):
        dist, j = cKDTree(points[seam]).query(image[seam])
        hit = dist <= _PLANE_RTOL * scale
        target[seam[hit]] = seam[j[hit]]
    new = target < 0
    target[new] = n + np.arange(int(new.sum()))
    shared = ~new
    out_data = {}
    for name, values in data.items():
        img = mirrored(name, values)
        if shared.any():  # the two halves must agree where they meet
            gap = float(np.max(np.abs(img[shared] - values[target[shared]])))
            ref = float(np.max(np.abs(values))) or 1.0
            if gap > 1e-6 * ref:  # pragma: no cover - a wrong mirror map
                raise RuntimeError(f"internal error: the mirrored {name} jumps by "
                                   f"{gap:.3g} on the symmetry plane")
        out_data[name] = np.concatenate([values, img[new]])
    flip_2d = sign[0] * sign[1] < 0
    flip_3d = sign[0] * sign[1] * sign[2] < 0
    out_blocks = []
    for ctype, cells, tags, copy in blocks:
        flip = flip_2d if ctype == "triangle" else flip_3d
        img_cells = target[cells][:, _FLIP[ctype]] if flip else target[cells]
        out_blocks.append((ctype, np.vstack([cells, img_cells]),
                           np.concatenate([tags, image_tag[tags]]),
                           np.concatenate([copy, np.ones_like(copy)])))
    return np.vstack([points, image[new]]), out_blocks, out_data


def _plate(src: FieldSource, pm: PivotMesh, half: _Half, angle: float, scale: float
           ) -> tuple[NDArray[np.float64], list[_Block], dict[str, NDArray[np.float64]]]:
    res = src.result
    assert src.von_mises is not None
    n, ns = len(half.points), half.n_sub
    if not np.array_equal(res.points, half.points[:ns]):  # pragma: no cover
        raise RuntimeError("internal error: the plate result is not on the solved mesh")
    pts = np.column_stack([half.points, np.zeros(n)])
    disp = _pad_motion(pts, half.node_tag == pm.driven_tag, angle, exact=False)
    disp[:ns] = 0.0
    disp[:ns, 2] = np.asarray(res.w) * scale
    vm = np.zeros(n)
    vm[:ns] = np.asarray(src.von_mises) * scale
    data = {"displacement_m": disp, "von_mises_Pa": vm}
    cells = np.vstack([pm.tri.triangles, half.pad_tris])
    tags = np.concatenate([pm.tri.cell_tags, half.pad_tags]).astype(np.int64)
    return pts, [("triangle", cells, tags, np.zeros(len(tags), dtype=np.int64))], data


def _solid(src: FieldSource, pm: PivotMesh, half: _Half, angle: float, scale: float
           ) -> tuple[NDArray[np.float64], list[_Block], dict[str, NDArray[np.float64]]]:
    res = src.result
    assert src.von_mises is not None and src.cell_tags is not None
    ns = half.n_sub
    fem_pts = np.asarray(res.points, dtype=float)
    layers = len(res.cells) // (3 * len(pm.tri.triangles))
    z = fem_pts[np.arange(layers + 1) * ns, 2]  # the extrusion's levels
    n_fem, n_pad = len(fem_pts), len(half.points) - ns
    # 3D node of 2D node i at level k: the fem vertex k ns + i, or a new pad node.
    node3 = np.empty((layers + 1, len(half.points)), dtype=np.int64)
    node3[:, :ns] = np.arange(layers + 1)[:, None] * ns + np.arange(ns)
    node3[:, ns:] = n_fem + np.arange(layers + 1)[:, None] * n_pad + np.arange(n_pad)
    if not np.array_equal(fem_pts[node3[:, :ns].ravel(), :2],
                          np.tile(half.points[:ns], (layers + 1, 1))):  # pragma: no cover
        raise RuntimeError("internal error: the solid's vertices are not the extruded mesh")
    pad_pts = np.column_stack([np.tile(half.points[ns:], (layers + 1, 1)),
                               np.repeat(z, n_pad)])
    pts = np.vstack([fem_pts, pad_pts])
    moving = np.concatenate([np.zeros(n_fem, dtype=bool),
                             np.tile(half.node_tag[ns:] == pm.driven_tag, layers + 1)])
    exact = isinstance(res, fem.NonlinearSolidResult)
    disp = _pad_motion(pts, moving, angle, exact=exact)
    disp[:n_fem] = np.asarray(res.displacement) * scale
    vm = np.zeros(len(pts))
    vm[:n_fem] = np.asarray(src.von_mises) * scale
    # meshio's VTU writer permutes "wedge" nodes [0, 2, 1, 3, 5, 4] (it takes VTK's
    # base triangle to face away from the top); VTK's volume is positive with the base
    # counter-clockwise seen from the top, so give meshio the base clockwise.
    t = half.pad_tris[:, [0, 2, 1]]
    wedges = np.vstack([np.column_stack([node3[k][t], node3[k + 1][t]])
                        for k in range(layers)]).reshape(-1, 6)
    fem_tags = np.asarray(src.cell_tags, dtype=np.int64)
    pad_tags = np.tile(half.pad_tags, layers)
    blocks = [("tetra10", np.asarray(res.cells, dtype=np.int64), fem_tags,
               np.zeros(len(fem_tags), dtype=np.int64)),
              ("wedge", wedges, pad_tags, np.zeros(len(pad_tags), dtype=np.int64))]
    return pts, blocks, {"displacement_m": disp, "von_mises_Pa": vm}


def has_pivot_fields(analysis: PivotAnalysis) -> bool:
    """True if :func:`write_pivot_fields` can write ``analysis`` (plate or solid, this process)."""
    src = field_source(analysis)
    return src is not None and src.mesh is not None and src.von_mises is not None


def pivot_fields(analysis: PivotAnalysis) -> meshio.Mesh:
    """The whole pivot's fields at the analysed angle, as a :class:`meshio.Mesh` (m, SI).

    See :func:`write_pivot_fields` for the contents.

    Raises
    ------
    DesignError
        The analysis carries no field (beam model, or made in another process).
    """
    src = field_source(analysis)
    if not has_pivot_fields(analysis) or src is None or src.mesh is None:
        raise DesignError(f"the {analysis.model} analysis carries no fields to write "
                          "(only plate and solid analyses made in this process do)")
    pm = src.mesh
    fields_angle = float(analysis.details.get("fields_angle_rad", analysis.max_rotation))
    angle = float(analysis.max_rotation)
    scale = angle / fields_angle
    nonlinear = isinstance(src.result, fem.NonlinearSolidResult)
    if nonlinear and scale != 1.0:  # pragma: no cover - the solid keeps its last angle
        raise DesignError("a nonlinear result cannot be scaled to another angle")
    half = _half(pm)
    build = _plate if isinstance(src.result, fem.PlateResult) else _solid
    pts, blocks, data = build(src, pm, half, angle, scale)
    if pm.copies == 2 and half.axis is not None:
        s3 = np.array([pm.mirror[0], pm.mirror[1], pm.mirror[1]])

        def mirrored(name: str, values: NDArray[np.float64]) -> NDArray[np.float64]:
            return values * s3 + 0.0 if name == "displacement_m" else values

        pts, blocks, data = _mirror(pts, blocks, data, mirrored, s3, half.axis,
                                    _image_tags(pm.full_tri, pm.mirror))
    names = pm.full_tri.tag_names
    cell_data: dict[str, list[NDArray[np.int32]]] = {"region": [], "mirrored_copy": []}
    for _ctype, _cells, tags, copy in blocks:
        region = tags.astype(np.int32)
        cell_data["region"].append(region)
        cell_data["mirrored_copy"].append(copy.astype(np.int32))
        for key, value in geometry.region_arrays(region, names).items():
            cell_data.setdefault(key, []).append(value)
    import meshio

    return meshio.Mesh(pts, [(ctype, cells) for ctype, cells, _, _ in blocks],
                       point_data=data, cell_data=cell_data)


def write_pivot_fields(analysis: PivotAnalysis, path: str | os.PathLike[str]) -> Path:
    """Write the whole pivot's result fields at the analysed angle as VTU (ParaView).

    Parameters
    ----------
    analysis : PivotAnalysis
        A plate or solid analysis made in this process (its fem result is kept with it,
        :func:`~flexure.models._continuum.attach_fields`; nothing is solved again).
    path : path-like
        Destination ``.vtu`` (VTK XML unstructured grid, binary); written atomically.

    File contents
    -------------
    The whole part (both branches and all pads, see the module docstring), coordinates
    in m (plate: the mid-plane, z = 0, triangles; solid: z in [-t/2, t/2], ``tetra10``
    where solved and linear ``wedge`` cells in the rest of the pads), at the angle
    ``analysis.max_rotation`` of the output pad.  Point data:

    * ``displacement_m`` (n, 3), m: the plate's is the linear deflection ``(0, 0, w)``
      of its mid-plane scaled from 1 rad to the angle (the output pad moves by the
      linearised ``theta a x r``, not the exact rotation); the solid's is the fem
      displacement at the angle (exact rotation of the pad if nonlinear);
    * ``von_mises_Pa`` (n,), Pa: the nodal values the model took its peak from, so the
      array's maximum is ``analysis.peak_von_mises`` exactly: patch averages at the
      mesh nodes over the flexible cells only (the stress-free pad cells left out,
      :func:`~flexure.models._continuum.free_cell_average`); the plate's at the
      surfaces z = +-t/2 (the larger of top and bottom, equal in its pure bending),
      the solid's at every node of the quadratic tetrahedra; 0 in the pads away from
      the beams.

    Cell data: ``region`` (int: 0 flexible, then the pads as in
    ``PivotMesh.full_tri.tag_names``), one 0/1 array ``region_<name>`` per region
    (``region_free``, ``region_output``, ``region_base-0``, ...: the names, which VTU
    cannot carry as strings) and ``mirrored_copy`` (1 on the cells copied from the
    solved branch by symmetry).

    Returns
    -------
    Path
    """
    target = Path(os.fspath(path))
    if target.suffix.lower() != ".vtu":
        raise DesignError(f"{str(target)!r}: the pivot field file is written as .vtu")
    mesh = pivot_fields(analysis)
    import meshio

    with geometry.atomic_path(target) as tmp:
        meshio.vtu.write(str(tmp), mesh, binary=True)
    return target
