"""The fillet stress of the 3D solid, refined where it matters: a submodel refinement study.

Where the fillet radius is comparable to the sheet thickness, plate theory does not hold
at the fillet, and a solid refined there in-plane and through the thickness over the
whole pivot does not fit in memory (``bench/RESULTS.md``).  :func:`submodel_stress_study`
instead

1. solves a linear *global* solid of the whole (branch of the) pivot on a coarse mesh,
   whose displacements, not its stresses, are used;
2. finds its hot fillets: the local maxima of its nodal von Mises at least a disc
   radius apart, within ``screen`` of its peak (at most ``max_fillets`` of them);
3. runs, at each, the refinement study of the submodel of the disc around it
   (:func:`flexure.models._submodel.solve_disc`, cut-boundary displacement method):
   fillet elements ``2 f, f, f / 2`` with ``L / 2, L, 2 L`` layers through the
   thickness (:data:`~flexure.models._stress.REFINEMENT_RATIO`), the levels' band from
   the observed order (Roache's GCI, :func:`~flexure.models._stress.stress_levels_estimate`);
4. takes as governing the fillet with the largest upper bound.

The submodel's peak is insensitive to the global mesh (the cut lies five fillet radii
from the fillet; ``bench/RESULTS.md``), and on the global model's own mesh it is the global
field exactly (tests/flexure/test_submodel.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexure._errors import DesignError
from flexure._progress import Progress, notify
from flexure._resources import ResourceEstimate, check_resources
from flexure._validate import check_int, check_layers, check_length
from flexure.design._pivots import PivotDesign
from flexure.models._continuum import field_source
from flexure.models._dispatch import analyze
from flexure.models._options import AnalysisOptions, SolidModelOptions
from flexure.models._resources import BASE_BYTES, SOLID_BYTES_PER_DOF, check_model_resources
from flexure.models._results import PivotAnalysis
from flexure.models._stress import (
    REFINEMENT_RATIO,
    SUBMODEL_MODEL,
    StressEstimate,
    StressLevel,
    stress_levels_estimate,
)
from flexure.models._submodel import (
    PadMotion,
    SubmodelDriver,
    cut_disc,
    solve_disc,
    submodel_driver,
    submodel_sheet,
)

__all__ = ["SUBMODEL_MODEL", "FilletSite", "SubmodelStudyOptions", "hot_fillets",
           "hot_spots", "motion_global_solid", "submodel_motion_study",
           "submodel_stress_study"]

@dataclass(frozen=True)
class SubmodelStudyOptions:
    """Settings of :func:`submodel_stress_study`.

    Parameters
    ----------
    fillet_mesh_size : float or None, m
        The middle level's fillet element edge ``f`` (default: an eighth of the fillet
        radius); the levels are ``2 f, f, f / 2``.
    layers : int
        The middle level's layers ``L`` through the thickness, even, in [2, 8]; the
        levels have ``L / 2, L, 2 L`` (default 4: 2, 4, 8).
    layer_grading : float
        Thickest / thinnest layer on the levels of more than 2 layers, in [1, 100]
        (:func:`flexure.geometry.layer_levels`; 1: uniform).
    radius : float or None, m
        Radius of each submodel's disc (default: five fillet radii).
    global_mesh_size : float or None, m
        In-plane element edge of the global solid (default: the design's default mesh
        size); the global mesh is uniform.
    global_layers : int
        Layers of the global solid, in [1, 16].
    mesh_size : float or None, m
        Far-field in-plane element edge of the submodels' sheet (default: the global's).
    driver_allowance : float
        Relative widening of the band on both sides for the global solid's error in
        the displacements it imposes on the cut, in [0, 0.2] (default 1 %, above the
        largest error of a level measured against the whole refined solid: 0.6 % on the
        bending leaf, tests/flexure/test_solid_stress_study.py, and on the paper's
        pivot, ``bench/RESULTS.md``).
    screen : float
        Fillets whose global peak is within this fraction of the global maximum are
        studied, in [0, 0.5].
    max_fillets : int
        At most this many fillets studied (the hottest by the global solid), in [1, 20].
    """

    fillet_mesh_size: float | None = None
    layers: int = 4
    layer_grading: float = 1.0
    radius: float | None = None
    global_mesh_size: float | None = None
    global_layers: int = 2
    mesh_size: float | None = None
    driver_allowance: float = 0.01
    screen: float = 0.03
    max_fillets: int = 3

    def __post_init__(self) -> None:
        for name in ("fillet_mesh_size", "radius", "global_mesh_size", "mesh_size"):
            v = getattr(self, name)
            if v is not None:
                check_length(name, v, minimum=1e-8, maximum=1e-2)
        n = check_int("layers", self.layers, minimum=2, maximum=8)
        if n % 2:
            raise DesignError(f"layers = {n}: the study halves and doubles the layers, so "
                              "they must be even, in [2, 8]", field="layers")
        check_layers(2 * n, self.layer_grading)
        check_int("global_layers", self.global_layers, minimum=1, maximum=16)
        check_int("max_fillets", self.max_fillets, minimum=1, maximum=20)
        for name, hi in (("screen", 0.5), ("driver_allowance", 0.2)):
            v = getattr(self, name)
            if isinstance(v, bool) or not (isinstance(v, (int, float)) and 0 <= v <= hi):
                raise DesignError(f"{name} = {v!r} must be a fraction in [0, {hi:g}]",
                                  field=name)

    def levels(self, design: PivotDesign) -> tuple[tuple[float, int, float], ...]:
        """``(fillet element edge m, layers, layer grading)`` of the three levels,
        coarsest first (grading 1 on a level of at most 2 layers)."""
        f = (design.fillet_radius / 8 if self.fillet_mesh_size is None
             else float(self.fillet_mesh_size))
        n = self.layers
        return tuple((h, layers, self.layer_grading if layers > 2 else 1.0)
                     for h, layers in ((REFINEMENT_RATIO * f, n // 2), (f, n),
                                       (f / REFINEMENT_RATIO, 2 * n)))

    def global_model(self, max_dof: int | None = None) -> SolidModelOptions:
        """The global solid's options: linear, uniform mesh."""
        return SolidModelOptions(mesh_size=self.global_mesh_size, refine_fillets=False,
                                 layers=self.global_layers, nonlinear=False, max_dof=max_dof)

    def disc_radius(self, design: PivotDesign) -> float:
        """The discs' radius, m."""
        return 5 * design.fillet_radius if self.radius is None else float(self.radius)


