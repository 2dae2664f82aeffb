"""The design: material, pivot geometry parameters, presets, design files, layout, outline.

Step one of the data flow design -> models -> dynamics -> studies -> report.
"""

from __future__ import annotations

from flexure.design._file import design_from_dict, design_to_dict, load_design, save_design
from flexure.design._layout import Layout, layout
from flexure.design._materials import STEEL_301, Material, Temper, steel_301
from flexure.design._network import BeamNetwork, BodyRole, RigidBody, Segment, SegmentRole
from flexure.design._pivots import LeafPivot, PivotDesign, SerpentinePivot
from flexure.design._presets import PRESETS, bhushan_tomlin, preset
from flexure.design._summary import DesignSummary, outline, summarize

__all__ = [
    "PRESETS",
    "STEEL_301",
    "BeamNetwork",
    "BodyRole",
    "DesignSummary",
    "Layout",
    "LeafPivot",
    "Material",
    "PivotDesign",
    "RigidBody",
    "Segment",
    "SegmentRole",
    "SerpentinePivot",
    "Temper",
    "bhushan_tomlin",
    "design_from_dict",
    "design_to_dict",
    "layout",
    "load_design",
    "outline",
    "preset",
    "save_design",
    "steel_301",
    "summarize",
]
