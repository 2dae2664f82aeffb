"""``write_png``: a dimensioned drawing of an outline (matplotlib, Agg)."""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import PathPatch
from matplotlib.path import Path as MplPath
from numpy.typing import ArrayLike

from flexure.geometry._atomic import atomic_path
from flexure.geometry._errors import GeometryError
from flexure.geometry._outline import Outline

__all__ = ["Dimension", "write_png"]

Dimension = tuple[ArrayLike, ArrayLike, str]
"""A labelled dimension line ``(p0, p1, label)``; points (2,) in m."""

_MM = 1e3
_ARROW = {
    "arrowstyle": "<|-|>",
    "color": "#1f4e9c",
    "lw": 0.8,
    "shrinkA": 0,
    "shrinkB": 0,
    "mutation_scale": 8,
}


def _nice(length: float) -> float:
    """Round length down to 1, 2 or 5 times a power of ten."""
    e = 10.0 ** math.floor(math.log10(length))
    for f in (5.0, 2.0, 1.0):
        if f * e <= length:
            return f * e
    return e  # pragma: no cover


def _fmt(mm: float) -> str:
    return f"{mm:.3f} mm" if mm >= 0.1 else f"{mm * 1e3:.1f} µm"


def write_png(
    outline: Outline,
    path: str | os.PathLike[str],
    *,
    dimensions: Sequence[Dimension] = (),
    title: str | None = None,
    dpi: int = 200,
    figsize: tuple[float, float] = (8.0, 6.0),
) -> Path:
    """Draw the outline (filled, holes open) with dimensions and a scale bar.

    The overall width and height (mm) are dimensioned below and left of the
    part; each caller dimension ``(p0, p1, label)`` is drawn as an arrowed
    line between the two points with its label (empty label: the length).
    Axes in mm, equal aspect.  Written atomically.

    Parameters
    ----------
    outline : Outline
    path : str or path-like
        ``*.png``.
    dimensions : sequence of (p0, p1, label)
        ``p0``, ``p1`` array_like shape (2,), m; ``label`` str.
    title : str, optional
    dpi : int
    figsize : (float, float), inches

    Returns
    -------
    pathlib.Path
        The written file.
    """
    (x0, y0), (x1, y1) = outline.bounds * _MM
    w, h = x1 - x0, y1 - y0
    span = max(w, h)
    verts, codes = [], []
    for poly in outline.flatten(span * 1e-4 / _MM):
        p = poly * _MM
        verts.extend([*p, p[0]])
        codes.extend([MplPath.MOVETO] + [MplPath.LINETO] * (len(p) - 1) + [MplPath.CLOSEPOLY])
    fig = Figure(figsize=figsize, dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.add_patch(
        PathPatch(MplPath(np.array(verts), codes), facecolor="#b9c3d3", edgecolor="black", lw=0.7)
    )
    # Overall dimensions.
    off = 0.08 * span
    yd, xd = y0 - off, x0 - off
    ax.annotate("", xy=(x0, yd), xytext=(x1, yd), arrowprops=_ARROW)
    ax.plot(
        [x0, x0, np.nan, x1, x1],
        [y0, yd - off / 4, np.nan, y0, yd - off / 4],
        color="#1f4e9c",
        lw=0.4,
    )
    ax.text(
        (x0 + x1) / 2, yd - off / 8, _fmt(w), ha="center", va="top", color="#1f4e9c", fontsize=8
    )
    ax.annotate("", xy=(xd, y0), xytext=(xd, y1), arrowprops=_ARROW)
    ax.plot(
        [x0, xd - off / 4, np.nan, x0, xd - off / 4],
        [y0, y0, np.nan, y1, y1],
        color="#1f4e9c",
        lw=0.4,
    )
    ax.text(
        xd - off / 8,
        (y0 + y1) / 2,
        _fmt(h),
        ha="right",
        va="center",
        rotation=90,
        color="#1f4e9c",
        fontsize=8,
    )
    # Caller dimensions.
    for i, dim in enumerate(dimensions):
        try:
            p0, p1, label = dim
            a = np.asarray(p0, dtype=np.float64).reshape(2) * _MM
            b = np.asarray(p1, dtype=np.float64).reshape(2) * _MM
        except (TypeError, ValueError) as exc:
            raise GeometryError(f"dimensions[{i}] must be (p0, p1, label) with 2D points") from exc
        text = str(label) if label else _fmt(float(np.hypot(*(b - a))))
        ax.annotate("", xy=tuple(a), xytext=tuple(b), arrowprops={**_ARROW, "color": "#b3261e"})
        mid = (a + b) / 2
        ax.text(
            float(mid[0]),
            float(mid[1]) + 0.01 * span,
            text,
            ha="center",
            va="bottom",
            color="#b3261e",
            fontsize=8,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8},
        )
    # Scale bar (bottom right, below the width dimension).
    bar = _nice(0.25 * w if w > 0 else span)
    yb = yd - 1.3 * off
    ax.plot([x1 - bar, x1], [yb, yb], color="black", lw=3, solid_capstyle="butt")
    ax.text(x1 - bar / 2, yb - off / 6, _fmt(bar), ha="center", va="top", fontsize=8)
    ax.set_xlim(xd - 1.5 * off, x1 + off)
    ax.set_ylim(yb - 0.8 * off, y1 + off)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.grid(True, lw=0.3, alpha=0.5)
    area = outline.area * 1e6
    ax.set_title(title if title is not None else f"area {area:.4f} mm²", fontsize=10)
    fig.tight_layout()
    target = Path(os.fspath(path))
    with atomic_path(target) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi)
    return target
