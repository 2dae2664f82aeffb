"""The vectorised solid assembly against scikit-fem's reference forms and finite differences."""

from __future__ import annotations

import numpy as np
import pytest
import skfem as fe
from skfem.models.elasticity import linear_elasticity

from flexure.fem import IsotropicMaterial, RigidRotation, SolidModel
from flexure.fem._continuum._assembly import assemble_svk

MAT = IsotropicMaterial(193e9, 0.3)
T38 = 38e-6


def _mesh(hex_: bool, distort: float = 0.15) -> fe.Mesh:
    """Small 3 x 2 x 2 block of a 38 um sheet, interior nodes randomly displaced so the
    hexahedra are not parallelepipeds (tetrahedra stay affine by construction)."""
    cls = fe.MeshHex if hex_ else fe.MeshTet
    m = cls.init_tensor(np.linspace(0, 3 * T38, 4), np.linspace(0, 2 * T38, 3),
                        np.linspace(-T38 / 2, T38 / 2, 3))
    rng = np.random.default_rng(1)
    p = m.p.copy()
    h = T38 / 2
    p += distort * h * rng.uniform(-1, 1, p.shape)
    return cls(p, m.t)


def _model(m: fe.Mesh) -> SolidModel:
    c = m.p[:, m.t].mean(axis=1)
    tags = np.where(c[0] < T38, 1, np.where(c[0] > 2 * T38, 2, 0))
    return SolidModel(m, MAT, cell_tags=tags, clamped_regions=[1],
                      driven=RigidRotation(2, (0, 0, 0), (1, 0, 0), 0.3))


@pytest.mark.parametrize("hex_", [False, True], ids=["TetP2", "HexS2"])
def test_linear_stiffness_equals_skfem_reference(hex_: bool) -> None:
    m = _mesh(hex_)
    model = _model(m)
    K = model.linear_stiffness()
    # same element and quadrature as the model, scikit-fem's generic bilinear form
    ib = fe.Basis(m, fe.ElementVector(model.element), quadrature=(model.basis.X, model.basis.W))
    lam, mu = MAT.lame
    Kref = fe.asm(linear_elasticity(lam, mu), ib).tocsr()
    assert K.shape == Kref.shape
    assert abs(K - Kref).max() <= 1e-12 * abs(Kref).max()
    # the stored pattern is canonical (sorted, no duplicates) and symmetric
    assert K.has_canonical_format
    assert abs(K - K.T).max() <= 1e-14 * abs(Kref).max()


@pytest.mark.parametrize("hex_", [False, True], ids=["TetP2", "HexS2"])
def test_free_block_equals_index_slicing(hex_: bool) -> None:
    model = _model(_mesh(hex_))
    K = model.linear_stiffness()
    f = model.free_dofs
    Kff = model.free_block(K)
    ref = K[f][:, f]
    assert Kff.shape == ref.shape
    assert abs(Kff - ref).max() == 0.0
    assert np.array_equal(Kff.indptr, ref.indptr)


