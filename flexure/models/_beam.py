"""Beam-network analysis of a pivot: stiffness, torque-angle curve, stress, drift, modes.

The output pad is turned about the design's fixed rotation axis with the
base pads clamped (displacement control: the pad's reference node, on the
axis, gets the prescribed rotation and no translation); the torque is the
reaction moment about the axis.  A second path applies only a torque to the
free output pad, to measure the axis drift and the pure-torque stiffness.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from flexure import fem
from flexure._errors import DesignError
from flexure._progress import Progress, notify
from flexure.design._layout import Layout, layout
from flexure.design._pivots import PivotDesign
from flexure.models._beam_model import BeamModel, build_beam_model, in_plane_normal
from flexure.models._options import AnalysisOptions, BeamModelOptions
from flexure.models._results import PivotAnalysis, StressField, StrokeCurve

__all__ = ["analyze_beam", "beam_peak_stress"]


def _axis_frame(axis: NDArray[np.float64]) -> NDArray[np.float64]:
    """(3, 3) rotation whose columns are the axis, the in-plane normal and their cross product."""
    e1 = in_plane_normal(axis)
    return np.column_stack([axis, e1, np.cross(axis, e1)])


def _local_6x6(k6: NDArray[np.float64], q: NDArray[np.float64]) -> NDArray[np.float64]:
    t = np.zeros((6, 6))
    t[:3, :3] = t[3:, 3:] = q
    return np.asarray(t.T @ k6 @ t)


def _ratios(k_local: NDArray[np.float64], arm: float, suffix: str) -> dict[str, float]:
    """Off-axis stiffness over k_t (translations times arm^2)."""
    kt = k_local[3, 3]
    names = ("axial", "in_plane", "out_of_plane")
    out = {f"translation_{n}_{suffix}": float(k_local[i, i] * arm**2 / kt)
           for i, n in enumerate(names)}
    out[f"rotation_in_plane_{suffix}"] = float(k_local[4, 4] / kt)
    out[f"rotation_out_of_plane_{suffix}"] = float(k_local[5, 5] / kt)
    return out


def _output_pad_inertia(design: PivotDesign, lay: Layout) -> float:
    """Rotary inertia of the output pad about the x axis, kg m^2 (rectangles minus holes)."""
    rho, t = design.material.density, design.thickness
    total = 0.0
    for poly in lay.regions["output"]:
        (x0, y0), (x1, y1) = poly.min(axis=0), poly.max(axis=0)
        area = (x1 - x0) * (y1 - y0)
        total += (x1 - x0) * (y1**3 - y0**3) / 3 + area * t**2 / 12
        for centre, r in lay.holes:
            if x0 < centre[0] < x1 and y0 < centre[1] < y1:
                a = math.pi * r**2
                total -= a * (centre[1] ** 2 + r**2 / 4) + a * t**2 / 12
    return rho * t * total


def _rayleigh_inertia(bm: BeamModel, unit_rotation: fem.FrameResult) -> float:
    """Effective rotary inertia of the flexible members, kg m^2.

    Rayleigh's estimate with the static shape of a unit rotation: lumped
    element masses (half per node) times the squared nodal translations.
    """
    m = bm.model
    el = m.elements
    mass = m.rho * m.props["A"] * m.lengths
    nodal = np.zeros(m.n_nodes)
    np.add.at(nodal, el[:, 0], mass / 2)
    np.add.at(nodal, el[:, 1], mass / 2)
    u = unit_rotation.displacements[:, :3]
    return float(np.sum(nodal * np.sum(u**2, axis=1)))


def analyze_beam(design: PivotDesign, options: AnalysisOptions | None = None,
                 model_options: BeamModelOptions | None = None, *,
                 progress: Progress | None = None) -> PivotAnalysis:
    """Analyse a pivot with the beam-network model.

    Parameters
    ----------
    design : PivotDesign
    options : AnalysisOptions, optional
    model_options : BeamModelOptions, optional
    progress : Progress, optional
        Stage ``"beam model"``, counting the nonlinear path, the pure-torque path
        (``drift``) and the modes (``n_modes``).

    Returns
    -------
    PivotAnalysis

    Raises
    ------
    fem.ConvergenceError
        The nonlinear path to ``max_rotation`` did not converge.  (A pure-torque path
        that does not converge leaves ``axis_drift`` None, with the reason in
        :attr:`PivotAnalysis.not_computed`.)
    """
    opt = options or AnalysisOptions()
    mopt = model_options or BeamModelOptions()
    n_parts = 1 + bool(opt.drift) + bool(opt.n_modes)
    notify(progress, "beam model", 0, n_parts)
    lay = layout(design)  # once per analysis
    bm = build_beam_model(design, mopt, mass_arm=opt.resonant_arm, lay=lay)
    m, out = bm.model, bm.output_node
    a = bm.axis_direction
    rot = np.concatenate([np.zeros(3), a])

    # Linear stiffness about the fixed axis (unit rotation; linear analysis).
    fixed_axis = bm.clamped_loads(prescribed={out: rot})
    lin = fem.solve_frame(m, fixed_axis)
    k_lin = float(lin.reactions[out, 3:] @ a)

    # Nonlinear path to max_rotation.
    loads = bm.clamped_loads(prescribed={out: rot * opt.max_rotation})
    factors = np.linspace(0.0, 1.0, opt.n_steps + 1)[1:]
    path = fem.solve_frame_nonlinear(m, loads, factors, options=opt.newton)
    angles = np.concatenate([[0.0], factors * opt.max_rotation])
    torques = np.concatenate([[0.0], path.reactions[:, out, 3:] @ a])
    q = _axis_frame(a)
    k0 = _local_6x6(fem.frame_condensed_stiffness(m, loads, out), q)
    pad = [k0]
    for state in path.steps:
        pad.append(_local_6x6(fem.frame_condensed_stiffness(m, loads, out, state), q))
    kmax = pad[-1]
    notify(progress, "beam model", 1, n_parts)
    tangents = [k[3, 3] for k in pad]
    secant = np.concatenate([[k_lin], torques[1:] / angles[1:]])
    stress0 = fem.frame_stresses(m, lin, opt.stress_stations)  # unit rotation, scales linearly
    stresses = [fem.frame_stresses(m, s, opt.stress_stations) for s in path.steps]
    peaks = np.array([0.0] + [s.peak_value for s in stresses])
    i_peak = int(np.argmax(peaks))
    worst = stresses[i_peak - 1] if i_peak > 0 else stress0
    e0, e1 = m.elements[worst.peak_element]
    peak_location = m.nodes[e0] + worst.peak_xi * (m.nodes[e1] - m.nodes[e0])
    peak = float(peaks[i_peak])
    mat = design.material
    ys, fs = mat.design_yield_strength, mat.fatigue_strength
    curve = StrokeCurve(
        angles=angles, torques=torques, tangent_stiffness=np.array(tangents),
        secant_stiffness=secant, peak_von_mises=peaks,
        strain_energy=np.concatenate([[0.0], path.strain_energy]),
        pad_stiffness=np.array(pad),
    )
    details: dict[str, object] = {
        "elements_per_beam": mopt.elements_per_beam,
        "elements_per_connector": mopt.elements_per_connector,
        "rigid_connectors": mopt.rigid_connectors,
        "shear_deformation": mopt.shear_deformation,
        "n_nodes": m.n_nodes,
        "n_elements": len(m.elements),
        "newton_iterations": int(sum(s.iterations for s in path.steps)),
        "peak_section_point": worst.peak_point,
        "stress_per_rad_linear_Pa": float(stress0.peak_value),
    }

    # Pure torque on the free output pad: stiffness and axis drift.
    k_pure: float | None = None
    drift: float | None = None
    not_computed: dict[str, str] = {}
    if opt.drift:
        torque_only = bm.clamped_loads(forces={out: rot})
        lin_t = fem.solve_frame(m, torque_only)
        k_pure = float(1.0 / (lin_t.displacements[out, 3:] @ a))
        t_max = torques[-1]
        try:
            tpath = fem.solve_frame_nonlinear(
                m, bm.clamped_loads(forces={out: rot * t_max}), factors, options=opt.newton)
        except fem.ConvergenceError as exc:
            # The stroke converged; only the drift is missing: the result says so (the
            # report prints "not computed: <reason>") instead of a number.
            not_computed["axis_drift"] = f"pure-torque path did not converge: {exc}"
        else:
            moved = tpath.positions[:, out, :] - m.nodes[out]
            drift = float(np.max(np.linalg.norm(moved, axis=1)))
            # Unwrapped rotation about the axis: sum of the step increments.
            r_prev, turned = np.eye(3), 0.0
            for state in tpath.steps:
                r = state.rotations[out]
                turned += float(fem.matrix_to_rotvec(r @ r_prev.T) @ a)
                r_prev = r
            details["pure_torque_rotation_at_max_deg"] = math.degrees(turned)
        notify(progress, "beam model", 2, n_parts)

    # Rotary inertia of the spring and modes with the resonant mass at L.
    i_pad = _output_pad_inertia(design, lay)
    i_spring = _rayleigh_inertia(bm, lin) + i_pad
    modes: tuple[float, ...] = ()
    if opt.n_modes:
        pad_inertia = i_pad * np.outer(a, a)
        fm = fem.frame_modes(
            m, bm.clamped_loads(), opt.n_modes,
            point_masses=[fem.FramePointMass(bm.mass_node, opt.resonant_mass),
                          fem.FramePointMass(out, 1e-30, pad_inertia)])
        modes = tuple(float(f) for f in fm.frequencies)
        # The stroke mode moves the resonant mass along the stroke (a x r):
        # largest share of the mass-normalised kinetic energy there.
        tangential = np.cross(a, m.nodes[bm.mass_node] - m.nodes[out])
        tangential /= np.linalg.norm(tangential)
        share = opt.resonant_mass * (fm.modes[:, bm.mass_node, :3] @ tangential) ** 2
        details["stroke_mode_index"] = int(np.argmax(share))
        details["stroke_mode_Hz"] = modes[int(np.argmax(share))]
        notify(progress, "beam model", n_parts, n_parts)
    details["rotary_inertia_kg_m2"] = i_spring
    details["output_pad_inertia_kg_m2"] = i_pad

    field_at_max = StressField(
        angle=opt.max_rotation,
        values=np.asarray(stresses[-1].element_max, dtype=float),
        segments=m.nodes[m.elements],
    )
    return PivotAnalysis(
        design=design,
        model="beam",
        stress_field=field_at_max,
        max_rotation=opt.max_rotation,
        stiffness_linear=k_lin,
        curve=curve,
        peak_von_mises=peak,
        peak_location=peak_location,
        peak_angle=float(angles[i_peak]),
        yield_safety_factor=None if ys is None or peak == 0 else ys / peak,
        fatigue_safety_factor=None if fs is None or peak == 0 else fs / peak,
        nonlinear=True,  # the co-rotational path to max_rotation
        stiffness_pure_torque=k_pure,
        axis_drift=drift,
        pad_stiffness=k0,
        parasitic_ratios={**_ratios(k0, opt.resonant_arm, "0deg"),
                          **_ratios(kmax, opt.resonant_arm, "max")},
        modes_hz=modes,
        rotary_inertia=i_spring,
        details=details,
        not_computed=not_computed,
    )


#: Newton tolerances of :func:`beam_peak_stress`'s one increment: its peak then agrees
#: with :func:`analyze_beam`'s 12-step path to 1e-13 on the paper's pivot (4 and 16
#: elements per beam; 6e-11 at the default 1e-9).
PEAK_TOLERANCE = 1e-11


def beam_peak_stress(design: PivotDesign, angle: float,
                     model_options: BeamModelOptions | None = None,
                     options: AnalysisOptions | None = None) -> float:
    """Peak von Mises stress, Pa, of the beam network with its output pad turned to
    ``angle`` about the axis (the stroke of :func:`analyze_beam`, no other load).

    Solved in one increment from the unloaded state (Newton halves it if it does not
    converge) to tolerances :data:`PEAK_TOLERANCE`: the equilibrium :func:`analyze_beam`
    reaches at that angle along its ``n_steps`` increments, in a fifth of its time
    (it also computes the curve, the stiffnesses and the stresses at every step).  The
    report takes its beam network's discretisation levels so, at the angle of the
    analysis's peak.

    Parameters
    ----------
    design : PivotDesign
    angle : float, rad
    model_options : BeamModelOptions, optional
    options : AnalysisOptions, optional
        Its ``stress_stations``, ``resonant_arm`` (the model's mass node) and ``newton``
        (with the tolerances above).

    Where that increment does not converge (a residual floor above those tolerances),
    the path of :func:`analyze_beam` is solved instead: ``n_steps`` increments at the
    options' own tolerances.

    Raises
    ------
    fem.ConvergenceError
        That path did not converge either.
    """
    opt = options or AnalysisOptions()
    if not (isinstance(angle, (int, float)) and not isinstance(angle, bool)
            and math.isfinite(angle)):
        raise DesignError(f"angle = {angle!r} must be a finite number of rad", field="angle")
    bm = build_beam_model(design, model_options or BeamModelOptions(),
                          mass_arm=opt.resonant_arm)
    rot = np.concatenate([np.zeros(3), bm.axis_direction]) * float(angle)
    loads = bm.clamped_loads(prescribed={bm.output_node: rot})
    newton = replace(opt.newton, force_tol=min(opt.newton.force_tol, PEAK_TOLERANCE),
                     disp_tol=min(opt.newton.disp_tol, PEAK_TOLERANCE))
    try:
        state = fem.solve_frame_nonlinear(bm.model, loads, [1.0], options=newton).final
    except fem.ConvergenceError:  # a residual floor above those: the analysis's own path
        factors = np.linspace(0.0, 1.0, opt.n_steps + 1)[1:]
        state = fem.solve_frame_nonlinear(bm.model, loads, factors, options=opt.newton).final
    return float(fem.frame_stresses(bm.model, state, opt.stress_stations).peak_value)

