"""Buckling: a classical check of the frame solver, then the paper's pivot under its mass's pull.

1. Lateral-torsional buckling of a narrow rectangular cantilever (depth / width = 20) with a
   tip load at the centroid: ``P_cr = 4.013 sqrt(E I_weak G J) / L^2`` (Timoshenko & Gere,
   *Theory of Elastic Stability*, 2nd ed. 1961, §6.3), against ``fem.frame_buckling``.
2. The paper's pivot at mid-stroke: the resonant mass m_r = 2 mg at L = 2.5 mm pulls the
   output pad outward with ``m_r L thetadot^2`` (``thetadot = omega theta_0``, 200 Hz,
   +-60 deg: about 8.7 mN). ``flexure.pivot_buckling`` gives the factor on that pull at
   which the pivot buckles, from the eigenvalue estimate and from the nonlinear path.

Run: ``python examples/buckling_margin.py``.
"""

from __future__ import annotations

import math

import numpy as np

import flexure
from flexure import fem


def ltb_error(n_elements: int = 32) -> float:
    """Relative error of the cantilever's critical tip load against the 4.013 formula."""
    length, e_mod, nu = 20e-3, 193e9, 0.3
    g_mod = e_mod / (2 * (1 + nu))
    section = fem.RectangularSection(width=20 * 38e-6, thickness=38e-6)  # y = depth
    nodes = np.zeros((n_elements + 1, 3))
    nodes[:, 0] = np.linspace(0.0, length, n_elements + 1)
    elements = np.c_[np.arange(n_elements), np.arange(1, n_elements + 1)]
    model = fem.FrameModel(nodes, elements, section, e_mod, g_mod, orientation=[0.0, 0.0, 1.0])
    loads = fem.FrameLoadCase.create(
        n_elements + 1, clamped=[0], forces={n_elements: [0.0, -1.0, 0.0, 0.0, 0.0, 0.0]}
    )
    p_fe = fem.frame_buckling(model, loads, n_modes=1).load_factors[0]
    p_cr = 4.013 * math.sqrt(e_mod * section.Iy * g_mod * section.J) / length**2
    print(f"cantilever LTB: FE {p_fe * 1e3:.4f} mN, 4.013 sqrt(EI GJ)/L^2 {p_cr * 1e3:.4f} mN")
    return float(p_fe / p_cr - 1.0)


def pivot_margin(nonlinear: bool = True) -> tuple[float, float | None]:
    """Buckling factors (linear, nonlinear) of the paper's pivot under the mass's pull."""
    mass, arm, freq, amplitude = 2e-6, 2.5e-3, 200.0, math.radians(60.0)
    pull = mass * arm * (2 * math.pi * freq * amplitude) ** 2  # N, outward along the arm
    design = flexure.bhushan_tomlin()
    lin = flexure.pivot_buckling(design, [0.0, pull, 0.0], [0.0, 0.0, 0.0], frame="pad")
    print(f"paper's pivot, pull {pull * 1e3:.2f} mN at mid-stroke: "
          f"linear buckling factor {lin.load_factor:.3g}")
    if not nonlinear:
        return lin.load_factor, None
    nl = flexure.pivot_buckling(
        design, [0.0, pull, 0.0], [0.0, 0.0, 0.0], frame="pad", method="nonlinear"
    )
    assert nl.critical_peak_von_mises is not None
    print(f"  nonlinear path: {nl.load_factor:.3g} (peak von Mises there "
          f"{nl.critical_peak_von_mises / 1e9:.2f} GPa)")
    return lin.load_factor, nl.load_factor


if __name__ == "__main__":
    ltb_error()
    pivot_margin()
