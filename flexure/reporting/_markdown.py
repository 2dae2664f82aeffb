"""The Markdown text of a design report, readable on its own."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from flexure.design._file import design_to_dict
from flexure.models._stress import (
    SUBMODEL_MODEL,
    StressEstimate,
    judge_below,
    safety_factor,
)
from flexure.reporting._report import (
    SHARP_CORNERS_NOTE,
    STIFFNESS_MODEL_GAP,
    DesignReport,
    estimate_qualifier,
    field_analysis,
    sharp_corners,
)
from flexure.studies._transmission import MountingCheck

__all__ = ["markdown"]


def _f(value: float | None, scale: float = 1.0, digits: int = 4, unit: str = "") -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    return f"{value * scale:.{digits}g}{' ' + unit if unit else ''}"


def _or_reason(rep: DesignReport, name: str, text: str) -> str:
    """``text``, or "not computed: <reason>" if the analysis could not compute ``name``."""
    reason = rep.analysis.not_computed.get(name)
    return text if reason is None else f"not computed: {reason}"


def _tol(name: str, value: float) -> str:
    return f"{value / 1e9:.3g} GPa" if name == "youngs_modulus" else f"{value * 1e6:.3g} um"


def _fields_text(rep: DesignReport, fields: str | None) -> list[str]:
    """The "Result fields" section: what ``fields.vtu`` holds, in which units, or why not."""
    source = field_analysis(rep)
    lines = ["", "## Result fields", ""]
    if source is None:
        return [*lines, "No result field file: the beam network has no stress field over "
                "the part, and the plate fillet check (which has one) did not run. "
                "`flexure report --model plate` (or `solid`) writes `fields.vtu`."]
    a, name = source
    if fields is None:
        return [*lines, f"No result field file: the fields of {name} are not available "
                "(they are kept only in the process that solved the model)."]
    deg = math.degrees(a.max_rotation)
    plate = a.model == "plate"
    lines.append(
        f"`{fields}` (VTK XML unstructured grid: open it in ParaView) holds the fields of "
        f"{name} over the whole pivot (the solved branch, its mirror image and all pads) "
        f"with the output pad at {deg:.4g} deg; coordinates in **m**. Point data: "
        "`displacement_m` (m"
        + ("; the plate model is linear, so the output pad moves by the small-rotation "
           "theta a x r, not the exact rotation" if plate else "")
        + "), `von_mises_Pa` (Pa; nodal values over the flexible cells"
        + (", at the sheet's surfaces" if plate else "")
        + f": its maximum, {_f(a.peak_von_mises, 1e-9, 3)} GPa, is this mesh's peak"
        + ("" if rep.stress is None else ", one level of the stress study")
        + ")"
        + ". Cell data: `region` (0 flexible, then the pads), one 0/1 array "
        "`region_<name>` per region (`region_output`, `region_base-0`, ...) and "
        "`mirrored_copy` (1 where the solved branch was mirrored to the other).")
    st = rep.stress
    if st is not None:
        governs = (a is st.finest and not st.uncertainty.asymptotic and st.scale == 1.0)
        scaled = []
        if st.nonlinear_scale != 1.0:
            scaled.append(f"{st.nonlinear_scale:.4g} for geometric nonlinearity")
        if st.load_scale != 1.0:
            scaled.append(f"{st.load_scale:.4g} for the {st.load_case}")
        base = ("this finest level's peak" if not st.uncertainty.asymptotic
                else "extrapolated from the levels")
        lines += ["", "The verdicts on the stress are judged by the governing refinement "
                  f"study ({st.model} model, {len(st.levels)} levels; see the Verdict): "
                  + ("its levels are not in the asymptotic range, so its figure is this "
                     "finest level's peak, the maximum of this file." if governs else
                     f"its figure is {base}, scaled by " + " and by ".join(scaled) + "."
                     if scaled else
                     "its figure is extrapolated from the levels, which no single mesh's "
                     "field has.")]
    return lines


_WORDS = {"below": "OK", "above": "NOT OK", "cannot tell": "cannot tell at this resolution"}


def _sf_text(st: StressEstimate, name: str, strength: float | None) -> str:
    """``"yield safety factor 0.92 (band up to 1.07): cannot tell ..."`` from the band."""
    sf = safety_factor(st, strength)
    if sf is None:
        return f"{name} safety factor unknown (no {name} strength for this material)"
    return (f"{name} safety factor **{sf[0]:.3g}** from the upper bound (up to "
            f"{sf[1]:.3g} at the lower): {_WORDS[judge_below(st, strength or 0.0)]}"
            f"{estimate_qualifier(st)}")


def _kt_cell(row: dict[str, object]) -> str:
    value, u = row.get("stiffness_converged_Nm_per_rad"), row.get(
        "stiffness_uncertainty_Nm_per_rad")
    if not isinstance(value, float):
        return "n/a"
    return f"{_f(value, 1e6)} +- {_f(u if isinstance(u, float) else None, 1e6, 2)}"


def _stress_cell(row: dict[str, object]) -> str:
    value, u = row.get("stress_converged_Pa"), row.get("stress_uncertainty_Pa")
    if not isinstance(value, float):
        return "n/a"
    return f"{_f(value, 1e-9, 3)} +- {_f(u if isinstance(u, float) else None, 1e-9, 2)}"


def _change(m: MountingCheck, dynamic: bool = False) -> str:
    """A beam-network operating peak's discretisation change as a cell suffix
    (``" (+x.xx %)"``, ``" (discretisation not computed)"``), or ``""``."""
    text = m.stress_change_text(dynamic)
    if text == "not computed":
        return " (discretisation not computed)"
    return f" ({text})" if text else ""


def _operating_text(rep: DesignReport, pictures: Sequence[str] = ()) -> list[str]:
    """The section "Under the operating loads" (issue 12), or nothing without it."""
    t = rep.transmission
    if t is None:
        return []
    m0 = t.mountings[0]
    lines = ["", "## Under the operating loads", "",
             f"The resonant mass and the wing load the output pad over the stroke (the "
             f"ideal-hinge orbit of eq. 1 above): the pivot's beam network "
             f"({m0.response.mesh.get('elements_per_beam')} elements per beam, "
             f"{m0.response.index.size} phases of the period, stroke rotation prescribed, "
             "the other five pad motions free under the load) gives how far the 'fixed' "
             "axis moves, the stress with the parasitic loads (beam centre lines: no fillet "
             "concentration), k_t under load and the linear buckling factor of the pad load. "
             "Quasi-static and one-way: the wander's feedback on the stroke is not in it. "
             "The fillet stress is the pure-torque study's, scaled by the beam network's "
             "peak (the larger of these quasi-static loads and the reduced dynamics' below) "
             "over its peak under the pure torque (see the Verdict)"
             + ("; in the recommended mounting it is solved by the 3D submodels at the "
                "worst phase instead." if any(e.load_solved for e in rep.operating_stresses)
                else "."), "",
             "| mounting | peak pad force (y, z) | peak axis wander | peak von Mises, beam "
             "centre lines "
             + ("(unloaded) " if m0.response.unloaded_peak_von_mises is not None else "")
             + "| fillet stress (band) | k_t under load | buckling load factor |",
             "|---|---|---|---|---|---|---|"]
    fillet = {e.load["mounting"]: e for e in rep.operating_stresses}
    for m in t.mountings:
        r, f = m.response, m.loads.peak_force
        unloaded = (np.max(r.unloaded_peak_von_mises) if r.unloaded_peak_von_mises is not None
                    else None)
        buck = (_f(m.buckling_load_factor, digits=3) if m.buckling_load_factor is not None
                else f"none found ({m.buckling_note})")
        lines.append(
            f"| {m.mounting} | {_f(f[1], 1e3, 3)}, {_f(f[2], 1e3, 3)} mN | "
            f"{_f(r.peak_wander, 1e6, 3)} um | {_f(r.peak_stress, 1e-6, 4)} MPa"
            f"{_change(m)} "
            + ("" if unloaded is None else f"({_f(float(unloaded), 1e-6, 4)}) ")
            + "| " + (_band(fillet[m.mounting]) if m.mounting in fillet else "n/a") + " | "
            f"{_f(float(np.min(r.torsional_stiffness)), 1e6)}-"
            f"{_f(float(np.max(r.torsional_stiffness)), 1e6)} uN*m/rad | {buck} |")
    orbit = (" The axis orbit is in `axis_orbit.png`." if "axis_orbit.png" in pictures
             else "")
    lines += ["", "The beam-centre-line peaks carry, in brackets, their discretisation "
              f"change: the worst phase solved again with {m0.refined_elements_per_beam} "
              "elements per beam"
              + "".join(f" ({m.mounting}: {m.refined_note})" for m in t.mountings
                        if m.refined_note)
              + ". " + t.recommendation() + orbit]
    if any(m.dynamics is not None or m.dynamics_note for m in t.mountings):
        lines += ["", "The transmission as built, by the reduced-order model: the pivot as a "
                  "6-DOF nonlinear spring at the output pad (its condensed stiffness along "
                  "the rotation, tabulated from the beam network) carrying the rigid mass, "
                  "the wing damping and the drive; periodic steady state by harmonic "
                  "balance, beside eq. 1's ideal hinge with the same T(theta).", "",
                  "| mounting | stroke amplitude | eq. 1 (ideal hinge) | ideal-hinge error | "
                  "peak axis wander | peak von Mises (dynamic pad loads) | resonance "
                  "(eq. 1's) |",
                  "|---|---|---|---|---|---|---|"]
        for m in t.mountings:
            d = m.dynamics
            if d is None:
                lines.append(f"| {m.mounting} | {m.dynamics_note or 'not computed'} "
                             "| | | | | |")
                continue
            dr = m.dynamic_response
            lines.append(
                f"| {m.mounting} | +-{_f(d.stroke_amplitude, 180 / math.pi)} deg | "
                f"+-{_f(d.ideal_pivot_amplitude, 180 / math.pi)} deg | "
                f"{d.ideal_pivot_amplitude_error:+.1%} | {_f(d.peak_wander, 1e6, 3)} um | "
                f"{_f(None if dr is None else dr.peak_stress, 1e-6, 4)} MPa"
                f"{_change(m, dynamic=True)} | "
                + (f"{_f(m.peak.peak_frequency)} Hz, +-"
                   f"{_f(m.peak.peak_amplitude, 180 / math.pi)} deg "
                   f"({_f(m.peak.ideal_peak_frequency)} Hz)" if m.peak is not None
                   else m.peak_note or "not computed")
                + " |" + (f" ({d.note})" if d.note else ""))
        lines += ["", "The ideal-hinge error is eq. 1's amplitude over the reduced model's, "
                  "minus 1 (positive: eq. 1 promises more stroke than the pivot gives). On the "
                  "paper's pivot the reduced model agrees with the time integration of the "
                  "full beam network within 0.6 % in amplitude and 2 % in axis wander "
                  "(bench/RESULTS.md); `flexure stroke --model frame` runs that reference "
                  "for this design."]
    return lines


def _plate_stiffness(rep: DesignReport) -> list[str]:
    """The Verdict's line on the plate's k_t beside the beam network's."""
    gap = rep.plate_stiffness_gap
    if gap is None:
        return []
    assert rep.fillet_check is not None
    line = (f"- The fillet check's plate model (junctions and pads resolved, linear) reads "
            f"k_t = {_f(rep.fillet_check.stiffness_linear, 1e6)} uN*m/rad, {gap:+.1%} from "
            "the beam network's")
    if abs(gap) > STIFFNESS_MODEL_GAP:
        line += (": **the beam network's k_t, torque and stroke (which use it) are off by "
                 "about that much for this design**; the paper's k_t claim is judged by the "
                 "plate's k_t times the network's nonlinear ratio")
    return [line + "."]


