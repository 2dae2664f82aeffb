"""Volume meshes of the extruded sheet: layered prisms and conforming tetrahedra."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexure.geometry._errors import GeometryError
from flexure.geometry._layers import layer_levels
from flexure.geometry._mesh2d import TriMesh2D, check_tags

__all__ = ["PrismMesh", "Tet10Mesh", "TetMesh", "extrude_mesh", "extrude_prisms"]

# Edges of a tetrahedron in VTK / meshio "tetra10" order of the mid-edge nodes.
TET10_EDGES = np.array([[0, 1], [1, 2], [0, 2], [0, 3], [1, 3], [2, 3]])


def _readonly(a: object, dtype: type) -> NDArray[Any]:
    out: NDArray[Any] = np.array(a, dtype=dtype)
    out.setflags(write=False)
    return out


def tet_volumes(points: NDArray[np.float64], tets: NDArray[np.int64]) -> NDArray[np.float64]:
    """Signed volumes of linear tetrahedra (positive = right-handed), shape (e,), m³."""
    a, b, c, d = (points[tets[:, i]] for i in range(4))
    return np.asarray(np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) / 6.0, dtype=np.float64)


def _validate(obj: Any, cells_field: str, k: int) -> None:
    name = type(obj).__name__
    p = _readonly(obj.points, np.float64)
    c = _readonly(getattr(obj, cells_field), np.int64)
    t = _readonly(obj.cell_tags, np.int64)
    if p.ndim != 2 or p.shape[1] != 3 or c.ndim != 2 or c.shape[1] != k:
        raise GeometryError(
            f"{name}: need points (n, 3) and {cells_field} (e, {k}), got {p.shape} and {c.shape}"
        )
    if c.size and (c.min() < 0 or c.max() >= len(p)):
        raise GeometryError(f"{name}: node index out of range")
    object.__setattr__(obj, "points", p)
    object.__setattr__(obj, cells_field, c)
    object.__setattr__(obj, "cell_tags", t)
    object.__setattr__(obj, "tag_names", check_tags(t, obj.tag_names, len(c)))


@dataclass(frozen=True, eq=False)
class TetMesh:
    """Linear tetrahedral mesh (conforming; the solver may use it with P2 elements).

    Attributes
    ----------
    points : ndarray, shape (n, 3), float64, m
    tets : ndarray, shape (e, 4), int64
        Node indices, positively oriented (``(b−a)×(c−a)·(d−a) > 0``).
    cell_tags : ndarray, shape (e,), int64
        Region tag of each tetrahedron (0 = ``"free"``).
    tag_names : dict of str to int
    """

    points: NDArray[np.float64]
    tets: NDArray[np.int64]
    cell_tags: NDArray[np.int64]
    tag_names: dict[str, int]

    cell_type = "tetra"
    """meshio cell type name."""

    def __post_init__(self) -> None:
        _validate(self, "tets", 4)

    @property
    def cells(self) -> NDArray[np.int64]:
        """Alias of ``tets``, shape (e, 4), int64."""
        return self.tets

    @property
    def volumes(self) -> NDArray[np.float64]:
        """Signed tetrahedron volumes, shape (e,), float64, m³ (all > 0)."""
        return tet_volumes(self.points, self.tets)

    @property
    def volume(self) -> float:
        """Total volume (m³)."""
        return float(self.volumes.sum())

    def to_quadratic(self) -> Tet10Mesh:
        """Ten-node tetrahedra with a node at the middle of every edge.

        Returns
        -------
        Tet10Mesh
            The corner nodes keep their indices (first ``n`` points); one
            mid-edge node per unique edge follows, the element's nodes ordered
            as in VTK/meshio ``tetra10``: corners, then edges 01, 12, 02, 03,
            13, 23.
        """
        e = self.tets[:, TET10_EDGES]  # (e, 6, 2)
        pairs = np.sort(e.reshape(-1, 2), axis=1)
        n = len(self.points)
        keys, inv = np.unique(pairs[:, 0] * n + pairs[:, 1], return_inverse=True)
        mid = 0.5 * (self.points[keys // n] + self.points[keys % n])
        return Tet10Mesh(
            points=np.vstack([self.points, mid]),
            tets=np.hstack([self.tets, n + inv.reshape(-1, 6)]),
            cell_tags=self.cell_tags,
            tag_names=self.tag_names,
        )


@dataclass(frozen=True, eq=False)
class Tet10Mesh:
    """Quadratic (10-node) tetrahedral mesh with straight edges.

    Attributes
    ----------
    points : ndarray, shape (n, 3), float64, m
    tets : ndarray, shape (e, 10), int64
        Corners, then mid-edge nodes of edges 01, 12, 02, 03, 13, 23 (VTK order).
    cell_tags : ndarray, shape (e,), int64
    tag_names : dict of str to int
    """

    points: NDArray[np.float64]
    tets: NDArray[np.int64]
    cell_tags: NDArray[np.int64]
    tag_names: dict[str, int]

    cell_type = "tetra10"
    """meshio cell type name."""

    def __post_init__(self) -> None:
        _validate(self, "tets", 10)

    @property
    def cells(self) -> NDArray[np.int64]:
        """Alias of ``tets``, shape (e, 10), int64."""
        return self.tets

    @property
    def volume(self) -> float:
        """Total volume (m³) of the straight-edged elements."""
        return float(tet_volumes(self.points, self.tets[:, :4]).sum())


@dataclass(frozen=True, eq=False)
class PrismMesh:
    """Linear six-node prism (wedge) mesh.

    Attributes
    ----------
    points : ndarray, shape (n, 3), float64, m
    prisms : ndarray, shape (e, 6), int64
        Bottom triangle (counter-clockwise seen from +z) then the top one,
        node ``i + 3`` above node ``i`` (VTK/meshio ``wedge`` order).
    cell_tags : ndarray, shape (e,), int64
    tag_names : dict of str to int
    """

    points: NDArray[np.float64]
    prisms: NDArray[np.int64]
    cell_tags: NDArray[np.int64]
    tag_names: dict[str, int]

    cell_type = "wedge"
    """meshio cell type name."""

    def __post_init__(self) -> None:
        _validate(self, "prisms", 6)

    @property
    def cells(self) -> NDArray[np.int64]:
        """Alias of ``prisms``, shape (e, 6), int64."""
        return self.prisms

    @property
    def volume(self) -> float:
        """Total volume (m³)."""
        p = self.points[self.prisms]
        a, b, c = p[:, 0, :2], p[:, 1, :2], p[:, 2, :2]
        area = 0.5 * (
            (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
        )
        dz = p[:, 3, 2] - p[:, 0, 2]
        return float(np.sum(area * dz))


def _layer_points(mesh: TriMesh2D, thickness: float, layers: int,
                  grading: float) -> NDArray[np.float64]:
    z = layer_levels(thickness, layers, grading)
    n = len(mesh.points)
    pts = np.empty((len(z) * n, 3))
    for k, zk in enumerate(z):
        pts[k * n : (k + 1) * n, :2] = mesh.points
        pts[k * n : (k + 1) * n, 2] = zk
    return pts


def extrude_prisms(mesh: TriMesh2D, thickness: float, *, layers: int = 2,
                   grading: float = 1.0) -> PrismMesh:
    """Stack ``layers`` layers of prisms on a triangle mesh, ``z ∈ [−t/2, t/2]``.

    Parameters
    ----------
    mesh : TriMesh2D
    thickness : float, m
    layers : int
        Number of element layers through the thickness, in [1, 16].
    grading : float
        Ratio of the thickest (middle) to the thinnest (surface) layer, in [1, 100];
        layers graded geometrically and symmetric about the mid-plane
        (:func:`~flexure.geometry.layer_levels`); 1: uniform.

    Returns
    -------
    PrismMesh
        Node ``k·n + i`` is 2D node ``i`` at level ``k`` (``z_k`` =
        ``layer_levels(thickness, layers, grading)[k]``, uniformly
        ``−t/2 + k·t/layers``); prism ``k·e + j`` is triangle ``j`` in layer ``k`` and
        carries its tag.
    """
    pts = _layer_points(mesh, thickness, layers, grading)
    n, tri = len(mesh.points), mesh.triangles
    cells = np.vstack([np.hstack([tri + k * n, tri + (k + 1) * n]) for k in range(int(layers))])
    tags = np.tile(mesh.cell_tags, int(layers))
    return PrismMesh(points=pts, prisms=cells, cell_tags=tags, tag_names=mesh.tag_names)


def extrude_mesh(mesh: TriMesh2D, thickness: float, *, layers: int = 2,
                 grading: float = 1.0) -> TetMesh:
    """Conforming tetrahedral mesh of the extruded sheet, ``z ∈ [−t/2, t/2]``.

    Every prism of :func:`extrude_prisms` is split into three tetrahedra.  Each
    quadrilateral side face is cut along the diagonal through its vertex of
    lowest global index; because that rule depends only on the face's own
    vertices, the two prisms sharing a face cut it the same way and the mesh
    is conforming.  With the 2D vertices of a triangle sorted ``i < j < k``
    (bottom ``·b``, top ``·t``) the tetrahedra are ``(ib, jb, kb, kt)``,
    ``(ib, jb, kt, jt)``, ``(ib, jt, kt, it)``; negatively oriented ones get
    two nodes swapped.

    Parameters
    ----------
    mesh : TriMesh2D
    thickness : float, m
    layers : int
        Number of element layers through the thickness, in [1, 16]; at least 2 is
        recommended for bending with linear elements.
    grading : float
        Ratio of the thickest (middle) to the thinnest (surface) layer, in [1, 100]
        (:func:`~flexure.geometry.layer_levels`; 1: uniform).

    Returns
    -------
    TetMesh
        ``3·e·layers`` tetrahedra; the region tags are those of the triangles.
    """
    pts = _layer_points(mesh, thickness, layers, grading)
    n = len(mesh.points)
    srt = np.sort(mesh.triangles, axis=1)
    i, j, k = srt[:, 0], srt[:, 1], srt[:, 2]
    blocks = []
    for lay in range(int(layers)):
        ib, jb, kb = i + lay * n, j + lay * n, k + lay * n
        it, jt, kt = ib + n, jb + n, kb + n
        blocks.append(
            np.stack(
                [
                    np.column_stack([ib, jb, kb, kt]),
                    np.column_stack([ib, jb, kt, jt]),
                    np.column_stack([ib, jt, kt, it]),
                ],
                axis=1,
            ).reshape(-1, 4)
        )
    tets = np.vstack(blocks)
    vol = tet_volumes(pts, tets)
    neg = vol < 0
    tets[neg] = tets[neg][:, [0, 1, 3, 2]]
    if np.any(vol == 0.0):  # pragma: no cover - only for degenerate input triangles
        raise GeometryError("extrude_mesh: degenerate (zero-volume) tetrahedra")
    tags = np.repeat(np.tile(mesh.cell_tags, int(layers)), 3)
    return TetMesh(points=pts, tets=tets, cell_tags=tags, tag_names=mesh.tag_names)
