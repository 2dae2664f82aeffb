"""Atomic file writes (:func:`geometry.atomic_write_bytes`) and JSON-ready values."""

from __future__ import annotations

import io
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from flexure.geometry import atomic_write_bytes

__all__ = ["atomic_write_bytes", "atomic_write_text", "json_ready", "save_figure"]


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 ``text`` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def json_ready(value: Any) -> Any:
    """Make ``value`` JSON-serialisable: numpy arrays and scalars to Python, tuples to
    lists, NaN and infinities to None (JSON has no such numbers)."""
    if isinstance(value, dict):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_ready(value.tolist())
    if isinstance(value, np.generic):
        return json_ready(value.item())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def save_figure(fig: Any, path: str | os.PathLike[str], dpi: int = 150,
                bbox_inches: str | None = "tight") -> Path:
    """Render a matplotlib figure to PNG in memory, then write it atomically.

    ``bbox_inches`` is matplotlib's (``"tight"`` crops to the drawn content; None keeps
    the figure size).
    """
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches=bbox_inches)
    return atomic_write_bytes(path, buf.getvalue())
