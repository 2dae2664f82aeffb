"""k_t and peak stress of the paper's pivot against beam length and beams in series.

Run: ``python examples/sweep_beam_length.py [OUT_DIR] [--quick]`` -- sweeps the
``bhushan-tomlin`` preset over beam_length 0.6-1.4 mm and n_beams 4, 8, 12 on
2 worker processes, prints the table, and writes ``sweep.csv``, ``sweep.json``
and ``sweep.png`` into OUT_DIR (default ``sweep-out``).  ``--quick``: 2 x 2 points.

Scaling to expect (ideal beams, closed form): k_t ~ 1 / (n L)
and sigma ~ E t theta / (2 n L); the FE model adds the connectors.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import flexure
from flexure import sweep


def main(out: Path, quick: bool = False) -> None:
    lengths = [0.8e-3, 1.2e-3] if quick else list(np.linspace(0.6e-3, 1.4e-3, 5))
    beams = [4, 8] if quick else [4, 8, 12]
    result = sweep(flexure.bhushan_tomlin(), {"beam_length": lengths, "n_beams": beams},
                   jobs=2, cache_dir=out / "cache")
    print(f"{'L (mm)':>7s} {'n':>3s} {'k_t (uN*m/rad)':>15s} {'sigma (MPa)':>12s}  status")
    for r in result.rows:
        k = "-" if r.stiffness_linear is None else f"{r.stiffness_linear * 1e6:.4g}"
        s = "-" if r.peak_von_mises is None else f"{r.peak_von_mises / 1e6:.4g}"
        print(f"{r.values['beam_length'] * 1e3:7.3g} {r.values['n_beams']:3d} {k:>15s} "
              f"{s:>12s}  {r.status}")
    for path in (result.to_csv(out / "sweep.csv"), result.to_json(out / "sweep.json"),
                 result.plot(out / "sweep.png")):
        print(f"wrote {path}")


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    main(Path(args[0] if args else "sweep-out"), quick="--quick" in sys.argv)
