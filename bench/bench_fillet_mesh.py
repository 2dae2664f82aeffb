"""Plate model of the paper's pivot: uniform meshes against meshes graded from the fillets.

Run ``python bench/bench_fillet_mesh.py``.  Prints, per mesh, the unknowns, the wall
time (mesh + assembly + solve), k_t and the peak von Mises at 60 deg.  The peak sits
at a connector fillet (r = 20 um); the graded mesh puts ``fillet_mesh_size`` there
and grows by 0.25 per unit distance to the 25 um of the beams
(:mod:`geometry._sizing`).
"""

from __future__ import annotations

import math
import time

import flexure


def main() -> None:
    """Time the plate model on uniform and graded meshes and print the peak stress."""
    design = flexure.bhushan_tomlin()
    opt = flexure.AnalysisOptions(max_rotation=math.radians(60), n_steps=4, n_modes=0,
                                  drift=False)
    cases = [
        ("uniform 25 um", flexure.PlateModelOptions(refine_fillets=False)),
        ("uniform 8 um", flexure.PlateModelOptions(mesh_size=8e-6, refine_fillets=False)),
        ("uniform 5 um", flexure.PlateModelOptions(mesh_size=5e-6, refine_fillets=False)),
        ("graded 10 um", flexure.PlateModelOptions(fillet_mesh_size=10e-6)),
        ("graded 5 um (default)", flexure.PlateModelOptions()),
        ("graded 2.5 um", flexure.PlateModelOptions(fillet_mesh_size=2.5e-6)),
    ]
    print(f"{'plate mesh':22s} {'DOF':>8s} {'wall [s]':>9s} {'k_t [uN m/rad]':>15s} "
          f"{'peak vM [MPa]':>14s}")
    for label, mo in cases:
        t0 = time.perf_counter()
        a = flexure.analyze(design, mo, opt)
        wall = time.perf_counter() - t0
        print(f"{label:22s} {a.details['mesh']['dof']:8d} {wall:9.2f} "
              f"{a.stiffness_linear * 1e6:15.4f} {a.peak_von_mises / 1e6:14.1f}")


if __name__ == "__main__":
    main()
