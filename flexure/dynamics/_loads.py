"""Operating loads on the output pad: what the resonant mass and the wing exert over a period.

The stroke model (paper eq. 1) treats the pivot as an ideal hinge.  Along its
periodic solution θ(t), with the base driven by z(t) = z_max sin ωt, the pad
also carries every other load of the transmission; this module gives them as
a force (3,) N and a moment (3,) N·m on the pad at each phase.

Pivot frame
-----------
The design's sheet axes, origin at the output pad's reference point on the
rotation axis: **x** is the rotation axis (every layout of
:mod:`flexure.design` puts the axis along x through the output pad's
reference node, see ``BeamNetwork.axis_direction``), **y** lies in the sheet
normal to the axis, **z** is the sheet normal.  θ is a right-handed rotation
about +x.

Mountings
---------
Eq. (1) needs the drive direction ê_d normal to both the axis and the mass
arm at rest ê_r0, with ê_d = x × ê_r0 (so that the drive torque is
−m_r L cos θ z̈ with the sign of eq. 1).  That leaves two ways to mount a
planar pivot on a linear actuator:

``"drive-normal"``
    Drive along the sheet normal, ê_d = +z; the arm lies in the sheet,
    ê_r0 = +y (where :class:`~flexure.models.BeamModel` puts its mass node).
``"drive-in-plane"``
    Drive in the sheet's plane normal to the axis, ê_d = +y; the arm stands
    out of the sheet, ê_r0 = −z (a post on the pad).

Loads (derivation)
------------------
The arm turns as ê_r(θ) = cos θ ê_r0 + sin θ ê_d, ê_θ = x × ê_r
= −sin θ ê_r0 + cos θ ê_d, so ê_d·ê_θ = cos θ and ê_d·ê_r = sin θ.

*Resonant mass* (point mass m_r at r_m = L ê_r from the pad reference,
carried by the base motion z ê_d).  Its absolute acceleration is

    a_m = z̈ ê_d + L θ̈ ê_θ − L θ̇² ê_r,

and Newton's law m_r a_m = F_pad→mass + m_r g gives the force it exerts on
the pad (d'Alembert, base acceleration included)

    F_m = −m_r a_m + m_r g
        = m_r L θ̇² ê_r  (centripetal pull)  − m_r L θ̈ ê_θ  (tangential inertia)
          − m_r z̈ ê_d  (drive reaction)  + m_r g  (weight, optional),

with moment M_m = L ê_r × F_m about the reference point (arms x_0 x + L ê_r
with an ``axial_offset`` x_0 of the mass along the axis).

*Wing* (massless; eq. 1 models it as a dashpot b at the centre of pressure
r_w = L_w ê_r, on the same arm as the mass).  The centre of pressure moves at
v_w = ż ê_d + L_w θ̇ ê_θ; the aerodynamic force is normal to the wing, i.e.
along ê_θ (the wing plane contains the arm and the axis):

    F_w = −b (v_w·ê_θ) ê_θ = −b (L_w θ̇ + ż cos θ) ê_θ,   M_w = L_w ê_r × F_w.

*Check against eq. (1).*  With ê_r × ê_θ = x and (ê_r × ê_d)·x = cos θ the
moment about the axis is

    M_x = −m_r L² θ̈ − m_r L cos θ z̈ − b L_w² θ̇ − b L_w ż cos θ = T(θ) + I_extra θ̈

by eq. (1) (I = m_r L² + I_extra): the pad passes the spring torque T(θ) to
the pivot (plus the inertia torque of the pivot's own distributed mass, which
the pivot carries itself).  Everything else -- F and M_y, M_z -- is what the
ideal hinge of eq. (1) assumes to be taken by a rigid bearing.

The loads follow the ideal-hinge kinematics θ(t) (one-way coupling): the
pivot's own compliance does not feed back into them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexure._errors import DesignError
from flexure._validate import check_choice
from flexure.dynamics._results import PeriodicSolution
from flexure.dynamics._stroke import StrokeOscillator, StrokeParameters

__all__ = ["MOUNTINGS", "OperatingLoads", "mounting_directions", "operating_loads",
           "pad_loads"]

#: Allowed mountings of the pivot relative to the drive (see the module docstring).
MOUNTINGS = ("drive-normal", "drive-in-plane")

_F = NDArray[np.float64]


def mounting_directions(mounting: str) -> tuple[_F, _F]:
    """(ê_r0, ê_d): unit arm direction at θ = 0 and drive direction, (3,) each, pivot frame."""
    check_choice("mounting", mounting, MOUNTINGS)
    if mounting == "drive-normal":
        return np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])
    return np.array([0.0, 0.0, -1.0]), np.array([0.0, 1.0, 0.0])


@dataclass(frozen=True, eq=False)
class OperatingLoads:
    """Loads the resonant mass and the wing exert on the output pad over one period.

    All vectors are in the pivot frame (x = rotation axis, y in the sheet, z the
    sheet normal; moments about the pad's reference point on the axis), SI.

    Attributes
    ----------
    mounting : str
        ``"drive-normal"`` or ``"drive-in-plane"``.
    frequency : float, Hz
        Drive frequency.
    time : (n,) float, s
        Phases over one period.
    angle, rate, acceleration : (n,) float, rad, rad/s, rad/s²
        θ, θ̇, θ̈ of the stroke.
    drive : (n,) float, m
        Base displacement z = z_max sin ωt along :attr:`drive_direction`.
    force, moment : (n, 3) float, N and N·m
        Total load on the pad (mass + wing).
    mass_force, wing_force : (n, 3) float, N
        The two parts of :attr:`force` (the weight, if any, is in ``mass_force``).
    arm_direction, drive_direction : (3,) float
        ê_r0 (mass and wing arm at θ = 0) and ê_d.
    source : str
        ``"steady_state"`` (from a periodic solution of eq. 1) or ``"prescribed"``.
    """

    mounting: str
    frequency: float
    time: _F
    angle: _F
    rate: _F
    acceleration: _F
    drive: _F
    force: _F
    moment: _F
    mass_force: _F
    wing_force: _F
    arm_direction: _F
    drive_direction: _F
    source: str

    @property
    def peak_force(self) -> _F:
        """(3,) float, N: max over the period of |F_x|, |F_y|, |F_z|."""
        return np.asarray(np.max(np.abs(self.force), axis=0), dtype=float)

    @property
    def peak_moment(self) -> _F:
        """(3,) float, N·m: max over the period of |M_x|, |M_y|, |M_z| (M_x = the axis torque)."""
        return np.asarray(np.max(np.abs(self.moment), axis=0), dtype=float)

    @property
    def peak_force_magnitude(self) -> float:
        """max |F| over the period, N."""
        return float(np.max(np.linalg.norm(self.force, axis=1)))

    @property
    def peak_parasitic_moment(self) -> float:
        """max |(M_y, M_z)| over the period, N·m: the moment an ideal hinge takes in its bearing."""
        return float(np.max(np.linalg.norm(self.moment[:, 1:], axis=1)))

    def worst_phase(self, by: str = "force") -> int:
        """Index of the phase with the largest |F| (``by="force"``) or |(M_y, M_z)| (``"moment"``).

        The force, moment and angle there (``force[i]``, ``moment[i]``, ``angle[i]``)
        are the plain arrays a buckling check of the pivot takes.
        """
        check_choice("by", by, ("force", "moment"))
        values = (np.linalg.norm(self.force, axis=1) if by == "force"
                  else np.linalg.norm(self.moment[:, 1:], axis=1))
        return int(np.argmax(values))

    def worst_load(self, by: str = "force") -> tuple[_F, _F, float]:
        """(force (3,) N, moment (3,) N·m, angle rad) at :meth:`worst_phase` -- plain arrays
        for a buckling check of the pivot under the worst phase."""
        i = self.worst_phase(by)
        return self.force[i].copy(), self.moment[i].copy(), float(self.angle[i])


def _vector(name: str, value: ArrayLike) -> _F:
    v = np.asarray(value, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise DesignError(f"{name} = {value!r} must be a finite (3,) vector", field=name)
    return v


def pad_loads(params: StrokeParameters, time: ArrayLike, angle: ArrayLike, rate: ArrayLike,
              acceleration: ArrayLike, *, mounting: str = "drive-normal",
              gravity: ArrayLike | None = None, axial_offset: float = 0.0,
              source: str = "prescribed") -> OperatingLoads:
    """Pad loads of a given stroke motion θ(t) (see the module docstring for the formulas).

    Parameters
    ----------
    params : StrokeParameters
        m_r, L, L_w, b (eq. 2 when None) and the drive z = z_max sin ωt at
        ``params.drive_frequency``.
    time : (n,) float, s
    angle, rate, acceleration : (n,) float, rad, rad/s, rad/s²
        θ, θ̇, θ̈ at ``time`` (any motion: a solution of eq. 1 or a prescribed one).
    mounting : {"drive-normal", "drive-in-plane"}
    gravity : (3,) float, m/s², optional
        Gravitational acceleration in the pivot frame (adds the weight m_r g); default none.
    axial_offset : float, m
        Position x_0 of the mass and the wing along the axis from the pad's
        reference point (default 0: in the plane of the reference point, where
        the moments M_y, M_z vanish); the moments are then taken with the arms
        x_0 x + L ê_r and x_0 x + L_w ê_r.
    source : str
        Label stored in the result.

    Returns
    -------
    OperatingLoads
    """
    arm0, drive_dir = mounting_directions(mounting)
    t = np.asarray(time, dtype=float)
    th, v, acc = (np.asarray(a, dtype=float) for a in (angle, rate, acceleration))
    if t.ndim != 1 or t.size == 0 or any(a.shape != t.shape for a in (th, v, acc)):
        raise DesignError("time, angle, rate and acceleration must be (n,) arrays of one length",
                          field="angle")
    if not all(np.all(np.isfinite(a)) for a in (t, th, v, acc)):
        raise DesignError("time, angle, rate and acceleration must be finite", field="angle")
    g = np.zeros(3) if gravity is None else _vector("gravity", gravity)
    if isinstance(axial_offset, bool) or not isinstance(axial_offset, (int, float)) \
            or not math.isfinite(axial_offset) or abs(axial_offset) > 1.0:
        raise DesignError(f"axial_offset = {axial_offset!r} must be a finite length in m, "
                          "|x_0| <= 1 m", field="axial_offset")
    x0 = np.array([float(axial_offset), 0.0, 0.0])
    p = params.resolved()
    omega = 2.0 * math.pi * p.drive_frequency
    m, big_l, lw, b = p.mass, p.arm, p.wing_arm, p.damping_coefficient
    z = p.z_max * np.sin(omega * t)
    zd = p.z_max * omega * np.cos(omega * t)
    zdd = -p.z_max * omega**2 * np.sin(omega * t)
    c, s = np.cos(th)[:, None], np.sin(th)[:, None]
    e_r = c * arm0 + s * drive_dir                      # (n, 3)
    e_t = -s * arm0 + c * drive_dir
    a_mass = (zdd[:, None] * drive_dir + (big_l * acc)[:, None] * e_t
              - (big_l * v**2)[:, None] * e_r)
    f_mass = -m * a_mass + m * g
    f_wing = (-b * (lw * v + zd * c[:, 0]))[:, None] * e_t
    moment = np.cross(x0 + big_l * e_r, f_mass) + np.cross(x0 + lw * e_r, f_wing)
    return OperatingLoads(
        mounting=mounting, frequency=p.drive_frequency, time=t.copy(), angle=th.copy(),
        rate=v.copy(), acceleration=acc.copy(), drive=z, force=f_mass + f_wing, moment=moment,
        mass_force=f_mass, wing_force=f_wing, arm_direction=arm0, drive_direction=drive_dir,
        source=source)


def stroke_acceleration(solution: PeriodicSolution) -> _F:
    """θ̈ (n,) rad/s² of a stroke solution from eq. (1) at its samples."""
    params = solution.parameters
    if solution.model != "stroke" or not isinstance(params, StrokeParameters):
        raise DesignError("solution must be a stroke PeriodicSolution (eq. 1)", field="solution")
    osc = StrokeOscillator(params.resolved())
    omega = 2.0 * math.pi * solution.frequency
    return np.array([osc.partials(omega * t, th, v, omega)[0]
                     for t, th, v in zip(solution.time, solution.angle, solution.rate,
                                         strict=True)])


def operating_loads(solution: PeriodicSolution, mounting: str = "drive-normal", *,
                    gravity: ArrayLike | None = None, axial_offset: float = 0.0) -> OperatingLoads:
    """Loads on the output pad along a periodic stroke solution of eq. (1).

    Parameters
    ----------
    solution : PeriodicSolution
        A ``"stroke"`` steady state (:func:`~flexure.dynamics.steady_state` or
        ``resonance(...).solution``); θ̈ is taken from eq. (1) at its samples.
    mounting : {"drive-normal", "drive-in-plane"}
        The drive along the sheet normal or in the sheet's plane (module docstring).
    gravity : (3,) float, m/s², optional
        Gravity in the pivot frame; default none (the paper neglects it:
        m_r g ≈ 20 µN against ≈ 9 mN centripetal).
    axial_offset : float, m
        Mass and wing position along the axis from the pad reference (as :func:`pad_loads`).

    Returns
    -------
    OperatingLoads
        ``source == "steady_state"``.
    """
    if not isinstance(solution, PeriodicSolution) or solution.model != "stroke":
        raise DesignError("solution must be a stroke PeriodicSolution (eq. 1)", field="solution")
    params = solution.parameters
    assert isinstance(params, StrokeParameters)
    return pad_loads(params, solution.time, solution.angle, solution.rate,
                     stroke_acceleration(solution), mounting=mounting, gravity=gravity,
                     axial_offset=axial_offset, source="steady_state")
