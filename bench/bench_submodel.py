"""The 3D fillet submodel on the paper's pivot: peak von Mises and cost per refinement.

A linear global solid (fillet elements 10 um, 2 layers) drives submodels of the disc
around its peak fillet (:func:`flexure.models._submodel.solid_submodel`) refined
in-plane and through the thickness; prints each peak, its DOF and wall time.

    python bench/bench_submodel.py
"""

from __future__ import annotations

import time


def main() -> None:
    import flexure
    from flexure.models._submodel import solid_submodel

    d = flexure.bhushan_tomlin()
    opt = flexure.AnalysisOptions(n_modes=0, drift=False, n_steps=1)
    t0 = time.perf_counter()
    g = flexure.analyze(d, flexure.SolidModelOptions(refine_fillets=True,
                                                     fillet_mesh_size=10e-6, layers=2,
                                                     nonlinear=False), opt)
    x, y = (v * 1e6 for v in g.peak_location[:2])
    print(f"global 10 um / 2 layers: peak {g.peak_von_mises / 1e6:.1f} MPa at ({x:.1f}, "
          f"{y:.1f}) um, {g.details['mesh']['dof']} DOF, {time.perf_counter() - t0:.1f} s",
          flush=True)
    for f, layers, radius in ((5e-6, 4, 100e-6), (2.5e-6, 8, 100e-6), (2.5e-6, 8, 150e-6),
                              (1.25e-6, 8, 100e-6)):
        t1 = time.perf_counter()
        s = solid_submodel(g, fillet_mesh_size=f, layers=layers, radius=radius)
        print(f"submodel {f * 1e6:g} um / {layers} layers, disc {radius * 1e6:g} um: peak "
              f"{s.peak_von_mises / 1e6:.1f} MPa, {s.dof} DOF, "
              f"{time.perf_counter() - t1:.1f} s", flush=True)


if __name__ == "__main__":
    main()
