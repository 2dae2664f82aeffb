"""Unit strings: the pint-free path for plain quantities against pint itself (issue 13).

``parse_quantity`` reads a plain quantity ("2.5mm", "20 uN*m/rad") with its own table of SI
symbols and prefixes, so that the CLI's defaults do not build pint's registry (~1.8 s).
The reference is pint 0.25 (the path every other string still takes, ``_pint_number``):
the same SI float, bit for bit (tolerance 0, tighter than the 1e-15 relative asked for),
and the same error for a wrong dimension.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from flexure import _units
from flexure._errors import UnitError
from flexure._units import DIMENSIONS, exact_string, parse_quantity

ROOT = Path(__file__).resolve().parent.parent

#: pint's names of its base dimensions, in the order of the table's exponents.
_PINT_DIMS = ("[length]", "[mass]", "[time]")


@pytest.mark.parametrize("symbol", sorted(_units._SYMBOLS))
def test_every_symbol_is_the_unit_pint_reads(symbol: str) -> None:
    ureg = _units._registry()
    unit = ureg.Unit(symbol)
    dims = unit.dimensionality
    assert set(dims) <= set(_PINT_DIMS), (symbol, dims)
    fast = _units._fast_unit(symbol)
    assert fast is not None
    assert fast[1] == tuple(int(dims.get(d, 0)) for d in _PINT_DIMS)
    # The decimal factor both paths multiply the digits by, identical.
    assert fast[0] == _units._factor(symbol, _units._base_unit(symbol))


#: Plain quantities (the fast path reads them) and the dimensions to read them as.
PLAIN = [
    ("60deg", "angle"), ("60 deg", "angle"), ("-12.5 deg", "angle"), ("1.5 rad", "angle"),
    ("0.3 mrad", "angle"), ("60", "angle"), ("0.25", "dimensionless"),
    ("60 deg", "dimensionless"), ("2mg", "mass"), ("18 mg", "mass"), ("0.5 g", "mass"),
    ("1e-6 kg", "mass"), ("3.3 ug", "mass"), ("2.5mm", "length"), ("0.8mm", "length"),
    ("4.4mm", "length"), ("38 um", "length"), ("+38 um", "length"), ("20 nm", "length"),
    (".5 mm", "length"), ("1. mm", "length"), ("3.8E-5 m", "length"), ("1e3m", "length"),
    ("0.1 cm", "length"), ("1.23456789012345678 mm", "length"), ("193 GPa", "pressure"),
    ("1.05 GPa", "pressure"), ("850 MPa", "pressure"), ("10 kPa", "pressure"),
    ("7.9 Pa", "pressure"), ("2 N", "force"), ("0.7 mN", "force"), ("5 uN", "force"),
    ("19.5 uN*m", "torque"), ("1 N*m", "torque"), ("20 uN*m/rad", "rotational_stiffness"),
    ("20 uN * m / rad", "rotational_stiffness"), ("1 N*m/rad", "rotational_stiffness"),
    ("1 N*m", "rotational_stiffness"), ("3 N/m", "stiffness"), ("7900 kg/m^3", "density"),
    ("7.9 g/cm**3", "density"), ("70Hz", "frequency"), ("1.2 kHz", "frequency"),
    ("2 s^-1", "frequency"), ("440 rad/s", "angular_frequency"), ("5 Hz", "angular_frequency"),
    ("12 ms", "time"), ("3 us", "time"), ("1e-4 N*s/m", "damping"),
    ("2 mg*mm^2", "inertia"), ("1.5e-12 kg*m^2", "inertia"),
]

#: Known units of the wrong dimension: the same UnitError as pint's path.
WRONG = [("1 m", "mass"), ("60", "length"), ("1 mm", "dimensionless"), ("1 s", "length"),
         ("20 uN*m", "force"), ("2 mg", "length"), ("5 Hz", "time"), ("1 GPa", "stiffness"),
         ("60 deg", "length"), ("1 kg/m^3", "pressure")]


@pytest.mark.parametrize(("text", "dimension"), PLAIN)
def test_plain_quantity_is_pints_float(text: str, dimension: str) -> None:
    assert _units._fast_quantity(text.strip()) is not None  # the fast path reads it
    fast = parse_quantity(text, dimension)
    reference = _units._pint_number(text.strip(), text, dimension, "value")
    assert fast == reference, (text, fast, reference)


@pytest.mark.parametrize(("text", "dimension"), WRONG)
def test_wrong_dimension_is_pints_error(text: str, dimension: str) -> None:
    with pytest.raises(UnitError) as fast:
        parse_quantity(text, dimension, field="--x")
    with pytest.raises(UnitError) as reference:
        _units._pint_number(text, text, dimension, "--x")
    assert str(fast.value) == str(reference.value)
    assert "is not a" in str(fast.value)


@pytest.mark.parametrize(("text", "dimension", "message"), [
    ("1 meter", "length", None), ("2 N m", "torque", None), ("1 µm", "length", None),
    ("1 degC", "length", "is not a length"), ("1*m", "length", "is not a quantity"),
    ("--1 mm", "length", "is not a quantity"), ("1 mm + 2 mm", "length", "is not a quantity"),
    ("1 mm*", "length", "cannot parse"), ("1 flurbs", "length", "cannot parse"),
    ("1 mm^", "length", "cannot parse"),
])
def test_anything_else_goes_to_pint(text: str, dimension: str, message: str | None) -> None:
    assert _units._fast_quantity(text) is None
    if message is None:  # pint reads it
        assert parse_quantity(text, dimension) == _units._pint_number(text, text, dimension,
                                                                      "value")
    else:
        with pytest.raises(UnitError, match=message):
            parse_quantity(text, dimension)


@pytest.mark.parametrize(("value", "unit"), [(3.8e-5, "um"), (2e-5, "uN*m/rad"),
                                             (1.047197551196598, "deg"), (193e9, "GPa"),
                                             (2e-6, "mg"), (0.1 + 0.2, "mm")])
def test_exact_string_round_trips_without_pint(value: float, unit: str) -> None:
    # The factor of exact_string's fast path is pint's (test_every_symbol_...): the text
    # read back is the float written, exactly.
    text = exact_string(value, unit)
    assert text.endswith(f" {unit}")
    dimension = {"um": "length", "mm": "length", "uN*m/rad": "rotational_stiffness",
                 "deg": "angle", "GPa": "pressure", "mg": "mass"}[unit]
    assert parse_quantity(text, dimension) == value
    assert _units._pint_number(text, text, dimension, "value") == value


def test_every_dimension_has_a_coherent_si_target() -> None:
    for dimension, target in DIMENSIONS.items():
        unit = _units._fast_unit(target)
        assert unit is not None and unit[0] == 1, dimension


def _modules_after(code: str) -> set[str]:
    script = f"import sys, json\n{code}\nprint('\\nMODULES ' + json.dumps(sorted(sys.modules)))"
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    return set(json.loads(done.stdout.rpartition("\nMODULES ")[2]))


def test_report_help_does_not_load_pint() -> None:
    modules = _modules_after("from flexure.cli import main\n"
                             "try:\n    main(['report', '--help'])\nexcept SystemExit:\n    pass")
    assert "pint" not in modules


def test_a_report_with_the_default_quantities_does_not_load_pint(tmp_path: Path) -> None:
    # The default --angle, --mass, --arm, --z-max and --wing-arm; the beam model only (the
    # plate levels and the operating loads take no unit strings and ~20 s).
    modules = _modules_after(
        "from flexure.cli import main\n"
        f"assert main(['report', '--no-fillet-check', '--no-operating-loads', '--no-plots', "
        f"'--quiet', '--out', {str(tmp_path)!r}]) == 0")
    assert "flexure.models._beam" in modules
    assert "pint" not in modules
    assert (tmp_path / "report.json").is_file()
