"""``mesh_outline``: quality triangle mesh of an outline with tagged regions."""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import triangle as tr
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from flexure.geometry._errors import GeometryError
from flexure.geometry._estimate import estimate_mesh, mesh_bound, triangle_limit
from flexure.geometry._outline import Outline
from flexure.geometry._polyops import (
    UM,
    as_polygon,
    interior_point,
    rings,
    section_from_rings,
    signed_area,
)
from flexure.geometry._sizing import ArcSizing, arc_sizing

__all__ = ["FREE_TAG", "TriMesh2D", "mesh_outline", "points_in_polygon", "tag_cells"]

FREE_TAG = 0
"""Cell tag of elements outside every named region (name ``"free"``)."""


def _readonly(a: ArrayLike, dtype: type) -> NDArray[Any]:
    out: NDArray[Any] = np.array(a, dtype=dtype)
    out.setflags(write=False)
    return out


def check_tags(
    cell_tags: NDArray[np.int64], tag_names: Mapping[str, int], n: int
) -> dict[str, int]:
    """Validate tags against names; return a plain ``dict`` copy of the names."""
    names = {str(k): int(v) for k, v in tag_names.items()}
    if cell_tags.shape != (n,):
        raise GeometryError(f"cell_tags must have shape ({n},), got {cell_tags.shape}")
    unknown = set(np.unique(cell_tags).tolist()) - set(names.values())
    if unknown:
        raise GeometryError(f"cell_tags {sorted(unknown)} have no name in tag_names")
    return names


