"""A default report's two halves on a time line: when each stage starts, when the worker
starts and ends (issue 13).

Run: ``python bench/bench_report_timeline.py [--no-plots]`` (a fresh interpreter each
time: the times include the imports; ``--no-plots`` as the CLI's: no pictures, and none
of their modules imported while the report waits).

``flexure.report(bhushan_tomlin(), jobs=2)`` with a time-stamped progress hook (the first
event of each stage), the worker's fillet check wrapped to note its start and end (the
wrapper is inherited by the forked worker, which writes its times to a temporary file),
then ``write_report`` with the pictures.  All times in s from the interpreter's first
line.  Where the main half reaches ``fillet check: plate study (in a worker process)``
before the worker ends, the report waits for the worker.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

T0 = time.time()

import flexure  # noqa: E402
from flexure.reporting import _report  # noqa: E402

_STAMP = os.path.join(tempfile.gettempdir(), f"flexure-timeline-{os.getpid()}.txt")
_worker = _report._worker_fillet_check


def _timed_worker(design, options):  # type: ignore[no-untyped-def]
    start = time.time()
    out = _worker(design, options)
    with open(_STAMP, "w", encoding="ascii") as f:
        f.write(f"{start - T0:.2f} {time.time() - T0:.2f}\n")
    return out


def main() -> None:
    _report._worker_fillet_check = _timed_worker
    events: list[tuple[float, str]] = []

    def progress(stage: str, _done: int, _total: int | None) -> None:
        events.append((time.time() - T0, stage))

    plots = "--no-plots" not in sys.argv[1:]
    rep = flexure.report(flexure.bhushan_tomlin(), jobs=2, progress=progress, plots=plots)
    t_report = time.time() - T0
    with tempfile.TemporaryDirectory() as tmp:
        flexure.write_report(rep, os.path.join(tmp, "out"), plots=plots)
    t_written = time.time() - T0
    seen: set[str] = set()
    print(f"load average {os.getloadavg()[0]:.2f}")
    for t, stage in events:
        key = " ".join(stage.split(" ")[:3])
        if key not in seen:
            seen.add(key)
            print(f"{t:6.2f}  {stage}")
    try:
        with open(_STAMP, encoding="ascii") as f:
            start, end = f.read().split()
        os.remove(_STAMP)
        print(f"{float(start):6.2f}  worker: starts\n{float(end):6.2f}  worker: ends")
    except OSError:
        print("  (no worker: one core, or the fillet check ran in this process)")
    print(f"{t_report:6.2f}  report() returns\n{t_written:6.2f}  written")


if __name__ == "__main__":
    main()
