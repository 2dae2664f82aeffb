"""The ``flexure`` command line: thin layer that parses, calls :mod:`flexure`, and formats."""

from __future__ import annotations

from flexure.cli._app import main

__all__ = ["main"]
