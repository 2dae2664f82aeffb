"""Reading a sweep back from its ``sweep.json`` (:meth:`SweepResult.to_json`).

>>> result = flexure.load_sweep("sweep/sweep.json")          # doctest: +SKIP
>>> result.column("stiffness_linear")                        # doctest: +SKIP

The file is checked as strictly as a design file: its format tag, every key
of the set-up (a key this version does not know is an error, not ignored)
and the varied fields against the base design's type.  The numbers are
taken as written (SI); nothing is recomputed.
"""

from __future__ import annotations

import dataclasses
import json
import os
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from flexure._errors import DesignError
from flexure.design._file import design_from_dict
from flexure.io._files import strip_unit_keys
from flexure.studies.sweeps._point import LEGACY_HEADERS, METRICS, PointSettings
from flexure.studies.sweeps._space import field_kinds
from flexure.studies.sweeps._sweep import SweepResult, SweepRow, value_column

__all__ = ["load_sweep", "sweep_from_dict"]

FORMAT = "flexure-sweep/1"
_TOP = {"format", "code_version", "base_design", "sample", "seed", "variations", "settings",
        "n_points", "n_ok", "n_computed", "n_cached", "columns", "rows"}


def _dataclass_from(cls: type, data: Any, where: str) -> Any:
    """``cls(**data)``, nested dataclass fields built the same way; unknown keys refused."""
    if not isinstance(data, Mapping):
        raise DesignError(f"{where}: expected a table of {cls.__name__} fields, got {data!r}",
                          field=where)
    hints = typing.get_type_hints(cls)
    known = {f.name for f in dataclasses.fields(cls) if f.init}
    unknown = set(data) - known
    if unknown:
        raise DesignError(f"{where}: unknown key(s) {sorted(unknown)} (known: "
                          f"{sorted(known)})", field=where)
    kwargs = {}
    for name, value in data.items():
        kwargs[name] = _value(hints[name], value, f"{where}.{name}")
    try:
        return cls(**kwargs)
    except (TypeError, ValueError) as exc:
        raise DesignError(f"{where}: {exc}", field=where) from None


def _value(tp: Any, value: Any, where: str) -> Any:
    if value is None:
        return None
    options = typing.get_args(tp) if isinstance(tp, types.UnionType) \
        or typing.get_origin(tp) is typing.Union else (tp,)
    for t in options:
        if dataclasses.is_dataclass(t) and isinstance(t, type):
            return _dataclass_from(t, value, where)
    if float in options and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value


def sweep_from_dict(data: Mapping[str, Any]) -> SweepResult:
    """Rebuild a :class:`SweepResult` from :meth:`SweepResult.to_dict` output.

    Raises
    ------
    DesignError
        Wrong format tag, unknown or missing keys, varied fields the base
        design does not have, rows that do not match the columns.
    """
    if not isinstance(data, Mapping) or data.get("format") != FORMAT:
        got = data.get("format") if isinstance(data, Mapping) else type(data).__name__
        raise DesignError(f"not a flexure sweep file (format {got!r}, expected {FORMAT!r})",
                          field="format")
    unknown, missing = set(data) - _TOP, _TOP - set(data)
    if unknown or missing:
        raise DesignError(f"sweep file: unknown keys {sorted(unknown)}, missing keys "
                          f"{sorted(missing)}", field="sweep")
    base = design_from_dict(data["base_design"])
    kinds_all = field_kinds(base)
    by_column = {value_column(n, k): n for n, k in kinds_all.items()}
    variations: dict[str, tuple[Any, ...]] = {}
    for col, vals in data["variations"].items():
        if col not in by_column:
            raise DesignError(f"sweep file: varied column {col!r} is not a field of "
                              f"{type(base).__name__}", field="variations")
        variations[by_column[col]] = tuple(vals)
    kinds = {n: kinds_all[n] for n in variations}
    settings = _dataclass_from(PointSettings, strip_unit_keys(data["settings"]), "settings")
    rows = []
    for i, r in enumerate(data["rows"]):
        if not isinstance(r, Mapping):
            raise DesignError(f"sweep file: row {i} is not a table", field="rows")
        values = {n: r[value_column(n, kinds[n])] for n in variations}
        metrics = {attr: r.get(col, r.get(LEGACY_HEADERS.get(col, col)))
                   for attr, col in METRICS.items()}
        rows.append(SweepRow(index=int(r["index"]), values=values, status=str(r["status"]),
                             error=str(r.get("error") or ""), design=r.get("design"),
                             **metrics))
    return SweepResult(base_design=base, variations=variations, kinds=kinds,
                       sample=str(data["sample"]), seed=int(data["seed"]), settings=settings,
                       rows=tuple(rows), n_computed=int(data["n_computed"]),
                       n_cached=int(data["n_cached"]), code_version=str(data["code_version"]))


def load_sweep(path: str | os.PathLike[str]) -> SweepResult:
    """Read a ``sweep.json`` written by :meth:`SweepResult.to_json` (or ``flexure sweep``).

    Raises
    ------
    DesignError
        The file is not valid JSON or not a sweep file (see :func:`sweep_from_dict`).
    OSError
        The file cannot be read.
    """
    text = Path(path).read_text(encoding="utf-8")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise DesignError(f"{path}: not valid JSON ({exc})", field="sweep") from None
    return sweep_from_dict(data)