def _stress_verdict(rep: DesignReport) -> list[str]:
    """The Verdict's stress bullets: the governing study's band and the rule's verdicts."""
    a, m, st = rep.analysis, rep.design.material, rep.stress
    if st is None:
        return [f"- Peak von Mises stress {_f(a.peak_von_mises, 1e-9, 3)} GPa ({a.model} "
                "model, one mesh): no refinement study, so no uncertainty band and **no "
                "verdict on the stress** (cannot tell at this resolution); the single-mesh "
                f"yield and fatigue safety factors would be "
                f"{_f(a.yield_safety_factor, digits=3)} and "
                f"{_f(a.fatigue_safety_factor, digits=3)}."
                + (" `flexure report --model solid --stress-study` adds the solid's "
                   "refinement study (fillet elements and layers refined together), where "
                   "its levels fit in memory." if a.model == "solid" else "")]
    u = st.uncertainty
    sizes = ", ".join(f"{lv.mesh_size * 1e6:.3g}"
                      + ("" if lv.layers is None else f" ({lv.layers} layers)")
                      for lv in st.levels)
    peaks = ", ".join(f"{lv.peak_von_mises / 1e9:.3f}" for lv in st.levels)
    x, y = (v * 1e3 for v in st.location[:2])
    where = "" if not np.all(np.isfinite(st.location)) else f" at ({x:.3f}, {y:.3f}) mm"
    what = ("plate model, fillet elements" if st.model == "plate"
            else "3D solid submodels of the hot fillets, fillet elements"
            if st.model == SUBMODEL_MODEL
            else "solid model, fillet elements" if st.levels[0].layers is not None
            else f"{st.model} model of the comparison, uniform mesh")
    order = (f"observed order {u.observed_order:.3g}" if math.isfinite(u.observed_order)
             else "no observed order")
    out = [
        f"- Governing peak von Mises stress (the figure every verdict below uses): "
        f"**{_f(st.value, 1e-9, 3)} +- {_f(st.plus_minus, 1e-9, 2)} "
        "GPa**, band "
        f"{_f(st.lower, 1e-9, 3)}-{_f(st.upper, 1e-9, 3)} GPa{where} ({what} {sizes} um: "
        f"peaks {peaks} GPa; {order}; {u.note}).",
        f"- Y{_sf_text(st, 'yield', m.design_yield_strength)[1:]}; "
        f"{_sf_text(st, 'fatigue', m.fatigue_strength)}.",
    ]
    out += _load_case_lines(rep)
    if st.nonlinear_scale != 1.0:
        out.append(f"- Geometric nonlinearity: the study is linear; its value and band are "
                   f"scaled by {st.nonlinear_scale:.4g}, the nonlinear beam network's peak "
                   "over its linear one at this angle (they differ by more than 1 %).")
    elif a.model == "beam" and a.nonlinear:
        out.append("- Geometric nonlinearity changes the beam network's peak by less than "
                   "1 % at this angle: the linear study is used as it is.")
    if a.model == "beam":
        lv = rep.beam_stress_levels
        disc = ("" if rep.beam_stress_change is None else
                f" ({', '.join(str(e) for e, _ in lv)} elements per beam: "
                f"{', '.join(_f(p, 1e-9, 4) for _, p in lv)} GPa, a discretisation change "
                f"of {rep.beam_stress_change:.2%} at most)")
        out.append(f"- The beam network's own peak is {_f(a.peak_von_mises, 1e-9, 3)} GPa"
                   f"{disc}: it cannot see the fillets, where the peak is.")
    if st.model == "plate":
        d = rep.design
        out.append(f"- {st.note} Here the fillet radius is {d.fillet_radius * 1e6:.3g} um, "
                   f"{d.fillet_radius / d.thickness:.2g} x the {d.thickness * 1e6:.3g} um "
                   "sheet.")
    if st.model == SUBMODEL_MODEL:
        out += _submodel_lines(rep)
    if m.fatigue_strength and judge_below(st, m.fatigue_strength) != "below":
        out.append("- **Enlarge the fillets or the connectors, or reduce the stroke, for "
                   "fatigue life.**")
    return out


