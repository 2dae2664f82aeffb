"""The compiled solid pattern and linear stiffness against their array versions, and the
cvxopt matrix built from CCS arrays against cvxopt's own triplet constructor.

References: the array versions (``fem/_continuum/_assembly.py``, ``_JIT[:] = [None]``),
which ``test_solid_assembly.py`` checks against scikit-fem's generic forms; cvxopt's
``spmatrix(V, I, J)``.  Integer arrays must be equal; the stiffness, summed in another
order, to 1e-13 of its largest entry (observed ~4e-16).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
import skfem as fe
from skfem.models.elasticity import linear_elasticity

from flexure.fem import IsotropicMaterial
from flexure.fem._continuum import _assembly, _cvxopt_ccs
from flexure.fem._continuum._assembly import BlockPattern, assemble_svk

MAT = IsotropicMaterial(193e9, 0.3)
ARRAYS = ("indptr", "indices", "ff_indptr", "ff_indices", "ff_take", "nind", "pair", "perm")


def _mesh(hex_: bool) -> fe.Mesh:
    cls = fe.MeshHex if hex_ else fe.MeshTet
    m = cls.init_tensor(np.linspace(0, 3.0, 5), np.linspace(0, 2.0, 4), np.linspace(0, 1.0, 3))
    rng = np.random.default_rng(3)
    return cls(m.p + 0.1 * rng.uniform(-1, 1, m.p.shape), m.t)


def _patterns(basis: fe.CellBasis, extra_nodes: int, free: np.ndarray
              ) -> tuple[BlockPattern, BlockPattern]:
    n = basis.N + extra_nodes
    compiled = BlockPattern(basis.element_dofs, n, free)
    saved = list(_assembly._JIT)
    _assembly._JIT[:] = [None]
    try:
        arrays = BlockPattern(basis.element_dofs, n, free)
    finally:
        _assembly._JIT[:] = saved
    return compiled, arrays


@pytest.mark.parametrize("hex_", [False, True], ids=["TetP2", "HexS2"])
@pytest.mark.parametrize("extra_nodes", [0, 2], ids=["all-used", "unused-nodes"])
def test_compiled_pattern_equals_array_pattern(hex_: bool, extra_nodes: int) -> None:
    m = _mesh(hex_)
    b = fe.CellBasis(m, fe.ElementHex2() if hex_ else fe.ElementTetP2())
    n = b.N + extra_nodes
    rng = np.random.default_rng(0)
    free = np.flatnonzero(rng.uniform(size=n) > 0.3)  # any subset, unused nodes included
    compiled, arrays = _patterns(b, extra_nodes, free)
    assert compiled.nnz == arrays.nnz and compiled.nf == arrays.nf
    for name in ARRAYS:
        a, r = getattr(compiled, name), getattr(arrays, name)
        assert a.shape == r.shape and np.array_equal(a, r), name
    for name in ("indptr", "indices", "ff_indptr", "ff_indices", "ff_take"):
        assert getattr(compiled, name).dtype == getattr(arrays, name).dtype, name


@pytest.mark.parametrize("hex_", [False, True], ids=["TetP2", "HexS2"])
def test_compiled_stiffness_equals_array_stiffness_and_skfem(hex_: bool) -> None:
    m = _mesh(hex_)
    el = fe.ElementHexS2() if hex_ else fe.ElementTetP2()
    b = fe.CellBasis(m, el, intorder=4 if hex_ else 2)
    G = np.ascontiguousarray(np.stack([b.basis[i][0].grad for i in range(b.Nbfun)])
                             .transpose(3, 2, 0, 1))
    dx = np.ascontiguousarray(b.dx.T)
    gd = (3 * b.element_dofs.T[:, :, None] + np.arange(3)).reshape(-1, 3 * b.Nbfun)
    lam, mu = MAT.lame
    free = np.arange(b.N)
    compiled, arrays = _patterns(b, 0, free)
    _, d1 = assemble_svk(compiled, G, dx, gd, lam, mu, None)
    saved = list(_assembly._JIT)
    _assembly._JIT[:] = [None]
    try:
        _, d0 = assemble_svk(arrays, G, dx, gd, lam, mu, None)
    finally:
        _assembly._JIT[:] = saved
    assert d0 is not None and d1 is not None
    assert np.abs(d1 - d0).max() <= 1e-13 * np.abs(d0).max()
    ib = fe.Basis(m, fe.ElementVector(el), quadrature=(b.X, b.W))
    ref = fe.asm(linear_elasticity(lam, mu), ib).tocsr()
    K = compiled.matrix(d1)
    assert abs(K - ref).max() <= 1e-12 * abs(ref).max()


def _lower(n: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    a = sp.random(n, n, density=0.2, random_state=rng, format="csr")
    a = sp.tril(a + a.T + sp.eye(n) * n, format="csc")
    a.sort_indices()
    return a.indptr, a.indices, a.data


@pytest.mark.parametrize("n", [0, 1, 7, 60])
def test_ccs_matrix_equals_the_triplet_constructor(n: int) -> None:
    pytest.importorskip("cvxopt")
    colptr, rowind, values = _lower(n, n) if n else (np.zeros(1, int), np.zeros(0, int),
                                                     np.zeros(0))
    got = _cvxopt_ccs.ccs_matrix(n, colptr, rowind.astype(np.int32), values)
    want = _cvxopt_ccs._triplets(n, colptr, rowind, values)
    assert got.size == want.size == (n, n) and got.typecode == "d"
    for a, b in zip(got.CCS, want.CCS, strict=True):
        assert list(a) == list(b)


def test_ccs_matrix_uses_the_direct_copy_here_and_falls_back(monkeypatch: pytest.MonkeyPatch
                                                              ) -> None:
    pytest.importorskip("cvxopt")
    import cvxopt
    import cvxopt.cholmod as cc

    # on the cvxopt this suite installs, the layout check passes (else the speed-up is lost)
    assert _cvxopt_ccs._allocator() is not None
    colptr, rowind, values = _lower(40, 1)
    direct = _cvxopt_ccs.ccs_matrix(40, colptr, rowind, values)
    monkeypatch.setattr(_cvxopt_ccs, "_allocator", lambda: None)
    fallback = _cvxopt_ccs.ccs_matrix(40, colptr, rowind, values)
    for a, b in zip(direct.CCS, fallback.CCS, strict=True):
        assert list(a) == list(b)
    # CHOLMOD solves with the directly built matrix as with scipy's dense solve
    full = sp.csc_matrix((values, rowind, colptr), shape=(40, 40))
    full = (full + sp.tril(full, -1).T).toarray()
    rhs = np.arange(40.0)
    f = cc.symbolic(direct, uplo="L")
    cc.numeric(direct, f)
    x = cvxopt.matrix(rhs.copy())
    cc.solve(f, x)
    assert np.allclose(np.array(x).ravel(), np.linalg.solve(full, rhs), rtol=1e-12, atol=0)


def test_ccs_matrix_rejects_inconsistent_arrays() -> None:
    colptr, rowind, values = _lower(5, 2)
    with pytest.raises(ValueError, match="inconsistent CCS arrays"):
        _cvxopt_ccs.ccs_matrix(5, colptr, rowind[:-1], values[:-1])
    with pytest.raises(ValueError, match="inconsistent CCS arrays"):
        _cvxopt_ccs.ccs_matrix(6, colptr, rowind, values)
