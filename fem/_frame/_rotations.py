"""Vectorised finite-rotation utilities (exponential and logarithmic maps, spin tangents).

Rotation vectors ``theta`` are (..., 3) float arrays in rad; rotation matrices are
(..., 3, 3) float arrays (proper orthogonal, ``x_global = R @ x_rotated``).

References
----------
M. A. Crisfield, *Non-linear Finite Element Analysis of Solids and Structures*, vol. 2,
Wiley 1997, ch. 16-17 (Rodrigues formula, spin variables).
J.-M. Battini and C. Pacoste, "Co-rotational beam elements with warping effects in
instability problems", CMAME 191 (2002) 1755-1789, eqs. (9)-(19) (``T_s^{-1}`` and ``K_h``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["rotation_matrix", "rotation_vector", "skew"]

_F = NDArray[np.float64]


def skew(v: ArrayLike) -> _F:
    """Skew-symmetric (cross-product) matrices.

    Parameters
    ----------
    v : (..., 3) float
        Vectors.

    Returns
    -------
    (..., 3, 3) float
        ``S`` with ``S @ w == cross(v, w)``.
    """
    a = np.asarray(v, dtype=float)
    s = np.zeros((*a.shape[:-1], 3, 3))
    s[..., 0, 1] = -a[..., 2]
    s[..., 0, 2] = a[..., 1]
    s[..., 1, 0] = a[..., 2]
    s[..., 1, 2] = -a[..., 0]
    s[..., 2, 0] = -a[..., 1]
    s[..., 2, 1] = a[..., 0]
    return s


def rotation_matrix(theta: ArrayLike) -> _F:
    """Exponential map (Rodrigues formula) of rotation vectors.

    Parameters
    ----------
    theta : (..., 3) float, rad
        Rotation vectors (axis times angle).

    Returns
    -------
    (..., 3, 3) float
        ``R = I + sin(t)/t S + (1 - cos t)/t^2 S^2`` with ``S = skew(theta)``, ``t = |theta|``.
    """
    th = np.asarray(theta, dtype=float)
    t2 = np.einsum("...i,...i->...", th, th)
    t = np.sqrt(t2)
    small = t < 1e-4
    ts = np.where(small, 1.0, t)
    a = np.where(small, 1.0 - t2 / 6.0 + t2 * t2 / 120.0, np.sin(ts) / ts)
    b = np.where(small, 0.5 - t2 / 24.0 + t2 * t2 / 720.0, (1.0 - np.cos(ts)) / (ts * ts))
    s = skew(th)
    eye = np.broadcast_to(np.eye(3), s.shape)
    return eye + a[..., None, None] * s + b[..., None, None] * (s @ s)


def rotation_vector(rot: ArrayLike) -> _F:
    """Logarithmic map of rotation matrices (inverse of :func:`rotation_matrix`).

    Accurate to round-off for all angles in [0, pi]: the angle is ``atan2(|w|, (tr R - 1)/2)``
    with ``w`` the axial vector of the skew part; near pi the axis comes from the symmetric part.

    Parameters
    ----------
    rot : (..., 3, 3) float
        Rotation matrices.

    Returns
    -------
    (..., 3) float, rad
        Rotation vectors with ``|theta| <= pi``.
    """
    r = np.asarray(rot, dtype=float)
    w = 0.5 * np.stack(
        [r[..., 2, 1] - r[..., 1, 2], r[..., 0, 2] - r[..., 2, 0], r[..., 1, 0] - r[..., 0, 1]],
        axis=-1,
    )
    s = np.sqrt(np.einsum("...i,...i->...", w, w))
    c = 0.5 * (r[..., 0, 0] + r[..., 1, 1] + r[..., 2, 2] - 1.0)
    t = np.arctan2(s, c)
    small = s < 1e-6
    ss = np.where(small, 1.0, s)
    fac = np.where(small, 1.0 + t * t / 6.0 + 7.0 * t**4 / 360.0, t / ss)
    out = fac[..., None] * w
    near_pi = c < -0.9
    if np.any(near_pi):
        rp = r[near_pi]
        cp = c[near_pi]
        bsym = 0.5 * (rp + np.swapaxes(rp, -1, -2)) - cp[:, None, None] * np.eye(3)
        k = np.argmax(np.einsum("kii->ki", bsym), axis=-1)
        col = bsym[np.arange(rp.shape[0]), :, k]
        axis = col / np.linalg.norm(col, axis=-1, keepdims=True)
        wp = w[near_pi]
        sgn = np.where(np.einsum("ki,ki->k", axis, wp) < 0.0, -1.0, 1.0)
        out[near_pi] = (sgn * t[near_pi])[:, None] * axis
    return out


def _coefficients(theta: _F) -> tuple[_F, _F, _F]:
    """Return ``|theta|``, ``eta = (1 - (t/2) cot(t/2)) / t^2`` and Battini's ``mu``."""
    t2 = np.einsum("...i,...i->...", theta, theta)
    t = np.sqrt(t2)
    small = t < 0.05
    ts = np.where(small, 1.0, t)
    eta = np.where(
        small,
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0,
        (2.0 * np.sin(ts) - ts * (1.0 + np.cos(ts))) / (2.0 * ts * ts * np.sin(ts)),
    )
    sh2 = np.sin(0.5 * ts) ** 2
    mu = np.where(
        small,
        1.0 / 360.0 + t2 / 7560.0,
        (ts * (ts + np.sin(ts)) - 8.0 * sh2) / (4.0 * ts**4 * sh2),
    )
    return t, eta, mu


