"""Closed polylines with DXF-style bulges: arc recovery and exact measures (internal).

A contour is ``vertices (n, 2)`` and ``bulges (n,)``; segment ``i`` runs from
vertex ``i`` to vertex ``(i + 1) % n`` and is straight when ``bulges[i] == 0``,
else a circular arc of signed sweep ``θ = 4·atan(bulge)`` (positive =
counter-clockwise, as in DXF LWPOLYLINE).  The functions are unit-agnostic:
lengths come out in the unit of the vertices.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from flexure.geometry._polyops import signed_area, turning_angles

__all__ = [
    "arc_centres",
    "bulge_area",
    "bulge_bounds",
    "bulge_flatten",
    "bulge_lengths",
    "fit_circle",
    "recover_arcs",
]

_LEN_RTOL = 1e-4  # equal chord lengths (relative); manifold's grid gives ~1e-8
_TURN_RTOL = 1e-3  # equal turning angles (relative)
_FIT_ATOL = 1e-5  # points on the fitted circle: absolute part (vertex unit, µm in use)
_FIT_RTOL = 1e-6  # ... and part relative to the radius


def fit_circle(points: NDArray[np.float64]) -> tuple[NDArray[np.float64], float]:
    """Least-squares circle through points (algebraic fit + Gauss-Newton).

    Parameters
    ----------
    points : ndarray, shape (k, 2), float64, k >= 3

    Returns
    -------
    centre : ndarray, shape (2,), float64
    radius : float
        In the unit of ``points``; ``nan`` if the points are collinear.
    """
    origin = points.mean(axis=0)
    q = points - origin
    scale = float(np.max(np.abs(q)))
    if scale == 0.0:
        return origin, math.nan
    q = q / scale
    a = np.column_stack([q, np.ones(len(q))])
    rhs = -(q**2).sum(axis=1)
    sol, *_ = np.linalg.lstsq(a, rhs, rcond=None)
    c = -0.5 * sol[:2]
    r2 = float(c @ c - sol[2])
    if not np.all(np.isfinite(c)) or r2 <= 0.0:
        return origin, math.nan
    r = math.sqrt(r2)
    for _ in range(4):
        d = q - c
        dist = np.hypot(d[:, 0], d[:, 1])
        if np.any(dist == 0.0):
            break
        res = dist - r
        jac = np.column_stack([-d / dist[:, None], -np.ones(len(q))])
        step, *_ = np.linalg.lstsq(jac, -res, rcond=None)
        c = c + step[:2]
        r = r + float(step[2])
    return origin + c * scale, r * scale


def _on_circle(points: NDArray[np.float64], centre: NDArray[np.float64], radius: float) -> bool:
    if not math.isfinite(radius):
        return False
    dist = np.hypot(*(points - centre).T)
    return bool(np.max(np.abs(dist - radius)) <= _FIT_ATOL + _FIT_RTOL * radius)


def _sweep(points: NDArray[np.float64], centre: NDArray[np.float64]) -> float:
    v = points - centre
    a, b = v[:-1], v[1:]
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    dot = np.einsum("ij,ij->i", a, b)
    return float(np.arctan2(cross, dot).sum())


def recover_arcs(
    ring: NDArray[np.float64], max_turn: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Replace chains of polygon edges that discretise circular arcs by true arcs.

    A chain is a run of >= 2 consecutive edges of equal length (relative
    tolerance 1e-4) with equal non-zero turning angles (relative tolerance
    1e-3) not larger than ``max_turn`` at the vertices between them; it is
    accepted if all its points lie on the least-squares circle within
    ``1e-5 + 1e-6·R`` (vertex unit, i.e. 1e-11 m + 1e-6·R when in µm).  One
    shorter edge at either end whose far point is also on the circle (the
    last, partial step of an offset's round join) is absorbed.  A contour that
    is entirely one regular chain becomes two half-arcs.

    Parameters
    ----------
    ring : ndarray, shape (n, 2), float64
        Closed polyline (not repeated at the end), duplicate and collinear
        vertices already removed.
    max_turn : float, rad
        Largest turning angle per vertex that can belong to an arc.

    Returns
    -------
    vertices : ndarray, shape (m, 2), float64
        Subset of ``ring`` (same order and orientation).
    bulges : ndarray, shape (m,), float64
        Bulge of the segment from ``vertices[i]`` to ``vertices[(i+1) % m]``.
    """
    n = len(ring)
    if n < 3:
        return ring.copy(), np.zeros(n)
    length = np.hypot(*(np.roll(ring, -1, axis=0) - ring).T)  # edge i: i -> i+1
    turn = turning_angles(ring)  # at vertex i, between edges i-1 and i
    prev_len = np.roll(length, 1)
    cand = (
        (np.abs(turn) > 1e-12)
        & (np.abs(turn) <= max_turn)
        & (np.abs(length - prev_len) <= _LEN_RTOL * np.maximum(length, prev_len))
    )
    if cand.all() and np.allclose(turn, turn[0], rtol=_TURN_RTOL, atol=0.0):
        centre, radius = fit_circle(ring)
        if _on_circle(ring, centre, radius):
            h = n // 2
            closed = np.vstack([ring, ring[:1]])
            s1 = _sweep(closed[: h + 1], centre)
            s2 = _sweep(closed[h:], centre)
            return ring[[0, h]].copy(), np.array([math.tan(s1 / 4.0), math.tan(s2 / 4.0)])
    if cand.all():
        cand[0] = False
    start = int(np.flatnonzero(~cand)[0])
    ring = np.roll(ring, -start, axis=0)
    length = np.roll(length, -start)
    turn = np.roll(turn, -start)
    cand = np.roll(cand, -start)

    used = np.zeros(n, dtype=bool)  # edges already in an arc
    arc_len = np.zeros(n, dtype=int)  # number of edges of the arc starting at a vertex
    arc_bulge = np.zeros(n)
    i = 1
    while i < n:
        if not cand[i]:
            i += 1
            continue
        j = i
        while (
            j + 1 < n
            and cand[j + 1]
            and abs(turn[j + 1] - turn[i]) <= _TURN_RTOL * abs(turn[i])
            and abs(length[j + 1] - length[i]) <= _LEN_RTOL * length[i]
        ):
            j += 1
        s, e = i - 1, j + 1  # arc from point s to point e (e may be n == 0)
        idx = np.arange(s, e + 1) % n
        centre, radius = fit_circle(ring[idx])
        if _on_circle(ring[idx], centre, radius) and not used[idx[:-1]].any():
            sign = math.copysign(1.0, turn[i])
            chord = length[i]
            # Absorb one partial chord at each end (round-join remainder).
            ps = (s - 1) % n
            if (
                not used[ps]
                and length[ps] <= chord * (1 + _LEN_RTOL)
                and turn[s] * sign > 0
                and abs(turn[s]) <= max_turn
                and _on_circle(ring[[ps]], centre, radius)
                and ps != e % n
            ):
                s -= 1
            pe = e % n
            if (
                not used[pe]
                and length[pe] <= chord * (1 + _LEN_RTOL)
                and turn[pe] * sign > 0
                and abs(turn[pe]) <= max_turn
                and _on_circle(ring[[(e + 1) % n]], centre, radius)
                and (e + 1) % n != s % n
            ):
                e += 1
            idx = np.arange(s, e + 1) % n
            sweep = _sweep(ring[idx], centre)
            used[idx[:-1]] = True
            arc_len[s % n] = e - s
            arc_bulge[s % n] = math.tan(sweep / 4.0)
        i = j + 1

    # Walk the ring from a vertex that starts a segment (not inside an arc).
    inside = np.zeros(n, dtype=bool)
    for v in np.flatnonzero(arc_len):
        inside[(v + np.arange(1, arc_len[v])) % n] = True
    first = int(np.flatnonzero(~inside)[0])
    verts: list[int] = []
    bulges: list[float] = []
    k = first
    walked = 0
    while walked < n:
        verts.append(k)
        if arc_len[k]:
            bulges.append(float(arc_bulge[k]))
            step = int(arc_len[k])
        else:
            bulges.append(0.0)
            step = 1
        walked += step
        k = (k + step) % n
    return _merge_arcs(ring[verts].copy(), np.asarray(bulges, dtype=np.float64))


