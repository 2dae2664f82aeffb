"""Shared shapes for the geometry tests (all lengths in m).

The reference part is the serpentine of the task description: 8 beams
1 mm × 0.1 mm along y, 0.2 mm apart, joined alternately at the top and the
bottom by 0.3 mm × 0.1 mm connectors, and a 0.6 mm × 1.2 mm pad with a 0.3 mm
hole at each end (joined to the end beams by one more connector each).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.typing import NDArray

import geometry as g

MM = 1e-3
FILLET = 20e-6
MIN_FEATURE = 25e-6
THICKNESS = 38e-6


def rect(x0: float, y0: float, x1: float, y1: float) -> NDArray[np.float64]:
    """Axis-aligned rectangle, corners given in mm, returned in m (4, 2)."""
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=np.float64) * MM


def serpentine_parts() -> tuple[list[NDArray[np.float64]], list[g.Circle]]:
    solids = [rect(0.2 * i - 0.05, 0.0, 0.2 * i + 0.05, 1.0) for i in range(8)]
    for i in range(7):
        y0, y1 = (1.0, 1.1) if i % 2 == 0 else (-0.1, 0.0)
        solids.append(rect(0.2 * i - 0.05, y0, 0.2 * i + 0.25, y1))
    solids += [rect(-0.25, -0.1, 0.05, 0.0), rect(-0.85, -0.1, -0.25, 1.1)]
    solids += [rect(1.35, -0.1, 1.65, 0.0), rect(1.65, -0.1, 2.25, 1.1)]
    holes = [
        g.Circle((-0.55 * MM, 0.5 * MM), 0.15 * MM),
        g.Circle((1.95 * MM, 0.5 * MM), 0.15 * MM),
    ]
    return solids, holes


# Exact serpentine area: beams 8·0.1, connectors 9·0.03, pads 2·0.72 mm², minus the
# two holes, plus 18 concave 90° fillets of r²(1 − π/4) each (14 in the slots between
# beams, 2 where each pad connector meets its pad and its beam).
SERPENTINE_AREA = (
    (0.8 + 9 * 0.03 + 2 * 0.72) * MM**2
    - 2 * math.pi * (0.15 * MM) ** 2
    + 18 * FILLET**2 * (1 - math.pi / 4)
)

# The beams' straight middle parts, as named regions.
BEAM_REGIONS = {f"beam{i}": rect(0.2 * i - 0.05, 0.1, 0.2 * i + 0.05, 0.9) for i in range(8)}


@pytest.fixture(scope="session")
def serpentine() -> g.Outline:
    solids, holes = serpentine_parts()
    return g.build_outline(solids, holes, fillet_radius=FILLET, min_feature=MIN_FEATURE)


@pytest.fixture(scope="session")
def serpentine_mesh(serpentine: g.Outline) -> g.TriMesh2D:
    return g.mesh_outline(serpentine, 25e-6, regions=BEAM_REGIONS)


def shoelace(p: NDArray[np.float64]) -> float:
    """Signed polygon area, independent of the library."""
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def arc_length(outline: g.Outline) -> float:
    """Total length of the arc segments, from the bulges (R·|θ|)."""
    total = 0.0
    for c in outline.contours:
        chord = np.hypot(*(np.roll(c.vertices, -1, axis=0) - c.vertices).T)
        th = 4 * np.arctan(c.bulges)
        arc = c.bulges != 0
        total += float(np.sum(chord[arc] / (2 * np.abs(np.sin(th[arc] / 2))) * np.abs(th[arc])))
    return total
