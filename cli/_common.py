"""Helpers shared by the sub-commands: choosing a design, writing JSON."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

import flexure

__all__ = ["add_design_arguments", "design_from_args", "dump_json", "json_ready"]

DEFAULT_PRESET = "bhushan-tomlin"


def add_design_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``DESIGN`` (a TOML file) and ``--preset NAME`` to a sub-command."""
    parser.add_argument("design", nargs="?", metavar="DESIGN",
                        help="design file (TOML); default: the bhushan-tomlin preset")
    parser.add_argument("--preset", metavar="NAME",
                        help=f"built-in design ({', '.join(flexure.PRESETS)})")


def design_from_args(args: argparse.Namespace) -> flexure.PivotDesign:
    """Return the design named by ``DESIGN`` or ``--preset`` (default: the paper's pivot)."""
    if args.design and args.preset:
        raise flexure.DesignError("give either a DESIGN file or --preset, not both")
    if args.design:
        return flexure.load_design(args.design)
    return flexure.preset(args.preset or DEFAULT_PRESET)


def json_ready(value: Any) -> Any:
    """Convert numpy scalars/arrays, tuples and non-finite floats for JSON."""
    try:
        import numpy as np
    except ImportError:  # pragma: no cover
        np = None  # type: ignore[assignment]
    if isinstance(value, dict):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if np is not None and isinstance(value, np.ndarray):
        return json_ready(value.tolist())
    if np is not None and isinstance(value, np.generic):
        return json_ready(value.item())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dump_json(data: Any) -> str:
    """Return indented JSON text of ``data``."""
    return json.dumps(json_ready(data), indent=2, sort_keys=False)
