"""How big a mesh will be, before it is built: :func:`estimate_mesh`.

A mesh asked for at a size far below the part's features (``1 nm`` on a
5 mm pivot) would need ~10^13 triangles; Triangle would try, and grow until
the machine runs out of memory.  The estimate integrates the element
density of the size field that :func:`geometry.mesh_outline` meshes to,

    n_tri ≈ ∫_part dA / (c h(x)²),   c = √3/4,
    h(x) = min(h_max, h_arc + g d(x))            (geometry._sizing),

in closed form away from the refined arcs (``A / (c h_max²)``) and over the
area ``A(d)`` of the part within distance ``d`` of them (polygon offsets,
a few of them, log-spaced) near the arcs, where the density changes.
Triangle's quality meshes are denser than the area limit by factors that
were measured on the presets (``*_DENSITY`` below; the test compares the
estimate with the meshes Triangle builds).

:func:`mesh_bound` bounds the estimate from above without the offsets, from
the arcs' lengths alone: the trapezoidal sum over ``A(d)`` has non-negative
weights (the density falls with ``d`` and is >= 0 inside the band), so it can
only grow when each ``A(d)`` is replaced by a larger area, here that of the
``d``-neighbourhood of each arc, at most ``2 d L + pi d^2`` for a curve of
length ``L`` (each chord of a polyline adds at most ``2 d`` times its length
to the neighbourhood of the chords before it).  A check that the bound passes
needs no estimate (1.5 ms against 45 ms on the paper's pivot).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from flexure.geometry._errors import GeometryError
from flexure.geometry._outline import Outline
from flexure.geometry._polyops import UM, round_offset, section_from_rings, signed_area
from flexure.geometry._sizing import arc_points, small_arcs

__all__ = ["BYTES_PER_TRIANGLE", "MeshEstimate", "available_memory", "estimate_mesh",
           "mesh_bound", "triangle_limit"]

#: Triangles per equilateral-area-limit cell of a uniform quality mesh (Triangle's
#: ``q30`` meshes average ~0.62 of the area limit on the presets).
UNIFORM_DENSITY = 1.62

#: The same for the graded band around the refined arcs (smaller triangles in the
#: transition, where the size field changes over a few elements).
GRADED_DENSITY = 10.0

#: Peak memory of meshing per triangle (Triangle's own structures, the numpy arrays and
#: the region tagging; ~170 B measured at 1.6-6.6 million triangles, rounded up).
BYTES_PER_TRIANGLE = 250

#: Vertices per triangle of a planar triangulation with holes (V ≈ T/2 + boundary).
VERTICES_PER_TRIANGLE = 0.58


@dataclass(frozen=True)
class MeshEstimate:
    """Expected size of a triangle mesh of an outline.

    Attributes
    ----------
    triangles : int
    vertices : int
    """

    triangles: int
    vertices: int

    @property
    def edges(self) -> int:
        """Edges, from Euler's formula for a planar mesh (E ≈ V + T)."""
        return self.vertices + self.triangles


def _sliver_points(sweep: float, r: float, sagitta: float) -> int:
    """Points along an arc of a sliver (:func:`_arc_slivers`)."""
    k = max(3, math.ceil(abs(sweep) / (2 * math.acos(max(0.0, 1 - sagitta / r)))) + 1) \
        if sagitta < r else 3
    return min(k, 64)


def _arc_slivers(outline: Outline, radius_max: float, sagitta: float) -> list[np.ndarray]:
    """Thin counter-clockwise polygons (µm) along every arc of radius <= radius_max."""
    out = []
    for start, centre, sweep, r in small_arcs(outline, radius_max):
        ring = arc_points(start, centre, sweep, _sliver_points(sweep, r, sagitta)) - centre
        poly = np.vstack([ring * 1.001 + centre, (ring * 0.999 + centre)[::-1]]) * UM
        out.append(poly if signed_area(poly) > 0 else poly[::-1])
    return out


def estimate_mesh(outline: Outline, max_edge: float, *, arc_edge: float | None = None,
                  arc_radius_max: float = math.inf, grading: float = 0.25) -> MeshEstimate:
    """Expected triangle and vertex counts of :func:`geometry.mesh_outline`, without meshing.

    Parameters are those of :func:`geometry.mesh_outline`.  The cost is a few
    polygon offsets of the arcs, independent of the mesh size, so it is safe
    to call with any size.

    Returns
    -------
    MeshEstimate
        Within a factor of about 1.5 of the mesh Triangle builds, for meshes that
        resolve the part (tested on the presets at 0.5-2x their default size).

    Notes
    -----
    An outline is immutable, so the estimate is kept for the last few (outline, sizes)
    asked for: a caller's check before meshing and :func:`geometry.mesh_outline`'s own
    check of the same mesh compute the offsets once.
    """
    return _estimate_mesh(outline, float(max_edge),
                          None if arc_edge is None else float(arc_edge),
                          float(arc_radius_max), float(grading))


