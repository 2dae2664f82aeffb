"""Generic 3D beam-network (frame) finite elements.

Two-node beams with 6 DOF per node ``(ux, uy, uz, rx, ry, rz)``: axial, biaxial
Euler-Bernoulli (optionally Timoshenko) bending and Saint-Venant torsion; rigid links and
rigid bodies (exact also for large rotations); linear statics; co-rotational geometrically
nonlinear statics with Newton-Raphson, load and displacement control and automatic step
cutting; condensed nodal stiffness; stress recovery for rectangular sections; modal
analysis with consistent and lumped masses. SI units throughout.
"""

from __future__ import annotations

from fem._frame.dynamics import FrameModes, frame_condensed_stiffness, frame_modes
from fem._frame.linear import FrameResult, solve_frame
from fem._frame.model import FrameLoadCase, FrameModel, FramePointMass
from fem._frame.nonlinear import FrameNewtonOptions, FramePath, FrameState, solve_frame_nonlinear
from fem._frame.rotations import rotation_matrix as rotvec_to_matrix
from fem._frame.rotations import rotation_vector as matrix_to_rotvec
from fem._frame.sections import GeneralSection, RectangularSection, rectangular_torsion_coefficients
from fem._frame.stress import FRAME_SECTION_POINTS, FrameStressResult, frame_stresses

__all__ = [
    "FRAME_SECTION_POINTS",
    "FrameLoadCase",
    "FrameModel",
    "FrameModes",
    "FrameNewtonOptions",
    "FramePath",
    "FramePointMass",
    "FrameResult",
    "FrameState",
    "FrameStressResult",
    "GeneralSection",
    "RectangularSection",
    "frame_condensed_stiffness",
    "frame_modes",
    "frame_stresses",
    "matrix_to_rotvec",
    "rectangular_torsion_coefficients",
    "rotvec_to_matrix",
    "solve_frame",
    "solve_frame_nonlinear",
]
