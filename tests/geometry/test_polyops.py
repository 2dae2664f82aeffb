"""The manifold3d compatibility function (``round_offset``), on manifold3d 3.x and 4.x.

CI runs this file at the newest manifold3d (4.x, ``quality=``) and at the declared
minimum (3.x, ``circular_segments=``).
"""

from __future__ import annotations

import math

import manifold3d as m3d
import numpy as np
import pytest

from flexure.geometry._morphology import closing, opening
from flexure.geometry._polyops import rings, round_offset, signed_area

S, R = 100.0, 10.0  # square side and offset radius, um (the unit of all CrossSection work)


def _area(cs: m3d.CrossSection) -> float:
    return float(sum(signed_area(r) for r in rings(cs)))


@pytest.mark.parametrize("segments", [8, 32, 128])
def test_round_offset_of_a_square_is_its_parallel_body(segments: int) -> None:
    # Steiner: the r-parallel body of a convex polygon has area A + P r + pi r^2; with
    # round joins of n segments per turn the four corner arcs together make one
    # polygonal circle, between the inscribed n-gon (n/2 r^2 sin(2 pi / n)) and the disc.
    cs = m3d.CrossSection.square((S, S))
    grown = _area(round_offset(cs, R, segments))
    flat = S * S + 4 * S * R
    inscribed = segments / 2 * R * R * math.sin(2 * math.pi / segments)
    assert flat + inscribed * (1 - 1e-9) <= grown <= flat + math.pi * R * R * (1 + 1e-9)
    # The segments really set the resolution: the arc area deficit is O(1/n^2), as for
    # the inscribed polygon (pi r^2 - inscribed ~ 2 pi^3 r^2 / (3 n^2)).
    deficit = flat + math.pi * R * R - grown
    assert deficit <= 2.0 * (math.pi * R * R - inscribed) + 1e-9
    # Shrinking back by R gives the square again, but for the small dents that eroding
    # a polygonal arc leaves at the corners (at most the polygon's arc deficit).
    back = _area(round_offset(round_offset(cs, R, segments), -R, segments))
    assert S * S - (math.pi * R * R - inscribed) <= back <= S * S * (1 + 1e-12)


def test_closing_fills_a_concave_corner_with_a_fillet() -> None:
    # An L of two 100 x 40 arms: a closing with a disc of radius r adds the fillet area
    # r^2 (1 - pi/4) at the one concave corner; an opening removes r^2 (1 - pi/4) at
    # each of the five convex corners (up to the round joins' polygon error).
    ell = m3d.CrossSection.square((S, 40.0)) + m3d.CrossSection.square((40.0, S))
    base = _area(ell)
    added = _area(closing(ell, R, 256)) - base
    removed = base - _area(opening(ell, R, 256))
    corner = R * R * (1 - math.pi / 4)
    assert added == pytest.approx(corner, rel=0.02)
    assert removed == pytest.approx(5 * corner, rel=0.02)
    assert np.isfinite(added) and np.isfinite(removed)


def _round_closing(cs: m3d.CrossSection, r: float, segments: int) -> m3d.CrossSection:
    # the closing as the definition reads: round dilation, then round erosion
    return round_offset(round_offset(cs, r, segments), -r, segments)


def _comb() -> m3d.CrossSection:
    # a 200 x 40 bar with three 10 x 10 teeth on top: each tooth's two concave corners
    # sit 10 um from its convex ones, inside the zone where a mitred dilation differs
    bar = m3d.CrossSection.square((200.0, 40.0))
    teeth = [m3d.CrossSection.square((10.0, 10.0)).translate((x, 40.0)) for x in (40, 90, 140)]
    return m3d.CrossSection.batch_boolean([bar, *teeth], m3d.OpType.Add)


def _ell() -> m3d.CrossSection:
    return m3d.CrossSection.square((S, 40.0)) + m3d.CrossSection.square((40.0, S))


def _cross() -> m3d.CrossSection:
    # two 300 x 20 um bars crossing at 30 deg: concave corners of 30 and 150 deg, the
    # convex corners 150 um away at the bars' ends
    bar = m3d.CrossSection.square((300.0, 20.0)).translate((-150.0, -10.0))
    return bar + bar.rotate(30.0)


@pytest.mark.parametrize(("shape", "fallback"), [(_ell, False), (_cross, False), (_comb, True)])
def test_the_fast_closing_adds_what_the_round_closing_adds(shape, fallback,  # type: ignore[no-untyped-def]
                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    # closing() first erodes a mitred dilation (no arcs to erode) and keeps it only where
    # it provably equals the round closing; reference: the round closing itself, the
    # definition.  The pieces either adds to the shape agree to the sliver threshold of
    # the residue analysis (1e-5 r^2).
    import flexure.geometry._morphology as morph

    calls: list[float] = []

    def spy(cs: m3d.CrossSection, delta: float, segments: int) -> m3d.CrossSection:
        calls.append(delta)
        return round_offset(cs, delta, segments)

    monkeypatch.setattr(morph, "round_offset", spy)
    cs = shape()
    fast = morph.closing(cs, R, 256)
    ref = _round_closing(cs, R, 256)
    added, ref_added = fast - cs, ref - cs
    assert ref_added.area() > 0.5 * R * R * (1 - math.pi / 4)  # there are fillets to compare
    assert (added - ref_added).area() + (ref_added - added).area() <= 1e-5 * R * R
    # the round erosion (the slow one) ran only where the fast closing could differ
    assert (calls.count(-R) == 2) == fallback
