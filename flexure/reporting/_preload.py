"""The modules a report is written with, imported ahead of time.

:func:`flexure.report` imports them while it waits for its worker process (the plate
fillet check, the longer half of a default report): matplotlib and ezdxf then cost no
time when :func:`flexure.write_report` draws and exports, here and in the process it
forks to draw half of the pictures, which inherits them.
"""

from __future__ import annotations

import importlib

__all__ = ["WRITER_MODULES", "preload_writers"]

#: What :func:`flexure.write_report` imports to draw the pictures and the drawing
#: ``pivot.png`` and to write ``pivot.dxf`` (tests/flexure/test_report.py checks that
#: writing a report after :func:`preload_writers` imports no more of matplotlib or ezdxf).
WRITER_MODULES = (
    "flexure.visuals._report",
    "flexure.visuals._dynamics",
    "flexure.geometry._drawing",
    "flexure.geometry._vector_export",
)


def preload_writers() -> None:
    """Import :data:`WRITER_MODULES`.  One that does not import is left to
    :func:`flexure.write_report`, which then raises that error where it is needed: an
    analysis is not stopped for the sake of its pictures."""
    for name in WRITER_MODULES:
        try:
            importlib.import_module(name)
        except ImportError:
            pass
