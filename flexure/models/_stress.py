"""The peak stress a verdict is judged by: a refinement study with an uncertainty band.

:func:`fillet_stress_study` runs the linear plate model with the fillet elements at
three sizes in a fixed ratio, :func:`solid_stress_study` the 3D solid with the fillet
elements and the layers through the thickness refined together (in-plane size halved,
layers doubled), and both estimate the converged peak von Mises with
:func:`fem discretisation_uncertainty <flexure.fem._continuum._convergence.
discretisation_uncertainty>` (observed order, Roache's GCI);
:func:`stress_from_convergence` does the same for a :class:`MeshConvergence`.
:func:`judge_below` and :func:`safety_factor` turn the band into verdicts: "below" only
when the whole band is below the limit.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexure._errors import DesignError
from flexure.design._pivots import PivotDesign
from flexure.fem._continuum._convergence import (
    DiscretisationUncertainty,
    discretisation_uncertainty,
)
from flexure.io._export import default_fillet_mesh_size, default_mesh_size
from flexure.models._dispatch import analyze
from flexure.models._options import AnalysisOptions, PlateModelOptions, SolidModelOptions
from flexure.models._results import PivotAnalysis

__all__ = [
    "FILLET_MODELS",
    "FORMAL_STRESS_ORDER",
    "PLATE_BIAS_NOTE",
    "REFINEMENT_RATIO",
    "SUBMODEL_MODEL",
    "StressEstimate",
    "StressLevel",
    "fillet_stress_study",
    "judge_below",
    "safety_factor",
    "solid_stress_study",
    "solid_study_levels",
    "stress_from_convergence",
    "stress_levels_estimate",
]

#: The model name of the 3D submodel study's estimate
#: (:func:`flexure.models._submodel_study.submodel_stress_study`).
SUBMODEL_MODEL = "solid submodel"

#: The models a fillet stress verdict can rest on: ``fillet_model=`` of the report and
#: the synthesis ("solid": the 3D submodel study).
FILLET_MODELS = ("plate", "solid")

#: Formal order in h of the peak stress: the plate's surface stresses come from the
#: gradient of its linear rotations (Arnold-Falk), one order below the displacement;
#: the quadratic tetrahedra's from the gradient of quadratic displacements.
FORMAL_STRESS_ORDER = {"plate": 1.0, "solid": 2.0, SUBMODEL_MODEL: 2.0}

#: Ratio of successive fillet element sizes of the study.
REFINEMENT_RATIO = 2.0

#: What a plate-based stress cannot say (issue 11).
PLATE_BIAS_NOTE = (
    "The plate model is a fast estimate: plate theory holds at a fillet only where its "
    "radius is large against the sheet thickness, and its bias against a 3D solid "
    "is not measured for this design (`flexure report --fillet-model solid` measures it "
    "with the 3D submodel study, which then governs); the band above is the plate's own "
    "discretisation uncertainty only.")


@dataclass(frozen=True)
class StressLevel:
    """One refinement level of a stress study.

    Attributes
    ----------
    mesh_size : float, m
        The refined element size (the fillet element edge of the plate study; the
        uniform mesh size of a :class:`MeshConvergence`).
    dof : int
        Unknowns solved.
    peak_von_mises : float, Pa
        Peak von Mises at the analysed angle.
    location : (3,) float, m
        Where.
    layers : int or None
        Element layers through the thickness (the solid's; None for the plate).
    """

    mesh_size: float
    dof: int
    peak_von_mises: float
    location: NDArray[np.float64]
    layers: int | None = None


@dataclass(frozen=True, eq=False)
class StressEstimate:
    """Peak von Mises from a refinement study: converged value and uncertainty band.

    Attributes
    ----------
    model : str
        ``"plate"`` or ``"solid"``.
    levels : tuple of StressLevel
        Coarsest first (at least three).
    uncertainty : DiscretisationUncertainty
        Observed order, value and band (Pa).
    note : str
        What the band means and does not cover.
    finest : PivotAnalysis or None
        The analysis of the finest level, when the study ran it in this process (its
        field is the one written to ``fields.vtu``); None for a mesh-convergence study.
    nonlinear_scale : float
        Factor applied to the linear study's value and band for geometric nonlinearity
        (1: none): the nonlinear beam network's peak over its linear one at the same
        angle, applied where the two differ by more than :data:`NONLINEAR_THRESHOLD`
        (issue 11, item 3; :func:`with_nonlinear_scale`).
    details : dict
        What else the study has to say, JSON-ready (the submodel study's global solid
        and fillets, :func:`flexure.models._submodel_study.submodel_stress_study`).
    allowance : float
        Relative widening of the band on both sides, for an error the levels do not
        measure (the submodels' driver; 0: none), as a fraction of the value.
    load_scale : float
        Factor applied to the value and band for the load case (1: the pure torque at
        the design angle, which the study solved): under the operating loads, the beam
        network's peak with the pad loads over its peak under the pure torque at the
        design angle, the fillets' stress concentration taken as the study's
        (:func:`flexure.studies.operating_stress`).
    load_case : str
        The load case of the value: ``""`` for the study's own pure torque at the design
        angle, else e.g. ``"operating loads, drive-normal"``.
    load : dict
        How the load scale was found, JSON-ready (empty for the pure torque).
    load_scale_upper : float or None
        The load scale of the band's upper end, where it is larger than
        :attr:`load_scale` (the operating loads' share taken more concentrated than the
        torque's, :data:`flexure.studies._operating_stress.PAD_LOAD_CONCENTRATION`);
        None: :attr:`load_scale`.
    """

    model: str
    levels: tuple[StressLevel, ...]
    uncertainty: DiscretisationUncertainty
    note: str
    finest: PivotAnalysis | None = field(default=None, repr=False)
    nonlinear_scale: float = 1.0
    details: dict[str, Any] = field(default_factory=dict, repr=False)
    allowance: float = 0.0
    load_scale: float = 1.0
    load_case: str = ""
    load: dict[str, Any] = field(default_factory=dict, repr=False)
    load_scale_upper: float | None = None

    @property
    def load_solved(self) -> bool:
        """Whether the load case was solved by the study itself (``load["method"] ==
        "solved"``: the 3D submodels under the operating loads' pad motion), not scaled
        from the pure torque's."""
        return self.load.get("method") == "solved"

    @property
    def upper_load_scale(self) -> float:
        """The load scale of the band's upper end: :attr:`load_scale_upper`, else
        :attr:`load_scale`."""
        return self.load_scale if self.load_scale_upper is None else self.load_scale_upper

    @property
    def scale(self) -> float:
        """The factors applied to the study's value and band:
        :attr:`nonlinear_scale` x :attr:`load_scale`."""
        return self.nonlinear_scale * self.load_scale

    @property
    def value(self) -> float:
        """Extrapolated peak (the finest level's outside the asymptotic range), times
        :attr:`scale`, Pa."""
        return self.uncertainty.estimate * self.scale

    @property
    def _widening(self) -> float:
        """The :attr:`allowance` in Pa, before the :attr:`scale`."""
        return self.allowance * abs(self.uncertainty.estimate)

    @property
    def plus_minus(self) -> float:
        """Half-width of the band about the value (with the :attr:`allowance`; the larger
        side where the band is not symmetric), Pa."""
        return max((self.uncertainty.uncertainty + self._widening) * self.scale,
                   self.upper - self.value)

    @property
    def lower(self) -> float:
        """Lower end of the band (with the :attr:`allowance`), Pa."""
        return (self.uncertainty.lower - self._widening) * self.scale

    @property
    def upper(self) -> float:
        """Upper end of the band (with the :attr:`allowance`), Pa."""
        return ((self.uncertainty.upper + self._widening) * self.nonlinear_scale
                * self.upper_load_scale)

    @property
    def location(self) -> NDArray[np.float64]:
        """Location of the finest level's peak, m."""
        return self.levels[-1].location

    def as_dict(self, yield_strength: float | None = None,
                fatigue_strength: float | None = None) -> dict[str, Any]:
        """JSON block (SI, keys carry units), with safety factors from the band."""
        u = self.uncertainty
        out: dict[str, Any] = {
            "model": self.model,
            "levels": [{"mesh_size_m": lv.mesh_size, "dof": lv.dof,
                        "peak_von_mises_Pa": lv.peak_von_mises,
                        "location_m": [float(x) for x in lv.location],
                        **({} if lv.layers is None else {"layers": lv.layers})}
                       for lv in self.levels],
            "formal_order": u.formal_order,
            "observed_order": None if not np.isfinite(u.observed_order)
            else u.observed_order,
            "asymptotic": u.asymptotic,
            "extrapolated_Pa": u.estimate,
            "uncertainty_Pa": u.uncertainty,
            "gci_safety_factor": u.safety_factor,
            "nonlinear_scale": self.nonlinear_scale,
            "load_case": self.load_case or "pure torque at the design angle",
            "load_scale": self.load_scale,
            "load_scale_upper": self.upper_load_scale,
            **({"load": dict(self.load)} if self.load else {}),
            "allowance": self.allowance,
            "value_Pa": self.value,
            "lower_Pa": self.lower,
            "upper_Pa": self.upper,
            "location_m": [float(x) for x in self.location],
            "convergence_note": u.note,
            "note": self.note,
        }
        if self.details:
            out["study"] = dict(self.details)
        for name, strength in (("yield", yield_strength), ("fatigue", fatigue_strength)):
            sf = safety_factor(self, strength)
            out[f"{name}_safety_factor"] = None if sf is None else sf[0]
            out[f"{name}_safety_factor_range"] = None if sf is None else list(sf)
            out[f"{name}_verdict"] = ("unknown" if strength is None
                                      else judge_below(self, strength))
        return out


#: Relative linear-to-nonlinear difference above which the nonlinear figure is used.
NONLINEAR_THRESHOLD = 0.01


def nonlinear_stress_ratio(analysis: PivotAnalysis) -> float | None:
    """Peak von Mises of a nonlinear beam-network analysis over its linear peak at the
    same angle (``stress_per_rad_linear x max_rotation``); None if not available."""
    per_rad = analysis.details.get("stress_per_rad_linear_Pa")
    if not analysis.nonlinear or not isinstance(per_rad, float) or per_rad <= 0:
        return None
    return analysis.peak_von_mises / (per_rad * analysis.max_rotation)


def nonlinear_scale(ratio: float | None) -> float:
    """The factor a linear stress is judged with: ``ratio`` (of
    :func:`nonlinear_stress_ratio`) where it differs from 1 by more than
    :data:`NONLINEAR_THRESHOLD`, else 1."""
    if ratio is None or not math.isfinite(ratio) or abs(ratio - 1) <= NONLINEAR_THRESHOLD:
        return 1.0
    return float(ratio)


def with_nonlinear_scale(estimate: StressEstimate, ratio: float | None) -> StressEstimate:
    """``estimate`` scaled by :func:`nonlinear_scale` of ``ratio`` (a linear fillet study
    judged at a large angle); unchanged where that is 1."""
    scale = nonlinear_scale(ratio)
    return estimate if scale == 1.0 else replace(estimate, nonlinear_scale=scale)


def judge_below(estimate: StressEstimate | None, limit: float) -> str:
    """``"below"`` if the whole band is below ``limit``, ``"above"`` if the whole band is
    above it, else ``"cannot tell"`` (also without an estimate)."""
    if estimate is None:
        return "cannot tell"
    if estimate.upper < limit:
        return "below"
    if estimate.lower > limit:
        return "above"
    return "cannot tell"


def safety_factor(estimate: StressEstimate, strength: float | None
                  ) -> tuple[float, float] | None:
    """``(strength / upper, strength / lower)``: the factor to report (from the upper
    bound) and the best the band allows (inf if the band reaches zero).  None if the
    strength is unknown."""
    if strength is None:
        return None
    best = strength / estimate.lower if estimate.lower > 0 else float("inf")
    return strength / estimate.upper, best


def _level(a: PivotAnalysis, size: float, layers: int | None = None) -> StressLevel:
    return StressLevel(mesh_size=size, dof=int(a.details["mesh"]["dof"]),
                       peak_von_mises=a.peak_von_mises,
                       location=np.asarray(a.peak_location, dtype=float), layers=layers)


def fillet_stress_study(design: PivotDesign, options: AnalysisOptions | None = None,
                        model_options: PlateModelOptions | None = None, *,
                        analysis: PivotAnalysis | None = None) -> StressEstimate:
    """Peak von Mises of the linear plate at three fillet element sizes, with its band.

    The fillet element sizes are ``2 f, f, f / 2`` (:data:`REFINEMENT_RATIO`) with ``f``
    that of ``model_options`` (default :func:`default_fillet_mesh_size`, a quarter of the
    fillet radius); the far-field mesh stays that of ``model_options``.

    Parameters
    ----------
    design : PivotDesign
        With fillets (``fillet_radius > 0``).
    options : AnalysisOptions, optional
        ``max_rotation`` scales the peak (the drift and modes are not computed).
    model_options : PlateModelOptions, optional
        Fillet refinement on (the default).
    analysis : PivotAnalysis, optional
        The plate analysis already run with ``model_options`` (reused as the middle
        level).

    Returns
    -------
    StressEstimate
        Band from :func:`discretisation_uncertainty` with formal order 1.

    Raises
    ------
    ValueError
        No fillets, or fillet refinement off.
    """
    base = model_options or PlateModelOptions()
    f = base.fillet_mesh_size
    if f is None:
        f = default_fillet_mesh_size(design, base.mesh_size)
    if f is None or not base.refine_fillets:
        raise ValueError("the fillet stress study needs fillets and fillet refinement")
    opt = replace(options or AnalysisOptions(), drift=False, n_modes=0)
    sizes = (REFINEMENT_RATIO * f, f, f / REFINEMENT_RATIO)
    levels = []
    for h in sizes:
        a = analysis if (h == f and analysis is not None) else analyze(
            design, replace(base, fillet_mesh_size=h), opt)
        levels.append(_level(a, h))
    return replace(stress_levels_estimate("plate", levels, 2 * design.fillet_radius), finest=a)


#: What the solid fillet study's band covers.
SOLID_STUDY_NOTE = (
    "The band is the 3D solid's discretisation uncertainty, from three levels refining "
    "the fillet elements in-plane and the element layers through the thickness "
    "together (size halved, layers doubled).")


def solid_study_levels(design: PivotDesign, model_options: SolidModelOptions | None = None
                       ) -> tuple[SolidModelOptions, ...]:
    """The three solid model options of :func:`solid_stress_study`, coarsest first.

    With ``f`` the fillet element size of ``model_options`` (default
    :func:`default_fillet_mesh_size`, a quarter of the fillet radius) and ``L`` its
    layers: fillet elements ``2 f, f, f / 2`` (:data:`REFINEMENT_RATIO`) with
    ``L / 2, L, 2 L`` layers, the fillets refined, the far-field mesh, the layer
    grading (1 on a level of <= 2 layers, where it must be) and everything else as in
    ``model_options``.

    Raises
    ------
    ValueError
        No fillets.
    DesignError
        An odd number of layers (``L / 2`` must be a whole number) or more than 8
        (``2 L`` must not exceed 16); ``field="layers"``.
    """
    base = model_options or SolidModelOptions()
    f = base.fillet_mesh_size
    if f is None:
        f = default_fillet_mesh_size(design, base.mesh_size)
    if f is None:
        raise ValueError("the solid stress study needs fillets (fillet_radius > 0)")
    n = base.layers
    if n % 2 or 2 * n > 16:
        raise DesignError(f"layers = {n}: the solid stress study halves and doubles the "
                          "layers, so they must be even and at most 8", field="layers")
    out = []
    for size, layers in ((REFINEMENT_RATIO * f, n // 2), (f, n),
                         (f / REFINEMENT_RATIO, 2 * n)):
        grading = base.layer_grading if layers > 2 else 1.0
        out.append(replace(base, refine_fillets=True, fillet_mesh_size=size, layers=layers,
                           layer_grading=grading))
    return tuple(out)


def solid_stress_study(design: PivotDesign, options: AnalysisOptions | None = None,
                       model_options: SolidModelOptions | None = None, *,
                       analysis: PivotAnalysis | None = None) -> StressEstimate:
    """Peak von Mises of the 3D solid on three levels refined together, with its band.

    The levels are :func:`solid_study_levels`: the fillet elements ``2 f, f, f / 2`` and
    ``L / 2, L, 2 L`` layers through the thickness, so that the stress at a fillet whose
    radius is comparable to the thickness is refined in all three directions at one
    ratio.  The solid is linear or nonlinear as ``model_options`` says.

    Parameters
    ----------
    design : PivotDesign
        With fillets (``fillet_radius > 0``).
    options : AnalysisOptions, optional
        ``max_rotation`` (and ``n_steps`` for a nonlinear solid); the drift and modes are
        not computed.
    model_options : SolidModelOptions, optional
        The middle level's mesh (default: fillet elements a quarter of the fillet
        radius, 2 layers; i.e. levels r/2 with 1 layer, r/4 with 2, r/8 with 4).
    analysis : PivotAnalysis, optional
        A solid analysis already run with exactly the middle level's options (reused).

    Returns
    -------
    StressEstimate
        Band from :func:`discretisation_uncertainty` with formal order 2 (stresses from
        the gradient of quadratic displacements); not asymptotic if the peak moves
        between fillets (more than two fillet radii) on the levels.

    Raises
    ------
    ValueError, DesignError
        See :func:`solid_study_levels`.
    flexure.ResourceError
        A level would not fit (checked for every level before the first is solved).
    """
    from flexure.models._resources import check_model_resources

    levels_opt = solid_study_levels(design, model_options)
    for mo in levels_opt:  # refuse before minutes of work, not after
        check_model_resources(design, mo)
    opt = replace(options or AnalysisOptions(), drift=False, n_modes=0)
    middle = levels_opt[1]
    levels = []
    a: PivotAnalysis | None = None
    for mo in levels_opt:
        reuse = (analysis is not None and analysis.model == "solid" and mo == middle
                 and _same_mesh(design, analysis, mo))
        a = analysis if reuse else analyze(design, mo, opt)
        assert a is not None and mo.fillet_mesh_size is not None
        levels.append(_level(a, mo.fillet_mesh_size, mo.layers))
    est = stress_levels_estimate("solid", levels, 2 * design.fillet_radius, note=SOLID_STUDY_NOTE)
    return replace(est, finest=a)


def _same_mesh(design: PivotDesign, analysis: PivotAnalysis, mo: SolidModelOptions) -> bool:
    """Whether a solid analysis was run on the mesh of ``mo`` (sizes, layers, path)."""
    mesh = analysis.details.get("mesh", {})
    h = default_mesh_size(design) if mo.mesh_size is None else mo.mesh_size
    return (mesh.get("layers") == mo.layers and mesh.get("mesh_size_m") == h
            and mesh.get("layer_grading", 1.0) == mo.layer_grading
            and mesh.get("fillet_mesh_size_m") == mo.fillet_mesh_size
            and analysis.nonlinear == mo.nonlinear)


def stress_levels_estimate(model: str, levels: Sequence[StressLevel],
                           same_spot: float | None = None, note: str | None = None
                           ) -> StressEstimate:
    """The band of ``levels``; not asymptotic if the three finest peaks lie more than
    ``same_spot`` (m) apart: the peak then jumps between stress concentrations, each
    converging on its own, and the maximum is not a smooth function of h."""
    ordered = tuple(sorted(levels, key=lambda lv: -lv.mesh_size))
    reason = ""
    locs = np.array([lv.location for lv in ordered[-3:]])
    if same_spot is not None and np.all(np.isfinite(locs)):
        jump = float(np.max(np.linalg.norm(locs[:, None, :2] - locs[None, :, :2], axis=-1)))
        if jump > same_spot:
            reason = (f"the peak moves between stress concentrations ({jump * 1e6:.0f} um "
                      "apart on the three finest levels)")
    u = discretisation_uncertainty([lv.mesh_size for lv in levels],
                                   [lv.peak_von_mises for lv in levels],
                                   formal_order=FORMAL_STRESS_ORDER[model],
                                   not_asymptotic=reason)
    if note is None:
        note = PLATE_BIAS_NOTE if model == "plate" else (
            "The band is the solid model's discretisation uncertainty on its uniform "
            "meshes.")
    return StressEstimate(model=model, levels=ordered, uncertainty=u, note=note)


def stress_from_convergence(conv: Any, same_spot: float | None = None) -> StressEstimate:
    """The peak stress of a :class:`~flexure.models._convergence.MeshConvergence` (three
    or more sizes) as a :class:`StressEstimate` (locations nan if not stored).
    ``same_spot``, m: peaks further apart count as different concentrations (e.g. twice
    the fillet radius)."""
    locs = getattr(conv, "peak_locations", None)
    levels = [StressLevel(mesh_size=float(h), dof=int(n), peak_von_mises=float(s),
                          location=(np.full(3, np.nan) if locs is None
                                    else np.asarray(locs[i], dtype=float)))
              for i, (h, n, s) in enumerate(zip(conv.sizes, conv.dof, conv.peak_von_mises,
                                                strict=True))]
    return stress_levels_estimate(conv.model, levels, same_spot)
