"""Passive pitch mechanism of Bhushan & Tomlin (paper eq. 4): pitch amplitude and its tuning mass.

Run: ``python examples/pitch_mechanism.py [OUT_DIR]`` -- prints the steady-state pitch
of the paper's set-up, the §III torque magnitudes and the mass that gives ±45° at
70 Hz, and writes the pitch time histories and orbit (PNG).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from flexure import (
    PitchParameters,
    pitch_magnitudes,
    plot_phase_portrait,
    plot_time_history,
    steady_state,
    tune_amplitude,
)


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    paper = PitchParameters()  # m 4 mg, l 5 mm, k 20 µN·m/rad, ±45° stroke at 70 Hz
    sol = steady_state(paper)
    print(f"steady-state pitch:        ±{math.degrees(sol.amplitude):.3f}° "
          f"(residual {sol.residual:.1e} rad, Floquet {sol.stability})")
    mag = pitch_magnitudes(paper, sol)
    print(f"peak aerodynamic torque:   {mag.aero_torque * 1e6:.3f} µN·m")
    print(f"peak centrifugal torque:   {(mag.orbit_peak_inertial_torque or 0) * 1e6:.3f} µN·m "
          f"on the orbit (bound {mag.inertial_torque_bound * 1e6:.3f} µN·m)")
    tuned = tune_amplitude(paper, math.radians(45.0), "mass")
    print(f"mass for ±45° at 70 Hz:    {tuned.value * 1e6:.4f} mg "
          f"({tuned.solution.stability}; candidates "
          + ", ".join(f"{c * 1e6:.4f}" for c in tuned.candidates) + " mg)")
    plot_time_history(sol, out / "pitch_steady.png")
    plot_phase_portrait(sol, out / "pitch_orbit.png")
    plot_time_history(tuned.solution, out / "pitch_tuned.png")
    print(f"plots written to {out}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("pitch_mechanism_out"))
