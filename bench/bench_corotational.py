"""The co-rotational beam kernel: compiled (Numba) against the NumPy reference.

Run: ``python bench/bench_corotational.py [--repeat 2000]``.

On the element states of the paper's pivot turned to 60 deg (the beam network the
report and the sweeps solve, 4 and 8 elements per beam; the last Newton iterate of the
path), times one call of :func:`flexure.fem._frame._corotational.corotational` (compiled)
and of ``corotational_numpy`` (forces, tangent and local state), best of 5 runs of
``--repeat`` calls each, and prints the ratio.  Then, in a fresh interpreter each, the
cost of the first call: importing Numba and loading the kernel from Numba's cache (the
first call after an install compiles it instead, printed as ``compile`` when that is
what happened).  Prints the 1-minute load average.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

import numpy as np

import flexure
from flexure.fem._frame import _corotational as C
from flexure.fem._frame import _nonlinear as N

_FIRST_CALL = """
import pickle, sys, time
args = pickle.loads(sys.stdin.buffer.read())
t0 = time.perf_counter()
from flexure.fem._frame import _corotational as C
kernel = C._compiled_kernel()
C.corotational(*args)
t1 = time.perf_counter()
hits = sum(kernel.stats.cache_hits.values())
print(f"{t1 - t0:.3f} {'load' if hits else 'compile'}")
"""


def _states(elements_per_beam: int) -> tuple[np.ndarray, ...]:
    seen: list[tuple[np.ndarray, ...]] = []
    original = N.corotational

    def spy(*args: object, **kw: object) -> object:
        seen.append(args)  # type: ignore[arg-type]
        return original(*args, **kw)  # type: ignore[arg-type]

    N.corotational = spy  # type: ignore[assignment]
    try:
        flexure.analyze(flexure.bhushan_tomlin(),
                        flexure.BeamModelOptions(elements_per_beam=elements_per_beam),
                        flexure.AnalysisOptions(drift=False, n_modes=0))
    finally:
        N.corotational = original
    return seen[-1]


def _best(fn: object, args: tuple[np.ndarray, ...], repeat: int) -> float:
    times = []
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(repeat):
            fn(*args)  # type: ignore[operator]
        times.append((time.perf_counter() - t) / repeat)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2000)
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f}")
    for epb in (4, 8):
        st = _states(epb)
        C.corotational(*st)  # compiled (or loaded) before timing
        compiled = _best(C.corotational, st, args.repeat)
        reference = _best(C.corotational_numpy, st, max(1, args.repeat // 5))
        print(f"{epb} elements per beam, {st[0].shape[0]} elements: compiled "
              f"{compiled * 1e6:.0f} us, NumPy {reference * 1e6:.0f} us a call, "
              f"ratio {reference / compiled:.1f}")
    import pickle

    payload = pickle.dumps(_states(4))
    for _ in range(3):
        out = subprocess.run([sys.executable, "-c", _FIRST_CALL], input=payload,
                             capture_output=True, check=True)
        sec, what = out.stdout.decode().split()
        print(f"first call in a new process (import Numba, {what} the kernel, one call): "
              f"{float(sec):.2f} s")


if __name__ == "__main__":
    main()
