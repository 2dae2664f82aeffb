"""``flexure stroke``, ``flexure pitch`` and ``flexure tune``: the lumped dynamics of the paper.

Options take unit strings (``--mass 2mg``, ``--stiffness '20uN*m/rad'``) with
the paper's values as defaults.  Human-readable output is in engineering
units; ``--json`` prints one JSON object whose keys carry their unit
(``amplitude_deg``, ``frequency_Hz``, ``mass_kg``) and whose ``source`` says
whether a number is a steady state or a transient.  ``--out DIR`` writes PNG plots.
"""

from __future__ import annotations

import argparse
import math
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

import flexure
from flexure import (
    AmplitudeTuning,
    DesignError,
    IntegrationOptions,
    PeriodicSolution,
    PitchParameters,
    StrokeParameters,
    TorqueCurve,
    frequency_response,
    parse_quantity,
    pitch_magnitudes,
    plot_frequency_response,
    plot_phase_portrait,
    plot_time_history,
    resonant_frequency,
    retune,
    steady_state,
    stroke_magnitudes,
    to_unit,
    transient,
    tune_amplitude,
)
from flexure.cli._common import dump_json
from flexure.cli._progress import add_quiet_argument, progress_for

__all__ = ["ARGUMENTS"]


# -- options -------------------------------------------------------------------------------
def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--rtol", default="1e-11", help="integration relative tolerance (1e-11)")
    p.add_argument("--atol", default="1e-12", help="integration absolute tolerance (1e-12)")
    p.add_argument("--json", action="store_true", help="print machine-readable JSON")
    p.add_argument("--out", metavar="DIR", help="write PNG plots into DIR")
    add_quiet_argument(p)


def _pivot_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--pivot", metavar="DESIGN",
                   help="use the torque-angle curve of this analysed pivot design (TOML) as the "
                        "spring (replaces --stiffness; its own inertia is added)")
    p.add_argument("--pivot-preset", metavar="NAME",
                   help=f"as --pivot, with a built-in design ({', '.join(flexure.PRESETS)})")


def _pivot_spring(args: argparse.Namespace, max_angle: float) -> tuple[TorqueCurve, float] | None:
    """The analysed pivot's torque curve and rotary inertia, if --pivot/--pivot-preset is given."""
    if not (args.pivot or args.pivot_preset):
        return None
    if args.pivot and args.pivot_preset:
        raise DesignError("give either --pivot or --pivot-preset, not both", field="pivot")
    design = flexure.load_design(args.pivot) if args.pivot else flexure.preset(args.pivot_preset)
    analysis = flexure.analyze(design, options=flexure.AnalysisOptions(
        max_rotation=max_angle, n_modes=0, drift=False))
    return flexure.torque_curve(analysis), analysis.rotary_inertia or 0.0


def _stroke_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--z-max", default="0.8mm", help="actuator amplitude z_max (0.8mm)")
    p.add_argument("--mass", default="2mg", help="resonant mass m_r (2mg)")
    p.add_argument("--arm", default="2.5mm", help="radius L of the resonant mass (2.5mm)")
    p.add_argument("--stiffness", default="20uN*m/rad", help="pivot stiffness k_t (20uN*m/rad)")
    p.add_argument("--torque-curve", metavar="CSV",
                   help="nonlinear pivot: CSV of angle_deg,torque_N_m rows (replaces --stiffness)")
    p.add_argument("--wing-arm", default="4.4mm", help="radius L_w of the wing c-p (4.4mm)")
    p.add_argument("--damping", default="paper",
                   help="wing damping b, e.g. '2e-4 N*s/m', or 'paper': eq. (2) at sqrt(k_t/I)")
    p.add_argument("--extra-inertia", default="0 kg*m^2",
                   help="rotary inertia added to m_r L^2, e.g. the spring's (0 kg*m^2)")
    _pivot_options(p)


