"""The 3D fillet submodels on the paper's pivot: against the whole refined solid, and the study.

1. The whole pivot (one branch) with its fillets meshed at 5 um and 2 layers, linear, at
   60 deg; then the submodel study's default global solid (25 um uniform, 2 layers) and,
   at its three hottest fillets, submodels with the same 2D mesh and layers in discs of
   100 um: each peak against the whole solid's within 50 um of the disc's centre.
2. ``--study``: :func:`flexure.models._submodel_study.submodel_stress_study` at its
   defaults (levels r/4, r/8, r/16 with 2, 4, 8 layers), with its wall time per stage.

    python bench/bench_submodel.py [--study]
"""

from __future__ import annotations

import argparse
import time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", action="store_true", help="also run the default study")
    args = ap.parse_args()
    import numpy as np

    import flexure
    from flexure.models._continuum import field_source
    from flexure.models._submodel import solid_submodel
    from flexure.models._submodel_study import (
        SubmodelStudyOptions,
        hot_fillets,
        submodel_stress_study,
    )

    d = flexure.bhushan_tomlin()
    opt = flexure.AnalysisOptions(n_modes=0, drift=False, n_steps=1)
    t0 = time.perf_counter()
    full = flexure.analyze(d, flexure.SolidModelOptions(
        refine_fillets=True, fillet_mesh_size=5e-6, layers=2, nonlinear=False), opt)
    print(f"whole solid 5 um / 2 layers: peak {full.peak_von_mises / 1e6:.2f} MPa, "
          f"{full.details['mesh']['dof']} DOF, {time.perf_counter() - t0:.1f} s", flush=True)
    t1 = time.perf_counter()
    g = flexure.analyze(d, SubmodelStudyOptions().global_model(), opt)
    print(f"global solid (study default): peak {g.peak_von_mises / 1e6:.2f} MPa, "
          f"{g.details['mesh']['dof']} DOF, {time.perf_counter() - t1:.1f} s", flush=True)
    src = field_source(full)
    assert src is not None and src.von_mises is not None
    spots, _ = hot_fillets(g, 100e-6, 0.03, 3)
    for c, _ in spots:
        t2 = time.perf_counter()
        s = solid_submodel(g, centre=c, fillet_mesh_size=5e-6, layers=2, radius=100e-6)
        near = np.linalg.norm(src.result.points[:, :2] - c, axis=1) <= 50e-6
        ref = float(np.max(src.von_mises[near]))
        print(f"fillet ({c[0] * 1e6:.1f}, {c[1] * 1e6:.1f}) um: submodel "
              f"{s.peak_von_mises / 1e6:.2f} MPa ({s.dof} DOF, "
              f"{time.perf_counter() - t2:.1f} s), whole {ref / 1e6:.2f} MPa: "
              f"{s.peak_von_mises / ref - 1:+.3%}", flush=True)
    if args.study:
        t3 = time.perf_counter()

        def progress(stage: str, done: int, total: int | None) -> None:
            print(f"  [{time.perf_counter() - t3:6.1f} s] {stage} {done}/{total}", flush=True)

        est = submodel_stress_study(d, opt, progress=progress)
        for f in est.details["fillets"]:
            peaks = ", ".join(f"{lv['peak_von_mises_Pa'] / 1e6:.1f}" for lv in f["levels"])
            print(f"fillet ({f['centre_m'][0] * 1e6:.1f}, {f['centre_m'][1] * 1e6:.1f}) um: "
                  f"levels {peaks} MPa, band {f['lower_Pa'] / 1e6:.1f}-"
                  f"{f['upper_Pa'] / 1e6:.1f} MPa")
        print(f"governing {est.value / 1e6:.1f} MPa, band {est.lower / 1e6:.1f}-"
              f"{est.upper / 1e6:.1f} MPa ({est.uncertainty.note}); "
              f"{time.perf_counter() - t3:.1f} s")


if __name__ == "__main__":
    main()