def _reference_svk(model: SolidModel, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Straightforward SVK internal force and tangent (dense), loop over quadrature points
    (Bonet & Wood, ch. 8), for comparison with the vectorised kernel."""
    lam, mu = model.material.lame
    G, dx = model.G, model.dx  # (nloc, 3, ne, nq), (ne, nq)
    nloc, ne = G.shape[0], G.shape[2]
    U = u.reshape(-1, 3)[model.edofs]  # (nloc, ne, 3)
    eye = np.eye(3)
    fe_ = np.zeros((ne, nloc, 3))
    Ke = np.zeros((ne, nloc, 3, nloc, 3))
    for q in range(dx.shape[1]):
        g = G[:, :, :, q]
        F = eye[None] + np.einsum("aei,aJe->eiJ", U, g)
        E = 0.5 * (np.einsum("ekI,ekJ->eIJ", F, F) - eye[None])
        S = lam * np.trace(E, axis1=1, axis2=2)[:, None, None] * eye[None] + 2 * mu * E
        P = np.einsum("eiK,eKJ->eiJ", F, S)
        w = dx[:, q]
        fe_ += np.einsum("eiJ,aJe,e->eai", P, g, w)
        v = np.einsum("eiI,aIe->eai", F, g)
        Ke += np.einsum("e,eai,ebj->eaibj", lam * w, v, v)
        Ke += np.einsum("e,eij,aKe,bKe->eaibj", mu * w, np.einsum("eiK,ejK->eij", F, F), g, g)
        Ke += np.einsum("e,ebi,eaj->eaibj", mu * w, v, v)
        gSg = np.einsum("aIe,eIJ,bJe->eab", g, S, g)
        Ke += (w[:, None, None] * gSg)[:, :, None, :, None] * eye[None, None, :, None, :]
    n = model.ndof
    f = np.zeros(n)
    np.add.at(f, model.gdofs.ravel(), fe_.ravel())
    K = np.zeros((n, n))
    gd = model.gdofs
    for e in range(ne):
        K[np.ix_(gd[e], gd[e])] += Ke[e].reshape(3 * nloc, 3 * nloc)
    return f, K


def _large_motion(model: SolidModel, angle: float, amp: float) -> np.ndarray:
    """A rigid rotation about x plus a smooth random deformation (strains ~ amp)."""
    X = model.points
    R = np.array([[1, 0, 0], [0, np.cos(angle), -np.sin(angle)], [0, np.sin(angle), np.cos(angle)]])
    rng = np.random.default_rng(2)
    A = rng.standard_normal((3, 3)) * amp
    return (X @ (R - np.eye(3)).T + X @ A.T).ravel()


@pytest.mark.parametrize("hex_", [False, True], ids=["TetP2", "HexS2"])
def test_nonlinear_force_and_tangent_equal_reference(hex_: bool) -> None:
    model = _model(_mesh(hex_))
    u = _large_motion(model, 0.8, 0.05)
    f, K = model.internal_force_and_tangent(u)
    fr, Kr = _reference_svk(model, u)
    assert np.abs(f - fr).max() <= 1e-12 * np.abs(fr).max()
    assert K is not None
    assert np.abs(K.toarray() - Kr).max() <= 1e-12 * np.abs(Kr).max()
    f2, K2 = model.internal_force_and_tangent(u, tangent=False)
    assert K2 is None and np.array_equal(f2, f)


@pytest.mark.parametrize("hex_", [False, True], ids=["TetP2", "HexS2"])
def test_nonlinear_tangent_is_derivative_of_force(hex_: bool) -> None:
    # central differences with a random (rough) direction, nodal size 1e-6 of the motion:
    # truncation O(|grad d|^2) ~ 1e-10 relative, roundoff ~ 1e-12
    model = _model(_mesh(hex_))
    u = _large_motion(model, 1.0, 0.03)
    _, K = model.internal_force_and_tangent(u)
    assert K is not None
    rng = np.random.default_rng(3)
    for _ in range(3):
        d = rng.standard_normal(model.ndof)
        d *= 1e-6 * np.abs(u).max() / np.abs(d).max()
        fp, _ = model.internal_force_and_tangent(u + d, tangent=False)
        fm, _ = model.internal_force_and_tangent(u - d, tangent=False)
        fd = (fp - fm) / 2
        kd = K @ d
        assert np.linalg.norm(fd - kd) <= 1e-7 * np.linalg.norm(kd)


def test_nonlinear_tangent_at_rest_is_linear_stiffness() -> None:
    model = _model(_mesh(False))
    f, K = model.internal_force_and_tangent(np.zeros(model.ndof))
    Klin = model.linear_stiffness()
    assert K is not None
    assert np.abs(f).max() == 0.0
    assert abs(K - Klin).max() <= 1e-13 * abs(Klin).max()


def test_internal_force_is_invariant_under_rigid_rotation() -> None:
    # objectivity: a rigid rotation gives zero Green-Lagrange strain and zero force
    model = _model(_mesh(True))
    u = _large_motion(model, 1.2, 0.0)
    f, _ = model.internal_force_and_tangent(u, tangent=False)
    fs, _ = model.internal_force_and_tangent(_large_motion(model, 0.0, 1e-3), tangent=False)
    assert np.abs(f).max() <= 1e-9 * np.abs(fs).max()


def test_assembly_independent_of_chunk_size() -> None:
    model = _model(_mesh(False))
    lam, mu = MAT.lame
    U = _large_motion(model, 0.5, 0.02).reshape(-1, 3)[model.edofs.T]
    f1, d1 = assemble_svk(model.pattern, model._Gq, model._dxq, model.gdofs, lam, mu, U)
    f2, d2 = assemble_svk(model.pattern, model._Gq, model._dxq, model.gdofs, lam, mu, U,
                          chunk=7)
    assert f1 is not None and f2 is not None and d1 is not None and d2 is not None
    assert np.abs(f1 - f2).max() <= 1e-13 * np.abs(f1).max()
    assert np.abs(d1 - d2).max() <= 1e-13 * np.abs(d1).max()