def _band(e: StressEstimate) -> str:
    return (f"{_f(e.value, 1e-9, 3)} GPa (band {_f(e.lower, 1e-9, 3)}-"
            f"{_f(e.upper, 1e-9, 3)})")


def _load_case_lines(rep: DesignReport) -> list[str]:
    """Which load case governs: the pure torque or the operating loads, and how the
    operating figure is found."""
    pure, op = rep.pure_torque_stress, rep.operating_stress
    if pure is None:
        return []
    deg = math.degrees(rep.analysis.max_rotation)
    if op is None:
        return [f"- Load case: the pure torque at {deg:.4g} deg only. **The operating loads "
                "were not checked** (no stroke model): the paper's claim is for the stresses "
                "during operation, which the pad loads raise; `flexure report` with the "
                "resonance runs that check."]
    ld = op.load
    governs = ("the operating loads govern" if rep.stress is op
               else "the pure torque governs")
    if op.load_solved:
        d, w = _clean(ld["pad_displacement_m"]), _clean(ld["pad_rotation_rad"])
        sc = ld.get("scaled_estimate")
        g = op.details.get("global_solid", {})
        copies = g.get("symmetry_copies")
        return [f"- Load cases ({governs}): under the pure torque at {deg:.4g} deg the study "
                f"gives {_band(pure)}. Under the operating loads in the recommended mounting "
                f"({ld['mounting']}) the 3D submodel study was solved again at the worst "
                f"phase of the beam network ({ld['history']} pad loads, stroke "
                f"{_f(ld['operating_peak_angle_deg'], digits=4)} deg): the output pad moved "
                f"rigidly by ({', '.join(_f(v, 1e6, 4) for v in d)}) um and rotated by "
                f"({', '.join(_f(math.degrees(v), digits=4) for v in w)}) deg, the global "
                f"solid "
                + ("one of its two mirror branches (the motion is its own mirror image)"
                   if copies == 2 else "the whole pivot")
                + f", {g.get('dof')} DOF. Its levels are linear; the geometric "
                f"nonlinearity is the beam network's at that phase, "
                f"{_f(ld['beam_operating_peak_Pa'], 1e-6, 4)} MPa nonlinear over "
                f"{_f(ld['beam_linear_operating_peak_Pa'], 1e-6, 4)} MPa linear under the "
                f"same motion ({ld['beam_model']}), "
                + (f"applied as x {op.nonlinear_scale:.4g}" if op.nonlinear_scale != 1.0
                   else "within 1 %, not applied")
                + f": {_band(op)}."
                + ("" if sc is None else
                   f" The scaled estimate it replaces (the pure-torque study times the beam "
                   f"peaks' ratio, the pad loads' share taken more concentrated at its upper "
                   f"end) read {_f(sc['value_Pa'], 1e-9, 3)} GPa (band "
                   f"{_f(sc['lower_Pa'], 1e-9, 3)}-{_f(sc['upper_Pa'], 1e-9, 3)}).")
                + f" Assumed: {ld['assumption']}."]
    return [f"- Load cases ({governs}): under the pure torque at {deg:.4g} deg the study "
            f"gives {_band(pure)}; under the operating loads in the recommended mounting "
            f"({ld['mounting']}) the beam network's peak is "
            f"{_f(ld['beam_operating_peak_Pa'], 1e-6, 4)} MPa ({ld['history']} pad loads) "
            f"against {_f(ld['beam_pure_torque_peak_Pa'], 1e-6, 4)} MPa under the pure "
            f"torque ({ld['beam_model']}), so the study's value and lower end are scaled "
            f"by {op.load_scale:.4g}, its upper end by {op.upper_load_scale:.4g}: "
            f"{_band(op)}. The pad loads' share of that beam peak is "
            f"{_f(ld['beam_pad_load_share_Pa'], 1e-6, 4)} MPa (its peak less the pure "
            f"torque's at {_f(abs(ld['operating_peak_angle_deg']), digits=3)} deg). "
            f"Assumed: {ld['assumption']}."]


