"""Pictures (matplotlib, Agg, PNG written atomically).  Imported only where pictures are drawn.
"""

from __future__ import annotations

from flexure.visuals._dynamics import (
    plot_frequency_response,
    plot_phase_portrait,
    plot_time_history,
)
from flexure.visuals._sweep import plot_sweep

__all__ = [
    "plot_frequency_response",
    "plot_phase_portrait",
    "plot_sweep",
    "plot_time_history",
]
