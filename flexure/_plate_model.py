"""Reissner-Mindlin plate model of a pivot (Arnold-Falk triangles, :func:`fem.solve_plate`).

The sheet's mid-plane is meshed with triangles (pads tagged), the base pads clamped and
the output pad turned rigidly about the x axis; the reaction torque of a unit rotation
is the linear k_t.  Plate theory is linear here: the torque-angle curve is the straight
line ``k_t theta`` and the surface stresses scale with the angle (``details["curve"]``
says so).  Reissner-Mindlin rather than Kirchhoff theory because the beams are only
b/t = 2.6 wide: Kirchhoff's torsion constant b t^3 / 3 is 30 % above Saint-Venant's,
Reissner-Mindlin's (kappa = 5/6) 0.5 % below (see ``fem._continuum._plate``).
See :mod:`flexure._continuum_common` for the mesh reduction (pads out of the unknowns,
one of two mirror branches solved).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

import fem
from flexure._analysis import AnalysisOptions
from flexure._continuum_common import (
    attach_fields,
    fem_material,
    free_cell_average,
    prepare_mesh,
    safety_factors,
    stress_picture,
)
from flexure._designs import PivotDesign
from flexure._errors import DesignError
from flexure._results import PivotAnalysis, StrokeCurve
from flexure._validate import check_length

__all__ = ["PlateModelOptions", "analyze_plate"]


@dataclass(frozen=True)
class PlateModelOptions:
    """Discretisation of the plate model.

    Parameters
    ----------
    mesh_size : float or None, m
        Largest triangle edge (default: a quarter of the narrowest beam or gap).
    refine_fillets : bool
        Grade the mesh from ``fillet_mesh_size`` on the fillets (growing by 0.25
        per unit distance) to ``mesh_size``: the peak stress sits there (on the
        paper's pivot a uniform 25 um mesh gives 647 MPa, the graded one 782 MPa
        with 113k DOF, a uniform 5 um one 782 MPa with 699k).  Default True.
    fillet_mesh_size : float or None, m
        Triangle edge on the fillets.  Default: fillet_radius / 4 at the default
        mesh size, in proportion for other mesh sizes
        (:func:`flexure._export.default_fillet_mesh_size`).
    shear_correction : float
        Reissner-Mindlin shear correction factor kappa (5/6; very large -> Kirchhoff).
    symmetry : bool
        Solve one of two congruent mirror branches only (checked; k_t doubled).
    solver : fem.SolverOptions
        Sparse linear solver.
    """

    mesh_size: float | None = None
    refine_fillets: bool = True
    fillet_mesh_size: float | None = None
    shear_correction: float = 5.0 / 6.0
    symmetry: bool = True
    solver: fem.SolverOptions = field(default_factory=fem.SolverOptions)

    def __post_init__(self) -> None:
        for name in ("mesh_size", "fillet_mesh_size"):
            if getattr(self, name) is not None:
                check_length(name, getattr(self, name))
        if not (np.isfinite(self.shear_correction) and self.shear_correction > 0):
            raise DesignError(f"shear_correction = {self.shear_correction!r} must be > 0",
                              field="shear_correction")


def analyze_plate(design: PivotDesign, options: AnalysisOptions | None = None,
                  model_options: PlateModelOptions | None = None) -> PivotAnalysis:
    """Analyse a pivot with the linear Reissner-Mindlin plate model.

    Parameters
    ----------
    design : PivotDesign
    options : AnalysisOptions, optional
        ``max_rotation`` and ``n_steps`` set the (linear) curve; drift and modes are not
        computed by this model.
    model_options : PlateModelOptions, optional

    Returns
    -------
    PivotAnalysis
        ``model = "plate"``; ``curve`` linear; the :class:`fem.PlateResult` of a unit
        rotation is kept for :func:`flexure.write_fields`.
    """
    opt = options or AnalysisOptions()
    mopt = model_options or PlateModelOptions()
    t0 = time.perf_counter()
    pm = prepare_mesh(design, mopt.mesh_size, symmetry=mopt.symmetry,
                      fillet_mesh_size=mopt.fillet_mesh_size,
                      refine_fillets=mopt.refine_fillets)
    t_mesh = time.perf_counter() - t0
    tri = pm.tri
    res = fem.solve_plate(
        (tri.points, tri.triangles), design.thickness, fem_material(design),
        cell_tags=tri.cell_tags, clamped_regions=pm.clamped_tags,
        driven=fem.RigidRotation(pm.driven_tag, (0.0, 0.0), (1.0, 0.0), 1.0),
        options=fem.PlateOptions(shear_correction=mopt.shear_correction, solver=mopt.solver),
    )
    k_lin = pm.copies * float(res.stiffness)
    # Surface von Mises of a unit rotation, averaged over the flexible triangles only.
    fix = free_cell_average(tri.triangles, tri.areas, pm.is_pad, len(tri.points))
    vm_unit = np.maximum(res.von_mises_top, res.von_mises_bottom) * fix
    i_peak = int(np.argmax(vm_unit))
    top = res.von_mises_top[i_peak] >= res.von_mises_bottom[i_peak]
    z = design.thickness / 2 * (1 if top else -1)
    peak_location = np.array([*tri.points[i_peak], z])
    theta = opt.max_rotation
    angles = np.linspace(0.0, theta, opt.n_steps + 1)
    peak_per_rad = float(vm_unit[i_peak])
    peak = peak_per_rad * theta
    curve = StrokeCurve(
        angles=angles, torques=k_lin * angles,
        tangent_stiffness=np.full(angles.shape, k_lin),
        secant_stiffness=np.full(angles.shape, k_lin),
        peak_von_mises=peak_per_rad * angles,
        strain_energy=0.5 * k_lin * angles**2,
    )
    ys, fs = safety_factors(design, peak)
    ndof = int(res.ndof)
    details: dict[str, object] = {
        "curve": "linear (plate theory, small rotations): T = k_t theta, stress ~ theta",
        "mesh": {
            "n_nodes": len(tri.points), "n_elements": len(tri.triangles),
            "element": "Arnold-Falk Reissner-Mindlin triangle (CR deflection, Mini rotations)",
            "mesh_size_m": pm.mesh_size, "dof": ndof,
            "symmetry_copies": pm.copies, **pm.notes,
        },
        "shear_correction": mopt.shear_correction,
        "stress_per_rad_linear_Pa": peak_per_rad,
        "peak_shear_stress_per_rad_Pa": float(np.max(res.shear_stress_max * fix)),
        "solver": dict(res.solver_info),
        "mesh_time_s": t_mesh,
        "wall_time_s": time.perf_counter() - t0,
        "fields_angle_rad": 1.0,
    }
    return attach_fields(PivotAnalysis(
        design=design, model="plate", max_rotation=theta, stiffness_linear=k_lin,
        curve=curve, peak_von_mises=peak, peak_location=peak_location, peak_angle=theta,
        yield_safety_factor=ys, fatigue_safety_factor=fs,
        stress_field=stress_picture(pm, vm_unit * theta, theta),
        details=details,
    ), res)
