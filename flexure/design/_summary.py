"""From a design to its planar outline (geometry package), and derived numbers."""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexure import fem, geometry
from flexure._errors import DesignError
from flexure.design._layout import Layout, layout
from flexure.design._pivots import LeafPivot, PivotDesign, SerpentinePivot

__all__ = ["DesignSummary", "outline", "remember_outline", "summarize"]


def outline(design: PivotDesign, *, cutting: bool = False,
            lay: Layout | None = None) -> geometry.Outline:
    """Return the design's outline as a :class:`geometry.Outline`.

    Parameters
    ----------
    design : SerpentinePivot or LeafPivot
    cutting : bool
        False (default): the part as designed, for analysis.  True: the laser
        path, compensated for ``design.kerf`` (material grown by kerf/2).
    lay : Layout, optional
        ``layout(design)``, when the caller has it already.

    Raises
    ------
    DesignError
        The outline is not one connected region or has a feature below
        ``design.min_feature`` (the geometry check's message is kept).
    """
    # The outline is a function of the (frozen, hashable) design alone, and its arrays
    # are read-only: built once per design and process (the analysis, its fillet check,
    # the resource estimate and the report's files all ask for it), or sent back by a
    # worker process that built it (remember_outline).
    key = (design, cutting)
    try:
        out = _OUTLINES.get(key)
    except TypeError:  # unhashable field values: build without the store
        return _build_outline(design, cutting, layout(design) if lay is None else lay)
    if out is None:
        out = _build_outline(design, cutting, layout(design) if lay is None else lay)
    remember_outline(design, out, cutting=cutting)
    return out


#: The outlines of this process, the most recently used last: at most
#: :data:`_OUTLINES_MAX`, the least recently used dropped first.
_OUTLINES: OrderedDict[tuple[PivotDesign, bool], geometry.Outline] = OrderedDict()
_OUTLINES_MAX = 16


def remember_outline(design: PivotDesign, out: geometry.Outline, *,
                     cutting: bool = False) -> None:
    """Let :func:`outline` return ``out`` for ``design`` (most recently used): e.g. an
    outline a worker process built for it and sent back, instead of building it again
    here (~1 s for the paper's pivot).  ``out`` must be ``outline(design,
    cutting=cutting)``; a design with unhashable fields is not remembered."""
    key = (design, cutting)
    try:
        _OUTLINES[key] = out
    except TypeError:
        return
    _OUTLINES.move_to_end(key)
    while len(_OUTLINES) > _OUTLINES_MAX:
        _OUTLINES.popitem(last=False)


def _build_outline(design: PivotDesign, cutting: bool, lay: Layout) -> geometry.Outline:
    try:
        return geometry.build_outline(
            lay.solids,
            [(tuple(c), r) for c, r in lay.holes],
            fillet_radius=design.fillet_radius,
            kerf=design.kerf if cutting else 0.0,
            min_feature=design.min_feature,
        )
    except geometry.GeometryError as exc:
        raise DesignError(f"outline: {exc}", field="outline") from None


@dataclass(frozen=True)
class DesignSummary:
    """Derived numbers of a design.

    Attributes
    ----------
    footprint : (2,) float, m
        Width (x) and height (y) of the outline's bounding box.
    outline_area : float, m^2
        Exact material area (arcs exact, holes removed).
    volume : float, m^3
    mass : float, kg
    n_beams : int
        Beams of the whole pivot (all branches; the design's ``n_beams`` is per branch).
    beam_rotation_fraction : float
        Share of the output rotation taken by each beam.
    stiffness_estimate : float, N*m/rad
        Ideal closed-form k_t: beams turning about their own mid-points with
        rigid connectors and pads (m E I / (n L) across the axis, m G J / (n L)
        along it, J from the Saint-Venant series); the FE models give the
        real value.
    stress_estimate_per_rad : float, Pa/rad
        Bending stress E t / (2 n L) per radian of output rotation (beams
        across the axis; NaN along it).
    """

    footprint: NDArray[np.float64]
    outline_area: float
    volume: float
    mass: float
    n_beams: int
    beam_rotation_fraction: float
    stiffness_estimate: float
    stress_estimate_per_rad: float

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready dict with unit-carrying keys (SI)."""
        return {
            "footprint_m": [float(v) for v in self.footprint],
            "outline_area_m2": self.outline_area,
            "volume_m3": self.volume,
            "mass_kg": self.mass,
            "n_beams_total": self.n_beams,
            "beam_rotation_fraction": self.beam_rotation_fraction,
            "stiffness_estimate_Nm_per_rad": self.stiffness_estimate,
            "stress_estimate_Pa_per_rad": self.stress_estimate_per_rad,
        }

    def lines(self) -> list[tuple[str, str]]:
        """(label, text) pairs in engineering units for printing."""
        w, h = self.footprint * 1e3
        return [
            ("footprint", f"{w:.4g} mm x {h:.4g} mm"),
            ("outline area", f"{self.outline_area * 1e6:.5g} mm^2"),
            ("mass", f"{self.mass * 1e6:.4g} mg"),
            ("beams", f"{self.n_beams} (each turns {self.beam_rotation_fraction:.4g} of the "
                      "output rotation)"),
            ("k_t ideal estimate", f"{self.stiffness_estimate * 1e6:.4g} uN*m/rad "
                                   "(closed form; run `flexure report` for FE)"),
        ]


def rectangle_torsion_constant(a: float, b: float) -> float:
    """Saint-Venant torsion constant J = beta a b^3 of an a x b rectangle, m^4.

    The series of Timoshenko & Goodier sec. 109, as the frame elements use it
    (:func:`fem.rectangular_torsion_coefficients`).
    """
    a, b = max(a, b), min(a, b)
    beta, _, _ = fem.rectangular_torsion_coefficients(a, b)
    return float(beta * a * b**3)


def summarize(design: PivotDesign) -> DesignSummary:
    """Return the derived numbers of a design (builds its outline)."""
    out = outline(design)
    m = design.material
    area = out.area
    volume = area * design.thickness
    t = design.thickness
    if isinstance(design, SerpentinePivot):
        n, branches, L, w = design.n_beams, design.n_branches, design.beam_length, design.beam_width
        across = design.orientation == "across"
        n_beams = design.n_beams_total
    elif isinstance(design, LeafPivot):
        n, branches, L, w = 1, 1, design.length, design.width
        across = design.orientation == "across"
        n_beams = 1
    else:  # pragma: no cover
        raise TypeError(design)
    if across:
        k_beam = m.youngs_modulus * w * t**3 / 12 / L
        stress = m.youngs_modulus * t / (2 * n * L)
    else:
        k_beam = m.shear_modulus * rectangle_torsion_constant(w, t) / L
        stress = float("nan")
    return DesignSummary(
        footprint=out.size,
        outline_area=area,
        volume=volume,
        mass=volume * m.density,
        n_beams=n_beams,
        beam_rotation_fraction=1.0 / n,
        stiffness_estimate=branches * k_beam / n,
        stress_estimate_per_rad=stress,
    )
