"""``flexure report``: analyse a design, check it against the paper, write the report."""

from __future__ import annotations

import argparse
import dataclasses
import math

import flexure
from flexure.cli._common import (
    add_design_arguments,
    add_transmission_arguments,
    design_from_args,
    transmission_from_args,
)
from flexure.cli._progress import add_quiet_argument, progress_for

__all__ = ["ARGUMENTS"]

MODELS = ("beam", "plate", "solid")


def _report_arguments(p: argparse.ArgumentParser) -> None:
    add_design_arguments(p)
    p.add_argument("--model", choices=MODELS, default="beam",
                   help="finite-element model (default: beam network)")
    p.add_argument("--angle", default="60deg", metavar="ANGLE",
                   help="largest rotation of the output pad (default 60deg)")
    p.add_argument("--steps", type=int, default=12, help="nonlinear steps (default 12)")
    p.add_argument("--temper", metavar="TEMPER",
                   help="AISI 301 temper (annealed, 1/4-hard, 1/2-hard, 3/4-hard, full-hard)")
    p.add_argument("--elements-per-beam", type=int, default=8, metavar="N",
                   help="beam model: frame elements per beam (8)")
    p.add_argument("--mesh-size", metavar="LENGTH",
                   help="plate/solid models: element size (default: a quarter of the beam width)")
    p.add_argument("--fillet-mesh-size", metavar="LENGTH",
                   help="plate/solid models: element size at the fillets, graded to "
                        "--mesh-size (plate default: a quarter of the fillet radius; the "
                        "solid is uniform unless this is given); 'none' for a uniform mesh")
    p.add_argument("--layers", type=int, metavar="N",
                   help="solid model: element layers through the thickness, 1-16 (default 2)")
    p.add_argument("--layer-grading", type=float, metavar="RATIO",
                   help="solid model: thickest / thinnest layer, 1-100, layers thinnest at "
                        "both surfaces (where the bending stress peaks) and growing "
                        "geometrically to the mid-plane; needs --layers >= 3 (default 1: "
                        "uniform)")
    p.add_argument("--max-dof", type=int, metavar="N",
                   help="plate/solid models: refuse a mesh expected to have more unknowns "
                        "(default: refuse what would not fit in the available memory)")
    p.add_argument("--solid-nonlinear", action="store_true",
                   help="solid model: geometrically nonlinear path to the angle (slow on thin "
                        "flexures; default linear, torque and stress scaled to the angle)")
    p.add_argument("--stress-study", action="store_true",
                   help="solid model: refinement study of the peak stress (fillet elements "
                        "2f, f, f/2 with L/2, L, 2L layers around --fillet-mesh-size and "
                        "--layers) for an uncertainty band and a stress verdict; refused "
                        "before any work if a level would not fit in memory")
    add_transmission_arguments(p)
    p.add_argument("--tolerance", metavar="SPEC",
                   help="manufacturing tolerances (1 sigma) to propagate, e.g. "
                        "kerf=5um,thickness=2um,youngs_modulus=10GPa")
    p.add_argument("--fillet-model", choices=("plate", "solid"), default="plate",
                   help="model of the fillet stress the verdicts use: plate (fast estimate, "
                        "its bias against 3D not measured) or solid (also 3D submodels of "
                        "the hot fillets, refined in-plane and through the thickness on "
                        "three levels, under the pure torque and at the operating loads' "
                        "worst phase; minutes; states the plate's bias)")
    p.add_argument("--no-fillet-check", action="store_true",
                   help="beam model: skip the plate model's check of the fillet stress (~2 s)")
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="processes: with 2 or more the fillet check runs beside the "
                        "resonance and the operating loads (default: 2 if 2 cores are "
                        "free to this process, else 1)")
    p.add_argument("--no-plots", action="store_true",
                   help="write no pictures (PNG): the report's numbers and files only")
    p.add_argument("--no-operating-loads", action="store_true",
                   help="skip the pivot's check under the stroke's pad loads (axis wander, "
                        "stress, buckling factor per mounting)")
    p.add_argument("--compare", action="store_true",
                   help="also run the plate and solid models with mesh-convergence studies")
    p.add_argument("--out", default="report", metavar="DIR",
                   help="output folder (default ./report)")
    p.add_argument("--json", action="store_true", help="print the JSON report to stdout")
    add_quiet_argument(p)
    p.set_defaults(func=_report)


