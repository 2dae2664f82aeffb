"""DXF and SVG round trips through independent readers, and the PNG drawing.

DXF is re-read with ezdxf; each bulge is turned into centre/radius/angles by
``ezdxf.math.bulge_to_arc`` and integrated exactly with Green's theorem
(``∮ x dy − y dx``).  (``ezdxf.path.make_path`` is *not* used for the area: it
turns arcs into cubic Béziers, 1.3e-5 off here.)  SVG is parsed with
``xml.etree`` and its arcs integrated exactly after the endpoint → centre
conversion of the SVG spec (appendix F.6.5).  Holes are found by nesting, not
from our flags.  Both are exact up to rounding of the written coordinates
(9 decimals of mm), so 1e-6 relative is far from the ~1e-10 observed.
"""

from __future__ import annotations

import dataclasses
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import ezdxf
import numpy as np
import pytest
from ezdxf import path as dxf_path
from ezdxf.math import bulge_to_arc
from matplotlib.path import Path as MplPath
from numpy.typing import NDArray

import geometry as g

from .conftest import MM, rect, shoelace

SVG_NS = {"svg": "http://www.w3.org/2000/svg"}


def net_area(polys: list[NDArray[np.float64]], signed: list[float] | None = None) -> float:
    """Outer areas minus hole areas, holes being the polygons inside another one."""
    areas = [abs(shoelace(p)) if signed is None else abs(signed[i]) for i, p in enumerate(polys)]
    total = 0.0
    for i, p in enumerate(polys):
        depth = sum(
            1 for j, q in enumerate(polys) if j != i and MplPath(q).contains_point(tuple(p[0]))
        )
        total += areas[i] if depth % 2 == 0 else -areas[i]
    return total


def _arc_green(c: NDArray[np.float64], r: float, a1: float, dth: float) -> float:
    """∮ x dy − y dx along a circular arc, exactly."""
    a2 = a1 + dth
    return (
        r * r * dth
        + r * c[0] * (math.sin(a2) - math.sin(a1))
        - r * c[1] * (math.cos(a2) - math.cos(a1))
    )


def dxf_polygons(
    path: Path,
) -> tuple[ezdxf.document.Drawing, list[NDArray[np.float64]], list[float]]:
    """Fine polylines (for nesting) and exact signed areas of the LWPOLYLINEs."""
    doc = ezdxf.readfile(path)
    polys, areas = [], []
    for e in doc.modelspace():
        assert e.dxftype() == "LWPOLYLINE"
        assert e.closed and e.dxf.layer == "CUT"
        v = list(e.get_points("xyb"))
        a2, pts = 0.0, []
        for i, (x, y, b) in enumerate(v):
            x2, y2, _ = v[(i + 1) % len(v)]
            pts.append((x, y))
            if b == 0:
                a2 += x * y2 - x2 * y
                continue
            centre, _, _, r = bulge_to_arc((x, y), (x2, y2), b)
            c = np.array([centre.x, centre.y])
            a1 = math.atan2(y - c[1], x - c[0])
            dth = 4 * math.atan(b)  # DXF: signed sweep, positive counter-clockwise
            a2 += _arc_green(c, r, a1, dth)
            t = a1 + dth * np.linspace(0, 1, 100)[1:-1]
            pts.extend(zip(c[0] + r * np.cos(t), c[1] + r * np.sin(t), strict=True))
        polys.append(np.array(pts))
        areas.append(a2 / 2)
    return doc, polys, areas