@dataclass(frozen=True, eq=False)
class TriMesh2D:
    """Linear triangle mesh of a planar outline.

    Attributes
    ----------
    points : ndarray, shape (n, 2), float64, m
        Node coordinates in the sheet plane.
    triangles : ndarray, shape (e, 3), int64
        Node indices, counter-clockwise.
    cell_tags : ndarray, shape (e,), int64
        Region tag of each triangle (``FREE_TAG`` = 0 outside named regions).
    tag_names : dict of str to int
        Region name → tag; always contains ``"free": 0``.
    """

    points: NDArray[np.float64]
    triangles: NDArray[np.int64]
    cell_tags: NDArray[np.int64]
    tag_names: dict[str, int]

    cell_type = "triangle"
    """meshio cell type name."""

    def __post_init__(self) -> None:
        p = _readonly(self.points, np.float64)
        t = _readonly(self.triangles, np.int64)
        c = _readonly(self.cell_tags, np.int64)
        if p.ndim != 2 or p.shape[1] != 2 or t.ndim != 2 or t.shape[1] != 3:
            raise GeometryError(f"TriMesh2D: bad shapes points {p.shape}, triangles {t.shape}")
        if t.size and (t.min() < 0 or t.max() >= len(p)):
            raise GeometryError("TriMesh2D: triangle index out of range")
        object.__setattr__(self, "points", p)
        object.__setattr__(self, "triangles", t)
        object.__setattr__(self, "cell_tags", c)
        object.__setattr__(self, "tag_names", check_tags(c, self.tag_names, len(t)))

    @property
    def cells(self) -> NDArray[np.int64]:
        """Alias of ``triangles``, shape (e, 3), int64."""
        return self.triangles

    @property
    def areas(self) -> NDArray[np.float64]:
        """Signed triangle areas, shape (e,), float64, m² (positive)."""
        a, b, c = (self.points[self.triangles[:, i]] for i in range(3))
        return 0.5 * (
            (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
        )

    @property
    def area(self) -> float:
        """Total area (m²)."""
        return float(self.areas.sum())

    @property
    def centroids(self) -> NDArray[np.float64]:
        """Triangle centroids, shape (e, 2), float64, m."""
        return np.asarray(self.points[self.triangles].mean(axis=1), dtype=np.float64)

    def edge_lengths(self) -> NDArray[np.float64]:
        """Lengths of the three edges of every triangle, shape (e, 3), float64, m."""
        p = self.points[self.triangles]
        d = np.roll(p, -1, axis=1) - p
        return np.asarray(np.hypot(d[..., 0], d[..., 1]), dtype=np.float64)

    def min_angles(self) -> NDArray[np.float64]:
        """Smallest interior angle of every triangle, shape (e,), float64, degrees."""
        ln = self.edge_lengths()
        a, b, c = ln[:, 0], ln[:, 1], ln[:, 2]
        angs = [
            np.arccos(np.clip((b**2 + c**2 - a**2) / (2 * b * c), -1, 1)),
            np.arccos(np.clip((a**2 + c**2 - b**2) / (2 * a * c), -1, 1)),
        ]
        angs.append(np.pi - angs[0] - angs[1])
        return np.asarray(np.degrees(np.min(angs, axis=0)), dtype=np.float64)


def _regions(regions: Mapping[str, ArrayLike] | None) -> list[tuple[str, NDArray[np.float64]]]:
    out = []
    for name, poly in (regions or {}).items():
        if not isinstance(name, str) or not name or name == "free":
            raise GeometryError(
                f"region name must be a non-empty string other than 'free', got {name!r}"
            )
        out.append((name, as_polygon(poly, f"regions[{name!r}]")))
    return out


def tag_cells(
    centroids: NDArray[np.float64], regions: Mapping[str, ArrayLike] | None
) -> tuple[NDArray[np.int64], dict[str, int]]:
    """Tag points by the first region polygon containing them.

    Parameters
    ----------
    centroids : ndarray, shape (e, 2), float64, m
    regions : mapping of str to array_like (k, 2), m
        Tags 1, 2, ... in mapping order; the first match wins.

    Returns
    -------
    tags : ndarray, shape (e,), int64
    names : dict of str to int
    """
    tags = np.full(len(centroids), FREE_TAG, dtype=np.int64)
    names = {"free": FREE_TAG}
    for k, (name, poly) in enumerate(_regions(regions), start=1):
        names[name] = k
        inside = points_in_polygon(centroids, poly)
        tags[(tags == FREE_TAG) & inside] = k
    return tags, names


def points_in_polygon(points: NDArray[np.float64], polygon: NDArray[np.float64]
                      ) -> NDArray[np.bool_]:
    """Whether each point is inside a closed polygon (even-odd rule).

    The crossing-number test (M. Shimrat, "Algorithm 112: position of point relative to
    polygon", CACM 5 (1962) 434; W. R. Franklin's PNPOLY form): a point is inside when
    a ray from it towards +x crosses the polygon's edges an odd number of times.  Points
    on an edge may go either way; with region edges (the default) the outlines are mesh
    edges, off which every cell's centroid lies.

    Parameters
    ----------
    points : ndarray, shape (e, 2), float64, m
    polygon : ndarray, shape (k, 2), float64, m
        Vertices in order, not repeated at the end.

    Returns
    -------
    ndarray, shape (e,), bool
    """
    x, y = points[:, 0], points[:, 1]
    inside = np.zeros(len(points), dtype=bool)
    xj, yj = polygon[-1]
    for xi, yi in polygon:
        if yi != yj:  # a horizontal edge is never crossed
            crosses = (yi > y) != (yj > y)
            x_cross = (xj - xi) * (y - yi) / (yj - yi) + xi
            inside ^= crosses & (x < x_cross)
        xj, yj = xi, yi
    return inside


def _pslg(
    rings_um: list[NDArray[np.float64]], h: float, size: ArcSizing | None = None
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Vertices and de-duplicated segments of closed rings, edges split to <= h
    (or to the size field at the edge's end points, if given).

    A vertex of one ring lying on an edge of another (a T-junction where a
    region outline meets the part's boundary) splits that edge first, so that
    the edges two pieces share are split at the same points: otherwise the
    collinear overlapping segments, split differently, leave vertices a fraction
    of a micrometre apart, and Triangle's quality refinement runs out of memory
    between them.
    """
    grid = 1e-6  # µm: points closer than this are one vertex
    on_tol = 1e-4  # µm: a vertex this close to an edge lies on it

    corners = np.vstack(rings_um)
    tree = cKDTree(corners)
    pieces: list[tuple[NDArray[np.float64], NDArray[np.float64]]] = []
    for ring in rings_um:
        nxt = np.roll(ring, -1, axis=0)
        mids, half = 0.5 * (ring + nxt), 0.5 * np.hypot(*(nxt - ring).T)
        near = tree.query_ball_point(mids, half + on_tol)
        for i in range(len(ring)):
            a, b = ring[i], nxt[i]
            ab = b - a
            ln2 = float(ab @ ab)
            chain = [a]
            # near[i] always holds a and b themselves: only more can lie inside the edge
            if len(near[i]) > 2 and ln2 > 0:
                c = corners[near[i]]
                t = (c - a) @ ab / ln2
                off = np.abs((c[:, 0] - a[0]) * ab[1] - (c[:, 1] - a[1]) * ab[0]) / math.sqrt(ln2)
                inner = (off <= on_tol) & (t * math.sqrt(ln2) > on_tol) \
                    & ((1 - t) * math.sqrt(ln2) > on_tol)
                order = np.argsort(t[inner])
                chain.extend(c[inner][order])
            chain.append(b)
            for u, w in itertools.pairwise(chain):
                if (u[0], u[1]) > (w[0], w[1]):  # canonical direction: shared edges split alike
                    u, w = w, u
                pieces.append((u, w))
    if not pieces:
        return np.zeros((0, 2)), np.zeros((0, 2), dtype=np.int64)
    ends = np.array(pieces, dtype=np.float64)  # (k, 2 ends, 2)
    if size is None:
        edge = np.full(len(pieces), h)
    else:  # the size field at both ends of every piece, in one query
        edge = size(ends.reshape(-1, 2)).reshape(-1, 2).min(axis=1)
    # Every piece split into n equal parts <= its edge length (n >= 1), then its end point.
    u, w = ends[:, 0], ends[:, 1]
    n = np.maximum(1, np.ceil(np.hypot(*(w - u).T) / edge - 1e-9)).astype(np.int64)
    first = np.concatenate([[0], np.cumsum(n + 1)[:-1]])  # each piece's first point
    k = np.arange(int(np.sum(n + 1))) - np.repeat(first, n + 1)
    nk = np.repeat(n, n + 1)
    t = (k / nk)[:, None]
    pts = np.where((k == nk)[:, None], np.repeat(w, n + 1, axis=0),
                   np.repeat(u, n + 1, axis=0) + t * np.repeat(w - u, n + 1, axis=0))
    # One vertex per grid cell (points closer than ``grid`` merge), numbered in the order
    # of first appearance, as the points are met piece by piece.
    keys = np.round(pts / grid).astype(np.int64)
    _, first_at, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first_at, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    ids = rank[inverse.ravel()]
    verts = pts[first_at[order]]
    same_piece = np.repeat(np.arange(len(pieces)), n + 1)
    a, b = ids[:-1], ids[1:]
    keep = (same_piece[:-1] == same_piece[1:]) & (a != b)
    segs = np.unique(np.sort(np.stack([a[keep], b[keep]], axis=1), axis=1), axis=0)
    return verts, segs.astype(np.int64)


def _refine(mesh: dict[str, Any], sizing: ArcSizing, switches: str,
            holes: list[NDArray[np.float64]]) -> dict[str, Any]:
    """Refine a Triangle mesh until every triangle fits the size field (at most 12 passes)."""
    known = np.zeros((0, 2))  # vertices whose size is in `sizes`: a refinement keeps
    sizes = np.zeros(0)  # its input vertices first, in order, and adds the new after them
    for _ in range(12):
        p = np.asarray(mesh["vertices"], dtype=np.float64)
        t = np.asarray(mesh["triangles"], dtype=np.int64)
        corners = p[t]
        # The size at each vertex once (not at each of its triangles' corners), and at
        # the vertices of the previous pass not again.
        n = len(known) if np.array_equal(p[:len(known)], known) else 0
        sizes = np.concatenate([sizes[:n], sizing(p[n:])])
        known = p
        want = np.minimum(sizing(corners.mean(axis=1)), sizes[t].min(axis=1))
        limit = math.sqrt(3.0) / 4.0 * want**2
        d1, d2 = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
        area = 0.5 * np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
        if np.all(area <= 1.25 * limit):
            return mesh
        data = {"vertices": p, "triangles": t, "segments": mesh["segments"],
                "triangle_max_area": limit[:, None]}
        if holes:
            data["holes"] = np.array(holes)
        mesh = tr.triangulate(data, f"r{switches}aQ")
    return mesh


def mesh_outline(
    outline: Outline,
    max_edge: float,
    *,
    min_angle: float = 30.0,
    sagitta: float | None = None,
    regions: Mapping[str, ArrayLike] | None = None,
    region_edges: bool = True,
    arc_edge: float | None = None,
    arc_radius_max: float = math.inf,
    grading: float = 0.25,
    max_triangles: int | None = None,
) -> TriMesh2D:
    """Quality constrained-Delaunay triangle mesh of an outline (``triangle``).

    Parameters
    ----------
    outline : Outline
    max_edge : float, m
        Target element size: boundary segments are split to at most
        ``max_edge`` and triangle areas are limited to ``√3/4·max_edge²``
        (an equilateral triangle of that edge).
    min_angle : float, degrees
        Smallest interior angle (Triangle's ``q`` switch), 0 < angle <= 34.
    sagitta : float, m, optional
        Chord error of the boundary arcs; default ``max_edge / 100``.  The mesh
        area is smaller than ``outline.area`` by about ``(2/3)·L_arcs·sagitta``.
    regions : mapping of str to array_like (k, 2), m, optional
        Named polygons; a triangle whose centroid lies inside gets the tag of
        the first region (tags 1, 2, ... in mapping order), otherwise 0
        (``"free"``).
    region_edges : bool
        Insert the region outlines (clipped to the part) as mesh segments, so
        that the tagged elements follow the region boundaries exactly.
    arc_edge : float, m, optional
        Element edge on the arcs of radius <= ``arc_radius_max`` (the fillets),
        growing by ``grading`` per unit distance to ``max_edge``
        (:mod:`geometry._sizing`).  The default sagitta becomes
        ``min(max_edge, arc_edge) / 100``.  None: uniform size.
    arc_radius_max : float, m
        Largest arc radius refined (default: all arcs).
    grading : float
        Growth of the element edge per unit distance from the refined arcs, (0, 1].
    max_triangles : int, optional
        Refuse (before meshing) a mesh that :func:`estimate_mesh` expects to be
        larger; default: what fits in the available memory
        (:func:`geometry._estimate.triangle_limit`).

    Returns
    -------
    TriMesh2D

    Raises
    ------
    GeometryError
        Bad arguments, or the mesh would exceed ``max_triangles``.
    """
    h = float(max_edge)
    if not (math.isfinite(h) and h > 0.0):
        raise GeometryError(f"max_edge must be a finite length > 0 m, got {max_edge!r}")
    if not 0.0 < float(min_angle) <= 34.0:
        raise GeometryError(f"min_angle must be in (0, 34] degrees, got {min_angle!r}")
    if not 0.0 < float(grading) <= 1.0:
        raise GeometryError(f"grading must be in (0, 1], got {grading!r}")
    limit = triangle_limit() if max_triangles is None else int(max_triangles)
    if limit is not None:
        # the bound is cheap, and where it is within the limit the estimate is too
        est = mesh_bound(outline, h, arc_edge=arc_edge, arc_radius_max=arc_radius_max,
                         grading=grading)
        if est.triangles > limit:
            est = estimate_mesh(outline, h, arc_edge=arc_edge,
                                arc_radius_max=arc_radius_max, grading=grading)
        if est.triangles > limit:
            raise GeometryError(
                f"a mesh of edge {h:.3g} m (arcs {arc_edge or h:.3g} m) would have about "
                f"{est.triangles:.3g} triangles, more than the limit of {limit:.3g}"
                + (" (the memory available)" if max_triangles is None else ""))
    sizing = None
    if arc_edge is not None:
        sizing = arc_sizing(outline, min(float(arc_edge), h), h, radius_max=arc_radius_max,
                            grading=grading, scale=UM)
    s = min(h, sizing.edge / UM if sizing else h) / 100.0 if sagitta is None else float(sagitta)
    if not (math.isfinite(s) and s > 0.0):
        raise GeometryError(f"sagitta must be a finite length > 0 m, got {sagitta!r}")
    named = _regions(regions)
    part = section_from_rings([p * UM for p in outline.flatten(s)])
    part_rings = rings(part)
    pieces = [part]
    if region_edges and named:
        pieces = []
        rest = part
        for _, poly in named:
            reg = section_from_rings([poly * UM])
            pieces.append(rest ^ reg)
            rest = rest - reg
        pieces.append(rest)
    all_rings = [r for p in pieces if not p.is_empty() for r in rings(p)]
    verts, segs = _pslg(all_rings, h * UM, sizing)
    holes = [interior_point(r) for r in part_rings if signed_area(r) < 0]
    data: dict[str, NDArray[np.float64] | NDArray[np.int64]] = {"vertices": verts, "segments": segs}
    if holes:
        data["holes"] = np.array(holes)
    max_area = math.sqrt(3.0) / 4.0 * (h * UM) ** 2
    switches = f"pq{float(min_angle):.6g}"
    out = tr.triangulate(data, f"{switches}a{max_area:.17g}Q")
    if sizing is not None and len(sizing.points):
        out = _refine(out, sizing, switches, holes)
    pts = np.asarray(out["vertices"], dtype=np.float64) / UM
    tri = np.asarray(out["triangles"], dtype=np.int64)
    used = np.zeros(len(pts), dtype=bool)
    used[tri] = True
    if not used.all():  # drop vertices of eaten triangles
        remap = np.cumsum(used) - 1
        pts, tri = pts[used], remap[tri]
    a, b, c = pts[tri[:, 0]], pts[tri[:, 1]], pts[tri[:, 2]]
    cross = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    tri[cross < 0] = tri[cross < 0][:, [0, 2, 1]]
    tags, names = tag_cells(pts[tri].mean(axis=1), dict((n, p) for n, p in named))
    return TriMesh2D(points=pts, triangles=tri, cell_tags=tags, tag_names=names)
