"""Plate (Reissner-Mindlin, Arnold-Falk) model of pivots against closed forms.

References for the closed forms:
* torsion of a rectangle b x t: Saint-Venant J = beta b t^3 with the series of
  Timoshenko & Goodier, *Theory of Elasticity*, 3rd ed., section 109;
* Reissner-Mindlin strip torsion J_RM = (b t^3 / 3)[1 - tanh(lb/2)/(lb/2)],
  l = sqrt(12 kappa)/t (fem/_continuum/_plate.py docstring): J_RM / J_SV = 0.995 here;
* bending leaf crossing the axis at its mid-point: both ends clamped, one turned by
  theta and moved by theta L/2 -> uniform moment E I theta / L, k_t = E I / L.
"""

from __future__ import annotations

import math

import meshio
import numpy as np
import pytest

import flexure
from flexure.design._presets import bending_leaf, torsion_bar
from flexure.models._continuum import prepare_mesh, write_fields
from flexure.models._convergence import convergence
from flexure.models._options import PlateModelOptions

OPT = flexure.AnalysisOptions(n_modes=0, drift=False, n_steps=4)


def beta_sv(a: float, b: float) -> float:
    """Saint-Venant beta of an a x b rectangle (a >= b), Timoshenko & Goodier section 109."""
    n = np.arange(1, 80, 2)
    return float((1 - (192 / np.pi**5) * (b / a)
                  * np.sum(np.tanh(n * np.pi * a / (2 * b)) / n**5)) / 3)


def gj(d: flexure.LeafPivot) -> float:
    """G J of the leaf's section, N m^2."""
    return d.material.shear_modulus * beta_sv(d.width, d.thickness) * d.width * d.thickness**3


def ei(d: flexure.LeafPivot) -> float:
    """E I of the leaf's out-of-plane bending, N m^2."""
    return d.material.youngs_modulus * d.width * d.thickness**3 / 12


def plate(design: flexure.PivotDesign, h: float, **kw: object) -> flexure.PivotAnalysis:
    return flexure.analyze(design, PlateModelOptions(mesh_size=h, **kw), OPT)  # type: ignore[arg-type]


def test_torsion_bar_preset_within_3_percent_of_gj_over_l() -> None:
    # 2 mm bar: measured +1.5 % at h = 12.5 um.  Two effects, both understood: the
    # clamped pads restrain the plate's thin-strip warping u = -z theta_x (a Vlasov
    # boundary layer of length ~ b / 4.3 at each end, about +2 %), and
    # J_RM = 0.995 J_SV.  The slope test below removes the ends.
    d = torsion_bar()
    k = plate(d, 12.5e-6).stiffness_linear
    ref = gj(d) / d.length
    print(f"torsion bar: plate {k:.5e}, G J / L {ref:.5e} N m/rad ({k / ref - 1:+.2%})")
    assert k == pytest.approx(ref, rel=0.03)


def test_torsion_slope_removes_warping_restraint() -> None:
    # The pads' end effects add a length-independent compliance, so
    # G J_eff = (L2 - L1) / (1/k2 - 1/k1) is free of them (exponentially small
    # interaction of the two ends for L >= 5 b).  Expected: J_RM = 0.995 J_SV (the
    # closed form of the module docstring); measured -0.05 % at h = 12.5 um (the
    # free-edge boundary layer, ~t / sqrt(10) = 12 um wide, is not fully resolved).
    h = 12.5e-6
    lengths = (1.0e-3, 2.0e-3)
    ks = [plate(flexure.LeafPivot(length=L, orientation="along"), h).stiffness_linear
          for L in lengths]
    gj_eff = (lengths[1] - lengths[0]) / (1 / ks[1] - 1 / ks[0])
    ref = gj(torsion_bar())
    print(f"plate G J_eff {gj_eff:.5e} vs G J_SV {ref:.5e} ({gj_eff / ref - 1:+.2%})")
    assert gj_eff == pytest.approx(ref, rel=0.01)


def test_bending_leaf_within_3_percent_of_ei_over_l() -> None:
    d = bending_leaf()
    a = plate(d, 25e-6)
    ref = ei(d) / d.length
    print(f"bending leaf: plate {a.stiffness_linear:.5e}, E I / L {ref:.5e} "
          f"({a.stiffness_linear / ref - 1:+.2%})")
    # measured +0.65 %: the clamped pads restrain the anticlastic curvature near the
    # ends and the 20 um fillets shorten the leaf slightly.
    assert a.stiffness_linear == pytest.approx(ref, rel=0.03)
    # Surface stress of the uniform moment: sigma = 6 M / t^2 = E t theta / (2 L);
    # the leaf is a plate of b/t = 2.6 so the surface stress is uniaxial (anticlastic
    # bending free) away from the pads; the peak (fillets, pad corners) is above it.
    nominal = d.material.youngs_modulus * d.thickness * a.max_rotation / (2 * d.length)
    assert nominal < a.peak_von_mises < 1.5 * nominal


