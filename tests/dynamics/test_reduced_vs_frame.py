"""The reduced-order stroke model against the full frame dynamics (issue 12, item 5).

The reference is the pivot's co-rotational beam network with the resonant mass, the wing
dashpot and the driven base, integrated in time by generalized-alpha to the periodic
steady state (``flexure.dynamics.frame_stroke_response``; its own tests: closed-form
frequency response, time-step order, energy balance, rigid-hinge limit).  The issue's
bar: amplitude within 2 %, axis wander within 10 %.  Each frame run takes tens of
seconds, so these are slow; the fast tests of both models (tests/dynamics/
test_reduced.py, test_frame_stroke.py, tests/fem/test_frame_transient.py) cover the code.
"""

from __future__ import annotations

import pytest

import flexure
from flexure.dynamics._as_built import as_built_stroke

CASES = [
    ("paper", flexure.bhushan_tomlin(), flexure.ResonanceOptions(target_amplitude=None)),
]


@pytest.mark.slow
@pytest.mark.parametrize("mounting", ["drive-normal", "drive-in-plane"])
@pytest.mark.parametrize(("name", "design", "ropt"), CASES, ids=[c[0] for c in CASES])
def test_reduced_model_agrees_with_the_frame_dynamics(name, design, ropt, mounting) -> None:
    rom = as_built_stroke(design, "reduced", mounting, ropt)
    frame = as_built_stroke(design, "frame", mounting, ropt)
    assert rom.stroke_amplitude == pytest.approx(frame.stroke_amplitude, rel=0.02)
    assert rom.peak_wander is not None and frame.peak_wander is not None
    assert rom.peak_wander == pytest.approx(frame.peak_wander, rel=0.10)
    # Both see the same ideal hinge, which over-predicts the stroke of this pivot.
    assert rom.ideal_amplitude == pytest.approx(frame.ideal_amplitude, rel=1e-9)
    assert frame.ideal_pivot_amplitude_error > 0
