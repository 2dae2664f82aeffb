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

import numpy as np

from fem import (
    FrameLoadCase,
    FrameModel,
    RectangularSection,
    frame_condensed_stiffness,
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


def _best(fn, repeat: int = 5) -> float:  # type: ignore[no-untyped-def]
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return float(best)


def main() -> None:
    model, loads, master = serpentine()
    print(f"serpentine: {model.n_elements} elements, {model.n_nodes} nodes")
    t_build = _best(lambda: serpentine())
    print(f"model build:            {1e3 * t_build:8.2f} ms")
    t_lin = _best(lambda: solve_frame(model, loads))
    lin = solve_frame(model, loads)
    k_lin = lin.reactions[master, 3] / (np.pi / 3)
    print(
        f"linear solve:           {1e3 * t_lin:8.2f} ms   k_t(linear) = {1e6 * k_lin:.3f} uNm/rad"
    )
    factors = np.linspace(1 / 12, 1, 12)
    t_nl = _best(lambda: solve_frame_nonlinear(model, loads, factors), repeat=3)
    res = solve_frame_nonlinear(model, loads, factors)
    m60 = res.final.reactions[master, 3]
    print(
        f"nonlinear 12 steps 60deg: {1e3 * t_nl:6.1f} ms   {int(res.iterations.sum())} iterations,"
        f" M(60deg) = {1e6 * m60:.3f} uNm, secant k = {1e6 * m60 / (np.pi / 3):.3f} uNm/rad"
    )
    t_s = _best(lambda: frame_stresses(model, res.final))
    st = frame_stresses(model, res.final)
    print(
        f"stress recovery:        {1e3 * t_s:8.2f} ms   "
        f"peak von Mises {st.peak_value / 1e9:.3f} GPa"
    )
    t_c = _best(lambda: frame_condensed_stiffness(model, loads, master, res.final))
    kc = frame_condensed_stiffness(model, loads, master, res.final)
    print(f"condensed 6x6 at 60deg: {1e3 * t_c:8.2f} ms   k_xx = {1e6 * kc[3, 3]:.3f} uNm/rad")


if __name__ == "__main__":
    main()
