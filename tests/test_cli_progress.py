"""Progress of the long commands on stderr, ``--quiet``, and Ctrl-C in a single-process solve."""

from __future__ import annotations

import io
import itertools
import json
import os
import queue
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

import flexure
from flexure.cli import _progress, main
from flexure.cli._progress import PROGRESS_LINE, StderrProgress


class _Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_off_terminal_lines_start_of_stage_and_every_interval() -> None:
    clock, out = _Clock(), io.StringIO()
    shown = StderrProgress(out, terminal=False, tick=None, clock=clock)
    shown("beam model", 0, 3)              # within the first second: nothing
    clock.now += 1.5
    shown("beam model", 1, 3)              # due now: the stage's first line
    clock.now += 5
    shown("beam model", 2, 3)              # same stage, < 10 s later: nothing
    clock.now += 5
    shown("beam model", 3, 3)              # 10 s after the last line
    shown("writing the report", 0, None)   # a new stage: at once
    clock.now += 3600
    shown("sweep", 7, None)
    shown.close()
    assert out.getvalue().splitlines() == [
        "flexure: [0:01] beam model 1/3",
        "flexure: [0:11] beam model 3/3",
        "flexure: [0:11] writing the report",
        "flexure: [1:00:11] sweep 7",
    ]
    assert all(PROGRESS_LINE.match(line) for line in out.getvalue().splitlines())
    assert not PROGRESS_LINE.match("flexure: error: interrupted")


def test_terminal_line_is_rewritten_and_cleared() -> None:
    clock, out = _Clock(), io.StringIO()
    shown = StderrProgress(out, terminal=True, tick=None, clock=clock, delay=0.0)
    shown("solid model: nonlinear path, % of 60 deg", 35, 100)
    clock.now += 1
    shown("solid model: nonlinear path, % of 60 deg", 40, 100)
    shown.close()
    text = out.getvalue()
    assert "\n" not in text and "\r" in text and "40/100" in text
    assert text.endswith("\r")  # the line is blanked at the end


def test_the_thread_reports_a_long_step() -> None:
    # No call for a while (a long factorisation): the thread still shows the stage.
    out = io.StringIO()
    with StderrProgress(out, terminal=False, tick=0.01, delay=0.05, interval=0.1) as shown:
        shown("fillet check: plate model", 1, 2)
        time.sleep(0.5)
    lines = out.getvalue().splitlines()
    assert len(lines) >= 2 and all(" fillet check: plate model 1/2" in x for x in lines)
    with StderrProgress(io.StringIO(), terminal=False, tick=0.01) as unused:
        assert unused._thread is None  # nothing reported, no thread


