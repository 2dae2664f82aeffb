"""Stiffness-versus-geometry sweeps: many designs, analysed in parallel, cached and resumable.

>>> import flexure
>>> result = flexure.sweep(flexure.bhushan_tomlin(), {"n_beams": [6, 8]})  # doctest: +SKIP
>>> [round(r.stiffness_linear * 1e6, 1) for r in result.rows]              # doctest: +SKIP
[26.8, 20.1]

Every point is analysed as the report does: the design is built and
validated, its outline gives mass and footprint, the beam model gives the
stiffness, torque-angle curve and stress to ``options.max_rotation``, and
optionally the stroke model gives the resonant amplitude and frequency.
Points that are not valid designs or whose solve does not converge are kept
as rows with their status and reason.  With ``cache_dir`` each finished
point is stored as one JSON file, so an interrupted sweep resumes where it
stopped.
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexure._errors import DesignError
from flexure._progress import Progress
from flexure.design._file import design_to_dict
from flexure.design._pivots import PivotDesign
from flexure.dynamics._resonance import ResonanceOptions
from flexure.io._files import atomic_write_text, json_ready, unit_keys
from flexure.models._options import AnalysisOptions, BeamModelOptions
from flexure.studies.sweeps._cache import PointCache
from flexure.studies.sweeps._point import (
    METRICS,
    Geometry,
    PointSettings,
    PointTask,
    code_version,
    point_key,
)
from flexure.studies.sweeps._run import check_scheduler_address, execute
from flexure.studies.sweeps._space import field_kinds, make_points, normalize_variations

__all__ = ["SWEEP_OPTIONS", "SweepResult", "SweepRow", "sweep", "value_column"]

#: Default analysis of a sweep point: the full stroke, no pure-torque path, no modes.
SWEEP_OPTIONS = AnalysisOptions(drift=False, n_modes=0)


def value_column(name: str, kind: str) -> str:
    """Column header of a varied field: lengths carry ``_m``, integers and choices none."""
    return f"{name}_m" if kind == "length" else name


@dataclass(frozen=True)
class SweepRow:
    """One point of a sweep (SI units; None where not computed or not available).

    Attributes
    ----------
    index : int
        Position of the point in the sample.
    values : dict of str -> value
        The varied fields at this point (m for lengths).
    status : {"ok", "invalid", "not_converged"}
    error : str
        Why the point failed, starting with the stage (``design``,
        ``geometry``, ``analysis`` or ``resonance``); empty if ok.
    design : dict or None
        The point's design as a design-file dict (:func:`flexure.design_to_dict`).
    stiffness_linear, stiffness_secant : float, N*m/rad
        Small-angle k_t and T(max) / max.
    torque_at_max : float, N*m
    peak_von_mises : float, Pa
        The beam network's (beam centre lines: no fillet concentration).
    yield_safety_factor, fatigue_safety_factor : float
        From ``peak_von_mises``.
    fillet_peak_von_mises : float, Pa
        With ``fillet_stress``: the plate fillet study's peak at the fillets (three
        levels, r/2 to r/8), scaled for nonlinearity where it exceeds 1 %, under the pure
        torque at the design angle.
    fillet_peak_von_mises_lower, fillet_peak_von_mises_upper : float, Pa
        Its uncertainty band (the observed order and Roache's GCI, as the report's).
    fillet_yield_safety_factor, fillet_fatigue_safety_factor : float
        From the band's upper bound.
    mass : float, kg
        Mass of the pivot.
    footprint_width, footprint_height : float, m
        Bounding box of the outline in x and y.
    axis_drift : float, m
        Only with ``options.drift``.
    first_mode : float, Hz
        Only with ``options.n_modes > 0``.
    stroke_amplitude : float, rad
        Steady-state stroke amplitude (with ``resonance``).
    stroke_frequency, natural_frequency : float, Hz
    resonant_mass, mass_for_target : float, kg
    """

    index: int
    values: Mapping[str, Any]
    status: str
    error: str = ""
    design: Mapping[str, Any] | None = None
    stiffness_linear: float | None = None
    stiffness_secant: float | None = None
    torque_at_max: float | None = None
    peak_von_mises: float | None = None
    yield_safety_factor: float | None = None
    fatigue_safety_factor: float | None = None
    fillet_peak_von_mises: float | None = None
    fillet_peak_von_mises_lower: float | None = None
    fillet_peak_von_mises_upper: float | None = None
    fillet_yield_safety_factor: float | None = None
    fillet_fatigue_safety_factor: float | None = None
    mass: float | None = None
    footprint_width: float | None = None
    footprint_height: float | None = None
    axis_drift: float | None = None
    first_mode: float | None = None
    stroke_amplitude: float | None = None
    stroke_frequency: float | None = None
    natural_frequency: float | None = None
    resonant_mass: float | None = None
    mass_for_target: float | None = None

    @property
    def ok(self) -> bool:
        """True if the point was analysed."""
        return self.status == "ok"

    @classmethod
    def from_record(cls, index: int, values: Mapping[str, Any],
                    record: Mapping[str, Any]) -> SweepRow:
        """Build a row from a :func:`~flexure.studies.sweeps._point.run_point` record."""
        metrics = record.get("metrics") or {}
        return cls(index=index, values=dict(values), status=str(record["status"]),
                   error=str(record.get("error", "")), design=record.get("design"),
                   **{k: metrics.get(k) for k in METRICS})


@dataclass(frozen=True, eq=False)
class SweepResult:
    """The rows of a sweep, in point order, with what produced them.

    Attributes
    ----------
    base_design : PivotDesign
    variations : dict of str -> tuple
        The values (grid) or ranges / choices (random, LHS) per field, SI.
    kinds : dict of str -> str
        ``"length"``, ``"integer"`` or ``"choice"`` per varied field.
    sample : {"grid", "random", "lhs"}
    seed : int
    settings : PointSettings
        Analysis, model, resonance and geometry settings of every point.
    rows : tuple of SweepRow
    n_computed, n_cached : int
        Points analysed in this call and points read from the cache.
    code_version : str
        Hash of the sources that produced the numbers (part of the cache key).
    """

    base_design: PivotDesign
    variations: dict[str, tuple[Any, ...]]
    kinds: dict[str, str]
    sample: str
    seed: int
    settings: PointSettings
    rows: tuple[SweepRow, ...]
    n_computed: int = 0
    n_cached: int = 0
    code_version: str = ""

    @property
    def columns(self) -> tuple[str, ...]:
        """CSV headers, units in the names: index, status, varied fields, metrics, error."""
        varied = tuple(value_column(n, self.kinds[n]) for n in self.variations)
        return ("index", "status", *varied, *METRICS.values(), "error")

    @property
    def ok_rows(self) -> tuple[SweepRow, ...]:
        """Rows that were analysed."""
        return tuple(r for r in self.rows if r.ok)

    def column(self, name: str) -> NDArray[Any]:
        """A column as an array: a metric or varied-field name (NaN where missing).

        ``name`` is an attribute of :class:`SweepRow` (``"stiffness_linear"``)
        or a varied field (``"beam_length"``); numbers come as float arrays,
        choices as object arrays.
        """
        if name in self.variations:
            vals = [r.values[name] for r in self.rows]
            if self.kinds[name] == "choice":
                return np.array(vals, dtype=object)
            return np.array(vals, dtype=float)
        if name not in METRICS:
            raise KeyError(f"no column {name!r} (varied: {list(self.variations)}, "
                           f"metrics: {list(METRICS)})")
        return np.array([np.nan if getattr(r, name) is None else getattr(r, name)
                         for r in self.rows], dtype=float)

    def row_dict(self, row: SweepRow) -> dict[str, Any]:
        """The row keyed by the CSV headers (SI values, None where missing)."""
        out: dict[str, Any] = {"index": row.index, "status": row.status}
        for n in self.variations:
            out[value_column(n, self.kinds[n])] = row.values[n]
        for attr, col in METRICS.items():
            out[col] = getattr(row, attr)
        out["error"] = row.error
        return out

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write the rows as CSV (atomic; folder created); units in the headers, full precision."""
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(self.columns)
        for row in self.rows:
            d = self.row_dict(row)
            writer.writerow(["" if d[c] is None else repr(d[c]) if isinstance(d[c], float)
                             else d[c] for c in self.columns])
        return atomic_write_text(path, buf.getvalue())

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict: the set-up, the columns and the rows (each with its design)."""
        from dataclasses import asdict

        return {
            "format": "flexure-sweep/1",
            "code_version": self.code_version,
            "base_design": design_to_dict(self.base_design),
            "sample": self.sample,
            "seed": self.seed,
            "variations": {value_column(n, self.kinds[n]): list(v)
                           for n, v in self.variations.items()},
            "settings": unit_keys(asdict(self.settings)),
            "n_points": len(self.rows),
            "n_ok": len(self.ok_rows),
            "n_computed": self.n_computed,
            "n_cached": self.n_cached,
            "columns": list(self.columns),
            "rows": [{**self.row_dict(r), "design": r.design} for r in self.rows],
        }

    def to_json(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`to_dict` as JSON (atomic); non-finite numbers become null."""
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        return atomic_write_text(path, json.dumps(json_ready(self.to_dict()), indent=1))

    def plot(self, path: str | os.PathLike[str]) -> Path:
        """Write a PNG of stiffness and peak stress against each varied field (atomic)."""
        from flexure.visuals._sweep import plot_sweep

        Path(path).parent.mkdir(parents=True, exist_ok=True)
        return plot_sweep(self, path)


