"""The ``flexure`` command line: thin layer that parses, calls :mod:`flexure`, and formats."""

from __future__ import annotations

from flexure.cli._app import main, run

__all__ = ["main", "run"]
