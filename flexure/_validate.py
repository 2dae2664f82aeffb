"""Field validation shared by the design dataclasses (messages name field, value and range)."""

from __future__ import annotations

import math
from collections.abc import Iterable

from flexure._errors import DesignError

__all__ = ["check_choice", "check_int", "check_layers", "check_length",
           "check_nonnegative_length"]


def _mm(value: float) -> str:
    return f"{value * 1e3:.6g} mm"


def check_length(name: str, value: object, *, minimum: float = 0.0, maximum: float = 1.0,
                 inclusive_min: bool = False) -> float:
    """Check a length (m) is a finite number in (minimum, maximum]; return it as float."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise DesignError(f"{name} = {value!r} must be a finite length in metres", field=name)
    v = float(value)
    low_ok = v >= minimum if inclusive_min else v > minimum
    if not low_ok or v > maximum:
        bracket = "[" if inclusive_min else "("
        raise DesignError(
            f"{name} = {_mm(v)} is outside the allowed range "
            f"{bracket}{_mm(minimum)}, {_mm(maximum)}]",
            field=name,
        )
    return v


def check_nonnegative_length(name: str, value: object, *, maximum: float = 1.0) -> float:
    """Check a length that may be zero (a disabled feature)."""
    return check_length(name, value, minimum=0.0, maximum=maximum, inclusive_min=True)


def check_int(name: str, value: object, *, minimum: int, maximum: int) -> int:
    """Check an integer count in [minimum, maximum]."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise DesignError(f"{name} = {value!r} must be an integer", field=name)
    if not minimum <= value <= maximum:
        raise DesignError(
            f"{name} = {value} is outside the allowed range [{minimum}, {maximum}]", field=name
        )
    return value


def check_choice(name: str, value: object, choices: Iterable[str]) -> str:
    """Check a value is one of the allowed strings."""
    allowed = tuple(choices)
    if value not in allowed:
        raise DesignError(
            f"{name} = {value!r} is not allowed (choose one of: {', '.join(allowed)})", field=name
        )
    return str(value)


def check_layers(layers: object, layer_grading: object) -> tuple[int, float]:
    """Check the element layers through the thickness and their grading.

    ``layers`` an integer in [1, 16]; ``layer_grading`` (ratio of the thickest, middle
    layer to the thinnest, surface one, :func:`flexure.geometry.layer_levels`) a number in
    [1, 100], and 1 with one or two layers (they are equal by symmetry).
    """
    from flexure.geometry._layers import MAX_LAYER_GRADING, MAX_LAYERS

    n = check_int("layers", layers, minimum=1, maximum=MAX_LAYERS)
    g = layer_grading
    if isinstance(g, bool) or not isinstance(g, (int, float)) or not math.isfinite(g) \
            or not 1.0 <= g <= MAX_LAYER_GRADING:
        raise DesignError(f"layer_grading = {g!r} must be a ratio in [1, {MAX_LAYER_GRADING:g}] "
                          "(thickest / thinnest layer)", field="layer_grading")
    if n <= 2 and g != 1:
        raise DesignError(f"layer_grading = {g!r} needs layers >= 3 (with layers = {n} the "
                          "layers are equal by symmetry; use 1)", field="layer_grading")
    return n, float(g)