def _options(args: argparse.Namespace) -> IntegrationOptions:
    def tol(text: str, name: str) -> float:
        try:
            return float(text)
        except ValueError:
            raise DesignError(f"--{name}: {text!r} is not a number", field=name) from None
    return IntegrationOptions(rtol=tol(args.rtol, "rtol"), atol=tol(args.atol, "atol"))


def _loadtxt(path: str, skiprows: int = 0) -> NDArray[np.float64]:
    with warnings.catch_warnings():  # "input contained no data": reported below, one line
        warnings.simplefilter("ignore", UserWarning)
        return np.loadtxt(path, delimiter=",", comments="#", ndmin=2, skiprows=skiprows)


def _torque_curve(path: str) -> TorqueCurve:
    if not Path(path).is_file():
        raise DesignError(f"--torque-curve: no such file {path!r}", field="torque_curve")
    try:
        data = _loadtxt(path)
    except ValueError:  # a header line
        try:
            data = _loadtxt(path, skiprows=1)
        except (ValueError, UnicodeDecodeError) as exc:
            raise DesignError(f"--torque-curve: {path} is not a CSV of numbers "
                              f"(angle_deg, torque_N_m) after one header line: {exc}",
                              field="torque_curve") from None
    except UnicodeDecodeError as exc:
        raise DesignError(f"--torque-curve: {path} is not a UTF-8 text file ({exc.reason})",
                          field="torque_curve") from None
    if data.size == 0:
        raise DesignError(f"--torque-curve: {path} has no rows of numbers "
                          "(angle_deg, torque_N_m)", field="torque_curve")
    if data.shape[1] != 2:
        raise DesignError(f"--torque-curve: {path} must have 2 columns (angle_deg, torque_N_m)",
                          field="torque_curve")
    try:
        return TorqueCurve(np.radians(data[:, 0]), data[:, 1])
    except DesignError as exc:
        raise DesignError(f"--torque-curve {path}: {exc}", field="torque_curve") from None


def _stroke_params(args: argparse.Namespace) -> StrokeParameters:
    stiffness: float | TorqueCurve
    extra = parse_quantity(args.extra_inertia, "inertia", field="--extra-inertia")
    pivot = _pivot_spring(args, math.radians(90.0))
    if pivot is not None:
        stiffness, extra = pivot[0], extra + pivot[1]
    elif args.torque_curve:
        stiffness = _torque_curve(args.torque_curve)
    else:
        stiffness = parse_quantity(args.stiffness, "rotational_stiffness", field="--stiffness")
    damping = None if args.damping.strip().lower() == "paper" else parse_quantity(
        args.damping, "damping", field="--damping")
    return StrokeParameters(
        z_max=parse_quantity(args.z_max, "length", field="--z-max"),
        mass=parse_quantity(args.mass, "mass", field="--mass"),
        arm=parse_quantity(args.arm, "length", field="--arm"),
        stiffness=stiffness,
        wing_arm=parse_quantity(args.wing_arm, "length", field="--wing-arm"),
        damping=damping,
        extra_inertia=extra,
    )


def _frequency(text: str, field: str = "--frequency") -> float | str:
    key = text.strip().lower()
    if key in ("natural", "resonance"):
        return key
    return parse_quantity(text, "frequency", field=field)


# -- formatting ----------------------------------------------------------------------------
def _deg(x: float) -> float:
    return math.degrees(x)


def _solution_json(sol: PeriodicSolution) -> dict[str, Any]:
    bal = sol.energy_balance()
    return {
        "source": sol.source, "frequency_Hz": sol.frequency,
        "amplitude_deg": _deg(sol.amplitude), "peak_to_peak_deg": _deg(sol.peak_to_peak),
        "harmonic_amplitude_deg": _deg(sol.harmonic_amplitude),
        "harmonic_phase_deg": _deg(sol.harmonic_phase),
        "initial_state_rad_rad_per_s": [float(v) for v in sol.initial_state],
        "residual_rad": sol.residual, "newton_iterations": sol.iterations,
        "floquet_multipliers": [[float(m.real), float(m.imag)] for m in sol.multipliers],
        "floquet_multiplier_moduli": [float(abs(m)) for m in sol.multipliers],
        "stability": sol.stability, "input_work_J": bal.input_work,
        "dissipated_work_J": bal.dissipated_work, "energy_relative_error": bal.relative_error,
        "rtol": sol.rtol, "atol": sol.atol, "solver": sol.solver,
    }


