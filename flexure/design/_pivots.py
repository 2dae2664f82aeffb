"""Parametric planar pivot designs: frozen, validated at construction.

Coordinates: the sheet lies in the xy plane with its mid-plane at z = 0, the
rotation axis is the x axis through the origin.  Each design lays out its
members in local coordinates (u along the beams, v across them) that map to
the sheet as u -> y, v -> x when the beams run *across* the axis
(bending-dominated) and u -> x, v -> y when they run *along* it
(torsion-dominated).  See :mod:`flexure.design._layout` for the construction.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Literal

from flexure._errors import DesignError
from flexure._validate import check_choice, check_int, check_length, check_nonnegative_length
from flexure.design._materials import Material, steel_301

__all__ = ["LeafPivot", "PivotDesign", "SerpentinePivot"]

Orientation = Literal["across", "along"]
#: Where the beams sit relative to the axis (the design field ``layout``; not a
#: :class:`flexure.Layout`, which is the planar geometry built from a design).
BeamLayout = Literal["centred", "offset"]

#: Largest dimension accepted for any feature, m (a sanity bound, not physics).
MAX_SIZE = 0.1
#: Smallest non-zero fillet radius, m (finer than any laser can cut).
MIN_FILLET = 1e-6


def _full_hard() -> Material:
    return steel_301("full-hard")


def _check_fillet(d: SerpentinePivot | LeafPivot) -> None:
    r = d.fillet_radius
    if 0 < r < MIN_FILLET:
        raise DesignError(
            f"fillet_radius = {r * 1e6:.6g} um is neither 0 (sharp corners) nor >= "
            f"{MIN_FILLET * 1e6:.3g} um (allowed: 0 or [1 um, gap / 2))", field="fillet_radius")


def _check_common(d: SerpentinePivot | LeafPivot) -> None:
    if not isinstance(d.material, Material):
        raise DesignError(f"material = {d.material!r} must be a Material", field="material")
    check_length("thickness", d.thickness, maximum=MAX_SIZE)
    check_nonnegative_length("min_feature", d.min_feature, maximum=MAX_SIZE)
    check_nonnegative_length("kerf", d.kerf, maximum=MAX_SIZE)
    check_nonnegative_length("fillet_radius", d.fillet_radius, maximum=MAX_SIZE)
    check_nonnegative_length("hole_diameter", d.hole_diameter, maximum=MAX_SIZE)
    _check_fillet(d)


def _check_feature(name: str, value: float, min_feature: float) -> None:
    if value < min_feature:
        raise DesignError(
            f"{name} = {value * 1e3:.6g} mm is below the minimum feature size "
            f"min_feature = {min_feature * 1e3:.6g} mm (allowed: >= min_feature)",
            field=name,
        )


def _check_hole(d: SerpentinePivot | LeafPivot, pad_sizes: dict[str, float]) -> None:
    if d.hole_diameter == 0:
        return
    for name, size in pad_sizes.items():
        limit = size - 2 * max(d.min_feature, 0.0)
        if d.hole_diameter >= limit:
            raise DesignError(
                f"hole_diameter = {d.hole_diameter * 1e3:.6g} mm does not fit the pad "
                f"({name} = {size * 1e3:.6g} mm leaves less than min_feature of material around "
                f"it; allowed: < {limit * 1e3:.6g} mm)",
                field="hole_diameter",
            )


@dataclass(frozen=True)
class SerpentinePivot:
    """A serpentine (meander) pivot: branches of beams in series joined by connectors.

    ``n_branches`` mirror-image branches work in parallel between the central
    output pad and the base pads; each branch is ``n_beams`` straight beams in
    series, joined alternately at their two ends by connectors.  The rotation
    angle of the output pad is shared equally by the beams of a branch.

    Parameters
    ----------
    beam_length : float, m
        Flexible length L of each beam (between the connectors' inner edges).
    beam_width : float, m
        In-plane width w of each beam.
    thickness : float, m
        Sheet thickness t.
    n_beams : int
        Beams in series per branch (1-64).
    n_branches : int
        Branches in parallel (1 or 2); two branches are mirror images.
    gap : float, m
        Slot width between neighbouring beams (and between a pad and its
        first beam); must exceed 0 and the minimum feature.
    connector_length : float, m
        Extent c of each connector along the beams; a connector spans two
        beam widths and the gap between them.
    fillet_radius : float, m
        Radius of the inner-corner fillets at the closed ends of the slots;
        less than gap / 2 (at gap / 2 the fillets of a slot end meet).
    orientation : {"across", "along"}
        Beams across the rotation axis (bending-dominated, default) or along
        it (torsion-dominated).
    layout : {"centred", "offset"}
        ``"centred"``: every beam's mid-point lies on the axis and the two
        branches are mirrored about the plane through the axis normal to the
        beams' stacking (x -> -x for "across"); ``"offset"``: the beams lie on
        one side of the axis at ``axis_offset`` from it and the second branch
        is their mirror image across the axis (y -> -y); about 2.6 times
        stiffer (``pivot-layout-notes.md``).  "offset" requires "across".
    axis_offset : float, m
        Distance from the axis to the near ends of the beams (offset layout
        only; ignored by the centred layout).
    output_pad_width, base_pad_width : float, m
        Widths of the output (central) pad and of each base pad across the
        beams; the pads span the meander's full length along the beams.
    hole_diameter : float, m
        Mounting hole at each pad's centre (0 for none).
    material : Material
    min_feature : float, m
        Smallest width or gap the laser can cut (spot size), checked.
    kerf : float, m
        Laser kerf to compensate in the cut files (0 for none).
    """

    beam_length: float = 1.0e-3
    beam_width: float = 0.1e-3
    thickness: float = 38e-6
    n_beams: int = 8
    n_branches: int = 2
    gap: float = 0.1e-3
    connector_length: float = 0.1e-3
    fillet_radius: float = 20e-6
    orientation: Orientation = "across"
    layout: BeamLayout = "centred"
    axis_offset: float = 0.2e-3
    output_pad_width: float = 0.6e-3
    base_pad_width: float = 0.6e-3
    hole_diameter: float = 0.3e-3
    material: Material = field(default_factory=_full_hard)
    min_feature: float = 25e-6
    kerf: float = 0.0

    kind = "serpentine"

    def __post_init__(self) -> None:
        _check_common(self)
        check_length("beam_length", self.beam_length, maximum=MAX_SIZE)
        check_length("beam_width", self.beam_width, maximum=MAX_SIZE)
        check_length("gap", self.gap, maximum=MAX_SIZE)
        check_length("connector_length", self.connector_length, maximum=MAX_SIZE)
        check_length("output_pad_width", self.output_pad_width, maximum=MAX_SIZE)
        check_length("base_pad_width", self.base_pad_width, maximum=MAX_SIZE)
        check_nonnegative_length("axis_offset", self.axis_offset, maximum=MAX_SIZE)
        check_int("n_beams", self.n_beams, minimum=1, maximum=64)
        check_int("n_branches", self.n_branches, minimum=1, maximum=2)
        check_choice("orientation", self.orientation, ("across", "along"))
        check_choice("layout", self.layout, ("centred", "offset"))
        if self.layout == "offset" and self.orientation != "across":
            raise DesignError(
                "layout = 'offset' needs orientation = 'across' (beams parallel to the axis "
                "are already off it; use layout = 'centred')",
                field="layout",
            )
        for name in ("beam_width", "gap", "connector_length"):
            _check_feature(name, getattr(self, name), self.min_feature)
        if self.fillet_radius >= self.gap / 2:
            # At gap / 2 the two fillets of a slot end meet and close the slot.
            raise DesignError(
                f"fillet_radius = {self.fillet_radius * 1e3:.6g} mm is too large for the gap "
                f"(allowed: < gap / 2 = {self.gap / 2 * 1e3:.6g} mm)",
                field="fillet_radius",
            )
        if self.fillet_radius > self.beam_width / 2:
            raise DesignError(
                f"fillet_radius = {self.fillet_radius * 1e3:.6g} mm is larger than the beam "
                f"allows (allowed: <= beam_width / 2 = {self.beam_width / 2 * 1e3:.6g} mm)",
                field="fillet_radius",
            )
        pad_u = self.beam_length + 2 * self.connector_length
        _check_hole(self, {"output_pad_width": self.output_pad_width,
                           "base_pad_width": self.base_pad_width,
                           "pad length (beam_length + 2 connector_length)": pad_u})

    @property
    def n_beams_total(self) -> int:
        """Number of beams in the whole pivot."""
        return self.n_beams * self.n_branches

    @property
    def rotation_per_beam_fraction(self) -> float:
        """Fraction of the output rotation each beam of a branch takes (1 / n_beams)."""
        return 1.0 / self.n_beams


@dataclass(frozen=True)
class LeafPivot:
    """A single straight leaf or torsion bar between a base pad and an output pad.

    The textbook case: with ``orientation="along"`` the bar lies on the axis
    and twists (k_t = G J / L); with ``"across"`` it crosses the axis at its
    mid-point and bends (k_t = E I / L).

    Parameters
    ----------
    length, width, thickness : float, m
        Flexible length, in-plane width and sheet thickness of the bar.
    orientation : {"along", "across"}
    pad_length : float, m
        Extent of each pad along the bar.
    pad_width : float, m
        Extent of each pad across the bar.
    fillet_radius : float, m
        Fillet at the four bar-to-pad corners.
    hole_diameter : float, m
        Mounting hole at each pad's centre (0 for none).
    material, min_feature, kerf
        As for :class:`SerpentinePivot`.
    """

    length: float = 2.0e-3
    width: float = 0.1e-3
    thickness: float = 38e-6
    orientation: Orientation = "along"
    pad_length: float = 0.6e-3
    pad_width: float = 1.0e-3
    fillet_radius: float = 20e-6
    hole_diameter: float = 0.3e-3
    material: Material = field(default_factory=_full_hard)
    min_feature: float = 25e-6
    kerf: float = 0.0

    kind = "leaf"

    def __post_init__(self) -> None:
        _check_common(self)
        check_length("length", self.length, maximum=MAX_SIZE)
        check_length("width", self.width, maximum=MAX_SIZE)
        check_length("pad_length", self.pad_length, maximum=MAX_SIZE)
        check_length("pad_width", self.pad_width, maximum=MAX_SIZE)
        check_choice("orientation", self.orientation, ("across", "along"))
        _check_feature("width", self.width, self.min_feature)
        if self.pad_width <= self.width + 2 * self.fillet_radius:
            raise DesignError(
                f"pad_width = {self.pad_width * 1e3:.6g} mm must exceed width + 2 fillet_radius "
                f"= {(self.width + 2 * self.fillet_radius) * 1e3:.6g} mm",
                field="pad_width",
            )
        if self.fillet_radius > self.length / 2:
            raise DesignError(
                f"fillet_radius = {self.fillet_radius * 1e3:.6g} mm is larger than the bar allows "
                f"(allowed: <= length / 2 = {self.length / 2 * 1e3:.6g} mm)",
                field="fillet_radius",
            )
        _check_hole(self, {"pad_length": self.pad_length, "pad_width": self.pad_width})


PivotDesign = SerpentinePivot | LeafPivot


def design_fields(design: PivotDesign) -> dict[str, object]:
    """Return the design's parameters (not the material) as a plain dict, SI units."""
    return {f.name: getattr(design, f.name) for f in fields(design) if f.name != "material"}

