"""Check a pivot's fillet stress in 3D before cutting it: the plate's estimate against
3D solid submodels of its hottest fillets.

Run: ``python examples/fillet_stress_3d.py [OUT_DIR] [--quick]``.  The paper's pivot with
the default submodel levels (fillet elements r/4, r/8, r/16 with 2, 4, 8 layers; minutes
and ~5 GB); ``--quick``: the bending leaf on coarse levels (seconds), to see the API.

The fast default report judges stress by the plate model's fillet study, which plate
theory does not support where the fillet radius is comparable to the sheet thickness
(20 um against 38 um on the paper's pivot).  ``fillet_model="solid"`` adds the 3D study,
which then governs every stress verdict, and states the plate's bias on this design.
"""

from __future__ import annotations

import sys

import flexure
from flexure.design._presets import bending_leaf
from flexure.models import SubmodelStudyOptions


def main(out_dir: str = "example-fillet-3d", *flags: str) -> None:
    quick = "--quick" in flags
    if quick:
        design = bending_leaf()
        study = SubmodelStudyOptions(fillet_mesh_size=10e-6, layers=2, mesh_size=50e-6)
    else:
        design, study = flexure.bhushan_tomlin(), SubmodelStudyOptions()
    report = flexure.report(design, with_resonance=not quick, fillet_model="solid",
                            submodel=study)
    st = report.stress
    assert st is not None  # the design has fillets
    print(f"governing fillet stress ({st.model}, {len(st.levels)} levels): "
          f"{st.value / 1e9:.3f} GPa, band {st.lower / 1e9:.3f}-{st.upper / 1e9:.3f} GPa")
    for fillet in st.details["fillets"]:
        x, y = (v * 1e3 for v in fillet["centre_m"])
        print(f"  fillet at ({x:.3f}, {y:.3f}) mm: band {fillet['lower_Pa'] / 1e9:.3f}-"
              f"{fillet['upper_Pa'] / 1e9:.3f} GPa")
    bias = report.plate_bias
    if bias is not None:
        print(f"plate estimate {bias['plate_value_Pa'] / 1e9:.3f} GPa: {bias['bias']:+.1%} "
              "against the 3D submodels on this design")
    m = design.material
    for name, strength in (("yield", m.design_yield_strength), ("fatigue", m.fatigue_strength)):
        if strength is not None:
            verdict = flexure.models.judge_below(st, strength)
            print(f"{name} ({strength / 1e6:.0f} MPa): {verdict}")
    files = flexure.write_report(report, out_dir, plots=not quick)
    print(f"wrote {len(files)} files to {out_dir}/")


if __name__ == "__main__":
    main(*sys.argv[1:])
