"""Quadratic 3D solid model of a pivot (TetP2, :func:`fem.solve_solid` / ``_nonlinear``).

The sheet mesh of :mod:`flexure.models._continuum` (flexible cells, one ring of pad
cells, one of two mirror branches) is extruded to ``layers`` layers of linear
tetrahedra through the thickness (uniform, or graded toward both surfaces by
``layer_grading``) and solved with 10-node quadratic tetrahedra (linear
tets lock in the bending of 38 um sheet, ``fe-performance-notes.md``).  Base pads
clamped, output pad turned rigidly about the x axis:

* linear k_t: the reaction torque of the linearised rotation divided by the angle;
* curve: geometrically nonlinear total-Lagrangian St Venant-Kirchhoff path to
  ``max_rotation`` in ``n_steps`` equal increments (Newton halves an increment that
  fails, so the curve may hold extra points), or the linear line if
  ``nonlinear=False``.  ``fem.solve_solid_nonlinear`` recovers the stress at every
  converged angle (``stress_path``): the curve's ``peak_von_mises`` is the path's
  (``details["curve"]``); the tangent stiffness is the finite-difference derivative of
  the torque (``numpy.gradient``), the strain energy the trapezoidal integral of
  ``T dtheta`` (T is the work conjugate of the drive angle).
"""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import NDArray

from flexure import fem, geometry
from flexure._progress import Progress, notify
from flexure.design._pivots import PivotDesign
from flexure.models._continuum import (
    PivotMesh,
    attach_fields,
    fem_material,
    free_cell_average,
    prepare_mesh,
    safety_factors,
    stress_picture,
)
from flexure.models._options import AnalysisOptions, SolidModelOptions
from flexure.models._results import PivotAnalysis, StrokeCurve

__all__ = ["analyze_solid"]


def _vertex_max(values: NDArray[np.float64], n2d: int, layers: int) -> NDArray[np.float64]:
    """Largest value over each through-thickness column of mesh vertices, (n2d,)."""
    return np.asarray(values[: n2d * (layers + 1)].reshape(layers + 1, n2d).max(axis=0))


def _tet_volumes(points: NDArray[np.float64], cells: NDArray[np.int64]) -> NDArray[np.float64]:
    p = points[cells[:, :4]]
    a, b, c = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]
    return np.abs(np.einsum("ei,ei->e", np.cross(a, b), c)) / 6.0


def build_solid(design: PivotDesign, pm: PivotMesh, layers: int, angle: float,
                solver: fem.SolverOptions | None = None, layer_grading: float = 1.0
                ) -> tuple[fem.SolidModel, geometry.TetMesh]:
    """The fem solid model of a prepared pivot mesh, output pad driven to ``angle`` (rad).

    ``layers`` layers through the thickness, graded by ``layer_grading`` (thickest /
    thinnest, :func:`geometry.layer_levels`).

    Returns
    -------
    model : fem.SolidModel
    tet : geometry.TetMesh
        The linear tetrahedra (vertex ``k n + i`` is sheet vertex ``i`` at level ``k``).
    """
    tet = geometry.extrude_mesh(pm.tri, design.thickness, layers=layers,
                                grading=layer_grading)
    model = fem.SolidModel(
        (tet.points, tet.tets), fem_material(design), cell_tags=tet.cell_tags,
        clamped_regions=pm.clamped_tags,
        driven=fem.RigidRotation(pm.driven_tag, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), angle),
        options=fem.SolidOptions(solver=solver or fem.SolverOptions()),
    )
    return model, tet


