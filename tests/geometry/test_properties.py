"""Property tests over random combs and meanders of axis-aligned rectangles.

Shapes live on a 10 µm grid with every width and gap >= 30 µm (min_feature
25 µm) and fillets <= 10 µm (2r <= 20 µm < 30 µm), so they are always valid.
The independent reference is a raster of the 10 µm cells: the union area is
the count of covered cells, and the concave corners are the grid nodes with
exactly 3 of their 4 cells covered; each gets a non-interacting fillet of
area r²(1 − π/4) (tangent lengths 2r <= 20 µm fit on every >= 30 µm edge).
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

import geometry as g

from .test_vector_exports import dxf_polygons, net_area, svg_contours

U = 10e-6  # grid unit, m

Rect = tuple[int, int, int, int]  # x0, y0, x1, y1 in grid units


@st.composite
def shapes(draw: st.DrawFn) -> tuple[list[Rect], list[Rect]]:
    """Rectangles forming a comb (teeth on a spine) or a meander; and the teeth/beams."""
    n = draw(st.integers(1, 5))
    widths = draw(st.lists(st.integers(3, 12), min_size=n, max_size=n))
    gaps = draw(st.lists(st.integers(3, 12), min_size=n - 1, max_size=n - 1))
    xs = [0]
    for w, gap in zip(widths[:-1], gaps, strict=True):
        xs.append(xs[-1] + w + gap)
    if draw(st.booleans()):  # comb
        spine = draw(st.integers(3, 10))
        left, right = draw(st.integers(0, 8)), draw(st.integers(0, 8))
        heights = draw(st.lists(st.integers(3, 40), min_size=n, max_size=n))
        teeth = [(x, spine, x + w, spine + h) for x, w, h in zip(xs, widths, heights, strict=True)]
        solids = [(-left, 0, xs[-1] + widths[-1] + right, spine), *teeth]
        # Regions: the teeth without their 20 µm next to the fillets (a region edge
        # ending at a fillet's tangent point would make a tiny input angle).
        return solids, [(a, b + 2, c, d) for a, b, c, d in teeth]
    length = draw(st.integers(5, 40))  # meander: beams joined alternately top / bottom
    conn = draw(st.integers(3, 8))
    beams = [(x, 0, x + w, length) for x, w in zip(xs, widths, strict=True)]
    solids = list(beams)
    for i in range(n - 1):
        y0, y1 = (length, length + conn) if i % 2 == 0 else (-conn, 0)
        solids.append((xs[i], y0, xs[i + 1] + widths[i + 1], y1))
    return solids, [(a, b + 2, c, d - 2) for a, b, c, d in beams]


def raster(solids: list[Rect]) -> tuple[int, int]:
    """Covered cells and concave corners of the union (3 of 4 cells covered)."""
    x0 = min(r[0] for r in solids)
    y0 = min(r[1] for r in solids)
    nx = max(r[2] for r in solids) - x0
    ny = max(r[3] for r in solids) - y0
    grid = np.zeros((nx + 2, ny + 2), dtype=np.int64)
    for a, b, c, d in solids:
        grid[a - x0 + 1 : c - x0 + 1, b - y0 + 1 : d - y0 + 1] = 1
    quad = grid[:-1, :-1] + grid[1:, :-1] + grid[:-1, 1:] + grid[1:, 1:]
    return int(grid.sum()), int(np.sum(quad == 3))


def poly(r: Rect) -> NDArray[np.float64]:
    a, b, c, d = r
    return np.array([[a, b], [c, b], [c, d], [a, d]], dtype=np.float64) * U


@settings(
    max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(shapes(), st.sampled_from([0.0, 5e-6, 10e-6]))
def test_random_unions_outline_exports_meshes(
    shape: tuple[list[Rect], list[Rect]], r: float
) -> None:
    solids, parts = shape
    o = g.build_outline([poly(s) for s in solids], fillet_radius=r, min_feature=25e-6)
    cells, concave = raster(solids)
    expected = cells * U * U + concave * r * r * (1 - math.pi / 4)
    assert len(o.outer) == 1 and not o.holes
    # 1e-8: when a fillet's tangent point falls exactly on a convex corner (an edge
    # of length r), manifold's round join leaves a 0.2 nm-wide sliver (3e-9 relative).
    assert abs(o.area / expected - 1) < 1e-8
    # One arc per fillet, except when a tangent point falls exactly on a convex
    # corner: the dent there splits the fillet into a 3-point arc + the rest.
    if r > 0:
        assert concave <= o.n_arcs <= 2 * concave
    else:
        assert o.n_arcs == 0

    with tempfile.TemporaryDirectory() as tmp:
        _, polys, areas = dxf_polygons(g.write_dxf(o, Path(tmp) / "p.dxf"))
        dxf_area = net_area(polys, areas) * 1e-6
        import xml.etree.ElementTree as ET

        root = ET.parse(g.write_svg(o, Path(tmp) / "p.svg")).getroot()
        svg = [svg_contours(p.attrib["d"]) for p in root.iter("{http://www.w3.org/2000/svg}path")]
        svg_area = net_area([p for _, p in svg], [a for a, _ in svg]) * 1e-6
    assert abs(dxf_area / o.area - 1) < 1e-6
    assert abs(svg_area / o.area - 1) < 1e-6

    regions = {f"part{i}": poly(p) for i, p in enumerate(parts)}
    m = g.mesh_outline(o, 20e-6, regions=regions)
    # q30 is requested; Triangle guarantees only Ruppert's 20.7° in general and
    # leaves e.g. 28° next to T-junctions of region and outline segments.
    assert np.all(m.areas > 0) and m.min_angles().min() >= 20.7
    # Arcs only at fillets (concave): polygon area in [A, A + L·s], s = h/100.
    arc_len = concave * math.pi * r / 2
    assert -1e-18 <= m.area - o.area <= arc_len * 20e-6 / 100 + 1e-18
    for i, p in enumerate(parts):
        # The regions are inside the part and their edges are mesh segments.
        a = (p[2] - p[0]) * (p[3] - p[1]) * U * U
        assert abs(m.areas[m.cell_tags == i + 1].sum() / a - 1) < 1e-9
    tm = g.extrude_mesh(m, 38e-6)
    assert np.all(tm.volumes > 0)
    np.testing.assert_array_equal(
        np.bincount(tm.cell_tags, minlength=len(parts) + 1),
        6 * np.bincount(m.cell_tags, minlength=len(parts) + 1),
    )