def _band(h: float, a: float, grading: float) -> tuple[np.ndarray, np.ndarray]:
    """Distances ``d`` (m) from the arcs at which the graded band's area is summed, and
    the density excess ``1/(c s^2) - 1/(c h^2)`` (1/m^2) there, ``s = a + g d``."""
    c = math.sqrt(3.0) / 4.0
    band = (h - a) / grading  # distance at which the size reaches h
    ds = np.concatenate([[0.0], np.geomspace(a / 4, band, 16)])
    s = a + grading * ds
    return ds, 1.0 / (c * s * s) - 1.0 / (c * h * h)


def _graded_sum(f: np.ndarray, areas: np.ndarray) -> float:
    """``∫ f dA(d)`` by the trapezoidal rule in ``A`` (``areas[0] = 0``)."""
    return GRADED_DENSITY * float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(areas)))


def _check_sizes(max_edge: float, arc_edge: float | None) -> None:
    if not (math.isfinite(max_edge) and max_edge > 0.0):
        raise GeometryError(f"max_edge must be a finite length > 0 m, got {max_edge!r}")
    if arc_edge is not None and arc_edge < max_edge \
            and not (math.isfinite(arc_edge) and arc_edge > 0.0):
        raise GeometryError(f"arc edge must be a finite length > 0 m, got {arc_edge!r}")


def _counts(n: float) -> MeshEstimate:
    t = max(1, math.ceil(n))
    return MeshEstimate(triangles=t, vertices=max(3, math.ceil(VERTICES_PER_TRIANGLE * t)))


def mesh_bound(outline: Outline, max_edge: float, *, arc_edge: float | None = None,
               arc_radius_max: float = math.inf, grading: float = 0.25) -> MeshEstimate:
    """An upper bound of :func:`estimate_mesh` (its triangles and vertices), from the
    outline's area and its arcs' lengths (module docstring): a mesh this bound lets
    through, the estimate lets through.

    Parameters are those of :func:`estimate_mesh`.  Within a factor of 1.0-1.7 of it on
    the paper's pivot at fillet elements of 20-1 um (tests/flexure/test_resources.py).
    """
    h = float(max_edge)
    a = None if arc_edge is None else float(arc_edge)
    _check_sizes(h, a)
    c = math.sqrt(3.0) / 4.0
    area = float(outline.area)
    n = UNIFORM_DENSITY * area / (c * h * h)
    if a is not None and a < h:
        sagitta = h / 100
        arcs = []
        for _, _, sweep, r in small_arcs(outline, float(arc_radius_max)):
            step = abs(sweep) / (_sliver_points(sweep, r, sagitta) - 1)
            # the sliver lies within this distance of its arc: 0.1 % of r across, and
            # its chords' sagitta
            arcs.append((r * abs(sweep), max(0.001 * r, r - 0.999 * r * math.cos(step / 2))))
        if arcs:
            ds, f = _band(h, a, float(grading))
            near = np.array([sum(2 * (d + w) * length + math.pi * (d + w) ** 2
                                 for length, w in arcs) for d in ds])
            # and at most the part (flattened to h / 100, within that of its perimeter)
            areas = np.minimum(near, area + sagitta * float(outline.perimeter))
            areas[0] = 0.0
            n += _graded_sum(f, areas)
    return _counts(n)


@functools.lru_cache(maxsize=8)
def _estimate_mesh(outline: Outline, max_edge: float, arc_edge: float | None,
                   arc_radius_max: float, grading: float) -> MeshEstimate:
    h = float(max_edge)
    _check_sizes(h, arc_edge)
    c = math.sqrt(3.0) / 4.0
    area = float(outline.area)
    n = UNIFORM_DENSITY * area / (c * h * h)
    if arc_edge is not None and float(arc_edge) < h:
        a = float(arc_edge)
        slivers = _arc_slivers(outline, arc_radius_max, sagitta=h / 100)
        if slivers:
            ds, f = _band(h, a, grading)
            part = section_from_rings([p * UM for p in outline.flatten(h / 100)])
            arcs = section_from_rings(slivers)
            areas = [0.0]
            for d in ds[1:]:
                near = round_offset(arcs, d * UM, 32) ^ part
                areas.append(near.area() / UM**2)
            # ∫ (1/(c s²) - 1/(c h²)) dA(d), s = a + g d, trapezoidal in A.
            n += _graded_sum(f, np.asarray(areas))
    return _counts(n)


def available_memory() -> int | None:
    """Memory this process can still take without swapping, bytes (None: unknown).

    ``MemAvailable`` of ``/proc/meminfo`` (Linux), else the physical memory.
    """
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        import os

        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):
        return None


def triangle_limit() -> int | None:
    """Largest triangle mesh that fits in :func:`available_memory` (None: unknown)."""
    mem = available_memory()
    return None if mem is None else mem // BYTES_PER_TRIANGLE
