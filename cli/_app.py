"""Argument parsing, dispatch and exit codes of the ``flexure`` command.

Exit status: 0 success, 2 user error (bad input: one line on stderr, no
traceback, nothing written), 1 failure (a solver did not converge, or a bug).
Each sub-command lives in a ``cli/_cmd_*.py`` module (:data:`COMMANDS`) whose
``ARGUMENTS[command](parser)`` adds its options and its handler, which returns the exit
status.  That module is imported, and the options added, only when the command is parsed
or its help shown: ``flexure --help`` imports neither numpy nor the library behind the
commands, and each command only what it needs.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from flexure import ConvergenceError, FlexureError
from flexure.geometry import GeometryError

__all__ = ["COMMANDS", "UsageError", "build_parser", "main", "run"]

#: Sub-command -> (its module in flexure.cli, its line in ``flexure --help``), in help order.
COMMANDS: dict[str, tuple[str, str]] = {
    "init": ("_cmd_design", "write a design file (TOML) to edit"),
    "show": ("_cmd_design", "parameters and derived numbers of a design"),
    "export": ("_cmd_design", "cut files, solids, meshes and a drawing of a design"),
    "report": ("_cmd_analysis", "analyse a design and write its report "
                                "(default: the paper's pivot)"),
    "sweep": ("_cmd_sweep", "analyse a family of designs varying some fields"),
    "synthesize": ("_cmd_sweep", "pivot geometries for a target stiffness"),
    "stroke": ("_cmd_dynamics", "stroke transmission steady state (paper eq. 1)"),
    "pitch": ("_cmd_dynamics", "pitch mechanism steady state and tuning (eq. 4)"),
    "tune": ("_cmd_dynamics", "tune the stroke transmission: amplitude or frequency"),
}


class UsageError(Exception):
    """Bad command-line usage (unknown option, missing argument)."""


class _Parser(argparse.ArgumentParser):
    """One-line errors; a sub-command's parser gets its options on first use."""

    def __init__(self, *args: Any, command: str | None = None, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._pending = command  # the sub-command whose options are still to be added

    def _complete(self) -> None:
        command, self._pending = self._pending, None
        if command is not None:
            module = importlib.import_module(f"flexure.cli.{COMMANDS[command][0]}")
            module.ARGUMENTS[command](self)

    def parse_known_args(self, *args: Any, **kwargs: Any) -> Any:
        self._complete()
        return super().parse_known_args(*args, **kwargs)

    def format_usage(self) -> str:
        self._complete()
        return super().format_usage()

    def format_help(self) -> str:
        self._complete()
        return super().format_help()

    def error(self, message: str) -> NoReturn:  # one line, no usage block
        raise UsageError(f"{self.prog}: {message}")


def build_parser() -> argparse.ArgumentParser:
    """Return the top-level parser with every sub-command registered (each sub-command's
    options are added when it is parsed or its help shown)."""
    parser = _Parser(
        prog="flexure",
        description="Design, solve and verify planar compliant pivots for resonant wing strokes.",
    )
    parser.add_argument("--version", action="store_true", help="print the version and exit")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser, metavar="COMMAND")
    for command, (_, help_line) in COMMANDS.items():
        sub.add_parser(command, help=help_line, command=command)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status (0, 1 solver failure, 2 user error,
    130 interrupted)."""
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if args.version:
            import flexure

            print(f"flexure {flexure.__version__}")
            return 0
        if args.command is None:
            parser.print_help()
            return 2
        out = getattr(args, "out", None)
        if not out:
            return int(args.func(args))
        from flexure.io import check_output_folder, output_folder

        check_output_folder(out)  # before the work, which may take minutes
        with output_folder(out):
            return int(args.func(args))
    except (UsageError, FlexureError, GeometryError) as exc:
        _fail(_with_flag(exc))
        return 2
    except BrokenPipeError:  # output piped into `head`: not an error of ours
        return 0
    except OSError as exc:  # unwritable output folder, missing design file, ...
        target = f" {exc.filename!s}" if getattr(exc, "filename", None) else ""
        _fail(f"{exc.strerror or exc}:{target}")
        return 2
    except ConvergenceError as exc:
        _fail(f"solver did not converge: {exc}")
        return 1
    except KeyboardInterrupt:  # Ctrl-C: files are written atomically, so none is half-written
        _fail("interrupted")
        return 130
    except SystemError as exc:
        # Ctrl-C that Python raised inside a callback of a compiled (Numba) call, which
        # returns it as "returned a result with an exception set", the interrupt its cause
        if isinstance(exc.__cause__, KeyboardInterrupt):
            _fail("interrupted")
            return 130
        raise


def run() -> NoReturn:
    """The ``flexure`` executable: :func:`main`, then exit without the interpreter's
    teardown.

    Freeing every module and array of a finished report takes ~0.2 s (bench/RESULTS.md).
    The exit handlers are run and the standard streams flushed first, and every file the
    command writes is already closed (atomic writes), so only that teardown is skipped.
    """
    import atexit
    import os

    code = main()
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: nothing more to say on it
            pass
    os._exit(code)


#: Library field names whose command-line option has another name: an error about
#: the field names the option the user typed.
_FLAGS = {"max_rotation": "--angle", "fillet_radii": "--fillets", "n_steps": "--steps",
          "resonant_mass": "--mass", "n_candidates": "--candidates", "layers": "--layers",
          "layer_grading": "--layer-grading", "max_drift": "--max-drift"}


def _with_flag(exc: Exception) -> str:
    message = str(exc)
    flag = _FLAGS.get(getattr(exc, "field", None) or "")
    return message if flag is None or flag in message else f"{flag}: {message}"


def _fail(message: str) -> None:
    line = " ".join(str(message).split())
    if not line.startswith("flexure"):
        line = f"flexure: error: {line}"
    print(line, file=sys.stderr)
