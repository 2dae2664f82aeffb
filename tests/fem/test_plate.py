"""Verification of the Reissner–Mindlin (Arnold–Falk) plate against closed-form results."""

from __future__ import annotations

import numpy as np
import pytest
import skfem as fe

from flexure.fem import (
    IsotropicMaterial,
    ModelError,
    PlateOptions,
    RigidRotation,
    richardson,
    solve_plate,
    write_plate_result,
)

MAT = IsotropicMaterial(193e9, 0.3)
T38 = 38e-6


def beta_sv(a: float, b: float) -> float:
    """Saint-Venant beta for a rectangle a x b (a >= b), Timoshenko & Goodier §109."""
    n = np.arange(1, 80, 2)
    return (1 - (192 / np.pi**5) * (b / a) * np.sum(np.tanh(n * np.pi * a / (2 * b)) / n**5)) / 3


def j_rm(b: float, t: float, kappa: float = 5 / 6) -> float:
    """Reissner–Mindlin strip torsion constant (closed form derived in fem._continuum._plate)."""
    x = np.sqrt(12 * kappa) / t * b / 2
    return b * t**3 / 3 * (1 - np.tanh(x) / x)


def _square(n: int, a: float = 1.0) -> fe.MeshTri:
    return fe.MeshTri.init_tensor(np.linspace(0, a, n + 1), np.linspace(0, a, n + 1))


def _centre_w(n: int, t: float, kind: str) -> float:
    m = _square(n)
    bf = m.boundary_facets()
    kw = {"simply_supported_facets": bf} if kind == "ss" else {"clamped_facets": bf}
    r = solve_plate(m, t, MAT, pressure=1.0, **kw)
    D = MAT.E * t**3 / (12 * (1 - MAT.nu**2))
    i = int(np.argmin(np.linalg.norm(r.points - 0.5, axis=1)))
    return r.w[i] * D  # = alpha q a^4 with q = a = 1


# Timoshenko & Woinowsky-Krieger, Theory of Plates and Shells, tables 8 and 35:
# alpha = 0.0040624 (simply supported), 0.00126532 (clamped); tolerance 1 %.
@pytest.mark.parametrize(("kind", "alpha"), [("ss", 0.0040624), ("cl", 0.00126532)])
def test_square_plate_centre_deflection_thin(kind: str, alpha: float) -> None:
    w = _centre_w(32, 1e-3, kind)  # t/a = 1e-3: Kirchhoff limit
    assert abs(w / alpha - 1) < 0.01


@pytest.mark.parametrize(("kind", "alpha"), [("ss", 0.0040624), ("cl", 0.00126532)])
def test_square_plate_convergence_rate_and_richardson(kind: str, alpha: float) -> None:
    ns = [8, 16, 32]
    vals = [_centre_w(n, 1e-3, kind) for n in ns]
    errs = np.abs(np.array(vals) / alpha - 1)
    rates = np.log2(errs[:-1] / errs[1:])
    # Arnold & Falk (1989): w converges as O(h^2) in L2; measured rate ~2.1
    assert np.all(rates > 1.7), rates
    rr = richardson([1 / n for n in ns], vals)
    assert 1.7 < rr.order[0] < 2.5
    # extrapolated value agrees with the series better than the finest mesh
    assert abs(rr.value[0] / alpha - 1) < 0.3 * errs[-1] + 2e-4


def test_no_shear_locking() -> None:
    # t/a = 1e-5 must give the same (Kirchhoff) result as t/a = 1e-3 (uniform convergence)
    w3 = _centre_w(16, 1e-3, "cl")
    w5 = _centre_w(16, 1e-5, "cl")
    assert abs(w5 / w3 - 1) < 2e-3


def _strip(L: float, b: float, ny: int, grade: bool = True):
    """Strip along x: clamped pad [0, p] (tag 1), free length L, driven pad (tag 2)."""
    p, h = b / 2, b / ny

    def seg(x0: float, x1: float) -> np.ndarray:
        return np.linspace(x0, x1, max(2, int(np.ceil((x1 - x0) / h))) + 1)

    xs = np.unique(np.concatenate([seg(0, p), seg(p, L + p), seg(L + p, L + 2 * p)]))
    s = np.linspace(-1, 1, ny + 1)
    ys = b / 2 * (np.sin(np.pi / 2 * s) if grade else s)  # graded towards the free edges
    m = fe.MeshTri.init_tensor(xs, ys)
    c = m.p[:, m.t].mean(axis=1)
    tags = np.zeros(m.nelements, dtype=int)
    tags[c[0] < p] = 1
    tags[c[0] > L + p] = 2
    return m, tags


