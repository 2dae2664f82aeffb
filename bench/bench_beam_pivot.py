"""Beam-network timings on the paper's pivot (issue: linear < 20 ms, 60 deg curve < 0.3 s).

Run: ``python bench/bench_beam_pivot.py``.  Prints the best of several runs
(wall clock and process CPU time) of

* building the frame model from the design,
* the linear k_t (one solve with a prescribed unit rotation),
* the nonlinear torque-angle curve to 60 deg in 12 steps,
* the full ``flexure.analyze`` (curve, stresses, tangents, drift path, modes),
* ``flexure.analyze`` with the sweep settings (no drift, no modes, 6 steps).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import flexure
from flexure import fem


def best(fn: Callable[[], object], repeat: int = 7) -> tuple[float, float]:
    walls, cpus = [], []
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
    return min(walls), min(cpus)


def main() -> None:
    design = flexure.bhushan_tomlin()
    bm = flexure.build_beam_model(design)
    m, out = bm.model, bm.output_node
    unit = bm.clamped_loads(prescribed={out: [0, 0, 0, 1.0, 0, 0]})
    stroke = bm.clamped_loads(prescribed={out: [0, 0, 0, math.radians(60), 0, 0]})
    fem.solve_frame(m, unit)  # warm the one-time pattern set-up
    cases = {
        "build frame model": lambda: flexure.build_beam_model(design),
        "linear k_t (solve)": lambda: fem.solve_frame(m, unit),
        "linear k_t (build + solve)": lambda: fem.solve_frame(
            flexure.build_beam_model(design).model, unit),
        "nonlinear 60 deg, 12 steps": lambda: fem.solve_frame_nonlinear(m, stroke, n_steps=12),
        "flexure.analyze (full)": lambda: flexure.analyze(design),
        "flexure.analyze (sweep settings)": lambda: flexure.analyze(
            design, options=flexure.AnalysisOptions(n_steps=6, n_modes=0, drift=False)),
    }
    print(f"bhushan-tomlin beam network: {m.n_nodes} nodes, {len(m.elements)} elements, "
          f"{6 * m.n_nodes} DOF (before rigid-body condensation)")
    for name, fn in cases.items():
        wall, cpu = best(fn, 3 if "analyze" in name else 7)
        print(f"  {name:34s} wall {wall * 1e3:8.2f} ms   cpu {cpu * 1e3:8.2f} ms")


if __name__ == "__main__":
    main()
