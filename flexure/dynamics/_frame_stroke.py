"""The stroke transmission as built: the pivot's beam network in time (issue 12, item 4).

Model
-----
The co-rotational beam network of the pivot (:func:`~flexure.models.build_beam_model`)
with

* the resonant mass m_r as a point mass (optional rotary inertia about its centre) rigidly
  attached to the output pad at ``L ê_r0`` from the pad's reference point on the axis;
* the wing as a dashpot b at ``L_w ê_r0`` on the pad, acting along the wing normal
  ``n = R ê_d`` (turning with the pad; ê_θ at every angle for rotation about the axis),
  against the absolute velocity of that point -- paper eq. 1's damping torque
  ``-b L_w² θ̇ - b L_w ż cos θ`` for an ideal hinge;
* the base pads (clamped at their reference nodes) driven together by
  ``z(t) = z_max sin ωt`` along the mounting's drive direction ê_d
  (:func:`~flexure.dynamics.mounting_directions`: pivot frame x = axis, y in the sheet,
  z normal);
* the beams' own consistent mass (material density), and the output pad's rotary
  inertia about the axis when given.

It is integrated from θ = 0 with everything moving with the base (no strain, velocity
``ż(0) ê_d``) by :class:`flexure.fem.FrameTransient` (generalized-α,
Chung & Hulbert 1993; fixed step ``T / steps_per_cycle``) cycle by cycle until the periodic
steady state: the stroke amplitude of two consecutive cycles differs by less than
``tolerance`` (relative). The amplitude of a cycle is ``max |θ|`` of the trigonometric
interpolant of its samples (64 times oversampled), with θ the angle of the arm
``ê_r = R ê_r0`` about the axis, ``atan2(ê_r·ê_d, ê_r·ê_r0)`` (eq. 1's sign).

Compared with eq. 1 (:func:`~flexure.dynamics.steady_state`) for the *same* ``params``
(the pivot's torque curve T(θ), m_r, L, L_w, b, the drive frequency), the relative
difference of the amplitudes is the error of the ideal-pivot assumption.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexure import fem
from flexure._errors import DesignError
from flexure._validate import check_choice, check_int
from flexure.dynamics._loads import MOUNTINGS, mounting_directions
from flexure.dynamics._options import check_positive
from flexure.dynamics._stroke import StrokeParameters
from flexure.models._beam_model import BeamModel

if TYPE_CHECKING:
    from flexure.design._pivots import PivotDesign
    from flexure.dynamics._resonance import ResonanceOptions
    from flexure.models._options import BeamModelOptions

__all__ = ["FramePeak", "FrameStroke", "FrameStrokeOptions", "frame_peak", "frame_peak_response",
           "frame_stroke", "frame_stroke_response", "parabola_vertex"]

_F = NDArray[np.float64]


@dataclass(frozen=True)
class FrameStrokeOptions:
    """Settings of :func:`frame_stroke_response`.

    Parameters
    ----------
    steps_per_cycle : int
        Time step ``h = T / steps_per_cycle`` (default 100; the amplitude converges as h²).
    tolerance : float
        Steady state when the relative change of the amplitude between two consecutive
        cycles is below this (default 1e-4).
    max_cycles : int
        :class:`fem.ConvergenceError` when the criterion still fails after this many.
    min_cycles : int
        Cycles always run (the start transient).
    spectral_radius : float
        ρ∞ of the generalized-α scheme (default 0.9).
    stress_samples : int
        Phases of the final cycle at which the von Mises stress is evaluated (0: none;
        needs rectangular sections).
    mass_inertia : float
        Rotary inertia of m_r about its own centre and the axis direction, kg·m²
        (0: a point mass).
    """

    steps_per_cycle: int = 100
    tolerance: float = 1e-4
    max_cycles: int = 80
    min_cycles: int = 3
    spectral_radius: float = 0.9
    stress_samples: int = 20
    mass_inertia: float = 0.0

    def __post_init__(self) -> None:
        check_int("steps_per_cycle", self.steps_per_cycle, minimum=8, maximum=100_000)
        check_int("max_cycles", self.max_cycles, minimum=2, maximum=100_000)
        check_int("min_cycles", self.min_cycles, minimum=2, maximum=self.max_cycles)
        check_int("stress_samples", self.stress_samples, minimum=0,
                  maximum=self.steps_per_cycle)
        check_positive(self.tolerance, "tolerance", "")
        check_positive(self.mass_inertia, "mass_inertia", "kg*m^2", allow_zero=True)
        if not 0.0 <= self.spectral_radius <= 1.0:
            raise DesignError(f"spectral_radius = {self.spectral_radius!r} is outside [0, 1]",
                              field="spectral_radius")


@dataclass(frozen=True, eq=False)
class FrameStroke:
    """Periodic steady state of the transmission as built (SI, pivot frame).

    Attributes
    ----------
    model : str
        ``"frame"``.
    mounting : str
    frequency : float, Hz
        Drive frequency.
    time_step : float, s
    steps_per_cycle : int
    cycles : int
        Cycles integrated until the steady-state criterion held.
    amplitude_change : float
        Relative change of the amplitude over the last cycle (< the tolerance).
    time : (N,) float, s
        Sample times of the final cycle (relative to its start, 0 excluded, T included).
    angle : (N,) float, rad
        Stroke angle θ of the arm about the axis.
    stroke_amplitude : float, rad
        max |θ| of the final cycle (trigonometric interpolant).
    axis_orbit : (N, 3) float, m
        Displacement of the pad's reference point (on the axis) relative to the moving
        base, ``x - X - z(t) ê_d``.
    peak_wander : float, m
        max |axis_orbit|.
    peak_von_mises : float or None, Pa
        Largest von Mises stress at the ``stress_samples`` phases of the final cycle
        (None when ``stress_samples`` is 0).
    stress_time : (k,) float, s
        Those phases; ``stress_peaks`` (k,) float, Pa, the peak at each.
    input_work, dissipated_work : float, J
        Work of the base reactions and of the wing dashpot over the final cycle
        (rectangle rule on the samples: exact for trigonometric polynomials).
    ideal_amplitude : float or None, rad
        Eq. 1's steady amplitude for the same parameters, when computed.
    ideal_amplitude_error : float or None
        ``ideal_amplitude / stroke_amplitude - 1``: how far the ideal-pivot amplitude is
        off the frame model's.
    newton_iterations : float
        Mean Newton iterations per step over the run.
    wall_time : float, s
        Wall-clock time of the integration (stresses included), for benchmarks.
    """

    model: str
    mounting: str
    frequency: float
    time_step: float
    steps_per_cycle: int
    cycles: int
    amplitude_change: float
    time: _F
    angle: _F
    stroke_amplitude: float
    axis_orbit: _F
    peak_wander: float
    peak_von_mises: float | None
    stress_time: _F
    stress_peaks: _F
    input_work: float
    dissipated_work: float
    ideal_amplitude: float | None
    ideal_amplitude_error: float | None
    newton_iterations: float
    wall_time: float


def _amplitude(theta: _F) -> float:
    """max |θ| of the trigonometric interpolant of one period of samples."""
    n = theta.size
    fine = np.fft.irfft(np.fft.rfft(theta), 64 * n) * 64
    return float(np.max(np.abs(fine)))


def _with_arm_nodes(bm: BeamModel, points: list[_F]) -> tuple[fem.FrameModel, list[int]]:
    """The beam network with extra nodes rigidly attached to the output pad."""
    m = bm.model
    out = bm.output_node
    nodes = np.vstack([m.nodes, *points])
    new = list(range(m.n_nodes, m.n_nodes + len(points)))
    bodies = [list(b) for b in m.rigid_bodies]
    for b in bodies:
        if b and b[0] == out:
            b.extend(new)
            break
    else:
        bodies.append([out, *new])
    model = fem.FrameModel(
        nodes=nodes, elements=m.elements, sections=m.sections, E=m.E, G=m.G, rho=m.rho,
        orientation=m.orientation, shear_deformation=m.shear_deformation,
        rigid_links=m.rigid_links, rigid_bodies=bodies, local_strain=m.local_strain,
    )
    return model, new


def frame_stroke_response(bm: BeamModel, params: StrokeParameters,
                          mounting: str = "drive-normal",
                          options: FrameStrokeOptions | None = None, *,
                          pad_inertia: float = 0.0,
                          ideal_amplitude: float | None = None) -> FrameStroke:
    """Periodic steady state of the beam network in the transmission (module docstring).

    Parameters
    ----------
    bm : BeamModel
        The pivot's beam network (axis along x through ``bm.output_node``).
    params : StrokeParameters
        z_max, m_r, L, L_w, b and the drive frequency (its ``stiffness`` is not used: the
        beam network is the spring).
    mounting : {"drive-normal", "drive-in-plane"}
    options : FrameStrokeOptions, optional
    pad_inertia : float, kg·m²
        Rotary inertia of the output pad about the axis (the frame model's pads are
        massless rigid bodies).
    ideal_amplitude : float, optional, rad
        Eq. 1's amplitude to compare with.

    Raises
    ------
    fem.ConvergenceError
        A time step did not converge, or no steady state within ``max_cycles``.
    DesignError
        Bad inputs or an axis not along x.
    """
    opt = options or FrameStrokeOptions()
    check_choice("mounting", mounting, MOUNTINGS)
    check_positive(pad_inertia, "pad_inertia", "kg*m^2", allow_zero=True)
    if not np.allclose(bm.axis_direction, [1.0, 0.0, 0.0], atol=1e-12):
        raise DesignError("the frame stroke model needs the rotation axis along x",
                          field="design")
    er0, ed = mounting_directions(mounting)
    axis = np.array([1.0, 0.0, 0.0])
    x_out = bm.model.nodes[bm.output_node]
    model, (mass_node, wing_node) = _with_arm_nodes(
        bm, [x_out + params.arm * er0, x_out + params.wing_arm * er0])
    n = model.n_nodes
    drive = np.zeros(6)
    drive[:3] = params.z_max * ed
    loads = fem.FrameLoadCase.create(
        n, clamped=bm.base_nodes.tolist(),
        prescribed={int(i): drive for i in bm.base_nodes})
    f = params.drive_frequency
    omega = 2.0 * math.pi * f
    period = 1.0 / f
    nstep = opt.steps_per_cycle
    h = period / nstep
    jm = opt.mass_inertia * np.outer(axis, axis)
    masses = [fem.FramePointMass(mass_node, params.mass, jm)]
    if pad_inertia > 0.0:
        masses.append(fem.FramePointMass(bm.output_node, 0.0, pad_inertia * np.outer(axis, axis)))
    dashpot = fem.FrameDashpot(wing_node, params.damping_coefficient, ed, body_fixed=True)
    tr = fem.FrameTransient(model, loads, fem.TransientOptions(
        time_step=h, spectral_radius=opt.spectral_radius), motion=fem.sine_history(1.0, omega),
        point_masses=masses, dashpots=[dashpot],
        initial_velocity=np.tile(np.r_[params.z_max * omega * ed, np.zeros(3)], (n, 1)))
    clock = time.perf_counter()
    every = max(1, nstep // opt.stress_samples) if opt.stress_samples else 0
    out = bm.output_node
    prev = math.nan
    total_iters = 0
    for cycle in range(1, opt.max_cycles + 1):
        th = np.empty(nstep)
        orbit = np.empty((nstep, 3))
        p_in = np.empty(nstep)
        p_d = np.empty(nstep)
        states: list[tuple[float, fem.FrameState]] = []
        t_start = tr.time
        for k in range(nstep):
            tr.step()
            total_iters += tr.iterations
            er = tr.rotations[out] @ er0
            th[k] = math.atan2(float(er @ ed), float(er @ er0))
            z = params.z_max * math.sin(omega * tr.time)
            orbit[k] = tr.positions[out] - x_out - z * ed
            p_in[k] = tr.support_power()
            p_d[k] = tr.dissipated_power()
            if every and (k + 1) % every == 0:
                states.append((tr.time - t_start, tr.state()))
        amp = _amplitude(th)
        change = abs(amp - prev) / amp if amp > 0 else math.inf
        prev = amp
        if cycle >= opt.min_cycles and change < opt.tolerance:
            break
    else:
        raise fem.ConvergenceError(
            f"no periodic steady state after {opt.max_cycles} cycles: the amplitude still "
            f"changed by {change:.3g} (relative) over the last cycle (tolerance "
            f"{opt.tolerance:g})")
    peaks = np.array([fem.frame_stresses(model, s, 3).peak_value for _, s in states])
    wander = np.linalg.norm(orbit, axis=1)
    err = None if ideal_amplitude is None else float(ideal_amplitude / amp - 1.0)
    return FrameStroke(
        model="frame", mounting=mounting, frequency=f, time_step=h, steps_per_cycle=nstep,
        cycles=cycle, amplitude_change=change, time=np.arange(1, nstep + 1, dtype=float) * h,
        angle=th,
        stroke_amplitude=amp, axis_orbit=orbit, peak_wander=float(np.max(wander)),
        peak_von_mises=float(np.max(peaks)) if peaks.size else None,
        stress_time=np.array([t for t, _ in states]),
        stress_peaks=peaks, input_work=float(np.sum(p_in) * h),
        dissipated_work=float(np.sum(p_d) * h), ideal_amplitude=ideal_amplitude,
        ideal_amplitude_error=err, newton_iterations=total_iters / (cycle * nstep),
        wall_time=time.perf_counter() - clock,
    )


@dataclass(frozen=True, eq=False)
class FramePeak:
    """Frequency of peak response of the frame model, from a few drive frequencies.

    Attributes
    ----------
    frequencies : (k,) float, Hz
        Drive frequencies run (m_r, b and z_max held).
    amplitudes : (k,) float, rad
        Steady stroke amplitude at each (:func:`frame_stroke_response`).
    peak_frequency : float, Hz
        Vertex of the parabola through the largest amplitude and its two neighbours
        (an estimate: its error is of the order of the asymmetry of the peak over the
        sampled interval).
    peak_amplitude : float, rad
        The parabola's value there.
    ideal_frequency, ideal_amplitude : float or None
        Eq. 1's resonance peak (:func:`~flexure.dynamics.resonant_frequency`), when given.
    runs : tuple of FrameStroke
    """

    frequencies: _F
    amplitudes: _F
    peak_frequency: float
    peak_amplitude: float
    ideal_frequency: float | None
    ideal_amplitude: float | None
    runs: tuple[FrameStroke, ...]


def parabola_vertex(x: _F, y: _F) -> tuple[float, float]:
    """Vertex ``(x, y)`` of the parabola through three points ``x`` (3,), ``y`` (3,)."""
    a, b, c = np.polyfit(np.asarray(x, dtype=float), np.asarray(y, dtype=float), 2)
    if not a < 0.0:
        raise fem.ConvergenceError("the three amplitudes around the largest one are not "
                                   "concave: no peak estimate")
    xv = -b / (2.0 * a)
    return float(xv), float(c - b * b / (4.0 * a))


def frame_peak_response(bm: BeamModel, params: StrokeParameters, frequencies: ArrayLike,
                        mounting: str = "drive-normal",
                        options: FrameStrokeOptions | None = None, *,
                        pad_inertia: float = 0.0, ideal: tuple[float, float] | None = None
                        ) -> FramePeak:
    """Steady amplitude at each drive frequency and the frequency of the peak response.

    Parameters
    ----------
    bm, params, mounting, options, pad_inertia
        As :func:`frame_stroke_response`; ``params`` is driven at each of ``frequencies``
        with its damping b held (:meth:`StrokeParameters.with_frequency`).
    frequencies : (k,) float, Hz, k >= 3, increasing
    ideal : (frequency Hz, amplitude rad), optional
        Eq. 1's resonance peak, kept in the result.

    Raises
    ------
    fem.ConvergenceError
        A run did not reach its steady state, or the largest amplitude is at an end of
        ``frequencies`` (widen the range).
    """
    f = np.asarray(frequencies, dtype=float)
    if f.ndim != 1 or f.size < 3 or not np.all(np.diff(f) > 0) or not np.all(f > 0):
        raise DesignError("frequencies must be >= 3 increasing positive values in Hz",
                          field="frequencies")
    runs = tuple(frame_stroke_response(bm, params.with_frequency(float(fi)), mounting, options,
                                       pad_inertia=pad_inertia) for fi in f)
    amps = np.array([r.stroke_amplitude for r in runs])
    k = int(np.argmax(amps))
    if k in (0, f.size - 1):
        raise fem.ConvergenceError(
            f"largest amplitude at the end of the range ({f[k]:.6g} Hz): widen frequencies")
    fv, av = parabola_vertex(f[k - 1:k + 2], amps[k - 1:k + 2])
    return FramePeak(frequencies=f, amplitudes=amps, peak_frequency=fv, peak_amplitude=av,
                     ideal_frequency=None if ideal is None else float(ideal[0]),
                     ideal_amplitude=None if ideal is None else float(ideal[1]), runs=runs)


def _pivot_setup(design: PivotDesign, resonance_options: ResonanceOptions | None,
                 model_options: BeamModelOptions | None
                 ) -> tuple[BeamModel, StrokeParameters, float, float]:
    """(beam model, eq. 1 parameters, output-pad inertia, eq. 1's amplitude) of a pivot."""
    from dataclasses import replace

    from flexure.dynamics._resonance import ResonanceOptions, resonance, torque_curve
    from flexure.models._beam import analyze_beam
    from flexure.models._beam_model import build_beam_model
    from flexure.models._options import AnalysisOptions, BeamModelOptions

    ropt = replace(resonance_options or ResonanceOptions(), target_amplitude=None)
    mopt = model_options or BeamModelOptions(elements_per_beam=4)
    analysis = analyze_beam(design, AnalysisOptions(resonant_arm=ropt.arm, n_modes=0,
                                                    drift=False), mopt)
    summary = resonance(analysis, ropt)
    extra = (analysis.rotary_inertia or 0.0) if ropt.include_pivot_inertia else 0.0
    params = StrokeParameters(z_max=ropt.z_max, mass=summary.resonant_mass, arm=ropt.arm,
                              stiffness=torque_curve(analysis), wing_arm=ropt.wing_arm,
                              frequency=summary.frequency, extra_inertia=extra)
    # b from eq. 2 at the natural frequency, as resonance() has it.
    params = replace(params, damping=replace(params, frequency=None).damping_coefficient)
    bm = build_beam_model(design, mopt, mass_arm=ropt.arm)
    pad = float(analysis.details.get("output_pad_inertia_kg_m2", 0.0))
    return bm, params, pad, summary.stroke_amplitude


def frame_stroke(design: PivotDesign, mounting: str = "drive-normal",
                 options: FrameStrokeOptions | None = None, *,
                 resonance_options: ResonanceOptions | None = None,
                 model_options: BeamModelOptions | None = None) -> FrameStroke:
    """The pivot in the paper's transmission, as built, side by side with eq. 1.

    The pivot is analysed with its beam network (:func:`~flexure.models.analyze_beam`,
    ``model_options``, default 4 elements per beam); :func:`~flexure.dynamics.resonance`
    gives eq. 1's steady state with that analysis' T(θ), m_r, the drive frequency (the
    natural frequency with the pivot's inertia by default) and b (paper eq. 2). The same
    parameters drive :func:`frame_stroke_response` on the same beam network, with the
    output pad's rotary inertia added (its beams carry their consistent mass; eq. 1 gets
    the analysis' Rayleigh estimate of both, ``PivotAnalysis.rotary_inertia``).

    Parameters
    ----------
    design : PivotDesign
    mounting : {"drive-normal", "drive-in-plane"}
    options : FrameStrokeOptions, optional
    resonance_options : ResonanceOptions, optional
        ``target_amplitude`` is ignored (no retuning).
    model_options : BeamModelOptions, optional

    Returns
    -------
    FrameStroke
        With ``ideal_amplitude`` and ``ideal_amplitude_error`` filled in.
    """
    bm, params, pad, ideal = _pivot_setup(design, resonance_options, model_options)
    return frame_stroke_response(bm, params, mounting, options, pad_inertia=pad,
                                 ideal_amplitude=ideal)


def frame_peak(design: PivotDesign, mounting: str = "drive-normal",
               ratios: ArrayLike = (0.94, 0.97, 1.0, 1.03), options: FrameStrokeOptions
               | None = None, *, resonance_options: ResonanceOptions | None = None,
               model_options: BeamModelOptions | None = None) -> FramePeak:
    """Frequency of peak response of the pivot as built, beside eq. 1's resonance peak.

    The set-up of :func:`frame_stroke`; the drive frequency is swept over ``ratios`` times
    eq. 1's drive frequency (m_r and b held) and eq. 1's own peak is found by continuation
    (:func:`~flexure.dynamics.resonant_frequency`) with the same parameters.
    """
    from flexure.dynamics._continuation import resonant_frequency

    bm, params, pad, _ = _pivot_setup(design, resonance_options, model_options)
    peak = resonant_frequency(params)
    f = params.drive_frequency * np.asarray(ratios, dtype=float)
    return frame_peak_response(bm, params, f, mounting, options, pad_inertia=pad,
                               ideal=(peak.frequency, peak.amplitude))
