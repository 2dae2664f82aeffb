"""The plate element in closed form against scikit-fem's bases and quadrature.

:mod:`flexure.fem._continuum._plate_arrays` writes the Arnold–Falk element's matrices
from each triangle's barycentric gradients; the reference is the same element assembled
by scikit-fem (``ElementTriCR``, ``ElementTriMini``, order-4 quadrature, which integrates
every term exactly), kept as the switchable path ``_CLOSED_FORM[:] = [False]``.  Matrices
agree to round-off (1e-13 of their largest entry; observed ~2e-15).  Solutions agree to
1e-7: scikit-fem's quadrature leaves round-off (~1e-16 of the entries) where the closed
form has exact zeros (the vertex-bubble bending terms), which the solve amplifies by the
thin plate's condition number (observed 1e-9 to 6e-9 on the paper's pivot; up to 2e-7
with the bubbles condensed, a system the solve's tolerance leaves as far from exact).

The bubbles' static condensation (the closed form's default) is held to the Schur
complement of the whole uncondensed system, formed with sparse algebra on the global
matrices (no per-triangle arithmetic), to round-off; the solutions with it to the
quadrature path's, as above.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse.linalg as spla
import skfem as fe

from flexure.fem import IsotropicMaterial, RigidRotation, solve_plate
from flexure.fem._continuum import _plate_arrays as P

MAT = IsotropicMaterial(193e9, 0.3)


def _meshes() -> list[fe.MeshTri]:
    rng = np.random.default_rng(3)
    m = fe.MeshTri.init_circle(3)
    jiggled = fe.MeshTri(m.p * np.array([[1.3e-3], [0.7e-3]])
                         + 2e-5 * rng.random(m.p.shape), m.t)
    tensor = fe.MeshTri.init_tensor(np.linspace(0, 2e-3, 9), np.linspace(0, 1e-3, 5))
    # vertex numbers out of order: the edge numbering must still be scikit-fem's
    perm = rng.permutation(tensor.nvertices)
    inv = np.argsort(perm)
    shuffled = fe.MeshTri(tensor.p[:, perm], inv[tensor.t])
    return [jiggled, tensor, shuffled]


@pytest.mark.parametrize("mesh", _meshes(), ids=["jiggled", "tensor", "shuffled"])
def test_edges_are_scikit_fems_facets(mesh: fe.MeshTri) -> None:
    facets, t2f = P.edges(mesh.t, mesh.nvertices)
    np.testing.assert_array_equal(facets, mesh.facets)
    np.testing.assert_array_equal(t2f, mesh.t2f)


@pytest.mark.parametrize("mesh", _meshes(), ids=["jiggled", "tensor", "shuffled"])
def test_closed_form_element_is_the_quadrature_element(mesh: fe.MeshTri) -> None:
    D, nu, alpha = 0.98, 0.3, 4.1e6
    a = P.plate_element(mesh, D, nu, alpha, condense=False)
    c = P._quadrature(mesh, D, nu, alpha, 4)
    assert (a.nw, a.nt) == (c.nw, c.nt)
    for x, y in ((a.K, c.K), (a.B, c.B)):
        assert abs(x - y).max() <= 1e-13 * abs(y).max()
    np.testing.assert_allclose(a.area, c.area, rtol=1e-14)
    np.testing.assert_array_equal(a.t2f, c.t2f)
    np.testing.assert_array_equal(a.rotation_dofs, c.rotation_dofs)
    np.testing.assert_allclose(a.edge_midpoints, c.edge_midpoints, rtol=0, atol=1e-18)
    rng = np.random.default_rng(5)
    w, tx, ty = rng.normal(size=a.nw), rng.normal(size=a.nt), rng.normal(size=a.nt)
    for x, y in zip(a.at_vertices(w, tx, ty), c.at_vertices(w, tx, ty), strict=True):
        assert x.shape == y.shape == (mesh.nelements, 3)
        np.testing.assert_allclose(x, y, rtol=0, atol=1e-12 * np.abs(y).max())


@pytest.mark.parametrize("mesh", _meshes(), ids=["jiggled", "tensor", "shuffled"])
def test_condensed_element_is_the_schur_complement(mesh: fe.MeshTri) -> None:
    D, nu, alpha = 0.98, 0.3, 4.1e6
    full = P.plate_element(mesh, D, nu, alpha, condense=False)
    cond = P.plate_element(mesh, D, nu, alpha)
    n = full.nw + 2 * full.nt
    nv = mesh.nvertices
    bubbles = np.concatenate([full.nw + np.arange(nv, full.nt),
                              full.nw + full.nt + np.arange(nv, full.nt)])
    np.testing.assert_array_equal(np.sort(cond.condensed), bubbles)
    kept = np.setdiff1d(np.arange(n), bubbles)
    K = full.K.tocsc()
    kbb = K[bubbles][:, bubbles].tocsc()
    x = spla.spsolve(kbb, K[bubbles][:, kept].toarray())  # k_bb^-1 k_bc
    schur = K[kept][:, kept].toarray() - K[kept][:, bubbles] @ x
    scale = abs(full.K).max()
    assert np.abs(cond.K[kept][:, kept].toarray() - schur).max() <= 1e-12 * scale
    assert abs(cond.K[bubbles]).max() == 0 and abs(cond.K[:, bubbles]).max() == 0
    b = full.B.tocsc()
    shear = b[:, kept].toarray() - b[:, bubbles] @ x
    assert np.abs(cond.B[:, kept].toarray() - shear).max() <= 1e-12 * abs(full.B).max()
    assert abs(cond.B[:, bubbles]).max() == 0


def _solve(mesh: fe.MeshTri) -> list[object]:
    """A plate clamped on its left edge, turned on its right edge's strip and pressed,
    and, separately, a simply supported square under pressure."""
    x = mesh.p[0]
    tags = np.zeros(mesh.nelements, dtype=np.int64)
    cx = x[mesh.t].mean(axis=0)
    tags[cx < 0.25e-3] = 1
    tags[cx > 1.75e-3] = 2
    turned = solve_plate(mesh, 38e-6, MAT, cell_tags=tags, clamped_regions=[1],
                         driven=RigidRotation(2, (0.0, 0.0), (1.0, 0.0), 0.1), pressure=3e3)
    square = fe.MeshTri.init_tensor(np.linspace(0, 1, 9), np.linspace(0, 1, 9))
    ss = solve_plate(square, 1e-3, MAT, pressure=1.0,
                     simply_supported_facets=square.boundary_facets())
    return [turned, ss]


def test_solutions_agree_with_the_quadrature_path() -> None:
    mesh = fe.MeshTri.init_tensor(np.linspace(0, 2e-3, 17), np.linspace(0, 1e-3, 9))
    new = _solve(mesh)
    P._CLOSED_FORM[:] = [False]
    try:
        ref = _solve(mesh)
    finally:
        P._CLOSED_FORM[:] = [True]
    for r, n in zip(ref, new, strict=True):
        for name in ("w", "rotations", "moments", "shear_forces", "von_mises_top",
                     "w_edge"):
            x, y = getattr(n, name), getattr(r, name)
            np.testing.assert_allclose(x, y, rtol=0, atol=1e-7 * np.abs(y).max(),
                                       err_msg=name)
        for name in ("reaction_torque", "stiffness"):
            x, y = getattr(n, name), getattr(r, name)
            assert np.isnan(x) == np.isnan(y)
            if not np.isnan(y):
                assert abs(x / y - 1) < 1e-7, name


@pytest.mark.parametrize("mesh", _meshes(), ids=["jiggled", "tensor", "shuffled"])
def test_closed_form_condensation_is_the_per_triangle_schur_complement(
        mesh: fe.MeshTri) -> None:
    """condensed_plate_arrays (the bubbles as a 2 x 2 reduction of the shear modulus)
    against condense_bubbles (the general Schur complement of each 11 x 11 matrix, by
    its 2 x 2 inverse): the same unknowns, stiffness and shear map to round-off."""
    D, nu, alpha = 0.98, 0.3, 4.1e6
    facets, t2f = P.edges(mesh.t, mesh.nvertices)
    nw = facets.shape[1]
    dofs, k, shear = P.condense_bubbles(P.plate_arrays(mesh.p, mesh.t, t2f, nw, D, nu, alpha))
    c = P.condensed_plate_arrays(mesh.p, mesh.t, t2f, nw, D, nu, alpha)
    np.testing.assert_array_equal(c.dofs, dofs)
    assert np.abs(c.stiffness - k).max() <= 1e-13 * np.abs(k).max()
    assert np.abs(c.shear - shear).max() <= 1e-13 * np.abs(shear).max()
    np.testing.assert_array_equal(c.stiffness, np.transpose(c.stiffness, (0, 2, 1)))
