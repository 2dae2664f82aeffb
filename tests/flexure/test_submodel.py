"""3D submodel of a fillet driven by the global solid (flexure.models._submodel)."""

from __future__ import annotations

import numpy as np
import pytest

import flexure
from flexure.design._presets import bending_leaf
from flexure.models._continuum import field_source
from flexure.models._submodel import solid_submodel
from tests.flexure.test_solid_layers import LIN, fillet_analysis


def _global(fillet: float, layers: int) -> flexure.PivotAnalysis:
    return flexure.analyze(bending_leaf(), flexure.SolidModelOptions(
        mesh_size=50e-6, refine_fillets=True, fillet_mesh_size=fillet, layers=layers,
        nonlinear=False), LIN)


def test_submodel_on_the_global_mesh_reproduces_the_global_field() -> None:
    # Reference: uniqueness of the linear elastic Dirichlet problem.  On the global
    # model's own mesh (fillet elements 10 um, 2 layers) the disc driven by the global
    # displacements on its cut is the global model restricted to it: the peak von Mises
    # inside radius / 2 must equal the global one there (to 1e-6; round-off of the
    # interpolation at the cut nodes and of the solve).
    g = _global(10e-6, 2)
    sub = solid_submodel(g, fillet_mesh_size=10e-6, layers=2, radius=100e-6)
    src = field_source(g)
    assert src is not None and src.von_mises is not None
    pts = src.result.points
    inner = np.linalg.norm(pts[:, :2] - sub.centre, axis=1) <= sub.radius / 2
    ref = float(np.max(src.von_mises[inner]))
    assert sub.peak_von_mises == pytest.approx(ref, rel=1e-6)
    assert sub.peak_von_mises == pytest.approx(g.peak_von_mises, rel=1e-6)  # peak inside
    assert sub.details["cut_nodes"] > 0 and sub.dof < g.details["mesh"]["dof"]
    with pytest.raises(flexure.DesignError, match="linear solid"):
        solid_submodel(flexure.analyze(bending_leaf(), options=LIN))


@pytest.mark.slow
@pytest.mark.usefixtures("machine_memory")
def test_refined_submodel_matches_the_fully_refined_solid() -> None:
    # Reference: the whole bending leaf with its fillets meshed at 2.5 um and 8 layers
    # (655k DOF).  The submodel of its peak fillet (disc of 100 um, 2.5 um, 8 layers,
    # ~110k DOF) driven by a global solid at 5 um with 4 layers gives the same peak
    # within 0.5 % (measured -0.15 %; driven by 10 um with 2 layers: -0.5 %).
    full = fillet_analysis(8, 1.0)
    g = _global(5e-6, 4)
    sub = solid_submodel(g, centre=full.peak_location[:2], fillet_mesh_size=2.5e-6,
                         layers=8, radius=100e-6)
    print(f"submodel {sub.peak_von_mises / 1e6:.1f} MPa ({sub.dof} DOF), full "
          f"{full.peak_von_mises / 1e6:.1f} MPa ({full.details['mesh']['dof']} DOF)")
    assert sub.peak_von_mises == pytest.approx(full.peak_von_mises, rel=5e-3)
    assert sub.dof < 0.3 * full.details["mesh"]["dof"]


@pytest.mark.slow
@pytest.mark.usefixtures("machine_memory")
def test_paper_pivot_submodel_matches_the_refined_solid() -> None:
    # Reference: the paper's whole pivot (one branch) with its fillets meshed at 5 um
    # and 2 layers (772k DOF, ~7 GB, ~1 min).  Submodels with the same 2D mesh and
    # layers in discs of 100 um, driven by the default global solid of the submodel
    # study (25 um uniform, 2 layers), give the same peak at its three hottest fillets
    # within 0.5 % (measured -0.17 % at each; bench/RESULTS.md).
    from flexure.models._submodel_study import SubmodelStudyOptions, hot_fillets

    d = flexure.bhushan_tomlin()
    full = flexure.analyze(d, flexure.SolidModelOptions(
        refine_fillets=True, fillet_mesh_size=5e-6, layers=2, nonlinear=False), LIN)
    g = flexure.analyze(d, SubmodelStudyOptions().global_model(), LIN)
    src = field_source(full)
    assert src is not None and src.von_mises is not None
    spots, _ = hot_fillets(g, 100e-6, 0.03, 3)
    assert len(spots) == 3
    for c, _ in spots:
        sub = solid_submodel(g, centre=c, fillet_mesh_size=5e-6, layers=2, radius=100e-6)
        near = np.linalg.norm(src.result.points[:, :2] - c, axis=1) <= 50e-6
        ref = float(np.max(src.von_mises[near]))
        print(f"fillet at {c * 1e6} um: submodel {sub.peak_von_mises / 1e6:.2f} MPa, "
              f"whole {ref / 1e6:.2f} MPa")
        assert sub.peak_von_mises == pytest.approx(ref, rel=5e-3)
        assert sub.dof < 0.05 * full.details["mesh"]["dof"]


def test_cut_probes_are_scikit_fems_inside_the_mesh_with_memory_linear_in_the_points(
        ) -> None:
    # _probes against skfem's Basis.probes (the reference) on points inside a TetP2 mesh
    # of a box: the same values of a quadratic field (the basis reproduces it exactly, so
    # both equal the field itself, to round-off).  A point a sagitta outside is
    # extrapolated from its nearest element; one farther out is refused.  skfem's finder
    # is not used: it maps every point into every element once one point is outside
    # (3 x elements x points floats: the OOM a README tour design's operating-load
    # submodel hit on 24 GB).
    import skfem

    from flexure._errors import DesignError
    from flexure.models._submodel import _probes

    mesh = skfem.MeshTet.init_tensor(np.linspace(0, 1e-3, 7), np.linspace(0, 5e-4, 5),
                                     np.linspace(0, 4e-5, 3))
    basis = skfem.Basis(mesh, skfem.ElementVector(skfem.ElementTetP2()))
    x = basis.doflocs  # (3, N): the field u_i = f_i(x), interpolated exactly (quadratic)
    f = np.vstack([x[0] ** 2 + x[1] * x[2], x[1] - 3 * x[0] * x[1], x[2] ** 2])
    comp = np.empty(basis.N, dtype=np.int64)  # the component of each DOF
    for dofs in (basis.nodal_dofs, basis.edge_dofs):
        for c in range(3):
            comp[dofs[c]] = c
    u = f[comp, np.arange(basis.N)]
    rng = np.random.default_rng(2)
    pts = rng.random((3, 400)) * np.array([[1e-3], [5e-4], [4e-5]])
    want = basis.probes(pts) @ u
    got = _probes(basis, pts) @ u
    exact = np.concatenate([pts[0] ** 2 + pts[1] * pts[2], pts[1] - 3 * pts[0] * pts[1],
                            pts[2] ** 2])  # (x components, y, z), as probes orders them
    scale = np.max(np.abs(exact))
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(got, exact, rtol=0, atol=1e-12 * scale)
    just_out = np.array([[5e-4], [5e-4 + 1e-7], [2e-5]])  # 0.1 um past the face y = 0.5 mm
    np.testing.assert_allclose(
        _probes(basis, just_out) @ u,
        np.array([5e-4**2 + (5e-4 + 1e-7) * 2e-5, (5e-4 + 1e-7) * (1 - 1.5e-3), 4e-10]),
        rtol=1e-9)
    with pytest.raises(DesignError, match="outside"):
        _probes(basis, np.array([[5e-4], [7e-4], [2e-5]]))
