"""The examples run end to end; plot functions write complete PNGs atomically."""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

import pytest

from flexure import (
    StrokeParameters,
    frequency_response,
    plot_frequency_response,
    plot_phase_portrait,
    plot_time_history,
    transient,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("name,files", [
    ("stroke_resonance.py", ["stroke_transient.png", "stroke_orbit.png", "stroke_response.png"]),
    ("pitch_mechanism.py", ["pitch_steady.png", "pitch_orbit.png", "pitch_tuned.png"]),
])
def test_example_runs(name, files, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", [name, str(tmp_path)])
    runpy.run_path(str(EXAMPLES / name), run_name="__main__")
    out = capsys.readouterr().out
    assert "plots written" in out
    for f in files:
        assert (tmp_path / f).read_bytes()[:8] == PNG


def test_plots_are_written_atomically(tmp_path, paper_stroke):
    p = StrokeParameters(z_max=0.2e-3)
    resp = frequency_response(p, 150, 250, step=0.08)
    paths = [plot_time_history(paper_stroke, tmp_path / "a.png"),
             plot_time_history(transient(p, periods=3), tmp_path / "b.png"),
             plot_phase_portrait(paper_stroke, tmp_path / "c.png"),
             plot_frequency_response(resp, tmp_path / "d.png")]
    for path in paths:
        assert path.read_bytes()[:8] == PNG
    assert sorted(x.name for x in tmp_path.iterdir()) == ["a.png", "b.png", "c.png", "d.png"]
    with pytest.raises(OSError):
        plot_phase_portrait(paper_stroke, tmp_path / "missing" / "e.png")
    assert not (tmp_path / "missing").exists()
