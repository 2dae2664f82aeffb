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