@dataclass(frozen=True, eq=False)
class FilletSite:
    """One studied fillet.

    Attributes
    ----------
    centre : (2,) float, m
        The disc's centre (the global solid's local maximum).
    global_peak_von_mises : float, Pa
        The global solid's peak there.
    estimate : StressEstimate
        The submodel refinement study of the disc.
    """

    centre: NDArray[np.float64]
    global_peak_von_mises: float
    estimate: StressEstimate

    def as_dict(self) -> dict[str, Any]:
        """JSON block (SI, keys carry units)."""
        e = self.estimate
        return {"centre_m": [float(x) for x in self.centre],
                "global_peak_von_mises_Pa": self.global_peak_von_mises,
                "levels": [{"fillet_mesh_size_m": lv.mesh_size, "layers": lv.layers,
                            "dof": lv.dof, "peak_von_mises_Pa": lv.peak_von_mises}
                           for lv in e.levels],
                "observed_order": (e.uncertainty.observed_order
                                   if math.isfinite(e.uncertainty.observed_order) else None),
                "asymptotic": e.uncertainty.asymptotic,
                "value_Pa": e.value, "lower_Pa": e.lower, "upper_Pa": e.upper}


def hot_fillets(analysis: PivotAnalysis, separation: float, screen: float,
                max_fillets: int) -> tuple[list[tuple[NDArray[np.float64], float]], float]:
    """The hot spots of a plate or solid analysis' nodal von Mises field.

    Greedy: the hottest node, then the hottest at least ``separation`` (m, in the
    sheet plane) from every one taken, while within ``screen`` of the maximum, at most
    ``max_fillets``.

    Returns
    -------
    spots : list of ((2,) float m, float Pa)
        Centre and nodal von Mises, hottest first.
    next_peak : float, Pa
        The hottest node at least ``separation`` from every spot taken (0 if none):
        the largest global peak that was not studied.
    """
    src = field_source(analysis)
    if src is None or src.von_mises is None:
        raise DesignError("hot fillets need a plate or solid analysis run in this process")
    return hot_spots(np.asarray(src.result.points, dtype=float)[:, :2],
                     np.asarray(src.von_mises, dtype=float), separation, screen, max_fillets)


