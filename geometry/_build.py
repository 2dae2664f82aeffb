"""``build_outline``: union, fillet, holes, manufacturability checks, kerf, arcs."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple, TypeAlias

import manifold3d as m3d
import numpy as np
from numpy.typing import ArrayLike

from flexure.geometry._arcs import recover_arcs
from flexure.geometry._errors import GeometryError
from flexure.geometry._morphology import Residue, analyse_residue, closing, opening
from flexure.geometry._outline import Contour, Outline
from flexure.geometry._polyops import (
    UM,
    as_polygon,
    fmt_mm,
    fmt_um,
    hole_count,
    rings,
    round_offset,
    section_from_rings,
    signed_area,
)

__all__ = ["Circle", "HoleSpec", "build_outline"]


class Circle(NamedTuple):
    """A circular hole.

    Attributes
    ----------
    centre : tuple of float, shape (2,), m
    radius : float, m
    """

    centre: tuple[float, float]
    radius: float


HoleSpec: TypeAlias = Circle | tuple[ArrayLike, float] | ArrayLike
"""A hole: a :class:`Circle`, a ``((x, y), r)`` pair, or a polygon ``(k, 2)`` in m."""


def _check_length(name: str, value: float) -> float:
    v = float(value)
    if not (math.isfinite(v) and v >= 0.0):
        raise GeometryError(f"{name} must be a finite length >= 0 m, got {value!r}")
    return v


def _is_circle(h: object) -> bool:
    if isinstance(h, Circle):
        return True
    if isinstance(h, (tuple, list)) and len(h) == 2:
        return np.ndim(h[1]) == 0 and np.shape(h[0]) == (2,)
    return False


def _hole_section(h: HoleSpec, i: int, segments: int) -> m3d.CrossSection:
    if _is_circle(h):
        centre, radius = h  # type: ignore[misc, str-unpack]
        c = np.asarray(centre, dtype=np.float64) * UM
        r = float(np.asarray(radius, dtype=np.float64)) * UM
        if not (math.isfinite(r) and r > 0.0 and np.all(np.isfinite(c))):
            raise GeometryError(f"holes[{i}]: circle needs a finite centre and radius > 0")
        return m3d.CrossSection.circle(r, segments).translate((float(c[0]), float(c[1])))
    return section_from_rings([as_polygon(h, f"holes[{i}]") * UM])  # type: ignore[arg-type]


def _describe(res: list[Residue], limit: int = 3) -> str:
    bad = sorted((r for r in res if not r.allowed), key=lambda r: -r.area)
    parts = [
        f"near {fmt_mm(r.centre)} (region {fmt_um(r.extent[0])} × {fmt_um(r.extent[1])})"
        for r in bad[:limit]
    ]
    more = f" and {len(bad) - limit} more" if len(bad) > limit else ""
    return "; ".join(parts) + more


def _regions_message(pieces: list[m3d.CrossSection]) -> str:
    parts = []
    for k, p in enumerate(pieces[:4]):
        x0, y0, x1, y1 = p.bounds()
        parts.append(
            f"region {k + 1} spans {fmt_mm((x0, y0))} to {fmt_mm((x1, y1))}"
            f" (area {p.area() / 1e6:.4g} mm²)"
        )
    return "; ".join(parts) + (" ..." if len(pieces) > 4 else "")


def _require_connected(cs: m3d.CrossSection, stage: str) -> None:
    pieces = cs.decompose()
    if len(pieces) != 1:
        raise GeometryError(
            f"{stage} must form exactly one connected region, found {len(pieces)}: "
            f"{_regions_message(pieces)}"
        )


def build_outline(
    solids: Sequence[ArrayLike],
    holes: Sequence[HoleSpec] = (),
    *,
    fillet_radius: float = 0.0,
    kerf: float = 0.0,
    min_feature: float = 0.0,
    circle_segments: int = 256,
) -> Outline:
    """Union polygons, fillet the inner corners, cut holes, check, compensate kerf.

    Steps (manifold3d ``CrossSection``, computed in µm):

    1. union of ``solids``; it must be one connected region;
    2. if ``fillet_radius > 0``: morphological closing (offset ``+r`` then
       ``−r``, round joins), which gives every concave corner a fillet of
       radius ``r`` tangent to both edges while convex corners stay sharp;
       anything else the closing would fill (a gap or notch narrower than
       ``2r``) raises :class:`GeometryError`;
    3. subtract ``holes`` (after filleting: hole edges are not filleted);
       the result must still be one region;
    4. if ``min_feature > 0``: no material narrower than ``min_feature``
       (pieces an opening of radius ``min_feature/2`` removes beyond the
       rounding of a convex corner) and no gap narrower than
       ``max(min_feature, kerf)`` (pieces the closing fills beyond a concave
       corner);
    5. if ``kerf > 0``: kerf compensation — the material is grown outward by
       ``kerf/2`` (round joins; holes shrink by ``kerf/2``).  The returned
       contours are then the *laser path*: a beam removing ``kerf/2`` on each
       side of that path leaves exactly the designed part (step 3).  Convex
       corners of the path become arcs of radius ``kerf/2``, fillets shrink to
       ``r − kerf/2``;
    6. the arcs (fillets, holes, kerf corners) are recovered exactly from
       the polygons (see :class:`Outline`).

    Parameters
    ----------
    solids : sequence of array_like, each shape (k, 2), float, m
        Simple polygons (either orientation) to union: beams, connectors, pads.
    holes : sequence of Circle, ((x, y), r) or array_like (k, 2), m
        Regions to subtract.
    fillet_radius : float, m
        Radius of the inner-corner fillets, >= 0.
    kerf : float, m
        Laser kerf width (full width of the cut), >= 0.  See step 5.
    min_feature : float, m
        Smallest allowed material width and gap, >= 0 (0 disables the check).
    circle_segments : int
        Segments per full turn for holes and round joins (>= 16); also sets
        the largest per-vertex turning (``2π/circle_segments``) recognised
        as part of an arc.

    Returns
    -------
    Outline

    Raises
    ------
    GeometryError
        Bad arguments; not one connected region; a gap closed by the fillet;
        a feature below ``min_feature``; a gap narrower than the kerf.  The
        message gives the location in mm and the violated limit.
    """
    r = _check_length("fillet_radius", fillet_radius) * UM
    k = _check_length("kerf", kerf) * UM
    d = _check_length("min_feature", min_feature) * UM
    if int(circle_segments) != circle_segments or circle_segments < 16:
        raise GeometryError(f"circle_segments must be an integer >= 16, got {circle_segments!r}")
    nseg = int(circle_segments)
    if len(solids) == 0:
        raise GeometryError("solids: at least one polygon is needed")
    polys = [as_polygon(s, f"solids[{i}]") * UM for i, s in enumerate(solids)]
    union = section_from_rings(polys)
    _require_connected(union, "the solids")

    # 2. Fillets: keep only the corner pieces of the closing (it also leaves
    # nm-sized bumps at convex corners, which are dropped as slivers).
    filleted = union
    if r > 0.0:
        closed = closing(union, r, nseg)
        bad = [x for x in analyse_residue(union, closed, r, "closing") if not x.allowed]
        if bad:
            raise GeometryError(
                f"fillet_radius {fmt_um(r)} closes a gap or notch narrower than "
                f"2·fillet_radius = {fmt_um(2 * r)}: {_describe(bad)}; "
                "reduce fillet_radius or widen the gap"
            )
        # Checked on the residue with edge-noise strips cut; added as exact pieces.
        res = analyse_residue(union, closed, r, "closing", cut_strips=False)
        if res:
            filleted = m3d.CrossSection.batch_boolean(
                [union, *[x.piece for x in res]], m3d.OpType.Add
            )

    # 3. Holes.
    part = filleted
    if holes:
        cut = [_hole_section(h, i, nseg) for i, h in enumerate(holes)]
        part = m3d.CrossSection.batch_boolean([filleted, *cut], m3d.OpType.Subtract)
    if part.is_empty():
        raise GeometryError("the holes remove all material")
    _require_connected(part, "the part (solids minus holes)")

    # 4. Minimum feature size.
    shrink = 1.0 - 1e-6  # a width or gap exactly at the limit passes
    if d > 0.0:
        rho = d / 2 * shrink
        res = analyse_residue(part, opening(part, rho, nseg), rho, "opening")
        if not all(x.allowed for x in res):
            raise GeometryError(
                f"material narrower than min_feature = {fmt_um(d)}: {_describe(res)}"
            )
    gap = max(d, k)
    if gap > 0.0:
        rho = gap / 2 * shrink
        res = analyse_residue(part, closing(part, rho, nseg), rho, "closing")
        if not all(x.allowed for x in res):
            what = "min_feature" if d >= k else "kerf"
            raise GeometryError(f"gap narrower than {what} = {fmt_um(gap)}: {_describe(res)}")

    # 5. Kerf compensation.
    path = part
    if k > 0.0:
        path = round_offset(part, k / 2, nseg)
        _require_connected(path, "the kerf-compensated laser path")
        if hole_count(path) != hole_count(part):
            raise GeometryError(
                f"kerf compensation (kerf {fmt_um(k)}) closes a hole or gap: the laser path has "
                f"{hole_count(path)} holes instead of {hole_count(part)}"
            )

    # 6. Exact contours.
    max_turn = 2 * math.pi / nseg * (1 + 1e-3)
    contours = []
    for ring in sorted(rings(path), key=lambda q: -signed_area(q)):
        v, b = recover_arcs(ring, max_turn)
        contours.append(Contour(vertices=v / UM, bulges=b, is_hole=signed_area(ring) < 0))
    return Outline(
        section=path.scale((1.0 / UM, 1.0 / UM)),
        contours=tuple(contours),
        fillet_radius=r / UM,
        kerf=k / UM,
        min_feature=d / UM,
    )
