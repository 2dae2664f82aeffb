"""Built-in designs, including the paper's pivot.

The presets are plain functions returning a design; :data:`PRESETS` maps the
names used on the command line and in design files to them.
"""

from __future__ import annotations

from collections.abc import Callable

from flexure._errors import DesignError
from flexure.design._pivots import LeafPivot, PivotDesign, SerpentinePivot

__all__ = ["PRESETS", "bhushan_tomlin", "preset"]


def bhushan_tomlin() -> SerpentinePivot:
    """The compliant pivot of Bhushan & Tomlin, Table 1: 16 beams, 1 mm x 0.1 mm x 38 um, 301 steel.

    The paper gives 16 beams of 1 mm x 0.1 mm x 38 um but not how they are
    connected.  Sixteen mechanically parallel beams would each take the whole
    60 deg and reach about 3 GPa, so the beams are arranged as **2 mirrored
    branches of 8 beams in series**: each beam then turns 60/8 = 7.5 deg and
    bends to sigma ~ E t theta / (2 L) ~ 0.48 GPa, below the paper's 0.8 GPa.
    Every beam crosses the rotation axis at its mid-point (the "centred"
    layout), the two branches are mirror images in x -> -x and march outward
    from the central output pad to two base pads; this layout is the one
    consistent with the paper's k_t ~ 20 uNm/rad
    (``shared/reference/pivot-layout-notes.md``).  Gaps and connectors are
    0.1 mm, the inner-corner fillets 20 um, the material full-hard AISI 301.
    """
    return SerpentinePivot(
        beam_length=1.0e-3,
        beam_width=0.1e-3,
        thickness=38e-6,
        n_beams=8,
        n_branches=2,
        gap=0.1e-3,
        connector_length=0.1e-3,
        fillet_radius=20e-6,
        orientation="across",
        layout="centred",
    )


def bhushan_tomlin_offset() -> SerpentinePivot:
    """The same 16 beams in the *offset* layout (beams at 0.2-1.2 mm from the axis).

    Kept to show why the centred layout is the right one: about 2.6 times
    stiffer under a rotation about the fixed axis (pivot-layout-notes.md).
    """
    return SerpentinePivot(layout="offset", axis_offset=0.2e-3)


def torsion_bar() -> LeafPivot:
    """A straight torsion bar on the axis, 2 mm x 0.1 mm x 38 um (k_t = G J / L)."""
    return LeafPivot(orientation="along")


def bending_leaf() -> LeafPivot:
    """A straight leaf crossing the axis, 1 mm x 0.1 mm x 38 um (k_t = E I / L)."""
    return LeafPivot(length=1.0e-3, orientation="across")


#: Preset name -> function returning the design.
PRESETS: dict[str, Callable[[], PivotDesign]] = {
    "bhushan-tomlin": bhushan_tomlin,
    "bhushan-tomlin-offset": bhushan_tomlin_offset,
    "torsion-bar": torsion_bar,
    "bending-leaf": bending_leaf,
}


def preset(name: str) -> PivotDesign:
    """Return the preset design called ``name`` (see :data:`PRESETS`).

    Raises
    ------
    DesignError
        Unknown preset name.
    """
    try:
        factory = PRESETS[name]
    except KeyError:
        raise DesignError(
            f"preset = {name!r} is not a known preset (choose one of: {', '.join(PRESETS)})",
            field="preset",
        ) from None
    return factory()