def hot_spots(xy: NDArray[np.float64], vm: NDArray[np.float64], separation: float,
              screen: float, max_fillets: int
              ) -> tuple[list[tuple[NDArray[np.float64], float]], float]:
    """:func:`hot_fillets` of a nodal field: points ``xy`` (n, 2) m in the sheet plane
    and their von Mises ``vm`` (n,) Pa."""
    order = np.argsort(-vm, kind="stable")
    spots: list[tuple[NDArray[np.float64], float]] = []
    top = float(vm[order[0]])
    for i in order:
        if vm[i] <= 0:
            break
        if all(np.hypot(*(xy[i] - c)) >= separation for c, _ in spots):
            if len(spots) == max_fillets or vm[i] < (1 - screen) * top:
                return spots, float(vm[i])
            spots.append((xy[i].copy(), float(vm[i])))
    return spots, 0.0


#: What the band of the submodel study covers and how the fillets were chosen.
SUBMODEL_STUDY_NOTE = (
    "The band is the 3D solid's discretisation uncertainty at the governing fillet, from "
    "three submodel levels refining the fillet elements in-plane and the layers through "
    "the thickness together (size halved, layers doubled), each submodel driven on its "
    "cut by the linear global solid's displacements, widened on both sides by an "
    "allowance for the global solid's error in those displacements.")


def _level_estimate(design: PivotDesign, sizes: list[tuple[float, int]],
                    results: list[Any], allowance: float) -> StressEstimate:
    levels = [StressLevel(mesh_size=h, dof=r.dof, peak_von_mises=r.peak_von_mises,
                          location=np.asarray(r.peak_location, dtype=float), layers=layers)
              for (h, layers), r in zip(sizes, results, strict=True)]
    est = stress_levels_estimate(SUBMODEL_MODEL, levels, 2 * design.fillet_radius,
                                 note=SUBMODEL_STUDY_NOTE)
    return replace(est, allowance=allowance)


def submodel_stress_study(design: PivotDesign, options: AnalysisOptions | None = None,
                          study: SubmodelStudyOptions | None = None, *,
                          max_dof: int | None = None, progress: Progress | None = None
                          ) -> StressEstimate:
    """Peak von Mises at the hot fillets from 3D submodels on three levels, with its band.

    Parameters
    ----------
    design : PivotDesign
        With fillets (``fillet_radius > 0``).
    options : AnalysisOptions, optional
        ``max_rotation``: the linear fields are at that angle (the drift and modes are not
        computed).
    study : SubmodelStudyOptions, optional
    max_dof : int, optional
        Limit on the unknowns of the global solid and of each submodel (else the available
        memory limits them).
    progress : Progress, optional
        Stages ``"submodel study: global solid"`` and ``"submodel study: fillet k/n"``.

    Returns
    -------
    StressEstimate
        ``model`` :data:`SUBMODEL_MODEL`, the governing fillet's levels and band (formal
        order 2); ``details`` holds the global solid, the studied fillets
        (:class:`FilletSite` blocks) and the largest global peak not studied.

    Raises
    ------
    DesignError
        No fillets.
    flexure.ResourceError
        The global solid would not fit (checked before it is built), or a submodel of
        any level would (all checked, from their 2D meshes, before the first is solved).
    """
    if design.fillet_radius <= 0:
        raise DesignError("the submodel stress study refines fillets: the design has none",
                          field="fillet_radius")
    st = study or SubmodelStudyOptions()
    opt = replace(options or AnalysisOptions(), drift=False, n_modes=0, n_steps=1)
    gopt = st.global_model(max_dof)
    check_model_resources(design, gopt)
    notify(progress, "submodel study: global solid", 0, None)
    g = analyze(design, gopt, opt)
    driver = submodel_driver(g)
    src = field_source(g)
    assert src is not None and src.von_mises is not None
    gmesh = g.details["mesh"]
    global_solid = {"model": "solid (linear, quadratic tetrahedra, uniform mesh)",
                    "mesh_size_m": gmesh.get("mesh_size_m"), "layers": gmesh.get("layers"),
                    "dof": gmesh.get("dof"), "peak_von_mises_Pa": g.peak_von_mises}
    return _study(design, driver, np.asarray(src.result.points, dtype=float)[:, :2],
                  np.asarray(src.von_mises, dtype=float), global_solid, st, max_dof,
                  progress)


