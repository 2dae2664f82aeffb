"""Planar outlines, extrusion, meshing and file export (DXF, SVG, STL, meshes, PNG)."""

from __future__ import annotations

__all__: list[str] = []
