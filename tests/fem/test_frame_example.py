"""Runs examples/frame_large_rotation.py (the circle closes to 1e-4 of L, verification.md)."""

from __future__ import annotations

import runpy
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "frame_large_rotation.py"


def test_example_runs_and_matches_closed_form(capsys) -> None:  # type: ignore[no-untyped-def]
    ns = runpy.run_path(str(EXAMPLE), run_name="example")
    worst = ns["main"]()
    out = capsys.readouterr().out
    assert "worst tip error" in out and out.count("\n") > 16
    assert worst < 1e-4
