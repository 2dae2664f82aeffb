"""Lay a pivot design out as planar primitives and as a beam network.

The construction works in local coordinates (u along the beams, v across
them) and maps to the sheet with u -> y, v -> x for beams *across* the axis
and u -> x, v -> y for beams *along* it; the rotation axis is always the x
axis through the origin, in the mid-plane z = 0.

Serpentine branch (branch side s = +1 or -1 in v)::

    output pad | slot | beam 0 | slot | beam 1 | ... | beam n-1 | slot | base pad
    pad -> beam 0 joined at the bottom end (u = uc - L/2), beam k -> k+1 at the
    top end for even k and the bottom end for odd k, the last beam to the base
    pad at its free end.

Beams of flexible length L run from u = uc - L/2 to uc + L/2; each connector
(extent c along u) occupies u in [uc + L/2, uc + L/2 + c] (top) or
[uc - L/2 - c, uc - L/2] (bottom) and spans the two beams and the gap.  In
the beam network a connector is a flexible member on its centre line from
beam centre line to beam centre line (length g + w; from a pad's edge to the
first beam's centre line, g + w/2), and each beam end is joined to the
connector node above it by a rigid offset of c/2 along u.  The connector
twists over the beams' width as well as over the gap: taking the blocks
where beam and connector overlap as rigid (flexible length g only) made the
paper's pivot 8 % stiffer than the plate and solid models, whose extra
compliance was one gap-length of connector torsion per connector at every
beam length tried (1, 2 and 4 mm).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flexure.design._network import BeamNetwork, BodyRole, RigidBody, Segment, SegmentRole
from flexure.design._pivots import LeafPivot, PivotDesign, SerpentinePivot

__all__ = ["Layout", "layout"]

Polygon = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Layout:
    """Planar primitives and beam network of a design.

    Attributes
    ----------
    solids : tuple of (4, 2) float, m
        Rectangles (counter-clockwise) whose union is the material.
    holes : tuple of ((2,) float, float), m
        Mounting holes as (centre, radius).
    regions : dict of str -> tuple of (4, 2) float, m
        ``"base"`` and ``"output"`` pad rectangles, for boundary conditions.
    network : BeamNetwork
    dimensions : tuple of ((2,) float, (2,) float, str)
        Main dimension lines (from, to, label) for drawings, m.
    """

    solids: tuple[Polygon, ...]
    holes: tuple[tuple[NDArray[np.float64], float], ...]
    regions: dict[str, tuple[Polygon, ...]]
    network: BeamNetwork
    dimensions: tuple[tuple[NDArray[np.float64], NDArray[np.float64], str], ...]


class _Builder:
    """Collects primitives in local (u, v) coordinates and maps them to the sheet."""

    def __init__(self, across: bool, thickness: float) -> None:
        self.across = across
        self.t = thickness
        self.solids: list[Polygon] = []
        self.holes: list[tuple[NDArray[np.float64], float]] = []
        self.regions: dict[str, list[Polygon]] = {"base": [], "output": []}
        self.segments: list[Segment] = []
        self.bodies: list[RigidBody] = []
        self.dimensions: list[tuple[NDArray[np.float64], NDArray[np.float64], str]] = []

    def xy(self, u: float, v: float) -> NDArray[np.float64]:
        return np.array([v, u]) if self.across else np.array([u, v])

    def xyz(self, u: float, v: float) -> NDArray[np.float64]:
        return np.append(self.xy(u, v), 0.0)

    def rect(self, u0: float, u1: float, v0: float, v1: float) -> Polygon:
        ua, ub = sorted((u0, u1))
        va, vb = sorted((v0, v1))
        corners = np.array([self.xy(ua, va), self.xy(ub, va), self.xy(ub, vb), self.xy(ua, vb)])
        # Counter-clockwise in the sheet whatever the mapping.
        e1, e2 = corners[1] - corners[0], corners[2] - corners[0]
        area2 = e1[0] * e2[1] - e1[1] * e2[0]
        return corners if area2 > 0 else corners[::-1].copy()

    def solid(self, u0: float, u1: float, v0: float, v1: float) -> None:
        self.solids.append(self.rect(u0, u1, v0, v1))

    def pad(self, role: str, u0: float, u1: float, v0: float, v1: float, hole_d: float) -> None:
        r = self.rect(u0, u1, v0, v1)
        self.solids.append(r)
        self.regions[role].append(r)
        if hole_d > 0:
            self.holes.append((self.xy((u0 + u1) / 2, (v0 + v1) / 2), hole_d / 2))

    def segment(self, a: tuple[float, float], b: tuple[float, float], width: float,
                role: SegmentRole) -> None:
        self.segments.append(Segment(self.xyz(*a), self.xyz(*b), width, self.t, role))

    def body(self, name: str, role: BodyRole, points: list[tuple[float, float]]) -> None:
        self.bodies.append(RigidBody(name, role, np.array([self.xyz(u, v) for u, v in points])))

    def dim(self, a: tuple[float, float], b: tuple[float, float], label: str) -> None:
        self.dimensions.append((self.xy(*a), self.xy(*b), label))

    def build(self) -> Layout:
        network = BeamNetwork(
            segments=tuple(self.segments),
            bodies=tuple(self.bodies),
            axis_point=next(b.points[0] for b in self.bodies if b.role is BodyRole.OUTPUT),
            axis_direction=np.array([1.0, 0.0, 0.0]),
        )
        return Layout(
            solids=tuple(self.solids),
            holes=tuple(self.holes),
            regions={k: tuple(v) for k, v in self.regions.items()},
            network=network,
            dimensions=tuple(self.dimensions),
        )


def _serpentine_branch(b: _Builder, d: SerpentinePivot, uc: float, s: float, mirror_u: float,
                       tag: str, output_ref: list[tuple[float, float]],
                       base_ref: list[tuple[float, float]]) -> float:
    """Add one branch; return the v coordinate of the base pad's inner edge."""
    L, w, g, c = d.beam_length, d.beam_width, d.gap, d.connector_length
    half_pad = d.output_pad_width / 2
    # The branch is built with "bottom" at u = uc - L/2; mirror_u = -1 flips it in u.
    def U(u_rel: float) -> float:
        return uc + mirror_u * u_rel

    vs = [s * (half_pad + g + w / 2 + k * (w + g)) for k in range(d.n_beams)]
    bottom_c, top_c = -(L / 2 + c / 2), L / 2 + c / 2  # connector centre lines (relative u)

    def connector(u_rel_centre: float, v_from: float, v_to: float) -> None:
        b.solid(U(u_rel_centre - c / 2), U(u_rel_centre + c / 2), v_from, v_to)

    # Beams.
    for v in vs:
        b.solid(U(-L / 2), U(L / 2), v - w / 2, v + w / 2)
        b.segment((U(-L / 2), v), (U(L / 2), v), w, SegmentRole.BEAM)
    # Joints: every beam end is offset rigidly to the connector node above it,
    # on the connector's centre line; connectors run between those nodes.
    for k, v in enumerate(vs):
        for end, u_c, u_b in ((0, bottom_c, -L / 2), (1, top_c, L / 2)):
            b.body(f"{tag}joint-{k}-{'top' if end else 'bottom'}", BodyRole.JOINT,
                   [(U(u_c), v), (U(u_b), v)])
    # Pad -> beam 0 at the bottom.
    v_pad_edge = s * half_pad
    connector(bottom_c, v_pad_edge, vs[0] + s * w / 2)
    pad_point = (U(bottom_c), v_pad_edge)
    output_ref.append(pad_point)
    b.segment(pad_point, (U(bottom_c), vs[0]), c, SegmentRole.CONNECTOR)
    # Beam k -> k + 1: top for even k, bottom for odd k.
    for k in range(d.n_beams - 1):
        u_c = top_c if k % 2 == 0 else bottom_c
        connector(u_c, vs[k] - s * w / 2, vs[k + 1] + s * w / 2)
        b.segment((U(u_c), vs[k]), (U(u_c), vs[k + 1]), c, SegmentRole.CONNECTOR)
    # Last beam -> base pad at its free end (top if n is odd).
    last = d.n_beams - 1
    u_c = top_c if last % 2 == 0 else bottom_c
    v_base_edge = vs[last] + s * (w / 2 + g)
    connector(u_c, vs[last] - s * w / 2, v_base_edge)
    base_point = (U(u_c), v_base_edge)
    base_ref.append(base_point)
    b.segment((U(u_c), vs[last]), base_point, c, SegmentRole.CONNECTOR)
    return v_base_edge


