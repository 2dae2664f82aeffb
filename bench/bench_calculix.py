"""Compare the TetP2 solid with CalculiX C3D10 on identical meshes and loads.

Prerequisite (root): ``apt-get update && apt-get install -y calculix-ccx``.
Usage::

    . /work/venv/bin/activate
    python bench/bench_calculix.py [--sizes 4 6] [--cases strip serpentine]

The deck is written in mm / N / MPa (numbers with %.12e: CalculiX fields are at most 20
characters); the driven nodes get the linearised rigid rotation ``angle * a x (X - X0)``,
the clamped nodes zero displacement; the reaction torque is summed from the per-node
reaction forces (``*NODE PRINT, NSET=DRIVE  RF`` in the .dat file).  Same node set and
C3D10 node order as ``tetra10`` (corners, then edges 12, 23, 31, 14, 24, 34).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
from bench_solid import MAT, serpentine_case, strip_case

from fem import SolidModel, solve_solid


def write_deck(path: Path, model: SolidModel, angle: float) -> None:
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
              "*SOLID SECTION, ELSET=EALL, MATERIAL=STEEL", "*STEP", "*STATIC",
              "*BOUNDARY", "CLAMP, 1, 3, 0.0"]
    ud = model.prescribed(angle, linear=True) * 1e3
    for n, u in zip(model.driven_nodes, ud, strict=True):
        for i in range(3):
            lines.append(f"{int(n) + 1}, {i + 1}, {i + 1}, {u[i]:.12e}")
    lines += ["*NODE PRINT, NSET=DRIVE", "RF", "*END STEP"]
    path.write_text("\n".join(lines) + "\n")


def parse_rf(dat: Path) -> dict[int, np.ndarray]:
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


def run(case: str, n: int) -> None:
    m, tags, drive = (strip_case if case == "strip" else serpentine_case)(n)
    t0 = time.perf_counter()
    model = SolidModel(m, MAT, cell_tags=tags, clamped_regions=[1], driven=drive)
    r = solve_solid(model)
    t_ours = time.perf_counter() - t0
    ccx = shutil.which("ccx")
    if ccx is None:
        print("ccx not found: apt-get install -y calculix-ccx")
        return
    with tempfile.TemporaryDirectory() as d:
        job = Path(d) / "job.inp"
        write_deck(job, model, drive.angle)
        env = dict(os.environ, OMP_NUM_THREADS="2", CCX_NPROC_EQUATION_SOLVER="2")
        t1 = time.perf_counter()
        proc = subprocess.run([ccx, "-i", "job"], cwd=d, env=env, capture_output=True,
                              text=True, check=False)
        t_ccx = time.perf_counter() - t1
        if proc.returncode != 0 or not (Path(d) / "job.dat").exists():
            print(proc.stdout[-2000:], proc.stderr[-2000:])
            raise SystemExit("ccx failed")
        rf = parse_rf(Path(d) / "job.dat")
    nodes = np.array(sorted(rf)) - 1
    F = np.array([rf[k + 1] for k in nodes])  # N
    x = model.points[nodes] * 1e3 - model.axis_point * 1e3  # mm
    torque_ccx = float(np.sum(np.cross(x, F) @ model.axis)) * 1e-3  # N·m
    k_ccx = torque_ccx / drive.angle
    print(f"{case:10s} n={n:2d} nodes={model.nnodes:7d} dof={r.ndof:8d}  "
          f"k_t ours={r.stiffness * 1e3:.8f} CalculiX={k_ccx * 1e3:.8f} N·mm/rad  "
          f"diff={(r.stiffness / k_ccx - 1) * 100:+.5f} %  wall ours={t_ours:.2f}s "
          f"CalculiX={t_ccx:.2f}s", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="+", default=[4, 6])
    ap.add_argument("--cases", nargs="+", default=["strip", "serpentine"])
    a = ap.parse_args()
    for case in a.cases:
        for n in a.sizes:
            run(case, n)


if __name__ == "__main__":
    main()
