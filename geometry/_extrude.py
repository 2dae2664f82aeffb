"""``extrude``: the outline as a watertight solid of the sheet thickness."""

from __future__ import annotations

import math

import manifold3d as m3d
import numpy as np
import trimesh

from flexure.geometry._errors import GeometryError
from flexure.geometry._outline import Outline
from flexure.geometry._polyops import UM, section_from_rings

__all__ = ["DEFAULT_SAGITTA", "extrude"]

DEFAULT_SAGITTA = 5e-10
"""Default chord error (m) when arcs are flattened for the solid.

The area lost by chords of sagitta ``s`` on arcs of total length ``L`` is
about ``(2/3)·L·s``; for the 2.4 mm² reference serpentine (L ≈ 3.2 mm of
arcs) this is 3.4e-7 of the area at 0.5 nm, with about 4500 boundary points.
"""


def extrude(
    outline: Outline, thickness: float, *, sagitta: float = DEFAULT_SAGITTA
) -> trimesh.Trimesh:
    """Extrude the outline through the thickness, mid-plane at z = 0.

    The arcs are flattened with chord error ``sagitta`` (vertices on the true
    arcs), the polygons are extruded with manifold3d (in µm, to stay clear of
    its 5e-9-unit rounding grid) and scaled back to metres.

    Parameters
    ----------
    outline : Outline
    thickness : float, m
        Sheet thickness, > 0; the solid spans ``z ∈ [−t/2, t/2]``.
    sagitta : float, m
        Largest chord-to-arc distance, > 0.  The volume is
        ``area(flattened) × t``, smaller than ``outline.area × t`` by about
        ``(2/3)·L_arcs·sagitta·t``.

    Returns
    -------
    trimesh.Trimesh
        Watertight, consistently outward-oriented triangle surface; vertices
        ``(n, 3) float64`` in m, faces ``(f, 3) int64``.
    """
    t = float(thickness)
    if not (math.isfinite(t) and t > 0.0):
        raise GeometryError(f"thickness must be a finite length > 0 m, got {thickness!r}")
    s = float(sagitta)
    if not (math.isfinite(s) and s > 0.0):
        raise GeometryError(f"sagitta must be a finite length > 0 m, got {sagitta!r}")
    cs = section_from_rings([p * UM for p in outline.flatten(s)])
    solid = m3d.Manifold.extrude(cs, t * UM).translate((0.0, 0.0, -t * UM / 2.0))
    mesh = solid.to_mesh64()
    verts = np.asarray(mesh.vert_properties, dtype=np.float64)[:, :3] / UM
    faces = np.asarray(mesh.tri_verts, dtype=np.int64)
    out = trimesh.Trimesh(vertices=verts, faces=faces, process=False)
    if not out.is_watertight:  # pragma: no cover - manifold guarantees this
        raise GeometryError("extrusion did not give a watertight solid")
    return out