def submodel_motion_study(design: PivotDesign, motion: PadMotion,
                          study: SubmodelStudyOptions | None = None, *,
                          max_dof: int | None = None, progress: Progress | None = None
                          ) -> StressEstimate:
    """:func:`submodel_stress_study` with the output pad moved rigidly by ``motion``
    (e.g. a phase of the operating loads: the stroke's turn, the pad's displacement and
    tilt) instead of turned about the x axis.

    The global solid is the linear solid of :meth:`SubmodelStudyOptions.global_model`
    with every node of the output pad prescribed.  One of two mirror branches is solved
    where the motion is its own mirror image (the branches touch only through the
    prescribed pads, so each is then the other's mirror), else the whole pivot.

    Returns
    -------
    StressEstimate
        As :func:`submodel_stress_study`'s; ``details["global_solid"]`` says whether one
        branch was solved (``"symmetry_copies"``) and holds the motion.

    Raises
    ------
    DesignError
        No fillets.
    flexure.ResourceError
        The global solid (whole pivot where the motion is not symmetric) or a submodel
        would not fit.
    """
    if design.fillet_radius <= 0:
        raise DesignError("the submodel stress study refines fillets: the design has none",
                          field="fillet_radius")
    if not isinstance(motion, PadMotion):
        raise DesignError(f"motion must be a PadMotion, got {motion!r}", field="motion")
    st = study or SubmodelStudyOptions()
    notify(progress, "submodel study: global solid", 0, None)
    driver, xy, vm, global_solid = motion_global_solid(design, motion,
                                                       st.global_model(max_dof))
    return _study(design, driver, xy, vm, global_solid, st, max_dof, progress)


def motion_global_solid(design: PivotDesign, motion: PadMotion, gopt: SolidModelOptions,
                        *, symmetry: bool = True
                        ) -> tuple[SubmodelDriver, NDArray[np.float64], NDArray[np.float64],
                                   dict[str, Any]]:
    """The global solid of :func:`submodel_motion_study` (``gopt``: its mesh size,
    layers and grading, and its fillet refinement if any: the study's global solid is
    uniform), one of two mirror branches where ``symmetry`` and the motion is its own
    mirror image, else the whole pivot.

    Returns
    -------
    driver : SubmodelDriver
    xy : (n, 2) float, m
        Its nodes in the sheet plane.
    von_mises : (n,) float, Pa
        Its nodal von Mises (flexible cells' average).
    details : dict
        JSON-ready: mesh, DOF, ``symmetry_copies``, peak, the motion.
    """
    from flexure import fem, geometry
    from flexure.io._export import default_fillet_mesh_size
    from flexure.models._continuum import fem_material, free_cell_average, prepare_mesh
    from flexure.models._solid import _tet_volumes

    # (each checked to fit before it is meshed)
    refine = gopt.refine_fillets
    fillet = ((gopt.fillet_mesh_size or default_fillet_mesh_size(design)
               or design.fillet_radius) if refine else design.fillet_radius)
    pm = prepare_mesh(design, gopt.mesh_size, symmetry=True, refine_fillets=refine,
                      fillet_mesh_size=fillet, resources=gopt)
    if pm.copies == 2 and not (symmetry and _mirror_invariant(motion, pm.mirror)):
        whole = replace(gopt, symmetry=False)
        pm = prepare_mesh(design, gopt.mesh_size, symmetry=False, refine_fillets=refine,
                          fillet_mesh_size=fillet, resources=whole)
    tet = geometry.extrude_mesh(pm.tri, design.thickness, layers=gopt.layers,
                                grading=gopt.layer_grading)
    material = fem_material(design)
    probe = fem.SolidModel((tet.points, tet.tets), material, cell_tags=tet.cell_tags,
                           clamped_regions=pm.clamped_tags)
    tags = np.asarray(tet.cell_tags)
    driven = np.unique(probe.edofs[:, tags == pm.driven_tag])
    model = fem.SolidModel((tet.points, tet.tets), material, cell_tags=tet.cell_tags,
                           clamped_regions=pm.clamped_tags,
                           prescribed=(driven, motion.values(probe.points[driven])))
    del probe
    res = fem.solve_solid(model)
    cells = np.asarray(res.cells)
    fix = free_cell_average(cells, _tet_volumes(res.points, cells), tags != 0,
                            len(res.points))
    vm = np.asarray(res.von_mises, dtype=float) * fix
    peak = float(np.max(vm))
    driver = SubmodelDriver(
        analysis=None, model=model, displacement=np.asarray(res.displacement, dtype=float),
        theta=float(motion.rotation[0]), mesh_size=float(pm.mesh_size),
        symmetry=pm.copies == 2,
        fillet_mesh_size=float(fillet),
        design=design, global_peak_von_mises=peak, pad_motion=motion)
    mesh = ("fillets refined" if gopt.refine_fillets else "uniform mesh")
    global_solid = {"model": f"solid (linear, quadratic tetrahedra, {mesh}), output pad "
                             "moved rigidly",
                    "mesh_size_m": pm.mesh_size, "layers": gopt.layers,
                    "dof": int(res.ndof), "symmetry_copies": pm.copies,
                    "peak_von_mises_Pa": peak,
                    "pad_displacement_m": [float(v) for v in motion.displacement],
                    "pad_rotation_rad": [float(v) for v in motion.rotation],
                    "pad_centre_m": [float(v) for v in motion.centre]}
    return driver, np.asarray(res.points, dtype=float)[:, :2], vm, global_solid


