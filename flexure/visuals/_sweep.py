"""Plot a sweep: stiffness and peak stress against each varied field (matplotlib, Agg, PNG).

One column of panels per varied field: k_t on top (linear solid, secant at
the maximum angle dashed), peak von Mises below with the material's fatigue
and design yield strengths.  The other varied fields make the series: one
line per combination (grid sweeps with few combinations) or the colour of
the points (random / LHS sweeps, or many combinations).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from flexure.io._files import save_figure

__all__ = ["SweepLike", "plot_sweep"]


class _Row(Protocol):
    @property
    def values(self) -> Mapping[str, Any]: ...


class SweepLike(Protocol):
    """What the sweep picture reads; :class:`flexure.SweepResult` has it.

    (A protocol, so that pictures need not import the studies that draw them.)
    """

    @property
    def base_design(self) -> Any: ...
    @property
    def variations(self) -> Mapping[str, Sequence[Any]]: ...
    @property
    def kinds(self) -> Mapping[str, str]: ...
    @property
    def sample(self) -> str: ...
    @property
    def settings(self) -> Any: ...
    @property
    def rows(self) -> Sequence[_Row]: ...
    @property
    def ok_rows(self) -> Sequence[_Row]: ...
    def column(self, name: str) -> NDArray[Any]: ...

_MAX_SERIES = 10


def _axis_values(result: SweepLike, name: str) -> tuple[np.ndarray, list[str] | None, str]:
    """x values for a field, tick labels for choices, and the axis label."""
    raw = [r.values[name] for r in result.rows]
    kind = result.kinds[name]
    if kind == "choice":
        labels = list(dict.fromkeys(str(v) for v in result.variations[name]))
        return np.array([labels.index(str(v)) for v in raw], float), labels, name
    x = np.array(raw, float)
    if kind == "length":
        return x * 1e3, None, f"{name} (mm)"
    return x, None, name


def _fmt(name: str, value: Any, kind: str) -> str:
    if kind == "length":
        return f"{name}={float(value) * 1e3:.4g} mm"
    return f"{name}={value}"


def _series(result: SweepLike, others: Sequence[str]) -> list[tuple[str, np.ndarray]]:
    """(label, row mask) per combination of the other fields' values."""
    keys = [tuple(r.values[o] for o in others) for r in result.rows]
    out = []
    for combo in dict.fromkeys(keys):
        mask = np.array([k == combo for k in keys])
        label = ", ".join(_fmt(o, v, result.kinds[o]) for o, v in zip(others, combo,
                                                                         strict=True))
        out.append((label or "sweep", mask))
    return out


def plot_sweep(result: SweepLike, path: str | os.PathLike[str]) -> Path:
    """Write the stiffness and stress panels of a sweep as a PNG (atomic); return its path."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    names = list(result.variations)
    k_lin = result.column("stiffness_linear") * 1e6
    k_sec = result.column("stiffness_secant") * 1e6
    fillet = result.column("fillet_peak_von_mises") / 1e6
    on_fillets = bool(np.any(np.isfinite(fillet)))
    stress = fillet if on_fillets else result.column("peak_von_mises") / 1e6
    lower = result.column("fillet_peak_von_mises_lower") / 1e6
    upper = result.column("fillet_peak_von_mises_upper") / 1e6
    banded = on_fillets and bool(np.any(np.isfinite(upper)))
    model = ("plate fillet study, pure torque" + (": value and band" if banded else "")
             if on_fillets else "beam network: no fillet concentration")
    fig = Figure(figsize=(4.6 * len(names), 7.2), layout="constrained")
    axes = fig.subplots(2, len(names), squeeze=False, sharey="row")
    mat = result.base_design.material
    angle = np.degrees(result.settings.options.max_rotation)
    for j, name in enumerate(names):
        x, ticks, xlabel = _axis_values(result, name)
        others = [o for o in names if o != name]
        groups = _series(result, others)
        top, bottom = axes[0, j], axes[1, j]
        if result.sample == "grid" and len(groups) <= _MAX_SERIES:
            for i, (label, mask) in enumerate(groups):
                order = np.argsort(x[mask], kind="stable")
                xs = x[mask][order]
                colour = f"C{i % 10}"
                top.plot(xs, k_lin[mask][order], "o-", color=colour, label=label)
                top.plot(xs, k_sec[mask][order], "x--", color=colour, alpha=0.7)
                bottom.plot(xs, stress[mask][order], "o-", color=colour, label=label)
                if banded:
                    bottom.fill_between(xs, lower[mask][order], upper[mask][order],
                                        color=colour, alpha=0.2)
            if len(groups) > 1 or others:
                top.legend(fontsize="x-small")
        else:
            c: Any = "C0"
            cbar_label = None
            if others:
                c, _, cbar_label = _axis_values(result, others[0])
            sc = top.scatter(x, k_lin, c=c, s=14, cmap="viridis")
            top.scatter(x, k_sec, c=c, s=14, marker="x", cmap="viridis", alpha=0.6)
            bottom.scatter(x, stress, c=c, s=14, cmap="viridis")
            if banded:
                bottom.vlines(x, lower, upper, color="0.6", lw=1)
            if cbar_label is not None:
                fig.colorbar(sc, ax=[top, bottom], label=cbar_label, shrink=0.6)
        for strength, label, style in ((mat.fatigue_strength, "fatigue strength", ":"),
                                       (mat.design_yield_strength, "design yield", "--")):
            if strength is not None:
                bottom.axhline(strength / 1e6, color="0.4", ls=style, lw=1, label=label)
        if ticks is not None:
            for ax in (top, bottom):
                ax.set_xticks(range(len(ticks)), ticks)
        top.set_title(f"k_t vs {name}")
        bottom.set_xlabel(xlabel)
        top.grid(alpha=0.3)
        bottom.grid(alpha=0.3)
    axes[0, 0].set_ylabel("k_t (uN*m/rad): linear o, secant at max x")
    axes[1, 0].set_ylabel(f"peak von Mises to {angle:.4g} deg (MPa)\n({model})")
    axes[1, 0].legend(fontsize="x-small", loc="best")
    n_bad = len(result.rows) - len(result.ok_rows)
    fig.suptitle(f"sweep of {result.base_design.kind} pivot: {len(result.rows)} points"
                 + (f" ({n_bad} invalid or not converged, not shown)" if n_bad else ""))
    return save_figure(fig, path, dpi=110, bbox_inches=None)

