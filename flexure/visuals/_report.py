"""The report's pictures: torque and stress against angle, the von Mises field (matplotlib)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.tri import Triangulation

from flexure.design._summary import outline
from flexure.io._files import save_figure
from flexure.models._results import PivotAnalysis

if TYPE_CHECKING:
    from flexure.reporting._report import DesignReport

__all__ = ["field_plot", "orbit_plot", "stress_plot", "torque_plot"]


def torque_plot(rep: DesignReport, path: Path) -> Path:
    a = rep.analysis
    deg = np.degrees(a.curve.angles)
    fig = Figure(figsize=(6.0, 4.0))
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(deg, a.curve.torques * 1e6, "o-", label=f"{a.model} model (nonlinear)")
    ax.plot(deg, a.stiffness_linear * a.curve.angles * 1e6, "--", label="linear k_t")
    ax.plot([60.0], [20.0], "r*", ms=12, label="paper: 60 deg at 20 uN*m")
    ax.set_xlabel("output rotation (deg)")
    ax.set_ylabel("torque (uN*m)")
    ax.set_title(f"k_t = {a.stiffness_linear * 1e6:.4g} uN*m/rad, "
                 f"T({deg[-1]:.0f} deg) = {a.torque_at_max * 1e6:.4g} uN*m")
    ax.grid(alpha=0.3)
    ax.legend()
    return save_figure(fig, path)


def stress_plot(rep: DesignReport, path: Path) -> Path:
    """Peak von Mises against angle: the analysis's curve and, when there is one, the
    governing stress study's value and band (a linear model's, scaled with the angle)."""
    a = rep.analysis
    m = rep.design.material
    st = rep.stress
    fig = Figure(figsize=(6.0, 4.0))
    ax = fig.add_subplot(1, 1, 1)
    deg = np.degrees(a.curve.angles)
    ax.plot(deg, a.curve.peak_von_mises / 1e9, "o-",
            label=f"peak von Mises, {a.model} model"
            + (" (cannot see the fillets)" if a.model == "beam" and st else ""))
    pure = rep.pure_torque_stress or st
    if pure is not None:
        # The studies are linear: stress proportional to the angle (zero at 0 deg).
        scale = a.curve.angles / a.max_rotation
        tag = "governing: " if pure is st else ""
        ax.fill_between(deg, pure.lower * scale / 1e9, pure.upper * scale / 1e9, color="C1",
                        alpha=0.25, label=f"{tag}{pure.model} study, pure torque, band")
        ax.plot(deg, pure.value * scale / 1e9, "-", color="C1",
                label=f"{tag}{pure.model} study, pure torque, {pure.value / 1e9:.3g} GPa")
        ax.errorbar([deg[-1]], [pure.value / 1e9],
                    yerr=[[(pure.value - pure.lower) / 1e9], [(pure.upper - pure.value) / 1e9]],
                    fmt="s", color="C1", capsize=4)
    op = rep.operating_stress
    if op is not None and rep.resonance is not None:
        tag = "governing: " if op is st else ""
        x = math.degrees(rep.resonance.stroke_amplitude)
        ax.errorbar([x], [op.value / 1e9], yerr=[[(op.value - op.lower) / 1e9],
                    [(op.upper - op.value) / 1e9]], fmt="D", color="C3", capsize=4,
                    label=f"{tag}{op.load_case} "
                          + ("(3D at the worst phase)" if op.load_solved else
                             f"(study x {op.load_scale:.3g})")
                          + f", {op.value / 1e9:.3g} GPa")
    for value, label, style in ((m.design_yield_strength, "yield", "r--"),
                                (m.fatigue_strength, "fatigue", "m:"),
                                (0.8e9, "paper: 0.8 GPa", "k-.")):
        if value:
            ax.axhline(value / 1e9, ls=style[1:], color=style[0], label=label)
    ax.set_xlabel("output rotation (deg)")
    ax.set_ylabel("stress (GPa)")
    peak = (f"peak {a.peak_von_mises / 1e9:.3g} GPa" if st is None else
            f"governing peak {st.value / 1e9:.3g} GPa ({st.lower / 1e9:.3g}-"
            f"{st.upper / 1e9:.3g})")
    ax.set_title(f"{m.temper or m.name}: {peak}", fontsize="medium")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    return save_figure(fig, path)


def field_plot(rep: DesignReport, path: Path,
                analysis: PivotAnalysis | None = None) -> Path | None:
    a = analysis or rep.analysis
    f = a.stress_field
    if f is None:
        return None
    out = outline(rep.design)
    fig = Figure(figsize=(8.0, 4.0))
    ax = fig.add_subplot(1, 1, 1)
    for ring in out.flatten(1e-6):
        ring_mm = np.vstack([ring, ring[:1]]) * 1e3
        ax.fill(ring_mm[:, 0], ring_mm[:, 1], color="0.9", zorder=0)
        ax.plot(ring_mm[:, 0], ring_mm[:, 1], color="0.5", lw=0.5, zorder=1)
    vmax = max(float(np.max(f.values)), 1.0)
    if f.segments is not None:
        lines = LineCollection(list(f.segments[:, :, :2] * 1e3), array=f.values / 1e9,
                               cmap="inferno", linewidths=2.5, zorder=2)
        lines.set_clim(0.0, vmax / 1e9)
        ax.add_collection(lines)
        mappable: Any = lines
    else:
        assert f.points is not None and f.triangles is not None
        tri = Triangulation(f.points[:, 0] * 1e3, f.points[:, 1] * 1e3, f.triangles)
        mappable = ax.tripcolor(tri, np.asarray(f.values) / 1e9, shading="gouraud",
                                cmap="inferno", vmin=0.0, vmax=vmax / 1e9)
    loc = a.peak_location * 1e3
    ax.plot(loc[0], loc[1], "c+", ms=14, mew=2, zorder=3, label="peak")
    fig.colorbar(mappable, ax=ax, label="von Mises (GPa)")
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm), rotation axis")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"von Mises at {math.degrees(f.angle):.0f} deg ({a.model} model), "
                 f"peak {a.peak_von_mises / 1e9:.3g} GPa")
    ax.legend(loc="upper right")
    return save_figure(fig, path)



def orbit_plot(rep: DesignReport, path: Path) -> Path | None:
    """The axis orbit under the operating loads: the output pad's reference point in the
    plane normal to the axis (y in the sheet, z normal), um, one curve per mounting.
    None without the operating-load check."""
    t = rep.transmission
    if t is None:
        return None
    fig = Figure(figsize=(6.0, 4.5))
    ax = fig.add_subplot(1, 1, 1)
    for m in t.mountings:
        d = m.response.pad_displacement * 1e6
        closed = np.vstack([d, d[:1]])
        ax.plot(closed[:, 1], closed[:, 2], "o-", ms=3,
                label=f"{m.mounting}: peak {m.response.peak_wander * 1e6:.3g} um")
    ax.plot([0.0], [0.0], "k+", ms=12, label="axis at rest")
    ax.set_xlabel("y, in the sheet (um)")
    ax.set_ylabel("z, sheet normal (um)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("axis orbit over one stroke period (beam network)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return save_figure(fig, path)
