"""Size of a plate or solid analysis before it is built: DOF and memory.

The sheet is meshed whole, then reduced to the flexible cells (plus a ring
of pad cells) of one branch when two branches are congruent
(:func:`flexure.models._continuum.prepare_mesh`); the solve has

* plate (Crouzeix-Raviart deflection + Mini rotations): about 8.2 DOF per
  vertex of the solved part (3 per edge-ish deflection node and 2 x
  (vertex + bubble) rotations, E ≈ 3V, T ≈ 2V);
* solid (10-node tetrahedra, ``L`` layers from prisms split in 3): 3 DOF at
  each of about ``(4 + 8 L) V`` nodes.

The memory per DOF of the sparse Cholesky solve was measured on the paper's
pivot (peak RSS, ``python bench/bench_resources.py``): about 2.6 kB/DOF for
the plate and 9 kB/DOF for the solid; the figures below round them up.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from flexure import geometry
from flexure._errors import ResourceError
from flexure._resources import ResourceEstimate, check_resources
from flexure.design._layout import Layout, layout
from flexure.design._pivots import PivotDesign
from flexure.design._summary import outline
from flexure.geometry._estimate import (
    BYTES_PER_TRIANGLE,
    UNIFORM_DENSITY,
    VERTICES_PER_TRIANGLE,
)
from flexure.geometry._polyops import signed_area
from flexure.io._export import default_mesh_size, fillet_refinement
from flexure.models._options import ContinuumModelOptions, PlateModelOptions, SolidModelOptions
from flexure.models._symmetry import mirror_normal

__all__ = ["check_model_resources", "estimate_resources"]

PLATE_DOF_PER_VERTEX = 8.2
SOLID_NODES_PER_VERTEX = (4.0, 8.0)  # (a, b): nodes ≈ (a + b L) V
PLATE_BYTES_PER_DOF = 4_000
SOLID_BYTES_PER_DOF = 12_000
BASE_BYTES = 400 * 2**20  # the interpreter with numpy, scipy, scikit-fem loaded


def estimate_resources(design: PivotDesign, options: ContinuumModelOptions, *,
                       lay: Layout | None = None, sheet: geometry.Outline | None = None,
                       bound: bool = False) -> ResourceEstimate:
    """Expected mesh size, DOF and memory of a plate or solid analysis, without meshing.

    Parameters
    ----------
    design : PivotDesign
    options : PlateModelOptions or SolidModelOptions
    lay, sheet : Layout, geometry.Outline, optional
        The design's layout and outline, if already built (they are, by ``prepare_mesh``).
    bound : bool
        From the mesh's upper bound (:func:`geometry.mesh_bound`) instead of its
        estimate: every figure is then at least the estimate's.

    Returns
    -------
    ResourceEstimate
        Within a factor of about 1.5 (tests/flexure/test_resources.py compares it with
        the meshes and models built).
    """
    h = default_mesh_size(design) if options.mesh_size is None else float(options.mesh_size)
    arc_edge, arc_radius = fillet_refinement(design, h, options.fillet_mesh_size,
                                             options.refine_fillets)
    lay = layout(design) if lay is None else lay
    out = outline(design, lay=lay) if sheet is None else sheet
    est = (geometry.mesh_bound if bound else geometry.estimate_mesh)(
        out, h, arc_edge=arc_edge, arc_radius_max=arc_radius)
    pads = sum(abs(signed_area(np.asarray(p))) for polys in lay.regions.values() for p in polys)
    c = math.sqrt(3.0) / 4.0
    flexible = max(0.05 * est.triangles, est.triangles - UNIFORM_DENSITY * pads / (c * h * h))
    copies = 1 if mirror_normal(design) is None else 2
    vertices = VERTICES_PER_TRIANGLE * flexible / copies
    if isinstance(options, SolidModelOptions):
        a, b = SOLID_NODES_PER_VERTEX
        dof = 3.0 * (a + b * options.layers) * vertices
        per_dof, what = SOLID_BYTES_PER_DOF, "solid model"
    elif isinstance(options, PlateModelOptions):
        dof = PLATE_DOF_PER_VERTEX * vertices
        per_dof, what = PLATE_BYTES_PER_DOF, "plate model"
    else:  # pragma: no cover - the two continuum models
        raise TypeError(options)
    memory = BASE_BYTES + BYTES_PER_TRIANGLE * est.triangles + per_dof * dof
    return ResourceEstimate(what=what, elements=est.triangles, dof=math.ceil(dof),
                            memory=math.ceil(memory))


def check_model_resources(design: PivotDesign, options: ContinuumModelOptions, *,
                          lay: Layout | None = None, sheet: geometry.Outline | None = None
                          ) -> None:
    """Refuse (:class:`flexure.ResourceError`) an analysis that would not fit.

    The limit is ``options.max_dof`` when set, else the available memory.  An analysis
    whose upper bound (``estimate_resources(bound=True)``, every figure at least the
    estimate's) is within the limit passes without the estimate.
    """
    def estimate(bound: bool) -> ResourceEstimate:
        try:
            return _cached_estimate(design, options, bound)
        except TypeError:  # unhashable options: no cache
            return estimate_resources(design, options, lay=lay, sheet=sheet, bound=bound)

    try:
        check_resources(estimate(True), options.max_dof)
    except ResourceError:  # the bound is not enough: the estimate decides
        check_resources(estimate(False), options.max_dof)


@functools.lru_cache(maxsize=16)
def _cached_estimate(design: PivotDesign, options: ContinuumModelOptions, bound: bool
                     ) -> ResourceEstimate:
    return estimate_resources(design, options, bound=bound)
