"""Write a design report: report.json, report.md, pictures, and the files to cut."""

from __future__ import annotations

import json
import os
from pathlib import Path

from flexure.io._export import export
from flexure.io._files import atomic_write_text, json_ready
from flexure.reporting._markdown import markdown
from flexure.reporting._report import DesignReport, field_analysis

__all__ = ["REPORT_FILES", "report_json", "write_report"]


def report_json(rep: DesignReport) -> str:
    """The report's JSON text (NaN and infinities written as null)."""
    return json.dumps(json_ready(rep.as_dict()), indent=2)


#: Every file :func:`write_report` can write.  Those of an earlier report that this one
#: does not write (``von_mises_plate.png`` of a ``--compare`` run, ``fields.vtu`` of a
#: plate run, ``stroke.png`` with a resonance) are removed, so that a report folder
#: never shows a picture of another analysis.  No other file is touched.
REPORT_FILES = ("report.json", "report.md", "torque_angle.png", "stress_angle.png",
                "von_mises.png", "von_mises_plate.png", "stroke.png", "axis_orbit.png",
                "fields.vtu",
                "pivot.dxf", "pivot.svg", "pivot.png")


def write_report(rep: DesignReport, out_dir: str | os.PathLike[str], *,
                 plots: bool = True) -> list[Path]:
    """Write the report files into ``out_dir`` (created); return their paths.

    ``report.json``, ``report.md``, ``torque_angle.png``, ``stress_angle.png``,
    ``von_mises.png``, ``stroke.png`` and ``axis_orbit.png`` (with a resonance), the cut files
    ``pivot.dxf``, ``pivot.svg`` plus the drawing ``pivot.png``, and ``fields.vtu``:
    the whole pivot's displacement (m) and von Mises stress (Pa) at the analysed angle
    for ParaView (:func:`flexure.write_pivot_fields`), from the model
    whose peak the report states (:func:`flexure.reporting._report.field_analysis`);
    not written when the report has no plate or solid field (report.md says so).
    Files of :data:`REPORT_FILES` left by an earlier report and not written by this
    one are removed; report.json is written last.  ``plots=False`` writes no PNG
    (the pictures take about a third of a default report's time).
    """
    from flexure.models._fields import has_pivot_fields, write_pivot_fields
    from flexure.visuals._dynamics import plot_time_history
    from flexure.visuals._report import field_plot, orbit_plot, stress_plot, torque_plot

    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    written = export(rep.design, folder, formats=("dxf", "svg", "png") if plots
                     else ("dxf", "svg"))
    if plots:
        written.append(torque_plot(rep, folder / "torque_angle.png"))
        written.append(stress_plot(rep, folder / "stress_angle.png"))
        field_png = field_plot(rep, folder / "von_mises.png")
        if field_png is not None:
            written.append(field_png)
        if rep.models is not None:
            plate_png = field_plot(rep, folder / "von_mises_plate.png", rep.models.plate)
            if plate_png is not None:
                written.append(plate_png)
        if rep.resonance is not None:
            written.append(plot_time_history(rep.resonance.solution, folder / "stroke.png"))
        orbit_png = orbit_plot(rep, folder / "axis_orbit.png")
        if orbit_png is not None:
            written.append(orbit_png)
    pictures = [p.name for p in written if p.suffix == ".png"]
    source = field_analysis(rep)
    fields = None
    if source is not None and has_pivot_fields(source[0]):
        fields = write_pivot_fields(source[0], folder / "fields.vtu")
        written.append(fields)
    written.append(atomic_write_text(
        folder / "report.md",
        markdown(rep, pictures, fields=None if fields is None else fields.name)))
    names = {p.name for p in written} | {"report.json"}
    for stale in REPORT_FILES:
        if stale not in names:
            (folder / stale).unlink(missing_ok=True)
    written.append(atomic_write_text(folder / "report.json", report_json(rep)))
    return written
