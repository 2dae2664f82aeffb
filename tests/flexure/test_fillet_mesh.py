"""Fillet refinement of the plate and solid meshes (the peak stress sits at the fillets)."""

from __future__ import annotations

import math

import pytest

import flexure
from flexure.io._export import default_fillet_mesh_size, default_mesh_size

OPTS = flexure.AnalysisOptions(max_rotation=math.radians(60), n_steps=4, drift=False,
                               n_modes=0)


@pytest.fixture(scope="module")
def paper() -> flexure.SerpentinePivot:
    return flexure.bhushan_tomlin()


@pytest.fixture(scope="module")
def fillet_study(paper) -> dict[str, flexure.PivotAnalysis]:
    """The plate model on graded meshes (fillet elements 10, 5, 2.5 um, 25 um away),
    uniform 25 um and uniform 5 um."""
    def plate(**kw: object) -> flexure.PivotAnalysis:
        return flexure.analyze(paper, flexure.PlateModelOptions(**kw), OPTS)

    out = {f"graded {f * 1e6:g}": plate(fillet_mesh_size=f) for f in (10e-6, 5e-6, 2.5e-6)}
    out["uniform 25"] = plate(refine_fillets=False)
    out["uniform 5"] = plate(mesh_size=5e-6, refine_fillets=False)
    return out


def test_graded_mesh_matches_the_uniform_mesh_of_the_fillet_size(fillet_study) -> None:
    # Reference: the same plate model on a uniform mesh of the fillet element size
    # (5 um = r / 4 everywhere).  Grading back to 25 um away from the fillets must keep
    # the peak von Mises (it sits on a connector fillet) to better than the
    # discretisation error at that fillet size -- the change from one more halving of
    # the fillet elements -- and k_t to 0.1 %, a twentieth of the 2 % k_t bar of the
    # synthesis brief (k_t itself converges slowly in the far-field size, order < 1:
    # 25 -> 12.5 um moves it by 1.9e-4), with far fewer unknowns.
    graded, uniform = fillet_study["graded 5"], fillet_study["uniform 5"]
    assert graded.details["mesh"]["fillet_mesh_size_m"] == pytest.approx(5e-6)
    assert uniform.details["mesh"]["fillet_mesh_size_m"] is None
    halving = abs(fillet_study["graded 2.5"].peak_von_mises - graded.peak_von_mises)
    assert abs(graded.peak_von_mises - uniform.peak_von_mises) < halving
    assert graded.stiffness_linear == pytest.approx(uniform.stiffness_linear, rel=1e-3)
    assert graded.details["mesh"]["dof"] < 0.5 * uniform.details["mesh"]["dof"]


def test_peak_stress_converges_under_fillet_refinement(fillet_study) -> None:
    # Mesh-convergence rate at the fillets: 10, 5, 2.5 um.  The peak grows towards
    # its limit with shrinking increments (observed order ~1: a nodal peak of linear
    # elements), and the unrefined 25 um mesh is 17 % below the 2.5 um value.
    peaks = [fillet_study[f"graded {f}"].peak_von_mises for f in ("10", "5", "2.5")]
    coarse = fillet_study["uniform 25"].peak_von_mises
    d1, d2 = peaks[1] - peaks[0], peaks[2] - peaks[1]
    assert d1 > 0 and d2 > 0
    order = math.log2(d1 / d2)
    assert 0.5 < order < 3
    assert coarse < 0.9 * peaks[2]


def test_fillet_size_follows_the_mesh_size(paper) -> None:
    r, h0 = paper.fillet_radius, default_mesh_size(paper)
    assert default_fillet_mesh_size(paper) == pytest.approx(r / 4)
    # Halving the mesh halves the fillet elements (mesh studies refine both);
    # nothing to refine without fillets.
    assert default_fillet_mesh_size(paper, h0 / 2) == pytest.approx(r / 8)
    import dataclasses

    assert default_fillet_mesh_size(dataclasses.replace(paper, fillet_radius=0.0)) is None


def test_solid_is_uniform_unless_asked(paper) -> None:
    assert flexure.SolidModelOptions().refine_fillets is False
    assert flexure.PlateModelOptions().refine_fillets is True
    with pytest.raises(flexure.DesignError, match="fillet_mesh_size"):
        flexure.PlateModelOptions(fillet_mesh_size=-1e-6)
