"""Analyse the paper's pivot from a design script and write its report.

Run: ``python examples/design_report.py [OUT_DIR]``.  Shows the library API:
a preset design, a validated variant, the beam-network analysis to 60 deg,
the stroke resonance of the paper's transmission, and the report files.
"""

from __future__ import annotations

import dataclasses
import math
import sys

import flexure


def main(out_dir: str = "example-report") -> None:
    design = flexure.bhushan_tomlin()  # 2 mirrored branches of 8 beams, 1 x 0.1 x 0.038 mm
    result = flexure.analyze(design)  # beam network, 60 deg in 12 steps
    print(f"k_t = {result.stiffness_linear * 1e6:.3f} uN*m/rad, "
          f"T(60 deg) = {result.torque_at_max * 1e6:.3f} uN*m, "
          f"beam-network peak von Mises = {result.peak_von_mises / 1e9:.3f} GPa "
          f"(beam centre lines: the fillets' concentration is not in it)")

    # A wider beam: stiffer (k ~ w) and the same bending stress (sigma ~ t theta / L).
    wider = dataclasses.replace(design, beam_width=0.12e-3)
    k_wide = flexure.analyze(wider, options=flexure.AnalysisOptions(n_modes=0, drift=False))
    print(f"beam width 0.12 mm: k_t = {k_wide.stiffness_linear * 1e6:.3f} uN*m/rad")

    # The pivot's torque curve in the paper's stroke model (eq. 1-2), driven at 70 Hz:
    # the resonant mass is chosen for that frequency.
    res = flexure.resonance(result, flexure.ResonanceOptions(drive_frequency=70.0))
    print(f"at 70 Hz: m_r = {res.resonant_mass * 1e6:.2f} mg, stroke "
          f"+-{math.degrees(res.stroke_amplitude):.1f} deg (periodic steady state, shooting "
          f"residual {res.solution.residual:.1e} rad)")

    # The report judges stress by the plate's fillet refinement study and its band.
    report = flexure.report(design)
    st = report.stress
    if st is not None:
        print(f"fillet stress ({st.model}, {len(st.levels)} levels): "
              f"{st.value / 1e9:.3f} GPa, band {st.lower / 1e9:.3f}-{st.upper / 1e9:.3f} GPa")
    files = flexure.write_report(report, out_dir)
    print(f"wrote {len(files)} files to {out_dir}/")


if __name__ == "__main__":
    main(*sys.argv[1:])
