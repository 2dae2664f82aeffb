"""Synthesis: the smallest serpentine pivots with the paper's k_t that pass every verdict.

Run: ``python examples/synthesize_pivot.py [OUT_DIR] [--quick]`` -- searches for
k_t = 20 uN*m/rad (secant stiffness at the stroke angle) with the peak von Mises
stress, under the pure torque and under the transmission's operating loads, below
full-hard 301's fatigue strength (552 MPa, the default limit), prints the ranked
candidates with their verification by a finer model (the plate model, to which the
best combinations are calibrated), and writes the accepted one's DXF cut file and
design file into OUT_DIR (default ``synthesis-out``).  The stroke is +-40 deg
(actuator amplitude 0.55 mm): under the paper's +-60 deg no serpentine of its template
gets below the fatigue strength (README).
``--quick``: only serpentines with 10 beams per branch, the paper's 0.8 GPa limit and a
beam-model verification (nothing accepted: the search's best, not checked at the fillets).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any

import flexure


def main(out: Path, quick: bool = False) -> None:
    kwargs: dict[str, Any] = {
        "angle": math.radians(40), "transmission": flexure.ResonanceOptions(z_max=0.55e-3)}
    if quick:
        kwargs = {"angle": math.radians(60), "max_stress": 0.8e9,
                  "families": ("serpentine",), "beams": (10,), "n_best": 1,
                  "verify": "beam"}
    result = flexure.synthesize(20e-6, **kwargs)
    for i, c in enumerate(result.candidates[:5]):
        v = c.verification
        check = "" if v is None else f"; {v.model}: k_t {v.stiffness_error:+.2%}"
        print(f"{i + 1}. {c.family} n_beams={c.n_beams} n_branches={c.n_branches}: "
              f"k_t {c.stiffness * 1e6:.4g} uN*m/rad, peak {c.peak_von_mises / 1e6:.4g} MPa, "
              f"footprint {c.footprint[0] * 1e3:.3g} x {c.footprint[1] * 1e3:.3g} mm"
              f"{'' if c.accepted else ' (not accepted)'}{check}")
    # Only verify="auto" (the default) runs the report's checks and accepts a design;
    # the quick run's beam verification gives the search's best, not checked at the
    # fillets.
    best = result.best if not quick else result.best_feasible
    paper = flexure.summarize(flexure.bhushan_tomlin()).footprint
    print(f"best footprint {best.area * 1e6:.3g} mm^2 vs the paper's pivot "
          f"{paper[0] * paper[1] * 1e6:.3g} mm^2 (0.45 GPa in the beam model, 0.80 GPa at "
          "its fillets in the plate model)")
    for path in result.export(out, formats=["dxf"], candidate=best):
        print(f"wrote {path}")
    print(f"wrote {flexure.save_design(best.design, out / 'pivot.toml')}")


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    main(Path(args[0] if args else "synthesis-out"), quick="--quick" in sys.argv)
