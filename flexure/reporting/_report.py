"""The design report: one analysis, its margins and its resonance, as data.

:func:`report` runs the analysis and the stroke model and returns a
:class:`DesignReport`; :meth:`DesignReport.as_dict` is the JSON document
(SI units, every key names its unit); :func:`write_report` writes it with
the Markdown report, the pictures and the files to cut.
"""

from __future__ import annotations

import math
import platform
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from flexure._errors import DesignError, FlexureError
from flexure._progress import Progress, notify, within
from flexure._validate import check_choice
from flexure.design._file import design_to_dict
from flexure.design._pivots import PivotDesign
from flexure.design._summary import DesignSummary, outline, remember_outline, summarize
from flexure.dynamics._resonance_options import ResonanceOptions
from flexure.models._dispatch import analyze
from flexure.models._options import (
    AnalysisOptions,
    BeamModelOptions,
    ModelOptions,
    SolidModelOptions,
)
from flexure.models._results import PivotAnalysis
from flexure.models._stress import (
    FILLET_MODELS,
    NONLINEAR_THRESHOLD,
    SUBMODEL_MODEL,
    StressEstimate,
    fillet_stress_study,
    judge_below,
    nonlinear_stress_ratio,
    safety_factor,
    stress_from_convergence,
    with_nonlinear_scale,
)

if TYPE_CHECKING:
    from flexure import geometry
    from flexure.dynamics._resonance import ResonanceSummary
    from flexure.models._convergence import MeshConvergence
    from flexure.models._submodel_study import SubmodelStudyOptions
    from flexure.studies._tolerance import ToleranceAnalysis
    from flexure.studies._transmission import TransmissionCheck

__all__ = ["FILLET_MODELS", "PAPER_CLAIMS", "PLATE_ESTIMATE", "PURE_TORQUE_ONLY",
           "SHARP_CORNERS_NOTE", "STIFFNESS_MODEL_GAP",
           "DesignReport", "ModelComparison", "PaperClaim", "compare_models",
           "estimate_qualifier", "field_analysis", "load_qualifier", "report", "sharp_corners",
           "stress_source", "versions"]


@dataclass(frozen=True)
class PaperClaim:
    """A number Bhushan & Tomlin state, and how to compare it."""

    key: str
    text: str
    value: float
    unit: str
    kind: str  # "equal" (within tolerance) or "below"
    tolerance: float = 0.1


#: The paper's claims about the pivot and the stroke (section II).
PAPER_CLAIMS = (
    PaperClaim("stiffness", "k_t = 20 uN*m/rad", 20e-6, "uN*m/rad", "equal"),
    PaperClaim("torque_at_60deg", "60 deg at 20 uN*m", 20e-6, "uN*m", "equal"),
    PaperClaim("peak_stress", "stresses below 0.8 GPa", 0.8e9, "GPa", "below"),
    PaperClaim("stroke", "+-60 deg stroke", math.radians(60.0), "deg", "equal", 0.02),
)


#: What the report says of the peak stress of a design without fillets.
SHARP_CORNERS_NOTE = (
    "sharp corners (fillet_radius = 0): the elastic stress at a re-entrant corner is "
    "singular, so the peak von Mises stress there grows with mesh refinement and has no "
    "converged value; the peak stress and the safety factors are mesh-dependent numbers, "
    "not verified")


def sharp_corners(design: PivotDesign) -> bool:
    """True if ``design`` has no fillets: its peak stress has no converged value."""
    return design.fillet_radius == 0


#: JSON key of each PivotAnalysis attribute that can be "not computed".
_JSON_KEYS = {"axis_drift": "axis_drift_m",
              "stiffness_pure_torque": "stiffness_pure_torque_Nm_per_rad"}


#: Distributions whose release can change a result, as named on PyPI.
_RESULT_LIBRARIES = ("numpy", "scipy", "scikit-fem", "manifold3d", "triangle", "trimesh",
                     "meshio", "ezdxf", "cvxopt", "pyamg", "pint", "matplotlib")


def versions() -> dict[str, str]:
    """Versions of flexure, Python and the libraries it ran with (installed distributions)."""
    from importlib import metadata

    from flexure._version import __version__

    def v(name: str) -> str:
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return "not installed"

    return {"flexure": __version__, "python": platform.python_version(),
            **{name: v(name) for name in _RESULT_LIBRARIES}}


@dataclass(frozen=True, eq=False)
class ModelComparison:
    """The beam, plate and solid models side by side (linear plate and solid).

    Attributes
    ----------
    plate : PivotAnalysis
        Plate model at the default mesh size (for the stress picture).
    plate_convergence, solid_convergence : MeshConvergence
        Linear k_t and peak stress at three mesh sizes in a fixed ratio (sqrt 2).  The
        k_t estimates assume order 2; the peak stresses' estimates and bands
        (:attr:`plate_stress`, :attr:`solid_stress`) use the observed order.
    fillet_radius : float, m
        The design's: peaks further apart than twice it are different fillets.
    """

    plate: PivotAnalysis
    plate_convergence: MeshConvergence
    solid_convergence: MeshConvergence
    fillet_radius: float = 0.0

    @property
    def plate_stress(self) -> StressEstimate:
        """The plate's peak stress with its band (fillet elements following the mesh)."""
        return stress_from_convergence(self.plate_convergence, 2 * self.fillet_radius)

    @property
    def solid_stress(self) -> StressEstimate:
        """The solid's peak stress with its band (uniform meshes)."""
        return stress_from_convergence(self.solid_convergence, 2 * self.fillet_radius)

    def rows(self, analysis: PivotAnalysis) -> list[dict[str, Any]]:
        """One dict per model: k_t, torque and peak stress at the max angle, mesh.

        The first row is ``analysis`` (the report's own: the beam network by default),
        labelled with its model and whether its path is nonlinear; then the linear plate
        and solid of the mesh studies."""
        mesh = analysis.details.get("mesh") or {}
        dof = (6 * int(analysis.details.get("n_nodes", 0)) if analysis.model == "beam"
               else int(mesh.get("dof", 0)))
        out = [{"model": analysis.model,
                "stiffness_linear_Nm_per_rad": analysis.stiffness_linear,
                "torque_at_max_Nm": analysis.torque_at_max, "nonlinear": analysis.nonlinear,
                "peak_von_mises_Pa": analysis.peak_von_mises,
                "mesh_size_m": mesh.get("mesh_size_m"), "dof": dof,
                "stiffness_error_estimate": None, "stress_error_estimate": None}]
        for c, st in ((self.plate_convergence, self.plate_stress),
                      (self.solid_convergence, self.solid_stress)):
            out.append({
                "model": c.model, "stiffness_linear_Nm_per_rad": float(c.stiffness[-1]),
                "torque_at_max_Nm": float(c.stiffness[-1]) * analysis.max_rotation,
                "nonlinear": False, "peak_von_mises_Pa": float(c.peak_von_mises[-1]),
                "mesh_size_m": float(c.sizes[-1]), "dof": int(c.dof[-1]),
                "stiffness_converged_Nm_per_rad": c.stiffness_converged,
                "stiffness_error_estimate": c.stiffness_error,
                "stress_converged_Pa": st.value,
                "stress_uncertainty_Pa": st.uncertainty.uncertainty,
                "stress_observed_order": (st.uncertainty.observed_order
                                          if math.isfinite(st.uncertainty.observed_order)
                                          else None),
                "stress_asymptotic": st.uncertainty.asymptotic,
                "stress_error_estimate": (float(c.peak_von_mises[-1]) - st.value) / st.value,
            })
        return out


