"""The continuous search of one (family, n_beams, n_branches) combination.

Unknowns x = (ln(L / L0), ln(w / w0)) about the closed-form starting point,
plus ln(c / c0) of the connector length c when the problem has
``connector`` bounds (serpentines: the connectors' torsion stress
~ T / (c t^2) does not depend on L or w).
Problem solved with SLSQP (:func:`scipy.optimize.minimize`, bounds on L and
w), every FE evaluation memoised::

    minimise   footprint area(x) / area(0)              (layout bounding box)
    subject to ln(k(x) / k_target)            = 0       (FE, secant or linear)
               ln(sigma_allow / sigma(x))    >= margin  (FE peak von Mises)
               ln(W_max / W(x)), ln(H_max / H(x)) >= 0  (footprint box, if any)
               ln(L / w) - ln(slenderness)   >= 0       (beam-model validity)
               ln(r w / c)                   >= 0       (c <= r w, if c is searched)

Gradients of the FE quantities are forward differences with a step of
``fe_step`` in x (1e-3 for the beam model: its nonlinear solve converges to
~1e-9 relative, so the difference quotient is good to ~1e-6; 2e-2 for the
plate model, whose remeshed peak stress is noisy at ~1e-3); the geometry is
exact, its differences use 1e-6.  ``model`` may be any model options
:func:`flexure.analyze` takes (the calibration runs the plate model here).
The area grows with L and w, so at the optimum the stress constraint is
usually active: the result is the smallest pivot of this combination that
meets k_t and the stress limit.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize

from flexure import fem
from flexure._errors import FlexureError
from flexure.design._pivots import PivotDesign, SerpentinePivot
from flexure.design._summary import outline
from flexure.models._dispatch import analyze
from flexure.models._options import AnalysisOptions
from flexure.studies.sweeps._point import _layout_geometry
from flexure.studies.synthesis._families import Family

__all__ = ["ComboProblem", "SearchOutcome", "evaluate", "probe", "search_combo"]

_GEOM_STEP = 1e-6
#: Stress kept this far (relative, in log) inside the limit, so that the FE
#: tolerance cannot put the answer a hair above it.
STRESS_MARGIN = 5e-4


@dataclass(frozen=True)
class ComboProblem:
    """One combination to search (picklable: it goes to worker processes).

    Attributes
    ----------
    family : Family
    template : PivotDesign
    n_beams, n_branches : int
    start : (float, float), m
        (L0, w0), the closed-form starting point.
    bounds : ((float, float), (float, float)), m
        Bounds on L and w.
    stiffness : float, N*m/rad
        Target k_t.
    measure : {"secant", "linear"}
    allowable_stress : float, Pa
    footprint : (float, float) or None, m
        Largest (width x, height y).
    slenderness : float
        Smallest L / w.
    options : AnalysisOptions
    model : BeamModelOptions or PlateModelOptions
    max_iterations : int
        SLSQP iterations.
    max_evaluations : int
        FE analyses allowed (the search stops with the best point so far).
    connector : (float, float, float) or None, m
        (c0, c_min, c_max): search the connector length too, from c0 within
        the bounds (None: the template's connector is kept).
    connector_ratio : float
        Largest connector length / beam width when the connector is searched.
    fe_step : float
        Forward-difference step of the FE gradients, in ln of the unknowns.
    ftol : float
        SLSQP's tolerance on the objective (relative footprint area).
    key_digits : int
        Points closer than 10**-key_digits in every ln are one FE evaluation.
    smooth_stress_power : float
        If > 0, the stress row of the constraint Jacobian is the difference
        quotient of :func:`smooth_peak` with this power instead of the peak's (the
        value stays the peak): a remeshed model's nodal peak jumps by ~1 %
        between neighbouring designs, the area-weighted p-norm does not.
    resolution : float, m
        The answer's L and w (and c) are snapped to this grid (far below the laser's
        resolution; odd float dimensions can leave slivers in the outline);
        the snapped design is analysed again and its outline built and checked.
    pad_load : PadLoadCase or None
        If given, the stress of every evaluation is multiplied by the design's
        :func:`flexure.studies._operating_stress.pad_load_factor` under it (the
        operating loads' scale of the stress's upper bound, at least 1), so that the
        search meets the limit under the operating loads too.
    """

    family: Family
    template: PivotDesign
    n_beams: int
    n_branches: int
    start: tuple[float, float]
    bounds: tuple[tuple[float, float], tuple[float, float]]
    stiffness: float
    measure: str
    allowable_stress: float
    footprint: tuple[float, float] | None
    slenderness: float
    options: AnalysisOptions
    model: Any
    max_iterations: int = 20
    max_evaluations: int = 40
    resolution: float = 0.1e-6
    connector: tuple[float, float, float] | None = None
    connector_ratio: float = 5.0
    fe_step: float = 1e-3
    ftol: float = 1e-9
    key_digits: int = 12
    smooth_stress_power: float = 0.0
    pad_load: Any = None

    @property
    def n_unknowns(self) -> int:
        """Continuous unknowns: 2 (L, w) or 3 (L, w, c)."""
        return 2 if self.connector is None else 3


@dataclass(frozen=True, eq=False)
class SearchOutcome:
    """What the search of one combination found (search model numbers).

    Attributes
    ----------
    problem : ComboProblem
    design : PivotDesign or None
        The chosen geometry (None if no FE evaluation succeeded).
    stiffness, stiffness_linear, stiffness_secant : float, N*m/rad
        ``stiffness`` is the targeted measure.
    peak_von_mises : float, Pa
    footprint : (float, float), m
    evaluations : int
        FE analyses run.
    message : str
        The optimiser's message (and any failure).
    outline_error : str
        Why the rounded design's outline is invalid (empty if it is valid).
    """

    problem: ComboProblem
    design: PivotDesign | None
    stiffness: float = math.nan
    stiffness_linear: float = math.nan
    stiffness_secant: float = math.nan
    peak_von_mises: float = math.nan
    footprint: tuple[float, float] = (math.nan, math.nan)
    evaluations: int = 0
    message: str = ""
    outline_error: str = ""
    history: tuple[tuple[float, ...], ...] = field(default=(), repr=False)


class _Abort(Exception):
    """An FE evaluation failed inside the optimiser (the combination is given up)."""


def _key(x: NDArray[np.float64], digits: int = 12) -> tuple[float, ...]:
    # SLSQP hands back copies that differ in the last bits: round (1e-12 in ln L is 1e-12 m/m).
    return tuple(round(float(v), digits) for v in x)


def _settle(value: float) -> float:
    """An FE result as the search sees it: rounded to 8 significant digits.

    The solvers converge to ~1e-9 relative, and the same analysis differs between builds
    by ~1e-12-1e-10 (the compiled or the NumPy kernels, another BLAS): SLSQP's path, and
    so the design a budgeted search returns, would follow those last bits.  Rounded, the
    FE values are the same in every build but where one lies within that noise of a
    rounding boundary; the forward differences (step ``fe_step``, 1e-3) keep ~1e-5 of
    their precision."""
    return float(f"{value:.8g}")


class _Evaluator:
    def __init__(self, p: ComboProblem) -> None:
        self.p = p
        self.fe_memo: dict[tuple[float, ...], tuple[float, float, float, float]] = {}
        self.geo_memo: dict[tuple[float, ...], tuple[float, float]] = {}
        self.smooth_memo: dict[tuple[float, ...], float] = {}
        self.n = p.n_unknowns
        self.failure = ""
        self.budget = p.max_evaluations

    def dims(self, x: NDArray[np.float64]) -> tuple[float, ...]:
        d: tuple[float, ...] = (self.p.start[0] * math.exp(x[0]),
                                self.p.start[1] * math.exp(x[1]))
        if self.p.connector is not None:
            d += (self.p.connector[0] * math.exp(x[2]),)
        return d

    def design(self, x: NDArray[np.float64]) -> PivotDesign:
        d = self.dims(x)
        template = self.p.template
        if len(d) == 3 and isinstance(template, SerpentinePivot):
            template = dataclasses.replace(template, connector_length=d[2])
        return self.p.family.design(template, d[0], d[1], self.p.n_beams, self.p.n_branches)

    def fe(self, x: NDArray[np.float64]) -> tuple[float, float, float, float]:
        """(k targeted, sigma, k linear, k secant) at x."""
        key = _key(x, self.p.key_digits)
        if key not in self.fe_memo:
            if len(self.fe_memo) >= self.budget:
                raise _Abort(f"evaluation budget ({self.p.max_evaluations}) used up")
            try:
                design = self.design(x)
                a = analyze(design, self.p.model, self.p.options)
                scale = 1.0
                if self.p.pad_load is not None:
                    from flexure.studies._operating_stress import pad_load_factor

                    scale = pad_load_factor(design, self.p.pad_load)
            except (FlexureError, fem.ModelError, fem.ConvergenceError) as exc:
                self.failure = f"{type(exc).__name__} at L, w = {self.dims(x)}: {exc}"
                raise _Abort(self.failure) from None
            k = a.stiffness_secant if self.p.measure == "secant" else a.stiffness_linear
            self.fe_memo[key] = (_settle(k), _settle(a.peak_von_mises * scale),
                                 _settle(a.stiffness_linear), _settle(a.stiffness_secant))
            if self.p.smooth_stress_power:
                self.smooth_memo[key] = _settle(
                    smooth_peak(a, self.p.smooth_stress_power) * scale)
        return self.fe_memo[key]

    def geometry(self, x: NDArray[np.float64]) -> tuple[float, float]:
        key = _key(x, self.p.key_digits)
        if key not in self.geo_memo:
            try:
                _, w, h = _layout_geometry(self.design(x))
            except FlexureError as exc:
                raise _Abort(f"invalid geometry at L, w = {self.dims(x)}: {exc}") from None
            self.geo_memo[key] = (w, h)
        return self.geo_memo[key]

    # -- functions of x for SLSQP --------------------------------------------------------
    def fe_residuals(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        k, s, _, _ = self.fe(x)
        return np.array([math.log(k / self.p.stiffness),
                         math.log(self.p.allowable_stress / s) - STRESS_MARGIN])

    def fe_jacobian(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        r0 = self.fe_residuals(x)
        jac = np.empty((2, self.n))
        for i in range(self.n):
            xi = np.array(x, dtype=float)
            xi[i] += self.p.fe_step
            jac[:, i] = (self.fe_residuals(xi) - r0) / self.p.fe_step
            if self.p.smooth_stress_power:  # the stress row from the smooth aggregate
                digits = self.p.key_digits
                s0 = self.smooth_memo[_key(np.asarray(x), digits)]
                s1 = self.smooth_memo[_key(xi, digits)]
                jac[1, i] = -math.log(s1 / s0) / self.p.fe_step
        return jac

    def area(self, x: NDArray[np.float64]) -> float:
        w, h = self.geometry(x)
        return w * h

    def geo_residuals(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        w, h = self.geometry(x)
        fp = self.p.footprint
        assert fp is not None
        return np.array([math.log(fp[0] / w), math.log(fp[1] / h)])

    def fd(self, f: Any, x: NDArray[np.float64]) -> NDArray[np.float64]:
        f0 = np.atleast_1d(f(x))
        jac = np.empty((f0.size, self.n))
        for i in range(self.n):
            xi = np.array(x, dtype=float)
            xi[i] += _GEOM_STEP
            jac[:, i] = (np.atleast_1d(f(xi)) - f0) / _GEOM_STEP
        return jac


def smooth_peak(a: Any, power: float) -> float:
    """Area-weighted p-norm of the nodal von Mises field, Pa: ``(sum A_i s_i^p / sum A_i)^(1/p)``.

    ``A_i`` is a third of the area of the triangles at node ``i`` of the analysis'
    :class:`~flexure.models._results.StressField` (plate and solid models); with p ~ 16 it
    follows the peak region but, being an integral, it changes smoothly with the
    design when the mesh is rebuilt.  Falls back to the peak without a field.
    """
    f = a.stress_field
    if f is None or f.points is None or f.triangles is None:
        return float(a.peak_von_mises)
    p, t, v = f.points, f.triangles, np.asarray(f.values, dtype=float)
    d1, d2 = p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]
    area = 0.5 * np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    node_area = np.bincount(t.ravel(), weights=np.repeat(area / 3, 3), minlength=len(p))
    top = float(v.max())
    if top <= 0:
        return top
    return top * float((node_area @ (v / top) ** power / node_area.sum()) ** (1 / power))


def _feasible(p: ComboProblem, k: float, s: float, fp: tuple[float, float], tol: float) -> bool:
    ok = abs(k / p.stiffness - 1) <= tol and s <= p.allowable_stress
    if p.footprint is not None:
        ok = ok and fp[0] <= p.footprint[0] * (1 + 1e-9) and fp[1] <= p.footprint[1] * (1 + 1e-9)
    return ok


def probe(p: ComboProblem) -> tuple[float, float] | str:
    """One FE analysis at the starting point: (k targeted, peak stress), or why it failed."""
    try:
        k, s, _, _ = _Evaluator(p).fe(np.zeros(p.n_unknowns))
    except _Abort as exc:
        return str(exc)
    return k, s


def search_combo(p: ComboProblem, tolerance: float) -> SearchOutcome:
    """Run SLSQP for one combination; return the best geometry found.

    The answer is SLSQP's end point if it meets the targets (k_t within
    ``tolerance``, stress at or below the limit, footprint), otherwise the
    smallest-footprint FE point evaluated on the way that does, otherwise the
    point closest to the stiffness target.
    """
    ev = _Evaluator(p)
    (l_lo, l_hi), (w_lo, w_hi) = p.bounds
    bounds = [(math.log(l_lo / p.start[0]), math.log(l_hi / p.start[0])),
              (math.log(w_lo / p.start[1]), math.log(w_hi / p.start[1]))]
    if p.connector is not None:
        c0, c_lo, c_hi = p.connector
        bounds.append((math.log(c_lo / c0), math.log(c_hi / c0)))
    x0 = np.array([min(max(0.0, b[0]), b[1]) for b in bounds])
    area0 = 1.0
    message = ""
    try:
        area0 = ev.area(x0)
        slender = math.log(p.start[0] / p.start[1]) - math.log(p.slenderness)
        cons: list[dict[str, Any]] = [
            {"type": "eq", "fun": lambda x: ev.fe_residuals(x)[0],
             "jac": lambda x: ev.fe_jacobian(x)[0]},
            {"type": "ineq", "fun": lambda x: ev.fe_residuals(x)[1],
             "jac": lambda x: ev.fe_jacobian(x)[1]},
            {"type": "ineq", "fun": lambda x: np.array([x[0] - x[1] + slender]),
             "jac": lambda x: np.array([[1.0, -1.0] + [0.0] * (ev.n - 2)])},
        ]
        if p.connector is not None:
            ratio = math.log(p.connector_ratio * p.start[1] / p.connector[0])
            cons.append({"type": "ineq", "fun": lambda x: np.array([x[1] - x[2] + ratio]),
                         "jac": lambda x: np.array([[0.0, 1.0, -1.0]])})
        if p.footprint is not None:
            cons.append({"type": "ineq", "fun": ev.geo_residuals,
                         "jac": lambda x: ev.fd(ev.geo_residuals, x)})
        res = minimize(lambda x: ev.area(x) / area0, x0,
                       jac=lambda x: ev.fd(lambda y: ev.area(y) / area0, x)[0],
                       method="SLSQP", bounds=bounds, constraints=cons,
                       options={"maxiter": p.max_iterations, "ftol": p.ftol})
        message = str(res.message)
        end: tuple[float, ...] | None = tuple(float(v) for v in res.x)
        ev.fe(np.array(end))
        ev.geometry(np.array(end))
    except _Abort as exc:
        message = f"search stopped: {exc}"
        end = None
    if not ev.fe_memo:
        return SearchOutcome(p, None, evaluations=0, message=message)
    tried = []
    for key, (k, s, kl, ks) in ev.fe_memo.items():
        try:
            fp = ev.geometry(np.array(key))
        except _Abort:
            continue
        tried.append((key, k, s, kl, ks, fp))
    feasible = [t for t in tried if _feasible(p, t[1], t[2], t[5], tolerance)]
    pick = None
    if end is not None:
        pick = next((t for t in feasible if t[0] == _key(np.array(end), p.key_digits)), None)
    if pick is None and feasible:
        pick = min(feasible, key=lambda t: t[5][0] * t[5][1])
        message += "; took the smallest feasible point evaluated"
    if pick is None:
        pick = min(tried, key=lambda t: abs(math.log(t[1] / p.stiffness)))
    key = pick[0]
    history = tuple((*ev.dims(np.array(t[0])), t[1], t[2]) for t in tried)
    length, width, *conn = ev.dims(np.array(key))
    q = p.resolution
    # a searched connector is snapped up (lower torsion stress)
    extra = [math.log(math.ceil(conn[0] / q - 1e-6) * q / p.connector[0])] \
        if conn and p.connector is not None else []
    # Snap to the resolution grid: L up and w down first (lower stress), then
    # the other three roundings, keeping the first that still meets the targets.
    lo_l, hi_l = math.floor(length / q + 1e-6) * q, math.ceil(length / q - 1e-6) * q
    lo_w, hi_w = math.floor(width / q + 1e-6) * q, math.ceil(width / q - 1e-6) * q
    snapped = None
    for ls, ws in ((hi_l, lo_w), (hi_l, hi_w), (lo_l, lo_w), (lo_l, hi_w)):
        x = np.array([math.log(ls / p.start[0]), math.log(ws / p.start[1]), *extra])
        try:
            ev.budget += 1  # the snapped answer may go beyond the budget
            k, s, kl, ks = ev.fe(x)
            fp = ev.geometry(x)
        except _Abort as exc:
            return SearchOutcome(p, None, evaluations=len(ev.fe_memo),
                                 message=f"{message}; snapped design failed: {exc}")
        snapped = (x, k, s, kl, ks, fp)
        if _feasible(p, k, s, fp, tolerance) or not _feasible(p, *pick[1:3], pick[5],
                                                              tolerance):
            break
    assert snapped is not None
    x, k, s, kl, ks, fp = snapped
    try:
        # A snapped point can share its memo key with an evaluated neighbour and still
        # be invalid itself (a width rounded onto 2 x the fillet radius).
        design = ev.design(x)
    except FlexureError as exc:
        return SearchOutcome(p, None, evaluations=len(ev.fe_memo),
                             message=f"{message}; snapped design invalid: {exc}")
    outline_error = ""
    try:
        outline(design)
    except FlexureError as exc:
        outline_error = str(exc)
    return SearchOutcome(p, design, stiffness=k, stiffness_linear=kl, stiffness_secant=ks,
                         peak_von_mises=s, footprint=fp, evaluations=len(ev.fe_memo),
                         message=message, outline_error=outline_error, history=history)



def evaluate(p: ComboProblem, design: PivotDesign, *, message: str = "",
             evaluations: int = 0) -> SearchOutcome:
    """The search model's outcome for one given design of ``p``'s combination.

    Raises
    ------
    FlexureError, fem.ConvergenceError
        The design or its analysis fails.
    """
    a = analyze(design, p.model, p.options)
    k = a.stiffness_secant if p.measure == "secant" else a.stiffness_linear
    _, w, h = _layout_geometry(design)
    outline_error = ""
    try:
        outline(design)
    except FlexureError as exc:
        outline_error = str(exc)
    return SearchOutcome(p, design, stiffness=k, stiffness_linear=a.stiffness_linear,
                         stiffness_secant=a.stiffness_secant, peak_von_mises=a.peak_von_mises,
                         footprint=(w, h), evaluations=evaluations + 1, message=message,
                         outline_error=outline_error)
