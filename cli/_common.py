"""Helpers shared by the sub-commands: choosing a design, writing JSON."""

from __future__ import annotations

import argparse
import json
from typing import Any

import flexure
from flexure import json_ready

__all__ = ["add_design_arguments", "design_from_args", "dump_json"]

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


def dump_json(data: Any) -> str:
    """Return indented JSON text of ``data``."""
    return json.dumps(json_ready(data), indent=2, sort_keys=False)
