"""PNG plots of dynamics results (matplotlib Agg, no global pyplot state, atomic writes).

Each function takes a result and a path, draws on a fresh Figure and writes
the PNG to a temporary file in the destination folder, then ``os.replace``s it
into place, so a reader never sees a half-written image.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from flexure.dynamics._continuation import FrequencyResponse
from flexure.dynamics._results import PeriodicSolution, TransientResult
from flexure.io._files import save_figure

__all__ = ["plot_frequency_response", "plot_phase_portrait", "plot_time_history"]


def _save(fig: Figure, path: str | os.PathLike[str]) -> Path:
    FigureCanvasAgg(fig)
    return save_figure(fig, path, dpi=120, bbox_inches=None)


def _drive_label(model: str) -> tuple[str, float]:
    return ("z (mm)", 1e3) if model == "stroke" else ("stroke ψ (deg)", 180.0 / math.pi)


def plot_time_history(result: PeriodicSolution | TransientResult,
                      path: str | os.PathLike[str]) -> Path:
    """θ(t) in degrees with the drive z(t) (stroke, mm) or ψ(t) (pitch, deg) on a twin axis.

    A steady state is drawn over three periods; a transient over its whole length.
    Returns the written path.
    """
    fig = Figure(figsize=(7.0, 3.8))
    ax = fig.add_subplot(1, 1, 1)
    if isinstance(result, PeriodicSolution):
        period = result.period
        t = np.concatenate([result.time + k * period for k in range(3)])
        angle, drive = np.tile(result.angle, 3), np.tile(result.drive, 3)
        title = (f"{result.model} steady state at {result.frequency:.4g} Hz: "
                 f"±{math.degrees(result.amplitude):.3f}°")
    else:
        t, angle, drive = result.time, result.angle, result.drive
        title = (f"{result.model} transient from rest at {result.frequency:.4g} Hz "
                 f"(last period ±{math.degrees(result.amplitude_last_period):.3f}°)")
    name = "θ" if result.model == "stroke" else "φ"
    ax.plot(t * 1e3, np.degrees(angle), color="C0", label=f"{name}(t)")
    ax.set_xlabel("t (ms)")
    ax.set_ylabel(f"{name} (deg)", color="C0")
    twin = ax.twinx()
    label, scale = _drive_label(result.model)
    twin.plot(t * 1e3, drive * scale, color="C1", lw=1.0, ls="--", label="drive")
    twin.set_ylabel(label, color="C1")
    ax.set_title(title + f"  [{result.source}]", fontsize=9)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return _save(fig, path)


def plot_phase_portrait(solution: PeriodicSolution, path: str | os.PathLike[str]) -> Path:
    """Steady-state orbit in the (θ deg, θ̇ deg/s) plane with the t = 0 point marked."""
    fig = Figure(figsize=(4.8, 4.4))
    ax = fig.add_subplot(1, 1, 1)
    th = np.degrees(np.append(solution.angle, solution.angle[0]))
    om = np.degrees(np.append(solution.rate, solution.rate[0]))
    ax.plot(th, om, color="C0")
    ax.plot(th[0], om[0], "o", color="C3", label="t = 0")
    name = "θ" if solution.model == "stroke" else "φ"
    ax.set_xlabel(f"{name} (deg)")
    ax.set_ylabel(f"d{name}/dt (deg/s)")
    mult = ", ".join(f"{abs(m):.3g}" for m in solution.multipliers)
    ax.set_title(f"{solution.model} orbit at {solution.frequency:.4g} Hz, {solution.stability}"
                 f" (|μ| = {mult})  [steady_state]", fontsize=8)
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return _save(fig, path)


def plot_frequency_response(response: FrequencyResponse, path: str | os.PathLike[str]) -> Path:
    """Amplitude (deg) against drive frequency (Hz); unstable points dashed, peak marked."""
    fig = Figure(figsize=(6.4, 4.0))
    ax = fig.add_subplot(1, 1, 1)
    f, a = response.frequencies, np.degrees(response.amplitudes)
    stable_a = np.where(response.stable, a, np.nan)
    unstable_a = np.where(~response.stable, a, np.nan)
    ax.plot(f, stable_a, color="C0", label="stable")
    if np.any(~response.stable):
        ax.plot(f, unstable_a, color="C0", ls="--", label="unstable")
    ax.plot(response.peak_frequency, math.degrees(response.peak_amplitude), "v", color="C3",
            label=f"peak {response.peak_frequency:.4g} Hz, "
                  f"{math.degrees(response.peak_amplitude):.4g}°")
    ax.set_xlabel("drive frequency (Hz)")
    ax.set_ylabel("amplitude max|θ| (deg)" if response.model == "stroke"
                  else "amplitude max|φ| (deg)")
    ax.set_title(f"{response.model} frequency response (continuation)  [steady_state]",
                 fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return _save(fig, path)