def _clean(v: list[float]) -> list[float]:
    """``v`` with the components below 1e-9 of its largest set to 0 (round-off of a
    symmetric motion, not worth printing as 1e-19 m)."""
    top = max((abs(x) for x in v), default=0.0)
    return [0.0 if abs(x) <= 1e-9 * top else x for x in v]


def _submodel_lines(rep: DesignReport) -> list[str]:
    """How the submodel study chose its fillets, and the plate's bias against it."""
    st = rep.pure_torque_stress
    assert st is not None
    d = st.details
    g = d.get("global_solid", {})
    fillets = d.get("fillets", [])
    top = max((f["global_peak_von_mises_Pa"] for f in fillets), default=0.0)
    rest = d.get("largest_global_peak_not_studied_Pa") or 0.0
    vals = "; ".join(f"({f['centre_m'][0] * 1e3:.3f}, {f['centre_m'][1] * 1e3:.3f}) mm: "
                     f"{_f(f['lower_Pa'], 1e-9, 3)}-{_f(f['upper_Pa'], 1e-9, 3)} GPa"
                     for f in fillets)
    out = [f"- {st.note} The global solid (linear, {g.get('layers')} layer(s), uniform "
           f"{_f(g.get('mesh_size_m'), 1e6, 3)} um mesh, {g.get('dof')} DOF) read "
           f"{_f(g.get('peak_von_mises_Pa'), 1e-9, 3)} GPa; its {len(fillets)} hottest "
           f"fillets within {d.get('screen', 0) * 100:.3g} % of that were submodelled "
           f"(discs of {_f(d.get('disc_radius_m'), 1e6, 3)} um; bands {vals})"
           + (f"; the hottest fillet not studied reads {rest / top - 1:+.1%} against the "
              "hottest in the global solid." if rest > 0 and top > 0 else ".")]
    bias = rep.plate_bias
    if bias is not None:
        out.append(f"- The plate's fillet study, the fast estimate, reads "
                   f"{_f(bias['plate_value_Pa'], 1e-9, 3)} GPa (band "
                   f"{_f(bias['plate_lower_Pa'], 1e-9, 3)}-"
                   f"{_f(bias['plate_upper_Pa'], 1e-9, 3)}) on this design: "
                   f"{bias['bias']:+.1%} against the 3D submodels.")
    return out


