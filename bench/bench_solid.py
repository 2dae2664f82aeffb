"""Benchmark of the quadratic solid: assembly / solve timings and DOF counts.

Usage::

    . /work/venv/bin/activate
    python bench/bench_solid.py [--sizes 4 6 8] [--solvers superlu cholmod amg]
        [--nonlinear 4]

Cases: a 1 mm x 0.1 mm x 38 um strip in torsion (clamped pad, rigidly turned pad; the
analytic Saint-Venant GJ/L is printed for reference) and a three-beam serpentine built
from rectangles on a structured grid.  TetP2 on linear tets, 2+ layers through t.
"""

from __future__ import annotations

import argparse
import itertools
import time

import numpy as np
import skfem as fe

from flexure.fem import (
    IsotropicMaterial,
    RigidRotation,
    SolidModel,
    SolidOptions,
    SolverOptions,
    available_solvers,
    solve_solid,
    solve_solid_nonlinear,
)

MAT = IsotropicMaterial(193e9, 0.3)
T = 38e-6
W = 0.1e-3
L = 1e-3


def beta_sv(a: float, b: float) -> float:
    n = np.arange(1, 80, 2)
    return (1 - (192 / np.pi**5) * (b / a) * np.sum(np.tanh(n * np.pi * a / (2 * b)) / n**5)) / 3


def _axis_grid(x0: float, x1: float, h: float, breaks: list[float]) -> np.ndarray:
    pts = sorted({x0, x1, *[b for b in breaks if x0 <= b <= x1]})
    out = [np.linspace(a, b, max(1, int(np.ceil((b - a) / h - 1e-9))) + 1) for a, b in
           itertools.pairwise(pts)]
    return np.unique(np.concatenate(out))


def rect_mesh(rects: list[tuple[float, float, float, float, int]], h: float, t: float,
              nz: int) -> tuple[fe.MeshTet, np.ndarray]:
    """Tet mesh of a union of axis-aligned rectangles (x0, x1, y0, y1, tag), extruded to
    z in [-t/2, t/2] with nz layers; tags per tet (later rectangles win)."""
    r = np.array([q[:4] for q in rects])
    xs = _axis_grid(r[:, 0].min(), r[:, 1].max(), h, list(r[:, :2].ravel()))
    ys = _axis_grid(r[:, 2].min(), r[:, 3].max(), h, list(r[:, 2:4].ravel()))
    m = fe.MeshTet.init_tensor(xs, ys, np.linspace(-t / 2, t / 2, nz + 1))
    c = m.p[:, m.t].mean(axis=1)
    tags = np.full(m.nelements, -1)
    for x0, x1, y0, y1, tag in rects:
        inside = (c[0] > x0) & (c[0] < x1) & (c[1] > y0) & (c[1] < y1)
        tags[inside] = tag
    keep = tags >= 0
    m2 = m.remove_elements(np.flatnonzero(~keep))
    return m2, tags[keep]


def strip_case(n_across: int, nz: int = 2):
    """1 mm strip; clamped pad (tag 1) and driven pad (tag 2) of 0.05 mm."""
    p = W / 2
    rects = [(0, p, -W / 2, W / 2, 1), (p, L + p, -W / 2, W / 2, 0),
             (L + p, L + 2 * p, -W / 2, W / 2, 2)]
    m, tags = rect_mesh(rects, W / n_across, T, nz)
    drive = RigidRotation(2, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), 1e-3)
    return m, tags, drive


def serpentine_case(n_across: int, nz: int = 2):
    """Three parallel 1 mm beams joined alternately at their ends, pads at both ends."""
    g = W
    rects = [
        (0, L, 0, W, 0), (0, L, W + g, 2 * W + g, 0), (0, L, 2 * (W + g), 3 * W + 2 * g, 0),
        (L - W, L, W, W + g, 0), (0, W, 2 * W + g, 2 * W + 2 * g, 0),
        (-W, 0, 0, W, 1), (L, L + W, 2 * (W + g), 3 * W + 2 * g, 2),
    ]
    m, tags = rect_mesh(rects, W / n_across, T, nz)
    yc = (3 * W + 2 * g) / 2
    drive = RigidRotation(2, (0.0, yc, 0.0), (1.0, 0.0, 0.0), 1e-3)
    return m, tags, drive


def run(case: str, n: int, solvers: list[str]) -> dict:
    m, tags, drive = (strip_case if case == "strip" else serpentine_case)(n)
    out = {}
    for s in solvers:
        t0 = time.perf_counter()
        model = SolidModel(m, MAT, cell_tags=tags, clamped_regions=[1], driven=drive,
                           options=SolidOptions(solver=SolverOptions(method=s)))
        t_setup = time.perf_counter() - t0
        r = solve_solid(model)
        out[s] = r
        i = r.solver_info
        print(f"{case:10s} n={n:2d} tets={m.nelements:7d} dof={r.ndof:8d} solver={s:8s} "
              f"setup={t_setup:6.2f}s assembly={i['assembly_time']:6.2f}s "
              f"bc={i['bc_time']:6.3f}s solve={i['solve_time']:7.2f}s "
              f"lin={t_setup + i['linear_time']:7.2f}s total={t_setup + i['total_time']:7.2f}s "
              f"iters={i.get('iterations')} k_t={r.stiffness * 1e3:.6f} N·mm/rad", flush=True)
    if case == "strip":
        gj = MAT.G * beta_sv(W, T) * W * T**3
        print(f"           Saint-Venant GJ/L = {gj / L * 1e3:.6f} N·mm/rad "
              "(the clamp and drive pads restrain warping: FE is stiffer)")
    return out


def run_nonlinear(n: int, solvers: list[str]) -> None:
    """Strip turned to 60 deg (total Lagrangian SVK), per back-end: time per Newton
    iteration and torque."""
    m, tags, _ = strip_case(n)
    drive = RigidRotation(2, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), np.pi / 3)
    for s in solvers:
        t0 = time.perf_counter()
        model = SolidModel(m, MAT, cell_tags=tags, clamped_regions=[1], driven=drive,
                           options=SolidOptions(solver=SolverOptions(method=s)))
        r = solve_solid_nonlinear(model)
        t = time.perf_counter() - t0
        nit = int(r.iterations.sum())
        print(f"nonlinear  n={n:2d} dof={r.ndof:8d} solver={s:8s} time={t:7.2f}s "
              f"increments={len(r.angles) - 1} newton={nit} ({t / nit:.3f} s/iteration) "
              f"T(60deg)={r.torques[-1] * 1e3:.8f} N·mm", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="+", default=[4, 6, 8])
    ap.add_argument("--solvers", nargs="+", default=[s for s in ("superlu", "cholmod")
                                                      if s in available_solvers()])
    ap.add_argument("--cases", nargs="+", default=["strip", "serpentine"])
    ap.add_argument("--nonlinear", type=int, nargs="*", default=[],
                    help="strip sizes for the 60 deg geometrically nonlinear rotation")
    a = ap.parse_args()
    print("available solvers:", available_solvers())
    for case in a.cases:
        for n in a.sizes:
            run(case, n, a.solvers)
    for n in a.nonlinear:
        run_nonlinear(n, a.solvers)


if __name__ == "__main__":
    main()