def compare_models(design: PivotDesign, options: AnalysisOptions, *,
                   progress: Progress | None = None) -> ModelComparison:
    """Run the plate and the linear solid with mesh-convergence studies.

    Plate at h0, sqrt(2) h0, 2 h0 and solid (TetP2, 2 layers) at 2 h0, 2 sqrt(2) h0,
    4 h0, with h0 the default mesh size (a quarter of the narrower of beam
    width and gap).  ``progress``: stages ``"plate model"``, ``"plate mesh
    convergence"`` and ``"solid mesh convergence"``, each prefixed ``"model
    comparison: "``.
    """
    from flexure.io._export import default_mesh_size
    from flexure.models._convergence import convergence
    from flexure.models._options import PlateModelOptions, SolidModelOptions

    h0 = default_mesh_size(design)
    inner = within(progress, "model comparison")
    plate = analyze(design, PlateModelOptions(mesh_size=h0), options, progress=inner)
    r2 = math.sqrt(2.0)
    pc = convergence(design, PlateModelOptions(), [2 * h0, r2 * h0, h0], options, order=2,
                     progress=inner)
    sc = convergence(design, SolidModelOptions(nonlinear=False),
                     [4 * h0, 2 * r2 * h0, 2 * h0], options, order=2, progress=inner)
    return ModelComparison(plate=plate, plate_convergence=pc, solid_convergence=sc,
                           fillet_radius=design.fillet_radius)