def markdown(rep: DesignReport, pictures: Sequence[str] = (), *,
             fields: str | None = None) -> str:
    """Return the report as Markdown (pictures linked by file name).

    ``fields``: the name of the result field file written beside it (``fields.vtu``),
    or None if none was written.
    """
    a, d, s, r = rep.analysis, rep.design, rep.summary, rep.resonance
    m = d.material
    deg = math.degrees(a.max_rotation)
    path = ("geometrically nonlinear path" if a.nonlinear else
            "linear (small rotations: the linear solution's torque and stress scaled to the "
            "angle)")
    lines = [
        f"# Pivot design report: {d.kind} pivot",
        "",
        f"Model: **{a.model}**; output pad turned about the fixed axis (x) to {deg:.4g} deg, "
        f"base pads clamped; {path}. flexure "
        f"{rep.versions.get('flexure', '?')}.",
        "",
        "## Verdict",
        "",
    ]
    lines += [
        f"- Stiffness k_t = **{_f(a.stiffness_linear, 1e6)} uN*m/rad** (linear), torque at "
        f"{deg:.4g} deg = **{_f(a.torque_at_max, 1e6)} uN*m**.",
        *_plate_stiffness(rep),
        *_stress_verdict(rep),
    ]
    sharp = sharp_corners(d)
    if sharp:
        lines.append(f"- **Not verified: {SHARP_CORNERS_NOTE}. Give the design fillets "
                     "(at least the laser spot's radius, min_feature / 2).**")
    if r is not None:
        lines.append(
            f"- In the paper's transmission (m_r = {_f(r.resonant_mass, 1e6)} mg): steady-state "
            f"stroke **+-{_f(r.stroke_amplitude, 180 / math.pi)} deg** at "
            f"**{_f(r.frequency)} Hz** ({r.stability}).")
    lines += ["", "## The paper's claims beside the computed values", "",
              "| claim (Bhushan & Tomlin) | paper | computed | verdict |", "|---|---|---|---|"]
    for c in rep.comparisons:
        lines.append(f"| {c['claim']} | {_f(c['paper'])} {c['unit']} | "
                     f"{_f(c['computed'])} {c['unit'] if c['computed'] is not None else ''} | "
                     f"{c['verdict']} |")
    lines += ["", "## Stiffness and stress", "", "| quantity | value |", "|---|---|"]
    rows = [
        ("linear k_t (fixed axis)", _f(a.stiffness_linear, 1e6, unit="uN*m/rad")),
        ("k_t under a pure torque", _or_reason(
            rep, "stiffness_pure_torque", _f(a.stiffness_pure_torque, 1e6, unit="uN*m/rad"))),
        (f"secant stiffness at {deg:.4g} deg", _f(a.stiffness_secant, 1e6, unit="uN*m/rad")),
        (f"tangent stiffness at {deg:.4g} deg",
         _f(float(a.curve.tangent_stiffness[-1]), 1e6, unit="uN*m/rad")),
        (f"torque at {deg:.4g} deg", _f(a.torque_at_max, 1e6, unit="uN*m")),
        (f"peak von Mises ({a.model} model, this mesh"
         + ("; the Verdict's governing figure is the refinement study's)"
            if rep.stress is not None else ")"), _f(a.peak_von_mises, 1e-9, 4, "GPa")),
        ("at (x, y, z)", ", ".join(f"{v * 1e3:.4g}" for v in a.peak_location) + " mm"),
        ("axis drift under a pure torque",
         _or_reason(rep, "axis_drift", _f(a.axis_drift, 1e6, unit="um"))),
        ("rotary inertia of the pivot", _f(a.rotary_inertia, 1e12, unit="mg*mm^2")),
        ("first modes (with m_r at L)", ", ".join(f"{f:.4g}" for f in a.modes_hz) + " Hz"),
    ]
    lines += [f"| {k} | {v} |" for k, v in rows]
    if a.parasitic_ratios:
        lines += ["", "Off-axis stiffness over k_t (translations times L^2, L = resonant arm):", "",
                  "| direction | at 0 deg | at max |", "|---|---|---|"]
        keys = sorted({k.rsplit("_", 1)[0] for k in a.parasitic_ratios})
        for k in keys:
            lines.append(f"| {k.replace('_', ' ')} | {_f(a.parasitic_ratios.get(k + '_0deg'))} | "
                         f"{_f(a.parasitic_ratios.get(k + '_max'))} |")
    lines += ["", "## Material", "",
              f"{m.name}, {m.temper or 'user defined'}: E = {_f(m.youngs_modulus, 1e-9)} GPa, "
              f"nu = {m.poissons_ratio:.3g}, rho = {m.density:.5g} kg/m^3, yield used "
              f"{_f(m.design_yield_strength, 1e-6)} MPa (lower of tensile and compressive), "
              f"fatigue {_f(m.fatigue_strength, 1e-6, unit='MPa') if m.fatigue_strength else '?'}."
              f" Source: {m.source}.", "",
              "## Design", "", "| parameter | value |", "|---|---|"]
    for k, v in design_to_dict(d)["pivot"].items():
        lines.append(f"| {k} | {v} |")
    w, h = s.footprint * 1e3
    lines += [f"| footprint | {w:.4g} mm x {h:.4g} mm |",
              f"| outline area | {s.outline_area * 1e6:.5g} mm^2 |",
              f"| mass | {s.mass * 1e6:.4g} mg |"]
    if r is not None:
        lines += ["", "## Resonance (paper eq. 1-2)", "",
                  f"Drive z = {_f(getattr(r.solution.parameters, 'z_max', None), 1e3)} mm "
                  "sin(wt); the pivot's "
                  "torque-angle curve is the spring; the amplitude is the periodic steady state "
                  "found by "
                  f"{r.solution.solver.replace('_', ' ')} (residual {r.solution.residual:.2g} "
                  "rad), not a transient.", "",
                  "| quantity | value |", "|---|---|",
                  f"| drive frequency | {_f(r.frequency)} Hz |",
                  f"| small-angle natural frequency | {_f(r.natural_frequency)} Hz |",
                  f"| stroke amplitude (steady state) | +-{_f(r.stroke_amplitude, 180 / math.pi)}"
                  " deg |",
                  f"| resonant mass m_r | {_f(r.resonant_mass, 1e6)} mg |",
                  f"| m_r for +-{_f(r.target_amplitude, 180 / math.pi)} deg at this frequency | "
                  f"{_f(r.mass_for_target, 1e6, unit='mg')} |"]
        if r.extrapolated:
            lines.append("\nThe orbit goes beyond the analysed angle; there the torque curve is "
                         "continued with its end tangent.")
        if r.note:
            lines.append(f"\nNote: {r.note}")
    lines += _operating_text(rep, pictures)
    if rep.models is not None:
        model_rows = rep.models.rows(a)
        first = model_rows[0]
        lines += ["", "## Beam, plate and solid models", "",
                  f"The first row is this report's {first['model']} model "
                  + ("(geometrically nonlinear path)" if first["nonlinear"] else "(linear)")
                  + "; the plate (Reissner-Mindlin, mesh graded "
                  "from a quarter of the fillet radius at the fillets) and solid "
                  "(quadratic tetrahedra, 2 layers, uniform mesh) of the mesh studies are "
                  "linear, their torque and stress scaled "
                  f"to {deg:.4g} deg. Converged k_t and peak stress with their bands "
                  "from the observed order (Roache's GCI; the finest value with a wide band "
                  "where the sizes are not in the asymptotic range; see the Verdict).", "",
                  "| model | k_t (uN*m/rad) | converged k_t | torque at max (uN*m) | "
                  "peak von Mises (GPa) | converged peak | mesh | DOF |",
                  "|---|---|---|---|---|---|---|---|"]
        for row in model_rows:
            lines.append(
                f"| {row['model']} | {_f(row['stiffness_linear_Nm_per_rad'], 1e6)} | "
                f"{_kt_cell(row)} | "
                f"{_f(row['torque_at_max_Nm'], 1e6)} | {_f(row['peak_von_mises_Pa'], 1e-9, 3)} | "
                f"{_stress_cell(row)} | "
                f"{_f(row['mesh_size_m'], 1e6, unit='um') if row['mesh_size_m'] else 'frame'} | "
                f"{row['dof']} |")
        solid = model_rows[-1]
        lines += ["", f"Solid model discretisation error (finest mesh vs. extrapolated): k_t "
                  f"{solid['stiffness_error_estimate']:+.2%}, peak stress "
                  f"{solid['stress_error_estimate']:+.1%}. The beam network cannot see the "
                  "stress concentration at the fillets; the plate and solid peaks sit there. "
                  + ("The stress verdicts take the 3D submodel study of the hot fillets "
                     "(see the Verdict)." if rep.stress is not None
                     and rep.stress.model == SUBMODEL_MODEL else
                     "The stress verdicts take, of the plate's fillet study (fillet "
                     "elements r/2, r/4, r/8) and the solid's study on these meshes, the one "
                     "with the larger upper bound: here the "
                     f"{rep.stress.model if rep.stress else 'none'}'s (see the Verdict).")]
        if sharp:
            lines.append("With sharp corners (fillet_radius = 0) the peak-stress columns do "
                         "not converge: the extrapolated peak is not a value of the design.")
    t = rep.tolerance
    if t is not None:
        tol_text = ", ".join(f"{e.name} +-{_tol(e.name, e.tolerance)}" for e in t.effects)
        lines += ["", "## Manufacturing tolerances", "",
                  f"Tolerances (one standard deviation): {tol_text}. k_t and frequency are "
                  "propagated linearly; the stroke amplitude by Monte Carlo "
                  f"({t.n_samples} samples) for a pivot driven at the nominal frequency with the "
                  "nominal m_r.", "",
                  "| quantity | nominal | spread (1 sigma) |", "|---|---|---|",
                  f"| k_t | {_f(t.stiffness, 1e6)} uN*m/rad | +-{_f(t.stiffness_std, 1e6)} "
                  f"uN*m/rad ({t.stiffness_std / t.stiffness:.1%}) |",
                  f"| natural frequency | {_f(t.frequency)} Hz | +-{_f(t.frequency_std)} Hz |",
                  f"| stroke amplitude | +-{_f(t.amplitude, 180 / math.pi)} deg | mean "
                  f"{_f(t.amplitude_mean, 180 / math.pi)} deg, 5-95 %: "
                  f"{_f(t.amplitude_p05, 180 / math.pi)}-{_f(t.amplitude_p95, 180 / math.pi)} "
                  "deg |", "",
                  "Retune the resonant mass after cutting: `flexure tune --measured-frequency`."]
    if pictures:
        lines += ["", "## Pictures", ""]
        lines += [f"![{p}]({p})" for p in pictures]
    lines += ["", "## Files to cut", "",
              "`pivot.dxf` (mm, layer CUT, true arcs) and `pivot.svg` (mm), drawn 1:1."]
    lines += [*_fields_text(rep, fields), ""]
    return "\n".join(lines)
