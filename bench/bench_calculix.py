"""Compare the TetP2 solid with CalculiX C3D10 on identical meshes and loads.

Prerequisite (root): ``apt-get update && apt-get install -y calculix-ccx``.
Usage::

    . /work/venv/bin/activate
    python bench/bench_calculix.py [--sizes 4 6 8] [--cases strip serpentine]
        [--solvers auto superlu cholmod] [--nonlinear 3] [--repeat 1]

Linear: the deck is written in mm / N / MPa (numbers with %.12e: CalculiX fields are at
most 20 characters); the driven nodes get the linearised rigid rotation
``angle * a x (X - X0)``, the clamped nodes zero displacement; the reaction torque is
summed from the per-node reaction forces (``*NODE PRINT, NSET=DRIVE  RF`` in the .dat
file).  Same node set and C3D10 node order as ``tetra10`` (corners, then edges 12, 23,
31, 14, 24, 34).

Our wall time is end to end from the mesh: ``SolidModel`` set-up (basis, supports),
assembly (sparsity pattern + element matrices), boundary conditions (condensation), the
factorisation and solve, and the reaction torque ("lin"); "total" adds the nodal stress
recovery.  CalculiX's is the ``ccx`` run (reading the deck, solving with SPOOLES on 2
threads, writing .dat/.frd with stresses); writing the deck is not counted.

Nonlinear (``--nonlinear N``, N = strip mesh size): the strip is turned rigidly to 60 deg
about its axis.  CalculiX: ``*STEP, NLGEOM`` with ``*STATIC, DIRECT`` in 20 equal
increments, each driven node prescribed its exact rotated position ``(R - I)(X - X0)``
(ramped linearly by CalculiX: the intermediate pad motion is not rigid, the final one
is).  Ours: :func:`fem.solve_solid_nonlinear` (its own increments and tolerances), with
full Newton (default) and with ``NonlinearOptions(reuse_tangent=True)`` ("chord").  The
torque at 60 deg uses the current positions of the driven nodes.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from bench_solid import MAT, serpentine_case, strip_case

from flexure.fem import (
    NonlinearOptions,
    RigidRotation,
    SolidModel,
    SolidOptions,
    SolverOptions,
    available_solvers,
    rotation_matrix,
    solve_solid,
    solve_solid_nonlinear,
)


def _deck_head(model: SolidModel) -> list[str]:
    p_mm = model.points * 1e3
    cells = model.output_cells() + 1
    lines = ["*HEADING", "flexure TetP2 vs C3D10", "*NODE, NSET=NALL"]
    lines += [f"{i + 1}, {x:.12e}, {y:.12e}, {z:.12e}" for i, (x, y, z) in enumerate(p_mm)]
    lines.append("*ELEMENT, TYPE=C3D10, ELSET=EALL")
    for e, c in enumerate(cells):
        lines.append(f"{e + 1}, " + ", ".join(str(int(v)) for v in c[:8]) + ",")
        lines.append(", ".join(str(int(v)) for v in c[8:]))

    def nset(name: str, nodes: np.ndarray) -> None:
        lines.append(f"*NSET, NSET={name}")
        ids = [str(int(n) + 1) for n in nodes]
        lines.extend(", ".join(ids[i : i + 16]) for i in range(0, len(ids), 16))

    nset("CLAMP", model.clamped_nodes)
    nset("DRIVE", model.driven_nodes)
    lines += ["*MATERIAL, NAME=STEEL", "*ELASTIC", f"{MAT.E * 1e-6:.12e}, {MAT.nu:.12e}",
              "*SOLID SECTION, ELSET=EALL, MATERIAL=STEEL"]
    return lines


def write_deck(path: Path, model: SolidModel, angle: float) -> None:
    lines = _deck_head(model)
    lines += ["*STEP", "*STATIC", "*BOUNDARY", "CLAMP, 1, 3, 0.0"]
    ud = model.prescribed(angle, linear=True) * 1e3
    for n, u in zip(model.driven_nodes, ud, strict=True):
        for i in range(3):
            lines.append(f"{int(n) + 1}, {i + 1}, {i + 1}, {u[i]:.12e}")
    lines += ["*NODE PRINT, NSET=DRIVE", "RF", "*END STEP"]
    path.write_text("\n".join(lines) + "\n")


def write_deck_nlgeom(path: Path, model: SolidModel, angle: float, increments: int) -> None:
    lines = _deck_head(model)
    inc = 1.0 / increments
    lines += [f"*STEP, NLGEOM, INC={10 * increments}", "*STATIC, DIRECT",
              f"{inc:.12e}, 1.0", "*BOUNDARY", "CLAMP, 1, 3, 0.0"]
    ud = model.prescribed(angle, linear=False) * 1e3
    for n, u in zip(model.driven_nodes, ud, strict=True):
        for i in range(3):
            lines.append(f"{int(n) + 1}, {i + 1}, {i + 1}, {u[i]:.12e}")
    lines += ["*NODE PRINT, NSET=DRIVE", "RF", "*END STEP"]
    path.write_text("\n".join(lines) + "\n")


def parse_rf(dat: Path) -> dict[int, np.ndarray]:
    """Nodal reaction forces of the last block printed in a .dat file (N)."""
    rf: dict[int, np.ndarray] = {}
    on = False
    for line in dat.read_text().splitlines():
        if "forces (fx,fy,fz)" in line:
            on = True
            continue
        if on:
            parts = line.split()
            if len(parts) == 4:
                try:
                    rf[int(parts[0])] = np.array([float(v) for v in parts[1:]])
                except ValueError:
                    on = False
            elif parts:
                on = False
    return rf


def run_ccx(deck_writer: Callable[..., None], model: SolidModel, *args: object
            ) -> tuple[dict[int, np.ndarray], float]:
    ccx = shutil.which("ccx")
    if ccx is None:
        raise SystemExit("ccx not found: apt-get install -y calculix-ccx")
    with tempfile.TemporaryDirectory() as d:
        job = Path(d) / "job.inp"
        deck_writer(job, model, *args)
        env = dict(os.environ, OMP_NUM_THREADS="2", CCX_NPROC_EQUATION_SOLVER="2")
        t1 = time.perf_counter()
        proc = subprocess.run([ccx, "-i", "job"], cwd=d, env=env, capture_output=True,
                              text=True, check=False)
        t_ccx = time.perf_counter() - t1
        if proc.returncode != 0 or not (Path(d) / "job.dat").exists():
            print(proc.stdout[-2000:], proc.stderr[-2000:])
            raise SystemExit("ccx failed")
        return parse_rf(Path(d) / "job.dat"), t_ccx


def _torque(model: SolidModel, rf: dict[int, np.ndarray], x: np.ndarray | None = None
            ) -> float:
    nodes = np.array(sorted(rf)) - 1
    F = np.array([rf[k + 1] for k in nodes])  # N
    pos = model.points[nodes] if x is None else x[nodes]
    r = (pos - model.axis_point) * 1e3  # mm
    return float(np.sum(np.cross(r, F) @ model.axis)) * 1e-3  # N·m


def _load() -> str:
    return f"load {os.getloadavg()[0]:.2f}"


def run(case: str, n: int, solvers: list[str], repeat: int) -> None:
    m, tags, drive = (strip_case if case == "strip" else serpentine_case)(n)
    ours = {}
    for s in solvers:
        best = None
        for _ in range(repeat):
            t0 = time.perf_counter()
            model = SolidModel(m, MAT, cell_tags=tags, clamped_regions=[1], driven=drive,
                               options=SolidOptions(solver=SolverOptions(method=s)))
            t_setup = time.perf_counter() - t0
            r = solve_solid(model)
            t_tot = time.perf_counter() - t0
            i = r.solver_info
            row = (t_setup + i["linear_time"], t_tot, t_setup, i, r)
            if best is None or row[0] < best[0]:
                best = row
        assert best is not None
        ours[s] = best
    rf, t_ccx = run_ccx(write_deck, model, drive.angle)
    k_ccx = _torque(model, rf) / drive.angle
    for s, (t_lin, t_tot, t_setup, i, r) in ours.items():
        print(f"{case:10s} n={n:2d} nodes={model.nnodes:7d} dof={r.ndof:8d} "
              f"k_t ours={r.stiffness * 1e3:.8f} CalculiX={k_ccx * 1e3:.8f} N·mm/rad "
              f"rel.diff={r.stiffness / k_ccx - 1:+.1e} | ours[{s}->{i['method']}]: "
              f"setup {t_setup:5.2f} asm {i['assembly_time']:5.2f} bc {i['bc_time']:5.3f} "
              f"solve {i['solve_time']:6.2f} lin {t_lin:6.2f} total {t_tot:6.2f} s | "
              f"CalculiX {t_ccx:6.2f} s | ratio {t_lin / t_ccx:.2f} | {_load()}", flush=True)


def run_nonlinear(n: int, solvers: list[str], increments: int = 20) -> None:
    m, tags, _ = strip_case(n)
    th = np.pi / 3
    drive = RigidRotation(2, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), th)
    ours = []
    for s in solvers:
        for reuse in (False, True):
            t0 = time.perf_counter()
            model = SolidModel(m, MAT, cell_tags=tags, clamped_regions=[1], driven=drive,
                               options=SolidOptions(solver=SolverOptions(method=s)))
            r = solve_solid_nonlinear(model, nonlinear_options=NonlinearOptions(
                reuse_tangent=reuse))
            ours.append((s + (",chord" if reuse else ""), r, time.perf_counter() - t0))
    rf, t_ccx = run_ccx(write_deck_nlgeom, model, th, increments)
    Rm = rotation_matrix(model.axis, th)
    x = (model.points - model.axis_point) @ Rm.T + model.axis_point
    T_ccx = _torque(model, rf, x)
    for s, r, t_ours in ours:
        print(f"NLGEOM strip n={n} nodes={model.nnodes} dof={model.ndof}: T(60 deg) ours="
              f"{r.torques[-1] * 1e3:.8f} CalculiX={T_ccx * 1e3:.8f} N·mm "
              f"rel.diff={r.torques[-1] / T_ccx - 1:+.1e} | ours[{s}] {t_ours:.2f} s "
              f"({len(r.angles) - 1} increments, {int(r.iterations.sum())} Newton iterations)"
              f" | CalculiX {t_ccx:.2f} s ({increments} increments) | ratio "
              f"{t_ours / t_ccx:.2f} | {_load()}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="*", default=[4, 6])
    ap.add_argument("--cases", nargs="+", default=["strip", "serpentine"])
    ap.add_argument("--solvers", nargs="+", default=["auto"],
                    help=f"back-ends of ours (available: {available_solvers()})")
    ap.add_argument("--repeat", type=int, default=1, help="best of N runs of ours")
    ap.add_argument("--nonlinear", type=int, nargs="*", default=[],
                    help="strip mesh sizes for the NLGEOM 60 deg comparison")
    a = ap.parse_args()
    print("available solvers:", available_solvers(), _load())
    for case in a.cases:
        for n in a.sizes:
            run(case, n, a.solvers, a.repeat)
    for n in a.nonlinear:
        run_nonlinear(n, a.solvers)


if __name__ == "__main__":
    main()
