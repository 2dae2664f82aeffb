"""Buckling load factors of the paper's pivot under a 10 mN output-pad force (issue 12 item 3).

Run: ``python bench/bench_buckling.py [--linear-only]``. For an in-sheet force normal to
the axis turning with the pad (outward: the direction of the centripetal pull
m_r L thetadot^2 on the pad), the opposite in-sheet force fixed in the pivot frame, and
an out-of-sheet force, at 0 and 60 deg, prints the linear eigenvalue estimate
(``pivot_buckling(method="linear")``), the critical factor of the nonlinear path
(``method="nonlinear"``, rtol 1e-3) with the peak von Mises stress there, or the reason
there is none, and the wall-clock time of each (one run each).
"""

from __future__ import annotations

import argparse
import math
import time

import flexure
from flexure import fem
from flexure.models import pivot_buckling


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--linear-only", action="store_true")
    args = parser.parse_args()
    design = flexure.bhushan_tomlin()
    pivot_buckling(design, [0, -1e-2, 0], [0, 0, 0])  # warm imports and caches
    print("force | angle deg | linear | t s | nonlinear | t s")
    cases = (
        ([0.0, 1e-2, 0.0], "pad", "outward +y_pad (centripetal pull)"),
        ([0.0, -1e-2, 0.0], "pivot", "in-sheet -y"),
        ([0.0, 0.0, 1e-2], "pivot", "out-of-sheet +z"),
    )
    for force, frame, name in cases:
        for deg in (0.0, 60.0):
            angle = math.radians(deg)
            t0 = time.perf_counter()
            lin = pivot_buckling(design, force, [0, 0, 0], angle=angle, frame=frame, n_modes=1)
            t_lin = time.perf_counter() - t0
            if args.linear_only:
                print(f"{name} 10 mN | {deg:.0f} | {lin.load_factor:.4g} | {t_lin:.2f} | - | -")
                continue
            t0 = time.perf_counter()
            try:
                nl = pivot_buckling(
                    design, force, [0, 0, 0], angle=angle, frame=frame, method="nonlinear"
                )
                assert nl.critical_peak_von_mises is not None
                text = f"{nl.load_factor:.4g} (peak {nl.critical_peak_von_mises / 1e9:.3g} GPa)"
            except fem.ConvergenceError as exc:
                text = f"none ({exc}; stable up to {exc.last_converged:.4g})"
            t_nl = time.perf_counter() - t0
            print(
                f"{name} 10 mN | {deg:.0f} | {lin.load_factor:.4g} | {t_lin:.2f} | {text} "
                f"| {t_nl:.1f}"
            )


if __name__ == "__main__":
    main()
