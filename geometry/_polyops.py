"""Small polygon helpers shared by the geometry modules (internal).

manifold3d's ``CrossSection`` rounds the result of every boolean or offset to
a fixed absolute grid of about 5e-9 *units*, whatever the units are.  In metres
that is 5 nm, far too coarse to recover 20 µm fillet arcs from their chords,
so all polygon work is done in micrometres (grid 5e-15 m) and converted back
to metres at the boundary of the package.  ``UM`` is the metre → µm factor.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import manifold3d as m3d
import numpy as np
import triangle as tr
from numpy.typing import ArrayLike, NDArray

from flexure.geometry._errors import GeometryError

__all__ = [
    "DUP_TOL",
    "UM",
    "as_polygon",
    "clean_ring",
    "fmt_mm",
    "fmt_um",
    "hole_count",
    "interior_point",
    "rings",
    "round_offset",
    "section_from_rings",
    "signed_area",
    "turning_angles",
]

UM = 1.0e6
"""Metres to micrometres (the internal unit of all ``CrossSection`` work)."""

DUP_TOL = 1.0e-5
"""Vertices closer than this (µm, i.e. 1e-11 m) are merged."""

_COLLINEAR_TOL = 1.0e-7
"""A vertex deviating less than this (µm) from the chord of its neighbours is dropped."""


def as_polygon(value: ArrayLike, what: str) -> NDArray[np.float64]:
    """Validate a simple polygon given by the caller.

    Parameters
    ----------
    value : array_like, shape (k, 2), float, m
        Polygon vertices, either orientation, not closed (first ≠ last; a
        repeated closing vertex is dropped).
    what : str
        Name used in error messages.

    Returns
    -------
    ndarray, shape (k, 2), float64, m
        Counter-clockwise copy.
    """
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise GeometryError(f"{what}: cannot be read as an array of (x, y) points") from exc
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise GeometryError(f"{what}: expected an array of shape (k, 2), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise GeometryError(f"{what}: coordinates must be finite")
    if len(arr) >= 2 and np.array_equal(arr[0], arr[-1]):
        arr = arr[:-1]
    if len(arr) < 3:
        raise GeometryError(f"{what}: a polygon needs at least 3 vertices, got {len(arr)}")
    area = signed_area(arr)
    if area == 0.0:
        raise GeometryError(f"{what}: polygon has zero area")
    return arr if area > 0 else arr[::-1].copy()


def signed_area(ring: NDArray[np.float64]) -> float:
    """Shoelace area of a closed polyline.

    Parameters
    ----------
    ring : ndarray, shape (n, 2), float
        Vertices (any length unit), not repeated at the end.

    Returns
    -------
    float
        Signed area in that unit squared, positive for counter-clockwise.
    """
    x = ring[:, 0] - ring[0, 0]
    y = ring[:, 1] - ring[0, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def clean_ring(ring: NDArray[np.float64]) -> NDArray[np.float64]:
    """Drop duplicate and collinear vertices of a closed polyline (µm).

    Parameters
    ----------
    ring : ndarray, shape (n, 2), float64, µm

    Returns
    -------
    ndarray, shape (m, 2), float64, µm
        ``m <= n``; may have fewer than 3 vertices if the ring was degenerate.
    """
    pts = np.asarray(ring, dtype=np.float64)
    while len(pts) >= 3:
        nxt = np.roll(pts, -1, axis=0)
        keep = np.hypot(*(nxt - pts).T) > DUP_TOL
        if not keep.all():
            pts = pts[keep]
            continue
        prv = np.roll(pts, 1, axis=0)
        nxt = np.roll(pts, -1, axis=0)
        chord = nxt - prv
        clen = np.hypot(*chord.T)
        rel = pts - prv
        cross = chord[:, 0] * rel[:, 1] - chord[:, 1] * rel[:, 0]
        dev = np.abs(cross) / np.maximum(clen, 1e-300)
        # Between its neighbours (not a spike going back on itself).
        between = np.einsum("ij,ij->i", rel, chord) > 0.0
        between &= np.einsum("ij,ij->i", nxt - pts, chord) > 0.0
        drop = (dev < _COLLINEAR_TOL) & between
        if not drop.any():
            break
        # Never drop two neighbours at once (the chord test used both).
        idx = np.flatnonzero(drop)
        sel = [idx[0]]
        for i in idx[1:]:
            if i != sel[-1] + 1:
                sel.append(i)
        if len(sel) > 1 and sel[-1] == len(pts) - 1 and sel[0] == 0:
            sel.pop()
        mask = np.ones(len(pts), dtype=bool)
        mask[sel] = False
        pts = pts[mask]
    return pts


def turning_angles(ring: NDArray[np.float64]) -> NDArray[np.float64]:
    """Signed turning angle at each vertex of a closed polyline.

    Parameters
    ----------
    ring : ndarray, shape (n, 2), float

    Returns
    -------
    ndarray, shape (n,), float64, rad
        Angle from edge ``i-1 → i`` to edge ``i → i+1``; positive = left turn.
        With material on the left (outer CCW, holes CW) positive is convex.
    """
    e_out = np.roll(ring, -1, axis=0) - ring
    e_in = np.roll(e_out, 1, axis=0)
    cross = e_in[:, 0] * e_out[:, 1] - e_in[:, 1] * e_out[:, 0]
    dot = np.einsum("ij,ij->i", e_in, e_out)
    return np.arctan2(cross, dot)


def section_from_rings(rings_: Sequence[NDArray[np.float64]]) -> m3d.CrossSection:
    """Build a ``CrossSection`` (positive fill rule) from closed rings.

    Parameters
    ----------
    rings_ : sequence of ndarray, shape (k, 2), float64, µm
        Outer rings counter-clockwise, holes clockwise.
    """
    if not rings_:
        return m3d.CrossSection()
    return m3d.CrossSection([np.ascontiguousarray(r, dtype=np.float64) for r in rings_])


_QUALITY_KEYWORD = hasattr(m3d, "CircularQuality")
"""manifold3d >= 4 takes ``quality=`` where 3.x took ``circular_segments=``."""


def round_offset(cs: m3d.CrossSection, delta: float, segments: int) -> m3d.CrossSection:
    """Offset with round joins of ``segments`` per full turn, on manifold3d 3.x and 4.x.

    manifold3d 4.0 renamed ``CrossSection.offset``'s ``circular_segments=`` to
    ``quality=`` (an int there still means segments per 360°); this is the one
    place that knows.

    Parameters
    ----------
    cs : manifold3d.CrossSection
        Region to offset (µm).
    delta : float, µm
        Offset distance; positive grows the material.
    segments : int
        Segments per 360° of the round joins.
    """
    if _QUALITY_KEYWORD:
        return cs.offset(delta, m3d.JoinType.Round, quality=segments)
    return cs.offset(delta, m3d.JoinType.Round, circular_segments=segments)


def rings(cs: m3d.CrossSection) -> list[NDArray[np.float64]]:
    """Cleaned contours of a cross-section (µm), degenerate ones dropped.

    Returns
    -------
    list of ndarray, shape (k, 2), float64, µm
        Material on the left: outer rings CCW, holes CW.
    """
    out = []
    for poly in cs.to_polygons():
        ring = clean_ring(np.asarray(poly, dtype=np.float64))
        if len(ring) >= 3 and abs(signed_area(ring)) > 0.0:
            out.append(ring)
    return out


def hole_count(cs: m3d.CrossSection) -> int:
    """Number of clockwise (hole) contours of a cross-section."""
    return sum(1 for r in rings(cs) if signed_area(r) < 0)


def interior_point(ring: NDArray[np.float64]) -> NDArray[np.float64]:
    """A point strictly inside a simple polygon.

    Parameters
    ----------
    ring : ndarray, shape (k, 2), float64
        Vertices (either orientation).

    Returns
    -------
    ndarray, shape (2,), float64
        Centroid of the largest triangle of a constrained triangulation.
    """
    n = len(ring)
    seg = np.column_stack([np.arange(n), (np.arange(n) + 1) % n])
    out = tr.triangulate({"vertices": ring, "segments": seg}, "pQ")
    tri = out["triangles"]
    v = out["vertices"]
    a, b, c = v[tri[:, 0]], v[tri[:, 1]], v[tri[:, 2]]
    area = np.abs(
        (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    )
    k = int(np.argmax(area))
    return np.asarray((a[k] + b[k] + c[k]) / 3.0, dtype=np.float64)


def fmt_mm(point_um: ArrayLike) -> str:
    """Format a point given in µm as ``(x, y) mm`` for error messages."""
    p = np.asarray(point_um, dtype=np.float64)
    return f"({p[0] / 1000.0:.4f}, {p[1] / 1000.0:.4f}) mm"


def fmt_um(length_um: float) -> str:
    """Format a length given in µm for error messages."""
    if math.isfinite(length_um) and abs(length_um) >= 1000.0:
        return f"{length_um / 1000.0:.4g} mm"
    return f"{length_um:.4g} µm"
