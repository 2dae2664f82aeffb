"""Layers through the thickness of the solid model, uniform and graded (issue 11 item 3).

The quadratic tetrahedra reproduce pure bending exactly on any layering: its
displacement field (Timoshenko & Goodier, Theory of Elasticity, section 102: u_y =
-kappa y z, u_z = kappa (y^2 + nu (z^2 - x^2)) / 2, u_x = -nu kappa x z) is quadratic,
so graded layers cannot be *closer* to sigma = 6 M / (b t^2) than uniform ones there
(both are exact to round-off, measured 1e-7).  What the tests check is that the graded
mesh keeps that exactness and the stiffness, against the closed forms.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

import flexure
from flexure import fem, geometry
from flexure.design._presets import bending_leaf
from flexure.models._continuum import field_source
from tests.flexure.test_plate_model import ei

T = 38e-6
MAT = fem.IsotropicMaterial(193e9, 0.3)


def strip(length: float, width: float, n_along: int, n_across: int) -> geometry.TriMesh2D:
    """Strip along y (free part 0 <= y <= length), width ``width`` in x, with pads of
    ``width / 2`` at both ends: clamped tag 1 below y = 0, driven tag 2 above y = length."""
    pad = width / 2
    h = length / n_along
    n_pad = max(2, int(np.ceil(pad / h)) + 1)
    ys = np.unique(np.concatenate([np.linspace(-pad, 0, n_pad), np.linspace(0, length, n_along + 1),
                                   np.linspace(length, length + pad, n_pad)]))
    xs = np.linspace(-width / 2, width / 2, n_across + 1)
    y, x = np.meshgrid(ys, xs, indexing="ij")
    idx = np.arange(y.size).reshape(y.shape)
    a, b, c, d = (idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(),
                  idx[:-1, 1:].ravel())
    tri = np.vstack([np.column_stack([a, c, b]), np.column_stack([a, d, c])])
    pts = np.column_stack([x.ravel(), y.ravel()])
    p = pts[tri]
    area = ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
            - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0]))
    assert np.all(area > 0)  # counter-clockwise
    yc = p[:, :, 1].mean(axis=1)
    tags = np.where(yc < 0, 1, np.where(yc > length, 2, 0)).astype(np.int64)
    return geometry.TriMesh2D(points=pts, triangles=tri, cell_tags=tags,
                              tag_names={"free": 0, "clamp": 1, "drive": 2})


@pytest.mark.parametrize(("layers", "grading"), [(2, 1.0), (4, 1.0), (6, 3.0), (6, 10.0)])
def test_pure_bending_surface_stress_on_graded_layers(layers: int, grading: float) -> None:
    # A strip 76 um wide, 0.76 mm long (10 widths), clamped at one end; the other end is
    # turned rigidly about the x axis through the middle of the free length, which
    # leaves that end free to deflect by theta L / 2, as under a pure end moment.  The
    # torque about that axis is the bending moment M at mid-length whatever shear the
    # clamps add.  Reference: sigma_yy = 6 M / (b t^2) at the surfaces (beam theory,
    # exact in elasticity for pure bending, Timoshenko & Goodier section 102; Roark
    # table 8.1).  Tolerance 5e-4 at the mid-length surface nodes (the clamps'
    # restraint of the anticlastic curvature decays over about a width; measured
    # <= 6e-5 for every layering).  The moment against E I theta / L (Euler-Bernoulli
    # with E, b/t = 2): within 1.5 % (measured +0.55 %: the clamps' anticlastic
    # restraint stiffens the ends).
    length, width, theta = 0.76e-3, 2 * T, 1e-3
    tri = strip(length, width, 40, 4)
    tet = geometry.extrude_mesh(tri, T, layers=layers, grading=grading)
    model = fem.SolidModel((tet.points, tet.tets), MAT, cell_tags=tet.cell_tags,
                           clamped_regions=[1],
                           driven=fem.RigidRotation(2, (0.0, length / 2, 0.0),
                                                    (1.0, 0.0, 0.0), theta))
    r = fem.solve_solid(model)
    moment = abs(r.reaction_torque)
    x = r.points
    mid = np.isclose(x[:, 1], length / 2) & np.isclose(np.abs(x[:, 2]), T / 2)
    assert mid.sum() == 2 * 9  # corner and mid-edge nodes across the width, both faces
    ref = 6 * moment / (width * T**2)
    np.testing.assert_allclose(np.abs(r.stress[mid, 1]), ref, rtol=5e-4)
    assert np.all(np.sign(r.stress[mid, 1]) == -np.sign(x[mid, 2] * r.reaction_torque))
    ei_over_l = MAT.E * width * T**3 / 12 / length
    assert moment / theta == pytest.approx(ei_over_l, rel=0.015)


LIN = flexure.AnalysisOptions(n_modes=0, drift=False, n_steps=1)


def _leaf(layers: int, grading: float) -> flexure.PivotAnalysis:
    mo = flexure.SolidModelOptions(mesh_size=50e-6, layers=layers, layer_grading=grading,
                                   nonlinear=False)
    return flexure.analyze(bending_leaf(), mo, LIN)


def test_grading_keeps_k_t_of_the_bending_leaf() -> None:
    # Bending leaf (1 mm x 0.1 mm x 38 um across the axis): k_t = E I / L (Euler-
    # Bernoulli) within 3 % as in test_solid_model.py, for uniform and graded layers;
    # and grading 4 layers (ratio 4) moves k_t by less than half of what going from
    # 2 to 4 uniform layers does, the through-thickness discretisation error (measured:
    # a quarter, 5e-5 of k_t, toward the 2-layer value).
    d = bending_leaf()
    runs = {(2, 1.0): _leaf(2, 1.0), (4, 1.0): _leaf(4, 1.0), (4, 4.0): _leaf(4, 4.0)}
    ref = ei(d) / d.length
    for key, a in runs.items():
        assert a.stiffness_linear == pytest.approx(ref, rel=0.03), key
    k2, k4, k4g = (runs[k].stiffness_linear for k in ((2, 1.0), (4, 1.0), (4, 4.0)))
    print(f"bending leaf k_t: 2 layers {k2:.6e}, 4 {k4:.6e}, 4 graded x4 {k4g:.6e}, "
          f"E I / L {ref:.6e}")
    assert abs(k4g - k4) < 0.5 * abs(k2 - k4)
    # The analysis solved on the graded levels and says so.
    a = runs[(4, 4.0)]
    mesh = a.details["mesh"]
    assert mesh["layers"] == 4 and mesh["layer_grading"] == 4.0
    levels = geometry.layer_levels(d.thickness, 4, 4.0)
    np.testing.assert_allclose(mesh["layer_levels_m"], levels)
    src = field_source(a)
    assert src is not None
    corner_z = np.unique(np.round(src.result.points[:, 2] / d.thickness, 12))
    # corner levels and the mid-edge nodes halfway between them
    expect = np.unique(np.round(np.concatenate([levels, 0.5 * (levels[1:] + levels[:-1])])
                                / d.thickness, 12))
    np.testing.assert_array_equal(corner_z, expect)


@pytest.mark.parametrize(("layers", "grading", "what"), [
    (0, 1.0, "layers"), (17, 1.0, "layers"), (3.0, 1.0, "layers"),
    (4, 0.99, "layer_grading"), (4, float("inf"), "layer_grading"),
    (4, 101.0, "layer_grading"), (2, 2.0, "layer_grading"), (4, True, "layer_grading")])
def test_bad_layers_name_the_field(layers: object, grading: object, what: str) -> None:
    with pytest.raises(flexure.DesignError, match=what) as exc:
        flexure.SolidModelOptions(layers=layers, layer_grading=grading)  # type: ignore[arg-type]
    assert exc.value.field == what
    with pytest.raises(flexure.DesignError, match=what):
        flexure.pivot_meshes(bending_leaf(), layers=layers,  # type: ignore[arg-type]
                             layer_grading=grading)  # type: ignore[arg-type]


@functools.cache
def fillet_analysis(layers: int, grading: float, fillet_mesh_size: float = 2.5e-6
                    ) -> flexure.PivotAnalysis:
    """The linear bending leaf, fillets meshed at ``fillet_mesh_size``, 50 um away
    (cached: the slow tests share the 8-layer reference)."""
    mo = flexure.SolidModelOptions(mesh_size=50e-6, refine_fillets=True,
                                   fillet_mesh_size=fillet_mesh_size, layers=layers,
                                   layer_grading=grading, nonlinear=False)
    return flexure.analyze(bending_leaf(), mo, LIN)


def fillet_peak(layers: int, grading: float, fillet_mesh_size: float = 2.5e-6) -> float:
    """Peak von Mises of :func:`fillet_analysis`, Pa."""
    return fillet_analysis(layers, grading, fillet_mesh_size).peak_von_mises


@pytest.mark.slow
@pytest.mark.usefixtures("machine_memory")
def test_graded_layers_converge_faster_at_the_fillets() -> None:
    # Where plain bending is exact on any layering, the 3D stress at a fillet whose
    # radius (20 um) is comparable to the thickness (38 um) is not: with the fillets
    # meshed at 2.5 um, the peak von Mises of the bending leaf moves by 0.5 % from 4 to
    # 8 uniform layers.  Convergence check (reference: the same model with twice the
    # layers, 8 uniform): 4 layers graded 4:1 toward the surfaces land closer to it than
    # 4 uniform layers, with the same unknowns (measured 4887 / 4905 MPa vs 4880 MPa,
    # i.e. +0.14 % vs +0.51 %).  ~4 min; the fast tests above cover the same code.
    ref, uniform, graded = fillet_peak(8, 1.0), fillet_peak(4, 1.0), fillet_peak(4, 4.0)
    print(f"bending leaf fillet peak: 8 uniform {ref / 1e6:.1f}, 4 uniform "
          f"{uniform / 1e6:.1f}, 4 graded x4 {graded / 1e6:.1f} MPa")
    assert abs(graded - ref) < 0.5 * abs(uniform - ref)
    assert abs(uniform - ref) > 1e-3 * ref  # the layers matter here