def _solution_text(sol: PeriodicSolution, name: str) -> list[str]:
    mult = ", ".join(f"{abs(m):.4g}" for m in sol.multipliers)
    return [
        f"steady state ({sol.source}, {sol.solver.replace('_', ' ')}):",
        f"  amplitude        ±{_deg(sol.amplitude):.4f} deg  (peak-to-peak "
        f"{_deg(sol.peak_to_peak):.4f} deg)",
        f"  first harmonic   {_deg(sol.harmonic_amplitude):.4f} deg, "
        f"{name}1 = a sin(wt {_deg(sol.harmonic_phase):+.3f} deg)",
        f"  residual         {sol.residual:.2e} rad after {sol.iterations} Newton iterations "
        f"(rtol {sol.rtol:g}, atol {sol.atol:g})",
        f"  Floquet |mu|     {mult} -> {sol.stability}",
        f"  energy / period  in {sol.input_work * 1e6:.6g} uJ, dissipated "
        f"{sol.dissipated_work * 1e6:.6g} uJ",
    ]


def _emit(args: argparse.Namespace, data: dict[str, Any], lines: list[str]) -> None:
    if args.json:
        print(dump_json(data))
    else:
        print("\n".join(lines))


Results = tuple[dict[str, Any], list[str]]


def _shown(run: Callable[[argparse.Namespace, flexure.Progress | None], Results]
           ) -> Callable[[argparse.Namespace], int]:
    """The handler that runs ``run(args, progress)`` with progress on stderr, then prints
    its (JSON data, text lines)."""
    def handler(args: argparse.Namespace) -> int:
        with progress_for(args) as progress:
            data, lines = run(args, progress)
        _emit(args, data, lines)
        return 0

    return handler


def _out_dir(args: argparse.Namespace) -> Path | None:
    if not args.out:
        return None
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    return out


# -- stroke --------------------------------------------------------------------------------
def _as_built(args: argparse.Namespace, freq: float | str,
              progress: flexure.Progress | None) -> tuple[dict[str, Any], list[str]]:
    """``--model reduced|frame``: the pivot as built beside eq. 1 (JSON block, lines)."""
    from flexure.dynamics._as_built import as_built_stroke

    design = flexure.load_design(args.pivot) if args.pivot else flexure.preset(args.pivot_preset)
    ropt = flexure.ResonanceOptions(
        z_max=parse_quantity(args.z_max, "length", field="--z-max"),
        resonant_mass=parse_quantity(args.mass, "mass", field="--mass"),
        arm=parse_quantity(args.arm, "length", field="--arm"),
        wing_arm=parse_quantity(args.wing_arm, "length", field="--wing-arm"),
        drive_frequency=None if freq == "natural" else float(freq), target_amplitude=None)
    if progress is not None:
        progress(f"stroke: {args.model} model, {args.mounting}", 0, None)
    r = as_built_stroke(design, args.model, args.mounting, ropt)
    return _as_built_result(r)


def _check_as_built(args: argparse.Namespace, freq: float | str) -> None:
    """Refuse a ``--model reduced|frame`` command line before any work (exit 2)."""
    if args.model == "ideal":
        return
    if not (args.pivot or args.pivot_preset):
        raise DesignError(f"--model {args.model} needs the pivot: give --pivot DESIGN or "
                          "--pivot-preset NAME", field="model")
    if freq == "resonance":
        raise DesignError(f"--model {args.model}: give the drive --frequency as a value or "
                          "'natural' ('resonance' is eq. 1's peak)", field="frequency")
    if args.damping.strip().lower() != "paper":
        raise DesignError(f"--model {args.model} takes the paper's damping (eq. 2) only",
                          field="damping")