def _plate_gj(b: float, t: float, ny: int, kappa: float = 5 / 6) -> float:
    """GJ from two lengths: 1/k = L/GJ + c_end, so the clamp (warping) end effect cancels."""
    Ls = [2 * b + 4 * t, 4 * b + 8 * t]
    ks = []
    for L in Ls:
        m, tags = _strip(L, b, ny)
        r = solve_plate(m, t, MAT, cell_tags=tags, clamped_regions=[1],
                        driven=RigidRotation(2, (0.0, 0.0), (1.0, 0.0), 1e-3),
                        options=PlateOptions(shear_correction=kappa))
        ks.append(r.stiffness)
    return (Ls[1] - Ls[0]) / (1 / ks[1] - 1 / ks[0])


@pytest.mark.parametrize("ratio", [2.6, 5.0, 20.0])
def test_strip_torsion_reissner_mindlin(ratio: float) -> None:
    t = T38
    b = ratio * t
    gj = _plate_gj(b, t, 16)
    # RM closed form (derivation in the _plate module docstring): discretisation only, 0.3 %
    assert abs(gj / (MAT.G * j_rm(b, t)) - 1) < 3e-3
    # Saint-Venant series (Timoshenko & Goodier §109): RM with kappa = 5/6 is within 0.5 %
    # of it for b/t >= 2.6 (measured -0.14 % at 2.6); tolerance 1 %
    assert abs(gj / (MAT.G * beta_sv(b, t) * b * t**3) - 1) < 0.01


def test_strip_torsion_kirchhoff_limit_is_too_stiff() -> None:
    # kappa -> inf is the Kirchhoff plate: J = b t^3 / 3 (no edge boundary layer), which is
    # 1/(3 beta) = 1.31 times the Saint-Venant value at b/t = 2.6; mesh cannot resolve the
    # vanishing boundary layer, tolerance 3 %
    t = T38
    b = 2.6 * t
    gj = _plate_gj(b, t, 8, kappa=1e6)
    assert abs(gj / (MAT.G * b * t**3 / 3) - 1) < 0.03
    assert gj / (MAT.G * beta_sv(b, t) * b * t**3) > 1.25


def test_pure_bending_stress_and_torque(tmp_path) -> None:
    # Driven pad turned about a y-parallel axis at mid-span: end slope theta and end
    # deflection theta L / 2, i.e. a cantilever under a pure end moment (Euler–Bernoulli,
    # M = E I theta / L, surface stress E t theta / (2 L)); the pads restrain the
    # anticlastic curvature locally, tolerance 2 % on torque, 1 % on mid-span stress.
    t = T38
    b = 2.6 * t
    L = 20 * b
    m, tags = _strip(L, b, 6, grade=False)
    p = b / 2
    theta = 1e-3
    r = solve_plate(m, t, MAT, cell_tags=tags, clamped_regions=[1],
                    driven=RigidRotation(2, (p + L / 2, 0.0), (0.0, 1.0), theta))
    EI = MAT.E * b * t**3 / 12
    # the torque is the work conjugate of the drive angle, so k = T / theta > 0
    assert abs(r.stiffness / (EI / L) - 1) < 0.02
    mid = np.abs(r.points[:, 0] - (p + L / 2)) < 1e-12
    sig = MAT.E * t * theta / (2 * L)
    assert np.allclose(r.von_mises_top[mid], sig, rtol=0.01)
    assert np.allclose(r.von_mises_bottom[mid], sig, rtol=0.01)
    assert np.allclose(r.stress_top[mid, 0], -r.stress_bottom[mid, 0])
    # output round trip
    import meshio

    for suffix in (".vtu", ".xdmf"):
        f = write_plate_result(tmp_path / f"plate{suffix}", r)
        back = meshio.read(f)
        assert np.allclose(back.point_data["von_mises_top"], r.von_mises_top)
    # The two files asked for (XDMF may add its heavy-data sidecar), no temporary left.
    names = {x.name for x in tmp_path.iterdir()}
    assert {"plate.vtu", "plate.xdmf"} <= names and names <= {"plate.vtu", "plate.xdmf",
                                                              "plate.h5"}


def test_plate_input_errors() -> None:
    m = _square(2)
    with pytest.raises(ModelError):
        solve_plate(m, 1e-3, MAT, pressure=1.0)  # no supports
    with pytest.raises(ModelError):
        solve_plate(m, 1e-3, MAT, clamped_regions=[1])  # no tags
