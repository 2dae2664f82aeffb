"""Options of the analyses: what to compute along the stroke, and each model's discretisation.

:class:`AnalysisOptions` is shared by all models; the model is chosen by the type of
its options (:data:`flexure.models.ModelOptions`): :class:`BeamModelOptions`,
:class:`PlateModelOptions` or :class:`SolidModelOptions`, the last two on the shared
base :class:`ContinuumModelOptions`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from flexure import fem
from flexure._errors import DesignError
from flexure._validate import check_layers, check_length

__all__ = ["AnalysisOptions", "BeamModelOptions", "ContinuumModelOptions", "ModelOptions",
           "PlateModelOptions", "SolidModelOptions"]


@dataclass(frozen=True)
class AnalysisOptions:
    """What to compute along the stroke (shared by all models).

    Parameters
    ----------
    max_rotation : float, rad
        Largest rotation of the output pad (default 60 deg).
    n_steps : int
        Equal rotation steps of the nonlinear path (>= 1).
    resonant_mass : float, kg
        Point mass m_r on the output pad for the modes (paper: 2 mg).
    resonant_arm : float, m
        Its distance L from the axis (paper: 2.5 mm); also the arm that makes
        translational stiffnesses comparable with k_t in the parasitic ratios.
    n_modes : int
        Natural frequencies to compute (0 to skip).
    drift : bool
        Also run the pure-torque path (axis drift, pure-torque stiffness).
    stress_stations : int
        Stress-recovery stations per element (>= 2; ends included).
    newton : fem.FrameNewtonOptions
        Tolerances and step cutting of the nonlinear beam solver.
    """

    max_rotation: float = math.radians(60.0)
    n_steps: int = 12
    resonant_mass: float = 2e-6
    resonant_arm: float = 2.5e-3
    n_modes: int = 6
    drift: bool = True
    stress_stations: int = 3
    newton: fem.FrameNewtonOptions = field(default_factory=fem.FrameNewtonOptions)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.max_rotation) and 0 < self.max_rotation <= 2 * math.pi):
            raise DesignError(
                f"max_rotation = {math.degrees(self.max_rotation):.6g} deg is outside "
                "(0, 360] deg", field="max_rotation")
        for name, lo, hi in (("n_steps", 1, 10000), ("n_modes", 0, 100),
                             ("stress_stations", 2, 100)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
                raise DesignError(f"{name} = {v!r} must be an integer in [{lo}, {hi}]",
                                  field=name)
        for name in ("resonant_mass", "resonant_arm"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise DesignError(f"{name} = {v!r} must be finite and > 0", field=name)


@dataclass(frozen=True)
class BeamModelOptions:
    """Discretisation of the beam network.

    Parameters
    ----------
    elements_per_beam : int
        Frame elements along each beam (>= 1).  Cubic (Hermite) elements are
        exact for the linear problem with end loads; the co-rotational
        nonlinear solution converges as the rotation per element shrinks.
    elements_per_connector : int
        Frame elements along each connector's flexible length.
    rigid_connectors : bool
        Take connectors as rigid (for comparison; default flexible).
    shear_deformation : bool
        Timoshenko (shear-flexible) bending instead of Euler-Bernoulli.
    """

    elements_per_beam: int = 8
    elements_per_connector: int = 2
    rigid_connectors: bool = False
    shear_deformation: bool = False

    def __post_init__(self) -> None:
        for name in ("elements_per_beam", "elements_per_connector"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= 1000:
                raise DesignError(f"{name} = {value!r} must be an integer in [1, 1000]",
                                  field=name)


@dataclass(frozen=True)
class ContinuumModelOptions:
    """What the plate and solid models share: the in-plane mesh and its fillet grading.

    Parameters
    ----------
    mesh_size : float or None, m
        Largest in-plane element edge (default: a quarter of the narrowest beam or gap).
    refine_fillets : bool
        Grade the mesh from ``fillet_mesh_size`` on the fillets to ``mesh_size``
        (the subclasses set the default).
    fillet_mesh_size : float or None, m
        Element edge on the fillets (default fillet_radius / 4 at the default mesh
        size, in proportion for other mesh sizes,
        :func:`flexure.io._export.default_fillet_mesh_size`).
    max_dof : int or None
        Refuse (before meshing) an analysis expected to have more unknowns
        (:func:`flexure.models.estimate_resources`); None: refuse what would not
        fit in the available memory.
    """

    mesh_size: float | None = None
    refine_fillets: bool = False
    fillet_mesh_size: float | None = None
    max_dof: int | None = None

    def __post_init__(self) -> None:
        for name in ("mesh_size", "fillet_mesh_size"):
            if getattr(self, name) is not None:
                check_length(name, getattr(self, name))
        m = self.max_dof
        if m is not None and (isinstance(m, bool) or not isinstance(m, int) or m < 1):
            raise DesignError(f"max_dof = {m!r} must be an integer >= 1", field="max_dof")


@dataclass(frozen=True)
class PlateModelOptions(ContinuumModelOptions):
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
        (:func:`flexure.io._export.default_fillet_mesh_size`).
    shear_correction : float
        Reissner-Mindlin shear correction factor kappa (5/6; very large -> Kirchhoff).
    symmetry : bool
        Solve one of two congruent mirror branches only (checked; k_t doubled).
    solver : fem.SolverOptions
        Sparse linear solver.
    """

    refine_fillets: bool = True
    shear_correction: float = 5.0 / 6.0
    symmetry: bool = True
    solver: fem.SolverOptions = field(default_factory=fem.SolverOptions)

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (np.isfinite(self.shear_correction) and self.shear_correction > 0):
            raise DesignError(f"shear_correction = {self.shear_correction!r} must be > 0",
                              field="shear_correction")


