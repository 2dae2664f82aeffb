"""Stress recovery for rectangular beam sections (linear and co-rotational states).

Section resultants at a fraction ``xi`` of an element follow from the end forces (no span
loads, so ``N, V, T`` are constant and ``M`` is linear): with ``f1, m1`` the local force and
moment the element carries at its first node and ``l`` its (current) chord length,
``N = -f1x, Vy = -f1y, Vz = -f1z, T = -m1x, My = -m1y - xi l f1z, Mz = -m1z + xi l f1y``.
For a nonlinear state the end forces are those of the local co-rotated element
(``f1y = (m1z + m2z)/l``, ``f1z = -(m1y + m2y)/l``, ``f1x = -N``).

At eight points of each section (4 corners, 4 mid-sides) the normal stress is
``sigma = N/A + My z/Iy - Mz y/Iz`` and the Saint-Venant shear is ``T/(alpha a b^2)`` at
mid-long sides, ``T/(alpha_short a b^2)`` at mid-short sides, zero at corners (Timoshenko &
Goodier §109, see :func:`rectangular_torsion_coefficients`). Optionally the transverse
shear ``1.5 V/A`` (elementary Jourawski parabola, maximum on the neutral axis) is added at
the mid-sides. Von Mises: ``sqrt(sigma^2 + 3 (tau_xy^2 + tau_xz^2))``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flexure.fem._errors import ModelError
from flexure.fem._frame._corotational import local_response, local_state
from flexure.fem._frame._elements import to_local_vec
from flexure.fem._frame._linear import FrameResult
from flexure.fem._frame._model import FrameModel
from flexure.fem._frame._nonlinear import FrameState

__all__ = ["FRAME_SECTION_POINTS", "FrameStressResult", "frame_stresses"]

_F = NDArray[np.float64]

#: Section points as multiples of (width/2, thickness/2) in local (y, z), and their names.
FRAME_SECTION_POINTS: tuple[tuple[str, float, float], ...] = (
    ("corner +y+z", 1.0, 1.0),
    ("corner -y+z", -1.0, 1.0),
    ("corner -y-z", -1.0, -1.0),
    ("corner +y-z", 1.0, -1.0),
    ("mid side +y", 1.0, 0.0),
    ("mid side +z", 0.0, 1.0),
    ("mid side -y", -1.0, 0.0),
    ("mid side -z", 0.0, -1.0),
)


@dataclass(frozen=True, eq=False)
class FrameStressResult:
    """Stresses at section points along every element.

    Attributes
    ----------
    xi : (k,) float
        Stations as fractions of element length (0 = first node).
    resultants : (m, k, 6) float, N and N m
        ``(N, Vy, Vz, T, My, Mz)`` in local axes.
    sigma : (m, k, 8) float, Pa
        Normal stress at the :data:`FRAME_SECTION_POINTS`.
    tau : (m, k, 8, 2) float, Pa
        Shear stresses ``(tau_xy, tau_xz)``.
    von_mises : (m, k, 8) float, Pa
        NaN for non-rectangular sections.
    element_max : (m,) float, Pa
        Peak von Mises stress of each element.
    peak_value : float, Pa
    peak_element : int
    peak_xi : float
        Station of the peak (fraction of the element length).
    peak_distance : float, m
        Distance of the peak from the element's first node.
    peak_point : str
        Name of the section point (corner or mid-side).
    peak_position : (3,) float, m
        Global (current) coordinates of the peak point.
    """

    xi: _F
    resultants: _F
    sigma: _F
    tau: _F
    von_mises: _F
    element_max: _F
    peak_value: float
    peak_element: int
    peak_xi: float
    peak_distance: float
    peak_point: str
    peak_position: _F


def _end_forces(model: FrameModel, result: FrameResult | FrameState) -> tuple[_F, _F, _F, _F]:
    """Local node-1 end forces (m, 6), chord lengths (m,), frames (m, 3, 3), ends (m, 2, 3)."""
    el = model.elements
    p = model.props
    if isinstance(result, FrameResult):
        u = result.displacements
        f12 = np.einsum("mij,mj->mi", p["K12"], to_local_vec(u[el].reshape(-1, 12), model.frames))
        ends = model.nodes[el] + u[el][:, :, :3]
        return f12[:, :6], np.array(model.lengths), np.array(model.frames), ends
    if isinstance(result, FrameState):
        x, rot = result.positions, result.rotations
        loc = result.local  # the solver's own evaluation at this state, if recorded
        if loc is not None and loc.f.shape == (el.shape[0], 7):
            fl, rr, length = loc.f, loc.frame, loc.length
        else:
            d, rr, length, _, _ = local_state(
                x[el[:, 0]], x[el[:, 1]], rot[el], model.frames, model.lengths
            )
            fl, _, _ = local_response(
                d, p["K7"], p["EA"], model.lengths, model.local_strain == "shallow_arch"
            )
        f1 = np.zeros((el.shape[0], 6))
        f1[:, 0] = -fl[:, 0]
        f1[:, 1] = (fl[:, 3] + fl[:, 6]) / length
        f1[:, 2] = -(fl[:, 2] + fl[:, 5]) / length
        f1[:, 3:6] = fl[:, 1:4]
        return f1, length, rr, x[el]
    raise TypeError("result must be a FrameResult or a FrameState")


def frame_stresses(
    model: FrameModel,
    result: FrameResult | FrameState,
    n_points: int = 2,
    *,
    transverse_shear: bool = False,
) -> FrameStressResult:
    """Normal, shear and von Mises stresses at the corners and mid-sides of every section.

    Parameters
    ----------
    model : FrameModel
    result : FrameResult or FrameState
        A linear solution or one converged state of a nonlinear path.
    n_points : int
        Stations per element, equally spaced including both ends (>= 2).
    transverse_shear : bool
        Add the transverse shear ``1.5 V/A`` at the mid-sides (off by default: negligible
        for slender beams).

    Returns
    -------
    FrameStressResult

    Raises
    ------
    ModelError
        If no element has a :class:`RectangularSection`.
    """
    if n_points < 2:
        raise ModelError("n_points must be >= 2")
    p = model.props
    b, h = p["width"], p["thickness"]
    if np.all(np.isnan(b)):
        raise ModelError("stress recovery needs RectangularSection elements")
    f1, length, frames, ends = _end_forces(model, result)
    xi = np.linspace(0.0, 1.0, n_points)
    m = f1.shape[0]
    res = np.empty((m, n_points, 6))
    res[:, :, 0] = -f1[:, None, 0]
    res[:, :, 1] = -f1[:, None, 1]
    res[:, :, 2] = -f1[:, None, 2]
    res[:, :, 3] = -f1[:, None, 3]
    xl = xi[None, :] * length[:, None]
    res[:, :, 4] = -f1[:, None, 4] - xl * f1[:, None, 2]
    res[:, :, 5] = -f1[:, None, 5] + xl * f1[:, None, 1]
    cy = np.array([s[1] for s in FRAME_SECTION_POINTS])
    cz = np.array([s[2] for s in FRAME_SECTION_POINTS])
    y = 0.5 * b[:, None] * cy[None, :]  # (m, 8)
    z = 0.5 * h[:, None] * cz[None, :]
    n_, vy, vz, t, my, mz = (res[:, :, i, None] for i in range(6))
    sigma = n_ / p["A"][:, None, None] + my * (z / p["Iy"][:, None])[:, None, :]
    sigma -= mz * (y / p["Iz"][:, None])[:, None, :]
    a_long, b_short = np.maximum(b, h), np.minimum(b, h)
    t_long = 1.0 / (p["alpha"] * a_long * b_short**2)
    t_short = 1.0 / (p["alpha_short"] * a_long * b_short**2)
    # Side y = +-b/2 has length h: it is a long side when h >= b.
    k_yside = np.where(h >= b, t_long, t_short)[:, None, None]
    k_zside = np.where(h >= b, t_short, t_long)[:, None, None]
    tau = np.zeros((m, n_points, 8, 2))
    tau[:, :, 4, 1] = t[..., 0] * k_yside[..., 0]  # +y side: +z direction
    tau[:, :, 6, 1] = -t[..., 0] * k_yside[..., 0]
    tau[:, :, 5, 0] = -t[..., 0] * k_zside[..., 0]  # +z side: -y direction
    tau[:, :, 7, 0] = t[..., 0] * k_zside[..., 0]
    if transverse_shear:
        area = p["A"][:, None]
        tau[:, :, [5, 7], 0] += 1.5 * vy / area[..., None]
        tau[:, :, [4, 6], 1] += 1.5 * vz / area[..., None]
    vm = np.sqrt(sigma**2 + 3.0 * np.sum(tau**2, axis=-1))
    emax = np.max(vm.reshape(m, -1), axis=1)
    flat = np.nanargmax(vm)
    ie, ix, ip = (int(i) for i in np.unravel_index(flat, vm.shape))
    x1, x2 = ends[ie, 0], ends[ie, 1]
    pos = x1 + xi[ix] * (x2 - x1) + frames[ie] @ np.array([0.0, y[ie, ip], z[ie, ip]])
    return FrameStressResult(
        xi=xi,
        resultants=res,
        sigma=sigma,
        tau=tau,
        von_mises=vm,
        element_max=emax,
        peak_value=float(vm[ie, ix, ip]),
        peak_element=ie,
        peak_xi=float(xi[ix]),
        peak_distance=float(xi[ix] * length[ie]),
        peak_point=FRAME_SECTION_POINTS[ip][0],
        peak_position=pos,
    )