def _model_options(args: argparse.Namespace) -> flexure.ModelOptions:
    """The model named by --model, with its discretisation options."""
    if args.model != "solid":
        for flag, value in (("--layers", args.layers), ("--layer-grading", args.layer_grading),
                            ("--stress-study", args.stress_study or None)):
            if value is not None:
                raise flexure.DesignError(f"{flag} applies to the solid model only "
                                          f"(--model solid), not --model {args.model}")
    if args.model == "beam":
        return flexure.BeamModelOptions(elements_per_beam=args.elements_per_beam)
    size = (None if args.mesh_size is None
            else flexure.parse_quantity(args.mesh_size, "length", field="--mesh-size"))
    text = args.fillet_mesh_size
    uniform = text is not None and text.strip().lower() == "none"
    fillet = (None if text is None or uniform
              else flexure.parse_quantity(text, "length", field="--fillet-mesh-size"))
    if args.model == "plate":
        return flexure.PlateModelOptions(mesh_size=size, fillet_mesh_size=fillet,
                                         refine_fillets=not uniform, max_dof=args.max_dof)
    layers = {} if args.layers is None else {"layers": args.layers}
    grading = {} if args.layer_grading is None else {"layer_grading": args.layer_grading}
    return flexure.SolidModelOptions(mesh_size=size, nonlinear=args.solid_nonlinear,
                                     fillet_mesh_size=fillet,
                                     refine_fillets=fillet is not None, max_dof=args.max_dof,
                                     **layers, **grading)


def _parse_tolerances(spec: str) -> dict[str, float]:
    out: dict[str, float] = {}
    for item in spec.split(","):
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise flexure.DesignError(f"--tolerance: expected NAME=VALUE, got {item!r}")
        dim = "pressure" if name == "youngs_modulus" else "length"
        out[name] = flexure.parse_quantity(value, dim, field=f"--tolerance {name}")
    return out


def _with_temper(design: flexure.PivotDesign, temper: str | None) -> flexure.PivotDesign:
    if temper is None:
        return design
    if design.material.temper is None:
        raise flexure.DesignError("--temper applies to AISI 301 designs only (this design has a "
                                  f"user-defined material {design.material.name!r})")
    return dataclasses.replace(design, material=flexure.steel_301(temper))


def _jobs(jobs: int | None) -> int:
    """``--jobs``, checked; default 2 where this process may run on 2 cores, else 1."""
    if jobs is None:
        import os

        cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") \
            else (os.cpu_count() or 1)
        return 2 if cores >= 2 else 1
    if jobs < 1:
        raise flexure.DesignError(f"--jobs {jobs}: must be >= 1", field="jobs")
    return jobs


