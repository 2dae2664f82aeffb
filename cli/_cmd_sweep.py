"""``flexure sweep`` and ``flexure synthesize``.

``flexure sweep DESIGN|--preset NAME --vary beam_length=0.6mm:1.4mm:9 --vary n_beams=4,8,12``
analyses every point (a grid, or ``--sample random|lhs --samples N`` with
``--vary beam_length=0.6mm:1.4mm`` ranges), prints a table and with
``--out DIR`` writes ``sweep.csv``, ``sweep.json`` and ``sweep.png``.
``--cache DIR`` keeps one file per finished point so that an interrupted
sweep resumes; ``--scheduler tcp://host:8786`` runs it on a Dask cluster.

``flexure synthesize --stiffness 20uN*m/rad [--max-stress 0.8GPa | --safety 1.5]``
searches the design families for the target and prints the ranked
candidates; with ``--out DIR`` it writes the best one's ``pivot.dxf``, its
design file ``pivot.toml`` and ``synthesis.json``.

Exit status: 0 success; 2 bad input (unknown field, bad unit, every sweep
point invalid); 1 failure (no sweep point converged, no design meets the
synthesis targets in the search model or in the verification).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import shlex
import sys
from pathlib import Path
from typing import Any

import numpy as np

import flexure
from flexure import (
    DEFAULT_FAMILIES,
    FAMILIES,
    SAMPLES,
    SWEEP_OPTIONS,
    CalibrationOptions,
    DesignError,
    SweepResult,
    SynthesisResult,
    atomic_write_text,
    field_kinds,
    parse_quantity,
    sweep,
    synthesize,
)
from flexure.cli._common import (
    TRANSMISSION_DEFAULTS,
    add_design_arguments,
    add_transmission_arguments,
    design_from_args,
    dump_json,
    transmission_from_args,
)
from flexure.cli._progress import add_quiet_argument, progress_for
from flexure.studies.sweeps import MAX_POINTS

__all__ = ["ARGUMENTS", "parse_vary"]


def _sweep_arguments(p: argparse.ArgumentParser) -> None:
    add_design_arguments(p)
    p.add_argument("--vary", action="append", default=[], metavar="FIELD=VALUES",
                   help="field to vary: a:b:n (n values from a to b, units allowed), a comma "
                        "list (4,8,12 or 0.8mm,1mm), or a:b (a range, for random / lhs); "
                        "repeatable")
    p.add_argument("--sample", default="grid", choices=SAMPLES,
                   help="grid (default), random or lhs (Latin hypercube)")
    p.add_argument("--samples", type=int, metavar="N", help="points for random / lhs")
    p.add_argument("--seed", type=int, default=0, help="seed for random / lhs (0)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes (1)")
    p.add_argument("--out", metavar="DIR", help="write sweep.csv, sweep.json, sweep.png")
    p.add_argument("--cache", metavar="DIR", help="point cache: resume an interrupted sweep")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="Dask scheduler address (tcp://host:8786) to run the points on")
    p.add_argument("--json", action="store_true", help="print the result as JSON (SI units)")
    p.add_argument("--angle", default="60deg", help="stroke angle analysed (60deg)")
    p.add_argument("--steps", type=int, default=SWEEP_OPTIONS.n_steps,
                   help=f"rotation steps to the angle ({SWEEP_OPTIONS.n_steps})")
    p.add_argument("--temper", help="AISI 301 temper of the base design (e.g. full-hard)")
    p.add_argument("--drift", action="store_true", help="also the pure-torque axis drift")
    p.add_argument("--modes", type=int, default=0, metavar="N", help="natural frequencies (0)")
    p.add_argument("--resonance", action="store_true",
                   help="also the steady-state stroke (paper eq. 1-2, paper set-up)")
    p.add_argument("--target-amplitude", metavar="ANGLE",
                   help="with --resonance: also the resonant mass for this amplitude")
    p.add_argument("--fillet-stress", action="store_true",
                   help="also the plate fillet study's peak stress at the fillets per "
                        "point, with its band (three levels, ~3-6 s a point; the beam "
                        "network's stress cannot see them)")
    p.add_argument("--geometry", default="outline", choices=("outline", "layout"),
                   help="mass and footprint from the exact outline (default) or the layout")
    add_quiet_argument(p)
    p.set_defaults(func=_sweep)


def _synthesize_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--stiffness", required=True,
                   help="target k_t, e.g. '20uN*m/rad' (quoted: shells expand *)")
    p.add_argument("--angle", default="60deg", help="stroke angle for the stress limit (60deg)")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--max-stress", help="peak von Mises limit, e.g. 0.8GPa")
    group.add_argument("--safety", type=float, help="safety factor on the temper's strength")
    p.add_argument("--strength", default="fatigue", choices=("fatigue", "yield"),
                   help="strength for --safety (fatigue; yield where unknown)")
    p.add_argument("--measure", default="secant", choices=("secant", "linear"),
                   help="k_t to match: secant T(angle)/angle (default) or small-angle")
    p.add_argument("--thickness", default="38um", help="sheet thickness (38um)")
    p.add_argument("--footprint", metavar="W,H", help="largest outline, e.g. 6mm,2mm")
    p.add_argument("--temper", default="full-hard", help="AISI 301 temper (full-hard)")
    p.add_argument("--families", default=",".join(DEFAULT_FAMILIES),
                   help=f"families to search ({', '.join(FAMILIES)})")
    p.add_argument("--max-beams", type=int, default=16, help="largest n_beams tried (16)")
    p.add_argument("--branches", default="2", help="n_branches tried, e.g. 1,2 (2)")
    p.add_argument("--n-best", type=int, default=5, help="candidates reported (5)")
    p.add_argument("--candidates", type=int, metavar="N",
                   help="integer combinations searched with FE (default max(n_best + 3, 6))")
    p.add_argument("--tolerance", type=float, default=0.01,
                   help="relative stiffness tolerance (0.01)")
    p.add_argument("--verify", default="auto", choices=("auto", "beam", "none"),
                   help="auto: calibrate the best combinations to the plate model, "
                        "verify with it and run the report's checks (only these accept a "
                        "design); beam: verify with the fine beam model; none (beam, none: "
                        "the search's best is written, marked not verified)")
    p.add_argument("--max-drift", default="50um",
                   help="largest axis drift along the stroke accepted (50um)")
    p.add_argument("--template", metavar="DESIGN",
                   help="design file whose other fields (gap, pads, holes, fillet, "
                        "material) the search keeps, for the families of its type")
    p.add_argument("--fillets", metavar="R,R,...",
                   help="fillet radii to try in the plate calibration, e.g. 20um,35um")
    p.add_argument("--fillet-model", choices=("plate", "solid"), default="plate",
                   help="fillet stress the acceptance judges by: plate (fast estimate) or "
                        "solid (also the 3D submodel study of the hot fillets under the "
                        "pure torque and at the operating loads' worst phase, as "
                        "`report --fillet-model solid`; minutes per candidate)")
    add_transmission_arguments(p)
    p.add_argument("--calibrate", type=int, default=2, metavar="N",
                   help="combinations calibrated to the plate model (2)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes (1)")
    p.add_argument("--out", metavar="DIR", help="write pivot.dxf, pivot.toml, synthesis.json")
    p.add_argument("--json", action="store_true", help="print the result as JSON (SI units)")
    add_quiet_argument(p)
    p.set_defaults(func=_synthesize)


# -- sweep ---------------------------------------------------------------------------------
def _value(name: str, kind: str, text: str) -> Any:
    text = text.strip()
    if kind == "length":
        return parse_quantity(text, "length", field=f"--vary {name}")
    if kind == "integer":
        try:
            value = float(text)
        except ValueError:
            raise DesignError(f"--vary {name}: {text!r} is not an integer", field=name) from None
        if not value.is_integer():
            raise DesignError(f"--vary {name}: {text!r} is not an integer", field=name)
        return int(value)
    return text


def parse_vary(spec: str, kinds: dict[str, str], sample: str) -> tuple[str, list[Any]]:
    """Parse one ``--vary FIELD=VALUES`` into (field, values or (low, high)).

    Raises
    ------
    DesignError
        Malformed spec, unknown field (listing the allowed ones), bad units.
    """
    name, sep, rest = spec.partition("=")
    name = name.strip()
    if not sep or not name or not rest.strip():
        raise DesignError(f"--vary {spec!r}: expected FIELD=VALUES, e.g. beam_length=0.6mm:"
                          "1.4mm:9 or n_beams=4,8,12", field="vary")
    if name not in kinds:
        raise DesignError(f"--vary: unknown field {name!r} (allowed: {', '.join(kinds)})",
                          field=name)
    kind = kinds[name]
    if ":" in rest:
        if kind == "choice":
            raise DesignError(f"--vary {name}: a choice field takes a comma list", field=name)
        parts = rest.split(":")
        if len(parts) == 2:
            if sample == "grid":
                raise DesignError(f"--vary {name}={rest}: a grid needs a:b:n (n values)",
                                  field=name)
            return name, [_value(name, kind, parts[0]), _value(name, kind, parts[1])]
        if len(parts) != 3:
            raise DesignError(f"--vary {name}={rest}: expected a:b:n or a:b", field=name)
        if sample != "grid":
            raise DesignError(f"--vary {name}={rest}: {sample} sampling takes a range a:b",
                              field=name)
        lo, hi = (float(_value(name, kind, v)) for v in parts[:2])
        try:
            n = int(parts[2])
        except ValueError:
            raise DesignError(f"--vary {name}={rest}: n = {parts[2]!r} is not an integer",
                              field=name) from None
        if not 1 <= n <= MAX_POINTS:
            raise DesignError(f"--vary {name}={rest}: n must be in [1, {MAX_POINTS:.0e}]",
                              field=name)
        values = np.linspace(lo, hi, n)
        if kind == "integer":
            if not np.allclose(values, np.round(values)):
                raise DesignError(f"--vary {name}={rest}: the values are not integers",
                                  field=name)
            return name, [round(float(v)) for v in values]
        return name, [float(v) for v in values]
    return name, [_value(name, kind, v) for v in rest.split(",") if v.strip()]


def _sweep(args: argparse.Namespace) -> int:
    design = design_from_args(args)
    if args.temper:
        design = dataclasses.replace(design, material=flexure.steel_301(args.temper))
    kinds = field_kinds(design)
    if not args.vary:
        raise DesignError("give at least one --vary FIELD=VALUES "
                          f"(fields: {', '.join(kinds)})", field="vary")
    variations: dict[str, list[Any]] = {}
    for spec in args.vary:
        name, values = parse_vary(spec, kinds, args.sample)
        if name in variations:
            raise DesignError(f"--vary {name} given twice", field=name)
        variations[name] = values
    options = dataclasses.replace(
        SWEEP_OPTIONS, max_rotation=parse_quantity(args.angle, "angle", field="--angle"),
        n_steps=args.steps, drift=args.drift, n_modes=args.modes)
    res_opts = None
    if args.resonance:
        target = (None if args.target_amplitude is None else
                  parse_quantity(args.target_amplitude, "angle", field="--target-amplitude"))
        res_opts = flexure.ResonanceOptions(target_amplitude=target)
    elif args.target_amplitude is not None:
        raise DesignError("--target-amplitude needs --resonance", field="target_amplitude")
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)

    with progress_for(args) as progress:
        result = sweep(design, variations, sample=args.sample, n_samples=args.samples,
                       seed=args.seed, options=options, resonance=res_opts,
                       geometry=args.geometry, fillet_stress=args.fillet_stress,
                       jobs=args.jobs, cache_dir=args.cache,
                       progress=progress, scheduler=args.scheduler)
    if args.out:
        out = Path(args.out)
        written = [result.to_csv(out / "sweep.csv"), result.to_json(out / "sweep.json")]
        if result.ok_rows:
            written.append(result.plot(out / "sweep.png"))
    if args.json:
        print(dump_json(result.to_dict()))
    else:
        _print_sweep(result)
        if args.out:
            for path in written:
                print(f"wrote {path}")
    if result.ok_rows:
        return 0
    statuses = {r.status for r in result.rows}
    first = result.rows[0].error
    print(f"flexure: error: no point of the sweep could be analysed (first: {first})",
          file=sys.stderr)
    return 1 if "not_converged" in statuses else 2


def _cell(value: Any, kind: str) -> str:
    if kind == "length":
        return f"{value * 1e3:.4g}"
    return str(value)


def _num(value: float | None, scale: float, fmt: str) -> str:
    return "-" if value is None or not math.isfinite(value) else format(value * scale, fmt)


def _print_sweep(result: SweepResult) -> None:
    names = list(result.variations)
    heads = [f"{n} (mm)" if result.kinds[n] == "length" else n for n in names]
    fillets = result.settings.fillet_stress
    cols = ["k_t uNm/rad", "k_sec uNm/rad", "sigma beam MPa", "SF fat beam",
            *(["sigma fillet MPa", "SF fat fillet"] if fillets else []), "mass mg",
            "footprint mm"]
    res = result.settings.resonance is not None
    if res:
        cols += ["stroke deg", "freq Hz"]
    print("  ".join(["  #", *(f"{h:>12s}" for h in heads), *(f"{c:>13s}" for c in cols),
                     "status"]))
    for r in result.rows:
        cells = [f"{r.index:3d}", *(f"{_cell(r.values[n], result.kinds[n]):>12s}"
                                    for n in names)]
        fp = ("-" if r.footprint_width is None or r.footprint_height is None else
              f"{r.footprint_width * 1e3:.3g}x{r.footprint_height * 1e3:.3g}")
        vals = [_num(r.stiffness_linear, 1e6, ".4g"), _num(r.stiffness_secant, 1e6, ".4g"),
                _num(r.peak_von_mises, 1e-6, ".4g"), _num(r.fatigue_safety_factor, 1, ".3g"),
                *([_num(r.fillet_peak_von_mises, 1e-6, ".4g"),
                   _num(r.fillet_fatigue_safety_factor, 1, ".3g")] if fillets else []),
                _num(r.mass, 1e6, ".4g"), fp]
        if res:
            vals += [_num(r.stroke_amplitude, 180 / math.pi, ".4g"),
                     _num(r.stroke_frequency, 1, ".4g")]
        status = r.status if r.ok else f"{r.status}: {r.error}"
        print("  ".join([*cells, *(f"{v:>13s}" for v in vals), status]))
    print(f"{len(result.rows)} points, {len(result.ok_rows)} analysed, "
          f"{result.n_cached} from the cache")


# -- synthesize ----------------------------------------------------------------------------
def _synthesize(args: argparse.Namespace) -> int:
    k = parse_quantity(args.stiffness, "rotational_stiffness", field="--stiffness")
    angle = parse_quantity(args.angle, "angle", field="--angle")
    max_stress = (None if args.max_stress is None else
                  parse_quantity(args.max_stress, "pressure", field="--max-stress"))
    thickness = parse_quantity(args.thickness, "length", field="--thickness")
    footprint = None
    if args.footprint:
        parts = args.footprint.split(",")
        if len(parts) != 2:
            raise DesignError(f"--footprint {args.footprint!r}: expected WIDTH,HEIGHT, e.g. "
                              "6mm,2mm", field="footprint")
        footprint = (parse_quantity(parts[0], "length", field="--footprint width"),
                     parse_quantity(parts[1], "length", field="--footprint height"))
    try:
        branches = tuple(int(b) for b in args.branches.split(","))
    except ValueError:
        raise DesignError(f"--branches {args.branches!r}: expected integers, e.g. 1,2",
                          field="branches") from None
    families = tuple(f.strip() for f in args.families.split(",") if f.strip())
    templates = None
    if args.template:
        base = flexure.load_design(args.template)
        kind = "serpentine" if isinstance(base, flexure.SerpentinePivot) else "leaf"
        templates = {name: base for name, fam in FAMILIES.items() if fam.kind == kind}
    fillets = None
    if args.fillets:
        fillets = tuple(parse_quantity(r, "length", field="--fillets")
                        for r in args.fillets.split(",") if r.strip())
    if args.calibrate < 0:
        raise DesignError(f"--calibrate {args.calibrate}: must be >= 0", field="calibrate")
    max_drift = parse_quantity(args.max_drift, "length", field="--max-drift")
    transmission = transmission_from_args(args)
    with progress_for(args) as progress:
        result = synthesize(k, angle=angle, max_stress=max_stress, safety=args.safety,
                            strength=args.strength, stiffness=args.measure,
                            thickness=thickness, temper=args.temper, footprint=footprint,
                            families=families, max_beams=args.max_beams, branches=branches,
                            n_best=args.n_best, n_candidates=args.candidates,
                            tolerance=args.tolerance, verify=args.verify, jobs=args.jobs,
                            templates=templates, fillet_radii=fillets,
                            calibration=CalibrationOptions(combinations=args.calibrate),
                            max_drift=max_drift, fillet_model=args.fillet_model,
                            transmission=transmission, progress=progress)
    written: list[Path] = []
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
    unchecked = not result.accepted and args.verify != "auto" and bool(result.feasible)
    if args.out and (result.accepted or unchecked):
        out = Path(args.out)
        chosen = result.best if result.accepted else result.best_feasible
        written = result.export(out, formats=["dxf"], candidate=chosen)
        written.append(flexure.save_design(chosen.design, out / "pivot.toml"))
    if args.out:
        written.append(atomic_write_text(Path(args.out) / "synthesis.json",
                                         dump_json(result.as_dict())))
    if args.json:
        print(dump_json(result.as_dict()))
    else:
        _print_synthesis(result, args.n_best)
        for path in written:
            print(f"wrote {path}")
    if result.accepted and args.out and not args.json:
        for line in _report_commands(args):
            print(line)
    if unchecked:
        if not args.json:
            print(f"not verified (--verify {args.verify}): the search's best design, not "
                  "checked against its fillet stress band and drift; run flexure report "
                  "on it before cutting")
        return 0
    if not result.accepted:
        try:
            result.best  # noqa: B018 - raises with the explanation
        except DesignError as exc:
            print(f"flexure: error: {exc}", file=sys.stderr)
        return 1
    return 0


def _report_commands(args: argparse.Namespace) -> list[str]:
    """What synthesize prints after an accepted design: the ``flexure report`` command
    that judges it as the acceptance did, and, if the acceptance judged the fillets with
    the plate (a fast estimate whose bias against a model valid at the fillet is not
    measured), the same with ``--fillet-model solid``."""
    command = " ".join(["flexure report", shlex.quote(str(Path(args.out) / "pivot.toml")),
                        *_report_flags(args)])
    lines = [f"the report's own check: {command}"]
    if args.fillet_model != "solid":
        lines.append(f"its 3D check of the fillets (minutes): {command} --fillet-model solid")
    return lines


def _report_flags(args: argparse.Namespace) -> list[str]:
    """The ``flexure report`` options that judge a synthesised design as the acceptance
    did: the angle, the transmission options given and the fillet model."""
    flags = ["--angle", shlex.quote(args.angle)]
    if args.fillet_model != "plate":
        flags += ["--fillet-model", shlex.quote(args.fillet_model)]
    for option in ("mass", "arm", "z_max", "wing_arm", "drive_frequency"):
        value = getattr(args, option)
        if value is not None and value != TRANSMISSION_DEFAULTS.get(option):
            flags += [f"--{option.replace('_', '-')}", shlex.quote(str(value))]
    return flags


def _print_synthesis(result: SynthesisResult, n_best: int) -> None:
    t = result.target
    print(f"target k_t = {t.stiffness * 1e6:.5g} uN*m/rad ({t.measure}) at "
          f"{math.degrees(t.angle):.4g} deg; peak von Mises <= {t.allowable_stress / 1e6:.5g} "
          f"MPa ({t.stress_basis}); t = {t.thickness * 1e6:.4g} um, {t.material.temper}")
    print(f"{'rank':>4s}  {'family':16s} {'n':>3s} {'m':>2s} {'L mm':>8s} {'w um':>7s} "
          f"{'c um':>6s} {'r um':>5s} {'k_t uNm/rad':>11s} {'sigma MPa':>9s} {'margin':>7s} "
          f"{'footprint mm':>13s}  verified")
    for i, c in enumerate(result.candidates[:n_best]):
        d = c.design
        length = getattr(d, "beam_length", getattr(d, "length", math.nan))
        width = getattr(d, "beam_width", getattr(d, "width", math.nan))
        v = c.verification
        ver = ("-" if v is None else
               f"{v.model}: k_t {v.stiffness_error:+.3%}, margin {v.stress_margin:+.2%}"
               + (f" ({v.note})" if v.note else ""))
        if c.acceptance is not None:
            ver += f"; {c.acceptance.summary()}"
        flag = "" if c.accepted else " (misses targets)" if not c.feasible \
            else " (fails its verification)" if v is not None and not v.feasible \
            else " (fails the acceptance checks)" if c.acceptance is not None \
            else " (not verified)"
        conn = getattr(d, "connector_length", math.nan)
        print(f"{i + 1:4d}  {c.family:16s} {c.n_beams:3d} {c.n_branches:2d} "
              f"{length * 1e3:8.4f} {width * 1e6:7.2f} {conn * 1e6:6.1f} "
              f"{d.fillet_radius * 1e6:5.1f} {c.stiffness * 1e6:11.5g} "
              f"{c.peak_von_mises / 1e6:9.4g} {c.stress_margin:+7.2%} "
              f"{c.footprint[0] * 1e3:6.3g}x{c.footprint[1] * 1e3:<6.3g}  {ver}{flag}")
    kf, sf = result.calibration
    if (kf, sf) != (1.0, 1.0):
        print(f"best calibrated to the plate model: plate / beam k_t x{kf:.4g}, stress "
              f"x{sf:.4g} (k_t, sigma and margin columns: beam model; 'verified': plate)")
    print(f"{result.n_evaluations} FE analyses in the search")


#: Sub-command -> the function adding its options and handler to its parser (see cli._app).
ARGUMENTS = {"sweep": _sweep_arguments, "synthesize": _synthesize_arguments}
