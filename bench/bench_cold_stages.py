"""The cold costs of a default ``flexure report`` that ``bench_report.py`` hides (issue 13).

Run: ``python bench/bench_cold_stages.py [--repeat 3]``.

``bench_report.py`` times each stage best of N in one process, so the stages after the
first find the outline, the unit registry and the estimates cached.  Here each figure is
one fresh interpreter (best of ``--repeat`` interpreters), timing in order what the CLI
does first in it:

* the CLI's five default quantities (``--angle 60deg``, ``--mass 2mg``, ...) parsed;
* the paper's pivot's outline (fillet closing, feature checks; once per process);
* the three plate levels of the fillet check (r/2, r/4, r/8): the resource check before
  each mesh, and the mesh itself (``prepare_mesh``, which includes the check).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

_CHILD = r"""
import json, time
t0 = time.perf_counter()
import flexure
from flexure import parse_quantity
for text, dim in (("60deg", "angle"), ("0.8mm", "length"), ("2mg", "mass"),
                  ("2.5mm", "length"), ("4.4mm", "length")):
    parse_quantity(text, dim)
rows = {"default quantities (import flexure + 5 parses)": time.perf_counter() - t0}
import sys
rows["pint imported"] = float("pint" in sys.modules)
from dataclasses import replace
from flexure.design._summary import outline
from flexure.io._export import default_fillet_mesh_size
from flexure.models._continuum import prepare_mesh
from flexure.models._resources import check_model_resources
design = flexure.bhushan_tomlin()
import flexure.models._continuum  # the mesh modules' imports, not timed below
t0 = time.perf_counter()
outline(design)
rows["outline (built once per process)"] = time.perf_counter() - t0
f = default_fillet_mesh_size(design, None)
base = flexure.PlateModelOptions()
for name, h in (("r/2", 2 * f), ("r/4", f), ("r/8", f / 2)):
    opts = replace(base, fillet_mesh_size=h)
    t0 = time.perf_counter()
    check_model_resources(design, opts)
    t1 = time.perf_counter()
    prepare_mesh(design, fillet_mesh_size=h, resources=opts)
    t2 = time.perf_counter()
    rows[f"plate {name}: resource check"] = t1 - t0
    rows[f"plate {name}: mesh (prepare_mesh)"] = t2 - t1
print(json.dumps(rows))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    best: dict[str, float] = {}
    for _ in range(args.repeat):
        done = subprocess.run([sys.executable, "-c", _CHILD], check=True,
                              capture_output=True, text=True)
        for name, t in json.loads(done.stdout).items():
            best[name] = min(best.get(name, float("inf")), t)
    print(f"load average {os.getloadavg()[0]:.2f}")
    for name, t in best.items():
        print(f"{name:50s} {'yes' if t else 'no':>7s}" if name == "pint imported"
              else f"{name:50s} {t:7.2f} s")


if __name__ == "__main__":
    main()
