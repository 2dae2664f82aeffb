"""Vectorised 3D co-rotational beam element: internal forces and consistent tangent.

Formulation of J.-M. Battini and C. Pacoste, "Co-rotational beam elements with warping
effects in instability problems", CMAME 191 (2002) 1755-1789, §3 (also Battini's thesis,
KTH 2002, ch. 5): nodal rotations are updated multiplicatively with spatial spin
increments; the co-rotated frame has ``r1`` along the chord and ``r2, r3`` from the mean
of the nodal local-y axes; local rotations ``theta_i = log(R_r^T R_i R_0)``; the local
element is the linear Euler-Bernoulli/Timoshenko beam, optionally with the shallow-arch
axial strain (Crisfield 1991, vol. 1, §7.3). Global DOFs per element: ``(u1, w1, u2, w2)``
with ``w`` spatial spins; the tangent is the exact derivative of the internal force
(non-symmetric away from equilibrium).

:func:`corotational` runs the compiled kernel of :mod:`._corotational_jit` (Numba), the
same arithmetic element by element; :func:`corotational_numpy` is the reference it is
tested against, and runs where Numba does not import.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexure.fem._frame._rotations import rotation_vector, skew, ts_inv_kh

_F = NDArray[np.float64]

#: Right factor of the ``D N`` term: ``[I, 0, -I, 0]``.
_DR = np.zeros((3, 12))
_DR[:, 0:3] = np.eye(3)
_DR[:, 6:9] = -np.eye(3)
#: Rows J = (1, 2, 3, 4, 7, 8, 9, 10) of a 12-vector as (3-block, local axis): E e_j = Rr[:, c].
_EJ = ((0, 1), (0, 2), (1, 0), (1, 1), (2, 1), (2, 2), (3, 0), (3, 1))

_H = np.zeros((7, 7))
for _a, _b in ((2, 5), (3, 6)):  # (ry1, ry2) and (rz1, rz2)
    _H[_a, _a] = _H[_b, _b] = 4.0 / 30.0
    _H[_a, _b] = _H[_b, _a] = -1.0 / 30.0


@dataclass(frozen=True)
class LocalState:
    """Local (co-rotated) deformation and forces of every element.

    Attributes
    ----------
    d : (m, 7) float
        ``(u, rx1, ry1, rz1, rx2, ry2, rz2)``: chord elongation (m) and local rotations (rad).
    f : (m, 7) float
        Conjugate local forces: axial force ``N`` (N) and end moments (N m).
    frame : (m, 3, 3) float
        Co-rotated frame (columns r1, r2, r3).
    length : (m,) float, m
        Current chord length.
    energy : (m,) float, J
    """

    d: _F
    f: _F
    frame: _F
    length: _F
    energy: _F


class _Kinematics(NamedTuple):
    d: _F
    rr: _F
    rrt: _F
    r1: _F
    length: _F
    th: _F
    p1l: _F
    p2l: _F
    ql: _F
    inv_q2: _F
    eta: _F
    inv_l: _F
    gt: _F
    p: _F
    ba: _F


def local_response(d: _F, k7: _F, ea: _F, l0: _F, shallow: bool) -> tuple[_F, _F, _F]:
    """Local forces, tangent and energy from local deformations.

    ``U = EA L0 eps^2 / 2 + theta^T K_b theta / 2`` with ``eps = u/L0 + eps_b(theta)``
    (``eps_b = 0`` for the linear local strain).

    Parameters
    ----------
    d : (m, 7) float
    k7 : (m, 7, 7) float
        Linear local stiffness on the 7 local DOFs.
    ea : (m,) float, N
    l0 : (m,) float, m
    shallow : bool

    Returns
    -------
    f : (m, 7) float
    k : (m, 7, 7) float
    energy : (m,) float, J
    """
    kb = k7.copy()
    kb[:, 0, 0] = 0.0
    fb = np.einsum("mij,mj->mi", kb, d)
    g = d @ _H if shallow else np.zeros_like(d)
    eps = d[:, 0] / l0 + (0.5 * np.einsum("mi,mi->m", d, g) if shallow else 0.0)
    h = g.copy()
    h[:, 0] = 1.0 / l0
    n = ea * eps
    f = fb + (n * l0)[:, None] * h
    k = kb + (ea * l0)[:, None, None] * (h[:, :, None] * h[:, None, :])
    if shallow:
        k += (n * l0)[:, None, None] * _H
    energy = 0.5 * (ea * l0 * eps * eps + np.einsum("mi,mi->m", d, fb))
    return f, k, energy


def _cross(a: _F, b: _F) -> _F:
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def local_state(x1: _F, x2: _F, rot: _F, frames0: _F, l0: _F) -> tuple[_F, _F, _F, _F, _F]:
    """Co-rotated frame and local deformations.

    Parameters
    ----------
    x1, x2 : (m, 3) float, m
    rot : (m, 2, 3, 3) float
        Nodal rotations at both ends.
    frames0 : (m, 3, 3) float
    l0 : (m,) float, m

    Returns
    -------
    d : (m, 7) float
    rr : (m, 3, 3) float
    length : (m,) float, m
    p : (m, 2, 3) float
        Current nodal local-y axes ``R_i R_0 e_2``.
    th : (m, 2, 3) float, rad
        Local rotation vectors.
    """
    dx = x2 - x1
    length = np.sqrt(np.sum(dx * dx, axis=1))
    r1 = dx / length[:, None]
    p = (rot @ frames0[:, None, :, 1:2])[..., 0]
    q = 0.5 * (p[:, 0] + p[:, 1])
    r3 = _cross(r1, q)
    r3 /= np.sqrt(np.sum(r3 * r3, axis=1))[:, None]
    r2 = _cross(r3, r1)
    rr = np.stack([r1, r2, r3], axis=2)
    rrt = np.swapaxes(rr, 1, 2)
    th = rotation_vector(rrt[:, None] @ rot @ frames0[:, None])
    d = np.concatenate([(length - l0)[:, None], th.reshape(-1, 6)], axis=1)
    return d, rr, length, p, th


def _kinematics(x1: _F, x2: _F, rot: _F, frames0: _F, l0: _F) -> _Kinematics:
    """Local deformations and the matrix ``B_a`` (``delta d_a = B_a delta (u1, w1, u2, w2)``).

    Battini & Pacoste (2002), eq. 27-33; arguments as in :func:`corotational`.
    """
    m = x1.shape[0]
    d, rr, length, pn, th = local_state(x1, x2, rot, frames0, l0)
    rrt = np.swapaxes(rr, 1, 2)
    r1 = rr[:, :, 0]
    # Local components of q, p1, p2 (Battini & Pacoste 2002, eq. 27-30).
    pl = (rrt[:, None] @ pn[..., None])[..., 0]  # (m, 2, 3)
    p1l, p2l = pl[:, 0], pl[:, 1]
    ql = 0.5 * (p1l + p2l)
    inv_q2 = 1.0 / ql[:, 1]
    eta = ql[:, 0] * inv_q2
    inv_l = 1.0 / length
    gt = np.zeros((m, 3, 12))
    gt[:, 0, 2] = eta * inv_l
    gt[:, 0, 3] = 0.5 * p1l[:, 1] * inv_q2
    gt[:, 0, 4] = -0.5 * p1l[:, 0] * inv_q2
    gt[:, 0, 8] = -eta * inv_l
    gt[:, 0, 9] = 0.5 * p2l[:, 1] * inv_q2
    gt[:, 0, 10] = -0.5 * p2l[:, 0] * inv_q2
    gt[:, 1, 2] = inv_l
    gt[:, 1, 8] = -inv_l
    gt[:, 2, 1] = -inv_l
    gt[:, 2, 7] = inv_l
    p = np.zeros((m, 6, 12))
    p[:, 0:3, 3:6] = np.eye(3)
    p[:, 3:6, 9:12] = np.eye(3)
    p[:, 0:3] -= gt
    p[:, 3:6] -= gt
    # Rotate the 12-columns to global: X E^T (E = diag(Rr x 4)).
    pe = (p.reshape(m, 24, 3) @ rrt).reshape(m, 6, 12)
    ba = np.empty((m, 7, 12))
    ba[:, 0, 0:3] = -r1
    ba[:, 0, 3:6] = 0.0
    ba[:, 0, 6:9] = r1
    ba[:, 0, 9:12] = 0.0
    ba[:, 1:7] = pe
    return _Kinematics(d, rr, rrt, r1, length, th, p1l, p2l, ql, inv_q2, eta, inv_l, gt, p, ba)


def local_rates(x1: _F, x2: _F, rot: _F, frames0: _F, l0: _F, du: _F) -> _F:
    """Local deformation increments ``delta d = B_l B_a delta u`` of a global increment.

    Parameters
    ----------
    x1, x2, rot, frames0, l0
        Current configuration, as in :func:`corotational`.
    du : (m, 12) float
        Element increments ``(du1, dw1, du2, dw2)`` in global axes (m, and rad of spatial
        spin).

    Returns
    -------
    (m, 7) float
        Increments of ``(u, rx1, ry1, rz1, rx2, ry2, rz2)`` (m, rad): the directional
        derivative of the local deformations of :func:`local_state`.
    """
    kin = _kinematics(x1, x2, rot, frames0, l0)
    m = x1.shape[0]
    tinv, _ = ts_inv_kh(kin.th, None)
    dda = (kin.ba @ du[:, :, None])[..., 0]
    out = dda.copy()
    out[:, 1:7] = (tinv @ dda[:, 1:7].reshape(m, 2, 3, 1)).reshape(m, 6)
    return out


_KERNEL: list[Any] = []  # [the compiled kernel, or None without Numba], on first use


def _read_only(a: ArrayLike, dtype: type = np.float64) -> NDArray[Any]:
    """``a`` as a read-only view of a C-contiguous array of ``dtype``: the one type the
    compiled functions' inputs are compiled for (Numba types read-only and strided arrays
    apart, and compiles each type again).  A view, not a copy, where ``a`` is one already
    (the model's arrays are read-only)."""
    view: NDArray[Any] = np.ascontiguousarray(a, dtype=dtype).view()
    view.flags.writeable = False
    return view


def _plain(a: ArrayLike) -> _F:
    """:func:`_read_only` of float64 (the kernel's inputs)."""
    return _read_only(a, np.float64)


def _compiled_kernel() -> Any:
    if not _KERNEL:
        kernel: Any = None  # without Numba: the NumPy kernel below
        try:
            from flexure.fem._frame._corotational_jit import corotational_kernel as kernel
        except ImportError:
            pass
        _KERNEL.append(kernel)
    return _KERNEL[0]


def corotational(
    x1: _F,
    x2: _F,
    rot: _F,
    frames0: _F,
    l0: _F,
    k7: _F,
    ea: _F,
    shallow: bool,
    tangent: bool = True,
    local_forces: _F | None = None,
) -> tuple[_F, _F | None, LocalState]:
    """Global internal forces and consistent tangent of co-rotational beam elements.

    The compiled kernel (:mod:`._corotational_jit`) where Numba imports, else
    :func:`corotational_numpy`, the reference: the same formulation, arguments and
    results (to rounding).

    Parameters
    ----------
    x1, x2 : (m, 3) float, m
        Current end positions.
    rot : (m, 2, 3, 3) float
        Current nodal rotations (from the reference configuration) at both ends.
    frames0 : (m, 3, 3) float
        Initial element triads.
    l0 : (m,) float, m
    k7 : (m, 7, 7) float
    ea : (m,) float, N
    shallow : bool
        Shallow-arch local axial strain.
    tangent : bool
        Compute the tangent as well.
    local_forces : (m, 7) float, optional
        Use these local forces ``(N, m1, m2)`` (N, N m) instead of the constitutive ones and
        no material stiffness: ``k`` is then the geometric (initial-stress) part of the
        tangent at this configuration for those forces, linear in them (``K_l`` replaced
        by the shallow-arch term ``N L0 H`` if ``shallow``), and ``f = B^T f_l``; the local
        state's energy is zero.

    Returns
    -------
    f : (m, 12) float
        Internal forces/moments ``(f1, m1, f2, m2)`` in global axes, N and N m.
    k : (m, 12, 12) float or None
        ``d f / d (u1, w1, u2, w2)`` with spatial spins ``w``.
    local : LocalState
    """
    kernel = _compiled_kernel()
    if kernel is None:
        return corotational_numpy(x1, x2, rot, frames0, l0, k7, ea, shallow, tangent,
                                  local_forces)
    m = x1.shape[0]
    given = local_forces is not None
    if given:
        fl = np.array(local_forces, dtype=float, order="C")  # a copy, as the kernel reads it
        if fl.shape != (m, 7):
            raise ValueError(f"local_forces has shape {fl.shape}, expected ({m}, 7)")
    else:
        fl = np.empty((m, 7))
    f = np.empty((m, 12))
    k = np.empty((m if tangent else 0, 12, 12))
    d = np.empty((m, 7))
    rr = np.empty((m, 3, 3))
    length = np.empty(m)
    energy = np.empty(m)
    c = _plain
    kernel(c(x1), c(x2), c(rot), c(frames0), c(l0), c(k7), c(ea), bool(shallow),
           bool(tangent), given, fl, f, k, d, rr, length, energy)
    local = LocalState(d=d, f=fl, frame=rr, length=length, energy=energy)
    return f, (k if tangent else None), local


def corotational_numpy(
    x1: _F,
    x2: _F,
    rot: _F,
    frames0: _F,
    l0: _F,
    k7: _F,
    ea: _F,
    shallow: bool,
    tangent: bool = True,
    local_forces: _F | None = None,
) -> tuple[_F, _F | None, LocalState]:
    """:func:`corotational` in NumPy: the reference the compiled kernel is tested against,
    and its stand-in without Numba (the same arguments and results)."""
    m = x1.shape[0]
    kin = _kinematics(x1, x2, rot, frames0, l0)
    d, rr, rrt, r1, length, th = kin.d, kin.rr, kin.rrt, kin.r1, kin.length, kin.th
    p1l, p2l, ql, inv_q2, eta, inv_l = kin.p1l, kin.p2l, kin.ql, kin.inv_q2, kin.eta, kin.inv_l
    gt, p, ba = kin.gt, kin.p, kin.ba
    if local_forces is None:
        fl, kl, energy = local_response(d, k7, ea, l0, shallow)
    else:  # the geometric part only: given local forces, no material stiffness
        fl = np.asarray(local_forces, dtype=float)
        kl = np.zeros((m, 7, 7))
        if shallow:
            kl += (fl[:, 0] * l0)[:, None, None] * _H
        energy = np.zeros(m)
    mloc = fl[:, 1:7].reshape(m, 2, 3)
    tinv, kh = ts_inv_kh(th, mloc if tangent else None)  # (m, 2, 3, 3)
    fa = np.empty((m, 7))
    fa[:, 0] = fl[:, 0]
    fa[:, 1:7] = (mloc[:, :, None, :] @ tinv)[:, :, 0, :].reshape(m, 6)
    f = (fa[:, None, :] @ ba)[:, 0]
    local = LocalState(d=d, f=fl, frame=rr, length=length, energy=energy)
    if not tangent:
        return f, None, local
    # K_m = B_l^T K_l B_l + K_h
    bl = np.zeros((m, 7, 7))
    bl[:, 0, 0] = 1.0
    bl[:, 1:4, 1:4] = tinv[:, 0]
    bl[:, 4:7, 4:7] = tinv[:, 1]
    km = np.swapaxes(bl, 1, 2) @ kl @ bl
    assert kh is not None
    km[:, 1:4, 1:4] += kh[:, 0]
    km[:, 4:7, 4:7] += kh[:, 1]
    # Geometric part, d(B_a^T) f_a at fixed f_a (derived here; cf. Battini & Pacoste 2002,
    # eq. 37, which omits the variation of eta, eta_ij): D N - E Q G^T E^T - E d(G v).
    # All terms are low-rank products; K = Lm @ Rm stacks them (inner size 7 + 3 + 3 + 8).
    lm = np.zeros((m, 12, 21))
    rm = np.empty((m, 21, 12))
    lm[:, :, 0:7] = np.swapaxes(ba, 1, 2)
    rm[:, 0:7] = km @ ba
    d3 = (np.eye(3) - r1[:, :, None] * r1[:, None, :]) * (fa[:, 0] * inv_l)[:, None, None]
    lm[:, 0:3, 7:10] = d3
    lm[:, 6:9, 7:10] = -d3
    rm[:, 7:10] = _DR
    ma = fa[:, 1:7]
    nvec = (ma[:, None, :] @ p)[:, 0]  # P^T m, (m, 12)
    lm[:, :, 10:13] = -(rr[:, None] @ skew(nvec.reshape(m, 4, 3))).reshape(m, 12, 3)
    gte = (gt.reshape(m, 12, 3) @ rrt).reshape(m, 3, 12)
    rm[:, 10:13] = gte
    for col, (blk, c) in enumerate(_EJ):
        lm[:, 3 * blk : 3 * blk + 3, 13 + col] = -rr[:, :, c]
    # Variation of G v (v = m1 + m2, local) through 1/l, eta and eta_ij; rows J of d(G v).
    v = ma[:, 0:3] + ma[:, 3:6]
    rvec = ba[:, 0]
    dgj = rm[:, 13:21]
    dl = -(inv_l**2)[:, None] * rvec
    c2 = (v[:, 0] * eta + v[:, 1])[:, None]
    dgj[:, 0] = -v[:, 2, None] * dl  # row 1
    dgj[:, 1] = c2 * dl  # row 2
    dgj[:, 4] = v[:, 2, None] * dl  # row 7
    dgj[:, 5] = -c2 * dl  # row 8
    s1, s2 = skew(p1l), skew(p2l)
    s1r, s2r = s1 @ rrt, s2 @ rrt
    dq = skew(ql) @ gte
    dq[:, :, 3:6] -= 0.5 * s1r
    dq[:, :, 9:12] -= 0.5 * s2r
    dp1 = s1 @ gte
    dp1[:, :, 3:6] -= s1r
    dp2 = s2 @ gte
    dp2[:, :, 9:12] -= s2r
    dq2 = dq[:, 1]
    iq = inv_q2[:, None]
    deta = (dq[:, 0] - eta[:, None] * dq2) * iq
    c0 = (v[:, 0] * inv_l)[:, None] * deta
    h0 = 0.5 * (v[:, 0] * inv_q2)[:, None]
    dgj[:, 1] += c0
    dgj[:, 5] -= c0
    dgj[:, 2] = h0 * (dp1[:, 1] - (p1l[:, 1] * inv_q2)[:, None] * dq2)  # row 3
    dgj[:, 3] = -h0 * (dp1[:, 0] - (p1l[:, 0] * inv_q2)[:, None] * dq2)  # row 4
    dgj[:, 6] = h0 * (dp2[:, 1] - (p2l[:, 1] * inv_q2)[:, None] * dq2)  # row 9
    dgj[:, 7] = -h0 * (dp2[:, 0] - (p2l[:, 0] * inv_q2)[:, None] * dq2)  # row 10
    k = lm @ rm
    return f, k, local
