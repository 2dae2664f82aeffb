"""Cost of the solid model's stress refinement study on the paper's pivot (issue 11).

Prints, for every level of :func:`flexure.models._stress.solid_study_levels` (default:
fillet elements r/2, r/4, r/8 with 1, 2, 4 layers), the DOF and memory estimated before
meshing, and solves (linear, each level in its own process, peak RSS by ``getrusage``)
the levels whose estimate is below ``--max-memory`` GB, printing wall time, DOF and peak.

    python bench/bench_solid_study.py [--max-memory 4]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

CASE = r"""
import json, resource, sys, time
import flexure
from flexure.models._stress import solid_study_levels
i = int(sys.argv[1])
d = flexure.bhushan_tomlin()
mo = solid_study_levels(d, flexure.SolidModelOptions(nonlinear=False))[i]
t0 = time.perf_counter()
a = flexure.analyze(d, mo, flexure.AnalysisOptions(drift=False, n_modes=0, n_steps=1))
wall = time.perf_counter() - t0
print(json.dumps({"dof": a.details["mesh"]["dof"], "wall": wall,
                  "peak": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
                  "vm": a.peak_von_mises}))
"""


def main() -> None:
    import flexure
    from flexure.models._resources import estimate_resources
    from flexure.models._stress import solid_study_levels

    p = argparse.ArgumentParser()
    p.add_argument("--max-memory", type=float, default=4.0, help="GB; larger levels are "
                   "only estimated")
    args = p.parse_args()
    d = flexure.bhushan_tomlin()
    levels = solid_study_levels(d, flexure.SolidModelOptions(nonlinear=False))
    print(f"{'fillet um':>9s} {'layers':>6s} {'DOF est':>9s} {'mem est GB':>10s} "
          f"{'DOF':>9s} {'wall s':>7s} {'peak GB':>7s} {'peak vM MPa':>11s}")
    for i, mo in enumerate(levels):
        est = estimate_resources(d, mo)
        assert mo.fillet_mesh_size is not None
        row = (f"{mo.fillet_mesh_size * 1e6:9.3g} {mo.layers:6d} {est.dof:9d} "
               f"{est.memory / 2**30:10.2f}")
        if est.memory / 2**30 > args.max_memory:
            print(row + "   (not run: above --max-memory)", flush=True)
            continue
        out = subprocess.run([sys.executable, "-c", CASE, str(i)], check=True,
                             capture_output=True, text=True).stdout
        r = json.loads(out.strip().splitlines()[-1])
        print(row + f" {r['dof']:9d} {r['wall']:7.1f} {r['peak'] / 2**30:7.2f} "
              f"{r['vm'] / 1e6:11.1f}", flush=True)


if __name__ == "__main__":
    main()