def _report(args: argparse.Namespace) -> int:
    design = _with_temper(design_from_args(args), args.temper)
    q = flexure.parse_quantity
    angle = q(args.angle, "angle", field="--angle")
    ropt = transmission_from_args(args)
    aopt = flexure.AnalysisOptions(max_rotation=angle, n_steps=args.steps,
                                   resonant_mass=ropt.resonant_mass, resonant_arm=ropt.arm)
    model = _model_options(args)
    tolerances = _parse_tolerances(args.tolerance) if args.tolerance else None
    with progress_for(args) as progress:
        rep = flexure.report(design, model, aopt, ropt, tolerances=tolerances,
                             compare=args.compare, fillet_check=not args.no_fillet_check,
                             operating_loads=not args.no_operating_loads,
                             solid_study=args.stress_study,
                             fillet_model=args.fillet_model,
                             jobs=_jobs(args.jobs), plots=not args.no_plots,
                             progress=progress)
        if progress is not None:
            progress("writing the report", 0, None)
        written = flexure.write_report(rep, args.out, plots=not args.no_plots)
    if args.json:
        from flexure.reporting import report_json

        print(report_json(rep))
        return 0
    a, r = rep.analysis, rep.resonance
    print(f"{design.kind} pivot, {a.model} model, to {math.degrees(a.max_rotation):.4g} deg")
    print(f"  k_t (linear)        {a.stiffness_linear * 1e6:.4g} uN*m/rad")
    gap = rep.plate_stiffness_gap
    if gap is not None and rep.fillet_check is not None:
        from flexure.reporting._report import STIFFNESS_MODEL_GAP

        print(f"  k_t (plate check)   {rep.fillet_check.stiffness_linear * 1e6:.4g} uN*m/rad "
              f"({gap:+.1%} from the beam network"
              + ("; its k_t, torque and stroke are off by about that much)"
                 if abs(gap) > STIFFNESS_MODEL_GAP else ")"))
    print(f"  torque at max       {a.torque_at_max * 1e6:.4g} uN*m")
    st = rep.stress
    change = rep.beam_stress_change
    disc = "" if change is None else f" +-{change:.2%} over 1/2-2x elements per beam"
    print(f"  peak von Mises      {a.peak_von_mises / 1e9:.4g} GPa ({a.model} model{disc}"
          + (", cannot see the fillets)" if a.model == "beam" and st else
             ", one mesh)" if st is None else ", this mesh: one level of the study)"))
    if st is not None:
        from flexure.models._stress import judge_below, safety_factor

        words = {"below": "OK", "above": "NOT OK", "cannot tell": "cannot tell"}
        case = (f", solved under the {st.load_case} at the worst phase"
                if st.load_solved else
                f", x {st.load_scale:.4g} (upper x {st.upper_load_scale:.4g}) under "
                f"the {st.load_case}" if st.load_case else
                ", pure torque; operating loads not checked" if rep.transmission is None
                else ", pure torque")
        print(f"  governing stress    {st.value / 1e9:.4g} +- "
              f"{st.plus_minus / 1e9:.2g} GPa ({st.model} study, "
              f"{len(st.levels)} levels{case}, band {st.lower / 1e9:.3g}-"
              f"{st.upper / 1e9:.3g})")
        for name, strength in (("yield", design.material.design_yield_strength),
                               ("fatigue", design.material.fatigue_strength)):
            sfs = safety_factor(st, strength)
            print(f"  {name + ' safety':20s}"
                  + ("unknown" if sfs is None else
                     f"{sfs[0]:.3g} (up to {sfs[1]:.3g}): "
                     f"{words[judge_below(st, strength or 0.0)]}"
                     + (" (plate estimate)" if st.model == "plate" else "")))
        bias = rep.plate_bias
        if bias is not None:
            print(f"  plate estimate      {bias['plate_value_Pa'] / 1e9:.4g} GPa: "
                  f"{bias['bias']:+.1%} against the 3D submodels")
    else:
        sf = a.yield_safety_factor, a.fatigue_safety_factor
        print("  safety (yield, fatigue)  "
              + ", ".join("unknown" if v is None else f"{v:.3g}" for v in sf)
              + " (one mesh: no uncertainty band, no verdict)")
    if design.fillet_radius == 0:
        print("  not verified: sharp corners (fillet_radius = 0), the peak stress is "
              "mesh-dependent")
    if a.axis_drift is not None:
        print(f"  axis drift          {a.axis_drift * 1e6:.4g} um")
    for name, reason in a.not_computed.items():
        print(f"  {name.replace('_', ' ')} not computed: {reason}")
    if r is not None:
        print(f"  stroke              +-{math.degrees(r.stroke_amplitude):.4g} deg at "
              f"{r.frequency:.4g} Hz (steady state, m_r = {r.resonant_mass * 1e6:.4g} mg)")
    if rep.transmission is not None:
        fillet = {e.load["mounting"]: e for e in rep.operating_stresses}
        for m in rep.transmission.mountings:
            b = m.buckling_load_factor
            e = fillet.get(m.mounting)
            dc = m.stress_change_text()
            stress = (f"peak {m.response.peak_stress / 1e9:.3g} GPa (beam centre lines"
                      + (", discretisation not computed" if dc == "not computed" else
                         f", {dc} with {m.refined_elements_per_beam} elements per beam"
                         if dc else "") + ")"
                      if e is None else
                      f"fillet stress {e.value / 1e9:.3g} GPa (band {e.lower / 1e9:.3g}-"
                      f"{e.upper / 1e9:.3g}; "
                      + ("3D submodels at the worst phase)" if e.load_solved else
                         f"the study x {e.load_scale:.4g}, upper x "
                         f"{e.upper_load_scale:.4g})"))
            print(f"  {m.mounting + ':':20s}axis wander {m.response.peak_wander * 1e6:.3g} um, "
                  f"{stress}, buckling factor " + ("none found" if b is None else f"{b:.3g}"))
        print(f"  {rep.transmission.recommendation()}")
    for c in rep.comparisons:
        print(f"  paper: {c['claim']:24s} {c['verdict']}")
    if rep.models is not None:
        for row in rep.models.rows(a):
            k = row["stiffness_linear_Nm_per_rad"] * 1e6
            conv, u = row.get("stress_converged_Pa"), row.get("stress_uncertainty_Pa")
            print(f"  {row['model']:6s} k_t {k:8.4g} uN*m/rad   "
                  f"peak {row['peak_von_mises_Pa'] / 1e9:.3g} GPa "
                  + ("(beam centre lines: no fillets)" if conv is None else
                     f"(finest mesh; converged {conv / 1e9:.3g} +- "
                     + ("n/a" if u is None else f"{u / 1e9:.2g}") + " GPa)"))
    t = rep.tolerance
    if t is not None:
        print(f"  tolerances: k_t +-{t.stiffness_std / t.stiffness:.1%}, frequency "
              f"+-{t.frequency_std:.3g} Hz, stroke 5-95 % "
              f"{math.degrees(t.amplitude_p05):.3g}-{math.degrees(t.amplitude_p95):.3g} deg "
              "at the nominal drive")
    fields = ", fields.vtu (m, Pa)" if any(p.name == "fields.vtu" for p in written) else ""
    pictures = "" if args.no_plots else "pictures, "
    print(f"wrote {len(written)} files to {args.out}/ (report.md, report.json, {pictures}DXF, "
          f"SVG{fields})")
    return 0


#: Sub-command -> the function adding its options and handler to its parser (see cli._app).
ARGUMENTS = {"report": _report_arguments}
