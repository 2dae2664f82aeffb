"""Helpers shared by the sub-commands: choosing a design, writing JSON."""

from __future__ import annotations

import argparse
import json
from typing import Any

import flexure
from flexure import json_ready

__all__ = ["TRANSMISSION_DEFAULTS", "add_design_arguments", "add_transmission_arguments",
           "design_from_args", "dump_json", "transmission_from_args"]

DEFAULT_PRESET = "bhushan-tomlin"
#: Defaults of the transmission options (the paper's set-up), as typed on the command line.
TRANSMISSION_DEFAULTS = {"mass": "2mg", "arm": "2.5mm", "z_max": "0.8mm", "wing_arm": "4.4mm",
                         "drive_frequency": None}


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


def add_transmission_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the transmission around the pivot (paper eq. 1's set-up): ``--mass``, ``--arm``,
    ``--z-max``, ``--wing-arm``, ``--drive-frequency``."""
    d = TRANSMISSION_DEFAULTS
    parser.add_argument("--mass", default=d["mass"], metavar="MASS",
                        help=f"resonant mass m_r (default {d['mass']}; ignored with "
                             "--drive-frequency)")
    parser.add_argument("--arm", default=d["arm"], metavar="LENGTH",
                        help=f"radius L of m_r (default {d['arm']})")
    parser.add_argument("--z-max", default=d["z_max"], metavar="LENGTH",
                        help=f"actuator amplitude (default {d['z_max']})")
    parser.add_argument("--wing-arm", default=d["wing_arm"], metavar="LENGTH",
                        help=f"L_w (default {d['wing_arm']})")
    parser.add_argument("--drive-frequency", metavar="FREQ",
                        help="drive frequency; m_r is then chosen to resonate there")


def transmission_from_args(args: argparse.Namespace) -> flexure.ResonanceOptions:
    """The :class:`flexure.ResonanceOptions` of :func:`add_transmission_arguments`."""
    q = flexure.parse_quantity
    return flexure.ResonanceOptions(
        z_max=q(args.z_max, "length", field="--z-max"),
        resonant_mass=q(args.mass, "mass", field="--mass"),
        arm=q(args.arm, "length", field="--arm"),
        wing_arm=q(args.wing_arm, "length", field="--wing-arm"),
        drive_frequency=(None if args.drive_frequency is None
                         else q(args.drive_frequency, "frequency", field="--drive-frequency")),
    )


def dump_json(data: Any) -> str:
    """Return indented JSON text of ``data``."""
    return json.dumps(json_ready(data), indent=2, sort_keys=False)
