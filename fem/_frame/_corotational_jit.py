"""The co-rotational beam kernel of :mod:`._corotational`, compiled with Numba.

The same formulation and the same arithmetic, element by element (Battini & Pacoste,
CMAME 191 (2002) 1755-1789, §3; the geometric part as derived in
:func:`flexure.fem._frame._corotational.corotational_numpy`): one loop over the elements with
3x3 to 21x12 scratch arrays instead of some 150 array operations on stacks of them.
:func:`flexure.fem._frame._corotational.corotational` calls it where Numba imports; the
NumPy kernel stays the reference (``tests/fem/test_corotational_jit.py`` holds the two
together).  Compiled once per machine on first use and kept in Numba's cache
(``cache=True``), so later processes only load it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["corotational_kernel"]


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _skew(v: np.ndarray, out: np.ndarray) -> None:  # pragma: no cover - compiled
    out[0, 0] = 0.0
    out[0, 1] = -v[2]
    out[0, 2] = v[1]
    out[1, 0] = v[2]
    out[1, 1] = 0.0
    out[1, 2] = -v[0]
    out[2, 0] = -v[1]
    out[2, 1] = v[0]
    out[2, 2] = 0.0


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _rotation_vector(r: np.ndarray, out: np.ndarray) -> None:  # pragma: no cover
    """:func:`flexure.fem._frame._rotations.rotation_vector` of one 3x3 matrix."""
    w0 = 0.5 * (r[2, 1] - r[1, 2])
    w1 = 0.5 * (r[0, 2] - r[2, 0])
    w2 = 0.5 * (r[1, 0] - r[0, 1])
    s = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
    c = 0.5 * (r[0, 0] + r[1, 1] + r[2, 2] - 1.0)
    t = math.atan2(s, c)
    if s < 1e-6:
        fac = 1.0 + t * t / 6.0 + 7.0 * t**4 / 360.0
    else:
        fac = t / s
    out[0] = fac * w0
    out[1] = fac * w1
    out[2] = fac * w2
    if c < -0.9:  # near pi: the axis from the symmetric part
        k = 0
        best = -np.inf
        for i in range(3):
            bii = 0.5 * (r[i, i] + r[i, i]) - c
            if bii > best:
                best, k = bii, i
        col = np.empty(3)
        for i in range(3):
            col[i] = 0.5 * (r[i, k] + r[k, i]) - (c if i == k else 0.0)
        nrm = math.sqrt(col[0] * col[0] + col[1] * col[1] + col[2] * col[2])
        dot = (col[0] * w0 + col[1] * w1 + col[2] * w2) / nrm
        sgn = -1.0 if dot < 0.0 else 1.0
        for i in range(3):
            out[i] = sgn * t * (col[i] / nrm)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _ts_inv_kh(th: np.ndarray, m: np.ndarray, tangent: bool, tinv: np.ndarray,
               kh: np.ndarray, sk: np.ndarray, inner: np.ndarray) -> None:  # pragma: no cover
    """:func:`flexure.fem._frame._rotations.ts_inv_kh` for one rotation vector."""
    t2e = th[0] * th[0] + th[1] * th[1] + th[2] * th[2]
    t = math.sqrt(t2e)
    if t < 0.05:
        eta = 1.0 / 12.0 + t2e / 720.0 + t2e * t2e / 30240.0
        mu = 1.0 / 360.0 + t2e / 7560.0
    else:
        st = math.sin(t)
        eta = (2.0 * st - t * (1.0 + math.cos(t))) / (2.0 * t * t * st)
        sh2 = math.sin(0.5 * t) ** 2
        mu = (t * (t + st) - 8.0 * sh2) / (4.0 * t**4 * sh2)
    t2 = t * t
    a = 1.0 - eta * t2
    _skew(th, sk)
    for i in range(3):
        for j in range(3):
            tinv[i, j] = (a if i == j else 0.0) + eta * (th[i] * th[j]) - 0.5 * sk[i, j]
    if not tangent:
        return
    tm = th[0] * m[0] + th[1] * m[1] + th[2] * m[2]
    b = 2.0 * eta + mu * t2
    _skew(m, sk)
    for i in range(3):
        for j in range(3):
            inner[i, j] = (eta * (th[i] * m[j]) - b * (m[i] * th[j]) + (mu * tm) * (th[i] * th[j])
                           + ((eta * tm) if i == j else 0.0) - 0.5 * sk[i, j])
    for i in range(3):
        for j in range(3):
            acc = 0.0
            for k in range(3):
                acc += inner[i, k] * tinv[k, j]
            kh[i, j] = acc


@njit(cache=True, nogil=True, error_model="numpy")
def corotational_kernel(x1: np.ndarray, x2: np.ndarray, rot: np.ndarray, frames0: np.ndarray,
                        l0: np.ndarray, k7: np.ndarray, ea: np.ndarray, shallow: bool,
                        tangent: bool, given: bool, fl: np.ndarray, f: np.ndarray,
                        k: np.ndarray, d: np.ndarray, rr: np.ndarray, length: np.ndarray,
                        energy: np.ndarray) -> None:  # pragma: no cover - compiled
    """Internal forces, tangent and local state of every element, in place.

    Parameters
    ----------
    x1, x2 : (m, 3) float, m
    rot : (m, 2, 3, 3) float
    frames0 : (m, 3, 3) float
    l0, ea : (m,) float, m and N
    k7 : (m, 7, 7) float
    shallow, tangent : bool
        As in :func:`flexure.fem._frame._corotational.corotational`.
    given : bool
        ``fl`` holds given local forces (the geometric part only); else it is written
        with the constitutive ones.
    fl : (m, 7) float
        Local forces ``(N, m1, m2)``, N and N m (read if ``given``, else written).
    f : (m, 12) float
        Written: global internal forces, N and N m.
    k : (m, 12, 12) float
        Written if ``tangent`` (else may be (0, 12, 12)).
    d : (m, 7) float
        Written: local deformations (m, rad).
    rr : (m, 3, 3) float
        Written: co-rotated frames.
    length : (m,) float, m
    energy : (m,) float, J
        Written (zero if ``given``).
    """
    n_el = x1.shape[0]
    h30 = 4.0 / 30.0
    h31 = -1.0 / 30.0
    rbar = np.empty((3, 3))
    rloc = np.empty((3, 3))
    th = np.empty((2, 3))
    pn = np.empty((2, 3))
    pl = np.empty((2, 3))
    gt = np.empty((3, 12))
    p = np.empty((6, 12))
    ba = np.empty((7, 12))
    kl = np.empty((7, 7))
    bl = np.empty((7, 7))
    tmp7 = np.empty((7, 7))
    km = np.empty((7, 7))
    fb = np.empty(7)
    g = np.empty(7)
    h = np.empty(7)
    fa = np.empty(7)
    tinv = np.empty((2, 3, 3))
    kh = np.empty((2, 3, 3))
    sk = np.empty((3, 3))
    inner = np.empty((3, 3))
    lm = np.empty((12, 21))
    rm = np.empty((21, 12))
    gte = np.empty((3, 12))
    s1 = np.empty((3, 3))
    s2 = np.empty((3, 3))
    sq = np.empty((3, 3))
    s1r = np.empty((3, 3))
    s2r = np.empty((3, 3))
    dq = np.empty((3, 12))
    dp1 = np.empty((3, 12))
    dp2 = np.empty((3, 12))
    ql = np.empty(3)
    v = np.empty(3)
    nv = np.empty(12)
    for e in range(n_el):
        # --- co-rotated frame and local deformations (local_state)
        dx0 = x2[e, 0] - x1[e, 0]
        dx1 = x2[e, 1] - x1[e, 1]
        dx2 = x2[e, 2] - x1[e, 2]
        le = math.sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2)
        r1 = (dx0 / le, dx1 / le, dx2 / le)
        for i in range(2):
            for a in range(3):
                acc = 0.0
                for b in range(3):
                    acc += rot[e, i, a, b] * frames0[e, b, 1]
                pn[i, a] = acc
        q0 = 0.5 * (pn[0, 0] + pn[1, 0])
        q1 = 0.5 * (pn[0, 1] + pn[1, 1])
        q2 = 0.5 * (pn[0, 2] + pn[1, 2])
        c0_ = r1[1] * q2 - r1[2] * q1
        c1_ = r1[2] * q0 - r1[0] * q2
        c2_ = r1[0] * q1 - r1[1] * q0
        nr3 = math.sqrt(c0_ * c0_ + c1_ * c1_ + c2_ * c2_)
        r3 = (c0_ / nr3, c1_ / nr3, c2_ / nr3)
        r2 = (r3[1] * r1[2] - r3[2] * r1[1], r3[2] * r1[0] - r3[0] * r1[2],
              r3[0] * r1[1] - r3[1] * r1[0])
        for a in range(3):
            rr[e, a, 0] = r1[a]
            rr[e, a, 1] = r2[a]
            rr[e, a, 2] = r3[a]
        for i in range(2):
            # R_r^T R_i R_0
            for a in range(3):
                for b in range(3):
                    acc = 0.0
                    for c in range(3):
                        acc += rr[e, c, a] * rot[e, i, c, b]
                    rbar[a, b] = acc
            for a in range(3):
                for b in range(3):
                    acc = 0.0
                    for c in range(3):
                        acc += rbar[a, c] * frames0[e, c, b]
                    rloc[a, b] = acc
            _rotation_vector(rloc, th[i])
        d[e, 0] = le - l0[e]
        for i in range(2):
            for a in range(3):
                d[e, 1 + 3 * i + a] = th[i, a]
        length[e] = le
        # --- B_a (_kinematics)
        for i in range(2):
            for a in range(3):
                acc = 0.0
                for c in range(3):
                    acc += rr[e, c, a] * pn[i, c]
                pl[i, a] = acc
        for a in range(3):
            ql[a] = 0.5 * (pl[0, a] + pl[1, a])
        inv_q2 = 1.0 / ql[1]
        eta = ql[0] * inv_q2
        inv_l = 1.0 / le
        gt[:, :] = 0.0
        gt[0, 2] = eta * inv_l
        gt[0, 3] = 0.5 * pl[0, 1] * inv_q2
        gt[0, 4] = -0.5 * pl[0, 0] * inv_q2
        gt[0, 8] = -eta * inv_l
        gt[0, 9] = 0.5 * pl[1, 1] * inv_q2
        gt[0, 10] = -0.5 * pl[1, 0] * inv_q2
        gt[1, 2] = inv_l
        gt[1, 8] = -inv_l
        gt[2, 1] = -inv_l
        gt[2, 7] = inv_l
        for r in range(6):
            for c in range(12):
                p[r, c] = -gt[r % 3, c]
        for a in range(3):
            p[a, 3 + a] += 1.0
            p[3 + a, 9 + a] += 1.0
        for a in range(3):
            ba[0, a] = -r1[a]
            ba[0, 3 + a] = 0.0
            ba[0, 6 + a] = r1[a]
            ba[0, 9 + a] = 0.0
        for r in range(6):  # P E^T: each 3-block of a row times R_r^T
            for blk in range(4):
                for j in range(3):
                    acc = 0.0
                    for c in range(3):
                        acc += p[r, 3 * blk + c] * rr[e, j, c]
                    ba[1 + r, 3 * blk + j] = acc
        # --- local forces, tangent and energy (local_response)
        if not given:
            for i in range(7):
                acc = 0.0
                for j in range(7):
                    kij = 0.0 if (i == 0 and j == 0) else k7[e, i, j]
                    kl[i, j] = kij
                    acc += kij * d[e, j]
                fb[i] = acc
            for i in range(7):
                g[i] = 0.0
            if shallow:  # g = d H
                g[2] = d[e, 2] * h30 + d[e, 5] * h31
                g[5] = d[e, 2] * h31 + d[e, 5] * h30
                g[3] = d[e, 3] * h30 + d[e, 6] * h31
                g[6] = d[e, 3] * h31 + d[e, 6] * h30
            eps = d[e, 0] / l0[e]
            if shallow:
                acc = 0.0
                for i in range(7):
                    acc += d[e, i] * g[i]
                eps += 0.5 * acc
            for i in range(7):
                h[i] = g[i]
            h[0] = 1.0 / l0[e]
            nax = ea[e] * eps
            nl0 = nax * l0[e]
            eal0 = ea[e] * l0[e]
            for i in range(7):
                fl[e, i] = fb[i] + nl0 * h[i]
            for i in range(7):
                for j in range(7):
                    kl[i, j] += eal0 * (h[i] * h[j])
            acc = 0.0
            for i in range(7):
                acc += d[e, i] * fb[i]
            energy[e] = 0.5 * (eal0 * eps * eps + acc)
        else:
            for i in range(7):
                for j in range(7):
                    kl[i, j] = 0.0
            nl0 = fl[e, 0] * l0[e]
            energy[e] = 0.0
        if shallow:
            kl[2, 2] += nl0 * h30
            kl[5, 5] += nl0 * h30
            kl[3, 3] += nl0 * h30
            kl[6, 6] += nl0 * h30
            kl[2, 5] += nl0 * h31
            kl[5, 2] += nl0 * h31
            kl[3, 6] += nl0 * h31
            kl[6, 3] += nl0 * h31
        for i in range(2):
            _ts_inv_kh(th[i], fl[e, 1 + 3 * i: 4 + 3 * i], tangent, tinv[i], kh[i], sk, inner)
        fa[0] = fl[e, 0]
        for i in range(2):
            for j in range(3):
                acc = 0.0
                for c in range(3):
                    acc += fl[e, 1 + 3 * i + c] * tinv[i, c, j]
                fa[1 + 3 * i + j] = acc
        for j in range(12):
            acc = 0.0
            for r in range(7):
                acc += fa[r] * ba[r, j]
            f[e, j] = acc
        if not tangent:
            continue
        # --- material part K_m = B_l^T K_l B_l + K_h
        for i in range(7):
            for j in range(7):
                bl[i, j] = 0.0
        bl[0, 0] = 1.0
        for i in range(2):
            for a in range(3):
                for b in range(3):
                    bl[1 + 3 * i + a, 1 + 3 * i + b] = tinv[i, a, b]
        for i in range(7):
            for j in range(7):
                acc = 0.0
                for c in range(7):
                    acc += bl[c, i] * kl[c, j]
                tmp7[i, j] = acc
        for i in range(7):
            for j in range(7):
                acc = 0.0
                for c in range(7):
                    acc += tmp7[i, c] * bl[c, j]
                km[i, j] = acc
        for i in range(2):
            for a in range(3):
                for b in range(3):
                    km[1 + 3 * i + a, 1 + 3 * i + b] += kh[i, a, b]
        # --- geometric part as K = Lm Rm (inner size 7 + 3 + 3 + 8)
        lm[:, :] = 0.0
        for r in range(12):
            for c in range(7):
                lm[r, c] = ba[c, r]
        for r in range(7):
            for c in range(12):
                acc = 0.0
                for j in range(7):
                    acc += km[r, j] * ba[j, c]
                rm[r, c] = acc
        s_n = fa[0] * inv_l
        for a in range(3):
            for b in range(3):
                d3 = ((1.0 if a == b else 0.0) - r1[a] * r1[b]) * s_n
                lm[a, 7 + b] = d3
                lm[6 + a, 7 + b] = -d3
        for r in range(3):
            for c in range(12):
                rm[7 + r, c] = 0.0
            rm[7 + r, r] = 1.0
            rm[7 + r, 6 + r] = -1.0
        for c in range(12):  # P^T m
            acc = 0.0
            for r in range(6):
                acc += fa[1 + r] * p[r, c]
            nv[c] = acc
        for blk in range(4):
            _skew(nv[3 * blk: 3 * blk + 3], sk)
            for a in range(3):
                for b in range(3):
                    acc = 0.0
                    for c in range(3):
                        acc += rr[e, a, c] * sk[c, b]
                    lm[3 * blk + a, 10 + b] = -acc
        for r in range(3):  # G^T E^T
            for blk in range(4):
                for j in range(3):
                    acc = 0.0
                    for c in range(3):
                        acc += gt[r, 3 * blk + c] * rr[e, j, c]
                    gte[r, 3 * blk + j] = acc
                    rm[10 + r, 3 * blk + j] = acc
        # E e_j = R_r[:, c] at rows J = (1, 2, 3, 4, 7, 8, 9, 10)
        for col in range(8):
            blk = col // 2 if col < 4 else 2 + (col - 4) // 2
            c = (1, 2, 0, 1)[col % 4]
            for a in range(3):
                lm[3 * blk + a, 13 + col] = -rr[e, a, c]
        # variation of G v through 1/l, eta and eta_ij (rows J of d(G v))
        for a in range(3):
            v[a] = fa[1 + a] + fa[4 + a]
        c2 = v[0] * eta + v[1]
        il2 = inv_l**2
        for c in range(12):
            dl = -il2 * ba[0, c]
            rm[13 + 0, c] = -v[2] * dl
            rm[13 + 1, c] = c2 * dl
            rm[13 + 4, c] = v[2] * dl
            rm[13 + 5, c] = -c2 * dl
        _skew(pl[0], s1)
        _skew(pl[1], s2)
        _skew(ql, sq)
        for a in range(3):
            for b in range(3):
                acc1 = 0.0
                acc2 = 0.0
                for c in range(3):
                    acc1 += s1[a, c] * rr[e, b, c]
                    acc2 += s2[a, c] * rr[e, b, c]
                s1r[a, b] = acc1
                s2r[a, b] = acc2
        for a in range(3):
            for c in range(12):
                aq = 0.0
                a1 = 0.0
                a2 = 0.0
                for j in range(3):
                    aq += sq[a, j] * gte[j, c]
                    a1 += s1[a, j] * gte[j, c]
                    a2 += s2[a, j] * gte[j, c]
                dq[a, c] = aq
                dp1[a, c] = a1
                dp2[a, c] = a2
            for b in range(3):
                dq[a, 3 + b] -= 0.5 * s1r[a, b]
                dq[a, 9 + b] -= 0.5 * s2r[a, b]
                dp1[a, 3 + b] -= s1r[a, b]
                dp2[a, 9 + b] -= s2r[a, b]
        h0 = 0.5 * (v[0] * inv_q2)
        cv = v[0] * inv_l
        r1q = pl[0, 1] * inv_q2
        r0q = pl[0, 0] * inv_q2
        t1q = pl[1, 1] * inv_q2
        t0q = pl[1, 0] * inv_q2
        for c in range(12):
            dq2 = dq[1, c]
            c0 = cv * ((dq[0, c] - eta * dq2) * inv_q2)
            rm[13 + 1, c] += c0
            rm[13 + 5, c] -= c0
            rm[13 + 2, c] = h0 * (dp1[1, c] - r1q * dq2)
            rm[13 + 3, c] = -h0 * (dp1[0, c] - r0q * dq2)
            rm[13 + 6, c] = h0 * (dp2[1, c] - t1q * dq2)
            rm[13 + 7, c] = -h0 * (dp2[0, c] - t0q * dq2)
        # row by row (independent sums over the columns; lm is half zeros)
        for a in range(12):
            for b in range(12):
                k[e, a, b] = 0.0
            for c in range(21):
                s = lm[a, c]
                if s != 0.0:
                    for b in range(12):
                        k[e, a, b] += s * rm[c, b]
