"""Vectorised two-node 3D frame element matrices (12 DOF: u, v, w, rx, ry, rz at each end).

All arrays carry a leading element axis ``m``. Local DOF order per node: ``u`` (axial),
``v`` (local y), ``w`` (local z), ``rx`` (twist), ``ry``, ``rz``.

References
----------
J. S. Przemieniecki, *Theory of Matrix Structural Analysis*, McGraw-Hill 1968, §5.6 and §11.4
(Euler-Bernoulli / Timoshenko stiffness with ``Phi = 12 E I / (G A_s L^2)``; consistent mass
with rotary inertia).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from flexure.fem._errors import ModelError

_F = NDArray[np.float64]

#: Local DOFs (of the 12) that remain in the co-rotated frame: u2, rx1, ry1, rz1, rx2, ry2, rz2.
LOCAL7 = np.array([6, 3, 4, 5, 9, 10, 11])


def element_frames(nodes: _F, elements: NDArray[np.int64], orientation: _F) -> tuple[_F, _F]:
    """Initial element triads.

    Parameters
    ----------
    nodes : (n, 3) float, m
    elements : (m, 2) int
    orientation : (m, 3) float
        Reference vectors; local z is the part of it normal to the element axis.

    Returns
    -------
    frames : (m, 3, 3) float
        Columns ``e1`` (axis, node 0 to node 1), ``e2 = e3 x e1``, ``e3``.
    lengths : (m,) float, m
    """
    d = nodes[elements[:, 1]] - nodes[elements[:, 0]]
    length = np.linalg.norm(d, axis=1)
    scale = float(np.max(length)) if length.size else 1.0
    if np.any(length <= 1e-12 * scale) or not np.all(np.isfinite(length)):
        raise ModelError(
            "zero-length (or non-finite) element(s): "
            f"{np.flatnonzero(length <= 1e-12 * scale)[:10]}"
        )
    e1 = d / length[:, None]
    v = orientation - np.einsum("mi,mi->m", orientation, e1)[:, None] * e1
    nv = np.linalg.norm(v, axis=1)
    bad = nv <= 1e-6 * np.linalg.norm(orientation, axis=1)
    if np.any(bad):
        raise ModelError(
            f"orientation vector parallel to element axis for elements {np.flatnonzero(bad)[:10]}"
        )
    e3 = v / nv[:, None]
    e2 = np.cross(e3, e1)
    return np.stack([e1, e2, e3], axis=2), length


def _bending_block(length: _F, ei: _F, phi: _F) -> _F:
    """(m, 4, 4) stiffness of (v1, rz1, v2, rz2) bending (Przemieniecki eq. 5.115)."""
    L = length
    k = ei / ((1.0 + phi) * L**3)
    b = np.empty((L.size, 4, 4))
    b[:, 0] = np.stack([12.0 + 0 * L, 6 * L, -12.0 + 0 * L, 6 * L], axis=1)
    b[:, 1] = np.stack([6 * L, (4 + phi) * L**2, -6 * L, (2 - phi) * L**2], axis=1)
    b[:, 2] = np.stack([-12.0 + 0 * L, -6 * L, 12.0 + 0 * L, -6 * L], axis=1)
    b[:, 3] = np.stack([6 * L, (2 - phi) * L**2, -6 * L, (4 + phi) * L**2], axis=1)
    return b * k[:, None, None]


_XY = np.array([1, 5, 7, 11])
_XZ = np.array([2, 4, 8, 10])
_XZ_SIGN = np.array([1.0, -1.0, 1.0, -1.0])


def _put_bending(mat: _F, xy: _F, xz: _F) -> None:
    mat[:, _XY[:, None], _XY[None, :]] += xy
    mat[:, _XZ[:, None], _XZ[None, :]] += xz * np.outer(_XZ_SIGN, _XZ_SIGN)


def local_stiffness(
    length: _F, E: _F, G: _F, A: _F, Iy: _F, Iz: _F, J: _F, phi_y: _F, phi_z: _F
) -> _F:
    """Linear local stiffness matrices.

    Parameters
    ----------
    length : (m,) float, m
    E, G : (m,) float, Pa
    A : (m,) float, m^2
    Iy, Iz, J : (m,) float, m^4
    phi_y, phi_z : (m,) float
        Shear-deformation parameters ``12 E Iz/(G A_sy L^2)`` and ``12 E Iy/(G A_sz L^2)``
        (zero for Euler-Bernoulli).

    Returns
    -------
    (m, 12, 12) float, N/m, N, N m
    """
    m = length.size
    k = np.zeros((m, 12, 12))
    ka = E * A / length
    kt = G * J / length
    for i, j, s in ((0, 0, 1), (6, 6, 1), (0, 6, -1), (6, 0, -1)):
        k[:, i, j] = s * ka
        k[:, i + 3, j + 3] = s * kt
    _put_bending(k, _bending_block(length, E * Iz, phi_y), _bending_block(length, E * Iy, phi_z))
    return k


def local_mass(length: _F, rho: _F, A: _F, Iy: _F, Iz: _F, Ip: _F, rotary: bool = True) -> _F:
    """Consistent local mass matrices (translation, rotary and torsional inertia).

    Przemieniecki §11.4: translational ``rho A L/420 [156 22L 54 -13L ...]``, rotary
    ``rho I/(30 L) [36 3L -36 3L ...]``, axial and torsional ``(1/6)[2 1; 1 2]``.

    Parameters
    ----------
    length : (m,) float, m
    rho : (m,) float, kg/m^3
    A : (m,) float, m^2
    Iy, Iz, Ip : (m,) float, m^4
        Bending and polar second moments.
    rotary : bool
        Include the rotary inertia of bending (Rayleigh beam); torsional inertia is always in.

    Returns
    -------
    (m, 12, 12) float, kg, kg m, kg m^2
    """
    L = length
    m = L.size
    out = np.zeros((m, 12, 12))
    ma = rho * A * L
    mt = rho * Ip * L
    for i, j, c in ((0, 0, 2), (6, 6, 2), (0, 6, 1), (6, 0, 1)):
        out[:, i, j] = c * ma / 6.0
        out[:, i + 3, j + 3] = c * mt / 6.0
    z = 0.0 * L
    t = (
        np.stack(
            [
                np.stack([156 + z, 22 * L, 54 + z, -13 * L], 1),
                np.stack([22 * L, 4 * L**2, 13 * L, -3 * L**2], 1),
                np.stack([54 + z, 13 * L, 156 + z, -22 * L], 1),
                np.stack([-13 * L, -3 * L**2, -22 * L, 4 * L**2], 1),
            ],
            axis=1,
        )
        * (ma / 420.0)[:, None, None]
    )
    r = (
        np.stack(
            [
                np.stack([36 + z, 3 * L, -36 + z, 3 * L], 1),
                np.stack([3 * L, 4 * L**2, -3 * L, -(L**2)], 1),
                np.stack([-36 + z, -3 * L, 36 + z, -3 * L], 1),
                np.stack([3 * L, -(L**2), -3 * L, 4 * L**2], 1),
            ],
            axis=1,
        )
        / (30.0 * L)[:, None, None]
    )
    if not rotary:
        r = 0.0 * r
    _put_bending(out, t + r * (rho * Iz)[:, None, None], t + r * (rho * Iy)[:, None, None])
    return out


def to_global(mat: _F, frames: _F) -> _F:
    """Rotate (m, 12, 12) local matrices to global axes: ``T^T K T``, ``T = diag(F^T x 4)``.

    Parameters
    ----------
    mat : (m, 12, 12) float
    frames : (m, 3, 3) float
        Columns are the local axes in global components.

    Returns
    -------
    (m, 12, 12) float
    """
    m = mat.shape[0]
    kb = mat.reshape(m, 4, 3, 4, 3)
    out = np.einsum("mij,majbl,mkl->maibk", frames, kb, frames, optimize=True)
    return out.reshape(m, 12, 12)


def to_local_vec(vec: _F, frames: _F) -> _F:
    """Rotate (m, 12) global element vectors to local axes."""
    m = vec.shape[0]
    return np.einsum("mji,maj->mai", frames, vec.reshape(m, 4, 3)).reshape(m, 12)