def test_dxf_round_trip(serpentine: g.Outline, tmp_path: Path) -> None:
    f = g.write_dxf(serpentine, tmp_path / "part.dxf")
    assert f == tmp_path / "part.dxf"
    doc, polys, areas = dxf_polygons(f)
    assert doc.header["$INSUNITS"] == 4
    assert doc.header["$MEASUREMENT"] == 1
    assert doc.dxfversion >= "AC1024"  # R2010
    assert len(polys) == len(serpentine.contours)
    # Coordinates in mm, 1:1.
    allp = np.vstack(polys)
    np.testing.assert_allclose(
        [allp.min(axis=0), allp.max(axis=0)], serpentine.bounds / MM, atol=1e-9
    )
    area = net_area(polys, areas) * MM**2
    assert area == pytest.approx(serpentine.area, rel=1e-6)
    # Independently, ezdxf.path with Bézier arcs agrees to its own ~1e-5.
    bez = [
        np.array([(q.x, q.y) for q in dxf_path.make_path(e).flattening(distance=1e-6)])
        for e in doc.modelspace()
    ]
    assert net_area(bez) * MM**2 == pytest.approx(serpentine.area, rel=1e-4)
    # True arcs: one bulge per fillet / half circle, and nothing else.
    bulges = [p[0] for e in doc.modelspace() for p in e.get_points("b")]
    assert sum(1 for b in bulges if b != 0) == serpentine.n_arcs == 22
    assert all(e.has_arc for e in doc.modelspace())


def test_dxf_straight_only(tmp_path: Path) -> None:
    o = g.build_outline([rect(0, 0, 2, 1)])
    doc, polys, areas = dxf_polygons(g.write_dxf(o, tmp_path / "r.dxf", version="R2018"))
    assert doc.dxfversion == "AC1032"
    assert net_area(polys, areas) == pytest.approx(2.0, rel=1e-12)
    with pytest.raises(g.GeometryError, match="version"):
        g.write_dxf(o, tmp_path / "r.dxf", version="R12")


def test_a_remembered_dxf_is_written_once_for_its_outline(serpentine: g.Outline,
                                                          tmp_path: Path) -> None:
    # dxf_bytes is what write_dxf writes (the same bytes, with the header's save time and
    # GUID fixed by ezdxf's test option); remember_dxf's bytes are written once, for
    # that very outline object, layer and version only.
    from geometry._vector_export import _RENDERED

    ezdxf.options.write_fixed_meta_data_for_testing = True
    try:
        data = g.dxf_bytes(serpentine)
        assert g.write_dxf(serpentine, tmp_path / "a.dxf").read_bytes() == data
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = False
    marker = b"not a dxf"
    g.remember_dxf(serpentine, marker, layer="OTHER")
    g.write_dxf(serpentine, tmp_path / "b.dxf")  # another layer: rendered
    assert dxf_polygons(tmp_path / "b.dxf")[1]
    copy = dataclasses.replace(serpentine)  # equal, but another object
    g.remember_dxf(serpentine, marker)
    g.write_dxf(copy, tmp_path / "c.dxf")
    assert (tmp_path / "c.dxf").read_bytes() != marker
    assert g.write_dxf(serpentine, tmp_path / "d.dxf").read_bytes() == marker
    assert g.write_dxf(serpentine, tmp_path / "e.dxf").read_bytes() != marker  # once
    _RENDERED.clear()


def _svg_arc_centre(
    p1: NDArray[np.float64], p2: NDArray[np.float64], r: float, large: int, sweep: int
) -> tuple[NDArray[np.float64], float, float, float]:
    """SVG spec F.6.5 (no rotation): centre, start angle, signed sweep, radius."""
    mid = (p1 - p2) / 2
    rr = max(r, float(np.hypot(*mid)))  # radii scaled up if too small (F.6.6)
    fac = math.sqrt(max(rr * rr - mid @ mid, 0.0) / (mid @ mid))
    if large == sweep:
        fac = -fac
    c = fac * np.array([mid[1], -mid[0]]) + (p1 + p2) / 2
    a1 = math.atan2(p1[1] - c[1], p1[0] - c[0])
    a2 = math.atan2(p2[1] - c[1], p2[0] - c[0])
    d = (a2 - a1) % (2 * math.pi)
    if sweep == 0 and d > 0:
        d -= 2 * math.pi
    return c, a1, d, rr


