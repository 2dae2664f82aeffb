"""Mesh-convergence study of the plate and solid models (above the dispatcher).

:func:`convergence` analyses a design on a sequence of meshes and extrapolates
k_t and the peak stress (:func:`fem.richardson`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from flexure import fem
from flexure._errors import DesignError
from flexure._progress import Progress, notify
from flexure.design._pivots import PivotDesign
from flexure.io._export import default_mesh_size
from flexure.models._dispatch import analyze
from flexure.models._options import AnalysisOptions, PlateModelOptions, SolidModelOptions

__all__ = ["MeshConvergence", "convergence"]


@dataclass(frozen=True, eq=False)
class MeshConvergence:
    """Linear k_t and peak stress at successive mesh refinements, Richardson-extrapolated.

    Attributes
    ----------
    model : str
        ``"plate"`` or ``"solid"``.
    sizes : (k,) float, m
        Mesh sizes, coarsest first.
    stiffness : (k,) float, N*m/rad
        Linear k_t at each size.
    peak_von_mises : (k,) float, Pa
        Peak von Mises of the linear solution at ``max_rotation`` (scaled from the unit
        rotation), at each size.
    dof : (k,) int
        Unknowns of the solved mesh at each size.
    wall_time : (k,) float, s
    stiffness_converged : float, N*m/rad
        Richardson estimate of the converged k_t.
    stiffness_error : float
        Relative discretisation error of the finest k_t, ``(k_finest - k_inf) / k_inf``.
    stiffness_order : float
        Observed (or assumed) order of convergence of k_t in h.
    stress_converged, stress_error, stress_order : float
        The same for the peak stress (nan if its sequence does not allow an estimate).
    richardson : fem.RichardsonResult
        The full estimate of k_t (:func:`fem.richardson`).
    stress_richardson : fem.RichardsonResult or None
        The same for the peak stress (None when the sequence oscillates).  The stress
        a verdict is judged by is :func:`flexure.models._stress.stress_from_convergence`
        (observed order, uncertainty band), not this.
    peak_locations : (k, 3) float, m, or None
        Where the peak von Mises is at each size.
    """

    model: str
    sizes: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    peak_von_mises: NDArray[np.float64]
    dof: NDArray[np.int64]
    wall_time: NDArray[np.float64]
    stiffness_converged: float
    stiffness_error: float
    stiffness_order: float
    stress_converged: float
    stress_error: float
    stress_order: float
    richardson: fem.RichardsonResult
    stress_richardson: fem.RichardsonResult | None
    peak_locations: NDArray[np.float64] | None = None

    @property
    def stiffness_uncertainty(self) -> fem.DiscretisationUncertainty:
        """k_t's converged value and band from the *observed* order (three finest sizes).

        :func:`fem.discretisation_uncertainty` with formal order 2 (the energy, hence
        k_t, of the plate's linear fields converges as h^2; the solid's quadratic ones
        at least as fast, so the wide band of a non-asymptotic sequence errs on the safe
        side).  :attr:`stiffness_converged` is the order-``order`` Richardson value."""
        return fem.discretisation_uncertainty(self.sizes, self.stiffness, formal_order=2.0)


def _linear_only(model_options: PlateModelOptions | SolidModelOptions
                 ) -> PlateModelOptions | SolidModelOptions:
    if isinstance(model_options, SolidModelOptions):
        return replace(model_options, nonlinear=False)
    return model_options


def _scaled(base: PlateModelOptions | SolidModelOptions, design: PivotDesign,
            h: float) -> PlateModelOptions | SolidModelOptions:
    """``base`` at mesh size ``h``, an explicit fillet size scaled in proportion."""
    if base.fillet_mesh_size is None:
        return replace(base, mesh_size=h)
    h0 = default_mesh_size(design) if base.mesh_size is None else base.mesh_size
    return replace(base, mesh_size=h, fillet_mesh_size=base.fillet_mesh_size * h / h0)


def convergence(design: PivotDesign, model_options: PlateModelOptions | SolidModelOptions,
                sizes: Sequence[float], options: AnalysisOptions | None = None, *,
                order: float | None = None,
                progress: Progress | None = None) -> MeshConvergence:
    """Mesh-convergence study of the linear plate or solid model of a pivot.

    Runs the model's *linear* analysis (the solid with ``nonlinear=False``) at each mesh
    size and extrapolates k_t and the peak stress with :func:`fem.richardson`
    (``f(h) = f_inf + C h^p``; observed order from the three finest sizes, or ``order``).

    Parameters
    ----------
    design : PivotDesign
    model_options : PlateModelOptions or SolidModelOptions
        Everything but ``mesh_size``, which is replaced by each of ``sizes`` (the
        fillet element size follows in proportion).
    sizes : sequence of float, m
        At least 2 mesh sizes (3 for an observed order), distinct.
    options : AnalysisOptions, optional
        ``max_rotation`` scales the peak stress.
    order : float, optional
        Assumed order of convergence (needed with 2 sizes; with 3 or more the observed
        order of the three finest is used unless given).  Raises
        :class:`fem.ConvergenceError` if k_t does not converge monotonically and no
        order is given.
    progress : Progress, optional
        Stage ``"<model> mesh convergence"``, counting the meshes solved.

    Returns
    -------
    MeshConvergence
    """
    import time

    hs = np.array(sorted((float(s) for s in sizes), reverse=True))
    if hs.size < 2:
        raise DesignError("convergence needs at least two mesh sizes", field="sizes")
    base = _linear_only(model_options)
    k, s, dof, wall, loc = [], [], [], [], []
    model = ""
    stage = f"{'solid' if isinstance(base, SolidModelOptions) else 'plate'} mesh convergence"
    for i, h in enumerate(hs):
        notify(progress, stage, i, hs.size)
        t0 = time.perf_counter()
        a = analyze(design, _scaled(base, design, float(h)), options)
        wall.append(time.perf_counter() - t0)
        model = a.model
        k.append(a.stiffness_linear)
        s.append(a.peak_von_mises)
        loc.append(np.asarray(a.peak_location, dtype=float))
        dof.append(int(a.details["mesh"]["dof"]))
    notify(progress, stage, hs.size, hs.size)
    if hs.size == 2 and order is None:
        raise DesignError("two mesh sizes need an assumed order", field="order")
    rich_k = fem.richardson(hs, k, order=order)
    try:
        rich_s: fem.RichardsonResult | None = fem.richardson(hs, s, order=order)
    except fem.ConvergenceError:  # oscillating peak stress: no estimate
        rich_s = None
    nan = float("nan")
    return MeshConvergence(
        model=model, sizes=hs, stiffness=np.array(k), peak_von_mises=np.array(s),
        dof=np.array(dof, dtype=np.int64), wall_time=np.array(wall),
        stiffness_converged=float(rich_k.value[0]),
        stiffness_error=float(rich_k.relative_error[0]),
        stiffness_order=float(rich_k.order[0]),
        stress_converged=float(rich_s.value[0]) if rich_s else nan,
        stress_error=float(rich_s.relative_error[0]) if rich_s else nan,
        stress_order=float(rich_s.order[0]) if rich_s else nan,
        richardson=rich_k, stress_richardson=rich_s, peak_locations=np.array(loc),
    )

