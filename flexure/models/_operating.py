"""Quasi-static check of a pivot under its operating loads (beam-network model).

At each phase of a load history -- the rotation θ of the output pad and the
force F (3,) and moment M (3,) the resonant mass and the wing exert on it
(:func:`flexure.dynamics.operating_loads`) -- the co-rotational beam network
of the pivot (:func:`~flexure.models.build_beam_model`, base pads clamped) is
solved from the undeformed state with:

* the pad's rotation about the axis **prescribed**: the spin component about
  the axis (global x, the axis of every layout) follows θ along the path
  (:class:`fem.FrameLoadCase`: exact for a rotation about a fixed axis; the
  achieved angle of the pad's in-plane normal about the axis is returned as
  :attr:`OperatingResponse.angle_error`);
* the five other pad DOFs **free and loaded**: F (dead load, global axes) at
  the pad's reference point on the axis and the moment components M_y, M_z.

M_x is not applied: the prescribed rotation replaces it, and the moment that
holds it is returned (:attr:`OperatingResponse.axis_torque`, to compare with
the spring torque T(θ) of eq. 1, which the applied M_x equals).  Each phase is
an elastic equilibrium of dead loads, so it does not depend on the history
(quasi-static: the pivot's own inertia and the dynamic feedback of its
compliance on the loads are left out).

The phases are solved independently, each in ``ceil(|θ| / max_step)`` equal
load steps (rotation and loads scaled together).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexure import fem
from flexure._errors import DesignError
from flexure._progress import Progress, notify
from flexure._validate import check_int
from flexure.design._pivots import PivotDesign
from flexure.models._beam_model import BeamModel, build_beam_model
from flexure.models._options import BeamModelOptions

__all__ = ["OperatingCheckOptions", "OperatingResponse", "operating_response",
           "phase_peak_stress"]

_F = NDArray[np.float64]


@dataclass(frozen=True)
class OperatingCheckOptions:
    """Settings of :func:`operating_response`.

    Parameters
    ----------
    phases : int or None
        Number of phases, picked evenly from the given history (None: every one).
    max_step : float, rad
        Largest rotation per load step on the way to a phase (default 15°).
    unloaded : bool
        Also solve each phase with zero pad loads (the rotation alone), to split the
        wander into the kinematic drift and the part due to the loads (twice the cost).
    stress_stations : int
        Stress stations per element (``fem.frame_stresses``).
    newton : fem.FrameNewtonOptions
    """

    phases: int | None = 32
    max_step: float = math.radians(15.0)
    unloaded: bool = True
    stress_stations: int = 3
    newton: fem.FrameNewtonOptions = field(default_factory=fem.FrameNewtonOptions)

    def __post_init__(self) -> None:
        if self.phases is not None:
            check_int("phases", self.phases, minimum=1, maximum=100_000)
        if (isinstance(self.max_step, bool) or not isinstance(self.max_step, (int, float))
                or not 0.0 < self.max_step <= math.pi / 2):
            raise DesignError(f"max_step = {self.max_step!r} rad is outside (0, pi/2]",
                              field="max_step")
        check_int("stress_stations", self.stress_stations, minimum=2, maximum=50)
        if not isinstance(self.unloaded, bool):
            raise DesignError(f"unloaded = {self.unloaded!r} must be True or False",
                              field="unloaded")


@dataclass(frozen=True, eq=False)
class OperatingResponse:
    """The pivot's beam network at each phase of an operating-load history (SI, pivot frame).

    Pivot frame: x = rotation axis, y in the sheet, z = sheet normal; the pad's
    reference point lies on the axis.

    Attributes
    ----------
    model : str
        ``"beam"`` (co-rotational beam network).
    mesh : dict
        ``elements_per_beam``, ``n_elements``, ``n_nodes`` of the beam network.
    index : (k,) int
        Indices of the phases used in the given history.
    time : (k,) float, s, or None
    angle : (k,) float, rad
        Prescribed rotation of the pad about the axis.
    force, moment : (k, 3) float, N and N·m
        The given loads (``moment[:, 0]`` is replaced by the prescribed rotation).
    pad_displacement : (k, 3) float, m
        Displacement of the pad's reference point: the orbit of the axis.
    unloaded_displacement : (k, 3) float, m, or None
        The same with zero loads (kinematic drift of the rotation alone).
    pad_rotation : (k, 3) float, rad
        Rotation vector of the pad relative to the ideal rotation by θ about x,
        ``log(R Rx(θ)ᵀ)`` (the parasitic tilts in components y, z).
    angle_error : (k,) float, rad
        Achieved angle of the pad's in-plane normal about the axis minus θ.
    axis_torque : (k,) float, N·m
        Moment about the axis that holds the rotation under the loads.
    peak_von_mises : (k,) float, Pa
        Largest von Mises stress in the network at each phase.
    unloaded_peak_von_mises : (k,) float, Pa, or None
        The same with zero loads (the rotation alone).
    peak_location : (3,) float, m
        Undeformed position of the overall peak.
    torsional_stiffness : (k,) float, N·m/rad
        Tangent dT/dθ about the axis at the loaded state with the other five pad
        DOFs free (loads held): ``1 / (S⁻¹)_xx`` of the condensed 6×6 tangent S.
    torsional_stiffness_fixed : (k,) float, N·m/rad
        ``S_xx``: the same with the other five pad DOFs held.
    pad_stiffness : (k, 6, 6) float
        Condensed tangent S of the pad at each loaded state (global axes, spins).
    """

    model: str
    mesh: dict[str, int]
    index: NDArray[np.int64]
    time: _F | None
    angle: _F
    force: _F
    moment: _F
    pad_displacement: _F
    unloaded_displacement: _F | None
    pad_rotation: _F
    angle_error: _F
    axis_torque: _F
    peak_von_mises: _F
    unloaded_peak_von_mises: _F | None
    peak_location: _F
    torsional_stiffness: _F
    torsional_stiffness_fixed: _F
    pad_stiffness: _F

    @property
    def wander(self) -> _F:
        """(k,) float, m: |pad displacement| at each phase."""
        return np.asarray(np.linalg.norm(self.pad_displacement, axis=1), dtype=float)

    @property
    def peak_wander(self) -> float:
        """max |pad displacement| over the phases, m (the axis wander)."""
        return float(np.max(self.wander))

    @property
    def load_wander(self) -> _F | None:
        """(k,) float, m: |pad displacement − unloaded displacement| (the loads' share)."""
        if self.unloaded_displacement is None:
            return None
        d = self.pad_displacement - self.unloaded_displacement
        return np.asarray(np.linalg.norm(d, axis=1), dtype=float)

    @property
    def peak_stress(self) -> float:
        """max von Mises stress over the phases, Pa (parasitic loads included)."""
        return float(np.max(self.peak_von_mises))

    @property
    def worst_phase(self) -> int:
        """Position (in these arrays) of the phase with the peak stress."""
        return int(np.argmax(self.peak_von_mises))

    def worst_load(self) -> tuple[_F, _F, float]:
        """(force (3,) N, moment (3,) N·m, angle rad) at the peak-stress phase -- plain
        arrays for a buckling check of the pivot under the worst phase.

        ``moment[0]`` is the given M_x (eq. 1's T(θ)); a check that prescribes the
        angle drops it, one that applies it may prefer :attr:`axis_torque` there.
        """
        i = self.worst_phase
        return self.force[i].copy(), self.moment[i].copy(), float(self.angle[i])


def _history(angle: ArrayLike, force: ArrayLike, moment: ArrayLike,
             time: ArrayLike | None) -> tuple[_F, _F, _F, _F | None]:
    th = np.asarray(angle, dtype=float)
    f = np.asarray(force, dtype=float)
    mo = np.asarray(moment, dtype=float)
    if th.ndim != 1 or th.size == 0 or f.shape != (th.size, 3) or mo.shape != (th.size, 3):
        raise DesignError("angle must be (n,), force and moment (n, 3), n >= 1",
                          field="angle")
    t = None if time is None else np.asarray(time, dtype=float)
    if t is not None and t.shape != th.shape:
        raise DesignError("time must have the shape of angle", field="time")
    if not all(np.all(np.isfinite(a)) for a in (th, f, mo)):
        raise DesignError("angle, force and moment must be finite", field="angle")
    if np.max(np.abs(th)) > math.pi:
        raise DesignError("angle must stay within [-pi, pi] rad", field="angle")
    return th, f, mo, t


def _rx(theta: float) -> _F:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _model(design: PivotDesign, mopt: BeamModelOptions) -> BeamModel:
    bm = build_beam_model(design, mopt)
    if not np.allclose(bm.axis_direction, [1.0, 0.0, 0.0], atol=1e-12):
        raise DesignError("the operating check needs the rotation axis along x",
                          field="design")
    return bm


def _phase(bm: BeamModel, theta: float, force: _F, moment: _F,
           opt: OperatingCheckOptions) -> tuple[fem.FrameLoadCase, fem.FrameState]:
    out = bm.output_node
    prescribed = np.full(6, np.nan)
    prescribed[3] = theta
    loads = bm.clamped_loads(prescribed={out: prescribed},
                             forces={out: np.concatenate([force, [0.0], moment[1:]])})
    n = max(1, math.ceil(abs(theta) / opt.max_step))
    path = fem.solve_frame_nonlinear(bm.model, loads, np.linspace(0.0, 1.0, n + 1)[1:],
                                     options=opt.newton)
    return loads, path.final


def phase_peak_stress(design: PivotDesign, theta: float, force: ArrayLike,
                      moment: ArrayLike, *, options: OperatingCheckOptions | None = None,
                      model_options: BeamModelOptions | None = None) -> float:
    """Peak von Mises stress, Pa, of one phase of :func:`operating_response` alone (no
    stiffness, no displacements): e.g. a phase solved again on a finer mesh.

    Parameters
    ----------
    design : PivotDesign
    theta : float, rad
        Rotation of the output pad about the axis.
    force, moment : (3,) float, N and N·m
        Load on the pad, as one row of :func:`operating_response`'s.
    options : OperatingCheckOptions, optional
    model_options : BeamModelOptions, optional

    Raises
    ------
    fem.ConvergenceError
        The phase did not converge.
    """
    opt = options or OperatingCheckOptions()
    th, f, mo, _ = _history([theta], np.reshape(force, (1, 3)), np.reshape(moment, (1, 3)),
                            None)
    bm = _model(design, model_options or BeamModelOptions())
    _, state = _phase(bm, float(th[0]), f[0], mo[0], opt)
    return float(fem.frame_stresses(bm.model, state, opt.stress_stations).peak_value)


def operating_response(design: PivotDesign, angle: ArrayLike, force: ArrayLike,
                       moment: ArrayLike, *, time: ArrayLike | None = None,
                       options: OperatingCheckOptions | None = None,
                       model_options: BeamModelOptions | None = None,
                       progress: Progress | None = None) -> OperatingResponse:
    """Beam network of ``design`` at each phase of a pad-load history (module docstring).

    Parameters
    ----------
    design : PivotDesign
    angle : (n,) float, rad
        Rotation of the output pad about the axis at each phase.
    force, moment : (n, 3) float, N and N·m
        Load on the pad in the pivot frame (e.g. ``OperatingLoads.force`` /
        ``.moment``); the moment about the pad's reference point.
    time : (n,) float, s, optional
        Phase times, kept in the result.
    options : OperatingCheckOptions, optional
    model_options : BeamModelOptions, optional
        Mesh of the beam network (default 8 elements per beam).
    progress : Progress, optional
        Stage ``"operating loads"``, counting phases.

    Returns
    -------
    OperatingResponse

    Raises
    ------
    fem.ConvergenceError
        A phase did not converge (no number is returned for it or the others).
    DesignError
        Bad inputs, or a design whose axis is not the x axis.
    """
    opt = options or OperatingCheckOptions()
    mopt = model_options or BeamModelOptions()
    th_all, f_all, m_all, t_all = _history(angle, force, moment, time)
    n = th_all.size
    k = n if opt.phases is None else min(opt.phases, n)
    idx = np.unique(np.round(np.linspace(0, n, k, endpoint=False)).astype(np.int64))
    bm = _model(design, mopt)
    m, out = bm.model, bm.output_node
    x_ref = m.nodes[out]
    disp, free_disp, rotv, err, torque, peaks, free_peaks = [], [], [], [], [], [], []
    k_free, k_fixed, pad = [], [], []
    worst: tuple[float, NDArray[np.float64]] = (-1.0, np.zeros(3))
    total = idx.size
    notify(progress, "operating loads", 0, total)
    for j, i in enumerate(idx):
        theta = float(th_all[i])
        loads, state = _phase(bm, theta, f_all[i], m_all[i], opt)
        r = state.rotations[out]
        disp.append(state.positions[out] - x_ref)
        rotv.append(fem.matrix_to_rotvec(r @ _rx(theta).T))
        err.append(math.remainder(math.atan2(r[2, 1], r[1, 1]) - theta, 2 * math.pi))
        torque.append(float(state.reactions[out, 3]))
        st = fem.frame_stresses(m, state, opt.stress_stations)
        peaks.append(float(st.peak_value))
        if st.peak_value > worst[0]:
            e0, e1 = m.elements[st.peak_element]
            worst = (float(st.peak_value),
                     m.nodes[e0] + st.peak_xi * (m.nodes[e1] - m.nodes[e0]))
        s6 = fem.frame_condensed_stiffness(m, loads, out, state)
        pad.append(s6)
        k_fixed.append(float(s6[3, 3]))
        k_free.append(float(1.0 / np.linalg.inv(s6)[3, 3]))
        if opt.unloaded:
            _, s0 = _phase(bm, theta, np.zeros(3), np.zeros(3), opt)
            free_disp.append(s0.positions[out] - x_ref)
            free_peaks.append(float(fem.frame_stresses(m, s0, opt.stress_stations).peak_value))
        notify(progress, "operating loads", j + 1, total)
    return OperatingResponse(
        model="beam",
        mesh={"elements_per_beam": mopt.elements_per_beam, "n_elements": m.n_elements,
              "n_nodes": m.n_nodes},
        index=idx, time=None if t_all is None else t_all[idx], angle=th_all[idx],
        force=f_all[idx], moment=m_all[idx], pad_displacement=np.array(disp),
        unloaded_displacement=np.array(free_disp) if opt.unloaded else None,
        pad_rotation=np.array(rotv), angle_error=np.array(err), axis_torque=np.array(torque),
        peak_von_mises=np.array(peaks),
        unloaded_peak_von_mises=np.array(free_peaks) if opt.unloaded else None,
        peak_location=worst[1],
        torsional_stiffness=np.array(k_free), torsional_stiffness_fixed=np.array(k_fixed),
        pad_stiffness=np.array(pad),
    )