@dataclass(frozen=True)
class SolidModelOptions(ContinuumModelOptions):
    """Discretisation and path of the 3D solid model.

    Parameters
    ----------
    mesh_size : float or None, m
        Largest in-plane element edge (default: a quarter of the narrowest beam or gap).
    refine_fillets : bool
        Grade the in-plane mesh from ``fillet_mesh_size`` on the fillets to
        ``mesh_size`` as the plate model does.  Default False: the refined solid
        costs ~4x the elements (10x the time on the nonlinear path to 60 deg of
        the paper's pivot), and k_t and T(theta) hardly need it (the plate model's
        k_t moves by 0.12 % with it); turn it on for the peak stress at the fillets.
    fillet_mesh_size : float or None, m
        In-plane edge on the fillets with ``refine_fillets`` (default
        fillet_radius / 4 at the default mesh size, in proportion for others).
    layers : int
        Layers of tetrahedra through the thickness, in [1, 16] (quadratic elements, so
        1-2 resolve plain bending, 2 is the default; the 3D stress at a fillet whose
        radius is comparable to the thickness needs more).
    layer_grading : float
        Ratio of the thickest layer (at the mid-plane) to the thinnest (at both
        surfaces, where the peak bending stress sits), in [1, 100]: the layers grow
        geometrically from each surface toward the mid-plane, symmetric about it
        (:func:`flexure.geometry.layer_levels`).  1 (default): uniform layers; must be
        1 with ``layers`` <= 2.
    nonlinear : bool
        Geometrically nonlinear path to ``max_rotation`` (else the linear line).
    symmetry : bool
        Solve one of two congruent mirror branches only (checked; torques doubled).
    solver : fem.SolverOptions
        Sparse linear solver (also in every Newton iteration).
    newton : fem.NonlinearOptions or None
        Newton controls; None: ``n_steps`` equal increments (initial and largest step
        ``max_rotation / n_steps``; fem halves a failing increment and grows it back
        by 1.5 after quick convergence) and fem's tolerances.
    """

    refine_fillets: bool = False
    layers: int = 2
    layer_grading: float = 1.0
    nonlinear: bool = True
    symmetry: bool = True
    solver: fem.SolverOptions = field(default_factory=fem.SolverOptions)
    newton: fem.NonlinearOptions | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        check_layers(self.layers, self.layer_grading)


#: The model is chosen by the type of its options.
ModelOptions = BeamModelOptions | PlateModelOptions | SolidModelOptions
