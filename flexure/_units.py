"""Unit strings at the boundary: parse ``"38 um"`` to SI floats and format back.

Everything inside flexure is SI (m, N, Pa, kg, rad, s).  Design files and the
command line carry strings such as ``"1 mm"``, ``"20 uN*m/rad"`` or ``"60 deg"``;
they are converted here and checked for the expected dimension.  A plain quantity (a
number and a product of SI-prefixed m, g, s, N, Pa, Hz, rad, deg with integer powers, such as
``"2.5mm"`` or ``"20 uN*m/rad"``) is converted by a small table of its own, which gives the
same float as pint (:func:`_fast_unit`; ``tests/test_units.py`` compares the two); anything
else goes to pint, whose registry (~1.8 s to import and build, with the dask and scipy support
it loads) is built by the first such conversion, not by ``import flexure``.
"""

from __future__ import annotations

import decimal
import math
import re
from functools import lru_cache
from typing import TYPE_CHECKING, Any

from flexure._errors import UnitError

if TYPE_CHECKING:
    import pint

__all__ = ["DIMENSIONS", "exact_string", "format_quantity", "parse_quantity", "to_unit"]

#: Expected dimension name -> SI unit string used for conversion.
DIMENSIONS: dict[str, str] = {
    "length": "m",
    "angle": "rad",
    "force": "N",
    "torque": "N*m",
    "rotational_stiffness": "N*m/rad",
    "stiffness": "N/m",
    "pressure": "Pa",
    "mass": "kg",
    "density": "kg/m^3",
    "frequency": "Hz",
    "angular_frequency": "rad/s",
    "time": "s",
    "damping": "N*s/m",
    "inertia": "kg*m^2",
    "dimensionless": "",
}


@lru_cache(maxsize=1)
def _registry() -> pint.UnitRegistry:
    # One immutable registry: a cache, not state that changes behaviour.
    import pint

    ureg: pint.UnitRegistry = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    return ureg


def parse_quantity(value: object, dimension: str, *, field: str = "value") -> float:
    """Convert a unit string (or a bare SI number) to an SI float.

    Parameters
    ----------
    value : str or float
        ``"38 um"``, ``"20 uN*m/rad"``, ``"60 deg"``; a bare number is taken
        as already SI (a bare number for an angle is radians).
    dimension : str
        One of :data:`DIMENSIONS` (``"length"``, ``"torque"``, ...).
    field : str
        Name used in the error message.

    Returns
    -------
    float
        The value in SI units (m, N*m/rad, rad, ...).

    Raises
    ------
    UnitError
        Unknown unit, malformed string, wrong dimension, or non-finite value.
    """
    if dimension not in DIMENSIONS:
        raise KeyError(f"unknown dimension {dimension!r}")
    target = DIMENSIONS[dimension]
    if isinstance(value, bool):
        raise UnitError(
            f"{field}: expected a quantity with units of {target or '1'}, got {value!r}")
    if isinstance(value, (int, float)):
        number = float(value)
    elif isinstance(value, str):
        text = value.strip()
        if not text:
            raise UnitError(f"{field}: empty quantity string")
        fast = _fast_quantity(text)
        if fast is None:
            number = _pint_number(text, value, dimension, field)
        else:  # a plain quantity: no pint (the same float, see _fast_unit)
            digits, factor, dims = fast
            if dims != _TARGET_DIMENSIONS[dimension]:
                raise UnitError(_dimension_message(value, dimension, field))
            # Every target is coherent SI (factor 1): the unit's factor to SI is _factor's.
            number = float(decimal.Decimal(digits) * factor)
    else:
        raise UnitError(f"{field}: expected a quantity such as '1 mm' (a string) or a number, "
                        f"got {type(value).__name__} {value!r}")
    if not math.isfinite(number):
        raise UnitError(f"{field}: {value!r} is not finite")
    return number


