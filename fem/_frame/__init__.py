"""Generic 3D beam-network (frame) finite elements.

Two-node beams with 6 DOF per node ``(ux, uy, uz, rx, ry, rz)`` (global axes, SI units):
axial, biaxial Euler-Bernoulli (optionally Timoshenko) bending and Saint-Venant torsion,
local axes from an orientation vector per element (local z = its part normal to the axis).

* Model: :class:`FrameModel` (nodes, elements, sections, E, G, rho, orientation, rigid
  links ``(master, slave)`` and rigid bodies), :class:`FrameLoadCase` (fixed DOFs,
  prescribed values, nodal forces/moments), :class:`RectangularSection` (exact
  Saint-Venant ``J`` and shear-stress factors) or :class:`GeneralSection`.
* Linear statics: :func:`solve_frame`. Nonlinear statics (co-rotational, Newton-Raphson
  with the consistent tangent, load/displacement control, step cutting):
  :func:`solve_frame_nonlinear`. Rigid links are exact in both (``x_s = x_m + R_m r0``,
  ``R_s = R_m``); a node with all three rotations prescribed reaches exactly
  ``R = exp(lambda theta)``.
* Post-processing: :func:`frame_stresses` (von Mises at corners and mid-sides),
  :func:`frame_condensed_stiffness` (6x6 Schur complement at a node, linear or tangent),
  :func:`frame_modes` (consistent mass plus :class:`FramePointMass`).
* Linear buckling: :func:`frame_buckling` (geometric stiffness of the co-rotational tangent,
  linear prebuckling or a reference increment on a nonlinear state) -> :class:`BucklingResult`;
  the critical factor of the nonlinear path (prebuckling deformation included):
  :func:`frame_critical_load` -> :class:`FrameCriticalLoad`.
* Transient dynamics: :class:`FrameTransient` (generalized-alpha, Chung & Hulbert 1993, with
  Newton per step; :class:`FramePointMass`, :class:`FrameDashpot`, prescribed base motion
  ``values * g(t)``), :class:`TransientOptions`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from flexure.fem._lazy import lazy_exports

#: Module -> the names it exports here (imported on first use).
_EXPORTS = {
    "flexure.fem._frame._buckling": ("BucklingResult", "frame_buckling"),
    "flexure.fem._frame._critical": ("FrameCriticalLoad", "frame_critical_load"),
    "flexure.fem._frame._dynamics": ("FrameModes", "frame_condensed_stiffness", "frame_modes"),
    "flexure.fem._frame._linear": ("FrameResult", "solve_frame"),
    "flexure.fem._frame._model": ("FrameLoadCase", "FrameModel", "FramePointMass"),
    "flexure.fem._frame._newton_options": ("FrameNewtonOptions",),
    "flexure.fem._frame._nonlinear": ("FramePath", "FrameState", "solve_frame_nonlinear"),
    "flexure.fem._frame._rotations": (
        "rotation_matrix as rotvec_to_matrix", "rotation_vector as matrix_to_rotvec"
    ),
    "flexure.fem._frame._sections": (
        "GeneralSection", "RectangularSection", "rectangular_torsion_coefficients"
    ),
    "flexure.fem._frame._stress": ("FRAME_SECTION_POINTS", "FrameStressResult", "frame_stresses"),
    "flexure.fem._frame._transient": (
        "FrameDashpot", "FrameTransient", "TransientOptions", "generalized_alpha", "sine_history"
    ),
}

if TYPE_CHECKING:
    from flexure.fem._frame._buckling import BucklingResult, frame_buckling
    from flexure.fem._frame._critical import FrameCriticalLoad, frame_critical_load
    from flexure.fem._frame._dynamics import FrameModes, frame_condensed_stiffness, frame_modes
    from flexure.fem._frame._linear import FrameResult, solve_frame
    from flexure.fem._frame._model import FrameLoadCase, FrameModel, FramePointMass
    from flexure.fem._frame._newton_options import FrameNewtonOptions
    from flexure.fem._frame._nonlinear import FramePath, FrameState, solve_frame_nonlinear
    from flexure.fem._frame._rotations import rotation_matrix as rotvec_to_matrix
    from flexure.fem._frame._rotations import rotation_vector as matrix_to_rotvec
    from flexure.fem._frame._sections import (
        GeneralSection,
        RectangularSection,
        rectangular_torsion_coefficients,
    )
    from flexure.fem._frame._stress import FRAME_SECTION_POINTS, FrameStressResult, frame_stresses
    from flexure.fem._frame._transient import (
        FrameDashpot,
        FrameTransient,
        TransientOptions,
        generalized_alpha,
        sine_history,
    )
else:
    __all__, __getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
