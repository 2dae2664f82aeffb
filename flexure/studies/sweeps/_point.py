"""One point of a sweep: build the design, analyse it, and return a plain, JSON-ready record.

:func:`run_point` is the function the sweep runs in-process, in worker
processes and on Dask workers: a top-level function of one picklable
:class:`PointTask`, returning a ``dict`` of plain numbers and strings (the
same record is stored in the cache).  User-input failures are recorded, not
raised: a :class:`~flexure.DesignError` (at construction, in the outline or
in the resonance set-up) gives status ``"invalid"``, a
:class:`~flexure.ConvergenceError` ``"not_converged"``, each with the reason.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Literal

import numpy as np

from flexure import fem
from flexure._errors import FlexureError
from flexure.design._file import design_to_dict
from flexure.design._layout import layout
from flexure.design._pivots import PivotDesign
from flexure.design._summary import summarize
from flexure.dynamics._resonance import ResonanceOptions, resonance
from flexure.models._dispatch import analyze
from flexure.models._options import AnalysisOptions, BeamModelOptions
from flexure.studies.sweeps._space import point_design

__all__ = ["LEGACY_HEADERS", "METRICS", "PointSettings", "PointTask", "code_version",
           "point_key", "run_point"]

#: Metric name -> column header with its unit (the CSV and JSON keys).
METRICS: dict[str, str] = {
    "stiffness_linear": "stiffness_linear_Nm_per_rad",
    "stiffness_secant": "stiffness_secant_Nm_per_rad",
    "torque_at_max": "torque_at_max_Nm",
    # The beam network's stress (beam centre lines: no fillet concentration; the
    # headers name the model), and with ``fillet_stress`` the plate's at the fillets.
    "peak_von_mises": "peak_von_mises_beam_Pa",
    "yield_safety_factor": "yield_safety_factor_beam",
    "fatigue_safety_factor": "fatigue_safety_factor_beam",
    "fillet_peak_von_mises": "peak_von_mises_plate_fillets_Pa",
    "fillet_peak_von_mises_lower": "peak_von_mises_plate_fillets_lower_Pa",
    "fillet_peak_von_mises_upper": "peak_von_mises_plate_fillets_upper_Pa",
    "fillet_yield_safety_factor": "yield_safety_factor_plate_fillets",
    "fillet_fatigue_safety_factor": "fatigue_safety_factor_plate_fillets",
    "mass": "mass_kg",
    "footprint_width": "footprint_width_m",
    "footprint_height": "footprint_height_m",
    "axis_drift": "axis_drift_m",
    "first_mode": "first_mode_Hz",
    "stroke_amplitude": "stroke_amplitude_rad",
    "stroke_frequency": "stroke_frequency_Hz",
    "natural_frequency": "natural_frequency_Hz",
    "resonant_mass": "resonant_mass_kg",
    "mass_for_target": "mass_for_target_kg",
}

#: Headers of files written before the stress columns named their model.
LEGACY_HEADERS = {"peak_von_mises_beam_Pa": "peak_von_mises_Pa",
                  "yield_safety_factor_beam": "yield_safety_factor",
                  "fatigue_safety_factor_beam": "fatigue_safety_factor"}

Geometry = Literal["outline", "layout"]


@dataclass(frozen=True)
class PointSettings:
    """How every point of a sweep is analysed.

    Parameters
    ----------
    options : AnalysisOptions
    model : BeamModelOptions
    resonance : ResonanceOptions or None
        Also run the stroke model (eq. 1-2) on the torque curve; None to skip.
    geometry : {"outline", "layout"}
        ``"outline"``: build the exact outline (fillets, holes, the
        minimum-feature check) for the mass and footprint, as the report does;
        ``"layout"``: take them from the layout rectangles (about 0.1 % low in
        area: no fillets; about 0.4 s per design cheaper, no outline check).
    fillet_stress : bool
        Also the peak von Mises at the fillets from the report's plate fillet study
        (:func:`flexure.models.fillet_stress_study`: fillet elements r/2, r/4, r/8, the
        observed order and Roache's band), scaled by the beam network's nonlinear /
        linear stress ratio where it differs by more than 1 %, with its band and the
        safety factors from the band's upper bound; about 3-6 s a point.  The pure
        torque at the design angle only: the operating loads are the report's.
    """

    options: AnalysisOptions
    model: BeamModelOptions
    resonance: ResonanceOptions | None = None
    geometry: Geometry = "outline"
    fillet_stress: bool = False


@dataclass(frozen=True)
class PointTask:
    """A point to analyse: the base design and the values that replace its fields."""

    base: PivotDesign
    values: Mapping[str, Any]
    settings: PointSettings


def _jsonable(value: Any) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, float):
        return repr(value)  # exact, and NaN-safe
    return value


@lru_cache(maxsize=1)
def code_version() -> str:
    """Hash of the flexure, fem and geometry sources (a changed solver invalidates the cache)."""
    from flexure import geometry

    h = hashlib.sha256()
    # The whole flexure package (three levels up from flexure/studies/sweep/), and fem and
    # geometry (in a source tree they are symlinks there, which rglob does not follow).
    for pkg in (fem, geometry, Path(__file__).resolve().parents[2]):
        root = pkg if isinstance(pkg, Path) else Path(pkg.__file__).parent  # type: ignore[arg-type]
        for path in sorted(root.rglob("*.py")):
            h.update(str(path.relative_to(root)).encode())
            h.update(path.read_bytes())
    return h.hexdigest()[:16]


def point_key(task: PointTask) -> str:
    """Cache key of a point: hash of its design (TOML dict), the settings and the code version."""
    try:
        design: Any = design_to_dict(point_design(task.base, task.values))
    except FlexureError:  # invalid at construction: key on what was asked for
        design = {"base": design_to_dict(task.base), "values": _jsonable(dict(task.values))}
    text = json.dumps({"design": design, "settings": _jsonable(task.settings),
                       "code": code_version()}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:40]


def _layout_geometry(design: PivotDesign) -> tuple[float, float, float]:
    """Mass (kg) and footprint (m) from the layout rectangles (no fillets)."""
    lay = layout(design)
    area = 0.0
    for p in lay.solids:
        x, y = p[:, 0], p[:, 1]
        area += abs(0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)))
    area -= sum(math.pi * r**2 for _, r in lay.holes)
    pts = np.vstack(lay.solids)
    size = pts.max(axis=0) - pts.min(axis=0)
    return area * design.thickness * design.material.density, float(size[0]), float(size[1])


def _finite(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def _record(status: str, error: str, design: dict[str, Any] | None,
            metrics: Mapping[str, float | None]) -> dict[str, Any]:
    return {"status": status, "error": error, "design": design,
            "metrics": {k: _finite(metrics.get(k)) for k in METRICS}}


def _fillet_metrics(design: PivotDesign, options: AnalysisOptions,
                    beam: Any) -> dict[str, float | None]:
    """The plate's fillet study (nonlinear-scaled as the report does): value, band and
    the safety factors from the band's upper bound."""
    from flexure.models._stress import (
        fillet_stress_study,
        nonlinear_stress_ratio,
        with_nonlinear_scale,
    )

    st = with_nonlinear_scale(fillet_stress_study(design, options),
                              nonlinear_stress_ratio(beam))
    m = design.material
    return {"fillet_peak_von_mises": st.value,
            "fillet_peak_von_mises_lower": st.lower,
            "fillet_peak_von_mises_upper": st.upper,
            "fillet_yield_safety_factor": (None if m.design_yield_strength is None
                                           else m.design_yield_strength / st.upper),
            "fillet_fatigue_safety_factor": (None if m.fatigue_strength is None
                                             else m.fatigue_strength / st.upper)}


def run_point(task: PointTask) -> dict[str, Any]:
    """Analyse one point; return ``{"status", "error", "design", "metrics"}`` (JSON-ready).

    ``metrics`` maps every name of :data:`METRICS` to a float (SI) or None
    (not computed or not available).  Exceptions other than user-input and
    convergence errors (bugs) propagate.
    """
    s = task.settings
    metrics: dict[str, float | None] = {}
    design_dict: dict[str, Any] | None = None
    stage = "design"
    try:
        design = point_design(task.base, task.values)
        design_dict = design_to_dict(design)
        stage = "geometry"
        if s.geometry == "outline":
            summary = summarize(design)
            metrics["mass"] = summary.mass
            metrics["footprint_width"] = float(summary.footprint[0])
            metrics["footprint_height"] = float(summary.footprint[1])
        else:
            m, w, h = _layout_geometry(design)
            metrics.update(mass=m, footprint_width=w, footprint_height=h)
        stage = "analysis"
        a = analyze(design, s.model, s.options)
        metrics.update(
            stiffness_linear=a.stiffness_linear, stiffness_secant=a.stiffness_secant,
            torque_at_max=a.torque_at_max, peak_von_mises=a.peak_von_mises,
            yield_safety_factor=a.yield_safety_factor,
            fatigue_safety_factor=a.fatigue_safety_factor, axis_drift=a.axis_drift,
            first_mode=a.modes_hz[0] if a.modes_hz else None)
        if s.fillet_stress and design.fillet_radius > 0:
            stage = "fillet stress"
            metrics.update(_fillet_metrics(design, s.options, a))
        if s.resonance is not None:
            stage = "resonance"
            r = resonance(a, s.resonance)
            metrics.update(stroke_amplitude=r.stroke_amplitude, stroke_frequency=r.frequency,
                           natural_frequency=r.natural_frequency, resonant_mass=r.resonant_mass,
                           mass_for_target=r.mass_for_target)
    except (FlexureError, fem.ModelError) as exc:
        return _record("invalid", f"{stage}: {exc}", design_dict, metrics)
    except fem.ConvergenceError as exc:
        return _record("not_converged", f"{stage}: {exc}", design_dict, metrics)
    return _record("ok", "", design_dict, metrics)

