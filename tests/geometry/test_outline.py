"""build_outline and Outline: closed-form areas, arcs, kerf, and manufacturability errors.

Reference values are closed forms.  Tolerances: manifold rounds coordinates
to ~5e-9 µm (5e-15 m) and the arcs are recovered by fitting, so exact areas
agree to ~1e-12 relative; 1e-9 is used.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import geometry as g

from .conftest import FILLET, MIN_FEATURE, MM, SERPENTINE_AREA, rect, serpentine_parts, shoelace

REL = 1e-9


def test_rectangle_area_bounds_perimeter() -> None:
    o = g.build_outline([rect(0, 0, 1.0, 0.1)])
    assert o.area == pytest.approx(0.1 * MM**2, rel=REL)
    assert o.perimeter == pytest.approx(2.2 * MM, rel=REL)
    np.testing.assert_allclose(o.bounds, [[0, 0], [1 * MM, 0.1 * MM]], atol=1e-15)
    assert len(o.contours) == 1 and o.n_arcs == 0
    assert not o.contours[0].is_hole and o.contours[0].signed_area > 0


def test_clockwise_input_is_accepted() -> None:
    o = g.build_outline([rect(0, 0, 1.0, 0.5)[::-1]])
    assert o.area == pytest.approx(0.5 * MM**2, rel=REL)


def test_rectangle_with_circular_hole() -> None:
    a, r = 1.0 * MM, 0.15 * MM
    o = g.build_outline([rect(0, 0, 1, 1)], [g.Circle((a / 2, a / 2), r)])
    assert o.area == pytest.approx(a * a - math.pi * r * r, rel=REL)
    (hole,) = o.holes
    # A full circle is two half arcs (|bulge| = tan(π/4) = 1) of sweep −π (clockwise).
    assert len(hole.vertices) == 2
    np.testing.assert_allclose(hole.bulges, [-1.0, -1.0], rtol=1e-6)
    assert hole.perimeter == pytest.approx(2 * math.pi * r, rel=REL)
    assert hole.signed_area == pytest.approx(-math.pi * r * r, rel=REL)
    assert o.perimeters == pytest.approx((4 * a, 2 * math.pi * r), rel=REL)


def test_hole_given_as_pair_and_polygon() -> None:
    o = g.build_outline(
        [rect(0, 0, 1, 1)], [((0.3 * MM, 0.3 * MM), 0.1 * MM), rect(0.6, 0.6, 0.8, 0.8)]
    )
    assert o.area == pytest.approx((1 - 0.04) * MM**2 - math.pi * (0.1 * MM) ** 2, rel=REL)


def test_l_shape_concave_fillet() -> None:
    # One concave 90° corner: the fillet adds r²(1 − π/4); convex corners stay sharp.
    r = FILLET
    o = g.build_outline([rect(0, 0, 1, 0.1), rect(0, 0, 0.1, 1)], fillet_radius=r)
    assert o.area == pytest.approx(0.19 * MM**2 + r * r * (1 - math.pi / 4), rel=REL)
    (c,) = o.contours
    assert c.n_arcs == 1
    i = int(np.flatnonzero(c.bulges)[0])
    # Quarter arc, clockwise along the CCW outer contour: bulge = tan(−π/8).
    assert c.bulges[i] == pytest.approx(math.tan(-math.pi / 8), rel=1e-6)
    # Tangent points at distance r from the corner (0.1, 0.1) mm along both edges.
    ends = {
        tuple(np.round(c.vertices[i] / MM, 9)),
        tuple(np.round(c.vertices[(i + 1) % len(c.vertices)] / MM, 9)),
    }
    assert ends == {(0.12, 0.1), (0.1, 0.12)}
    # 6 corners, all sharp except the filleted one: 7 vertices.
    assert len(c.vertices) == 7
    # Perimeter: the sharp corner path 2·r is replaced by the arc π·r/2.
    assert c.perimeter == pytest.approx(4.0 * MM - 2 * r + math.pi * r / 2, rel=REL)


def test_fillet_at_non_right_angle_is_exact() -> None:
    # Two strips meeting at 60°: a concave corner of turning φ gets the fillet area
    # r²(tan(φ/2) − φ/2) on each side where the strips meet.
    t = math.radians(60)
    rot = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
    a = rect(0, -0.05, 1, 0.05)
    b = a @ rot.T
    plain = g.build_outline([a, b])
    r = FILLET
    o = g.build_outline([a, b], fillet_radius=r)
    # Concave corners: one of turning 60° (between the arms), one of 180° − 60° = 120°.
    extra = sum(r * r * (math.tan(p / 2) - p / 2) for p in (math.radians(60), math.radians(120)))
    assert o.area == pytest.approx(plain.area + extra, rel=1e-9)
    assert o.n_arcs == 2


def test_kerf_rectangle_closed_form() -> None:
    # Growing by k/2 with round joins: area + perimeter·k/2 + π(k/2)² (4 convex quarter arcs).
    k = 30e-6
    o = g.build_outline([rect(0, 0, 1, 0.5)], kerf=k)
    assert o.area == pytest.approx(0.5 * MM**2 + 3.0 * MM * k / 2 + math.pi * (k / 2) ** 2, rel=REL)
    assert o.n_arcs == 4
    np.testing.assert_allclose(
        o.bounds, [[-k / 2, -k / 2], [1 * MM + k / 2, 0.5 * MM + k / 2]], atol=1e-15
    )
    assert o.kerf == k


def test_kerf_serpentine_steiner_formula(serpentine: g.Outline) -> None:
    # Steiner: offsetting by δ a region whose concave radii are all >= δ gives
    # A + P·δ + π·δ²·(1 − n_holes) and perimeter P + 2π·δ·(1 − n_holes).
    # The concave arcs (fillets, holes) are offset as manifold's 256-gons, whose
    # offset is a 256-gon of radius R − δ/cos(π/256): the recovered arc radius is
    # off by e = δ·(1/cos(π/256) − 1) = 7.5e-5·δ (0.75 nm here), so the area is
    # within e·P and the perimeter within 2π·e per full turn of concave arcs.
    k = 20e-6
    d = k / 2
    solids, holes = serpentine_parts()
    o = g.build_outline(solids, holes, fillet_radius=FILLET, min_feature=MIN_FEATURE, kerf=k)
    nh = len(serpentine.holes)
    e = d * (1 / math.cos(math.pi / 256) - 1)
    expected = serpentine.area + serpentine.perimeter * d + math.pi * d * d * (1 - nh)
    assert abs(o.area - expected) <= e * serpentine.perimeter
    expected_p = serpentine.perimeter + 2 * math.pi * d * (1 - nh)
    assert abs(o.perimeter - expected_p) <= 2 * math.pi * e * (nh + 18 / 4 + 1)
    # Every convex 90° corner gets an arc; the outer contour turns 360° in total
    # with 18 concave 90° fillets, so it has 4 + 18 = 22 convex corners.
    assert o.n_arcs == serpentine.n_arcs + 22


def test_serpentine_exact_area_and_arcs(serpentine: g.Outline) -> None:
    assert serpentine.area == pytest.approx(SERPENTINE_AREA, rel=REL)
    # 18 fillets + 2 holes × 2 half arcs.
    assert serpentine.n_arcs == 18 + 4
    assert len(serpentine.outer) == 1 and len(serpentine.holes) == 2
    np.testing.assert_allclose(serpentine.bounds / MM, [[-0.85, -0.1], [2.25, 1.1]], atol=1e-9)
    # The manifold section (polygonal) has nearly the same area.
    assert serpentine.section.area() == pytest.approx(serpentine.area, rel=1e-4)


@pytest.mark.parametrize("sagitta", [1e-6, 1e-7, 1e-8, 1e-9])
def test_flattened_area_converges(serpentine: g.Outline, sagitta: float) -> None:
    # Chords of sagitta s on arcs of total length L change the area by ~(2/3)·L·s
    # (here the arcs are concave so the polygon has more area), bounded by L·s.
    from .conftest import arc_length

    polys = serpentine.flatten(sagitta)
    area = sum(shoelace(p) for p in polys)
    lim = arc_length(serpentine) * sagitta
    err = area - serpentine.area
    assert 0 < err <= lim
    assert err >= 0.5 * lim  # it really is ~2/3 L s: the arcs are re-discretised
    # All flattened points lie on the exact contour: max chord deviation <= sagitta.
    hole = polys[1]
    centre = np.array([-0.55 * MM, 0.5 * MM])
    dist = np.hypot(*(hole - centre).T)
    np.testing.assert_allclose(dist, 0.15 * MM, rtol=1e-9)
    chord = np.hypot(*(np.roll(hole, -1, axis=0) - hole).T)
    sag = 0.15 * MM - np.sqrt((0.15 * MM) ** 2 - (chord / 2) ** 2)
    assert sag.max() <= sagitta * (1 + 1e-6)


def test_contours_are_immutable(serpentine: g.Outline) -> None:
    with pytest.raises(ValueError):
        serpentine.contours[0].vertices[0, 0] = 1.0
    with pytest.raises(AttributeError):
        serpentine.kerf = 1.0  # type: ignore[misc]


# --- errors -----------------------------------------------------------------------------


def test_disjoint_rectangles_raise() -> None:
    with pytest.raises(g.GeometryError, match=r"exactly one connected region, found 2.*mm"):
        g.build_outline([rect(0, 0, 1, 0.1), rect(0, 0.2, 1, 0.3)])


def test_hole_splitting_the_part_raises() -> None:
    with pytest.raises(g.GeometryError, match=r"solids minus holes.*found 2"):
        g.build_outline([rect(0, 0, 1, 0.2)], [rect(0.4, -0.1, 0.6, 0.3)])


def test_too_narrow_strip_raises_with_location() -> None:
    # A 20 µm bridge between two pads: located at its centre (0.75, 0.25) mm.
    solids = [rect(0, 0, 0.5, 0.5), rect(0.5, 0.24, 1.0, 0.26), rect(1.0, 0, 1.5, 0.5)]
    with pytest.raises(
        g.GeometryError,
        match=r"material narrower than min_feature = 25 µm.*\(0\.7500, 0\.2500\) mm",
    ):
        g.build_outline(solids, min_feature=MIN_FEATURE)
    # Exactly 25 µm passes.
    solids[1] = rect(0.5, 0.235, 1.0, 0.26)
    g.build_outline(solids, min_feature=MIN_FEATURE)


def test_too_narrow_dead_end_tab_raises() -> None:
    with pytest.raises(g.GeometryError, match="material narrower"):
        g.build_outline([rect(0, 0, 0.5, 0.5), rect(0.5, 0.24, 1.0, 0.26)], min_feature=MIN_FEATURE)


def test_thin_wall_between_hole_and_edge_raises() -> None:
    with pytest.raises(g.GeometryError, match=r"material narrower.*\(0\.5000, 0\.0"):
        g.build_outline(
            [rect(0, 0, 1, 1)],
            [g.Circle((0.5 * MM, 0.16 * MM), 0.15 * MM)],
            min_feature=MIN_FEATURE,
        )


def test_too_narrow_gap_raises() -> None:
    # Comb: 20 µm slot between two teeth.
    solids = [rect(0, 0, 1, 0.1), rect(0, 0, 0.1, 1), rect(0.12, 0, 0.22, 1)]
    with pytest.raises(g.GeometryError, match=r"gap narrower than min_feature = 25 µm.*\(0\.11"):
        g.build_outline(solids, min_feature=MIN_FEATURE)
    solids[2] = rect(0.125, 0, 0.225, 1)  # exactly 25 µm passes
    g.build_outline(solids, min_feature=MIN_FEATURE)


def test_tiny_hole_is_a_gap_below_min_feature() -> None:
    with pytest.raises(g.GeometryError, match="gap narrower"):
        g.build_outline(
            [rect(0, 0, 1, 1)], [g.Circle((0.5 * MM, 0.5 * MM), 10e-6)], min_feature=MIN_FEATURE
        )


def test_fillet_radius_too_large_for_gap() -> None:
    # 30 µm slot < 2·20 µm: the closing would fill it.
    solids = [rect(0, 0, 1, 0.1), rect(0, 0, 0.1, 1), rect(0.13, 0, 0.23, 1)]
    with pytest.raises(g.GeometryError, match=r"fillet_radius 20 µm closes a gap.*40 µm.*\(0\.11"):
        g.build_outline(solids, fillet_radius=FILLET)
    o = g.build_outline(solids, fillet_radius=14e-6)  # 28 µm < 30 µm: fine
    assert o.n_arcs == 3


def test_gap_narrower_than_kerf_raises() -> None:
    solids = [rect(0, 0, 1, 0.1), rect(0, 0, 0.1, 1), rect(0.13, 0, 0.23, 1)]
    with pytest.raises(g.GeometryError, match="gap narrower than kerf = 40 µm"):
        g.build_outline(solids, kerf=40e-6)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"fillet_radius": -1e-6}, "fillet_radius"),
        ({"kerf": math.nan}, "kerf"),
        ({"min_feature": math.inf}, "min_feature"),
        ({"circle_segments": 8}, "circle_segments"),
    ],
)
def test_bad_arguments(kwargs: dict[str, float], match: str) -> None:
    with pytest.raises(g.GeometryError, match=match):
        g.build_outline([rect(0, 0, 1, 1)], **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("solids", "match"),
    [
        ([], "at least one"),
        ([[[0, 0], [1, 1]]], "at least 3"),
        ([[[0, 0], [1, 0], [2, 0]]], "zero area"),
        ([np.zeros((3, 3))], r"shape \(k, 2\)"),
    ],
)
def test_bad_polygons(solids: list[object], match: str) -> None:
    with pytest.raises(g.GeometryError, match=match):
        g.build_outline(solids)  # type: ignore[arg-type]


def test_bad_hole() -> None:
    with pytest.raises(g.GeometryError, match="radius > 0"):
        g.build_outline([rect(0, 0, 1, 1)], [g.Circle((0.5 * MM, 0.5 * MM), -1.0)])


def test_plain_rectangle_passes_min_feature_regardless_of_float_noise() -> None:
    # Regression (found by the flexure property tests): a 549.6 x 119.2 um rectangle with
    # these exact coordinates made the opening leave a 1e-5 um strip along its bottom edge
    # that joined the two corner residues into one piece "touching a turning of pi".
    # A rectangle wider than min_feature in both directions has no thin feature.
    x0, x1 = 0.0003, 0.0008495689524204814
    y0, y1 = -0.0011479277711112422, -0.0010287475810231174
    rect = np.array([[x1, y0], [x1, y1], [x0, y1], [x0, y0]])
    out = g.build_outline([rect], min_feature=25e-6)
    assert out.area == pytest.approx((x1 - x0) * (y1 - y0), rel=1e-9)


def test_an_outline_survives_pickling(serpentine: g.Outline) -> None:
    # The report's worker process sends its outline back (issue 13): manifold3d's
    # CrossSection does not pickle, so Outline sends the section's polygons.  The copy
    # has the same polygons, vertex for vertex, the same exact contours, the area of the
    # closed form of the fixture (SERPENTINE_AREA), and it meshes to the same triangles.
    # (Vertex for vertex to 1e-15 m: manifold3d 3.x rounds a new section to ~5e-9 of its
    # units, which the copy's rebuilding in micrometres keeps below that; 4.x does not
    # round, and the scaling costs an ulp.)
    import pickle

    copy = pickle.loads(pickle.dumps(serpentine))
    assert copy.area == pytest.approx(SERPENTINE_AREA, rel=REL)
    before, after = serpentine.section.to_polygons(), copy.section.to_polygons()
    assert len(before) == len(after)
    for p, q in zip(before, after, strict=True):
        np.testing.assert_allclose(np.asarray(q), np.asarray(p), rtol=0, atol=1e-15)
    for c, d in zip(serpentine.contours, copy.contours, strict=True):
        np.testing.assert_array_equal(c.vertices, d.vertices)
        np.testing.assert_array_equal(c.bulges, d.bulges)
        assert c.is_hole == d.is_hole
    assert (copy.fillet_radius, copy.kerf, copy.min_feature) == (
        serpentine.fillet_radius, serpentine.kerf, serpentine.min_feature)
    h = 50e-6
    m1, m2 = g.mesh_outline(serpentine, h), g.mesh_outline(copy, h)
    np.testing.assert_array_equal(m1.triangles, m2.triangles)
    np.testing.assert_array_equal(m1.points, m2.points)