def _as_built_result(r: Any) -> tuple[dict[str, Any], list[str]]:
    data = {"model": r.model, "mounting": r.mounting, "frequency_Hz": r.frequency,
            "stroke_amplitude_deg": math.degrees(r.stroke_amplitude),
            "ideal_pivot_stroke_amplitude_deg": math.degrees(r.ideal_amplitude),
            "ideal_pivot_amplitude_error_pct": 100 * r.ideal_pivot_amplitude_error,
            "peak_wander_m": r.peak_wander, "peak_von_mises_Pa": r.peak_von_mises,
            "note": r.note}
    lines = [f"the pivot as built ({r.model} model, {r.mounting}):",
             f"  stroke amplitude   ±{math.degrees(r.stroke_amplitude):.4f} deg at "
             f"{r.frequency:.4f} Hz (eq. 1 with the same pivot: "
             f"±{math.degrees(r.ideal_amplitude):.4f} deg, "
             f"{r.ideal_pivot_amplitude_error:+.2%} over)"]
    if r.peak_wander is not None:
        lines.append(f"  peak axis wander   {r.peak_wander * 1e6:.4g} um")
    if r.peak_von_mises is not None:
        lines.append(f"  peak von Mises     {r.peak_von_mises / 1e6:.4g} MPa (beam network)")
    if r.note:
        lines.append(f"  {r.note}")
    return data, lines


