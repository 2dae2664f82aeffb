"""Property tests over random designs: valid ones export consistently, bad ones write nothing."""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import ezdxf
import meshio
import numpy as np
import pytest
import trimesh
from ezdxf.math import bulge_to_arc
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import flexure
from flexure import DesignError, SerpentinePivot


def _dxf_area(path: Path) -> float:
    """Area of the closed LWPOLYLINEs (outer minus holes), arcs integrated exactly.

    Independent of flexure/geometry: ezdxf reads the file and converts each bulge to
    its arc; the area is the polygon (shoelace) plus each arc's circular segment.
    """
    doc = ezdxf.readfile(path)
    total = 0.0
    for e in doc.modelspace().query("LWPOLYLINE"):
        pts = [(x, y, b) for x, y, *_, b in e.get_points("xyseb")]
        area = 0.0
        for i, (x0, y0, b) in enumerate(pts):
            x1, y1, _ = pts[(i + 1) % len(pts)]
            area += 0.5 * (x0 * y1 - x1 * y0)
            if b:
                _, _, _, r = bulge_to_arc((x0, y0), (x1, y1), b)
                sweep = 4 * math.atan(abs(b))
                area += math.copysign(0.5 * r * r * (sweep - math.sin(sweep)), b)
        total += area
    return abs(total) if total else 0.0


def _signed_total(path: Path) -> float:
    return _dxf_area(path)


designs = st.builds(
    SerpentinePivot,
    beam_length=st.floats(0.3e-3, 3e-3),
    beam_width=st.floats(50e-6, 0.3e-3),  # >= 2 x the largest fillet: always valid
    gap=st.floats(60e-6, 0.3e-3),
    n_beams=st.integers(1, 10),
    n_branches=st.integers(1, 2),
    connector_length=st.floats(40e-6, 0.3e-3),
    fillet_radius=st.one_of(st.just(0.0), st.floats(1e-6, 25e-6)),
    orientation=st.sampled_from(["across", "along"]),
    hole_diameter=st.just(0.0),
)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(design=designs)
def test_random_valid_designs_export_consistently(design: SerpentinePivot) -> None:
    out = flexure.outline(design)
    assert len(out.section.decompose()) == 1  # one connected region
    with tempfile.TemporaryDirectory() as tmp:
        files = flexure.export(design, tmp, formats=("dxf", "stl"))
        dxf = next(p for p in files if p.suffix == ".dxf")
        # DXF in mm: area in mm^2, exact arcs; 1e-6 relative.
        assert _dxf_area(dxf) == pytest.approx(out.area * 1e6, rel=1e-6)
        stl = trimesh.load(next(p for p in files if p.suffix == ".stl"))
        assert stl.is_watertight
        assert stl.volume == pytest.approx(out.area * design.thickness * 1e9, rel=1e-6)


invalid = st.one_of(
    st.builds(dict, gap=st.floats(-1e-3, 20e-6)),                        # below min feature
    st.builds(dict, beam_width=st.sampled_from([0.0, -1e-4, math.nan, math.inf])),
    st.builds(dict, fillet_radius=st.floats(51e-6, 1e-3)),              # > gap / 2
    st.builds(dict, n_beams=st.integers(-5, 0)),
    st.builds(dict, thickness=st.sampled_from([0.0, math.nan, -38e-6])),
)


@settings(max_examples=25, deadline=None)
@given(bad=invalid)
def test_random_invalid_designs_raise_and_write_nothing(bad: dict[str, object]) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        with pytest.raises(DesignError) as info:
            flexure.export(SerpentinePivot(**bad), Path(tmp) / "out")  # type: ignore[arg-type]
        assert info.value.field == next(iter(bad))
        assert not (Path(tmp) / "out").exists()


def test_paper_pivot_exports(tmp_path: Path) -> None:
    d = flexure.bhushan_tomlin()
    out = flexure.outline(d)
    files = {p.name: p for p in flexure.export(d, tmp_path)}
    doc = ezdxf.readfile(files["pivot.dxf"])
    assert doc.dxfversion >= "AC1024"  # R2010 or newer
    assert doc.header["$INSUNITS"] == 4
    entities = list(doc.modelspace())
    assert entities and all(e.dxftype() == "LWPOLYLINE" and e.closed and e.dxf.layer == "CUT"
                            for e in entities)
    # 1 outer contour + 3 mounting holes; fillets as true arcs (bulges)
    assert len(entities) == 4
    assert any(b != 0 for e in entities for *_, b in e.get_points("xyb"))
    bbox = np.array([[x, y] for e in entities for x, y in e.get_points("xy")])
    assert np.ptp(bbox, axis=0) == pytest.approx([5.2, 1.2], rel=1e-9)  # mm, drawn 1:1
    assert _dxf_area(files["pivot.dxf"]) == pytest.approx(out.area * 1e6, rel=1e-6)
    # FE meshes: 2D area and 3D volume equal the outline's within the chord error of the
    # flattened arcs (sagitta = mesh size / 100: < 1e-3 relative here), pads tagged.
    tri = meshio.read(files["pivot-2d.vtu"])
    p2, t2 = tri.points[:, :2], tri.cells_dict["triangle"]
    e1, e2 = p2[t2[:, 1]] - p2[t2[:, 0]], p2[t2[:, 2]] - p2[t2[:, 0]]
    assert 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).sum() == pytest.approx(
        out.area, rel=1e-3)
    tags = set(np.unique(tri.cell_data["region"][0]))
    assert len(tags) == 4  # free, output, base-0, base-1
    tet = meshio.read(files["pivot-3d.msh"])
    pts, cells = tet.points, tet.cells_dict["tetra"]
    a, b, c = (pts[cells[:, k]] - pts[cells[:, 0]] for k in (1, 2, 3))
    vol = np.abs(np.einsum("ij,ij->i", a, np.cross(b, c))).sum() / 6
    assert vol == pytest.approx(out.area * d.thickness, rel=1e-3)
    assert np.ptp(pts[:, 2]) == pytest.approx(d.thickness, rel=1e-12)
