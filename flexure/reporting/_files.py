"""Write a design report: report.json, report.md, pictures, and the files to cut."""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Iterable
from pathlib import Path

from flexure._errors import FlexureError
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


def _plate_field_plot(rep: DesignReport, path: Path) -> Path | None:
    from flexure.visuals._report import field_plot

    return None if rep.models is None else field_plot(rep, path, rep.models.plate)


def _stroke_plot(rep: DesignReport, path: Path) -> Path | None:
    from flexure.visuals._dynamics import plot_time_history

    return None if rep.resonance is None else plot_time_history(rep.resonance.solution, path)


def _picture(module: str, name: str) -> Callable[[DesignReport, Path], Path | None]:
    """``module.name(rep, path)``, the module imported when drawn (matplotlib is loaded by
    the process that draws, and only for the pictures)."""

    def draw(rep: DesignReport, path: Path) -> Path | None:
        import importlib

        return getattr(importlib.import_module(module), name)(rep, path)

    return draw


#: The report's pictures other than the drawing ``pivot.png`` (:func:`export`), in the
#: order report.md lists them: file name -> function(report, path) -> path or None.
_PICTURES: dict[str, Callable[[DesignReport, Path], Path | None]] = {
    "torque_angle.png": _picture("flexure.visuals._report", "torque_plot"),
    "stress_angle.png": _picture("flexure.visuals._report", "stress_plot"),
    "von_mises.png": _picture("flexure.visuals._report", "field_plot"),
    "von_mises_plate.png": _plate_field_plot,
    "stroke.png": _stroke_plot,
    "axis_orbit.png": _picture("flexure.visuals._report", "orbit_plot"),
}
#: Drawn by the second process: about half of the drawing time, with the drawing
#: ``pivot.png``, the stress and the orbit pictures left to this one.
_CHILD_PICTURES = ("torque_angle.png", "von_mises.png", "von_mises_plate.png", "stroke.png")


def _draw(rep: DesignReport, folder: Path, names: Iterable[str]
          ) -> list[tuple[str, Path | None]]:
    return [(name, _PICTURES[name](rep, folder / name)) for name in names]


class _PictureProcess:
    """Some pictures drawn in a forked process, where there are two cores and fork (else
    :attr:`names` is empty and this process draws them all)."""

    def __init__(self, rep: DesignReport, folder: Path, names: tuple[str, ...]) -> None:
        from flexure._forked import ForkedCall, two_cores

        self._call = ForkedCall.start(_draw, rep, folder, names) if two_cores() else None
        self.names: tuple[str, ...] = () if self._call is None else names

    def result(self) -> dict[str, Path | None]:
        """The pictures the process drew, by name; raises what it raised."""
        from flexure._forked import ChildDied

        if self._call is None:
            return {}
        try:
            return dict(self._call.result())
        except ChildDied as exc:
            raise FlexureError("the process drawing the report's pictures ended abruptly "
                               f"({exc}); run with --no-plots to write the report without "
                               "them") from None

    def stop(self) -> None:
        """End the process if it still runs (an error or Ctrl-C here: not worth waiting
        for); nothing after :meth:`result`."""
        if self._call is not None:
            self._call.stop()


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
    one are removed; report.json is written last.  ``plots=False`` writes no PNG.
    Where there are fork and two cores, a forked process draws half of the pictures
    (:data:`_CHILD_PICTURES`) while this one writes the rest; an error there is raised
    here, before report.md and report.json are written.
    """
    from flexure.models._fields import has_pivot_fields, write_pivot_fields

    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    child = _PictureProcess(rep, folder, _CHILD_PICTURES) if plots else None
    try:
        written = export(rep.design, folder, formats=("dxf", "svg", "png") if plots
                         else ("dxf", "svg"))
        if child is not None:
            drawn = dict(_draw(rep, folder, [n for n in _PICTURES if n not in child.names]))
            drawn.update(child.result())
            written.extend(path for name in _PICTURES if (path := drawn.get(name)) is not None)
    finally:
        if child is not None:
            child.stop()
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
