"""The linear solid's whole solve against the floor: the bare factorisation of its own matrix.

Usage::

    python bench/bench_solid_floor.py [--sizes 6 8] [--solvers auto] [--repeat 3]

On the serpentine meshes of ``bench/bench_calculix.py`` (n = 6: 79,755 DOF; n = 8: 138,975
DOF; TetP2, 2 layers, base pad clamped, output pad turned 1e-3 rad), per back-end:

* **whole**: ``SolidModel`` set-up (basis, supports) plus :func:`fem.solve_solid` up to
  the reaction torque (``solver_info["linear_time"]``: assembly, boundary conditions,
  factorisation, solve with refinement and checks, torque), split into its parts;
* **floor**: the same constrained matrix ``K_ff`` and right-hand side, taken from the
  model, handed straight to the back-end: CHOLMOD (cvxopt) ``symbolic`` + ``numeric`` +
  one ``solve`` on the lower triangle already in cvxopt's format, or SciPy's ``splu``
  (the options :class:`fem.SPDSolver` uses) + one solve; the conversion to cvxopt's
  format is printed apart (``conv``: the lower triangle's CCS arrays and
  :func:`fem._continuum._cvxopt_ccs.ccs_matrix`, as the solver builds it).

Prints ``whole / floor`` (issue 13's target: at most 1.5) with best-of-``repeat`` times
and the 1-minute load average.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from bench_solid import MAT, serpentine_case

from flexure.fem import SolidModel, SolidOptions, SolverOptions, solve_solid
from flexure.fem._continuum._cvxopt_ccs import ccs_matrix


def _cvxopt_lower(kff: sp.csr_matrix) -> object:
    n = kff.shape[0]
    rows = np.repeat(np.arange(n), np.diff(kff.indptr))
    up = kff.indices >= rows  # upper triangle of CSR = lower triangle of CSC
    colptr = np.concatenate([[0], np.cumsum(np.bincount(rows[up], minlength=n))])
    return ccs_matrix(n, colptr, kff.indices[up], kff.data[up])


def floor_time(method: str, kff: sp.csr_matrix, b: np.ndarray) -> tuple[float, float, np.ndarray]:
    """(conversion s, factorisation + solve s, x) of the bare back-end on ``K_ff x = b``."""
    if method == "cholmod":
        import cvxopt
        import cvxopt.cholmod as cc

        t0 = time.perf_counter()
        a = _cvxopt_lower(kff)
        t1 = time.perf_counter()
        f = cc.symbolic(a, uplo="L")
        cc.numeric(a, f)
        x = cvxopt.matrix(b.copy())
        cc.solve(f, x)
        return t1 - t0, time.perf_counter() - t1, np.array(x).ravel()
    t0 = time.perf_counter()
    csc = kff.tocsc()
    t1 = time.perf_counter()
    lu = spla.splu(csc, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    x = lu.solve(b)
    return t1 - t0, time.perf_counter() - t1, x


def run(n: int, method: str, repeat: int) -> None:
    m, tags, drive = serpentine_case(n)
    whole, parts, res = np.inf, {}, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        model = SolidModel(m, MAT, cell_tags=tags, clamped_regions=[1], driven=drive,
                           options=SolidOptions(solver=SolverOptions(method=method)))
        t_setup = time.perf_counter() - t0
        r = solve_solid(model)
        i = r.solver_info
        if t_setup + i["linear_time"] < whole:
            whole, res = t_setup + i["linear_time"], r
            parts = dict(setup=t_setup, asm=i["assembly_time"], bc=i["bc_time"],
                         solve=i["solve_time"], after=i["linear_time"] - i["assembly_time"]
                         - i["bc_time"] - i["solve_time"], back_end=i["method"])
    assert res is not None
    # The same constrained system, from the model.
    K = model.linear_stiffness()
    u = np.zeros(model.ndof)
    u.reshape(-1, 3)[model.driven_nodes] = model.prescribed(drive.angle, linear=True)
    b = (model.f_ext - K @ u)[model.free_dofs]
    kff = model.free_block(K).tocsr()
    floor, conv = np.inf, np.inf
    for _ in range(repeat):
        c, f, x = floor_time(str(parts["back_end"]), kff, b)
        floor, conv = min(floor, f), min(conv, c)
    rel = np.linalg.norm(kff @ x - b) / np.linalg.norm(b)
    print(f"serpentine n={n} dof={res.ndof} free={kff.shape[0]} nnz={kff.nnz} "
          f"[{method}->{parts['back_end']}] whole {whole:6.2f} s (setup {parts['setup']:.2f}, "
          f"asm {parts['asm']:.2f}, bc {parts['bc']:.3f}, solve {parts['solve']:.2f}, "
          f"torque {parts['after']:.3f}) | floor {floor:6.2f} s (+conv {conv:.2f}; "
          f"residual {rel:.1e}) | whole/floor {whole / floor:.2f} | "
          f"load {os.getloadavg()[0]:.2f}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[6, 8])
    ap.add_argument("--solvers", nargs="+", default=["auto"])
    ap.add_argument("--repeat", type=int, default=3, help="best of N")
    a = ap.parse_args()
    for s in a.solvers:
        for n in a.sizes:
            run(n, s, a.repeat)


if __name__ == "__main__":
    main()