def _merge_arcs(
    v: NDArray[np.float64], b: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Join consecutive arcs on the same circle (same turning sense) into one.

    A one-chord piece (sweep < 0.1 rad) has a poorly determined centre, so it
    is matched within 1e-3·R; longer arcs within the fit tolerance.
    """
    while len(v) > 2:
        sweep, radius, centre = arc_centres(v, b)
        arc = b != 0
        if np.count_nonzero(arc) < 2:
            break
        nxt = np.roll(np.arange(len(v)), -1)
        both = arc & arc[nxt]
        r = np.where(both, radius, 1.0)
        rn = np.where(both, radius[nxt], 1.0)
        small = np.minimum(np.abs(sweep), np.abs(sweep[nxt])) < 0.1
        tol = np.where(small, 1e-3 * r, _FIT_ATOL + _FIT_RTOL * r)
        dc = np.hypot(*(np.where(both[:, None], centre - centre[nxt], 0.0)).T)
        same = (
            both
            & (np.sign(b) == np.sign(b[nxt]))
            & (np.abs(r - rn) <= tol)
            & (dc <= tol)
            & (np.abs(sweep + sweep[nxt]) < 1.5 * math.pi)
        )
        if not same.any():
            break
        i = int(np.flatnonzero(same)[0])
        j = int(nxt[i])
        b = b.copy()
        b[i] = math.tan((sweep[i] + sweep[j]) / 4.0)
        v, b = np.delete(v, j, axis=0), np.delete(b, j)
    return v, b


def _chords(vertices: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    d = np.roll(vertices, -1, axis=0) - vertices
    return d, np.hypot(d[:, 0], d[:, 1])


def arc_centres(
    vertices: NDArray[np.float64], bulges: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Sweep, radius and centre of every segment.

    Parameters
    ----------
    vertices : ndarray, shape (n, 2), float64
    bulges : ndarray, shape (n,), float64

    Returns
    -------
    sweep : ndarray, shape (n,), float64, rad
        ``4·atan(bulge)``, 0 for straight segments.
    radius : ndarray, shape (n,), float64
        ``inf`` for straight segments.
    centre : ndarray, shape (n, 2), float64
        ``nan`` for straight segments.
    """
    d, c = _chords(vertices)
    sweep = 4.0 * np.arctan(bulges)
    arc = bulges != 0.0
    half = np.where(arc, sweep / 2.0, 1.0)
    radius = np.where(arc, c / (2.0 * np.abs(np.sin(half))), np.inf)
    left = np.column_stack([-d[:, 1], d[:, 0]]) / np.where(c > 0, c, 1.0)[:, None]
    h = np.where(arc, (c / 2.0) / np.tan(half), np.nan)
    centre = 0.5 * (vertices + np.roll(vertices, -1, axis=0)) + left * h[:, None]
    return sweep, radius, centre


def bulge_area(vertices: NDArray[np.float64], bulges: NDArray[np.float64]) -> float:
    """Exact signed area enclosed by a bulged contour (positive = CCW).

    Polygon (shoelace) area plus, for every arc of chord ``c`` and sweep
    ``θ``, the circular segment ``c²(θ − sin θ) / (8 sin²(θ/2))``.

    Parameters
    ----------
    vertices : ndarray, shape (n, 2), float64
    bulges : ndarray, shape (n,), float64

    Returns
    -------
    float
        In the vertex unit squared.
    """
    area = signed_area(vertices) if len(vertices) >= 3 else 0.0
    arc = bulges != 0.0
    if arc.any():
        _, c = _chords(vertices)
        th = 4.0 * np.arctan(bulges[arc])
        cc = c[arc]
        small = np.abs(th) < 1e-3
        num = np.where(small, th**3 / 6.0 - th**5 / 120.0 + th**7 / 5040.0, th - np.sin(th))
        area += float(np.sum(cc**2 * num / (8.0 * np.sin(th / 2.0) ** 2)))
    return area


def bulge_lengths(
    vertices: NDArray[np.float64], bulges: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Length of every segment (chord or arc length).

    Returns
    -------
    ndarray, shape (n,), float64
        In the vertex unit.
    """
    _, c = _chords(vertices)
    th = 4.0 * np.arctan(bulges)
    arc = bulges != 0.0
    half = np.where(arc, th / 2.0, 1.0)
    return np.where(arc, c * np.abs(half) / np.abs(np.sin(half)), c)


def bulge_flatten(
    vertices: NDArray[np.float64], bulges: NDArray[np.float64], sagitta: float
) -> NDArray[np.float64]:
    """Polyline through the contour with every arc split into equal chords.

    Each arc of radius ``R`` and sweep ``θ`` becomes ``ceil(|θ| / φ)`` chords
    with ``φ = min(2·acos(1 − sagitta/R), π/2)``, so that no chord deviates
    from its arc by more than ``sagitta``.  The new points lie on the arc.

    Parameters
    ----------
    vertices : ndarray, shape (n, 2), float64
    bulges : ndarray, shape (n,), float64
    sagitta : float
        Maximum chord error, vertex unit, > 0.

    Returns
    -------
    ndarray, shape (k, 2), float64
        Closed polyline, not repeated at the end, same orientation.
    """
    sweep, radius, centre = arc_centres(vertices, bulges)
    out: list[NDArray[np.float64]] = []
    for i in range(len(vertices)):
        out.append(vertices[i : i + 1])
        if bulges[i] == 0.0:
            continue
        r = float(radius[i])
        phi = 2.0 * math.acos(1.0 - sagitta / r) if sagitta < r else math.pi
        phi = min(phi, math.pi / 2.0)
        k = max(1, math.ceil(abs(float(sweep[i])) / phi - 1e-12))
        if k == 1:
            continue
        t = float(sweep[i]) * np.arange(1, k) / k
        v = vertices[i] - centre[i]
        cos, sin = np.cos(t), np.sin(t)
        pts = np.column_stack([v[0] * cos - v[1] * sin, v[0] * sin + v[1] * cos]) + centre[i]
        out.append(pts)
    return np.vstack(out)


def bulge_bounds(vertices: NDArray[np.float64], bulges: NDArray[np.float64]) -> NDArray[np.float64]:
    """Exact axis-aligned bounding box of a bulged contour.

    Returns
    -------
    ndarray, shape (2, 2), float64
        ``[[xmin, ymin], [xmax, ymax]]`` in the vertex unit.
    """
    pts = [vertices]
    sweep, radius, centre = arc_centres(vertices, bulges)
    for i in np.flatnonzero(bulges != 0.0):
        v = vertices[i] - centre[i]
        a0 = math.atan2(v[1], v[0])
        th = float(sweep[i])
        for k in range(4):
            ang = k * math.pi / 2.0
            rel = (ang - a0) % (2 * math.pi) if th > 0 else (a0 - ang) % (2 * math.pi)
            if rel < abs(th):
                pts.append(centre[i] + radius[i] * np.array([[math.cos(ang), math.sin(ang)]]))
    allp = np.vstack(pts)
    return np.array([allp.min(axis=0), allp.max(axis=0)])
