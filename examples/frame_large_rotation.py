"""Roll a cantilever into a full circle with the co-rotational frame solver.

A steel strip 1 mm x 0.1 mm x 38 um (the flexure beams of the pivot) is clamped at x = 0
and loaded at its free end by a moment about -y. Beam theory gives a constant curvature
``kappa = M/(E I)``, so the tip follows a circle (see
/work/shared/reference/verification.md):

    theta = M L / (E I),   x_tip = L sin(theta)/theta,   z_tip = L (1 - cos(theta))/theta,

and ``M = 2 pi E I / L`` closes the strip into a full circle (tip back at the root).
The script applies that moment in 16 load steps and prints the FE tip against the closed
form. Run: ``python examples/frame_large_rotation.py``.
"""

from __future__ import annotations

import numpy as np

from flexure.fem import FrameLoadCase, FrameModel, RectangularSection, solve_frame_nonlinear


def main(n_elements: int = 32, n_steps: int = 16) -> float:
    """Run the example; returns the worst tip error relative to L."""
    length, e_mod, nu = 1e-3, 193e9, 0.3  # m, Pa
    section = RectangularSection(width=1e-4, thickness=38e-6)  # local y = width, z = thickness
    nodes = np.zeros((n_elements + 1, 3))
    nodes[:, 0] = np.linspace(0.0, length, n_elements + 1)
    elements = np.c_[np.arange(n_elements), np.arange(1, n_elements + 1)]
    model = FrameModel(
        nodes, elements, section, E=e_mod, G=e_mod / (2 * (1 + nu)),
        orientation=(0.0, 0.0, 1.0),  # local z (thickness direction) = global z
    )  # fmt: skip

    # Moment that closes the circle; it bends about local y (the thin direction).
    ei = e_mod * section.Iy
    m_circle = 2 * np.pi * ei / length
    tip = n_elements
    loads = FrameLoadCase.create(
        model.n_nodes, clamped=[0], forces={tip: [0, 0, 0, 0, -m_circle, 0]}
    )

    # Load control: the moment is scaled by the load factor of each requested step.
    path = solve_frame_nonlinear(model, loads, np.arange(1, n_steps + 1) / n_steps)

    print(f"cantilever {length * 1e3:.1f} mm, {n_elements} co-rotational elements")
    print(" theta/2pi   x_tip/L (FE)  x_tip/L (exact)   z_tip/L (FE)  z_tip/L (exact)  iters")
    worst = 0.0
    for step in path.steps:
        theta = 2 * np.pi * step.load_factor
        exact = np.array([np.sin(theta) / theta, 0.0, (1 - np.cos(theta)) / theta])
        fe = step.positions[tip] / length
        worst = max(worst, float(np.max(np.abs(fe - exact))))
        print(
            f"  {step.load_factor:8.4f}   {fe[0]: .8f}   {exact[0]: .8f}    "
            f"{fe[2]: .8f}   {exact[2]: .8f}   {step.iterations:4d}"
        )
    print(f"worst tip error: {worst:.2e} L")
    return worst


if __name__ == "__main__":
    main()