def _pint_number(text: str, value: str, dimension: str, field: str) -> float:
    """The SI float of the stripped quantity string ``text`` (written ``value``), read by
    pint (before its non-finite check)."""
    target = DIMENSIONS[dimension]
    ureg = _registry()
    import pint  # loaded by _registry()

    try:
        q: Any = ureg.Quantity(text)
    except Exception as exc:  # pint raises many types (UndefinedUnitError, SyntaxError, ...)
        raise UnitError(f"{field}: cannot parse {value!r} as a quantity ({exc})") from None
    digits = _check_form(text, value, field, ureg)
    if not isinstance(q, ureg.Quantity):
        number = float(q)
        if target not in ("", "rad"):
            raise UnitError(
                f"{field}: {value!r} has no unit; give it in units of {target}, e.g. '1 mm'"
            )
        return number
    try:
        factor = _factor(str(q.units), target)
    except pint.DimensionalityError:
        raise UnitError(_dimension_message(value, dimension, field)) from None
    if factor is None:  # offset units (degC): let pint convert
        return float(q.to(target).magnitude)
    magnitude = float(q.magnitude)
    # Use the digits as written when they are the whole magnitude (pint's float otherwise).
    exact = decimal.Decimal(digits) if float(digits) == magnitude else _decimal(magnitude)
    return float(exact * factor)


def _dimension_message(value: str, dimension: str, field: str) -> str:
    target = DIMENSIONS[dimension]
    return (f"{field}: {value!r} is not {_article(dimension)} {dimension.replace('_', ' ')} "
            f"(expected units compatible with {target or 'dimensionless'})")


# The pint-free path.  Factors to SI are exact decimals (deg: pi/180 to 40 digits); a
# unit's factor is then rounded to 15 significant digits through a float, as _factor
# rounds pint's float factor, so both paths multiply the same decimals.
_PI = decimal.Decimal("3.141592653589793238462643383279502884197")

#: Unit symbol -> (factor to SI, exponents of (length, mass, time)); radian is
#: dimensionless, as in pint (so "1 N*m" is a rotational stiffness and "60deg" a number).
_ATOMS: dict[str, tuple[decimal.Decimal, tuple[int, int, int]]] = {
    "m": (decimal.Decimal(1), (1, 0, 0)),
    "g": (decimal.Decimal("0.001"), (0, 1, 0)),
    "s": (decimal.Decimal(1), (0, 0, 1)),
    "N": (decimal.Decimal(1), (1, 1, -2)),
    "Pa": (decimal.Decimal(1), (-1, 1, -2)),
    "Hz": (decimal.Decimal(1), (0, 0, -1)),
    "rad": (decimal.Decimal(1), (0, 0, 0)),
    "deg": (decimal.Context(prec=40).divide(_PI, 180), (0, 0, 0)),
}

#: SI prefixes as pint reads them in front of the atoms above.
_PREFIXES = {"": "1", "p": "1e-12", "n": "1e-9", "u": "1e-6", "m": "1e-3", "c": "1e-2",
             "k": "1e3", "M": "1e6", "G": "1e9"}

_SYMBOLS: dict[str, tuple[decimal.Decimal, tuple[int, int, int]]] = {
    prefix + atom: (decimal.Decimal(pf) * f, dims)
    for prefix, pf in _PREFIXES.items() for atom, (f, dims) in _ATOMS.items()
}

_TERM = re.compile(r"([A-Za-z]+)(?:\s*(?:\^|\*\*)\s*(-?\d{1,2}))?")
_OPERATOR = re.compile(r"\s*([*/])\s*")


def _rounded(factor: decimal.Decimal) -> decimal.Decimal:
    """``factor`` rounded as :func:`_factor` rounds pint's float factors."""
    return decimal.Decimal(f"{float(factor):.15g}")


@lru_cache(maxsize=256)
def _fast_unit(unit: str) -> tuple[decimal.Decimal, tuple[int, int, int]] | None:
    """(factor to SI rounded as :func:`_factor`, exponents of (m, kg, s)) of a unit that
    is a product of known symbols with integer powers (``"uN*m/rad"``, ``"kg/m^3"``);
    ``""`` is dimensionless; None for anything else (pint reads it)."""
    factor = decimal.Decimal(1)
    dims = [0, 0, 0]
    pos, sign = 0, 1
    with decimal.localcontext() as ctx:
        ctx.prec = 50
        while pos < len(unit):
            term = _TERM.match(unit, pos)
            if term is None or term.group(1) not in _SYMBOLS:
                return None
            f, d = _SYMBOLS[term.group(1)]
            power = sign * int(term.group(2) or 1)
            factor = factor * f**power
            dims = [a + power * b for a, b in zip(dims, d, strict=True)]
            pos = term.end()
            if pos == len(unit):
                break
            op = _OPERATOR.match(unit, pos)
            if op is None or op.end() == len(unit):
                return None
            sign = 1 if op.group(1) == "*" else -1
            pos = op.end()
    return _rounded(factor), (dims[0], dims[1], dims[2])


