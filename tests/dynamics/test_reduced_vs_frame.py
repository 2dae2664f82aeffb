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


def _ropt(z_max: float = 0.8e-3) -> flexure.ResonanceOptions:
    return flexure.ResonanceOptions(z_max=z_max, target_amplitude=None)


# (name, design, mounting, set-up): the paper's pivot in its transmission, and the
# torsion-bar leaf with the drive reduced to where the reduced model claims validity
# (pad tilt < 0.1 rad, wander < 0.1 L: its result carries no note); with the full 0.8 mm
# drive the leaf tilts ~0.2-0.5 rad and the reduced model says so.
CASES = [
    ("paper", flexure.bhushan_tomlin(), "drive-normal", _ropt()),
    ("paper", flexure.bhushan_tomlin(), "drive-in-plane", _ropt()),
    ("leaf", flexure.preset("torsion-bar"), "drive-normal", _ropt(0.12e-3)),
    ("leaf", flexure.preset("torsion-bar"), "drive-in-plane", _ropt(0.2e-3)),
]


@pytest.mark.slow
@pytest.mark.parametrize(("name", "design", "mounting", "ropt"), CASES,
                         ids=[f"{c[0]}-{c[2]}" for c in CASES])
def test_reduced_model_agrees_with_the_frame_dynamics(name, design, mounting, ropt) -> None:
    rom = as_built_stroke(design, "reduced", mounting, ropt)
    assert rom.note == ""  # inside the reduced model's stated range
    frame = as_built_stroke(design, "frame", mounting, ropt)
    assert rom.stroke_amplitude == pytest.approx(frame.stroke_amplitude, rel=0.02)
    assert rom.peak_wander is not None and frame.peak_wander is not None
    assert rom.peak_wander == pytest.approx(frame.peak_wander, rel=0.10)
    # Both see the same ideal hinge, which over-predicts the stroke of these pivots
    # (measured: paper +2.2 / +6.6 %, leaf x3.3 / +22 %).
    assert rom.ideal_amplitude == pytest.approx(frame.ideal_amplitude, rel=1e-9)
    assert frame.ideal_pivot_amplitude_error > 0
