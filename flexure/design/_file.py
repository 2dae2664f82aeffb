"""Design files: TOML with unit strings.

Example::

    [pivot]
    type = "serpentine"
    beam_length = "1 mm"
    thickness = "38 um"
    n_beams = 8

    [material]
    steel = "AISI 301"
    temper = "full-hard"

A user-defined isotropic material replaces the ``steel`` key by its
properties (``name``, ``youngs_modulus``, ``poissons_ratio``, ``density`` and
optionally the strengths).  Every key is checked: an unknown key (a typo) is
an error, never ignored.  Unit conversion is exact in decimal arithmetic, so
save -> load gives back exactly the same floats.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import fields
from pathlib import Path
from typing import Any

import tomli_w

from flexure._errors import DesignError, FlexureError
from flexure._units import exact_string, parse_quantity
from flexure.design._materials import STEEL_301, Material, steel_301
from flexure.design._pivots import LeafPivot, PivotDesign, SerpentinePivot
from flexure.io._files import atomic_write_text

try:  # Python >= 3.11
    import tomllib
except ModuleNotFoundError:  # pragma: no cover
    import tomli as tomllib  # type: ignore[no-redef]

__all__ = ["design_from_dict", "design_to_dict", "load_design", "save_design"]

_TYPES: dict[str, type[SerpentinePivot] | type[LeafPivot]] = {
    "serpentine": SerpentinePivot,
    "leaf": LeafPivot,
}
_INTS = {"n_beams", "n_branches"}
_CHOICES = {"orientation", "layout"}
_SMALL = {"thickness", "fillet_radius", "min_feature", "kerf"}  # written in um

_MATERIAL_QUANTITIES = {
    "youngs_modulus": ("pressure", "GPa"),
    "density": ("density", "kg/m^3"),
    "yield_strength": ("pressure", "MPa"),
    "ultimate_strength": ("pressure", "MPa"),
    "fatigue_strength": ("pressure", "MPa"),
    "compressive_yield_strength": ("pressure", "MPa"),
}


def _field_names(cls: type) -> list[str]:
    return [f.name for f in fields(cls) if f.init and f.name != "material"]


def _unknown(section: str, keys: set[str], allowed: list[str]) -> None:
    if keys:
        raise DesignError(
            f"unknown key(s) in [{section}]: {', '.join(sorted(keys))} "
            f"(allowed: {', '.join(allowed)})",
            field=f"{section}.{sorted(keys)[0]}",
        )


def _material_from_dict(data: Mapping[str, Any]) -> Material:
    if not isinstance(data, Mapping):
        raise DesignError("[material] must be a table", field="material")
    if "steel" in data:
        _unknown("material", set(data) - {"steel", "temper"}, ["steel", "temper"])
        if data["steel"] != "AISI 301":
            raise DesignError(
                f"material.steel = {data['steel']!r} is not a built-in steel (allowed: 'AISI 301')",
                field="material.steel",
            )
        return steel_301(data.get("temper", "full-hard"))
    allowed = ["name", "poissons_ratio", "source", *_MATERIAL_QUANTITIES]
    _unknown("material", set(data) - set(allowed), ["steel", "temper", *allowed])
    for key in ("name", "youngs_modulus", "poissons_ratio", "density"):
        if key not in data:
            raise DesignError(f"[material] needs {key!r} (or steel = 'AISI 301')",
                              field=f"material.{key}")
    kwargs: dict[str, Any] = {"name": str(data["name"]), "poissons_ratio": data["poissons_ratio"]}
    if "source" in data:
        kwargs["source"] = str(data["source"])
    for key, (dim, _) in _MATERIAL_QUANTITIES.items():
        if key in data:
            kwargs[key] = parse_quantity(data[key], dim, field=f"material.{key}")
    return Material(**kwargs)


def _material_to_dict(m: Material) -> dict[str, Any]:
    for temper, builtin in STEEL_301.items():
        if m == builtin:
            return {"steel": "AISI 301", "temper": temper.value}
    out: dict[str, Any] = {"name": m.name, "poissons_ratio": m.poissons_ratio}
    for key, (_, unit) in _MATERIAL_QUANTITIES.items():
        value = getattr(m, key)
        if value is not None:
            out[key] = exact_string(value, unit)
    out["source"] = m.source
    return out


def design_from_dict(data: Mapping[str, Any]) -> PivotDesign:
    """Build a design from the parsed TOML tables ``{"pivot": {...}, "material": {...}}``.

    Raises
    ------
    DesignError
        Missing or unknown keys, bad units or values out of range.
    """
    _unknown("top level", set(data) - {"pivot", "material"}, ["pivot", "material"])
    pivot = data.get("pivot")
    if not isinstance(pivot, Mapping):
        raise DesignError("a design file needs a [pivot] table", field="pivot")
    kind = pivot.get("type")
    if not isinstance(kind, str) or kind not in _TYPES:
        raise DesignError(
            f"pivot.type = {kind!r} is not allowed (choose one of: {', '.join(_TYPES)})",
            field="pivot.type",
        )
    cls = _TYPES[kind]
    names = _field_names(cls)
    _unknown("pivot", set(pivot) - set(names) - {"type"}, ["type", *names])
    kwargs: dict[str, Any] = {}
    for key, value in pivot.items():
        if key == "type":
            continue
        if key in _INTS or key in _CHOICES:
            kwargs[key] = value
        else:
            kwargs[key] = parse_quantity(value, "length", field=f"pivot.{key}")
    if "material" in data:
        kwargs["material"] = _material_from_dict(data["material"])
    try:
        return cls(**kwargs)
    except DesignError as exc:
        raise DesignError(f"pivot.{exc}", field=exc.field) from None


def design_to_dict(design: PivotDesign) -> dict[str, Any]:
    """Return the design as TOML-ready tables with unit strings (inverse of design_from_dict)."""
    pivot: dict[str, Any] = {"type": design.kind}
    for name in _field_names(type(design)):
        value = getattr(design, name)
        if name in _INTS or name in _CHOICES:
            pivot[name] = value
        else:
            unit = "um" if name in _SMALL else "mm"
            pivot[name] = exact_string(value, unit)
    return {"pivot": pivot, "material": _material_to_dict(design.material)}


def load_design(path: str | os.PathLike[str]) -> PivotDesign:
    """Read a design file (TOML).

    Raises
    ------
    DesignError
        Malformed TOML or an invalid design (message names the file).
    OSError
        The file cannot be read.
    """
    p = Path(path)
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise DesignError(f"{p}: malformed TOML ({exc})") from None
    except UnicodeDecodeError as exc:
        raise DesignError(f"{p}: not a UTF-8 text file, so not TOML ({exc.reason} at byte "
                          f"{exc.start})") from None
    try:
        return design_from_dict(data)
    except FlexureError as exc:
        raise DesignError(f"{p}: {exc}", field=getattr(exc, "field", None)) from None


def save_design(design: PivotDesign, path: str | os.PathLike[str]) -> Path:
    """Write a design file atomically (temporary file in the same folder, then rename)."""
    p = Path(path)
    text = "# flexure design file: lengths take unit strings (\"1 mm\", \"38 um\")\n"
    text += tomli_w.dumps(design_to_dict(design))
    return atomic_write_text(p, text)