#: Exponents of (m, kg, s) of each dimension's SI unit.
_TARGET_DIMENSIONS = {name: unit[1] for name, unit in
                      ((name, _fast_unit(target)) for name, target in DIMENSIONS.items())
                      if unit is not None and unit[0] == 1}
assert len(_TARGET_DIMENSIONS) == len(DIMENSIONS)


def _fast_quantity(text: str) -> tuple[str, decimal.Decimal, tuple[int, int, int]] | None:
    """(the number's digits, the unit's factor to SI, its dimensions) of a plain quantity
    string, None if pint has to read it."""
    match = _NUMBER.match(text)
    if match is None:
        return None
    unit = _fast_unit(text[match.end():].strip())
    return None if unit is None else (match.group(1), *unit)


def _check_form(text: str, value: str, field: str, ureg: pint.UnitRegistry) -> str:
    """Return the number's digits of a quantity string that is one number (one optional
    sign) and one unit, nothing else; raise UnitError otherwise.

    pint would evaluate an expression ("--1 mm" is +1 mm, "1 mm + 2 mm" is 3 mm);
    a design value that is not written as a plain quantity is a typo, not a sum.
    """
    match = _NUMBER.match(text)
    if match is not None:
        rest = text[match.end():].strip()
        if not rest or (rest[:1] not in "+-*/^(" and _is_unit(rest, ureg)):
            return match.group(1)
    raise UnitError(f"{field}: {value!r} is not a quantity (one number and one unit, "
                    "e.g. '1 mm' or '20 uN*m/rad')")


def _is_unit(text: str, ureg: pint.UnitRegistry) -> bool:
    try:
        ureg.Unit(text)
    except Exception:  # pint raises many types for a malformed unit
        return False
    return True


_NUMBER = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)(?=\s|[a-zA-Z]|$)")


def _article(word: str) -> str:
    return "an" if word[:1] in "aeiou" else "a"


def _decimal(x: float) -> decimal.Decimal:
    return decimal.Decimal(repr(x))


@lru_cache(maxsize=256)
def _factor(unit: str, target: str) -> decimal.Decimal | None:
    """Exact decimal factor from ``unit`` to ``target`` (None for offset units).

    Conversion is done in decimal arithmetic, not binary floating point, so
    that "38 um" is exactly the float 3.8e-5 (38 * 1e-6 is not) and
    :func:`exact_string` round-trips every float.  Unit factors are nice
    decimal numbers: the float factor pint computes is rounded to 15
    significant digits first.
    """
    ureg = _registry()
    q = ureg.Quantity(1.0, unit)
    if not q._is_multiplicative:
        q.to(target)  # raises DimensionalityError if incompatible
        return None
    f = float(q.to(target).magnitude) if target else float(q.to("").magnitude)
    return decimal.Decimal(f"{f:.15g}")


@lru_cache(maxsize=256)
def _base_unit(unit: str) -> str:
    """The SI base-unit string of ``unit`` (``"um"`` -> ``"meter"``)."""
    return str(_registry().Quantity(1.0, unit).to_base_units().units)


def exact_string(value: float, unit: str) -> str:
    """Format an SI value in ``unit`` so that :func:`parse_quantity` gives it back exactly.

    >>> exact_string(3.8e-5, "um")
    '38 um'
    """
    with decimal.localcontext() as ctx:
        ctx.prec = 60
        fast = _fast_unit(unit)
        factor = fast[0] if fast is not None else _factor(unit, _base_unit(unit))
        assert factor is not None
        magnitude = (_decimal(value) / factor).normalize()
    text = format(magnitude, "f") if abs(magnitude.adjusted()) < 12 else str(magnitude)
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return f"{text} {unit}"


def format_quantity(value: float, unit: str, digits: int = 6) -> str:
    """Format an SI value in the given unit, e.g. ``format_quantity(3.8e-5, "um")``.

    Parameters
    ----------
    value : float
        SI value.
    unit : str
        Target unit string understood by pint (``"mm"``, ``"uN*m/rad"``, ``"deg"``).
    digits : int
        Significant digits.
    """
    ureg = _registry()
    base = ureg.Quantity(1.0, unit).to_base_units()
    magnitude = value / float(base.magnitude)
    return f"{magnitude:.{digits}g} {unit}"


def to_unit(value: float, unit: str) -> float:
    """Return the SI ``value`` expressed in ``unit`` (``to_unit(3.8e-5, "um") == 38``)."""
    ureg = _registry()
    return value / float(ureg.Quantity(1.0, unit).to_base_units().magnitude)
