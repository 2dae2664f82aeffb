"""Extrusion, 2D/3D meshing, tags, and the STL / PLY / GLB / VTU / XDMF / MSH files.

Tolerances tied to the arc flattening: chords of sagitta ``s`` on arcs of total
length ``L`` change the area by about (2/3)·L·s and never more than L·s; the
serpentine's arcs are concave (fillets, holes) so polygons have *more* area.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import meshio
import numpy as np
import pytest
import trimesh

import geometry as g

from .conftest import BEAM_REGIONS, MM, SERPENTINE_AREA, THICKNESS, arc_length, rect


def test_extrude_volume_and_z_range(serpentine: g.Outline) -> None:
    solid = g.extrude(serpentine, THICKNESS)
    assert solid.is_watertight and solid.is_winding_consistent
    assert solid.volume > 0
    # Default sagitta 0.5 nm: (2/3)·L·s/A ≈ 3.4e-7.
    assert solid.volume == pytest.approx(serpentine.area * THICKNESS, rel=1e-6)
    bound = arc_length(serpentine) * g.DEFAULT_SAGITTA * THICKNESS
    assert 0 <= solid.volume - serpentine.area * THICKNESS <= bound
    np.testing.assert_allclose(solid.bounds[:, 2], [-THICKNESS / 2, THICKNESS / 2], rtol=1e-12)
    np.testing.assert_allclose(solid.bounds[:, :2], serpentine.bounds, atol=1e-12)
    with pytest.raises(g.GeometryError, match="thickness"):
        g.extrude(serpentine, 0.0)


@pytest.mark.parametrize("ext", ["stl", "ply", "glb"])
def test_solid_files_round_trip(serpentine: g.Outline, tmp_path: Path, ext: str) -> None:
    solid = g.extrude(serpentine, THICKNESS)
    f = g.write_solid(solid, tmp_path / f"part.{ext}")
    back = trimesh.load(f, force="mesh")
    assert back.is_watertight
    # float32 coordinates (ulp 1e-10 m at 1 mm) add ~2e-7; sagitta 3.4e-7.
    assert back.volume == pytest.approx(SERPENTINE_AREA * THICKNESS, rel=1e-6)


def test_stl_in_mm(serpentine: g.Outline, tmp_path: Path) -> None:
    solid = g.extrude(serpentine, THICKNESS)
    back = trimesh.load(g.write_solid(solid, tmp_path / "part.stl", units="mm"), force="mesh")
    assert back.volume == pytest.approx(serpentine.area * THICKNESS * 1e9, rel=1e-6)
    with pytest.raises(g.GeometryError, match="solid format"):
        g.write_solid(solid, tmp_path / "part.obj")


def test_triangle_mesh_quality_size_area(
    serpentine: g.Outline, serpentine_mesh: g.TriMesh2D
) -> None:
    m = serpentine_mesh
    h = 25e-6
    # At most √3/4·h² per triangle, so at least area / (√3/4·h²) triangles.
    assert len(m.triangles) >= serpentine.area / (np.sqrt(3) / 4 * h * h)
    assert np.all(m.areas > 0)  # counter-clockwise
    assert m.min_angles().min() >= 30.0 - 1e-6  # Triangle's q30 request
    assert m.areas.max() <= np.sqrt(3) / 4 * h * h * (1 + 1e-9)
    # A triangle with all angles >= a and longest edge c has area >= c² tan(a) / 4,
    # so with a = 30° and the area bound, c <= √3·h.
    assert m.edge_lengths().max() <= np.sqrt(3) * h * (1 + 1e-9)
    s = h / 100  # default boundary sagitta
    err = m.area - serpentine.area
    assert 0 < err <= arc_length(serpentine) * s
    # Conforming: every interior edge is shared by exactly two triangles, and the
    # boundary edges form 3 closed loops (outer + 2 holes): Euler V − E + F = 1 − holes.
    edges = np.sort(m.triangles[:, [[0, 1], [1, 2], [2, 0]]].reshape(-1, 2), axis=1)
    count = Counter(map(tuple, edges))
    assert set(count.values()) <= {1, 2}
    assert len(m.points) - len(count) + len(m.triangles) == 1 - 2
    # Every node lies inside the part or on its boundary (flattened at s).
    assert np.all(m.points.min(axis=0) >= serpentine.bounds[0] - 1e-12)


def test_region_tags_follow_region_edges(serpentine_mesh: g.TriMesh2D) -> None:
    m = serpentine_mesh
    assert m.tag_names["free"] == 0
    assert [m.tag_names[f"beam{i}"] for i in range(8)] == list(range(1, 9))
    for name, poly in BEAM_REGIONS.items():
        sel = m.cell_tags == m.tag_names[name]
        # Region edges are mesh segments: the tagged area is the rectangle's, exactly.
        assert m.areas[sel].sum() == pytest.approx(0.1 * MM * 0.8 * MM, rel=1e-9)
        c = m.centroids[sel]
        lo, hi = poly.min(axis=0), poly.max(axis=0)
        assert np.all((c >= lo) & (c <= hi))
    assert m.area == pytest.approx(m.areas.sum())


def test_region_tags_without_region_edges(serpentine: g.Outline) -> None:
    m = g.mesh_outline(serpentine, 50e-6, regions=BEAM_REGIONS, region_edges=False)
    sel = m.cell_tags == 1
    # Centroid tagging only: area within one layer of elements of the 0.08 mm².
    assert m.areas[sel].sum() == pytest.approx(0.08 * MM**2, rel=0.1)
    with pytest.raises(g.GeometryError, match="free"):
        g.mesh_outline(serpentine, 50e-6, regions={"free": rect(0, 0, 1, 1)})


def test_tet_mesh_volume_orientation_conformity(serpentine: g.Outline) -> None:
    m2 = g.mesh_outline(serpentine, 50e-6, regions=BEAM_REGIONS)
    for layers in (2, 3):
        tm = g.extrude_mesh(m2, THICKNESS, layers=layers)
        assert len(tm.tets) == 3 * layers * len(m2.triangles)
        assert np.all(tm.volumes > 0)
        assert tm.volume == pytest.approx(m2.area * THICKNESS, rel=1e-12)
        np.testing.assert_allclose(
            [tm.points[:, 2].min(), tm.points[:, 2].max()], [-THICKNESS / 2, THICKNESS / 2]
        )
        # Conforming: each triangular face belongs to 1 (boundary) or 2 tets, and the
        # boundary faces are exactly top + bottom + 2 triangles per side quad.
        faces = np.sort(
            tm.tets[:, [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]]].reshape(-1, 3), axis=1
        )
        _, counts = np.unique(faces, axis=0, return_counts=True)
        assert set(counts.tolist()) <= {1, 2}
        edges = np.sort(m2.triangles[:, [[0, 1], [1, 2], [2, 0]]].reshape(-1, 2), axis=1)
        _, ec = np.unique(edges, axis=0, return_counts=True)
        n_boundary_edges = int(np.sum(ec == 1))
        assert np.sum(counts == 1) == 2 * len(m2.triangles) + 2 * n_boundary_edges * layers
        # Tags carried over: each triangle's tag on its 3·layers tets.
        np.testing.assert_array_equal(
            np.bincount(tm.cell_tags), layers * 3 * np.bincount(m2.cell_tags)
        )
        assert tm.tag_names == m2.tag_names


def test_tet10_and_prisms(serpentine: g.Outline) -> None:
    m2 = g.mesh_outline(serpentine, 80e-6)
    tm = g.extrude_mesh(m2, THICKNESS)
    q = tm.to_quadratic()
    assert q.tets.shape == (len(tm.tets), 10)
    np.testing.assert_array_equal(q.tets[:, :4], tm.tets)
    # Mid-edge nodes in VTK order 01, 12, 02, 03, 13, 23, shared between elements.
    for k, (a, b) in enumerate([(0, 1), (1, 2), (0, 2), (0, 3), (1, 3), (2, 3)]):
        np.testing.assert_allclose(
            q.points[q.tets[:, 4 + k]],
            0.5 * (q.points[q.tets[:, a]] + q.points[q.tets[:, b]]),
            atol=1e-18,
        )
    n_edges = len(
        np.unique(
            np.sort(
                tm.tets[:, [[0, 1], [1, 2], [0, 2], [0, 3], [1, 3], [2, 3]]].reshape(-1, 2), axis=1
            ),
            axis=0,
        )
    )
    assert len(q.points) == len(tm.points) + n_edges
    assert q.volume == pytest.approx(tm.volume, rel=1e-12)
    pm = g.extrude_prisms(m2, THICKNESS, layers=3)
    assert pm.prisms.shape == (3 * len(m2.triangles), 6)
    assert pm.volume == pytest.approx(m2.area * THICKNESS, rel=1e-12)


@pytest.mark.parametrize("ext", ["vtu", "xdmf", "msh"])
def test_mesh_files_keep_tags(serpentine: g.Outline, tmp_path: Path, ext: str) -> None:
    m2 = g.mesh_outline(serpentine, 60e-6, regions=BEAM_REGIONS)
    tm = g.extrude_mesh(m2, THICKNESS)
    for mesh in (m2, tm, tm.to_quadratic(), g.extrude_prisms(m2, THICKNESS)):
        f = g.write_mesh(mesh, tmp_path / f"m.{ext}")
        back = meshio.read(f)
        assert [c.type for c in back.cells] == [mesh.cell_type]
        np.testing.assert_array_equal(back.cells[0].data, mesh.cells)
        np.testing.assert_allclose(back.points[:, : mesh.points.shape[1]], mesh.points, rtol=1e-15)
        np.testing.assert_array_equal(back.cell_data["region"][0].astype(int), mesh.cell_tags)
        if ext != "msh":  # the names, one 0/1 array per region (no strings in VTU/XDMF)
            for name, tag in mesh.tag_names.items():
                np.testing.assert_array_equal(back.cell_data[f"region_{name}"][0],
                                              mesh.cell_tags == tag)
        if ext == "msh":
            np.testing.assert_array_equal(back.cell_data["gmsh:physical"][0], mesh.cell_tags + 1)
            assert {k: int(v[0]) - 1 for k, v in back.field_data.items()} == mesh.tag_names


def test_msh41_keeps_physical_groups(serpentine: g.Outline, tmp_path: Path) -> None:
    m2 = g.mesh_outline(serpentine, 60e-6, regions=BEAM_REGIONS)
    tm = g.extrude_mesh(m2, THICKNESS)
    back = meshio.read(g.write_mesh(tm, tmp_path / "m.msh", msh_format="gmsh"))
    # Written grouped by tag (one block per physical group), nodes grouped by entity
    # (so renumbered on reading): compare element by element through coordinates.
    phys = np.concatenate(back.cell_data["gmsh:physical"])
    region = np.concatenate(back.cell_data["region"]).astype(int)
    np.testing.assert_array_equal(phys, region + 1)
    cells = np.vstack([c.data for c in back.cells])
    order = np.argsort(tm.cell_tags, kind="stable")
    np.testing.assert_allclose(back.points[cells], tm.points[tm.tets[order]], rtol=1e-15)
    np.testing.assert_array_equal(region, tm.cell_tags[order])


def test_mesh_argument_errors(serpentine: g.Outline, tmp_path: Path) -> None:
    with pytest.raises(g.GeometryError, match="max_edge"):
        g.mesh_outline(serpentine, -1.0)
    with pytest.raises(g.GeometryError, match="min_angle"):
        g.mesh_outline(serpentine, 1e-4, min_angle=40)
    m2 = g.mesh_outline(serpentine, 1e-4)
    with pytest.raises(g.GeometryError, match="layers"):
        g.extrude_mesh(m2, THICKNESS, layers=0)
    with pytest.raises(g.GeometryError, match="mesh format"):
        g.write_mesh(m2, tmp_path / "m.stl")


def test_points_in_polygon_agrees_with_matplotlib() -> None:
    # The even-odd rule against matplotlib's Path.contains_points (an independent
    # implementation) on a convex rectangle, a non-convex comb with horizontal edges and
    # a star, at random points away from the edges.
    from matplotlib.path import Path as MplPath

    from geometry._mesh2d import points_in_polygon

    rng = np.random.default_rng(12)
    comb = np.array([[0, 0], [5, 0], [5, 3], [4, 3], [4, 1], [3, 1], [3, 3], [2, 3], [2, 1],
                     [1, 1], [1, 3], [0, 3]], dtype=float) * 1e-4
    k = np.arange(10)
    r = np.where(k % 2 == 0, 1.0, 0.4) * 1e-4
    star = np.c_[r * np.cos(k * np.pi / 5), r * np.sin(k * np.pi / 5)]
    for poly in (rect(0, 0, 0.3, 0.1), comb, star):
        lo, hi = poly.min(axis=0), poly.max(axis=0)
        pts = lo - 0.2 * (hi - lo) + rng.random((20_000, 2)) * 1.4 * (hi - lo)
        want = MplPath(poly).contains_points(pts)
        got = points_in_polygon(pts, poly)
        assert 0.1 < want.mean() < 0.9  # both sides sampled
        # points within 1e-12 m of an edge may go either way in either implementation
        edges = np.stack([poly, np.roll(poly, -1, axis=0)], axis=1)
        a, b = edges[:, 0], edges[:, 1]
        t = np.clip(np.einsum("pkj,kj->pk", pts[:, None] - a, b - a)
                    / np.einsum("kj,kj->k", b - a, b - a), 0, 1)
        dist = np.linalg.norm(pts[:, None] - (a + t[..., None] * (b - a)), axis=2).min(axis=1)
        far = dist > 1e-12
        np.testing.assert_array_equal(got[far], want[far])