def _stroke(args: argparse.Namespace, progress: flexure.Progress | None) -> Results:
    opts = _options(args)
    freq = _frequency(args.frequency)
    _check_as_built(args, freq)
    params = _stroke_params(args)
    peak = None
    if freq == "resonance":
        peak = resonant_frequency(params, opts, progress=progress)
        sol = peak.solution
    else:
        if freq != "natural":
            params = params.with_frequency(float(freq))
        sol = steady_state(params, opts)
    p = sol.parameters
    assert isinstance(p, StrokeParameters)
    mag_paper = stroke_magnitudes(p)
    mag = stroke_magnitudes(p, sol.amplitude)
    data: dict[str, Any] = {
        "model": "stroke (paper eq. 1)",
        "z_max_m": p.z_max, "mass_kg": p.mass, "arm_m": p.arm,
        "stiffness_N_m_per_rad": p.stiffness.small_angle_stiffness
        if isinstance(p.stiffness, TorqueCurve) else p.stiffness,
        "stiffness_kind": "torque curve" if isinstance(p.stiffness, TorqueCurve) else "constant",
        "wing_arm_m": p.wing_arm, "extra_inertia_kg_m2": p.extra_inertia,
        "inertia_kg_m2": p.inertia, "damping_N_s_per_m": p.damping_coefficient,
        "damping_source": "paper eq. 2" if params.damping is None else "given",
        "natural_frequency_Hz": p.natural_frequency, "drive_frequency_Hz": sol.frequency,
        "steady_state": _solution_json(sol),
        "magnitudes": {
            "source": mag.source, "inertial_force_N": mag.inertial_force,
            "inertial_torque_N_m": mag.inertial_torque, "damping_force_N": mag.damping_force,
            "damping_torque_N_m": mag.damping_torque, "torque_ratio": mag.torque_ratio,
            "paper_estimate_damping_force_N": mag_paper.damping_force,
        },
    }
    lines = [
        "stroke transmission (paper eq. 1)",
        f"  z_max {to_unit(p.z_max, 'mm'):.4g} mm, m_r {to_unit(p.mass, 'mg'):.4g} mg, "
        f"L {to_unit(p.arm, 'mm'):.4g} mm, L_w {to_unit(p.wing_arm, 'mm'):.4g} mm, "
        f"k_t {_stiffness_text(params)}",
        f"  I {p.inertia:.4g} kg*m^2, b {p.damping_coefficient:.4g} N*s/m "
        f"({data['damping_source']})",
        f"  natural frequency sqrt(k_t/I)/2pi  {p.natural_frequency:.4f} Hz",
        f"  drive frequency                    {sol.frequency:.4f} Hz",
    ]
    if peak is not None:
        data["resonance"] = {"source": peak.source, "frequency_Hz": peak.frequency,
                             "amplitude_deg": _deg(peak.amplitude)}
        lines.append(f"  resonance peak ({peak.source})   {peak.frequency:.4f} Hz")
    lines += _solution_text(sol, "theta")
    lines += [
        "magnitudes (paper II-A, at the steady-state amplitude):",
        f"  inertial force m_r w^2 L  {to_unit(mag.inertial_force, 'mN'):.4g} mN, torque "
        f"{to_unit(mag.inertial_torque, 'uN*m'):.4g} uN*m",
        f"  damping force             {to_unit(mag.damping_force, 'mN'):.4g} mN, torque "
        f"{to_unit(mag.damping_torque, 'uN*m'):.4g} uN*m  (ratio {mag.torque_ratio:.3g})",
    ]
    if args.model != "ideal":
        data["as_built"], more = _as_built(args, freq, progress)
        lines += more
    out = _out_dir(args)
    if out is not None:
        resp = frequency_response(p, 0.6 * p.natural_frequency, 1.4 * p.natural_frequency,
                                  opts, step=0.04, progress=progress)
        if progress is not None:
            progress("transient and plots", 0, None)
        files = [plot_time_history(transient(p, 20, opts), out / "stroke_transient.png"),
                 plot_time_history(sol, out / "stroke_steady.png"),
                 plot_phase_portrait(sol, out / "stroke_orbit.png"),
                 plot_frequency_response(resp, out / "stroke_response.png")]
        data["response_peak"] = {"source": resp.source, "frequency_Hz": resp.peak_frequency,
                                 "amplitude_deg": _deg(resp.peak_amplitude)}
        data["plots"] = [str(f) for f in files]
        lines.append(f"response peak ({resp.source}): {resp.peak_frequency:.4f} Hz, "
                     f"±{_deg(resp.peak_amplitude):.4f} deg")
        lines += [f"wrote {f}" for f in files]
    return data, lines


def _stiffness_text(params: StrokeParameters | PitchParameters) -> str:
    if isinstance(params.stiffness, TorqueCurve):
        return (f"torque curve to {_deg(params.stiffness.max_angle):.4g} deg "
                f"(small-angle {to_unit(params.stiffness.small_angle_stiffness, 'uN*m'):.4g} "
                "uN*m/rad)")
    return f"{to_unit(params.stiffness, 'uN*m'):.4g} uN*m/rad"


