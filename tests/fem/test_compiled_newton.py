"""The compiled pieces of the Newton loop against their array (NumPy, SciPy, LAPACK) versions.

Besides the element kernel (``test_corotational_jit.py``), three more steps of every Newton
iteration run compiled where Numba imports: the rigid-link reduction and assembly
(:meth:`System.internal`), the banded LU and its solve (:class:`FreeSolver`, LAPACK's
``dgbtf2``/``dgbtrs`` as loops) and the configuration update (:meth:`Evaluator.apply`).
Each is held here to the array version it replaces, which runs without Numba: SciPy's
LAPACK, ``np.bincount``, ``np.add.at`` and the vectorised Rodrigues formula.  States are
far from equilibrium (random positions and rotations, spins up to ~1.5 rad), on the
paper's pivot's beam network (37 rigid-link slaves) and with dead loads on slaves.
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.linalg.lapack import dgbtrf, dgbtrs

import flexure
from flexure import fem
from flexure.fem import SingularMatrixError
from flexure.fem._frame import _corotational as C
from flexure.fem._frame._assembly import FreeSolver
from flexure.fem._frame._nonlinear import Evaluator
from flexure.fem._frame._rotations import rotation_matrix
from flexure.models._beam_model import build_beam_model
from flexure.models._options import BeamModelOptions

pytest.importorskip("numba")

# Both versions round differently only where sums run in another order (3-term dot
# products, BLAS against loops): each array to 1e-13 of its largest entry (observed
# below 1e-15).
RTOL = 1e-13


@pytest.fixture()
def numpy_only(monkeypatch: pytest.MonkeyPatch):  # type: ignore[no-untyped-def]
    """A function that switches every compiled piece off (the ``_KERNEL`` switch)."""
    def off() -> None:
        monkeypatch.setattr(C, "_KERNEL", [None])
    return off


def _pivot(slave_loads: bool = False) -> tuple[Evaluator, np.ndarray, np.ndarray]:
    bm = build_beam_model(flexure.bhushan_tomlin(), BeamModelOptions(elements_per_beam=4))
    m, out = bm.model, bm.output_node
    rot = np.concatenate([np.zeros(3), bm.axis_direction])
    forces = {}
    if slave_loads:  # dead loads on a few slaves (the offset terms of the tangent)
        slaves = np.flatnonzero(m.master != np.arange(m.n_nodes))[:5]
        forces = {int(s): [1e-3, -2e-3, 5e-4, 0.0, 0.0, 0.0] for s in slaves}
    lc = bm.clamped_loads(prescribed={out: 0.7 * rot}, forces=forces)
    ev = Evaluator(m, lc)
    rng = np.random.default_rng(11)
    x = np.array(m.nodes) + rng.normal(size=m.nodes.shape) * 2e-5
    r = rotation_matrix(rng.normal(size=(m.n_nodes, 3)) * 0.5)
    ev.update_slaves(x, r)
    return ev, x, r


def _close(a: np.ndarray, b: np.ndarray, name: str) -> None:
    np.testing.assert_allclose(a, b, rtol=0, atol=RTOL * np.max(np.abs(b)), err_msg=name)


@pytest.mark.parametrize("slave_loads", [False, True])
def test_compiled_reduction_and_assembly_match_numpy(numpy_only, slave_loads: bool) -> None:  # type: ignore[no-untyped-def]
    ev, x, r = _pivot(slave_loads)
    assert ev.sys.slaves.size > 30 and ev.sys.slave_elems.size > 30
    fi, fe, data, _ = ev.evaluate(x, r, 0.6)
    fi0, _, _, _ = ev.evaluate(x, r, 0.6, tangent=False)
    numpy_only()
    fi_n, fe_n, data_n, _ = ev.evaluate(x, r, 0.6)
    _close(fi, fi_n, "forces")
    _close(fi0, fi_n, "forces without the tangent")
    _close(fe, fe_n, "external forces")
    assert data is not None and data_n is not None
    _close(data, data_n, "tangent")
    if slave_loads:  # the offset terms are there: without the slaves' loads they differ
        ev2, _, _ = _pivot(False)
        _, _, data2, _ = ev2.evaluate(x, r, 0.6)
        assert data2 is not None
        s = ev.sys
        loaded = np.any(ev.loads.forces[s.slaves] != 0.0, axis=1)
        off = x[s.slaves] - x[s.slave_master]
        size = np.max(np.linalg.norm(off[loaded], axis=1)) * 0.6 * 2e-3  # |a| lam |f|
        assert np.max(np.abs(data2 - data)) > 0.1 * size


def test_compiled_update_matches_numpy(numpy_only) -> None:  # type: ignore[no-untyped-def]
    ev, x, r = _pivot()
    s = ev.sys
    rng = np.random.default_rng(12)
    delta = rng.normal(size=s.ndof) * np.tile([1e-5] * 3 + [0.5] * 3, s.ndof // 6)
    delta.reshape(-1, 6)[::7, 3:] *= 1e-5  # spins below 1e-4 rad: the series branch
    assert np.any(ev.full_rot)  # the output pad's prescribed rotation is set exactly
    out = []
    for switch in (False, True):
        if switch:
            numpy_only()
        xx, rr = x.copy(), r.copy()
        ev.apply(xx, rr, delta, 0.45)
        out.append((xx, rr))
    (xc, rc), (xn, rn) = out
    _close(xc, xn, "positions")
    _close(rc, rn, "rotations")
    # and what it computes: orthonormal rotations, slaves rigidly attached
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", rc, rc),
                               np.broadcast_to(np.eye(3), rc.shape), atol=1e-14)
    np.testing.assert_allclose(xc[s.slaves], xc[s.slave_master]
                               + np.einsum("sij,sj->si", rc[s.slave_master], s.r0), atol=1e-18)


def _band(n: int, bw: int, seed: int, dominant: bool) -> sp.csc_matrix:
    rng = np.random.default_rng(seed)
    a = np.zeros((n, n))
    for k in range(-bw, bw + 1):
        a += np.diag(rng.normal(size=n - abs(k)), k)
    if dominant:
        a += np.diag(np.full(n, 4.0 * bw))
    a[(np.abs(a) < 0.3) & ~np.eye(n, dtype=bool)] = 0.0  # a sparse band, as a network's
    return sp.csc_matrix(a)


def _sub(mat: sp.csc_matrix) -> tuple:
    mat.sort_indices()
    return (np.arange(mat.nnz), mat.indices.astype(np.int64), mat.indptr.astype(np.int64),
            mat.shape[0], mat.shape[0])


@pytest.mark.parametrize("dominant", [True, False])  # False: row interchanges
def test_compiled_banded_lu_matches_lapack(numpy_only, dominant: bool) -> None:  # type: ignore[no-untyped-def]
    from flexure.fem._frame._banded_jit import gbtrf, gbtrs

    mat = _band(300, 9, seed=4, dominant=dominant)
    solver = FreeSolver(_sub(mat))
    assert solver.banded
    rhs = np.random.default_rng(5).normal(size=(300, 3))
    x = solver.factor(mat.data)(rhs)
    x1 = solver.factor(mat.data)(rhs[:, 0])
    numpy_only()
    x_ref = solver.factor(mat.data)(rhs)
    _close(x, x_ref, "solution")
    _close(x1, x_ref[:, 0], "one right-hand side")
    np.testing.assert_allclose(mat @ x, rhs, atol=1e-12 * np.max(np.abs(rhs)))
    # the factors themselves, against dgbtrf on the same band
    bw = solver.bw
    flat = np.zeros((3 * bw + 1) * solver.n)
    flat[solver.ab_flat] = mat.data[solver.keep]
    abt = flat.reshape(solver.n, 3 * bw + 1)
    lub, piv, info = dgbtrf(abt.T.copy(order="F"), bw, bw)
    mine, ipiv = abt.copy(), np.empty(solver.n, dtype=np.int64)
    assert gbtrf(mine, bw, bw, ipiv) == info == 0
    np.testing.assert_array_equal(ipiv, piv)
    assert dominant or np.any(ipiv != np.arange(solver.n))
    np.testing.assert_allclose(mine.T, lub, rtol=0, atol=RTOL * np.max(np.abs(lub)))
    b = np.ascontiguousarray(rhs.T)
    gbtrs(mine, bw, bw, ipiv, b)
    _close(b.T, dgbtrs(lub, bw, bw, rhs, piv)[0], "gbtrs")


def test_compiled_banded_lu_finds_a_mechanism(numpy_only) -> None:  # type: ignore[no-untyped-def]
    """A singular matrix (two equal rows and columns: a mechanism) is refused by both."""
    a = _band(60, 4, seed=6, dominant=True).toarray()
    a[:, 30] = a[:, 29]  # two equal columns and rows: rank 59
    a[30, :] = a[29, :]
    mat = sp.csc_matrix(a)
    solver = FreeSolver(_sub(mat))
    for switch in (False, True):
        if switch:
            numpy_only()
        with pytest.raises(SingularMatrixError):
            solver.factor(mat.data)


def test_csc_products_match_scipy(numpy_only) -> None:  # type: ignore[no-untyped-def]
    ev, x, r = _pivot()
    _, _, data, _ = ev.evaluate(x, r, 0.6)
    assert data is not None
    s = ev.sys
    v = np.random.default_rng(7).normal(size=s.ndof)
    xf = np.random.default_rng(8).normal(size=(s.free_idx.size, 2))
    got = s.abs_product(data, v), s.solver.residual(data, xf, xf)
    numpy_only()
    ref = s.abs_product(data, v), s.solver.residual(data, xf, xf)
    np.testing.assert_allclose(ref[0], abs(s.matrix(data)) @ v, rtol=1e-13)
    _close(got[0], ref[0], "|K| v")
    _close(got[1], ref[1], "b - K_ff x")


def test_condensed_stiffness_reuses_the_solvers_factorisation() -> None:
    """At a converged state, the pad stiffness from the solver's own factors equals the one
    from a new factorisation, and a pickled state drops the factors."""
    import dataclasses

    bm = build_beam_model(flexure.bhushan_tomlin(), BeamModelOptions(elements_per_beam=4))
    m, out = bm.model, bm.output_node
    rot = np.concatenate([np.zeros(3), bm.axis_direction])
    loads = bm.clamped_loads(prescribed={out: rot * np.pi / 3})
    state = fem.solve_frame_nonlinear(m, loads, n_steps=3).final
    assert state.tangent_factor is not None
    k = fem.frame_condensed_stiffness(m, loads, out, state)
    fresh = fem.frame_condensed_stiffness(
        m, loads, out, dataclasses.replace(state, tangent_factor=None))
    np.testing.assert_allclose(k, fresh, rtol=0, atol=1e-12 * np.max(np.abs(fresh)))
    back = pickle.loads(pickle.dumps(state))
    assert back.tangent_factor is None
    np.testing.assert_array_equal(back.positions, state.positions)
    np.testing.assert_allclose(fem.frame_condensed_stiffness(m, loads, out, back), k,
                               rtol=0, atol=1e-12 * np.max(np.abs(k)))


def test_chord_placement_is_the_weighted_least_squares_fit() -> None:
    """The predictor's chord placement against a dense solve of its own definition:
    free translations minimising ``sum EA/L |x_j - x_i - c_e|^2 + mu |x - x_lin|^2``."""
    ev, _, _ = _pivot()
    m, s = ev.model, ev.sys
    x0 = np.array(m.nodes, dtype=float)
    r0 = np.broadcast_to(np.eye(3), (m.n_nodes, 3, 3)).copy()
    rng = np.random.default_rng(9)
    delta = rng.normal(size=s.ndof) * np.tile([1e-6] * 3 + [0.2] * 3, s.ndof // 6)
    delta[s.fixed] = 0.0
    x, r = x0.copy(), r0.copy()
    ev.apply(x, r, delta, 0.0)
    x_lin = x.copy()
    assert ev.place_chords(x, r, x0, delta)
    cs = ev._chords
    assert cs is not None
    # the wanted chords, recomputed as the docstring defines them
    ni, dn = s.node_ind, delta.reshape(-1, 6)
    spin, du = dn[ni, 3:], dn[ni, :3].copy()
    du[s.slaves] += np.cross(spin[s.slaves], x0[s.slaves] - x0[s.slave_master])
    i, j = cs.i, cs.j
    dc, om = du[j] - du[i], 0.5 * (spin[i] + spin[j])
    t = np.linalg.norm(om, axis=1)
    a, b = np.sin(t) / t, (1 - np.cos(t)) / t**2
    off = x_lin - x_lin[m.master]
    chord = x0[j] - x0[i] + a[:, None] * dc + b[:, None] * np.cross(om, dc)
    chord -= off[j] - off[i]
    w = (ev.ea / m.lengths)[np.flatnonzero(ni[m.elements[:, 0]] != ni[m.elements[:, 1]])]
    n = s.indep.size
    inc = np.zeros((i.size, n))
    inc[np.arange(i.size), ni[j]] += 1.0
    inc[np.arange(i.size), ni[i]] -= 1.0
    lap = inc.T @ (w[:, None] * inc)
    for c in range(3):
        fr = ~ev.fix_t[:, c]
        xc = x_lin[s.indep, c].copy()
        rhs = (inc.T @ (w * chord[:, c]))[fr] - lap[np.ix_(fr, ~fr)] @ xc[~fr] + cs.mu * xc[fr]
        want = np.linalg.solve(lap[np.ix_(fr, fr)] + cs.mu * np.eye(int(fr.sum())), rhs)
        np.testing.assert_allclose(x[s.indep[fr], c], want, rtol=0,
                                   atol=1e-9 * np.max(np.abs(want)))
