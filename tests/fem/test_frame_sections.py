"""Rectangular-section torsion constants against Timoshenko & Goodier and an FD Prandtl solve."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from flexure.fem import (
    GeneralSection,
    ModelError,
    RectangularSection,
    rectangular_torsion_coefficients,
)


def _beta_direct(r: float, n_max: int = 20001) -> float:
    """T&G §109 series summed term by term (independent of the implementation's splitting)."""
    s = math.fsum(math.tanh(n * math.pi * r / 2.0) / n**5 for n in range(1, n_max, 2))
    return (1.0 - 192.0 / math.pi**5 / r * s) / 3.0


# Timoshenko & Goodier, Theory of Elasticity, 3rd ed., §109 table (beta = k1, alpha = k2),
# quoted to 4 digits in /work/shared/reference/verification.md (beta) and T&G (alpha).
TABLE = [
    (1.0, 0.1406, 0.208),
    (1.5, 0.1958, 0.231),
    (2.0, 0.2287, 0.246),
    (2.5, 0.2494, 0.258),
    (3.0, 0.2633, 0.267),
    (4.0, 0.2808, 0.282),
    (6.0, 0.2983, 0.299),
    (10.0, 0.3123, 0.312),
]


@pytest.mark.parametrize(("r", "beta_ref", "alpha_ref"), TABLE)
def test_table_values(r: float, beta_ref: float, alpha_ref: float) -> None:
    beta, alpha, _ = rectangular_torsion_coefficients(r, 1.0)
    assert abs(beta - beta_ref) <= 6e-5  # table rounded to 4 digits
    # table rounded to 3 digits (its a/b = 6 entry, 0.299, is 0.2984 rounded up: allow 1e-3)
    assert abs(alpha - alpha_ref) <= 1e-3
    assert abs(beta - _beta_direct(r)) <= 1e-14  # same series, summed directly


def test_paper_beam_and_limits() -> None:
    sec = RectangularSection(1e-4, 38e-6)
    assert abs(sec.beta - 0.2535) < 1e-4  # verification.md: beta ~ 0.2535 for a/b = 2.63
    assert sec.J == pytest.approx(sec.beta * 1e-4 * 38e-6**3, rel=1e-15)
    assert sec.J < 1e-4 * 38e-6**3 / 3.0  # less than the thin-strip value
    b, a, a_s = rectangular_torsion_coefficients(1.0, 1.0)
    assert a == pytest.approx(a_s, rel=1e-12)  # square: both sides alike
    b, a, a_s = rectangular_torsion_coefficients(1000.0, 1.0)
    assert b == pytest.approx(1.0 / 3.0 * (1 - 0.630 / 1000.0), rel=1e-6)  # 1/3 (1 - 0.630 b/a)
    # thin strip: tau_short / tau_long -> (8/pi^2) Catalan = 0.742454
    assert a / a_s == pytest.approx(8.0 / math.pi**2 * 0.915965594177219, rel=1e-9)
    # order of the sides does not matter
    assert rectangular_torsion_coefficients(2.0, 5.0) == rectangular_torsion_coefficients(5.0, 2.0)


def _prandtl_fd(a: float, b: float, nb: int) -> tuple[float, float, float]:
    """Second-order FD solve of lap(phi) = -2 on [-a/2, a/2] x [-b/2, b/2] (G theta' = 1).

    Returns (J = 2 int phi, tau at mid long side, tau at mid short side).
    """
    h = b / nb
    na = round(a / h)
    nx, ny = na - 1, nb - 1
    ex = np.ones(nx)
    ey = np.ones(ny)
    dx = sp.diags([ex[:-1], -2 * ex, ex[:-1]], [-1, 0, 1]) / h**2
    dy = sp.diags([ey[:-1], -2 * ey, ey[:-1]], [-1, 0, 1]) / h**2
    lap = sp.kron(sp.eye(ny), dx) + sp.kron(dy, sp.eye(nx))
    phi = spla.spsolve(lap.tocsc(), -2.0 * np.ones(nx * ny)).reshape(ny, nx)
    full = np.zeros((ny + 2, nx + 2))
    full[1:-1, 1:-1] = phi
    j = 2.0 * h * h * full.sum()  # trapezoid = sum (boundary values are zero)
    # one-sided second-order derivative at the boundary midpoints
    iy, ix = (ny + 1) // 2, (nx + 1) // 2
    tau_long = (4 * full[1, ix] - full[2, ix]) / (2 * h)  # at y = -b/2 (long side)
    tau_short = (4 * full[iy, 1] - full[iy, 2]) / (2 * h)  # at x = -a/2 (short side)
    return j, tau_long, tau_short


def test_against_finite_difference_prandtl() -> None:
    # Independent check of J, tau_long and tau_short (the latter derived in sections.py):
    # Richardson extrapolation of two FD grids (O(h^2)) of the Prandtl problem, a/b = 2.5.
    a, b = 2.5, 1.0
    r1 = _prandtl_fd(a, b, 20)
    r2 = _prandtl_fd(a, b, 40)
    ext = [(4 * y - x) / 3 for x, y in zip(r1, r2, strict=True)]
    beta, alpha, alpha_s = rectangular_torsion_coefficients(a, b)
    j = beta * a * b**3
    # T = G theta' J = J here; tau = T/(alpha a b^2)
    assert ext[0] == pytest.approx(j, rel=2e-4)
    assert ext[1] == pytest.approx(j / (alpha * a * b * b), rel=2e-3)
    assert ext[2] == pytest.approx(j / (alpha_s * a * b * b), rel=2e-3)


def test_torsion_shear_and_properties() -> None:
    sec = RectangularSection(2e-4, 5e-5)
    tl, ts = sec.torsion_shear_stress(1e-6)
    assert tl == pytest.approx(1e-6 / (sec.alpha * 2e-4 * 5e-5**2), rel=1e-15)
    assert ts < tl
    assert sec.Iy == pytest.approx(2e-4 * 5e-5**3 / 12, rel=1e-15)
    assert sec.Iz == pytest.approx(5e-5 * 2e-4**3 / 12, rel=1e-15)
    with pytest.raises(ModelError):
        RectangularSection(-1.0, 1.0)
    with pytest.raises(ModelError):
        GeneralSection(1.0, 1.0, 0.0, 1.0)
