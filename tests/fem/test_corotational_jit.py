"""The compiled co-rotational kernel against the NumPy reference.

Every frame test (the exact circle of an end moment, the consistent tangent against finite
differences, invariance, buckling, the CalculiX cross-checks) runs through
:func:`corotational`, which uses the compiled kernel where Numba imports; these tests hold
it to :func:`corotational_numpy`, the same formulation in array operations, on states far
from equilibrium: large chord turns and local rotations up to ~3 rad, where the logarithm
takes its near-pi branch.
"""

from __future__ import annotations

import numpy as np
import pytest

from flexure.fem._frame import _corotational as C
from flexure.fem._frame._rotations import rotation_matrix

# Round-off of both kernels: the sums differ in order only.  Each array is compared to
# 1e-11 of its own largest entry (observed: below 1e-13 on these states).
RTOL = 1e-11


def _states(m: int, seed: int, spread: float) -> tuple[np.ndarray, ...]:
    """``m`` elements of random geometry, stiffness and nodal rotations (|theta| <= spread)."""
    rng = np.random.default_rng(seed)
    x1 = rng.normal(size=(m, 3)) * 1e-3
    x2 = x1 + rng.normal(size=(m, 3)) * 2e-4
    l0 = np.linalg.norm(x2 - x1, axis=1) * rng.uniform(0.98, 1.02, m)
    frames0 = rotation_matrix(rng.normal(size=(m, 3)))
    axis = rng.normal(size=(m, 2, 3))
    axis /= np.linalg.norm(axis, axis=2, keepdims=True)
    rot = rotation_matrix(axis * rng.uniform(0.0, spread, (m, 2, 1)))
    a = rng.normal(size=(m, 7, 7))
    k7 = np.einsum("mij,mkj->mik", a, a) * 1e-3 + np.eye(7) * 1e-3
    ea = rng.uniform(1e2, 1e3, m)
    return x1, x2, rot, frames0, l0, k7, ea


def _assert_same(ref: tuple, got: tuple) -> None:
    names = ("f", "k")
    for name, a, b in zip(names, ref[:2], got[:2], strict=True):
        if a is None:
            assert b is None
            continue
        np.testing.assert_allclose(b, a, rtol=0, atol=RTOL * np.max(np.abs(a)), err_msg=name)
    for name in ("d", "f", "frame", "length", "energy"):
        a, b = getattr(ref[2], name), getattr(got[2], name)
        scale = np.max(np.abs(a)) if np.any(a) else 1.0
        np.testing.assert_allclose(b, a, rtol=0, atol=RTOL * scale, err_msg=f"local {name}")


def test_the_compiled_kernel_is_the_one_used() -> None:
    pytest.importorskip("numba")
    assert C._compiled_kernel() is not None


@pytest.mark.parametrize("shallow", [False, True])
@pytest.mark.parametrize("tangent", [True, False])
def test_compiled_kernel_matches_numpy_far_from_equilibrium(shallow: bool, tangent: bool) -> None:
    pytest.importorskip("numba")
    args = _states(300, seed=3, spread=3.1)
    ref = C.corotational_numpy(*args, shallow, tangent)
    # the near-pi branch of the logarithm is taken by some elements (|theta| > ~2.69 rad)
    th = np.linalg.norm(ref[2].d[:, 1:].reshape(-1, 2, 3), axis=2)
    assert np.sum(th > 2.7) >= 5
    _assert_same(ref, C.corotational(*args, shallow, tangent))


@pytest.mark.parametrize("shallow", [False, True])
def test_compiled_kernel_matches_numpy_with_given_local_forces(shallow: bool) -> None:
    """The geometric part alone (buckling): given local forces, no material stiffness."""
    pytest.importorskip("numba")
    args = _states(100, seed=5, spread=1.0)
    fl = np.random.default_rng(6).normal(size=(100, 7)) * np.array([1.0] + [1e-6] * 6)
    ref = C.corotational_numpy(*args, shallow, True, local_forces=fl)
    got = C.corotational(*args, shallow, True, local_forces=fl)
    _assert_same(ref, got)
    assert np.all(got[2].energy == 0.0)
    np.testing.assert_array_equal(got[2].f, fl)  # the given forces, unchanged


def test_read_only_and_strided_inputs_use_the_one_compiled_signature() -> None:
    """Numba types read-only and non-contiguous arrays apart (each compiled again, some
    seconds); the wrapper hands the kernel one kind of array, the one the warm-up
    compiles."""
    pytest.importorskip("numba")
    from flexure.fem._frame._nonlinear import load_compiled

    load_compiled()  # the sweep workers' warm-up: the signature every call then uses
    kernel = C._compiled_kernel()
    n_sig = len(kernel.signatures)
    args = list(_states(20, seed=7, spread=0.5))
    C.corotational(*args, True)
    ro = [a.copy() for a in args]
    for a in ro:
        a.flags.writeable = False
    big = np.zeros((20, 6))
    big[:, ::2] = args[0]
    strided = [big[:, ::2], *args[1:]]
    ref = C.corotational_numpy(*args, True)
    _assert_same(ref, C.corotational(*ro, True))
    _assert_same(ref, C.corotational(*strided, True))
    assert len(kernel.signatures) == n_sig


def test_without_numba_the_numpy_kernel_runs(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    monkeypatch.setattr(C, "_KERNEL", [])
    monkeypatch.setitem(sys.modules, "flexure.fem._frame._corotational_jit", None)
    assert C._compiled_kernel() is None
    args = _states(10, seed=8, spread=0.5)
    f, k, _ = C.corotational(*args, False)
    f0, k0, _ = C.corotational_numpy(*args, False)
    np.testing.assert_array_equal(f, f0)
    np.testing.assert_array_equal(k, k0)
