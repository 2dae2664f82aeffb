"""Size estimates made before meshing, and the refusals they drive (issue 15).

Reference: the meshes Triangle builds and the unknowns of the models built on
them, counted combinatorially (Crouzeix-Raviart: one DOF per edge; Mini: one per
vertex and one bubble per triangle, for each of the two rotations; 10-node
tetrahedra: 3 DOF at each vertex and edge midpoint).  The estimates are meant
to be within a factor 1.5 (they decide only whether a mesh fits in memory).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import flexure
from flexure import geometry
from flexure.design._layout import layout
from flexure.design._summary import outline
from flexure.io._export import default_mesh_size, fillet_refinement, mesh_regions
from flexure.models._continuum import prepare_mesh
from flexure.models._resources import estimate_resources

FACTOR = 1.5


def _edges(cells: np.ndarray) -> int:
    k = cells.shape[1]
    pairs = np.vstack([np.sort(cells[:, [i, j]], axis=1)
                       for i in range(k) for j in range(i + 1, k)])
    return len(np.unique(pairs, axis=0))


def _designs() -> list[flexure.PivotDesign]:
    out = [flexure.preset(n) for n in flexure.PRESETS]
    return [*out, dataclasses.replace(flexure.bhushan_tomlin(), fillet_radius=10e-6)]


@pytest.mark.parametrize("refine", [False, True], ids=["uniform", "graded"])
def test_triangle_estimate_matches_triangle(refine: bool) -> None:
    for d in _designs():
        lay = layout(d)
        sheet = outline(d, lay=lay)
        h = default_mesh_size(d)
        arc, radius = fillet_refinement(d, h, None, refine)
        est = geometry.estimate_mesh(sheet, h, arc_edge=arc, arc_radius_max=radius)
        mesh = geometry.mesh_outline(sheet, h, regions=mesh_regions(lay), arc_edge=arc,
                                     arc_radius_max=radius)
        ratio = est.triangles / len(mesh.triangles)
        assert 1 / FACTOR < ratio < FACTOR, (d.kind, refine, ratio)
        assert 1 / FACTOR < est.vertices / len(mesh.points) < FACTOR


@pytest.mark.parametrize("fillet_edge", [20e-6, 10e-6, 5e-6, 2.5e-6, 1e-6])
def test_the_mesh_bound_is_above_the_estimate(fillet_edge: float) -> None:
    # mesh_bound replaces each area A(d) of the estimate's trapezoidal sum by a larger
    # one (2 d L + pi d^2 per arc of length L, or the part): the sum's weights are >= 0,
    # so the bound is >= the estimate (module docstring of geometry._estimate).  And
    # close enough to decide (within 2x here) that the check rarely needs the estimate.
    for d in _designs():
        sheet = outline(d)
        h = default_mesh_size(d)
        arc, radius = fillet_refinement(d, h, fillet_edge, True)
        sizes = {"arc_edge": arc, "arc_radius_max": radius}
        est = geometry.estimate_mesh(sheet, h, **sizes)
        bound = geometry.mesh_bound(sheet, h, **sizes)
        assert est.triangles <= bound.triangles < 2 * est.triangles, (d.kind, fillet_edge)
        assert est.vertices <= bound.vertices
    with pytest.raises(geometry.GeometryError, match="max_edge"):
        geometry.mesh_bound(sheet, 0.0)


def test_the_estimate_decides_where_the_bound_is_over_the_limit() -> None:
    # A --max-dof between the estimate's DOF and the bound's: the check passes (on the
    # estimate, as it did before the bound); just below the estimate's, it refuses.
    from flexure.models._resources import check_model_resources

    d = flexure.bhushan_tomlin()
    plate = flexure.PlateModelOptions(fillet_mesh_size=2.5e-6)
    est = estimate_resources(d, plate)
    bound = estimate_resources(d, plate, bound=True)
    assert bound.dof > est.dof and bound.memory > est.memory
    check_model_resources(d, dataclasses.replace(plate, max_dof=est.dof))
    with pytest.raises(flexure.ResourceError, match="--max-dof"):
        check_model_resources(d, dataclasses.replace(plate, max_dof=est.dof - 1))


def test_plate_and_solid_dof_estimates_match_the_models() -> None:
    d = flexure.bhushan_tomlin()
    plate = flexure.PlateModelOptions()
    pm = prepare_mesh(d, plate.mesh_size, fillet_mesh_size=plate.fillet_mesh_size,
                      refine_fillets=plate.refine_fillets)
    tri = pm.tri.triangles
    dof = _edges(tri) + 2 * (len(pm.tri.points) + len(tri))
    assert 1 / FACTOR < estimate_resources(d, plate).dof / dof < FACTOR

    solid = flexure.SolidModelOptions(mesh_size=50e-6)
    pm = prepare_mesh(d, solid.mesh_size, refine_fillets=False)
    tet = geometry.extrude_mesh(pm.tri, d.thickness, layers=solid.layers)
    dof = 3 * (len(tet.points) + _edges(tet.tets))
    assert 1 / FACTOR < estimate_resources(d, solid).dof / dof < FACTOR


def test_a_mesh_that_cannot_fit_is_refused_before_it_is_built(tmp_path) -> None:
    d = flexure.bhushan_tomlin()
    sheet = outline(d)
    # 1 nm elements on a ~4 mm^2 part: ~1e13 triangles
    with pytest.raises(geometry.GeometryError, match="triangles"):
        geometry.mesh_outline(sheet, 1e-9)
    with pytest.raises(geometry.GeometryError, match="limit of 100"):
        geometry.mesh_outline(sheet, default_mesh_size(d), max_triangles=100)
    with pytest.raises(flexure.ResourceError, match="available"):
        flexure.analyze(d, flexure.PlateModelOptions(fillet_mesh_size=1e-9))
    with pytest.raises(flexure.ResourceError, match="--max-dof 1000"):
        flexure.analyze(d, flexure.SolidModelOptions(max_dof=1000))
    with pytest.raises(flexure.ResourceError, match="FE mesh"):
        flexure.export(d, tmp_path / "out", formats=("mesh",), mesh_size=1e-9)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "10"])
def test_max_dof_is_validated(bad: object) -> None:
    with pytest.raises(flexure.DesignError, match="max_dof"):
        flexure.PlateModelOptions(max_dof=bad)  # type: ignore[arg-type]


@pytest.mark.parametrize(("layers", "grading"), [(1, 1.0), (6, 3.0)])
def test_solid_dof_estimate_follows_the_layers(layers: int, grading: float) -> None:
    # 3 (4 + 8 L) DOF per sheet vertex against the 10-node tetrahedra counted on the
    # extruded mesh; grading moves the levels, not the node count.
    d = flexure.bhushan_tomlin()
    solid = flexure.SolidModelOptions(mesh_size=50e-6, layers=layers, layer_grading=grading)
    pm = prepare_mesh(d, solid.mesh_size, refine_fillets=False)
    tet = geometry.extrude_mesh(pm.tri, d.thickness, layers=layers, grading=grading)
    dof = 3 * (len(tet.points) + _edges(tet.tets))
    assert 1 / FACTOR < estimate_resources(d, solid).dof / dof < FACTOR


def _clear_caches() -> None:
    from flexure.design import _summary
    from flexure.geometry import _estimate
    from flexure.models import _resources

    _summary._OUTLINES.clear()
    _resources._cached_estimate.cache_clear()
    _estimate._estimate_mesh.cache_clear()


def test_the_plate_fillet_level_is_the_same_with_the_caches_cold_and_warm() -> None:
    # The resource estimate and the mesher's own check share one estimate per (outline,
    # sizes) (issue 13): the paper's pivot at fillet elements r/4 (the report's fillet
    # check), meshed and analysed with every cache cleared, then again with them warm:
    # the same mesh and the same k_t and peak stress, bit for bit.  The shared estimate is
    # still the one of this mesh (within FACTOR of the triangles Triangle builds).
    d = flexure.bhushan_tomlin()
    plate = flexure.PlateModelOptions()
    opt = flexure.AnalysisOptions(drift=False, n_modes=0)
    runs = []
    for cold in (True, False):
        if cold:
            _clear_caches()
        pm = prepare_mesh(d, resources=plate)
        a = flexure.analyze(d, plate, opt)
        runs.append((pm.full_tri, a))
    (m0, a0), (m1, a1) = runs
    for name in ("points", "triangles", "cell_tags"):
        assert np.array_equal(getattr(m0, name), getattr(m1, name)), name
    assert (a0.stiffness_linear, a0.peak_von_mises) == (a1.stiffness_linear, a1.peak_von_mises)
    est = estimate_resources(d, plate)
    assert 1 / FACTOR < est.elements / len(m0.triangles) < FACTOR
    # The paper's k_t = 20 uN*m/rad (Bhushan & Tomlin, sec. III), within the 10 % the
    # report's comparison allows.
    assert a0.stiffness_linear == pytest.approx(20e-6, rel=0.10)
