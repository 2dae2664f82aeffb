"""Stroke transmission of Bhushan & Tomlin (paper eq. 1-2): the ±60° design point and its resonance.

Run: ``python examples/stroke_resonance.py [OUT_DIR]`` -- prints the paper's numbers
and writes θ(t) with z(t), the steady-state orbit and the frequency response (PNG).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from flexure import (
    StrokeParameters,
    frequency_response,
    plot_frequency_response,
    plot_phase_portrait,
    plot_time_history,
    resonant_frequency,
    steady_state,
    stroke_magnitudes,
    transient,
)


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    paper = StrokeParameters()  # z_max 0.8 mm, m_r 2 mg, L 2.5 mm, k_t 20 µN·m/rad, L_w 4.4 mm
    print(f"natural frequency sqrt(k_t/I)/2π: {paper.natural_frequency:.3f} Hz")
    print(f"damping b (eq. 2):                {paper.damping_coefficient:.4e} N·s/m")
    sol = steady_state(paper)
    print(f"steady-state stroke:              ±{math.degrees(sol.amplitude):.3f}° "
          f"(residual {sol.residual:.1e} rad, {sol.stability})")
    mag = stroke_magnitudes(paper, sol.amplitude)
    print(f"inertial force / torque:          {mag.inertial_force * 1e3:.3f} mN / "
          f"{mag.inertial_torque * 1e6:.3f} µN·m")
    print(f"damping force / torque:           {mag.damping_force * 1e3:.3f} mN / "
          f"{mag.damping_torque * 1e6:.3f} µN·m")
    resp = frequency_response(paper, 0.6 * paper.natural_frequency,
                              1.4 * paper.natural_frequency, step=0.05)
    print(f"response peak:                    {resp.peak_frequency:.3f} Hz, "
          f"±{math.degrees(resp.peak_amplitude):.3f}°")
    bench = resonant_frequency(StrokeParameters(mass=18e-6))
    print(f"18 mg bench set-up resonance:     {bench.frequency:.3f} Hz "
          f"(paper: resonance observed at 70 Hz)")
    plot_time_history(transient(paper, periods=15), out / "stroke_transient.png")
    plot_phase_portrait(sol, out / "stroke_orbit.png")
    plot_frequency_response(resp, out / "stroke_response.png")
    print(f"plots written to {out}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("stroke_resonance_out"))