# -- pitch ---------------------------------------------------------------------------------
def _pitch(args: argparse.Namespace, progress: flexure.Progress | None) -> Results:
    opts = _options(args)
    freq = parse_quantity(args.frequency, "frequency", field="--frequency")
    pivot = _pivot_spring(args, math.radians(90.0))
    params = PitchParameters(
        mass=parse_quantity(args.mass, "mass", field="--mass"),
        arm=parse_quantity(args.arm, "length", field="--arm"),
        stiffness=(pivot[0] if pivot is not None else
                   parse_quantity(args.stiffness, "rotational_stiffness", field="--stiffness")),
        extra_inertia=0.0 if pivot is None else pivot[1],
        wing_arm=parse_quantity(args.wing_arm, "length", field="--wing-arm"),
        wing_offset=parse_quantity(args.wing_offset, "length", field="--wing-offset"),
        stroke_amplitude=parse_quantity(args.stroke_amplitude, "angle",
                                        field="--stroke-amplitude"),
        frequency=freq,
        aero_force=parse_quantity(args.aero_force, "force", field="--aero-force"),
        damping=None if args.damping.strip().lower() == "paper" else parse_quantity(
            args.damping, "damping", field="--damping"),
        damping_ratio=parse_quantity(args.damping_ratio, "dimensionless",
                                     field="--damping-ratio"),
    )
    target = parse_quantity(args.target_amplitude, "angle", field="--target-amplitude")
    sol = steady_state(params, opts)
    mag = pitch_magnitudes(params, sol)
    try:
        tuned: AmplitudeTuning | None = tune_amplitude(params, target, "mass", options=opts,
                                                       progress=progress)
        tuning_error = ""
    except DesignError as exc:  # the set-up is still reported; the target is out of reach
        tuned, tuning_error = None, str(exc)
    data: dict[str, Any] = {
        "model": "pitch (paper eq. 4)", "mass_kg": params.mass, "arm_m": params.arm,
        "stiffness_N_m_per_rad": params.stiffness, "wing_arm_m": params.wing_arm,
        "wing_offset_m": params.wing_offset,
        "stroke_amplitude_deg": _deg(params.stroke_amplitude), "frequency_Hz": freq,
        "aero_force_N": params.aero_force, "damping_N_s_per_m": params.damping_coefficient,
        "damping_ratio": params.damping_ratio,
        "natural_frequency_Hz": params.natural_frequency,
        "steady_state": _solution_json(sol),
        "magnitudes": {
            "source": mag.source, "aero_torque_N_m": mag.aero_torque,
            "inertial_torque_bound_N_m": mag.inertial_torque_bound,
            "inertial_torque_at_amplitude_N_m": mag.inertial_torque_at_amplitude,
            "inertial_torque_without_cos_N_m": mag.inertial_torque_without_cos,
            "orbit_peak_inertial_torque_N_m": mag.orbit_peak_inertial_torque,
        },
    }
    if tuned is not None:
        data["tuning"] = {
            "source": tuned.source, "target_amplitude_deg": _deg(target),
            "frequency_Hz": tuned.frequency, "mass_kg": tuned.value,
            "mass_change_kg": tuned.value - params.mass,
            "achieved_amplitude_deg": _deg(tuned.solution.amplitude),
            "stability": tuned.solution.stability,
            "candidate_masses_kg": list(tuned.candidates),
        }
        cands = ", ".join(f"{to_unit(c, 'mg'):.4f}" for c in tuned.candidates)
        tuning_line = (
            f"mass for ±{_deg(target):.4g} deg at {tuned.frequency:.4g} Hz ({tuned.source}): "
            f"{to_unit(tuned.value, 'mg'):.4f} mg (change "
            f"{to_unit(tuned.value - params.mass, 'mg'):+.4f} mg, {tuned.solution.stability}; "
            f"all crossings found: {cands} mg)")
    else:
        data["tuning"] = {"target_amplitude_deg": _deg(target), "error": tuning_error}
        tuning_line = f"mass for ±{_deg(target):.4g} deg: not found ({tuning_error})"
    lines = [
        "pitch mechanism (paper eq. 4)",
        f"  m {to_unit(params.mass, 'mg'):.4g} mg, l {to_unit(params.arm, 'mm'):.4g} mm, "
        f"k {_stiffness_text(params)}, L_w {to_unit(params.wing_arm, 'mm'):.4g} mm, "
        f"p {to_unit(params.wing_offset, 'mm'):.4g} mm",
        f"  stroke ±{_deg(params.stroke_amplitude):.4g} deg at {freq:.4g} Hz, "
        f"b L_w A w = {to_unit(params.aero_force, 'mN'):.4g} mN, zeta {params.damping_ratio:g}",
        f"  natural frequency sqrt(k/(m l^2))/2pi  {params.natural_frequency:.4f} Hz",
        *_solution_text(sol, "phi"),
        "magnitudes (paper III):",
        f"  peak aerodynamic torque b L_w A w p   {to_unit(mag.aero_torque, 'uN*m'):.4g} uN*m",
        f"  peak inertial torque on the orbit     "
        f"{to_unit(mag.orbit_peak_inertial_torque or 0.0, 'uN*m'):.4g} uN*m "
        f"(bound m l^2 (A w)^2/2 = {to_unit(mag.inertial_torque_bound, 'uN*m'):.4g} uN*m)",
        tuning_line,
    ]
    out = _out_dir(args)
    if out is not None:
        files = [plot_time_history(sol, out / "pitch_steady.png"),
                 plot_phase_portrait(sol, out / "pitch_orbit.png")]
        if tuned is not None:
            files.append(plot_time_history(tuned.solution, out / "pitch_tuned.png"))
        data["plots"] = [str(f) for f in files]
        lines += [f"wrote {f}" for f in files]
    return data, lines