def svg_contours(d: str) -> tuple[float, NDArray[np.float64]]:
    """Exact signed area (SVG coordinates) and a fine polyline of one closed path."""
    tok = re.findall(r"[MLAZ]|-?\d+(?:\.\d+)?(?:e-?\d+)?", d)
    i, area2 = 0, 0.0
    cur = start = np.zeros(2)
    pts: list[NDArray[np.float64]] = []
    closed = False
    while i < len(tok):
        cmd = tok[i]
        if cmd == "M":
            cur = start = np.array([float(tok[i + 1]), float(tok[i + 2])])
            pts.append(cur)
            i += 3
        elif cmd == "L":
            nxt = np.array([float(tok[i + 1]), float(tok[i + 2])])
            area2 += cur[0] * nxt[1] - nxt[0] * cur[1]
            cur = nxt
            pts.append(cur)
            i += 3
        elif cmd == "A":
            rx, ry, rot, large, sweep = (float(t) for t in tok[i + 1 : i + 6])
            assert rx == ry and rot == 0
            nxt = np.array([float(tok[i + 6]), float(tok[i + 7])])
            c, a1, dth, r = _svg_arc_centre(cur, nxt, rx, int(large), int(sweep))
            area2 += _arc_green(c, r, a1, dth)
            t = np.linspace(a1, a1 + dth, 200)[1:]
            pts.extend(c + r * np.column_stack([np.cos(t), np.sin(t)]))
            cur = nxt
            i += 8
        else:
            assert cmd == "Z"
            closed = True
            area2 += cur[0] * start[1] - start[0] * cur[1]
            i += 1
    assert closed
    return area2 / 2, np.array(pts)


def test_svg_round_trip(serpentine: g.Outline, tmp_path: Path) -> None:
    f = g.write_svg(serpentine, tmp_path / "part.svg")
    root = ET.parse(f).getroot()
    vb = [float(v) for v in root.attrib["viewBox"].split()]
    assert root.attrib["width"].endswith("mm") and root.attrib["height"].endswith("mm")
    assert float(root.attrib["width"][:-2]) == pytest.approx(vb[2], rel=1e-12)
    assert float(root.attrib["height"][:-2]) == pytest.approx(vb[3], rel=1e-12)
    (x0, y0), (x1, y1) = serpentine.bounds / MM
    assert vb[2] == pytest.approx(x1 - x0 + 0.2) and vb[3] == pytest.approx(y1 - y0 + 0.2)
    group = root.find("svg:g", SVG_NS)
    assert group is not None and group.attrib["fill-rule"] == "evenodd"
    assert float(group.attrib["stroke-width"]) <= 0.01
    paths = root.findall(".//svg:path", SVG_NS)
    assert len(paths) == len(serpentine.contours)
    signed, polys = [], []
    for p in paths:
        d = p.attrib["d"]
        assert d.strip().endswith("Z") and d.count("M") == 1
        a, poly = svg_contours(d)
        signed.append(a)
        polys.append(poly)
    assert sum(d.count("A") for d in (p.attrib["d"] for p in paths)) == serpentine.n_arcs
    assert net_area(polys, signed) * MM**2 == pytest.approx(serpentine.area, rel=1e-6)
    # Not mirrored: the outer contour, counter-clockwise in xy, is clockwise in SVG's
    # y-down frame, and the left pad's hole (x < 0) is drawn at x < 0, y = −0.5.
    assert signed[0] < 0
    hole_centres = [poly.mean(axis=0) for poly in polys[1:]]
    assert any(np.allclose(c, [-0.55, -0.5], atol=1e-3) for c in hole_centres)
    # Everything inside the viewBox.
    allp = np.vstack(polys)
    assert allp[:, 0].min() >= vb[0] and allp[:, 1].min() >= vb[1]
    assert allp[:, 0].max() <= vb[0] + vb[2] and allp[:, 1].max() <= vb[1] + vb[3]


def test_png(serpentine: g.Outline, tmp_path: Path) -> None:
    import matplotlib.image as mpimg

    f = g.write_png(
        serpentine,
        tmp_path / "part.png",
        dimensions=[
            ((-0.05 * MM, 0.5 * MM), (0.05 * MM, 0.5 * MM), "beam 100 µm"),
            ((0.05 * MM, 0.3 * MM), (0.15 * MM, 0.3 * MM), ""),
        ],
        title="serpentine",
        dpi=60,
    )
    img = mpimg.imread(f)
    assert img.shape[0] == 6 * 60 and img.shape[1] == 8 * 60
    assert f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(g.GeometryError, match="dimensions"):
        g.write_png(serpentine, tmp_path / "bad.png", dimensions=[((0, 0), "x", "y")])  # type: ignore[list-item]
    assert not (tmp_path / "bad.png").exists()
