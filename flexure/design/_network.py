"""The beam-network description of a planar pivot (what a frame model is built from).

A design lays its flexible members out as straight :class:`Segment` s in the
mid-plane (z = 0) and its stiff regions (pads and the small blocks where a
beam meets a connector) as :class:`RigidBody` s: sets of points that move as
one body.  Every segment end coincides with a point of exactly one rigid body.
The analysis pipeline turns this into nodes, frame elements and rigid links.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np
from numpy.typing import NDArray

__all__ = ["BeamNetwork", "BodyRole", "RigidBody", "Segment", "SegmentRole"]


class SegmentRole(str, Enum):
    """What a flexible segment is in the pivot."""

    BEAM = "beam"
    CONNECTOR = "connector"


class BodyRole(str, Enum):
    """What a rigid body is: clamped base pad, driven output pad, or a joint block."""

    BASE = "base"
    OUTPUT = "output"
    JOINT = "joint"


@dataclass(frozen=True, eq=False)
class Segment:
    """A straight flexible member of rectangular section.

    Attributes
    ----------
    start, end : (3,) float, m
        End points of the flexible length on the mid-plane.
    width : float, m
        In-plane section dimension (perpendicular to the segment, in the sheet).
    thickness : float, m
        Out-of-plane section dimension (the sheet thickness, along z).
    role : SegmentRole
    """

    start: NDArray[np.float64]
    end: NDArray[np.float64]
    width: float
    thickness: float
    role: SegmentRole

    @property
    def length(self) -> float:
        """Flexible length, m."""
        return float(np.linalg.norm(self.end - self.start))


@dataclass(frozen=True, eq=False)
class RigidBody:
    """A region taken as rigid; ``points[0]`` is its reference point.

    Attributes
    ----------
    name : str
    role : BodyRole
    points : (k, 3) float, m
        Reference point first, then the segment ends attached to the body.
    """

    name: str
    role: BodyRole
    points: NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class BeamNetwork:
    """Segments and rigid bodies of a pivot, with its rotation axis.

    Attributes
    ----------
    segments : tuple of Segment
    bodies : tuple of RigidBody
    axis_point : (3,) float, m
        A point on the rotation axis; the output body's reference point.
    axis_direction : (3,) float
        Unit vector of the rotation axis.
    """

    segments: tuple[Segment, ...]
    bodies: tuple[RigidBody, ...]
    axis_point: NDArray[np.float64]
    axis_direction: NDArray[np.float64]

    def bodies_with_role(self, role: BodyRole) -> tuple[RigidBody, ...]:
        """Return the rigid bodies of one role."""
        return tuple(b for b in self.bodies if b.role is role)