def _serpentine(d: SerpentinePivot) -> Layout:
    b = _Builder(d.orientation == "across", d.thickness)
    L, c = d.beam_length, d.connector_length
    half_u = L / 2 + c
    half_pad = d.output_pad_width / 2
    output_pts: list[tuple[float, float]] = [(0.0, 0.0)]
    if d.layout == "centred":
        sides = [1.0, -1.0][: d.n_branches]
        branches = [(0.0, s, 1.0) for s in sides]
        u_lo, u_hi = -half_u, half_u
    else:
        uc = d.axis_offset + L / 2
        branches = [(uc, 1.0, 1.0), (-uc, 1.0, -1.0)][: d.n_branches]
        u_hi = uc + half_u
        u_lo = -u_hi if d.n_branches == 2 else uc - half_u
    v_edges: list[float] = []
    base_pts: list[list[tuple[float, float]]] = []
    for i, (uc, s, mu) in enumerate(branches):
        pts: list[tuple[float, float]] = []
        v_edges.append(_serpentine_branch(b, d, uc, s, mu, f"b{i}-", output_pts, pts))
        base_pts.append(pts)
    b.pad("output", u_lo, u_hi, -half_pad, half_pad, d.hole_diameter)
    b.body("output", BodyRole.OUTPUT, output_pts)
    if d.layout == "centred":
        for i, (v_edge, (_, s, _)) in enumerate(zip(v_edges, branches, strict=True)):
            v_out = v_edge + s * d.base_pad_width
            b.pad("base", u_lo, u_hi, v_edge, v_out, d.hole_diameter)
            ref = (0.0, (v_edge + v_out) / 2)
            b.body(f"base-{i}", BodyRole.BASE, [ref, *base_pts[i]])
    else:  # one base pad shared by the branches, beyond the meanders
        v_edge = v_edges[0]
        v_out = v_edge + d.base_pad_width
        b.pad("base", u_lo, u_hi, v_edge, v_out, d.hole_diameter)
        pts = [p for branch in base_pts for p in branch]
        b.body("base-0", BodyRole.BASE, [(0.0, (v_edge + v_out) / 2), *pts])
    uc0, s0, _ = branches[0]
    v_slot = s0 * (half_pad + d.gap / 2)
    b.dim((uc0 - L / 2, v_slot), (uc0 + L / 2, v_slot), f"beam {L * 1e3:.4g} mm")
    return b.build()


