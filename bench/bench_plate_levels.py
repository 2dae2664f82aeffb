"""The report's plate fillet study, level by level: the element in closed form, its
bubbles condensed (the default) or not, against scikit-fem's quadrature (issue 13).

Run: ``python bench/bench_plate_levels.py [--repeat N]``.  Each run is a fresh
interpreter (the first level pays scikit-fem's and the solver's first use), one BLAS
thread as in the report's worker, the three paths alternating.  It prints, per run, the
wall time of each level (the paper's pivot, fillet elements r/4, r/2, r/8: the order the
report's worker runs them) and their sum, then the median sums and their ratios to the
quadrature's, and the largest relative difference of k_t and of the peak von Mises from
the quadrature path's.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys

_RUN = r"""
import json, sys, time
from dataclasses import replace
from threadpoolctl import threadpool_limits
import flexure
from flexure.fem._continuum import _plate, _plate_arrays
from flexure.models._options import PlateModelOptions
from flexure.models._stress import default_fillet_mesh_size
_plate_arrays._CLOSED_FORM[:] = [sys.argv[1] != "quadrature"]
if sys.argv[1] == "closed":
    element = _plate_arrays.plate_element
    _plate.plate_element = lambda *a, **k: element(*a, **k, condense=False)
d = flexure.bhushan_tomlin()
base = PlateModelOptions()
f = default_fillet_mesh_size(d, base.mesh_size)
opt = flexure.AnalysisOptions(drift=False, n_modes=0)
out = []
with threadpool_limits(1):
    for h in (f, 2 * f, f / 2):
        t = time.perf_counter()
        a = flexure.analyze(d, replace(base, fillet_mesh_size=h), opt)
        out.append([h, time.perf_counter() - t, a.stiffness_linear, a.peak_von_mises,
                    a.details["mesh"]["dof"]])
print(json.dumps(out))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    paths = ("quadrature", "closed", "condensed")
    sums: dict[str, list[float]] = {path: [] for path in paths}
    last: dict[str, list[list[float]]] = {}
    for _ in range(args.repeat):
        for path in paths:
            done = subprocess.run([sys.executable, "-c", _RUN, path], capture_output=True,
                                  text=True, check=True)
            levels = json.loads(done.stdout)
            last[path] = levels
            sums[path].append(sum(lv[1] for lv in levels))
            times = ", ".join(f"{lv[0] * 1e6:.3g} um {lv[1]:.2f} s ({lv[4]} dof)"
                              for lv in levels)
            print(f"{path:10s} {times}; sum {sums[path][-1]:.2f} s")
    q = statistics.median(sums["quadrature"])
    print("median sum: " + ", ".join(
        f"{path} {statistics.median(sums[path]):.2f} s ({statistics.median(sums[path]) / q:.2f})"
        for path in paths))
    ref = last["quadrature"]
    for path in paths[1:]:
        dk = max(abs(x[2] / y[2] - 1) for x, y in zip(last[path], ref, strict=True))
        ds = max(abs(x[3] / y[3] - 1) for x, y in zip(last[path], ref, strict=True))
        print(f"{path}: largest relative difference from quadrature: k_t {dk:.1e}, "
              f"peak von Mises {ds:.1e}")


if __name__ == "__main__":
    main()
