"""Morphological closing/opening and the analysis of what they change (internal).

A closing with a disc of radius ``ρ`` adds material only in concave corners
(where it makes a fillet of radius ``ρ``) and in gaps narrower than ``2ρ``
(which it fills).  An opening removes material only at convex corners and in
parts narrower than ``2ρ``.  Each connected piece of the change ("residue") is
therefore classified by the total turning ``Φ`` of the corner vertices of the
base region it touches (concave ones for a closing, convex for an opening):

* a corner with turning ``Φ < π`` changes at most the area of a sharp corner,
  ``ρ²·(tan(Φ/2) − Φ/2)`` (a rounded corner changes less);
* a piece touching turning ``Φ >= π`` (e.g. both corners at the end of a slot
  or of a strip), or larger than that allowance, is a gap or a width below the
  limit.

Slivers below ``1e-5·ρ²`` (polygonal round-join noise, about 5e-4 µm² for
ρ = 10 µm), and strips thinner than ``1e-4·ρ`` along an edge, are ignored.
All work in µm (see :mod:`geometry._polyops`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import manifold3d as m3d
import numpy as np
from numpy.typing import NDArray

from flexure.geometry._polyops import rings, round_offset, signed_area, turning_angles

__all__ = ["Residue", "analyse_residue", "closing", "opening"]

_ON_TOL = 1e-4  # µm: a base vertex within this of a residue piece touches it
_AREA_SLACK = 1.05  # allowance for the polygonal round joins
_SLIVER = 1e-5  # pieces below this times radius² are round-join noise


def closing(cs: m3d.CrossSection, radius: float, segments: int) -> m3d.CrossSection:
    """Dilate then erode by ``radius`` (µm) with round joins of ``segments`` per turn.

    Eroding the dilation's polygonal convex arcs leaves chamfer-like dents at
    convex corners (inside the region, so harmless after a union with it).
    (Finer dilation joins would shrink them but make Clipper's erosion
    quadratic: 22 s at 16× for the serpentine.)

    Eroding those arcs (thousands of vertices) is most of the cost, so the
    closing is first taken of the *mitred* dilation ``D_m``, which has none.
    ``D_m`` contains the round dilation ``D_r``, and their erosions by
    ``radius`` differ only where a point's disc meets ``X = D_m - D_r``: within
    ``radius`` of ``X``.  ``X`` lies at the convex corners, within ``2 radius``
    (the miter limit) of their vertices.  Where no piece the fast closing adds
    to ``cs`` reaches into that zone (beyond round-off slivers below
    ``1e-5 radius²``, the threshold of :func:`analyse_residue`), both closings
    add the same pieces and the fast one is returned; otherwise the round
    closing is computed.
    """
    fast = round_offset(cs.offset(radius, m3d.JoinType.Miter, 2.0), -radius, segments)
    zone = _convex_corner_zone(cs, radius)
    if zone.is_empty() or ((fast - cs) ^ zone).area() <= _SLIVER * radius * radius:
        return fast
    return round_offset(round_offset(cs, radius, segments), -radius, segments)


def _convex_corner_zone(cs: m3d.CrossSection, radius: float) -> m3d.CrossSection:
    """Squares about the convex vertices of ``cs`` holding every point within
    ``radius`` of the mitred dilation's excess over the round one (µm).

    At a vertex turning by ``phi`` the miter reaches ``radius / cos(phi / 2)``
    from it, at most ``2 radius`` (the miter limit; squared corners reach at most
    ``sqrt(2) radius``).  The squares' half-side adds ``1.01 radius``.
    """
    boxes = []
    for ring in rings(cs):
        turn = turning_angles(ring)
        sel = turn > 0.0
        reach = np.minimum(radius / np.maximum(np.cos(0.5 * turn[sel]), 0.5), 2.0 * radius)
        for (x, y), h in zip(ring[sel], reach + 1.01 * radius, strict=True):
            boxes.append(m3d.CrossSection.square((2.0 * h, 2.0 * h))
                         .translate((float(x - h), float(y - h))))
    if not boxes:
        return m3d.CrossSection()
    return m3d.CrossSection.batch_boolean(boxes, m3d.OpType.Add)


def opening(cs: m3d.CrossSection, radius: float, segments: int) -> m3d.CrossSection:
    """Erode then dilate by ``radius`` (µm) with round joins of ``segments`` per turn."""
    return round_offset(round_offset(cs, -radius, segments), radius, segments)


@dataclass(frozen=True)
class Residue:
    """One connected piece changed by a closing or an opening.

    Attributes
    ----------
    piece : manifold3d.CrossSection
        The piece (µm).
    area : float, µm²
    centre : ndarray, shape (2,), float64, µm
        Area-weighted centroid (computed when first read: only error messages need it).
    extent : ndarray, shape (2,), float64, µm
        Width and height of its bounding box.
    turning : float, rad
        Total turning of the base corners it touches.
    allowed : bool
        True if it is only the rounding (or filling) of a corner.
    """

    piece: m3d.CrossSection
    area: float
    extent: NDArray[np.float64]
    turning: float
    allowed: bool

    @cached_property
    def centre(self) -> NDArray[np.float64]:
        return _centroid(rings(self.piece))


def _centroid(rs: list[NDArray[np.float64]]) -> NDArray[np.float64]:
    tot = 0.0
    acc = np.zeros(2)
    for r in rs:
        x, y = r[:, 0], r[:, 1]
        xn, yn = np.roll(x, -1), np.roll(y, -1)
        cr = x * yn - xn * y
        acc += np.array([np.sum((x + xn) * cr), np.sum((y + yn) * cr)]) / 6.0
        tot += signed_area(r)
    if tot == 0.0:
        return np.asarray(np.vstack(rs).mean(axis=0), dtype=np.float64)
    return acc / tot


def _touching(points: NDArray[np.float64], rs: list[NDArray[np.float64]],
              tol: float = _ON_TOL) -> NDArray[np.bool_]:
    """Which points lie within ``tol`` (µm) of the boundary of the rings."""
    hit = np.zeros(len(points), dtype=bool)
    if len(points) == 0:
        return hit
    for r in rs:
        a = r
        b = np.roll(r, -1, axis=0)
        lo = np.minimum(a, b).min(axis=0) - tol
        hi = np.maximum(a, b).max(axis=0) + tol
        sel = np.flatnonzero(np.all((points >= lo) & (points <= hi), axis=1) & ~hit)
        if len(sel) == 0:
            continue
        p = points[sel][:, None, :]
        ab = (b - a)[None, :, :]
        t = np.einsum("ijk,ijk->ij", p - a[None], ab) / np.maximum(
            np.einsum("ijk,ijk->ij", ab, ab), 1e-300
        )
        t = np.clip(t, 0.0, 1.0)
        d = p - (a[None] + t[..., None] * ab)
        dist = np.sqrt(np.einsum("ijk,ijk->ij", d, d)).min(axis=1)
        hit[sel[dist <= tol]] = True
    return hit


def analyse_residue(
    base: m3d.CrossSection,
    changed: m3d.CrossSection,
    radius: float,
    kind: Literal["closing", "opening"],
    *,
    cut_strips: bool = True,
) -> list[Residue]:
    """Classify the pieces a closing adds to, or an opening removes from, ``base``.

    Parameters
    ----------
    base : manifold3d.CrossSection
        The region before the operation (µm).
    changed : manifold3d.CrossSection
        ``closing(base, radius)`` or ``opening(base, radius)``.
    radius : float, µm
        Radius of the operation.
    kind : {"closing", "opening"}
    cut_strips : bool
        Cut noise strips along edges before splitting into pieces (for the
        checks); False keeps the exact pieces (to add them as fillets).

    Returns
    -------
    list of Residue
        The pieces larger than the sliver threshold ``1e-5·radius²``.
    """
    # Offset noise can leave a strip ~1e-5 µm thin along a whole edge that joins
    # the residues of the edge's two corners into one piece touching a turning
    # of pi (seen on a plain 550 x 119 µm rectangle): subtracting a copy grown
    # by eps = 1e-4 radius cuts such strips and trims real pieces negligibly.
    eps = 1e-4 * radius if cut_strips else 0.0
    if not cut_strips:
        residue = changed - base if kind == "closing" else base - changed
    elif kind == "closing":
        residue = changed - base.offset(eps, m3d.JoinType.Miter)
    else:
        residue = base - changed.offset(eps, m3d.JoinType.Miter)
    if residue.is_empty():
        return []
    sliver = _SLIVER * radius**2
    pieces = [p for p in residue.decompose() if p.area() > sliver]
    if not pieces:
        return []
    want = -1.0 if kind == "closing" else 1.0
    pts_l, turn_l = [], []
    for r in rings(base):
        t = turning_angles(r)
        sel = t * want > 0
        pts_l.append(r[sel])
        turn_l.append(np.abs(t[sel]))
    pts = np.vstack(pts_l) if pts_l else np.zeros((0, 2))
    turns = np.concatenate(turn_l) if turn_l else np.zeros(0)
    out = []
    for p in pieces:
        rs = rings(p)
        if not rs:
            continue
        area = p.area()
        phi = float(turns[_touching(pts, rs, _ON_TOL + 2 * eps)].sum())
        if phi >= math.pi * (1.0 - 1e-9):
            allowed = False
        else:
            budget = radius**2 * (math.tan(phi / 2.0) - phi / 2.0)
            allowed = area <= budget * _AREA_SLACK + sliver
        x0, y0, x1, y1 = p.bounds()
        out.append(
            Residue(
                piece=p,
                area=area,
                extent=np.array([x1 - x0, y1 - y0]),
                turning=phi,
                allowed=allowed,
            )
        )
    return out
