"""Build the frame (beam-network) model of a pivot from its centerlines.

Each flexible :class:`~flexure.Segment` becomes a chain of two-node frame
elements with a rectangular section (local y in the sheet across the
segment, local z along the sheet normal); each :class:`~flexure.RigidBody`
becomes a rigid body of nodes in the frame model (exact kinematics, also in
the nonlinear solver), its reference point first.  Base bodies are clamped
at their reference node; the output body's reference node lies on the
rotation axis and carries the prescribed rotation or the applied torque.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flexure import fem
from flexure._errors import DesignError
from flexure.design._layout import Layout, layout
from flexure.design._network import BeamNetwork, BodyRole, SegmentRole
from flexure.design._pivots import PivotDesign
from flexure.models._options import BeamModelOptions

__all__ = ["BeamModel", "build_beam_model"]


@dataclass(frozen=True, eq=False)
class BeamModel:
    """A frame model of a pivot with the indices the analysis needs.

    Attributes
    ----------
    model : fem.FrameModel
    output_node : int
        Reference (master) node of the output pad, on the rotation axis.
    base_nodes : (k,) int
        Reference nodes of the base pads (clamped).
    axis_point : (3,) float, m
    axis_direction : (3,) float
    beam_elements : (m,) bool
        True for elements that belong to beams (not connectors).
    mass_node : int
        A node rigidly attached to the output pad at ``mass_arm`` from the
        axis, in the sheet plane, normal to the axis (where the paper's
        resonant mass m_r sits at L); it carries no stiffness.
    """

    model: fem.FrameModel
    output_node: int
    base_nodes: NDArray[np.int64]
    axis_point: NDArray[np.float64]
    axis_direction: NDArray[np.float64]
    beam_elements: NDArray[np.bool_]
    mass_node: int

    def clamped_loads(self, **kwargs: object) -> fem.FrameLoadCase:
        """Load case with the base clamped; extra keywords as :meth:`FrameLoadCase.create`."""
        return fem.FrameLoadCase.create(self.model.n_nodes, clamped=self.base_nodes.tolist(),
                                        **kwargs)  # type: ignore[arg-type]


def in_plane_normal(axis: NDArray[np.float64]) -> NDArray[np.float64]:
    """Unit vector in the sheet plane (z = 0) normal to the axis: z x axis."""
    e = np.cross([0.0, 0.0, 1.0], axis)
    return np.asarray(e / np.linalg.norm(e), dtype=float)


def _network_model(net: BeamNetwork, design: PivotDesign, options: BeamModelOptions,
                   mass_arm: float) -> BeamModel:
    nodes: list[NDArray[np.float64]] = []
    index: dict[tuple[float, float, float], int] = {}

    def node(p: NDArray[np.float64]) -> int:
        key = tuple(np.round(p, 15))
        if key not in index:
            index[key] = len(nodes)
            nodes.append(np.asarray(p, dtype=float))
        return index[key]

    bodies: list[list[int]] = []
    output_node = mass_node = -1
    base_nodes: list[int] = []
    for body in net.bodies:
        ids = [node(p) for p in body.points]
        if body.role is BodyRole.OUTPUT:
            output_node = ids[0]
            nodes.append(net.axis_point + mass_arm * in_plane_normal(net.axis_direction))
            mass_node = len(nodes) - 1
            ids.append(mass_node)
        elif body.role is BodyRole.BASE:
            base_nodes.append(ids[0])
        if len(ids) > 1:
            bodies.append(ids)
    elements: list[tuple[int, int]] = []
    sections: list[fem.RectangularSection] = []
    is_beam: list[bool] = []
    for seg in net.segments:
        if seg.role is SegmentRole.CONNECTOR and options.rigid_connectors:
            a, b = node(seg.start), node(seg.end)
            bodies.append([a, b])
            continue
        n_el = (options.elements_per_beam if seg.role is SegmentRole.BEAM
                else options.elements_per_connector)
        chain = [node(seg.start)]
        for k in range(1, n_el):  # interior nodes are never shared
            nodes.append(seg.start + (seg.end - seg.start) * (k / n_el))
            chain.append(len(nodes) - 1)
        chain.append(node(seg.end))
        section = fem.RectangularSection(width=seg.width, thickness=seg.thickness)
        for a, b in itertools.pairwise(chain):
            elements.append((a, b))
            sections.append(section)
            is_beam.append(seg.role is SegmentRole.BEAM)
    bodies = _merge_bodies(bodies, first=[output_node, *base_nodes])
    m = design.material
    # The sheet normal is global z for every in-plane member: local z = thickness direction.
    model = fem.FrameModel(
        nodes=np.array(nodes),
        elements=np.array(elements, dtype=np.int64),
        sections=sections,
        E=m.youngs_modulus,
        G=m.shear_modulus,
        rho=m.density,
        orientation=np.array([0.0, 0.0, 1.0]),
        shear_deformation=options.shear_deformation,
        rigid_bodies=bodies,
    )
    return BeamModel(
        model=model,
        output_node=output_node,
        base_nodes=np.array(base_nodes, dtype=np.int64),
        axis_point=np.asarray(net.axis_point, dtype=float),
        axis_direction=np.asarray(net.axis_direction, dtype=float),
        beam_elements=np.array(is_beam),
        mass_node=mass_node,
    )


def _merge_bodies(bodies: list[list[int]], first: list[int]) -> list[list[int]]:
    """Merge rigid bodies that share nodes (rigid connectors join two joint blocks).

    A merged body's master is a node of ``first`` (the output and base
    reference nodes, which carry the supports) when it contains one.
    """
    merged: list[list[int]] = []
    for body in bodies:
        overlapping = [b for b in merged if set(b) & set(body)]
        for b in overlapping:
            merged.remove(b)
        merged.append(list(dict.fromkeys([x for b in overlapping for x in b] + body)))
    for body in merged:
        masters = [n for n in first if n in body]
        if len(masters) > 1:
            raise DesignError("rigid connectors join the output pad to a base pad")
        if masters:
            body.remove(masters[0])
            body.insert(0, masters[0])
    return merged


def build_beam_model(design: PivotDesign, options: BeamModelOptions | None = None, *,
                     mass_arm: float = 2.5e-3, lay: Layout | None = None) -> BeamModel:
    """Return the frame model of ``design`` (see module docstring).

    Parameters
    ----------
    design : PivotDesign
    options : BeamModelOptions, optional
    mass_arm : float, m
        Distance of :attr:`BeamModel.mass_node` from the axis.
    lay : Layout, optional
        ``layout(design)``, when the caller has it already.
    """
    from flexure.fem._frame._nonlinear import load_compiled

    load_compiled()  # the compiled Newton loop, once per process, Ctrl-C held back
    net = (lay if lay is not None else layout(design)).network
    return _network_model(net, design, options or BeamModelOptions(), mass_arm)