def test_result_fields_and_linear_curve(tmp_path: object) -> None:
    d = bending_leaf()
    a = plate(d, 50e-6)
    assert a.model == "plate"
    c = a.curve
    assert c.angles[0] == 0 and c.angles[-1] == pytest.approx(math.radians(60))
    np.testing.assert_allclose(c.torques, a.stiffness_linear * c.angles)
    np.testing.assert_allclose(c.peak_von_mises[-1], a.peak_von_mises)
    assert a.peak_location.shape == (3,)
    assert abs(a.peak_location[2]) == pytest.approx(d.thickness / 2)
    assert a.axis_drift is None and a.modes_hz == ()
    ys = d.material.design_yield_strength
    assert ys is not None and a.yield_safety_factor == pytest.approx(ys / a.peak_von_mises)
    mesh = a.details["mesh"]
    assert {"n_nodes", "n_elements", "element", "mesh_size_m", "dof"} <= set(mesh)
    f = a.stress_field
    assert f is not None and f.points is not None and f.triangles is not None
    assert f.values.shape == (len(f.points),) and f.triangles.max() < len(f.points)
    assert np.max(f.values) == pytest.approx(a.peak_von_mises)
    from pathlib import Path

    for ext in ("vtu", "xdmf"):
        out = write_fields(a, Path(str(tmp_path)) / f"leaf.{ext}")
        m = meshio.read(out)
        assert "displacement" in m.point_data and "von_mises_top" in m.point_data


def test_mirror_branch_symmetry_is_exact() -> None:
    # Two branches, each its own problem between prescribed pads; mirror images in x:
    # solving one and doubling must give the full-mesh k_t (to the mesh asymmetry).
    d = flexure.SerpentinePivot(n_beams=2)
    half = plate(d, 50e-6)
    full = plate(d, 50e-6, symmetry=False)
    assert half.details["mesh"]["symmetry_copies"] == 2
    assert full.details["mesh"]["symmetry_copies"] == 1
    print(f"2-beam serpentine: half x 2 {half.stiffness_linear:.6e}, full "
          f"{full.stiffness_linear:.6e}")
    assert half.stiffness_linear == pytest.approx(full.stiffness_linear, rel=2e-3)
    # the offset layout (branches mirrored in y) too
    off = flexure.SerpentinePivot(n_beams=2, layout="offset")
    assert plate(off, 50e-6).stiffness_linear == pytest.approx(
        plate(off, 50e-6, symmetry=False).stiffness_linear, rel=2e-3)


def test_pads_reduced_to_one_ring() -> None:
    pm = prepare_mesh(flexure.bhushan_tomlin(), 50e-6)
    n = pm.notes
    assert pm.copies == 2 and n["cells_solved"] < 0.5 * n["cells_full"]
    assert set(pm.clamped_tags) | {pm.driven_tag} == set(np.unique(pm.tri.cell_tags)) - {0}


def test_convergence_richardson_on_bending_leaf() -> None:
    d = bending_leaf()
    study = convergence(d, PlateModelOptions(), [50e-6, 35e-6, 25e-6], OPT)
    ref = ei(d) / d.length
    print("plate convergence k_t", study.stiffness, "-> Richardson", study.stiffness_converged,
          f"(error of the finest {study.stiffness_error:+.2e}, order {study.stiffness_order:.2f})")
    assert study.sizes[0] > study.sizes[-1]
    assert abs(study.stiffness_error) < 0.01
    assert study.stiffness_converged == pytest.approx(ref, rel=0.03)


def test_vertex_graph_components_by_hand() -> None:
    """Triangles linked through a shared vertex are one component, through nothing two;
    labels in the order of each component's first triangle (vertices not used by any
    triangle do not count)."""
    from flexure.models._continuum import _vertex_graph_components

    # 0: (0 1 2); 1: (2 3 4) shares vertex 2 with it; 2: (5 6 7) alone; 3: (7 8 9) via 7
    tri = np.array([[5, 6, 7], [0, 1, 2], [7, 8, 9], [2, 3, 4]])
    count, label = _vertex_graph_components(tri, 12)
    assert count == 2
    assert label.tolist() == [0, 1, 0, 1]
    empty_count, empty = _vertex_graph_components(np.zeros((0, 3), dtype=np.int64), 3)
    assert empty_count == 0 and empty.size == 0


def test_vertex_graph_components_match_the_triangle_adjacency() -> None:
    """The same count and labels as the connected components of the triangles' own
    adjacency I I^T (I the triangle-vertex incidence; scipy.sparse.csgraph), on a
    shuffled mesh of three disjoint copies of a triangulated square (one of them partial)."""
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    from flexure.models._continuum import _vertex_graph_components

    n = 12
    ij = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b, c, d = ij[:-1, :-1].ravel(), ij[1:, :-1].ravel(), ij[1:, 1:].ravel(), ij[:-1, 1:].ravel()
    square = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    k = (n + 1) ** 2
    tri = np.concatenate([square, square + k, square[::7] + 2 * k])
    tri = tri[np.random.default_rng(3).permutation(len(tri))]
    inc = sp.csr_matrix((np.ones(tri.size), (np.repeat(np.arange(len(tri)), 3), tri.ravel())),
                        shape=(len(tri), 3 * k + 5))
    want_count, want = connected_components(inc @ inc.T, directed=False)
    count, label = _vertex_graph_components(tri, 3 * k + 5)
    assert want_count > 2  # the partial copy splits
    assert count == want_count
    assert np.array_equal(label, want)