@dataclass(frozen=True, eq=False)
class DesignReport:
    """Everything the report says about one design.

    Attributes
    ----------
    design : PivotDesign
    summary : DesignSummary
    analysis : PivotAnalysis
    resonance : ResonanceSummary or None
    comparisons : tuple of dict
        The paper's claims beside the computed values.
    tolerance : ToleranceAnalysis or None
        Spread from manufacturing tolerances, when asked for.
    fillet_check : PivotAnalysis or None
        The plate model (fillets meshed at a quarter of their radius) beside a beam
        analysis: the beam network cannot see the fillets, where the peak stress is.
    models : ModelComparison or None
        Beam, plate and solid side by side, when asked for.
    versions : dict
    stress : StressEstimate or None
        The governing peak stress with its uncertainty band, the figure every stress
        verdict uses: of :attr:`pure_torque_stress` and the recommended mounting's
        :attr:`operating_stresses`, the one with the larger upper bound.  None when no
        refinement study ran (no verdict on the stress then).
    pure_torque_stress : StressEstimate or None
        The fillet stress under the pure torque at the design angle: the 3D submodel
        study when it ran (``fillet_model="solid"``), else of ``stress_studies`` the one
        with the larger upper bound.
    operating_stresses : tuple of StressEstimate
        :attr:`pure_torque_stress` under the operating loads of each mounting of
        :attr:`transmission` (:func:`flexure.studies.operating_stresses`: scaled by the
        beam network's peak with the pad loads over its peak under the pure torque);
        with the 3D submodels (``fillet_model="solid"``) the recommended mounting's is
        solved at its worst phase instead
        (:func:`flexure.studies._operating_solved.solved_operating_stress`;
        ``load["method"]`` says which); empty without the transmission check.
    stress_studies : tuple of StressEstimate
        The studies considered: the plate's fillet study (beside the beam model or of a
        plate analysis) and, with ``models``, the solid's uniform-mesh study.
    transmission : TransmissionCheck or None
        The pivot under the operating loads of the stroke, per mounting (with a
        resonance; :func:`flexure.studies.transmission_check`).
    """

    design: PivotDesign
    summary: DesignSummary
    analysis: PivotAnalysis
    resonance: ResonanceSummary | None
    comparisons: tuple[dict[str, Any], ...]
    tolerance: ToleranceAnalysis | None = None
    models: ModelComparison | None = None
    versions: dict[str, str] = field(default_factory=versions)
    fillet_check: PivotAnalysis | None = None
    stress: StressEstimate | None = None
    stress_studies: tuple[StressEstimate, ...] = ()
    transmission: TransmissionCheck | None = None
    pure_torque_stress: StressEstimate | None = None
    operating_stresses: tuple[StressEstimate, ...] = ()
    beam_stress_levels: tuple[tuple[int, float], ...] = ()

    @property
    def beam_stress_change(self) -> float | None:
        """Largest relative change of the beam network's own peak over
        :attr:`beam_stress_levels` (half and twice its elements per beam): its
        discretisation uncertainty; None without them."""
        peaks = [p for _, p in self.beam_stress_levels]
        if len(peaks) < 2:
            return None
        ref = self.analysis.peak_von_mises
        return max(abs(p / ref - 1) for p in peaks)

    @property
    def plate_stiffness_gap(self) -> float | None:
        """The fillet check's plate k_t over the beam network's, less 1 (linear k_t;
        None without a plate fillet check beside a beam analysis).  The plate resolves
        the junctions and pads the network models as rigid joints; beyond
        :data:`STIFFNESS_MODEL_GAP` the report says the network's k_t is off."""
        c = self.fillet_check
        if c is None or self.analysis.model != "beam":
            return None
        return c.stiffness_linear / self.analysis.stiffness_linear - 1

    @property
    def operating_stress(self) -> StressEstimate | None:
        """The recommended mounting's of :attr:`operating_stresses` (None without)."""
        if self.transmission is None or not self.operating_stresses:
            return None
        from flexure.studies._operating_stress import recommended

        return recommended(self.operating_stresses, self.transmission)

    @property
    def plate_bias(self) -> dict[str, Any] | None:
        """The plate fillet study against the 3D submodel study on this design (both ran,
        ``fillet_model="solid"``): their values and bands under the pure torque, Pa, and
        ``bias`` = plate value / solid value - 1; None otherwise."""
        st = self.pure_torque_stress
        plate = [e for e in self.stress_studies if e.model == "plate"]
        if st is None or st.model != SUBMODEL_MODEL or not plate:
            return None
        p = plate[0]
        return {"plate_value_Pa": p.value, "plate_lower_Pa": p.lower,
                "plate_upper_Pa": p.upper, "solid_value_Pa": st.value,
                "solid_lower_Pa": st.lower, "solid_upper_Pa": st.upper,
                "bias": p.value / st.value - 1}

    def _operating(self) -> dict[str, Any]:
        """The "Under the operating loads" keys (issue 12): null without the check."""
        t = self.transmission
        if t is None:
            return {"operating_loads": None, "axis_wander_m": None,
                    "buckling_load_factor": None, "dynamics": None}
        best = t.recommended
        dyn = best.dynamics_dict()
        return {"operating_loads": t.as_dict(),
                "axis_wander_m": {"mounting": best.mounting,
                                  "peak": best.response.peak_wander,
                                  "orbit": best.response.pad_displacement.tolist()},
                "buckling_load_factor": best.buckling_load_factor,
                # the transmission as built in the recommended mounting (all mountings
                # under operating_loads.mountings[].dynamics)
                "dynamics": None if dyn is None else {"mounting": best.mounting, **dyn}}

    def _governing_stress(self) -> dict[str, Any]:
        """The top-level stress keys: the governing figure the verdicts use.

        With a refinement study (:attr:`stress`), its extrapolated peak, band and the
        safety factors from the band's upper bound; without one, the analysis model's
        single-mesh peak, with ``null`` bounds and ``"cannot tell"`` verdicts."""
        a, m = self.analysis, self.design.material
        st = self.stress
        out: dict[str, Any] = {
            "peak_von_mises_Pa": a.peak_von_mises if st is None else st.value,
            "peak_von_mises_lower_Pa": None if st is None else st.lower,
            "peak_von_mises_upper_Pa": None if st is None else st.upper,
            "peak_stress_source": (f"{a.model} model, single mesh, no uncertainty band"
                                   if st is None else stress_source(st)),
            "peak_stress_load_case": (None if st is None else
                                      st.load_case or "pure torque at the design angle"),
            "peak_location_m": [float(x) for x in
                                (a.peak_location if st is None else st.location)],
        }
        for name, strength, single in (
                ("yield", m.design_yield_strength, a.yield_safety_factor),
                ("fatigue", m.fatigue_strength, a.fatigue_safety_factor)):
            sf = None if st is None else safety_factor(st, strength)
            out[f"{name}_safety_factor"] = single if st is None else (
                None if sf is None else sf[0])
            out[f"{name}_safety_factor_range"] = None if sf is None else list(sf)
            out[f"{name}_verdict"] = ("unknown" if strength is None
                                      else judge_below(st, strength))
        return out

    def as_dict(self) -> dict[str, Any]:
        """The JSON document of the report (SI units; keys carry the unit).

        The top-level ``peak_von_mises_Pa``, ``*_safety_factor`` and ``*_verdict`` are
        the governing figure (:attr:`stress`) when a refinement study ran; the analysis
        model's own single-mesh figures are under ``model_stress``."""
        a = self.analysis
        m = self.design.material
        res: dict[str, Any] | None = None
        if self.resonance is not None:
            r = self.resonance
            res = {
                "frequency_Hz": r.frequency,
                "natural_frequency_Hz": r.natural_frequency,
                "stroke_amplitude_deg": math.degrees(r.stroke_amplitude),
                "stability": r.stability,
                "resonant_mass_kg": r.resonant_mass,
                "mass_for_target_amplitude_kg": r.mass_for_target,
                "target_amplitude_deg": (None if r.target_amplitude is None
                                         else math.degrees(r.target_amplitude)),
                "torque_curve_extrapolated": r.extrapolated,
                "solver": r.solution.solver,
                # the periodic-orbit residual: of the period map (shooting) or the
                # harmonic balance's own error estimate
                "residual_rad": float(r.solution.residual),
                "note": r.note,
            }
        c = a.curve
        return {
            "design": design_to_dict(self.design),
            "derived": self.summary.as_dict(),
            "material": m.as_dict(),
            "model": a.model,
            "nonlinear": a.nonlinear,
            "max_rotation_deg": math.degrees(a.max_rotation),
            "stiffness_linear_Nm_per_rad": a.stiffness_linear,
            "stiffness_secant_Nm_per_rad": a.stiffness_secant,
            "stiffness_pure_torque_Nm_per_rad": a.stiffness_pure_torque,
            "torque_at_max_Nm": a.torque_at_max,
            **self._governing_stress(),
            "peak_angle_deg": math.degrees(a.peak_angle),
            # the analysis model's own single-mesh peak (no band: not judged by)
            "model_stress": {
                "model": a.model,
                "peak_von_mises_Pa": a.peak_von_mises,
                # beam networks: the peak at half and twice the elements per beam, at its angle
                "levels": [{"elements_per_beam": e, "peak_von_mises_Pa": p}
                           for e, p in self.beam_stress_levels],
                "discretisation_change": self.beam_stress_change,
                "peak_location_m": [float(x) for x in a.peak_location],
                "yield_safety_factor": a.yield_safety_factor,
                "fatigue_safety_factor": a.fatigue_safety_factor,
            },
            "peak_stress_mesh_dependent": sharp_corners(self.design),
            "peak_stress_note": SHARP_CORNERS_NOTE if sharp_corners(self.design) else None,
            "axis_drift_m": a.axis_drift,
            # asked for but not computed: JSON key -> reason (those values are null)
            "not_computed": {_JSON_KEYS.get(k, k): v for k, v in a.not_computed.items()},
            "parasitic_stiffness_ratios": dict(a.parasitic_ratios),
            "modes_Hz": list(a.modes_hz),
            "rotary_inertia_kg_m2": a.rotary_inertia,
            "curve": {
                "angle_deg": np.degrees(c.angles).tolist(),
                "torque_Nm": c.torques.tolist(),
                "tangent_stiffness_Nm_per_rad": c.tangent_stiffness.tolist(),
                "secant_stiffness_Nm_per_rad": c.secant_stiffness.tolist(),
                "peak_von_mises_Pa": c.peak_von_mises.tolist(),
                "strain_energy_J": c.strain_energy.tolist(),
            },
            "nonlinearity": _nonlinearity(a, self.stress),
            "resonance": res,
            **self._operating(),
            "tolerance": None if self.tolerance is None else self.tolerance.as_dict(),
            "model_comparison": None if self.models is None else self.models.rows(a),
            "fillet_check": None if self.fillet_check is None else {
                "model": self.fillet_check.model,
                "stiffness_change_from_beam": self.plate_stiffness_gap,
                "mesh": self.fillet_check.details.get("mesh"),
                "stiffness_linear_Nm_per_rad": self.fillet_check.stiffness_linear,
                "peak_von_mises_Pa": self.fillet_check.peak_von_mises,
                "peak_location_m": [float(x) for x in self.fillet_check.peak_location]},
            "stress": None if self.stress is None else self.stress.as_dict(
                m.design_yield_strength, m.fatigue_strength),
            # the load cases the governing figure is the larger of
            "stress_pure_torque": None if self.pure_torque_stress is None
            else self.pure_torque_stress.as_dict(m.design_yield_strength,
                                                 m.fatigue_strength),
            "stress_operating": [e.as_dict(m.design_yield_strength, m.fatigue_strength)
                                 for e in self.operating_stresses],
            "stress_studies": [e.as_dict(m.design_yield_strength, m.fatigue_strength)
                               for e in self.stress_studies],
            "plate_bias": self.plate_bias,
            "paper_comparison": list(self.comparisons),
            "details": dict(a.details),
            "mesh": a.details.get("mesh"),
            "versions": dict(self.versions),
        }