# -- tune ----------------------------------------------------------------------------------
def _tune(args: argparse.Namespace, progress: flexure.Progress | None) -> Results:
    opts = _options(args)
    params = _stroke_params(args)
    if (args.target_amplitude is None) == (args.measured_frequency is None):
        raise DesignError("tune: give exactly one of --target-amplitude or --measured-frequency",
                          field="--target-amplitude")
    if args.measured_frequency is not None:
        measured = parse_quantity(args.measured_frequency, "frequency",
                                  field="--measured-frequency")
        target_f = _frequency(args.target_frequency or "natural", "--target-frequency")
        r = retune(params, measured, None if isinstance(target_f, str) else target_f,
                   method=args.method, options=opts, progress=progress)
        data = {"source": r.source, "method": r.method,
                "measured_frequency_Hz": r.measured_frequency,
                "target_frequency_Hz": r.target_frequency,
                "implied_stiffness_N_m_per_rad": r.implied_stiffness, "mass_kg": r.mass,
                "mass_change_kg": r.mass_change}
        lines = [
            f"measured resonance {r.measured_frequency:.4f} Hz with m_r "
            f"{to_unit(params.mass, 'mg'):.4g} mg, L {to_unit(params.arm, 'mm'):.4g} mm "
            f"({r.method}, {r.source}):",
            f"  implied k_t   {to_unit(r.implied_stiffness, 'uN*m'):.4f} uN*m/rad",
            f"  mass for {r.target_frequency:.4f} Hz  {to_unit(r.mass, 'mg'):.4f} mg "
            f"(change {to_unit(r.mass_change, 'mg'):+.4f} mg)",
        ]
        return data, lines
    target = parse_quantity(args.target_amplitude, "angle", field="--target-amplitude")
    freq = _frequency(args.frequency)
    if freq == "resonance":
        raise DesignError("--frequency: 'resonance' moves with the tuned value; give a "
                          "frequency or 'natural'", field="--frequency")
    res = tune_amplitude(params, target, args.parameter,
                         None if isinstance(freq, str) else freq, opts, choose=args.choose,
                         progress=progress)
    unit = {"mass": ("mg", "kg"), "arm": ("mm", "m"), "stiffness": ("uN*m", "N_m_per_rad")}
    eng, si = unit[args.parameter]
    data = {"source": res.source, "parameter": res.parameter,
            f"{res.parameter}_{si}": res.value, f"original_{res.parameter}_{si}":
            res.original_value, "target_amplitude_deg": _deg(target),
            "frequency_Hz": res.frequency, "achieved_amplitude_deg": _deg(res.solution.amplitude),
            "residual_rad": res.solution.residual, "stability": res.solution.stability,
            f"candidates_{si}": list(res.candidates)}
    suffix = "/rad" if args.parameter == "stiffness" else ""
    lines = [
        f"{res.parameter} for ±{_deg(target):.4g} deg at {res.frequency:.4f} Hz ({res.source}): "
        f"{to_unit(res.value, eng):.5g} {eng}{suffix} (was {to_unit(res.original_value, eng):.5g}"
        f" {eng}{suffix})",
        f"  achieved ±{_deg(res.solution.amplitude):.5f} deg, residual "
        f"{res.solution.residual:.1e} rad, {res.solution.stability}",
        "  all crossings: " + ", ".join(f"{to_unit(c, eng):.5g}" for c in res.candidates)
        + f" {eng}{suffix}",
    ]
    return data, lines


