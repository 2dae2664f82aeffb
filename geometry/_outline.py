"""The ``Outline`` and ``Contour`` value types: exact contours with true arcs."""

from __future__ import annotations

from dataclasses import dataclass

import manifold3d as m3d
import numpy as np
from numpy.typing import NDArray

from flexure.geometry._arcs import bulge_area, bulge_bounds, bulge_flatten, bulge_lengths
from flexure.geometry._errors import GeometryError

__all__ = ["Contour", "Outline"]


def _frozen(a: NDArray[np.float64]) -> NDArray[np.float64]:
    a = np.array(a, dtype=np.float64)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Contour:
    """One closed boundary curve made of straight segments and circular arcs.

    Attributes
    ----------
    vertices : ndarray, shape (n, 2), float64, m
        Segment start points, not repeated at the end.  Material lies on the
        left: outer contours run counter-clockwise, holes clockwise.
    bulges : ndarray, shape (n,), float64, dimensionless
        DXF bulge of the segment from ``vertices[i]`` to ``vertices[(i+1) % n]``:
        0 for a straight segment, ``tan(θ/4)`` for an arc of signed sweep ``θ``
        (positive counter-clockwise).
    is_hole : bool
        True for an inner boundary (a hole in the material).
    """

    vertices: NDArray[np.float64]
    bulges: NDArray[np.float64]
    is_hole: bool

    def __post_init__(self) -> None:
        v = _frozen(self.vertices)
        b = _frozen(self.bulges)
        if v.ndim != 2 or v.shape[1] != 2 or b.shape != (len(v),) or len(v) < 2:
            raise GeometryError(
                f"Contour: vertices must be (n, 2) and bulges (n,), got {v.shape} and {b.shape}"
            )
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "bulges", b)

    @property
    def signed_area(self) -> float:
        """Exact enclosed area (m²), positive for outer contours, negative for holes."""
        return bulge_area(self.vertices, self.bulges)

    @property
    def perimeter(self) -> float:
        """Exact length of the contour (m), arcs measured along the arc."""
        return float(bulge_lengths(self.vertices, self.bulges).sum())

    @property
    def n_arcs(self) -> int:
        """Number of arc segments."""
        return int(np.count_nonzero(self.bulges))

    @property
    def bounds(self) -> NDArray[np.float64]:
        """Exact bounding box ``[[xmin, ymin], [xmax, ymax]]``, shape (2, 2), m."""
        return bulge_bounds(self.vertices, self.bulges)

    def flatten(self, sagitta_tolerance: float) -> NDArray[np.float64]:
        """Polyline with each arc split into chords of error <= ``sagitta_tolerance``.

        Parameters
        ----------
        sagitta_tolerance : float, m
            Largest distance between a chord and its arc, > 0.

        Returns
        -------
        ndarray, shape (k, 2), float64, m
            Closed polyline (not repeated at the end), same orientation;
            every point lies on the exact contour.
        """
        if not sagitta_tolerance > 0.0:
            raise GeometryError(f"sagitta_tolerance must be > 0, got {sagitta_tolerance!r}")
        return bulge_flatten(self.vertices, self.bulges, sagitta_tolerance)


@dataclass(frozen=True, eq=False)
class Outline:
    """A planar part outline: one connected region, possibly with holes.

    Build with :func:`geometry.build_outline`.

    Attributes
    ----------
    section : manifold3d.CrossSection
        The discretised region in metres (arcs as the polygons manifold made).
        Note: manifold rounds boolean/offset results to ~5e-9 units, i.e. 5 nm
        in metres; scale to µm before further booleans if that matters.
    contours : tuple of Contour
        Exact boundary, outer contour(s) first, then holes.
    fillet_radius, kerf, min_feature : float, m
        The construction parameters (for reference).  When ``kerf > 0`` the
        contours are the kerf-compensated laser path (material grown by kerf/2).
    """

    section: m3d.CrossSection
    contours: tuple[Contour, ...]
    fillet_radius: float = 0.0
    kerf: float = 0.0
    min_feature: float = 0.0

    @property
    def outer(self) -> tuple[Contour, ...]:
        """The outer contours (one for a valid outline)."""
        return tuple(c for c in self.contours if not c.is_hole)

    @property
    def holes(self) -> tuple[Contour, ...]:
        """The hole contours."""
        return tuple(c for c in self.contours if c.is_hole)

    @property
    def area(self) -> float:
        """Exact material area (m²): outer areas minus hole areas, arcs exact."""
        return float(sum(c.signed_area for c in self.contours))

    @property
    def perimeters(self) -> tuple[float, ...]:
        """Exact length of each contour (m), in the order of ``contours``."""
        return tuple(c.perimeter for c in self.contours)

    @property
    def perimeter(self) -> float:
        """Total exact boundary length (m), holes included."""
        return float(sum(self.perimeters))

    @property
    def bounds(self) -> NDArray[np.float64]:
        """Exact bounding box ``[[xmin, ymin], [xmax, ymax]]``, shape (2, 2), float64, m."""
        b = np.array([c.bounds for c in self.contours])
        return np.array([b[:, 0].min(axis=0), b[:, 1].max(axis=0)])

    @property
    def size(self) -> NDArray[np.float64]:
        """Overall width and height ``[w, h]``, shape (2,), float64, m."""
        b = self.bounds
        return np.asarray(b[1] - b[0], dtype=np.float64)

    @property
    def n_arcs(self) -> int:
        """Total number of arc segments."""
        return sum(c.n_arcs for c in self.contours)

    def __reduce__(self) -> tuple[object, tuple[object, ...]]:
        """Pickle support (e.g. back from a worker process): manifold3d's
        ``CrossSection`` does not pickle, so its polygons are sent and the section is
        rebuilt from them."""
        polygons = [np.asarray(p, dtype=np.float64) for p in self.section.to_polygons()]
        return (_rebuilt_outline, (polygons, self.contours, self.fillet_radius, self.kerf,
                                   self.min_feature))

    def flatten(self, sagitta_tolerance: float) -> list[NDArray[np.float64]]:
        """All contours as polylines, arcs re-discretised.

        Parameters
        ----------
        sagitta_tolerance : float, m
            Largest chord-to-arc distance, > 0.  The area of the polygons
            converges to :attr:`area` as the tolerance goes to 0 (error about
            ``(2/3)·L_arcs·sagitta`` for a total arc length ``L_arcs``).

        Returns
        -------
        list of ndarray, shape (k, 2), float64, m
            One closed polyline per contour (same order and orientation).
        """
        return [c.flatten(sagitta_tolerance) for c in self.contours]


def _rebuilt_outline(polygons: list[NDArray[np.float64]], contours: tuple[Contour, ...],
                     fillet_radius: float, kerf: float, min_feature: float) -> Outline:
    """The :class:`Outline` of :meth:`Outline.__reduce__`.  The section is rebuilt in
    micrometres and scaled back: manifold3d 3.x rounds a new section's vertices to ~5e-9
    of its units (nm in metres), in micrometres to ~5e-15 m, i.e. to the same vertices."""
    from flexure.geometry._polyops import section_from_rings

    um = section_from_rings([np.asarray(p, dtype=np.float64) * 1e6 for p in polygons])
    return Outline(um.scale((1e-6, 1e-6)), contours, fillet_radius, kerf, min_feature)