#: Said of every verdict the plate's fillet study gives (issue 11, item 3).
PLATE_ESTIMATE = "plate estimate, not checked in 3D: --fillet-model solid"


def stress_source(st: StressEstimate) -> str:
    """``"plate refinement study (3 levels)"``, with the operating loads' scale if any."""
    text = f"{st.model} refinement study ({len(st.levels)} levels)"
    if st.load_solved:
        text += f" under the {st.load_case}, solved at the worst phase's pad motion"
    elif st.load_scale != 1.0:
        text += (f" x {st.load_scale:.4g}, the beam network's peak under the {st.load_case} "
                 "over its peak under the pure torque")
    return text


def estimate_qualifier(stress: StressEstimate | None) -> str:
    """``" (plate estimate, ...)"`` after a verdict the plate's fillet study gives: plate
    theory does not hold at a fillet comparable to the thickness, and its bias is not in
    the band; empty for the 3D studies."""
    return f" ({PLATE_ESTIMATE})" if stress is not None and stress.model == "plate" else ""


#: The beam network / plate k_t difference beyond which the report says the network's
#: k_t (and the torque and stroke that use it) is off for the design.
STIFFNESS_MODEL_GAP = 0.02
#: Said of a stress verdict when the operating loads were not checked.
PURE_TORQUE_ONLY = "pure torque only: the operating loads not checked"


def load_qualifier(stress: StressEstimate, operating_checked: bool) -> str:
    """What load case a stress verdict covers: ``"under the operating loads, ..."``,
    ``"the pure torque governs ..."`` or :data:`PURE_TORQUE_ONLY`."""
    if stress.load_case:
        return f"under the {stress.load_case}"
    if operating_checked:
        return "the pure torque at the design angle governs over the operating loads"
    return PURE_TORQUE_ONLY


def _stress_verdict(stress: StressEstimate | None, limit: float,
                    operating_checked: bool = True) -> str:
    """The words of :func:`judge_below` for the claims table (GPa)."""
    if stress is None:
        return "cannot tell: no refinement study with an uncertainty band"
    band = (f"band {stress.lower / 1e9:.3g}-{stress.upper / 1e9:.3g} GPa; "
            + load_qualifier(stress, operating_checked)
            + ("; " + PLATE_ESTIMATE if stress.model == "plate" else ""))
    return {"below": f"agrees (below: {band})",
            "above": f"differs: above the claim ({band})",
            "cannot tell": f"cannot tell at this resolution ({band})"}[
        judge_below(stress, limit)]


def claimed_stiffness(analysis: PivotAnalysis) -> tuple[float, str]:
    """(k_t, which) judged against the paper's k_t: the secant T(max) / max of the
    nonlinear path where it differs from the small-angle k_t by more than
    :data:`NONLINEAR_THRESHOLD` (issue 11, item 3), else the small-angle one."""
    lin, sec = analysis.stiffness_linear, analysis.stiffness_secant
    if analysis.nonlinear and abs(sec / lin - 1) > NONLINEAR_THRESHOLD:
        return sec, "secant"
    return lin, "linear"