def ts_inv(theta: _F) -> _F:
    """Inverse spin tangent ``T_s^{-1}``: ``d theta = T_s^{-1}(theta) (spin increment)``.

    Battini & Pacoste (2002), eq. (13):
    ``T_s^{-1} = c I + (1 - c) e e^T - S(theta)/2`` with ``c = (t/2) cot(t/2)``, ``e = theta/t``.

    Parameters
    ----------
    theta : (..., 3) float, rad

    Returns
    -------
    (..., 3, 3) float
    """
    return ts_inv_kh(theta, None)[0]


def ts_inv_kh(theta: _F, m: _F | None) -> tuple[_F, _F | None]:
    """``T_s^{-1}(theta)`` and, if ``m`` is given, ``K_h(theta, m)``.

    ``K_h`` is the derivative of ``T_s^{-T}(theta) m`` with respect to the spin at fixed
    ``m`` (Battini & Pacoste 2002, eq. 19):
    ``K_h = [eta (theta m^T - 2 m theta^T + (theta . m) I) + mu S(theta)^2 m theta^T
    - S(m)/2] T_s^{-1}``, evaluated here with ``S^2 m = theta (theta . m) - t^2 m``.

    Parameters
    ----------
    theta : (..., 3) float, rad
        Local rotation vectors.
    m : (..., 3) float or None, N m
        Moments conjugate to the additive rotation vector.

    Returns
    -------
    tinv : (..., 3, 3) float
    kh : (..., 3, 3) float or None, N m
    """
    t, eta, mu = _coefficients(theta)
    t2 = t * t
    eye = np.eye(3)
    tt = theta[..., :, None] * theta[..., None, :]
    e_ = eta[..., None, None]
    tinv = (1.0 - eta * t2)[..., None, None] * eye + e_ * tt - 0.5 * skew(theta)
    if m is None:
        return tinv, None
    tm = np.einsum("...i,...i->...", theta, m)
    inner = (
        e_ * (theta[..., :, None] * m[..., None, :])
        - (2.0 * eta + mu * t2)[..., None, None] * (m[..., :, None] * theta[..., None, :])
        + (mu * tm)[..., None, None] * tt
        + (eta * tm)[..., None, None] * eye
        - 0.5 * skew(m)
    )
    return tinv, inner @ tinv