def _mirror_invariant(motion: PadMotion, mirror: NDArray[np.float64]) -> bool:
    """Whether ``motion`` is its own image under the reflection x -> -x that takes one
    mirror branch to the other (``mirror`` (2,) of
    :func:`flexure.models._continuum.prepare_mesh` is (-1, 1)).  The other map, the half
    turn about the x axis, is not used: False."""
    if not np.array_equal(np.asarray(mirror, dtype=float), [-1.0, 1.0]):
        return False
    image = motion.mirrored(np.diag([-1.0, 1.0, 1.0]))
    pts = motion.centre + 1e-3 * np.vstack([np.zeros(3), np.eye(3)])  # mm around it
    u, v = motion.values(pts), image.values(pts)
    return bool(np.max(np.abs(u - v)) <= 1e-9 * max(float(np.max(np.abs(u))), 1e-300))


def _study(design: PivotDesign, driver: SubmodelDriver, xy: NDArray[np.float64],
           vm: NDArray[np.float64], global_solid: dict[str, Any],
           st: SubmodelStudyOptions, max_dof: int | None, progress: Progress | None
           ) -> StressEstimate:
    """The submodels of the hot fillets of the global field (``xy`` (n, 2) m, ``vm``
    (n,) Pa) on the three levels, driven by ``driver``."""
    radius = st.disc_radius(design)
    spots, next_peak = hot_spots(xy, vm, radius, st.screen, st.max_fillets)
    levels = st.levels(design)
    # Every disc of every level is sized from its 2D mesh (cheap) and refused if it would
    # not fit, before the first is extruded and solved (minutes of work).
    sheets = [submodel_sheet(driver, h, st.mesh_size) for h, _, _ in levels]
    discs = [[cut_disc(pm, c, radius) for c, _ in spots] for pm in sheets]
    for row, (_, layers, _) in zip(discs, levels, strict=True):
        for disc in row:
            tets, dof = disc.size(layers)
            check_resources(ResourceEstimate(
                what="solid submodel", elements=tets, dof=dof,
                memory=BASE_BYTES + SOLID_BYTES_PER_DOF * dof), max_dof)
    results: list[list[Any]] = [[] for _ in spots]
    for k, (pm, row, (h, layers, grading)) in enumerate(zip(sheets, discs, levels,
                                                             strict=True)):
        for j, disc in enumerate(row):
            notify(progress, f"submodel study: fillet {j + 1}/{len(spots)}",
                   k, len(levels))
            results[j].append(solve_disc(driver, pm, disc, h, layers, grading))
    sizes = [(h, layers) for h, layers, _ in levels]
    sites = [FilletSite(centre=c, global_peak_von_mises=v,
                        estimate=_level_estimate(design, sizes, res, st.driver_allowance))
             for (c, v), res in zip(spots, results, strict=True)]
    gov = max(sites, key=lambda s: s.estimate.upper)
    details = {
        "global_solid": global_solid,
        "disc_radius_m": radius,
        "driver_allowance": st.driver_allowance,
        "layer_grading": st.layer_grading,
        "screen": st.screen,
        "max_fillets": st.max_fillets,
        "fillets": [s.as_dict() for s in sites],
        "governing_fillet": sites.index(gov),
        "largest_global_peak_not_studied_Pa": next_peak,
    }
    return replace(gov.estimate, details=details)
