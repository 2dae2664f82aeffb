"""Cut-file exports with true arcs: DXF (LWPOLYLINE bulges) and SVG (arc commands)."""

from __future__ import annotations

import math
import os
from pathlib import Path
from xml.sax.saxutils import escape

import ezdxf
from ezdxf import units as dxf_units

from flexure.geometry._arcs import arc_centres
from flexure.geometry._atomic import atomic_path
from flexure.geometry._errors import GeometryError
from flexure.geometry._outline import Outline

__all__ = ["write_dxf", "write_svg"]

_MM = 1e3
_DXF_VERSIONS = ("R2010", "R2013", "R2018")


def write_dxf(
    outline: Outline,
    path: str | os.PathLike[str],
    *,
    layer: str = "CUT",
    version: str = "R2010",
) -> Path:
    """Write the outline as a DXF cut file.

    Every contour becomes one closed LWPOLYLINE on ``layer`` with the arcs as
    bulges (true arcs); coordinates in millimetres, 1:1; the header has
    ``$INSUNITS = 4`` (mm) and ``$MEASUREMENT = 1`` (metric).  Written
    atomically.

    Parameters
    ----------
    outline : Outline
    path : str or path-like
    layer : str
        Layer of the polylines.
    version : {"R2010", "R2013", "R2018"}
        DXF version.

    Returns
    -------
    pathlib.Path
        The written file.
    """
    if version not in _DXF_VERSIONS:
        raise GeometryError(f"version must be one of {_DXF_VERSIONS}, got {version!r}")
    doc = ezdxf.new(version, units=dxf_units.MM)
    doc.header["$INSUNITS"] = dxf_units.MM
    doc.header["$MEASUREMENT"] = 1
    if layer not in doc.layers:
        doc.layers.add(layer, color=1)
    msp = doc.modelspace()
    for c in outline.contours:
        pts = [
            (float(x) * _MM, float(y) * _MM, float(b))
            for (x, y), b in zip(c.vertices, c.bulges, strict=True)
        ]
        msp.add_lwpolyline(pts, format="xyb", close=True, dxfattribs={"layer": layer})
    # ezdxf adds a CLASS for each entity type in use when saving, in the order of
    # a set (so of the hash seed); registered here in sorted order first, the
    # CLASSES section is the same from run to run.  ($TDUPDATE and $VERSIONGUID
    # stay what they are: the time and identity of this save.)
    for dxftype in sorted(doc.entitydb.dxf_types_in_use()):
        doc.classes.add_class(dxftype)
    target = Path(os.fspath(path))
    with atomic_path(target) as tmp:
        doc.saveas(tmp)
    return target


def _num(v: float) -> str:
    s = f"{v:.9f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def svg_path_data(outline: Outline) -> list[str]:
    """SVG path data of every contour (mm, y axis pointing down)."""
    out = []
    for c in outline.contours:
        v = c.vertices * _MM
        sweep, radius, _ = arc_centres(v, c.bulges)
        n = len(v)
        d = [f"M {_num(v[0, 0])} {_num(-v[0, 1])}"]
        for i in range(n):
            x, y = v[(i + 1) % n]
            if c.bulges[i] == 0.0:
                d.append(f"L {_num(x)} {_num(-y)}")
            else:
                r = _num(float(radius[i]))
                large = 1 if abs(float(sweep[i])) > math.pi else 0
                # Mirroring y turns a counter-clockwise arc into a clockwise one,
                # which is SVG's negative-angle direction: sweep-flag 0.
                flag = 0 if sweep[i] > 0 else 1
                d.append(f"A {r} {r} 0 {large} {flag} {_num(x)} {_num(-y)}")
        d.append("Z")
        out.append(" ".join(d))
    return out


def write_svg(
    outline: Outline,
    path: str | os.PathLike[str],
    *,
    margin: float = 1e-4,
    stroke: str = "#ff0000",
    stroke_width: float = 1e-5,
    fill: str = "none",
) -> Path:
    """Write the outline as an SVG drawing, 1 user unit = 1 mm.

    ``width``/``height`` are given in mm and equal the ``viewBox`` size, so the
    drawing is at 1:1.  Each contour is one closed ``<path>`` with straight
    segments (``L``) and true arcs (``A``), in a group with
    ``fill-rule="evenodd"`` and a hairline stroke.  The y axis is mirrored
    (SVG's points down) so that the drawing looks as in the xy plane.
    Written atomically.

    Parameters
    ----------
    outline : Outline
    path : str or path-like
    margin : float, m
        Empty border around the bounding box.
    stroke : str
        Stroke colour.
    stroke_width : float, m
        Hairline width (default 10 µm).
    fill : str
        Fill of each path (default ``"none"``: cut lines only; each contour is
        its own path, so a fill would cover the holes).

    Returns
    -------
    pathlib.Path
        The written file.
    """
    if not (math.isfinite(margin) and margin >= 0.0):
        raise GeometryError(f"margin must be a finite length >= 0 m, got {margin!r}")
    lo, hi = outline.bounds * _MM
    mg = margin * _MM
    x0, y0 = lo[0] - mg, -hi[1] - mg
    w, h = hi[0] - lo[0] + 2 * mg, hi[1] - lo[1] + 2 * mg
    paths = "\n".join(
        f'    <path id="contour{i}" class="{"hole" if c.is_hole else "outer"}" d="{d}"/>'
        for i, (c, d) in enumerate(zip(outline.contours, svg_path_data(outline), strict=True))
    )
    title = (
        f"outline: {len(outline.contours)} contours, area {outline.area * 1e6:.6g} mm², units mm"
    )
    text = f"""<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" version="1.1"
     width="{_num(w)}mm" height="{_num(h)}mm" viewBox="{_num(x0)} {_num(y0)} {_num(w)} {_num(h)}">
  <title>{escape(title)}</title>
  <g id="CUT" fill="{escape(fill)}" fill-rule="evenodd" stroke="{escape(stroke)}"
     stroke-width="{_num(stroke_width * _MM)}" stroke-linejoin="round">
{paths}
  </g>
</svg>
"""
    target = Path(os.fspath(path))
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return target
