"""Is the fillets' stress concentration the same under the operating loads as under the
pure torque?  (the assumption of ``flexure.studies._operating_stress``, issue 11)

The report scales the pure-torque fillet study by the beam network's peak under the
operating loads over its peak under the pure torque, which holds if the stress
concentration K = (fillet-resolved peak) / (beam-network peak) is the same under both.
This measures K under both load cases with the same kinematic input to both models:

* the recommended mounting's worst phase of the paper's pivot under its operating loads
  (``transmission_check``): the pad's rotation theta about the axis, its extra rotation
  phi and the displacement d of its reference point;
* each model linear, the output pad moved rigidly: pure torque (theta e_x) and the
  operating case (d, theta e_x + phi), all six pad motions prescribed in both;
* the beam network of the check (4 elements per beam) and the linear 3D solid (TetP2,
  whole pivot: the operating loads break the branches' symmetry) at fillet element sizes
  and layers given on the command line.

Prints K for both cases and their ratio (1: the assumption holds exactly), and the
concentration of the pad loads' share (operating less pure torque, in each model) over
the pure torque's: what ``PAD_LOAD_CONCENTRATION`` bounds.

    python bench/bench_operating_scf.py --fillet 10e-6 --layers 2
    python bench/bench_operating_scf.py --design synth/pivot.toml --angle 40 --z-max 0.55e-3
    python bench/bench_operating_scf.py --submodel [--design ...]

With ``--design`` (a design file) and ``--angle``/``--z-max``, another design in its own
transmission; its phase is that of the larger of the quasi-static and reduced-dynamics
load histories, the one the report's operating stress takes.
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

import numpy as np

import flexure
from flexure import fem
from flexure.dynamics._resonance import ResonanceOptions, resonance
from flexure.models._beam_model import build_beam_model
from flexure.models._continuum import fem_material, free_cell_average, prepare_mesh
from flexure.models._solid import _tet_volumes, build_solid
from flexure.studies._operating_stress import _check_in_operation
from flexure.studies._transmission import CHECK_MODEL, transmission_check


def solid_peak(result: fem.SolidResult, tags: np.ndarray) -> float:
    cells = np.asarray(result.cells)
    fix = free_cell_average(cells, _tet_volumes(result.points, cells), tags != 0,
                            len(result.points))
    return float(np.max(result.von_mises * fix))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--fillet", type=float, nargs="+", default=[10e-6],
                    help="fillet element sizes, m")
    ap.add_argument("--layers", type=int, nargs="+", default=[2])
    ap.add_argument("--design", help="design file (TOML); default the paper's pivot")
    ap.add_argument("--angle", type=float, default=60.0, help="design angle, deg")
    ap.add_argument("--z-max", type=float, default=None, help="actuator amplitude, m")
    ap.add_argument("--submodel", action="store_true",
                    help="the report's 3D submodel study under both motions (one branch "
                         "where the motion is its own mirror image) instead of the whole "
                         "solid at --fillet / --layers")
    args = ap.parse_args()

    design = flexure.load_design(args.design) if args.design else flexure.bhushan_tomlin()
    t0 = time.perf_counter()
    ro = ResonanceOptions()
    if args.z_max is not None:
        ro = replace(ro, z_max=args.z_max)
    if args.design is None and args.angle == 60.0 and args.z_max is None:
        # The paper's pivot as first measured: the quasi-static history.
        a = flexure.analyze(design, flexure.BeamModelOptions(),
                            flexure.AnalysisOptions(drift=False, n_modes=0))
        res = resonance(a, replace(ro, target_amplitude=None))
        check = transmission_check(design, res.solution, dynamics=False)
    else:
        check, _ = _check_in_operation(design, math.radians(args.angle), ro, dynamics=True)
    m = check.recommended
    r = m.response
    if m.dynamic_response is not None and m.dynamic_response.peak_stress > r.peak_stress:
        r = m.dynamic_response
        print("the reduced dynamics' history governs")
    i = r.worst_phase
    theta, d, phi = float(r.angle[i]), r.pad_displacement[i], r.pad_rotation[i]
    print(f"worst phase of {m.mounting}: theta = {math.degrees(theta):.4g} deg, "
          f"d = {np.round(d * 1e6, 3)} um, phi = {np.round(np.degrees(phi), 4)} deg, "
          f"nonlinear beam peak {r.peak_stress / 1e6:.4g} MPa "
          f"({time.perf_counter() - t0:.1f} s)")

    bm = build_beam_model(design, CHECK_MODEL)
    out = bm.output_node
    centre = bm.model.nodes[out]
    omega_op = np.array([theta, 0.0, 0.0]) + phi
    cases = {"pure torque": (np.zeros(3), np.array([theta, 0.0, 0.0])),
             "operating": (d, omega_op)}
    beam = {}
    for name, (dd, om) in cases.items():
        loads = bm.clamped_loads(prescribed={out: np.concatenate([dd, om])})
        sol = fem.solve_frame(bm.model, loads)
        beam[name] = float(fem.frame_stresses(bm.model, sol, 2).peak_value)
    print(f"beam network (linear, {CHECK_MODEL.elements_per_beam} el/beam): "
          + ", ".join(f"{k} {v / 1e6:.4g} MPa" for k, v in beam.items())
          + f"; operating / pure {beam['operating'] / beam['pure torque']:.4f}")

    if args.submodel:
        from flexure.models._submodel import PadMotion
        from flexure.models._submodel_study import submodel_motion_study

        studies = {}
        for name, (dd, om) in cases.items():
            t1 = time.perf_counter()
            studies[name] = est = submodel_motion_study(design, PadMotion(dd, om, centre))
            g = est.details["global_solid"]
            print(f"submodel study, {name}: global {g['dof']} DOF ({g['symmetry_copies']} "
                  f"copies), levels " + ", ".join(
                      f"{lv.mesh_size * 1e6:.3g} um / {lv.layers} layers "
                      f"{lv.peak_von_mises / 1e6:.4g} MPa" for lv in est.levels)
                  + f"; band {est.lower / 1e6:.4g}-{est.upper / 1e6:.4g} MPa "
                  f"({time.perf_counter() - t1:.0f} s)")
        pure_s, op_s = studies["pure torque"], studies["operating"]
        for k, (a_lv, b_lv) in enumerate(zip(pure_s.levels, op_s.levels, strict=True)):
            k_pure = a_lv.peak_von_mises / beam["pure torque"]
            k_op = b_lv.peak_von_mises / beam["operating"]
            k_pad = ((b_lv.peak_von_mises - a_lv.peak_von_mises)
                     / (beam["operating"] - beam["pure torque"]))
            print(f"level {k}: K pure {k_pure:.4f}, K operating {k_op:.4f}, ratio "
                  f"{k_op / k_pure:.4f}; pad loads' share {k_pad / k_pure:.4f} x the "
                  "pure torque's")
        beam_ratio = beam["operating"] / beam["pure torque"]
        print(f"extrapolated: K operating / K pure {op_s.value / pure_s.value / beam_ratio:.4f}"
              f"; upper ends {op_s.upper / pure_s.upper / beam_ratio:.4f}")
        return

    for f in args.fillet:
        for layers in args.layers:
            t1 = time.perf_counter()
            pm = prepare_mesh(design, symmetry=False, fillet_mesh_size=f)
            model_r, tet = build_solid(design, pm, layers, theta)
            tags = np.asarray(tet.cell_tags)
            pure = fem.solve_solid(model_r)
            nodes = model_r.driven_nodes
            x = model_r.points[nodes]
            solid = {"pure torque": solid_peak(pure, tags)}
            for name in ("pure torque", "operating"):
                dd, om = cases[name]
                values = dd + np.cross(om, x - centre)
                model_p = fem.SolidModel(
                    (tet.points, tet.tets), fem_material(design), cell_tags=tet.cell_tags,
                    clamped_regions=pm.clamped_tags, prescribed=(nodes, values))
                key = name if name == "operating" else "pure torque (prescribed)"
                solid[key] = solid_peak(fem.solve_solid(model_p), tags)
            k_pure = solid["pure torque"] / beam["pure torque"]
            k_op = solid["operating"] / beam["operating"]
            # The pad loads' share: the operating case less the pure torque, each model.
            k_pad = ((solid["operating"] - solid["pure torque"])
                     / (beam["operating"] - beam["pure torque"]))
            print(f"solid, fillet {f * 1e6:.3g} um, {layers} layers, {pure.ndof} DOF "
                  f"({time.perf_counter() - t1:.0f} s): "
                  + ", ".join(f"{k} {v / 1e6:.4g} MPa" for k, v in solid.items())
                  + f"; K pure {k_pure:.4f}, K operating {k_op:.4f}, "
                  f"ratio {k_op / k_pure:.4f}; pad loads' share: K {k_pad:.4f}, "
                  f"{k_pad / k_pure:.4f} x the pure torque's")


if __name__ == "__main__":
    main()
