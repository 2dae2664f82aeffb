"""Graded meshes refined at the fillets (``mesh_outline(..., arc_edge=...)``), and the
T-junction splitting of shared region edges."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

import geometry as g

from .conftest import FILLET, MM, rect

H = 25e-6
ARC = 5e-6


def _arc_points(outline: g.Outline, radius_max: float) -> np.ndarray:
    # Independent of geometry._sizing: each arc from its DXF bulge b (sweep
    # theta = 4 atan b, radius = chord / (2 |sin(theta / 2)|), centre at
    # (chord / 2) / tan(theta / 2) left of the chord's middle).
    pts = []
    for c in outline.contours:
        v, b = c.vertices, c.bulges
        for i in np.flatnonzero(b):
            a, e = v[i], v[(i + 1) % len(v)]
            chord = float(np.linalg.norm(e - a))
            theta = 4 * np.arctan(b[i])
            if chord / (2 * abs(np.sin(theta / 2))) > radius_max:
                continue
            left = np.array([-(e - a)[1], (e - a)[0]]) / chord
            centre = (a + e) / 2 + left * (chord / 2) / np.tan(theta / 2)
            t = np.linspace(0, theta, 64)
            p0 = a - centre
            pts.append(np.stack([np.cos(t) * p0[0] - np.sin(t) * p0[1],
                                 np.sin(t) * p0[0] + np.cos(t) * p0[1]], axis=1) + centre)
    return np.vstack(pts)


def test_element_size_follows_the_fillets(serpentine: g.Outline) -> None:
    mesh = g.mesh_outline(serpentine, H, arc_edge=ARC, arc_radius_max=1.01 * FILLET)
    uniform = g.mesh_outline(serpentine, H)
    edges = mesh.edge_lengths().max(axis=1)
    arcs = _arc_points(serpentine, 1.01 * FILLET)
    # The samples lie on the outline's boundary (their arcs end at contour vertices).
    ends = np.vstack([c.vertices for c in serpentine.contours])
    assert cKDTree(ends).query(arcs[::64])[0].max() < 1e-12
    d, _ = cKDTree(arcs).query(mesh.centroids)
    # Triangle's area bound is sqrt(3)/4 h(x)^2 (+25 % slack in the refinement loop);
    # with the 30 deg quality bound a triangle's longest edge is at most ~1.9 x the
    # edge of the equilateral triangle of that area.
    on = d < ARC
    assert on.sum() > 100
    assert edges[on].max() <= 1.9 * np.sqrt(1.25) * (ARC + 0.25 * ARC)
    far = d > (H - ARC) / 0.25 + H
    assert edges[far].max() <= 1.9 * np.sqrt(1.25) * H
    # Grading keeps the element count far below a uniform mesh at the fillet size:
    # the fillets are a small part of the outline.
    assert len(mesh.triangles) < 6 * len(uniform.triangles)
    # Same region (mesh area within the chord error of the exact outline area).
    assert mesh.area == pytest.approx(serpentine.area, rel=2e-4)
    assert mesh.min_angles().min() >= 20.7


def test_holes_larger_than_the_radius_limit_keep_the_coarse_mesh(serpentine) -> None:
    # The pad holes (r = 0.15 mm) are arcs too, but above arc_radius_max: their
    # boundary keeps the chords of the sagitta (arc_edge / 100), not the arc edge.
    hole = np.array([-0.55, 0.5]) * MM

    def at_hole(mesh: g.TriMesh2D) -> float:
        r = np.hypot(*(mesh.centroids - hole).T)
        ring = (r > 0.15 * MM) & (r < 0.15 * MM + 10e-6)
        return float(np.median(mesh.edge_lengths()[ring].max(axis=1)))

    fillets_only = g.mesh_outline(serpentine, H, arc_edge=ARC, arc_radius_max=1.01 * FILLET)
    every_arc = g.mesh_outline(serpentine, H, arc_edge=ARC)
    assert at_hole(every_arc) <= 1.5 * ARC
    assert at_hole(fillets_only) > 1.5 * at_hole(every_arc)


def test_bad_arc_edge_is_rejected(serpentine) -> None:
    with pytest.raises(g.GeometryError, match="arc edge"):
        g.mesh_outline(serpentine, H, arc_edge=-1e-6)
    with pytest.raises(g.GeometryError, match="grading"):
        g.mesh_outline(serpentine, H, arc_edge=ARC, grading=0.0)


def test_region_vertex_on_a_boundary_edge_splits_it() -> None:
    # A pad region whose side is one edge, with beams attached along it: the beams'
    # corners lie on the pad's edge (T-junctions).  The pad's copy of the edge must
    # be split at them, or it is split into 25 um pieces from its own end while the
    # beams' copies are split from theirs: collinear overlapping segments with
    # vertices a fraction of a micrometre apart, between which Triangle refines
    # without end (seen as 'Out of memory' on a synthesised serpentine).
    pad = rect(0.0, 0.0, 1.0, 1.0)
    beams = [rect(-0.5, 0.10313, 0.0, 0.23331), rect(-0.5, 0.60007, 0.0, 0.77771)]
    part = g.build_outline([pad, *beams])
    mesh = g.mesh_outline(part, H, regions={"pad": pad})
    assert mesh.area == pytest.approx(part.area, rel=1e-9)
    is_pad = mesh.cell_tags == mesh.tag_names["pad"]
    assert mesh.areas[is_pad].sum() == pytest.approx(1.0 * MM**2, rel=1e-9)
    # No vertex closer than a tenth of the mesh size to another.
    d, _ = cKDTree(mesh.points).query(mesh.points, k=2)
    assert d[:, 1].min() > H / 10


def test_size_field_is_the_nearest_arc_distance_everywhere(serpentine: g.Outline) -> None:
    # The size field stops its tree search where the size reaches max_edge (issue 13).
    # Reference: the plain nearest-neighbour query (bit for bit, the field's values before
    # that change) and a brute-force distance (1e-12 relative) at points spread over the
    # part and past the distance (H - ARC) / 0.25 where the grading ends.
    from flexure.geometry._sizing import arc_sizing

    size = arc_sizing(serpentine, ARC, H, radius_max=1.01 * FILLET)
    lo, hi = serpentine.bounds
    rng = np.random.default_rng(13)
    x = rng.uniform(lo - 0.1 * MM, hi + 0.1 * MM, size=(20_000, 2))
    reach = (H - ARC) / 0.25
    d0 = np.sqrt(((x[:, None, :] - size.points[None, :, :]) ** 2).sum(axis=2)).min(axis=1)
    assert (d0 < reach).sum() > 1000 and (d0 > reach).sum() > 1000
    # Points just either side of the end of the grading.
    near = np.abs(d0 - reach) < 0.02 * reach
    assert near.sum() > 20
    d, _ = cKDTree(size.points).query(x)
    expected = np.minimum(H, ARC + 0.25 * d)
    assert np.array_equal(size(x), expected)
    assert np.allclose(size(x), np.minimum(H, ARC + 0.25 * d0), rtol=1e-12, atol=0)


@pytest.mark.parametrize("h", [0.7, 2.0, 30.0])
def test_pslg_covers_every_edge_once_with_pieces_no_longer_than_h(h: float) -> None:
    # A square, a rectangle whose left edge is half the square's right edge (a T-junction
    # at (10, 5)) and one on the square's whole top edge: the segments cover the union of
    # the ring edges once (total length by hand: 40 + 30 - 5 + 24 - 10 = 79), none is
    # longer than h, and no two vertices or segments coincide.
    from flexure.geometry._mesh2d import _pslg

    sq = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    small = np.array([[10.0, 0.0], [20.0, 0.0], [20.0, 5.0], [10.0, 5.0]])
    top = np.array([[0.0, 10.0], [10.0, 10.0], [10.0, 12.0], [0.0, 12.0]])
    verts, segs = _pslg([sq, small, top], h)
    length = np.hypot(*(verts[segs[:, 1]] - verts[segs[:, 0]]).T)
    assert length.sum() == pytest.approx(79.0, rel=1e-12)
    assert length.max() <= h * (1 + 1e-9)
    assert len({tuple(np.round(v, 9)) for v in verts}) == len(verts)
    assert np.any(np.all(np.isclose(verts, [10.0, 5.0]), axis=1))  # the T-junction
    assert len({tuple(s) for s in segs}) == len(segs) and np.all(segs[:, 0] < segs[:, 1])