def _nonlinearity(analysis: PivotAnalysis, stress: StressEstimate | None) -> dict[str, Any]:
    """The measured linear-to-nonlinear differences and which figure each verdict uses."""
    ratio = nonlinear_stress_ratio(analysis)
    return {
        "threshold": NONLINEAR_THRESHOLD,
        "stiffness_secant_over_linear": (analysis.stiffness_secant / analysis.stiffness_linear
                                         if analysis.nonlinear else None),
        "stiffness_claim_uses": claimed_stiffness(analysis)[1],
        "stress_nonlinear_over_linear": ratio,
        "stress_scale_applied": None if stress is None else stress.nonlinear_scale,
    }


def _paper_transmission(options: ResonanceOptions) -> bool:
    """Whether ``options`` set up the paper's transmission (its actuator amplitude,
    resonant mass, arms and drive; the numerical settings aside)."""
    paper = ResonanceOptions()
    return all(getattr(options, name) == getattr(paper, name)
               for name in ("z_max", "resonant_mass", "arm", "wing_arm", "drive_frequency"))


def _compare(analysis: PivotAnalysis, res: ResonanceSummary | None,
             stress: StressEstimate | None = None, operating_checked: bool = True,
             paper_set_up: bool = True, plate_stiffness: float | None = None
             ) -> tuple[dict[str, Any], ...]:
    """The rows of the paper's claims beside the computed values.

    A claim made at the paper's operating point is not compared with a design analysed
    elsewhere: the torque at 60 deg needs the analysis to 60 deg, and the +-60 deg stroke
    the paper's transmission (``paper_set_up``).  The stress claim, for the stresses in
    operation, is judged by the governing figure at the design's own angle and
    operation, and says so when that angle is not 60 deg.  Where the fillet check's
    plate k_t (``plate_stiffness``, linear) differs from the beam network's by more than
    :data:`STIFFNESS_MODEL_GAP`, the k_t claim is judged by the plate's k_t times the
    network's nonlinear ratio (as the synthesis's acceptance), not the network's, and
    the torque alike; the stroke, from the network's torque curve, is "cannot tell"
    where that gap could carry it across the claim's tolerance."""
    at_60 = math.isclose(analysis.max_rotation, math.radians(60.0), rel_tol=1e-9)
    deg = math.degrees(analysis.max_rotation)
    peak = analysis.peak_von_mises if stress is None else stress.value
    k_claim, k_which = claimed_stiffness(analysis)
    k_note, off, factor = "", 0.0, 1.0
    if plate_stiffness is not None:
        gap = plate_stiffness / analysis.stiffness_linear - 1
        if abs(gap) > STIFFNESS_MODEL_GAP:
            factor = plate_stiffness / analysis.stiffness_linear
            off = -gap / (1 + gap)  # the network against the plate
            k_note = (" (the plate's k_t"
                      + (" x the beam network's secant/linear ratio" if k_which == "secant"
                         else "")
                      + f": the beam network, blind to the junctions' compliance, reads "
                      f"{off:+.1%})")
    computed = {
        "stiffness": k_claim * factor,
        "torque_at_60deg": analysis.torque_at_max * factor if at_60 else None,
        "peak_stress": peak,
        "stroke": None if res is None else res.stroke_amplitude,
    }
    not_applicable = {
        "torque_at_60deg": None if at_60 else (
            f"not applicable: this design is analysed to {deg:.4g} deg, the claim is at "
            "60 deg (`--angle 60deg` checks it)"),
        "stroke": None if paper_set_up or res is None else (
            f"not applicable: not the paper's transmission; this one gives "
            f"+-{math.degrees(res.stroke_amplitude):.4g} deg, "
            f"{res.stroke_amplitude / analysis.max_rotation - 1:+.1%} of the design angle "
            f"{deg:.4g} deg"),
    }
    scale = {"uN*m/rad": 1e6, "uN*m": 1e6, "GPa": 1e-9, "deg": 180 / math.pi}
    rows = []
    for claim in PAPER_CLAIMS:
        value = computed[claim.key]
        s = scale[claim.unit]
        band: tuple[float | None, float | None] = (None, None)
        other = not_applicable.get(claim.key)
        if other is not None:
            verdict, diff = other, None
        elif value is None:
            verdict, diff = "not computed (needs the resonance)", None
        elif claim.key == "peak_stress" and sharp_corners(analysis.design):
            verdict, diff = ("not verified: sharp corners (fillet_radius = 0), the peak "
                             "stress is mesh-dependent and has no converged value"), None
        else:
            diff = value / claim.value - 1
            if claim.kind == "below":
                verdict = _stress_verdict(stress, claim.value, operating_checked)
                if stress is not None:
                    band = (stress.lower * s, stress.upper * s)
                if not at_60:
                    verdict += (f" (this design at {deg:.4g} deg and in its own operation, "
                                "not the paper's 60 deg)")
            else:
                verdict = ("agrees" if abs(diff) <= claim.tolerance
                           else f"differs by {diff:+.1%}")
                if abs(diff) <= claim.tolerance:
                    verdict += f" ({diff:+.1%})"
                if claim.key == "stiffness" and k_which == "secant":
                    verdict += " (secant k_t at the design angle: nonlinear by > 1 %)"
                if claim.key in ("stiffness", "torque_at_60deg"):
                    verdict += k_note
                if claim.key == "stroke" and off:
                    edges = (abs(diff) - abs(off), abs(diff) + abs(off))
                    if edges[0] <= claim.tolerance < edges[1]:
                        verdict = f"cannot tell ({diff:+.1%})"
                    verdict += (f" (from the beam network's torque curve, whose k_t reads "
                                f"{off:+.1%} against the plate's: the stroke is off by "
                                "about that much)")
        rows.append({"claim": claim.text, "paper": claim.value * s,
                     "computed": None if value is None else value * s,
                     "computed_lower": band[0], "computed_upper": band[1],
                     "unit": claim.unit, "relative_difference": diff, "verdict": verdict})
    return tuple(rows)


