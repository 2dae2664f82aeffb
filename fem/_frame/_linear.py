"""Linear static analysis of beam networks."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flexure.fem._frame._assembly import System
from flexure.fem._frame._elements import to_global
from flexure.fem._frame._model import FrameLoadCase, FrameModel

__all__ = ["FrameResult", "solve_frame"]

_F = NDArray[np.float64]


def global_element_stiffness(model: FrameModel) -> _F:
    """(m, 12, 12) linear element stiffness matrices in global axes (cached per model)."""
    if "k_global" not in model._cache:
        model._cache["k_global"] = to_global(model.props["K12"], model.frames)
    out: _F = model._cache["k_global"]
    return out


@dataclass(frozen=True, eq=False)
class FrameResult:
    """Result of :func:`solve_frame`.

    Attributes
    ----------
    displacements : (n, 6) float, m and rad
        Nodal translations and small rotations in global axes (slaves included).
    reactions : (n, 6) float, N and N m
        Support reactions at fixed DOFs (zero elsewhere and at slave nodes; reactions of
        slaves' supports are carried by their masters).
    strain_energy : float, J
    """

    displacements: _F
    reactions: _F
    strain_energy: float


def solve_frame(model: FrameModel, loads: FrameLoadCase) -> FrameResult:
    """Solve ``K u = F + R`` with supports and prescribed (nonzero) displacements/rotations.

    Parameters
    ----------
    model : FrameModel
    loads : FrameLoadCase

    Returns
    -------
    FrameResult

    Raises
    ------
    ModelError
        Singular stiffness (mechanism, missing supports) or inconsistent inputs.
    """
    sys = System(model, loads)
    ke = global_element_stiffness(model).copy()
    sys.transform_elements(ke, None, sys.r0)
    data = sys.assemble_matrix(ke)
    f = sys.reduce_nodal(loads.forces, sys.r0)
    u = np.zeros(sys.ndof)
    u[sys.fixed] = sys.values[sys.fixed]
    if sys.free_idx.size:
        rhs = f[sys.free] - sys.matrix(data, "fp") @ u[sys.fixed]
        u[sys.free] = sys.solver.solve(data, rhs)
    ku = sys.matrix(data) @ u
    reac = ku - f
    reac[sys.free] = 0.0
    return FrameResult(
        displacements=sys.expand_linear(u),
        reactions=sys.to_nodal(reac),
        strain_energy=0.5 * float(u @ ku),
    )