def analyze_solid(design: PivotDesign, options: AnalysisOptions | None = None,
                  model_options: SolidModelOptions | None = None, *,
                  progress: Progress | None = None) -> PivotAnalysis:
    """Analyse a pivot with the quadratic-tetrahedron solid model.

    Parameters
    ----------
    design : PivotDesign
    options : AnalysisOptions, optional
        ``max_rotation`` and ``n_steps``; drift and modes are not computed here.
    model_options : SolidModelOptions, optional
    progress : Progress, optional
        Stage ``"solid model"`` (mesh, linear solve), then with ``nonlinear`` the
        stage ``"solid model: nonlinear path, % of <angle> deg"`` counting the converged
        per cent of the angle, called again after every Newton iteration.

    Returns
    -------
    PivotAnalysis
        ``model = "solid"``; the fem result at the largest angle (nonlinear, or the
        linear one) is kept for :func:`flexure.write_fields`.

    Raises
    ------
    fem.ConvergenceError
        The nonlinear path did not converge.
    """
    opt = options or AnalysisOptions()
    mopt = model_options or SolidModelOptions()
    t0 = time.perf_counter()
    theta = opt.max_rotation
    stage = "solid model"
    notify(progress, stage, 0, 2)
    pm = prepare_mesh(design, mopt.mesh_size, symmetry=mopt.symmetry,
                      fillet_mesh_size=mopt.fillet_mesh_size,
                      refine_fillets=mopt.refine_fillets, resources=mopt)
    model, tet = build_solid(design, pm, mopt.layers, theta, mopt.solver,
                             layer_grading=mopt.layer_grading)
    t_build = time.perf_counter() - t0
    notify(progress, stage, 1, 2)
    lin = fem.solve_solid(model)
    t_lin = time.perf_counter() - t0 - t_build
    notify(progress, stage, 2, 2)
    copies = pm.copies
    k_lin = copies * float(lin.stiffness)
    is_pad = tet.cell_tags != 0
    cells = np.asarray(lin.cells)
    fix = free_cell_average(cells, _tet_volumes(lin.points, cells), is_pad, len(lin.points))
    n2d = len(pm.tri.points)
    details: dict[str, object] = {
        "mesh": {
            "n_nodes": len(lin.points), "n_elements": len(cells),
            "element": "TetP2 (10-node quadratic tetrahedron)", "layers": mopt.layers,
            "layer_grading": mopt.layer_grading,
            "layer_levels_m": [float(z) for z in geometry.layer_levels(
                design.thickness, mopt.layers, mopt.layer_grading)],
            "mesh_size_m": pm.mesh_size, "dof": int(lin.ndof),
            "free_dof": int(model.free_dofs.size), "symmetry_copies": copies, **pm.notes,
        },
        "stress_per_rad_linear_Pa": float(np.max(lin.von_mises * fix)) / theta,
        "solver": dict(lin.solver_info),
        "build_time_s": t_build,
        "linear_time_s": t_lin,
    }
    if mopt.nonlinear:
        step = theta / opt.n_steps
        nl_opts = mopt.newton or fem.NonlinearOptions(
            initial_step=step, max_step=step, min_step=min(step, np.deg2rad(1e-3)))
        path_stage = f"solid model: nonlinear path, % of {np.rad2deg(theta):.4g} deg"
        notify(progress, path_stage, 0, 100)

        def on_step(fraction: float, _iterations: int) -> None:
            notify(progress, path_stage, int(100 * fraction), 100)

        nl = fem.solve_solid_nonlinear(model, nonlinear_options=nl_opts, stress_path=True,
                                       progress=None if progress is None else on_step)
        angles = np.asarray(nl.angles, dtype=float)
        torques = copies * np.asarray(nl.torques, dtype=float)
        vm = np.asarray(nl.von_mises) * fix
        final: object = nl
        tangent = np.gradient(torques, angles) if len(angles) > 2 else \
            np.full(angles.shape, k_lin)
        tangent[0] = k_lin
        assert nl.von_mises_path is not None
        peaks = np.max(np.asarray(nl.von_mises_path) * fix, axis=1)
        energy = np.concatenate(
            [[0.0], np.cumsum(0.5 * (torques[1:] + torques[:-1]) * np.diff(angles))])
        details.update(
            curve="geometrically nonlinear (total Lagrangian, St Venant-Kirchhoff); stress "
                  "recovered at every converged angle, tangent by finite differences of "
                  "the torque",
            newton_iterations=int(np.sum(nl.iterations)),
            nonlinear_time_s=time.perf_counter() - t0 - t_build - t_lin,
        )
    else:
        angles = np.linspace(0.0, theta, opt.n_steps + 1)
        torques = k_lin * angles
        vm = np.asarray(lin.von_mises) * fix
        final = lin
        tangent = np.full(angles.shape, k_lin)
        peaks = float(np.max(vm)) * angles / theta
        energy = 0.5 * k_lin * angles**2
        details["curve"] = "linear (small rotations): T = k_t theta, stress ~ theta"
    i_peak = int(np.argmax(vm))
    peak = float(vm[i_peak])
    peaks[-1] = peak
    secant = np.concatenate([[k_lin], torques[1:] / angles[1:]])
    curve = StrokeCurve(angles=angles, torques=torques, tangent_stiffness=tangent,
                        secant_stiffness=secant, peak_von_mises=peaks, strain_energy=energy)
    ys, fs = safety_factors(design, peak)
    details["wall_time_s"] = time.perf_counter() - t0
    details["fields_angle_rad"] = theta
    picture = stress_picture(pm, _vertex_max(vm, n2d, mopt.layers), theta)
    return attach_fields(PivotAnalysis(
        design=design, model="solid", max_rotation=theta, stiffness_linear=k_lin,
        curve=curve, peak_von_mises=peak, peak_location=np.array(lin.points[i_peak]),
        peak_angle=theta, yield_safety_factor=ys, fatigue_safety_factor=fs,
        nonlinear=mopt.nonlinear, stress_field=picture, details=details,
    ), final, mesh=pm, von_mises=vm, node_factor=fix, cell_tags=np.asarray(tet.cell_tags))
