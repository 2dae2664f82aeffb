"""The modules a report is written with, imported ahead of time.

:func:`flexure.report` imports them while it waits for its worker process (the plate
fillet check), for as long as it waits: those imported then cost no time when
:func:`flexure.write_report` draws and exports, here and in the process it forks to draw
half of the pictures, which inherits them.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

__all__ = ["CUT_FILE_MODULES", "PICTURE_MODULES", "preload_writers"]

#: What :func:`flexure.write_report` imports to write ``pivot.dxf`` (every report, unless
#: its DXF was rendered by the worker: :func:`flexure.geometry.remember_dxf`) and to draw
#: the pictures and the drawing ``pivot.png`` (tests/flexure/test_report.py checks that
#: writing a report after :func:`preload_writers` imports no more of matplotlib or
#: ezdxf), in that order.
CUT_FILE_MODULES = ("ezdxf", "flexure.geometry._vector_export")
PICTURE_MODULES = (
    "flexure.visuals._report",
    "flexure.visuals._dynamics",
    "flexure.geometry._drawing",
)


def preload_writers(stop: Callable[[], bool] | None = None, *, pictures: bool = True,
                    cut_file: bool = True) -> None:
    """Import :data:`CUT_FILE_MODULES` (unless ``cut_file`` is False: the DXF is rendered
    already) and :data:`PICTURE_MODULES` (unless ``pictures`` is False), in order, until
    ``stop()`` is true (checked before each: the report's worker has ended, and the rest
    are imported by :func:`flexure.write_report` if it needs them).  ``pictures=False``
    imports none of matplotlib (whose import, once begun, would hold the report for 0.4 s
    after its worker has ended).  One that does not import is left to
    :func:`flexure.write_report`, which then raises that error where it is needed: an
    analysis is not stopped for the sake of its pictures."""
    names = (CUT_FILE_MODULES if cut_file else ()) + (PICTURE_MODULES if pictures else ())
    for name in names:
        if stop is not None and stop():
            return
        try:
            importlib.import_module(name)
        except ImportError:
            pass
