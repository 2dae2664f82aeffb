"""Element-size field graded from the small arcs of an outline (fillets), internal.

Stress concentrates at the fillets of a laser-cut flexure, so a mesh that is
uniform at the size the beams need under-resolves the peak: on the paper's
pivot the plate model's peak von Mises is 647 MPa with uniform 25 um
elements, 740 MPa with 8 um and 782 MPa with 5 um (699k DOF); graded from
5 um on the fillets it is 782 MPa with 113k DOF, and 802 MPa from 2.5 um.  The size field

    h(x) = min(h_max, h_arc + g * d(x))

with ``d`` the distance to the nearest arc of radius <= ``radius_max`` puts
elements of edge ``h_arc`` on the fillets and grows them by ``g`` per unit
distance (``g = 0.25``: the size doubles over four fillet-sized elements)
back to ``h_max`` - the classical graded mesh of a notch (Zienkiewicz & Zhu,
"The superconvergent patch recovery and a posteriori error estimates",
IJNME 33, 1992: the size follows the stress gradient).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from flexure.geometry._arcs import arc_centres
from flexure.geometry._errors import GeometryError
from flexure.geometry._outline import Outline

__all__ = ["ArcSizing", "arc_points", "arc_sizing", "small_arcs"]


@dataclass(frozen=True, eq=False)
class ArcSizing:
    """Size field graded from sample points on arcs (all lengths in one unit).

    Attributes
    ----------
    points : ndarray, shape (k, 2), float64
        Samples on the refined arcs.
    edge : float
        Element edge on the arcs.
    grading : float
        Growth of the edge per unit distance from the arcs.
    max_edge : float
        Edge far from the arcs.
    """

    points: NDArray[np.float64]
    edge: float
    grading: float
    max_edge: float
    _tree: cKDTree | None = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_tree", cKDTree(self.points) if len(self.points) else None)

    def __call__(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """Target edge at points ``x`` (shape (m, 2)) -> shape (m,)."""
        tree = self._tree
        if tree is None:
            return np.full(len(x), self.max_edge)
        # Beyond the distance where the size reaches max_edge (with a margin far above
        # rounding) the nearest sample does not matter: the tree stops looking (inf).
        reach = (self.max_edge - self.edge) / self.grading * (1.0 + 1e-9) \
            if self.grading > 0 else math.inf
        d, _ = tree.query(x, distance_upper_bound=reach)
        return np.asarray(np.minimum(self.max_edge, self.edge + self.grading * d),
                          dtype=np.float64)


def small_arcs(outline: Outline, radius_max: float = math.inf
               ) -> Iterator[tuple[NDArray[np.float64], NDArray[np.float64], float, float]]:
    """Every arc of ``outline`` with radius <= ``radius_max``: ``(start, centre, sweep, r)``.

    ``start`` and ``centre`` are (2,) points (the outline's unit), ``sweep`` the signed
    angle (rad), ``r`` the radius.
    """
    for c in outline.contours:
        v, b = c.vertices, c.bulges
        if not np.any(b):
            continue
        sweep, radius, centre = arc_centres(v, b)
        for i in np.flatnonzero(b):
            if float(radius[i]) <= radius_max:
                yield v[i], centre[i], float(sweep[i]), float(radius[i])


def arc_points(start: NDArray[np.float64], centre: NDArray[np.float64], sweep: float,
               k: int) -> NDArray[np.float64]:
    """``k`` points evenly along the arc from ``start`` about ``centre`` by ``sweep`` rad,
    ends included: shape (k, 2)."""
    t = sweep * np.linspace(0.0, 1.0, k)
    p = start - centre
    cos, sin = np.cos(t), np.sin(t)
    return np.column_stack([p[0] * cos - p[1] * sin, p[0] * sin + p[1] * cos]) + centre


def arc_sizing(outline: Outline, edge: float, max_edge: float, *,
               radius_max: float = math.inf, grading: float = 0.25,
               scale: float = 1.0) -> ArcSizing:
    """The size field of ``outline`` refined to ``edge`` on its arcs of radius <= radius_max.

    Parameters
    ----------
    outline : Outline
    edge : float, m
        Element edge on the arcs, > 0.
    max_edge : float, m
        Edge away from the arcs, >= edge.
    radius_max : float, m
        Only arcs of at most this radius are refined (fillets, not pad holes).
    grading : float
        Edge growth per unit distance, in (0, 1].
    scale : float
        Factor applied to all lengths of the result (e.g. 1e6 for µm).

    Returns
    -------
    ArcSizing
        In the unit ``m * scale``.
    """
    if not (math.isfinite(edge) and edge > 0):
        raise GeometryError(f"arc edge must be a finite length > 0 m, got {edge!r}")
    if not (math.isfinite(max_edge) and max_edge >= edge):
        raise GeometryError(f"max_edge = {max_edge!r} m must be >= the arc edge {edge!r} m")
    if not 0 < grading <= 1:
        raise GeometryError(f"grading must be in (0, 1], got {grading!r}")
    spacing = edge / 2
    samples = [arc_points(start, centre, sweep,
                          max(2, math.ceil(abs(sweep) * r / spacing) + 1))
               for start, centre, sweep, r in small_arcs(outline, radius_max)]
    pts = np.vstack(samples) * scale if samples else np.zeros((0, 2))
    return ArcSizing(pts, edge * scale, grading, max_edge * scale)