def _stroke_arguments(p: argparse.ArgumentParser) -> None:
    _stroke_options(p)
    p.add_argument("--frequency", default="natural",
                   help="drive frequency: a value (201Hz), 'natural' = sqrt(k_t/I)/2pi "
                        "(default, the paper's), or 'resonance' = the response peak")
    p.add_argument("--model", default="ideal", choices=("ideal", "reduced", "frame"),
                   help="also the pivot as built (needs --pivot/--pivot-preset): 'reduced' "
                        "6-DOF pad spring (< 1 s), 'frame' the beam network in time (tens "
                        "of s); 'ideal' eq. 1 only (default)")
    p.add_argument("--mounting", default="drive-normal",
                   choices=("drive-normal", "drive-in-plane"),
                   help="drive direction: normal to the sheet or in its plane (with --model)")
    _common(p)
    p.set_defaults(func=_shown(_stroke))


def _pitch_arguments(q: argparse.ArgumentParser) -> None:
    q.add_argument("--mass", default="4mg", help="magnet mass m (4mg)")
    q.add_argument("--arm", default="5mm", help="radius l of the mass (5mm)")
    q.add_argument("--stiffness", default="20uN*m/rad", help="pitch spring k (20uN*m/rad)")
    q.add_argument("--wing-arm", default="4mm", help="c-p distance L_w from stroke axis (4mm)")
    q.add_argument("--wing-offset", default="2.5mm", help="c-p distance p from pitch axis (2.5mm)")
    q.add_argument("--stroke-amplitude", default="45deg", help="stroke amplitude A (45deg)")
    q.add_argument("--frequency", default="70Hz", help="stroke frequency (70Hz)")
    q.add_argument("--aero-force", default="1mN", help="peak aero force b L_w A w (1mN)")
    q.add_argument("--damping", default="paper",
                   help="wing damping b, e.g. '2e-4 N*s/m', or 'paper': from --aero-force")
    q.add_argument("--damping-ratio", default="0", help="structural damping ratio (0)")
    q.add_argument("--target-amplitude", default="45deg",
                   help="pitch amplitude to tune the mass for (45deg)")
    _pivot_options(q)
    _common(q)
    q.set_defaults(func=_shown(_pitch))


def _tune_arguments(t: argparse.ArgumentParser) -> None:
    _stroke_options(t)
    t.add_argument("--target-amplitude", help="wanted stroke amplitude, e.g. 60deg")
    t.add_argument("--frequency", default="natural",
                   help="drive frequency for --target-amplitude (value or 'natural')")
    t.add_argument("--parameter", choices=("mass", "arm", "stiffness"), default="mass",
                   help="what to tune for --target-amplitude (mass)")
    t.add_argument("--choose", choices=("nearest", "smallest", "largest"), default="nearest",
                   help="which of several solutions (nearest to the current value)")
    t.add_argument("--measured-frequency", help="measured resonance of the built device")
    t.add_argument("--target-frequency",
                   help="resonance wanted after retuning (default sqrt(k_t/I) of the set-up)")
    t.add_argument("--method", choices=("natural", "peak"), default="natural",
                   help="natural: f = sqrt(k_t/I)/2pi; peak: the model's response peak")
    _common(t)
    t.set_defaults(func=_shown(_tune))


#: Sub-command -> the function adding its options and handler to its parser (see cli._app).
ARGUMENTS = {"stroke": _stroke_arguments, "pitch": _pitch_arguments, "tune": _tune_arguments}
