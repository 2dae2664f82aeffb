"""Layers through the thickness: uniform and graded toward both surfaces."""

from __future__ import annotations

import numpy as np
import pytest

from flexure import geometry as g

T = 38e-6


def _geometric_levels(t: float, layers: int, ratio: float) -> np.ndarray:
    """Closed form of the graded levels, written independently of the library's sum:
    half of the sheet has ``m`` layers ``h0 q^i`` (i = 0 .. m-1) from the surface in,
    with (L even, m = L/2) ``sum = h0 (q^m - 1)/(q - 1) = t/2``, q = R^(1/(m-1)), or
    (L odd, m = (L+1)/2, the middle layer halved) ``h0 (q^(m-1) - 1)/(q - 1)
    + h0 q^(m-1) / 2 = t/2``, q = R^(1/(m-1))."""
    if layers % 2 == 0:
        m = layers // 2
        q = ratio ** (1.0 / (m - 1))
        h0 = (t / 2) * (q - 1) / (q**m - 1)
        below = [h0 * (q**k - 1) / (q - 1) for k in range(m + 1)]  # depth of level k
    else:
        m = (layers + 1) // 2
        q = ratio ** (1.0 / (m - 1))
        h0 = (t / 2) / ((q ** (m - 1) - 1) / (q - 1) + q ** (m - 1) / 2)
        below = [h0 * (q**k - 1) / (q - 1) for k in range(m)]
    lower = -t / 2 + np.array(below)
    upper = -lower[::-1]
    if layers % 2 == 0:
        return np.concatenate([lower, upper[1:]])
    return np.concatenate([lower, upper])


@pytest.mark.parametrize(("layers", "ratio"), [(4, 3.0), (5, 4.0), (8, 10.0), (9, 2.5),
                                               (16, 100.0)])
def test_graded_levels_are_the_geometric_sequence(layers: int, ratio: float) -> None:
    # Reference: the geometric series summed in closed form (above); tolerance 1e-12 t.
    z = g.layer_levels(T, layers, ratio)
    ref = _geometric_levels(T, layers, ratio)
    assert z.shape == (layers + 1,)
    np.testing.assert_allclose(z, ref, rtol=0, atol=1e-12 * T)
    h = np.diff(z)
    assert h.sum() == pytest.approx(T, rel=1e-14)
    assert z[0] == -T / 2 and z[-1] == T / 2
    np.testing.assert_array_equal(z, -z[::-1])  # symmetric about the mid-plane
    assert h.max() / h.min() == pytest.approx(ratio, rel=1e-12)
    assert np.argmin(h) in (0, layers - 1) and np.all(np.diff(h[: layers // 2]) > 0)
    np.testing.assert_allclose(g.layer_thicknesses(T, layers, ratio), h, rtol=1e-12)


@pytest.mark.parametrize("layers", [1, 2, 3, 7])
def test_grading_one_is_uniform(layers: int) -> None:
    np.testing.assert_allclose(g.layer_levels(T, layers),
                               np.linspace(-T / 2, T / 2, layers + 1), rtol=0, atol=1e-18)


@pytest.mark.parametrize(("layers", "ratio", "what"), [
    (0, 1.0, "layers"), (17, 1.0, "layers"), (2.5, 1.0, "layers"), (True, 1.0, "layers"),
    (4, 0.5, "grading"), (4, float("nan"), "grading"), (4, 101.0, "grading"),
    (2, 3.0, "grading"), (1, 1.5, "grading")])
def test_bad_layers_are_refused(layers: object, ratio: float, what: str) -> None:
    with pytest.raises(g.GeometryError, match=what):
        g.layer_levels(T, layers, ratio)  # type: ignore[arg-type]


def _square_mesh() -> g.TriMesh2D:
    """A 100 um square of 2 x 2 x 2 right triangles (a 3 x 3 grid of points)."""
    s = np.linspace(0.0, 100e-6, 3)
    x, y = np.meshgrid(s, s, indexing="ij")
    idx = np.arange(9).reshape(3, 3)
    a, b, c, d = (idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(),
                  idx[:-1, 1:].ravel())
    tri = np.vstack([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return g.TriMesh2D(points=np.column_stack([x.ravel(), y.ravel()]), triangles=tri,
                       cell_tags=np.zeros(len(tri), dtype=np.int64), tag_names={"free": 0})


def test_graded_extrusion_places_the_nodes_on_the_levels() -> None:
    # The tetrahedra of a graded extrusion fill the prism exactly (volume = area x t,
    # every tetrahedron positive) and their nodes lie on the closed-form levels.
    square_mesh = _square_mesh()
    layers, ratio = 6, 5.0
    tet = g.extrude_mesh(square_mesh, T, layers=layers, grading=ratio)
    area = float(square_mesh.areas.sum())
    assert tet.volume == pytest.approx(area * T, rel=1e-12)
    assert np.all(tet.volumes > 0)
    levels = np.unique(tet.points[:, 2])
    np.testing.assert_allclose(levels, _geometric_levels(T, layers, ratio), rtol=0,
                               atol=1e-12 * T)
    prisms = g.extrude_prisms(square_mesh, T, layers=layers, grading=ratio)
    assert prisms.volume == pytest.approx(area * T, rel=1e-12)
    np.testing.assert_array_equal(prisms.points, tet.points)