def report(design: PivotDesign, model: ModelOptions | None = None,
           options: AnalysisOptions | None = None,
           resonance_options: ResonanceOptions | None = None, *,
           with_resonance: bool = True,
           tolerances: dict[str, float] | None = None,
           compare: bool = False, fillet_check: bool = True,
           operating_loads: bool = True,
           solid_study: bool = False,
           fillet_model: str = "plate",
           submodel: SubmodelStudyOptions | None = None,
           jobs: int = 1,
           plots: bool = True,
           progress: Progress | None = None) -> DesignReport:
    """Analyse a design and put it in the paper's transmission.

    Parameters
    ----------
    design : PivotDesign
    model : BeamModelOptions, optional
        The model (default the beam network).
    options : AnalysisOptions, optional
    resonance_options : ResonanceOptions, optional
        The stroke set-up (paper defaults); its resonant mass and arm are also
        used for the modes when ``options`` is not given.
    with_resonance : bool
        Run the stroke model.
    tolerances : dict of str to float, optional
        Manufacturing tolerances (1 sigma, SI) to propagate, e.g.
        ``{"kerf": 5e-6, "thickness": 2e-6}`` (see :func:`tolerance_analysis`).
    compare : bool
        Also run the plate and solid models with mesh-convergence studies
        (:func:`compare_models`; about 10 s for the paper's pivot).
    fillet_check : bool
        With the beam model (and without ``compare``): also run the linear plate
        model with the fillets refined, at three fillet element sizes
        (:func:`fillet_stress_study`), and judge the stress claim and the safety
        factors by the upper bound of its band (the beam network cannot see the
        fillets).  A plate analysis gets the same study around its own fillet size;
        with ``compare`` the solid's study too, and the one with the larger upper bound
        governs; a solid analysis has a study only with ``solid_study``.
    operating_loads : bool
        With the resonance: the pivot's beam network under the pad loads of the stroke
        in each mounting -- axis wander, stress with the parasitic loads, k_t under load,
        buckling factor (:func:`flexure.studies.transmission_check`).
    solid_study : bool
        With the solid model: also run its refinement study
        (:func:`flexure.models._stress.solid_stress_study`: fillet elements ``2 f, f,
        f / 2`` with ``L / 2, L, 2 L`` layers around the analysis's own ``f`` and
        ``L``, linear or nonlinear as the analysis).  Off by default: on the paper's
        pivot the default levels (r/8 with 4 layers at the finest) need about 3.3
        million unknowns, more memory than a workstation has
        (:class:`flexure.ResourceError`, raised before any level is solved).
    fillet_model : {"plate", "solid"}
        ``"plate"``: the stress verdicts rest on the plate's fillet study (a fast
        estimate; plate theory does not hold at fillets comparable to the thickness,
        and its bias against the 3D solid is then not measured).  ``"solid"``: also
        the 3D submodel study of the hot fillets
        (:func:`flexure.models._submodel_study.submodel_stress_study`: a linear global
        solid drives submodels refined in-plane and through the thickness, three
        levels, minutes on the paper's pivot); it governs the verdicts, and the plate
        study's bias against it is stated (:attr:`DesignReport.plate_bias`).
    submodel : SubmodelStudyOptions, optional
        The levels, discs and global solid of that study (defaults: fillet elements r/4,
        r/8, r/16 with 2, 4, 8 layers).
    jobs : int
        Processes (>= 1).  With 2 or more, the beam model's plate fillet check (its r/4
        plate and the refinement study) runs in a forked worker process, started first,
        while this one runs the beam analysis, the resonance and the operating loads: the
        same computations, each process on one BLAS thread, so the numbers agree with
        ``jobs=1`` to rounding.  Where this process cannot fork (no ``fork`` start
        method, a daemonic pool worker, no memory for it), the check runs here.
    plots : bool
        Whether the report's pictures will be drawn (``write_report(..., plots=...)``):
        while this process waits for its worker, it imports the writers the files will
        need (:func:`flexure.reporting._preload.preload_writers`), matplotlib only if
        True.  The numbers do not depend on it.
    progress : Progress, optional
        ``progress(stage, done, total)`` through every step: the analysis (stages of
        :func:`flexure.analyze`), ``"stroke model"`` (:func:`resonance`),
        ``"tolerances"``, ``"model comparison: ..."``, ``"fillet check: plate
        model"`` and ``"fillet check: stress refinement study"`` (or ``"stress
        refinement study"`` for a plate analysis) (see :mod:`flexure._progress`).

    Raises
    ------
    fem.ConvergenceError
        A solver did not converge (no partial report is returned).
    """
    if tolerances:
        from flexure.studies._tolerance import check_tolerances

        check_tolerances(design, tolerances)  # before minutes of work, not after
    check_choice("fillet_model", fillet_model, FILLET_MODELS)
    sub_opt = None
    max_dof = getattr(model, "max_dof", None)  # the continuum models' limit, if any
    if fillet_model == "solid" and design.fillet_radius > 0:
        from flexure.models._resources import check_model_resources
        from flexure.models._submodel_study import SubmodelStudyOptions

        sub_opt = submodel or SubmodelStudyOptions()
        check_model_resources(design, sub_opt.global_model(max_dof))  # before the work
    ropt = resonance_options or ResonanceOptions()
    aopt = options or AnalysisOptions(resonant_mass=ropt.resonant_mass, resonant_arm=ropt.arm)
    if solid_study and isinstance(model, SolidModelOptions) and design.fillet_radius > 0:
        from flexure.models._resources import check_model_resources
        from flexure.models._stress import solid_study_levels

        for level in solid_study_levels(design, model):  # refuse before the work, not after
            check_model_resources(design, level)
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise DesignError(f"jobs = {jobs!r} must be an integer >= 1", field="jobs")
    check_opt = replace(aopt, drift=False, n_modes=0)
    # the beam model's plate fillet check (the analysis's model is the options' kind)
    plate_check = (fillet_check and (model is None or isinstance(model, BeamModelOptions))
                   and design.fillet_radius > 0)
    with _Background(jobs > 1 and plate_check and not compare) as background:
        # the worker starts first: its fillet check needs nothing this process computes
        background.submit(_worker_fillet_check, design, check_opt)
        # The dynamics and the studies (SciPy's optimisers and interpolants among their
        # imports) are imported after the fork: the worker, which does not need them,
        # starts without waiting for them.
        from flexure.dynamics._resonance import resonance
        from flexure.studies._tolerance import tolerance_analysis
        from flexure.studies._transmission import transmission_check

        analysis = analyze(design, model or BeamModelOptions(), aopt, progress=progress)
        assert not plate_check or analysis.model == "beam"
        res = resonance(analysis, ropt, progress=progress) if with_resonance else None
        transmission = None
        if res is not None and operating_loads:
            transmission = transmission_check(design, res.solution, progress=progress)
        tol = None
        if tolerances:
            tol = tolerance_analysis(design, tolerances, model=model, options=aopt,
                                     resonance_options=ropt, progress=progress)
        models = compare_models(design, aopt, progress=progress) if compare else None
        from flexure.models._options import PlateModelOptions

        # The beam network's own peak, with its discretisation (half and twice the
        # elements per beam, at the angle of the analysis's peak), and the pure torque's
        # beam curve the operating stress scales by: while the worker, if any, runs the
        # fillet check.
        beam_levels: tuple[tuple[int, float], ...] = ()
        if analysis.model == "beam":
            from flexure.models._beam import beam_peak_stress

            bm = model if isinstance(model, BeamModelOptions) else BeamModelOptions()
            e0 = bm.elements_per_beam
            curve = analysis.curve
            at = float(curve.angles[int(np.argmax(curve.peak_von_mises))])
            beam_levels = tuple(
                (e, analysis.peak_von_mises if e == e0 else
                 beam_peak_stress(design, at, replace(bm, elements_per_beam=e), check_opt))
                for e in sorted({max(1, e0 // 2), e0, 2 * e0}))
        torque_curve = None
        if transmission is not None and plate_check:
            from flexure.studies._operating_stress import beam_torque_curve

            torque_curve = beam_torque_curve(design, analysis.max_rotation)
        check = None
        studies: list[StressEstimate] = []
        if plate_check and background.running:
            notify(progress, "fillet check: plate study (in a worker process)", 0, None)
            # this process is idle until the worker ends: the writers' imports meanwhile
            # (the worker renders the DXF)
            from flexure.reporting._preload import preload_writers

            check, study, built, cut_file = background.result(
                idle=lambda done: preload_writers(done, pictures=plots, cut_file=False))
            _remember_cut_file(design, built, cut_file)
            studies.append(study)
        elif plate_check and models is None:
            check, study = _plate_fillet_check(design, check_opt, progress)
            studies.append(study)
        elif plate_check:
            assert models is not None
            notify(progress, "fillet check: stress refinement study", 0, None)
            # The comparison's plate model is the same r / 4 plate analysis: reused.
            studies.append(fillet_stress_study(design, check_opt, analysis=models.plate))
    if analysis.model == "plate" and design.fillet_radius > 0:
        popt = model if isinstance(model, PlateModelOptions) else PlateModelOptions()
        if popt.refine_fillets:
            notify(progress, "stress refinement study", 0, None)
            studies.append(fillet_stress_study(design, aopt, popt, analysis=analysis))
    elif analysis.model == "solid" and design.fillet_radius > 0 and solid_study:
        from flexure.models._stress import solid_stress_study

        sopt = model if isinstance(model, SolidModelOptions) else SolidModelOptions()
        notify(progress, "stress refinement study", 0, None)
        studies.append(solid_stress_study(design, aopt, sopt, analysis=analysis))
    if models is not None:
        studies.append(models.solid_stress)
    if sub_opt is not None:
        from flexure.models._submodel_study import submodel_stress_study

        studies.append(submodel_stress_study(
            design, check_opt, sub_opt, max_dof=max_dof,
            progress=within(progress, "fillet check")))
    if analysis.model == "beam":
        # The studies are linear (plate, --compare's solid, the submodels): judged at the
        # design angle with the nonlinear beam network's stress ratio where it differs
        # by > 1 %.
        ratio = nonlinear_stress_ratio(analysis)
        studies = [with_nonlinear_scale(e, ratio) for e in studies]
    solid = [e for e in studies if e.model == SUBMODEL_MODEL]
    # The 3D submodel, valid at the fillet, governs when it ran; else the larger upper
    # bound of the others.
    pure = solid[0] if solid else max(studies, key=lambda e: e.upper) if studies else None
    stress = pure
    operating: tuple[StressEstimate, ...] = ()
    if pure is not None and transmission is not None:
        # The paper's claim is for the stresses "during operation": the larger of the
        # pure torque's and the recommended mounting's under the operating loads.
        from flexure.studies._operating_stress import operating_stresses, recommended

        notify(progress, "stress under the operating loads", 0, None)
        operating = operating_stresses(pure, design, analysis.max_rotation, transmission,
                                       torque_curve=torque_curve)
        if sub_opt is not None and pure.model == SUBMODEL_MODEL:
            # With the 3D submodels, the recommended mounting's worst phase is solved in
            # 3D (its pad motion), not scaled by a calibrated concentration.
            from flexure.studies._operating_solved import solved_operating_stress

            rec = transmission.recommended.mounting
            notify(progress, f"stress under the operating loads: 3D submodels ({rec})",
                   0, None)
            operating = tuple(
                solved_operating_stress(design, m, study=sub_opt, max_dof=max_dof,
                                        scaled=e, progress=within(progress,
                                                                  "operating loads"))
                if m.mounting == rec else e
                for m, e in zip(transmission.mountings, operating, strict=True))
        best = recommended(operating, transmission)
        if best.upper > pure.upper:
            stress = best
    return DesignReport(design=design, summary=summarize(design), analysis=analysis,
                        resonance=res,
                        comparisons=_compare(analysis, res, stress, transmission is not None,
                                             _paper_transmission(ropt),
                                             None if check is None else check.stiffness_linear),
                        tolerance=tol, models=models, fillet_check=check, stress=stress,
                        stress_studies=tuple(studies), transmission=transmission,
                        pure_torque_stress=pure, operating_stresses=operating,
                        beam_stress_levels=beam_levels)


def _plate_fillet_check(design: PivotDesign, options: AnalysisOptions,
                        progress: Progress | None = None
                        ) -> tuple[PivotAnalysis, StressEstimate]:
    """The beam report's fillet check: the plate at r/4 and the refinement study on it
    (in this process or in the worker, which reports no progress)."""
    from flexure.models._options import PlateModelOptions

    check = analyze(design, PlateModelOptions(), options,
                    progress=within(progress, "fillet check"))
    notify(progress, "fillet check: stress refinement study", 0, None)
    return check, fillet_stress_study(design, options, analysis=check)


def _worker_fillet_check(design: PivotDesign, options: AnalysisOptions
                         ) -> tuple[PivotAnalysis, StressEstimate, geometry.Outline,
                                    tuple[geometry.Outline, bytes] | None]:
    """:func:`_plate_fillet_check` in the worker process, the outline it built for the
    mesh (which the report's summary and files need too), and :func:`_rendered_cut_file`:
    the worker ends before the other half of the report, which then writes the DXF
    without rendering it (ezdxf's import alone takes 0.25 s)."""
    check, study = _plate_fillet_check(design, options)
    designed = outline(design)
    return check, study, designed, _rendered_cut_file(design, designed)


def _rendered_cut_file(design: PivotDesign, designed: geometry.Outline
                       ) -> tuple[geometry.Outline, bytes] | None:
    """The outline ``pivot.dxf`` is cut from (``designed`` itself without a kerf) and its
    DXF (:func:`flexure.geometry.dxf_bytes`, as :func:`flexure.export` writes it), or
    None where that fails: :func:`flexure.write_report` then renders it, and raises
    there what failed here (a kerf that breaks the outline, ezdxf missing), after the
    analysis it does not belong to."""
    from flexure import geometry

    try:
        cut = outline(design, cutting=True) if design.kerf > 0 else designed
        return cut, geometry.dxf_bytes(cut)
    except Exception:  # raised again where the files are written (docstring)
        return None


def _remember_cut_file(design: PivotDesign, designed: geometry.Outline,
                       cut_file: tuple[geometry.Outline, bytes] | None) -> None:
    """Keep what the worker built and rendered for :func:`flexure.write_report`."""
    remember_outline(design, designed)  # the worker built it: not again here
    if cut_file is not None:
        from flexure import geometry

        cut, dxf = cut_file
        if cut is not designed:
            remember_outline(design, cut, cutting=True)
        geometry.remember_dxf(cut, dxf)


def _one_blas_thread(function: Any, *args: Any) -> Any:
    """``function(*args)`` with the BLAS libraries limited to one thread (the worker's
    half of :class:`_Background`)."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        return function(*args)


class _Background:
    """One task in one worker process, if ``enabled`` (else :meth:`submit` does nothing
    and :attr:`running` is False).  While the block runs, this process and the worker
    each use one BLAS thread: two processes of two BLAS threads each on two cores cost
    more than they gain (bench/RESULTS.md).  Leaving the block stops the worker if its
    result was not taken (an error or Ctrl-C in this process: not worth waiting for)."""

    def __init__(self, enabled: bool) -> None:
        self.enabled = enabled
        self._call: Any = None
        self._limits: Any = None

    def __enter__(self) -> _Background:
        if self.enabled:
            from threadpoolctl import threadpool_limits

            self._limits = threadpool_limits(1)
        return self

    def submit(self, function: Any, *args: Any) -> None:
        """Start ``function(*args)`` in a forked process (:class:`flexure._forked.
        ForkedCall`); where none can start, :attr:`running` stays False."""
        if not self.enabled:
            return
        from flexure._forked import ForkedCall

        self._call = ForkedCall.start(_one_blas_thread, function, *args)

    @property
    def running(self) -> bool:
        return self._call is not None

    def result(self, idle: Callable[[Callable[[], bool]], object] | None = None) -> Any:
        """The worker's result; ``idle(done)`` is called first if the worker is still busy
        (``done()``: whether it has ended since)."""
        from flexure._forked import ChildDied

        if idle is not None and not self._call.done():
            idle(self._call.done)
        call, self._call = self._call, None
        try:
            return call.result()
        except ChildDied as exc:
            raise FlexureError("the worker process of the fillet check ended abruptly "
                               f"(killed, or out of memory?): {exc}; run with jobs = 1 "
                               "(--jobs 1) to keep it in this process") from None

    def __exit__(self, *exc: object) -> None:
        if self._call is not None:
            self._call.stop()
            self._call = None
        if self._limits is not None:
            self._limits.restore_original_limits()
            self._limits = None


def field_analysis(rep: DesignReport) -> tuple[PivotAnalysis, str] | None:
    """The continuum analysis whose field the report writes (``fields.vtu``), and its name.

    The model whose peak von Mises the report states as the stress at the fillets: the
    finest level of the governing stress study (its peak is the governing figure when the
    levels are not in the asymptotic range, else the extrapolation is), else the
    report's own analysis with the plate or solid model, else the plate fillet check
    beside the beam model, else the plate model of the model comparison (whose peak is
    its row of the comparison table; the claim is then judged by the solid's
    extrapolated peak, which no single field has).  None for a beam analysis without
    either: the beam network has no stress field over the part.
    """
    st = rep.stress
    if st is not None and st.finest is not None:
        return st.finest, (f"the {st.model} model at the finest level of the stress study "
                           f"({st.levels[-1].mesh_size * 1e6:.3g} um fillet elements)")
    if rep.analysis.model in ("plate", "solid"):
        return rep.analysis, f"the {rep.analysis.model} model (this report's analysis)"
    if rep.fillet_check is not None:
        return rep.fillet_check, "the plate model of the fillet check"
    if rep.models is not None:
        return rep.models.plate, "the plate model of the model comparison"
    return None
