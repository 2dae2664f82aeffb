"""Timings of the frame solver on a ~300-element serpentine pivot network (not a test).

Run with ``python bench/bench_frame.py``. The network is the centred serpentine of the
pivot-layout notes: two mirrored branches (x -> -x) of 8 beams 1 mm x 0.1 mm x 38 um
(E 193 GPa, nu 0.3) spanning y in [-L/2, L/2], joined alternately at top and bottom by
short 0.2 mm connectors (modelled as beams), the central output pad a rigid body turned
about the x axis and the two outer pads clamped.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable

import numpy as np

from flexure.fem import (
    FrameLoadCase,
    FrameModel,
    RectangularSection,
    frame_condensed_stiffness,
    frame_modes,
    frame_stresses,
    solve_frame,
    solve_frame_nonlinear,
)

E, NU = 193e9, 0.3
L, W, T, PITCH = 1e-3, 1e-4, 38e-6, 2e-4


def serpentine(n_per_beam: int = 17, n_beams: int = 8) -> tuple[FrameModel, FrameLoadCase, int]:
    """Build the network; returns (model, load case turning the pad 60 deg about x, pad master)."""
    nodes: list[list[float]] = [[0.0, 0.0, 0.0]]  # node 0: pad master on the axis
    elems: list[tuple[int, int]] = []
    pad: list[int] = [0]
    clamped: list[int] = []

    def add(p: list[float]) -> int:
        nodes.append(p)
        return len(nodes) - 1

    for side in (1.0, -1.0):
        prev = -1
        for k in range(n_beams):
            x = side * (PITCH + PITCH * k)
            ys = np.linspace(-L / 2, L / 2, n_per_beam + 1)
            if k % 2 == 1:
                ys = ys[::-1]
            ids = [add([x, float(y), 0.0]) for y in ys]
            if k == 0:
                pad.append(ids[0])
            else:  # two-element connector from the previous beam end to this beam start
                mid = add([x - side * PITCH / 2, float(ys[0]), 0.0])
                elems += [(prev, mid), (mid, ids[0])]
            elems += list(itertools.pairwise(ids))
            prev = ids[-1]
        clamped.append(prev)
    model = FrameModel(
        np.array(nodes), np.array(elems), RectangularSection(W, T), E, E / (2 * (1 + NU)),
        rho=7900.0, orientation=(0.0, 0.0, 1.0), rigid_bodies=[pad],
    )  # fmt: skip
    loads = FrameLoadCase.create(
        len(nodes), clamped=clamped, prescribed={0: [0, 0, 0, np.pi / 3, 0, 0]}
    )
    return model, loads, 0


def _best(fn: Callable[[], object], repeat: int = 5) -> tuple[float, float]:
    """Best wall-clock and best CPU time (s) of ``repeat`` runs (CPU time is less sensitive
    to other jobs on this shared 2-core machine)."""
    wall = cpu = np.inf
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        fn()
        wall = min(wall, time.perf_counter() - t)
        cpu = min(cpu, time.process_time() - c)
    return float(wall), float(cpu)


def _fmt(t: tuple[float, float]) -> str:
    return f"{1e3 * t[0]:8.2f} ms wall ({1e3 * t[1]:7.2f} ms CPU)"


def main() -> None:
    """Print the timings."""
    model, loads, master = serpentine()
    print(f"serpentine: {model.n_elements} elements, {model.n_nodes} nodes, 12 steps to 60 deg")
    print(f"model build:             {_fmt(_best(lambda: serpentine()))}")
    lin = solve_frame(model, loads)
    k_lin = lin.reactions[master, 3] / (np.pi / 3)
    t_lin = _best(lambda: solve_frame(model, loads))
    print(f"linear solve:            {_fmt(t_lin)}   k_t(linear) = {1e6 * k_lin:.3f} uNm/rad")
    factors = np.linspace(1 / 12, 1, 12)
    t_nl = _best(lambda: solve_frame_nonlinear(model, loads, factors), repeat=3)
    res = solve_frame_nonlinear(model, loads, factors)
    m60 = res.final.reactions[master, 3]
    print(
        f"nonlinear to 60 deg:     {_fmt(t_nl)}   {int(res.iterations.sum())} Newton iterations, "
        f"M(60) = {1e6 * m60:.3f} uNm (secant {1e6 * m60 / (np.pi / 3):.3f} uNm/rad)"
    )
    for n in (1, 2, 6):
        t_n = _best(lambda n=n: solve_frame_nonlinear(model, loads, n_steps=n), repeat=3)
        rn = solve_frame_nonlinear(model, loads, n_steps=n)
        dm = rn.final.reactions[master, 3] / m60 - 1.0
        print(
            f"  in {n:2d} step{'s' if n > 1 else ' '}:           {_fmt(t_n)}   "
            f"{int(rn.iterations.sum())} Newton iterations, {sum(s.substeps for s in rn.steps)} "
            f"substeps, M(60) rel. diff. {dm:.1e}"
        )
    t_s = _best(lambda: frame_stresses(model, res.final))
    st = frame_stresses(model, res.final)
    print(f"stress recovery:         {_fmt(t_s)}   peak von Mises {st.peak_value / 1e9:.3f} GPa")
    t_c = _best(lambda: frame_condensed_stiffness(model, loads, master, res.final))
    kc = frame_condensed_stiffness(model, loads, master, res.final)
    print(f"condensed 6x6 at 60 deg: {_fmt(t_c)}   k_xx = {1e6 * kc[3, 3]:.3f} uNm/rad")
    t_m = _best(lambda: frame_modes(model, loads, 6), repeat=2)
    modes = frame_modes(model, loads, 6)
    print(f"6 modes (sparse):        {_fmt(t_m)}   f1 = {modes.frequencies[0]:.1f} Hz")


if __name__ == "__main__":
    main()
