"""Cut-file exports with true arcs: DXF (LWPOLYLINE bulges) and SVG (arc commands).

ezdxf is imported by :func:`dxf_bytes`, where a DXF is rendered: a process that writes the
DXF another one rendered for it (:func:`remember_dxf`) does not import it.
"""

from __future__ import annotations

import io
import math
import os
from pathlib import Path
from xml.sax.saxutils import escape

from flexure.geometry._arcs import arc_centres
from flexure.geometry._atomic import atomic_write_bytes
from flexure.geometry._errors import GeometryError
from flexure.geometry._outline import Outline

__all__ = ["dxf_bytes", "remember_dxf", "write_dxf", "write_svg"]

_MM = 1e3
_DXF_VERSIONS = ("R2010", "R2013", "R2018")


def dxf_bytes(outline: Outline, *, layer: str = "CUT", version: str = "R2010") -> bytes:
    """The DXF cut file of the outline (:func:`write_dxf`), as the bytes of the file.

    Every contour becomes one closed LWPOLYLINE on ``layer`` with the arcs as
    bulges (true arcs); coordinates in millimetres, 1:1; the header has
    ``$INSUNITS = 4`` (mm) and ``$MEASUREMENT = 1`` (metric).  The text ezdxf's
    ``saveas`` writes, in the version's encoding, with ``\\n`` line ends.

    Parameters
    ----------
    outline : Outline
    layer : str
        Layer of the polylines.
    version : {"R2010", "R2013", "R2018"}
        DXF version.
    """
    if version not in _DXF_VERSIONS:
        raise GeometryError(f"version must be one of {_DXF_VERSIONS}, got {version!r}")
    import ezdxf
    from ezdxf import units as dxf_units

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
    # stay what they are: the time and identity of this rendering.)
    for dxftype in sorted(doc.entitydb.dxf_types_in_use()):
        doc.classes.add_class(dxftype)
    stream = io.StringIO()
    doc.write(stream)
    return doc.encode(stream.getvalue())


#: DXF files rendered for outlines of this process, not yet written (:func:`remember_dxf`):
#: ``id(outline) -> (outline, layer, version, bytes)``, the oldest dropped past 4.
_RENDERED: dict[int, tuple[Outline, str, str, bytes]] = {}


def remember_dxf(outline: Outline, data: bytes, *, layer: str = "CUT",
                 version: str = "R2010") -> None:
    """Let the next :func:`write_dxf` of this very ``outline`` object, layer and version
    write ``data`` instead of rendering it: e.g. the DXF a worker process rendered while
    this one was busy.  ``data`` must be ``dxf_bytes(outline, layer=layer,
    version=version)``; it is written once (a later :func:`write_dxf` renders anew, with
    the time of that save)."""
    _RENDERED[id(outline)] = (outline, layer, version, bytes(data))
    while len(_RENDERED) > 4:
        del _RENDERED[next(iter(_RENDERED))]


def _rendered(outline: Outline, layer: str, version: str) -> bytes | None:
    entry = _RENDERED.get(id(outline))
    if entry is None or entry[0] is not outline or entry[1:3] != (layer, version):
        return None
    del _RENDERED[id(outline)]
    return entry[3]


def write_dxf(
    outline: Outline,
    path: str | os.PathLike[str],
    *,
    layer: str = "CUT",
    version: str = "R2010",
) -> Path:
    """Write the outline as a DXF cut file (:func:`dxf_bytes`), atomically.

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
    data = _rendered(outline, layer, version)
    if data is None:
        data = dxf_bytes(outline, layer=layer, version=version)
    return atomic_write_bytes(Path(os.fspath(path)), data)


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
    return atomic_write_bytes(Path(os.fspath(path)), text.encode("utf-8"))