def sweep(base_design: PivotDesign, variations: Mapping[str, Any], *, sample: str = "grid",
          n_samples: int | None = None, seed: int = 0,
          options: AnalysisOptions = SWEEP_OPTIONS,
          model: BeamModelOptions | None = None,
          resonance: ResonanceOptions | None = None,
          geometry: Geometry = "outline", fillet_stress: bool = False,
          jobs: int = 1, cache_dir: str | os.PathLike[str] | None = None,
          progress: Progress | None = None, scheduler: Any = None) -> SweepResult:
    """Analyse a family of designs obtained by varying fields of a base design.

    Parameters
    ----------
    base_design : SerpentinePivot or LeafPivot
    variations : dict of str -> sequence
        Field name -> values (``sample="grid"``: the Cartesian product is
        taken, the last field fastest) or ``(low, high)`` (random / LHS; integer
        fields inclusive, choice fields a list of choices).  Lengths in m.
        Any design field but ``material`` may vary, plus ``temper``.
    sample : {"grid", "random", "lhs"}
        Full grid, independent uniform samples, or a Latin hypercube
        (:class:`scipy.stats.qmc.LatinHypercube`).
    n_samples : int, optional
        Number of points for random / LHS.
    seed : int
        Seed of the random and LHS samples.
    options : AnalysisOptions
        What to compute per point (default :data:`SWEEP_OPTIONS`: 60 deg in
        12 steps, no pure-torque path, no modes).
    model : BeamModelOptions, optional
    resonance : ResonanceOptions, optional
        Also run the stroke model on each torque curve.
    geometry : {"outline", "layout"}
        Mass and footprint from the exact outline (default; also checks the
        minimum feature) or from the layout rectangles (faster).
    fillet_stress : bool
        Also the plate model's peak stress at the fillets per point
        (:class:`PointSettings`; the beam network's columns cannot see the fillets).
    jobs : int
        Worker processes (``concurrent.futures.ProcessPoolExecutor``); 1 runs
        in this process.
    cache_dir : path, optional
        Folder with one JSON file per finished point; points found there are
        not recomputed (resume).
    progress : Progress, optional
        ``progress("sweep", done, total)`` before the first point and after each
        point (cached ones included); see :mod:`flexure._progress`.
    scheduler : str or dask.distributed.Client, optional
        Run the points on a Dask cluster (``"tcp://host:8786"``) instead of
        local processes.

    Returns
    -------
    SweepResult
        Rows in point order, whatever the completion order.

    Raises
    ------
    DesignError
        Unknown field (the message lists the allowed ones), bad sampling or
        value lists.  Invalid designs at individual points are not raised:
        their rows carry ``status="invalid"`` and the reason.
    """
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise DesignError(f"jobs = {jobs!r} must be an integer >= 1", field="jobs")
    if geometry not in ("outline", "layout"):
        raise DesignError(f"geometry = {geometry!r} must be 'outline' or 'layout'",
                          field="geometry")
    if isinstance(scheduler, str):
        check_scheduler_address(scheduler)  # before any point runs
    varied = normalize_variations(base_design, variations, sample)
    kinds = {n: field_kinds(base_design)[n] for n in varied}
    points = make_points(base_design, varied, sample, n_samples, seed)
    settings = PointSettings(options=options, model=model or BeamModelOptions(),
                             resonance=resonance, geometry=geometry,
                             fillet_stress=bool(fillet_stress))
    tasks = [PointTask(base_design, p, settings) for p in points]
    cache = PointCache(cache_dir) if cache_dir is not None else None
    keys = [point_key(t) for t in tasks] if cache is not None else []
    records: dict[int, dict[str, Any]] = {}
    total = len(tasks)

    def report() -> None:
        if progress is not None:
            progress("sweep", len(records), total)

    report()

    pending: list[tuple[int, PointTask]] = []
    for i, task in enumerate(tasks):
        hit = cache.get(keys[i]) if cache is not None else None
        if hit is None:
            pending.append((i, task))
        else:
            records[i] = hit
            report()
    n_cached = len(records)

    def done(index: int, record: dict[str, Any]) -> None:
        if cache is not None:
            cache.put(keys[index], record)
        records[index] = record
        report()

    execute(pending, done, jobs=jobs, scheduler=scheduler)
    rows = tuple(SweepRow.from_record(i, points[i], records[i]) for i in range(total))
    return SweepResult(base_design=base_design, variations=varied, kinds=kinds, sample=sample,
                       seed=seed, settings=settings, rows=rows, n_computed=len(pending),
                       n_cached=n_cached, code_version=code_version())