def test_report_progress_is_on_stderr_and_json_on_stdout(
        tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    # The real analysis and stroke model; the pictures and cut files are another test's.
    monkeypatch.setattr(_progress, "DELAY", 0.0)
    monkeypatch.setattr(flexure, "write_report", lambda report, folder, **kw: [])
    code = main(["report", "--no-fillet-check", "--no-operating-loads", "--steps", "4",
                 "--out", str(tmp_path / "r"), "--json"])
    out, err = capsys.readouterr()
    assert code == 0
    assert json.loads(out)["model"] == "beam"
    lines = err.splitlines()
    assert lines and all(PROGRESS_LINE.match(line) for line in lines), err
    # "stage done/total", or "stage done" where the total is not known in advance
    stages = {re.sub(r" \d+(/\d+)?$", "", line.split("] ", 1)[1]) for line in lines}
    assert {"beam model", "stroke model", "stroke model: tuning the mass"} <= stages, err
    assert lines[-1].endswith("] writing the report"), err


def test_quiet_shows_no_progress(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                 monkeypatch: pytest.MonkeyPatch) -> None:
    # The CLI's wiring, with a stand-in for the report: the progress it is given (none
    # with --quiet) shows before the one line of an error.
    monkeypatch.setattr(_progress, "DELAY", 0.0)
    given = []

    def fake_report(*args: object, progress: flexure.Progress | None = None,
                    **kwargs: object) -> None:
        given.append(progress)
        if progress is not None:
            progress("beam model", 0, 3)
        raise flexure.ConvergenceError("test: stop", last_converged=0.0)

    monkeypatch.setattr(flexure, "report", fake_report)
    for quiet in ([], ["--quiet"], ["-q"]):
        code = main(["report", *quiet, "--out", str(tmp_path / "r")])
        err = capsys.readouterr().err.splitlines()
        assert code == 1
        assert err[-1] == "flexure: error: solver did not converge: test: stop"
        if quiet:
            assert given[-1] is None and len(err) == 1
        else:
            assert isinstance(given[-1], StderrProgress)
            assert [PROGRESS_LINE.sub("", line) for line in err[:-1]] == ["beam model 0/3"]
    assert not (tmp_path / "r").exists()


def test_the_solid_reports_its_path_and_newton_iterations() -> None:
    # What `report --model solid --solid-nonlinear` shows, on a cheap mesh and angle.
    seen: list[tuple[str, int, int | None]] = []

    def record(stage: str, done: int, total: int | None) -> None:
        seen.append((stage, done, total))

    design = flexure.preset("bending-leaf")
    flexure.analyze(design, flexure.SolidModelOptions(nonlinear=True, mesh_size=0.1e-3),
                    flexure.AnalysisOptions(max_rotation=0.2, n_steps=2, drift=False,
                                            n_modes=0), progress=record)
    path = [s for s in seen if "nonlinear path" in s[0]]
    assert seen[0] == ("solid model", 0, 2) and path[0][1] == 0 and path[-1][1:] == (100, 100)
    assert len(path) >= 4  # the Newton iterations are reported too
    assert all(b[1] >= a[1] for a, b in itertools.pairwise(path))  # counts never go back


def test_ctrl_c_in_a_single_process_solve(tmp_path: Path) -> None:
    # The nonlinear solid (minutes on the paper's pivot) stopped at its first progress
    # line: exit 130 within seconds (no native solver holds the interrupt back), one line
    # besides the progress, no traceback, and no output folder.
    out = tmp_path / "report"
    cmd = [sys.executable, "-m", "flexure", "report", "--model", "solid", "--solid-nonlinear",
           "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, cwd=tmp_path,
                            env={**os.environ, "MPLBACKEND": "Agg"})
    lines: queue.Queue[str] = queue.Queue()
    assert proc.stderr is not None
    stderr = proc.stderr
    reader = threading.Thread(target=lambda: [lines.put(x) for x in stderr], daemon=True)
    reader.start()
    try:
        first = lines.get(timeout=120)
    except queue.Empty:
        proc.kill()
        raise
    assert PROGRESS_LINE.match(first), first
    sent = time.monotonic()
    os.killpg(proc.pid, signal.SIGINT)
    proc.wait(timeout=60)
    waited = time.monotonic() - sent
    reader.join(timeout=10)
    err = [first]
    while not lines.empty():
        err.append(lines.get_nowait())
    assert proc.returncode == 130, err
    assert waited < 15, f"the interrupt took {waited:.1f} s"
    others = [x.rstrip("\n") for x in err if not PROGRESS_LINE.match(x)]
    assert others == ["flexure: error: interrupted"], err
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == []


@pytest.mark.slow  # ~15 s compiling; test_interrupts.py checks the deferral's wiring
def test_ctrl_c_during_the_beam_networks_first_compile(tmp_path: Path) -> None:
    # A default report on an empty Numba cache compiles the beam network's Newton loop
    # (~10-15 s); a Ctrl-C 5 s in lands inside that compile.  Without the deferral the
    # process hung (> 120 s), or failed with Numba's "no compiled object yet", or exited
    # 130, by where in the compile the signal landed (session 16, interrupts at 5-10 s);
    # it must exit 130 with the one line.
    cache = tmp_path / "numba-cache"
    cache.mkdir()
    out = tmp_path / "report"
    proc = subprocess.Popen([sys.executable, "-m", "flexure", "report", "-q", "--no-plots",
                             "--out", str(out)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, start_new_session=True,
                            cwd=tmp_path, env={**os.environ, "MPLBACKEND": "Agg",
                                               "NUMBA_CACHE_DIR": str(cache)})
    time.sleep(5)
    os.killpg(proc.pid, signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=90)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise
    assert proc.returncode == 130, err
    assert err.strip().splitlines() == ["flexure: error: interrupted"], err
    assert not out.exists()
