"""Beam vs plate vs solid on the bhushan-tomlin preset: DOF, wall time, linear k_t.

Run ``python bench/bench_models.py [--nonlinear]``.  Linear analyses by default (the
solid's nonlinear 60 deg path takes minutes on 2 cores); mesh sizes are those the
tests found converged to ~0.2 % in k_t (plate 25 um, solid TetP2 50 um x 2 layers,
one of the two mirror branches solved).
"""

from __future__ import annotations

import sys
import time

import flexure
from flexure import ModelOptions, PlateModelOptions, SolidModelOptions


def main(nonlinear: bool = False) -> None:
    """Time the three models on the preset and print DOF, wall time and k_t."""
    design = flexure.bhushan_tomlin()
    opt = flexure.AnalysisOptions(n_modes=0, drift=False)
    cases: list[tuple[str, ModelOptions]] = [
        ("beam (8 el/beam)", flexure.BeamModelOptions()),
        ("plate h=25um", PlateModelOptions(mesh_size=25e-6)),
        ("plate h=12.5um", PlateModelOptions(mesh_size=12.5e-6)),
        ("solid h=50um", SolidModelOptions(mesh_size=50e-6, nonlinear=nonlinear)),
    ]
    print(f"{'model':18s} {'DOF':>8s} {'wall [s]':>9s} {'k_t [uN m/rad]':>15s} "
          f"{'T(60) [uN m]':>13s}")
    for label, mo in cases:
        t0 = time.perf_counter()
        a = flexure.analyze(design, mo, opt)
        wall = time.perf_counter() - t0
        mesh = a.details.get("mesh")
        dof = mesh["dof"] if mesh else 6 * int(a.details["n_nodes"])
        print(f"{label:18s} {dof:8d} {wall:9.2f} {a.stiffness_linear * 1e6:15.4f} "
              f"{a.torque_at_max * 1e6:13.4f}")


if __name__ == "__main__":
    main("--nonlinear" in sys.argv)
