"""Files: the cut files, solids and meshes of a design (``export``), atomic writes, JSON values.
"""

from __future__ import annotations

from flexure.io._export import EXPORT_FORMATS, export, pivot_meshes
from flexure.io._files import atomic_write_text, json_ready

__all__ = [
    "EXPORT_FORMATS",
    "atomic_write_text",
    "export",
    "json_ready",
    "pivot_meshes",
]
