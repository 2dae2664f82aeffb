"""Shared helpers: material, rigid rotations, regions, nodal averaging of element fields."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from skfem import CellBasis, Mesh
from skfem.element import Element

from flexure.fem._errors import ModelError

__all__ = ["IsotropicMaterial", "RigidRotation", "rotation_matrix"]


@dataclass(frozen=True)
class IsotropicMaterial:
    """Linear isotropic elastic material.

    Attributes
    ----------
    E : float
        Young's modulus, Pa.
    nu : float
        Poisson's ratio, dimensionless, in (-1, 0.5).
    """

    E: float = 193e9
    nu: float = 0.3

    def __post_init__(self) -> None:
        if not (self.E > 0 and -1.0 < self.nu < 0.5):
            raise ModelError(f"invalid material E={self.E}, nu={self.nu}")

    @property
    def lame(self) -> tuple[float, float]:
        """Lamé parameters (lambda, mu), Pa."""
        lam = self.E * self.nu / ((1 + self.nu) * (1 - 2 * self.nu))
        return lam, self.E / (2 * (1 + self.nu))

    @property
    def G(self) -> float:
        """Shear modulus E / (2 (1 + nu)), Pa."""
        return self.E / (2 * (1 + self.nu))


@dataclass(frozen=True)
class RigidRotation:
    """A mesh region turned as a rigid body about an axis.

    Attributes
    ----------
    region : int
        Cell tag of the driven region.
    point : tuple of float, length 2 (plate) or 3 (solid), m
        A point on the axis.
    axis : tuple of float, same length, dimensionless
        Axis direction (normalised internally); for plates it lies in the xy plane.
    angle : float
        Rotation angle about ``axis`` (right-hand rule), rad.
    """

    region: int
    point: tuple[float, ...]
    axis: tuple[float, ...]
    angle: float

    def unit_axis(self, dim: int = 3) -> np.ndarray:
        """Unit axis, shape (3,); a 2-vector is padded with z = 0."""
        a = np.zeros(3)
        a[: len(self.axis)] = self.axis
        n = np.linalg.norm(a)
        if n == 0 or len(self.axis) not in (2, 3) or (dim == 2 and abs(a[2]) > 1e-12 * n):
            raise ModelError(f"invalid rotation axis {self.axis}")
        return a / n

    def point3(self) -> np.ndarray:
        """Axis point, shape (3,), m (z = 0 if given in 2D)."""
        p = np.zeros(3)
        p[: len(self.point)] = self.point
        return p


def rotation_matrix(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues rotation matrix.

    Parameters
    ----------
    axis : ndarray, shape (3,), unit vector
    angle : float, rad

    Returns
    -------
    ndarray, shape (3, 3)
        ``R = I + sin(a) [n]x + (1 - cos(a)) [n]x^2``.
    """
    n = np.asarray(axis, dtype=float)
    k = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


def region_elements(tags: np.ndarray | None, region: int | None, nelems: int) -> np.ndarray:
    """Indices of the cells tagged ``region`` (error if none)."""
    if region is None:
        return np.zeros(0, dtype=np.int64)
    if tags is None:
        raise ModelError("a region was requested but no cell tags were given")
    idx = np.flatnonzero(np.asarray(tags) == region)
    if idx.size == 0:
        raise ModelError(f"no cell carries tag {region}")
    return idx


def check_tags(tags: object, nelems: int) -> np.ndarray | None:
    if tags is None:
        return None
    t = np.asarray(tags)
    if t.shape != (nelems,) or not np.issubdtype(t.dtype, np.integer):
        raise ModelError(f"cell tags must be an int array of shape ({nelems},), got {t.shape}")
    return t


def nodal_average(
    mesh: Mesh, element: Element, values_at_local_nodes: np.ndarray, volumes: np.ndarray,
    element_dofs: np.ndarray, ndofs: int,
) -> np.ndarray:
    """Volume-weighted average at the nodes of element fields evaluated at local nodes.

    Parameters
    ----------
    values_at_local_nodes : ndarray, shape (k, nloc, nelems)
        A ``k``-component field evaluated in each element at its ``nloc`` local nodes.
    volumes : ndarray, shape (nelems,)
        Element measures (weights).
    element_dofs : ndarray, shape (nloc, nelems), int
        Global node (scalar DOF) index of each local node.

    Returns
    -------
    ndarray, shape (k, ndofs)
    """
    k, nloc, ne = values_at_local_nodes.shape
    w = np.broadcast_to(volumes[None, :], (nloc, ne))
    rows = element_dofs.ravel()
    W = np.bincount(rows, weights=w.ravel(), minlength=ndofs)
    out = np.empty((k, ndofs))
    for c in range(k):
        out[c] = np.bincount(rows, weights=(values_at_local_nodes[c] * w).ravel(),
                             minlength=ndofs)
    with np.errstate(invalid="ignore", divide="ignore"):
        out /= W
    return out


def basis_at_local_nodes(mesh: Mesh, element: Element, locs: np.ndarray) -> CellBasis:
    """A CellBasis whose quadrature points are the reference points ``locs`` (nloc, dim)."""
    return CellBasis(mesh, element, quadrature=(np.ascontiguousarray(locs.T),
                                                np.ones(locs.shape[0])))


def reduce_system(K: sp.csr_matrix, f: np.ndarray, fixed: np.ndarray, u_fixed: np.ndarray
                  ) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray]:
    """Condense Dirichlet DOFs: returns (K_ff, f_f - K_fd u_d, free indices)."""
    n = K.shape[0]
    mask = np.ones(n, dtype=bool)
    mask[fixed] = False
    free = np.flatnonzero(mask)
    u = np.zeros(n)
    u[fixed] = u_fixed
    rhs = f - K @ u
    Kff = K[free][:, free]
    return Kff.tocsr(), rhs[free], free
