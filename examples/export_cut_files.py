"""Write the laser-cut files of a design read from a TOML design file.

Run: ``python examples/export_cut_files.py [OUT_DIR]``.  Writes a design file
for a 6-beam variant, reads it back, and exports DXF (mm, true arcs, kerf
compensated for a 20 um laser kerf), SVG, STL and FE meshes.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import flexure


def main(out_dir: str = "example-cut") -> None:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    variant = dataclasses.replace(flexure.bhushan_tomlin(), n_beams=6, kerf=20e-6)
    path = flexure.save_design(variant, out / "six-beams.toml")
    design = flexure.load_design(path)
    assert design == variant  # exact round trip through unit strings
    summary = flexure.summarize(design)
    print(f"{design.n_beams_total} beams, footprint {summary.footprint[0] * 1e3:.2f} x "
          f"{summary.footprint[1] * 1e3:.2f} mm, mass {summary.mass * 1e6:.3f} mg")
    for f in flexure.export(design, out, formats=("dxf", "svg", "stl", "mesh"), name="six-beams"):
        print(f)


if __name__ == "__main__":
    main(*sys.argv[1:])
