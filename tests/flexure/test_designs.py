"""Design objects: validation at construction, layout invariants, presets, materials."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

import flexure
from flexure import DesignError, LeafPivot, SerpentinePivot


@pytest.mark.parametrize("field", ["beam_length", "beam_width", "thickness", "gap",
                                   "connector_length", "output_pad_width", "base_pad_width"])
@pytest.mark.parametrize("value", [0.0, -1e-3, math.nan, math.inf])
def test_non_positive_or_non_finite_sizes_are_rejected(field: str, value: float) -> None:
    with pytest.raises(DesignError) as info:
        SerpentinePivot(**{field: value})
    assert info.value.field == field
    assert field in str(info.value)


def test_gap_below_min_feature_names_field_and_range() -> None:
    with pytest.raises(DesignError, match=r"gap = 0\.01 mm .*min_feature = 0\.025 mm"):
        SerpentinePivot(gap=10e-6)


def test_width_below_min_feature() -> None:
    with pytest.raises(DesignError, match="beam_width"):
        SerpentinePivot(beam_width=20e-6, min_feature=25e-6)


def test_fillet_larger_than_gap_allows() -> None:
    with pytest.raises(DesignError, match=r"fillet_radius .* gap / 2 = 0\.05 mm"):
        SerpentinePivot(fillet_radius=60e-6)


def test_fillet_of_half_the_gap_is_rejected_and_just_below_builds() -> None:
    # At exactly gap / 2 the two fillets of a slot end meet: the closing fills the
    # slot, so construction must refuse it rather than the outline failing later.
    with pytest.raises(DesignError, match=r"fillet_radius .* < gap / 2"):
        SerpentinePivot(fillet_radius=50e-6, gap=100e-6)
    import flexure

    assert flexure.outline(SerpentinePivot(fillet_radius=49.99e-6, gap=100e-6)).area > 0


def test_bad_counts_and_choices() -> None:
    with pytest.raises(DesignError, match=r"n_beams = 0 .*\[1, 64\]"):
        SerpentinePivot(n_beams=0)
    with pytest.raises(DesignError, match="n_branches"):
        SerpentinePivot(n_branches=3)
    with pytest.raises(DesignError, match="must be an integer"):
        SerpentinePivot(n_beams=2.5)  # type: ignore[arg-type]
    with pytest.raises(DesignError, match="orientation"):
        SerpentinePivot(orientation="diagonal")  # type: ignore[arg-type]
    with pytest.raises(DesignError, match="layout = 'offset' needs"):
        SerpentinePivot(layout="offset", orientation="along")


def test_hole_must_fit_pad() -> None:
    with pytest.raises(DesignError, match="hole_diameter"):
        SerpentinePivot(hole_diameter=0.6e-3)
    with pytest.raises(DesignError, match="hole_diameter"):
        LeafPivot(hole_diameter=0.59e-3)


def test_variants_by_replace_are_validated() -> None:
    d = flexure.bhushan_tomlin()
    assert dataclasses.replace(d, n_beams=4).n_beams_total == 8
    with pytest.raises(DesignError):
        dataclasses.replace(d, gap=-1.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        d.gap = 1.0  # type: ignore[misc]


def test_unknown_preset_and_temper() -> None:
    with pytest.raises(DesignError, match="not a known preset"):
        flexure.preset("bhushan")
    with pytest.raises(DesignError, match="full-hard"):
        flexure.steel_301("extra-hard")


def test_bhushan_tomlin_matches_table_1() -> None:
    # Bhushan & Tomlin, Table 1: 16 beams, 1 mm x 0.1 mm x 38 um, 301 steel.
    d = flexure.bhushan_tomlin()
    assert d.n_beams_total == 16
    assert (d.beam_length, d.beam_width, d.thickness) == (1e-3, 0.1e-3, 38e-6)
    assert d.material.name.startswith("AISI 301")
    beams = [s for s in flexure.layout(d).network.segments if s.role is flexure.SegmentRole.BEAM]
    assert len(beams) == 16
    for s in beams:
        assert s.length == pytest.approx(1e-3, rel=1e-12)
        # Centred layout: each beam crosses the axis (x) at its mid-point
        # (pivot-layout-notes.md), i.e. its mid-point has y = 0, z = 0.
        mid = (s.start + s.end) / 2
        assert abs(mid[1]) < 1e-15 and mid[2] == 0.0
        # ... and runs across the axis.
        assert abs((s.end - s.start)[0]) < 1e-15


@pytest.mark.parametrize("name", list(flexure.PRESETS))
def test_every_segment_end_lies_on_exactly_one_rigid_body(name: str) -> None:
    net = flexure.layout(flexure.preset(name)).network
    body_pts = np.vstack([b.points for b in net.bodies])
    owner = np.concatenate([[i] * len(b.points) for i, b in enumerate(net.bodies)])
    ends = np.vstack([np.vstack([s.start, s.end]) for s in net.segments])
    tree = cKDTree(body_pts)
    # every end has a body point at distance 0, of exactly one body ...
    for end in ends:
        hits = tree.query_ball_point(end, 1e-12)
        assert hits and len({owner[h] for h in hits}) == 1
    # ... and every attachment point (all but the reference points) carries a segment end
    attach = np.vstack([b.points[1:] for b in net.bodies])
    dist, _ = cKDTree(ends).query(attach)
    assert dist.max() < 1e-15
    assert len(net.bodies_with_role(flexure.BodyRole.OUTPUT)) == 1
    assert len(net.bodies_with_role(flexure.BodyRole.BASE)) >= 1


def test_materials_from_reference_table() -> None:
    # shared/reference/materials-301.md: ASTM A666 minimums / typical values.
    table = {  # temper: (UTS MPa, yield MPa, fatigue MPa or None)
        "annealed": (827, 310, None),
        "1/4-hard": (860, 515, None),
        "1/2-hard": (1034, 758, None),
        "3/4-hard": (1205, 930, 600),
        "full-hard": (1275, 965, 552),
    }
    for temper, (uts, ys, fat) in table.items():
        m = flexure.steel_301(temper)
        assert m.ultimate_strength == uts * 1e6
        assert m.yield_strength == ys * 1e6
        assert m.fatigue_strength == (None if fat is None else fat * 1e6)
        assert m.youngs_modulus == 193e9
        assert m.density == 7880.0
        assert m.shear_modulus == pytest.approx(193e9 / 2.6, rel=1e-15)
        assert m.source
    # full hard: compressive yield 793 MPa governs von Mises checks
    assert flexure.steel_301("full-hard").design_yield_strength == 793e6


def test_user_material_is_validated() -> None:
    with pytest.raises(DesignError, match="poissons_ratio"):
        flexure.Material("x", 1e9, 0.5, 1000.0)
    with pytest.raises(DesignError, match="youngs_modulus"):
        flexure.Material("x", -1e9, 0.3, 1000.0)