def _leaf(d: LeafPivot) -> Layout:
    b = _Builder(d.orientation == "across", d.thickness)
    L, w = d.length, d.width
    b.solid(-L / 2, L / 2, -w / 2, w / 2)
    b.pad("base", -L / 2 - d.pad_length, -L / 2, -d.pad_width / 2, d.pad_width / 2,
          d.hole_diameter)
    b.pad("output", L / 2, L / 2 + d.pad_length, -d.pad_width / 2, d.pad_width / 2,
          d.hole_diameter)
    b.segment((-L / 2, 0.0), (L / 2, 0.0), w, SegmentRole.BEAM)
    b.body("base-0", BodyRole.BASE, [(-L / 2 - d.pad_length / 2, 0.0), (-L / 2, 0.0)])
    # The output body's reference point must lie on the axis (the x axis) but
    # off the bar: the pad centre for a torsion bar (on the axis), a point
    # beside the bar's mid-point for a bending leaf (the bar crosses the axis).
    ref = (L / 2 + d.pad_length / 2, 0.0) if d.orientation == "along" else (0.0, d.pad_width)
    b.body("output", BodyRole.OUTPUT, [ref, (L / 2, 0.0)])
    b.dim((-L / 2, -d.pad_width / 2), (L / 2, -d.pad_width / 2), "bar length")
    return b.build()


def layout(design: PivotDesign) -> Layout:
    """Return the planar primitives and beam network of a design."""
    if isinstance(design, SerpentinePivot):
        return _serpentine(design)
    if isinstance(design, LeafPivot):
        return _leaf(design)
    raise TypeError(f"not a pivot design: {design!r}")
