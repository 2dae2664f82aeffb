"""Compare the beam, plate and solid models of a pivot: linear k_t, peak stress, cost.

Run ``python examples/compare_models.py [preset] [--nonlinear]`` (default preset
``bhushan-tomlin``).  The plate and solid fields are written to ``compare_models_out/``
as VTU for ParaView.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import flexure
from flexure import ModelOptions, PlateModelOptions, SolidModelOptions, write_fields


def main(name: str = "bhushan-tomlin", *, nonlinear: bool = False,
         plate_mesh: float = 25e-6, solid_mesh: float = 50e-6,
         out_dir: Path | None = Path("compare_models_out")) -> dict[str, flexure.PivotAnalysis]:
    """Analyse preset ``name`` with the three models and print a table; return the results.

    Parameters
    ----------
    name : str
        Preset name (:data:`flexure.PRESETS`).
    nonlinear : bool
        Solid model geometrically nonlinear to 60 deg (minutes) instead of linear.
    plate_mesh, solid_mesh : float, m
        Mesh sizes.
    out_dir : Path or None
        Where to write the VTU fields (None: nowhere).
    """
    design = flexure.preset(name)
    opt = flexure.AnalysisOptions(n_modes=0, drift=False)
    models: dict[str, ModelOptions] = {
        "beam": flexure.BeamModelOptions(),
        "plate": PlateModelOptions(mesh_size=plate_mesh),
        "solid": SolidModelOptions(mesh_size=solid_mesh, nonlinear=nonlinear),
    }
    results: dict[str, flexure.PivotAnalysis] = {}
    print(f"{name}: {'model':6s} {'k_t [uN m/rad]':>15s} {'T(60) [uN m]':>13s} "
          f"{'peak [GPa]':>11s} {'DOF':>8s} {'time [s]':>9s}")
    for label, mo in models.items():
        t0 = time.perf_counter()
        a = flexure.analyze(design, mo, opt)
        wall = time.perf_counter() - t0
        results[label] = a
        mesh = a.details.get("mesh") or {}
        dof = mesh.get("dof", 6 * int(a.details.get("n_nodes", 0)))
        print(f"{'':{len(name) + 1}s} {label:6s} {a.stiffness_linear * 1e6:15.4f} "
              f"{a.torque_at_max * 1e6:13.4f} {a.peak_von_mises / 1e9:11.3f} {dof:8d} "
              f"{wall:9.2f}")
        if out_dir is not None and label != "beam":
            write_fields(a, out_dir / f"{name}-{label}.vtu")
    return results


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    main(args[0] if args else "bhushan-tomlin", nonlinear="--nonlinear" in sys.argv)
