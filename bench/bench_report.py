"""Where a default ``flexure report`` spends its time (issue 13), stage by stage.

Run: ``python bench/bench_report.py [--repeat 3]``.

One process, the paper's pivot, the stages ``flexure.report`` runs by default timed
one by one (best of ``--repeat``; the first run also pays the imports): imports, the
beam analysis, the stroke resonance (eq. 1), the operating-load check (both
mountings), the plate fillet check (one plate analysis and the three-level stress
study), writing the files with and without the pictures; then the whole
``flexure.report`` + ``write_report`` for comparison, and the CLI wall time
(``python -m flexure report``, a fresh interpreter; by default with the fillet check in a
worker process on a 2-core machine, and with ``--jobs 1`` without).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time


def _best(fn, repeat):  # type: ignore[no-untyped-def]
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    t0 = time.perf_counter()
    import flexure
    from flexure.models._options import AnalysisOptions, PlateModelOptions
    from flexure.models._stress import fillet_stress_study
    from flexure.studies._transmission import transmission_check

    t_import = time.perf_counter() - t0
    design = flexure.bhushan_tomlin()
    ropt = flexure.ResonanceOptions()
    aopt = AnalysisOptions(resonant_mass=ropt.resonant_mass, resonant_arm=ropt.arm)
    rows = [("import flexure", t_import)]
    t, analysis = _best(lambda: flexure.analyze(design, options=aopt), args.repeat)
    rows.append(("beam analysis (60 deg, drift, modes)", t))
    t, res = _best(lambda: flexure.resonance(analysis, ropt), args.repeat)
    rows.append(("resonance (eq. 1, tuning)", t))
    t, _ = _best(lambda: transmission_check(design, res.solution), args.repeat)
    rows.append(("operating loads (2 mountings, 16 phases, buckling)", t))
    check_opt = AnalysisOptions(drift=False, n_modes=0)
    t, plate = _best(lambda: flexure.analyze(design, PlateModelOptions(), check_opt),
                     args.repeat)
    rows.append(("fillet check: plate r/4", t))
    t, _ = _best(lambda: fillet_stress_study(design, check_opt, analysis=plate), args.repeat)
    rows.append(("fillet check: study r/2, r/8 (r/4 reused)", t))
    rep = flexure.report(design)
    with tempfile.TemporaryDirectory() as tmp:
        t, _ = _best(lambda: flexure.write_report(rep, os.path.join(tmp, "a")), args.repeat)
        rows.append(("write_report, with pictures", t))
        t, _ = _best(lambda: flexure.write_report(rep, os.path.join(tmp, "b"), plots=False),
                     args.repeat)
        rows.append(("write_report, --no-plots", t))
        t, _ = _best(lambda: flexure.write_report(flexure.report(design),
                                                  os.path.join(tmp, "c")), 1)
        rows.append(("flexure.report + write_report, in process", t))
        for extra in ([], ["--no-plots"], ["--no-plots", "--no-operating-loads"],
                      ["--jobs", "1"], ["--jobs", "1", "--no-plots"]):
            cmd = [sys.executable, "-m", "flexure", "report", "--quiet", "--out",
                   os.path.join(tmp, "d"), *extra]
            t1 = time.perf_counter()
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            rows.append((f"CLI: flexure report {' '.join(extra)}".rstrip(),
                         time.perf_counter() - t1))
    print(f"load average {os.getloadavg()[0]:.2f}")
    for name, t in rows:
        print(f"{name:55s} {t:7.2f} s")


if __name__ == "__main__":
    main()
