"""The exception raised for invalid geometry input."""

from __future__ import annotations

__all__ = ["GeometryError"]


class GeometryError(ValueError):
    """The requested geometry is invalid or cannot be manufactured.

    Raised for disconnected outlines, features (material widths or gaps)
    thinner than the allowed minimum, fillet radii too large for a gap, bad
    arguments, and export targets that cannot be written.  The message says
    what is wrong, where (coordinates in mm) and the limit that was violated.
    """
