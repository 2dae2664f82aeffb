r"""3D solid elasticity, quadratic elements: the model, its assembly and stress, the linear solve.

The geometrically nonlinear path is driven by :mod:`fem._continuum._solid_nonlinear`.

Elements: ``TetP2`` (10-node quadratic tetrahedron) on ``MeshTet`` — the project's sheet
meshes are linear tets used with P2 fields — and ``HexS2`` (20-node serendipity) on
``MeshHex``.  Linear tets (P1) lock in bending of thin flexures (−10 % in torsion of the
38 µm strip, see ``fe-performance-notes.md``) and are not offered.

Assembly (see :mod:`fem._continuum._assembly`): the scalar shape-function gradients at
the quadrature points are taken once per model from a scikit-fem ``CellBasis`` (order 2
for affine TetP2, exact for the constant-coefficient stiffness; 4 for HexS2 — the
default would be twice the maximal degree); element matrices are batched small matrix
products over chunks of elements, scattered into a CSR pattern built once per model
(node-pair level, one ``argsort``) and reused for every Newton tangent; the Dirichlet
DOFs are condensed by a precomputed gather of the free–free CSR entries.  Checked
against scikit-fem's ``asm(linear_elasticity, ...)`` to 1e-12 in
``tests/fem/test_solid_assembly.py``.  DOF layout: node ``k`` has unknowns
``3k, 3k+1, 3k+2`` (x, y, z).

Linear elasticity: Hooke's law with Lamé parameters.  Geometrically nonlinear: total
Lagrangian, Saint Venant–Kirchhoff material ``S = lambda tr(E) I + 2 mu E``,
``E = (F^T F - I)/2``; the consistent tangent per basis pair (a, i), (b, j) is

.. math:: K = \int \lambda v_{ai} v_{bj} + \mu[(F F^T)_{ij} g_a\cdot g_b + v_{bi} v_{aj}]
          + \delta_{ij}\, g_a\cdot S g_b \, dV, \quad v_{ai} = (F g_a)_i,

with ``g_a`` the reference gradient of shape function ``a`` (Bonet & Wood, *Nonlinear
Continuum Mechanics for Finite Element Analysis*, 2nd ed., ch. 8).  Newton–Raphson with
load (angle) stepping, step growth after fast convergence and step halving on failure; the
driven region's nodes get the exact large rigid rotation ``u = (R(theta) - I)(X - X0)``;
each increment starts from a predictor that continues the free nodes' last converged
motion in cylindrical coordinates about the drive axis (the linear solution for the
first increment), so that nodes turning with the drive stay on their arc.
Every iteration uses the consistent tangent (full Newton); the fill-reducing ordering and
symbolic factorisation (CHOLMOD) or multigrid hierarchy (AMG) are kept for the whole
path.  Only the final convergence check of an increment, once the residual is already
below ``force_tol``, solves with the previous factorisation instead of assembling and
factorising a new tangent.

Reaction torque: ``T = sum_i R_i . (a x (x_i - X0))`` over the driven nodes, with
``R = f_int - f_ext`` the nodal reactions and ``x_i`` the current positions; this is the
work conjugate of the drive angle (``dW = T dtheta``).

Stress recovery: the stress is evaluated in every element at its own nodes (for P2 the
displacement gradient is linear, so this is exact per element) and averaged at each node
weighted by element volume (patch averaging).  Nonlinear results give the Cauchy stress
``sigma = F S F^T / det F``.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from skfem import (
    CellBasis,
    ElementHexS2,
    ElementTetP2,
    FacetBasis,
    LinearForm,
    MeshHex,
    MeshTet,
    asm,
)

from flexure.fem._continuum._assembly import BlockPattern, assemble_svk
from flexure.fem._continuum._common import (
    IsotropicMaterial,
    RigidRotation,
    basis_at_local_nodes,
    check_tags,
    nodal_average,
    region_elements,
    rotation_matrix,
)
from flexure.fem._continuum._solvers import SolverOptions, SPDSolver, rigid_body_modes
from flexure.fem._errors import ModelError

__all__ = ["SolidModel", "SolidOptions", "SolidResult", "solve_solid", "von_mises"]

# VTK/CalculiX tetra10 local order equals skfem's TetP2 order (corners, then edges
# 01, 12, 20, 03, 13, 23); for negatively oriented tets swap corners 1 and 2:
_TET10_FLIP = np.array([0, 2, 1, 3, 6, 5, 4, 7, 9, 8])


@dataclass(frozen=True)
class SolidOptions:
    """Options of the solid solvers.

    Attributes
    ----------
    intorder : int or None
        Quadrature order; None: 2 for TetP2, 4 for HexS2.
    solver : SolverOptions
        Linear solver (each Newton iteration uses it too).
    """

    intorder: int | None = None
    solver: SolverOptions = field(default_factory=SolverOptions)


@dataclass(frozen=True)
class SolidResult:
    """Linear solid solution.

    Attributes
    ----------
    points : ndarray, shape (n, 3), float, m
        All nodes of the quadratic mesh (mesh vertices first, then mid-side nodes).
    cells : ndarray, shape (e, 10) or (e, 20), int
        Connectivity in VTK / CalculiX order (``tetra10``; ``hexahedron20`` not
        reordered: for hex meshes use ``mesh`` corner connectivity for output).
    cell_type : str
        meshio cell type, ``"tetra10"`` or ``"hexahedron20"``.
    displacement : ndarray, shape (n, 3), float, m
    stress : ndarray, shape (n, 6), float, Pa
        ``(xx, yy, zz, yz, xz, xy)``, patch-averaged.
    von_mises : ndarray, shape (n,), float, Pa
    reaction_torque : float, N·m
        Torque the drive applies to the body about its axis (nan without a drive).
    stiffness : float, N·m/rad
        ``reaction_torque / angle``.
    reactions : ndarray, shape (n, 3), float, N
        Nodal reactions (zero at free nodes).
    ndof : int
    solver_info : dict
        ``method``, ``time``, ``iterations``, ``residual`` of the linear solve (see
        :func:`~fem.solve_spd`) and wall times in s: ``assembly_time`` (sparsity pattern
        and stiffness), ``bc_time`` (Dirichlet condensation and right-hand side),
        ``solve_time`` (factorisation and solve), ``linear_time`` (all of it up to the
        reaction torque), ``total_time`` (with stress recovery).
    """

    points: np.ndarray
    cells: np.ndarray
    cell_type: str
    displacement: np.ndarray
    stress: np.ndarray
    von_mises: np.ndarray
    reaction_torque: float
    stiffness: float
    reactions: np.ndarray
    ndof: int
    solver_info: dict


def _as_mesh(mesh: MeshTet | MeshHex | tuple[np.ndarray, np.ndarray]) -> MeshTet | MeshHex:
    if isinstance(mesh, (MeshTet, MeshHex)):
        return mesh
    try:
        p, c = mesh
    except (TypeError, ValueError) as exc:
        raise ModelError("mesh must be MeshTet, MeshHex or (points, cells)") from exc
    p = np.asarray(p, dtype=float)
    c = np.asarray(c, dtype=np.int64)
    if p.ndim != 2 or p.shape[1] != 3 or c.ndim != 2 or c.shape[1] not in (4, 8):
        raise ModelError(f"bad solid mesh shapes {p.shape}, {c.shape}")
    cls = MeshTet if c.shape[1] == 4 else MeshHex
    return cls(p.T.copy(), c.T.copy())


class SolidModel:
    """Discretised solid: quadratic basis, gradients and supports (reusable).

    Parameters
    ----------
    mesh : MeshTet, MeshHex or (points (n, 3) float m, cells (e, 4) or (e, 8) int)
        Linear tetrahedra (solved with TetP2) or hexahedra (HexS2).
    material : IsotropicMaterial, optional
    cell_tags : ndarray, shape (e,), int, optional
    clamped_regions : sequence of int
        Tags whose nodes are fixed (u = 0).
    driven : RigidRotation, optional
        Tag, axis point (3,), axis (3,), angle (rad) of the rigidly turned region.
    clamped_facets : ndarray, int, optional
        Indices into ``mesh.facets`` whose nodes are fixed.
    tractions : sequence of (facets ndarray int, traction (3,) Pa), optional
        Uniform surface tractions (reference configuration) on facet sets.
    prescribed : (nodes ndarray (k,) int, displacements ndarray (k, 3) float m), optional
        Given displacements of nodes (indices into :attr:`points`, the quadratic
        mesh's nodes), e.g. a submodel's cut boundary driven by a global solution;
        nodes also clamped or driven keep those conditions.  Linear solve only
        (:func:`solve_solid`).
    options : SolidOptions, optional
    """

    def __init__(
        self,
        mesh: MeshTet | MeshHex | tuple[np.ndarray, np.ndarray],
        material: IsotropicMaterial | None = None,
        *,
        cell_tags: np.ndarray | None = None,
        clamped_regions: Sequence[int] = (),
        driven: RigidRotation | None = None,
        clamped_facets: np.ndarray | None = None,
        tractions: Sequence[tuple[np.ndarray, Sequence[float]]] = (),
        prescribed: tuple[np.ndarray, np.ndarray] | None = None,
        options: SolidOptions | None = None,
    ) -> None:
        self.mesh = m = _as_mesh(mesh)
        self.material = material or IsotropicMaterial()
        self.options = opts = options or SolidOptions()
        tags = check_tags(cell_tags, m.nelements)
        if isinstance(m, MeshTet):
            self.element, self.cell_type, order = ElementTetP2(), "tetra10", 2
        else:
            self.element, self.cell_type, order = ElementHexS2(), "hexahedron20", 4
        intorder = opts.intorder if opts.intorder is not None else order
        self.basis = b = CellBasis(m, self.element, intorder=intorder)
        self.nnodes = b.N
        self.ndof = 3 * b.N
        self.points = b.doflocs.T.copy()
        self.edofs = b.element_dofs  # (nloc, ne)
        # reference gradients of all local shape functions: (nloc, 3, ne, nq)
        self.G = np.stack([b.basis[i][0].grad for i in range(b.Nbfun)])
        self.dx = b.dx  # (ne, nq)
        self.volumes = self.dx.sum(axis=1)
        # the same, laid out for the vectorised kernels: (nq, ne, nloc, 3) and (nq, ne)
        self._Gq = np.ascontiguousarray(self.G.transpose(3, 2, 0, 1))
        self._dxq = np.ascontiguousarray(self.dx.T)
        nloc = b.Nbfun
        gd = (3 * self.edofs.T[:, :, None] + np.arange(3)[None, None, :]).reshape(-1, 3 * nloc)
        self.gdofs = gd  # (ne, 3 nloc)
        self._pattern: BlockPattern | None = None
        self._Klin: sp.csr_matrix | None = None

        fixed = np.zeros(self.nnodes, dtype=bool)
        for reg in clamped_regions:
            fixed[np.unique(self.edofs[:, region_elements(tags, reg, m.nelements)])] = True
        if clamped_facets is not None:
            fixed[b.get_dofs(facets=np.asarray(clamped_facets, dtype=np.int64)).all()] = True
        self.clamped_nodes = np.flatnonzero(fixed)
        self.driven = driven
        if driven is not None:
            dn = np.unique(self.edofs[:, region_elements(tags, driven.region, m.nelements)])
            if np.any(fixed[dn]):
                raise ModelError("driven region touches a clamped region")
            self.driven_nodes = dn
            self.axis = driven.unit_axis(3)
            self.axis_point = driven.point3()
        else:
            self.driven_nodes = np.zeros(0, dtype=np.int64)
        self.prescribed_nodes = np.zeros(0, dtype=np.int64)
        self.prescribed_values = np.zeros((0, 3))
        if prescribed is not None:
            pn = np.asarray(prescribed[0], dtype=np.int64).ravel()
            pv = np.asarray(prescribed[1], dtype=float).reshape(-1, 3)
            if len(pn) != len(pv) or (pn.size and (pn.min() < 0 or pn.max() >= self.nnodes)):
                raise ModelError("prescribed: need node indices in range and one (3,) "
                                 "displacement per node")
            if not np.all(np.isfinite(pv)):
                raise ModelError("prescribed displacements must be finite")
            own = fixed.copy()
            own[self.driven_nodes] = True
            keep = ~own[pn]
            self.prescribed_nodes, self.prescribed_values = pn[keep], pv[keep]
        if self.clamped_nodes.size == 0 and self.driven_nodes.size == 0 \
                and self.prescribed_nodes.size == 0:
            raise ModelError("no supports: the solid is free")
        fn = np.concatenate([self.clamped_nodes, self.driven_nodes, self.prescribed_nodes])
        self.fixed_dofs = (3 * fn[:, None] + np.arange(3)).ravel()
        mask = np.ones(self.ndof, dtype=bool)
        mask[self.fixed_dofs] = False
        self.free_dofs = np.flatnonzero(mask)
        nmask = np.ones(self.nnodes, dtype=bool)
        nmask[fn] = False
        self.free_nodes = np.flatnonzero(nmask)
        self.f_ext = np.zeros(self.ndof)
        for facets, trac in tractions:
            fb = FacetBasis(m, self.element, facets=np.asarray(facets, dtype=np.int64),
                            intorder=intorder + 1)
            for i in range(3):
                ti = float(trac[i])

                @LinearForm
                def lf(v, _w, ti=ti):
                    return ti * v

                self.f_ext[i::3] += asm(lf, fb)
        self.Xd = self.points[self.driven_nodes]

    # ---------------------------------------------------------------------------------
    def prescribed(self, angle: float, linear: bool) -> np.ndarray:
        """Displacements of the driven nodes, shape (nd, 3): linear ``angle a x r`` or
        exact ``(R - I) r`` with ``r = X - X0``."""
        r = self.Xd - self.axis_point
        if linear:
            return angle * np.cross(self.axis, r)
        Rm = rotation_matrix(self.axis, angle)
        return r @ (Rm - np.eye(3)).T

    @property
    def pattern(self) -> BlockPattern:
        """Sparsity pattern and element-to-CSR map (built on first use, then reused)."""
        if self._pattern is None:
            self._pattern = BlockPattern(self.edofs, self.nnodes, self.free_nodes)
        return self._pattern

    def linear_stiffness(self) -> sp.csr_matrix:
        """Global linear stiffness matrix, shape (3n, 3n), N/m.

        Computed once per model; each call returns a fresh matrix (own ``data``, shared
        read-only pattern arrays)."""
        if self._Klin is None:
            lam, mu = self.material.lame
            _, data = assemble_svk(self.pattern, self._Gq, self._dxq, self.gdofs, lam, mu, None)
            assert data is not None
            self._Klin = self.pattern.matrix(data)
        return self.pattern.matrix(self._Klin.data.copy())

    def free_block(self, K: sp.csr_matrix) -> sp.csr_matrix:
        """``K[free][:, free]`` of a matrix assembled by this model (index gather)."""
        return self.pattern.free_block(K)

    def internal_force_and_tangent(self, u: np.ndarray, tangent: bool = True
                                   ) -> tuple[np.ndarray, sp.csr_matrix | None]:
        """Total-Lagrangian SVK internal force (3n,) N and consistent tangent (3n, 3n)."""
        lam, mu = self.material.lame
        U = u.reshape(-1, 3)[self.edofs.T]  # (ne, nloc, 3)
        f, data = assemble_svk(self.pattern, self._Gq, self._dxq, self.gdofs, lam, mu, U,
                               tangent=tangent)
        assert f is not None
        return f, (self.pattern.matrix(data) if data is not None else None)

    def torque(self, reactions: np.ndarray, u: np.ndarray | None = None) -> float:
        """Torque about the drive axis of the driven-node reactions (3n,), N·m."""
        if self.driven is None:
            return float("nan")
        R = reactions.reshape(-1, 3)[self.driven_nodes]
        x = self.Xd if u is None else self.Xd + u.reshape(-1, 3)[self.driven_nodes]
        return float(np.sum(np.cross(x - self.axis_point, R) @ self.axis))

    def stress_at_nodes(self, u: np.ndarray, nonlinear: bool = False) -> np.ndarray:
        """Patch-averaged (Cauchy) stress, shape (n, 6) ``(xx, yy, zz, yz, xz, xy)``, Pa."""
        lam, mu = self.material.lame
        locs = np.asarray(self.element.doflocs, dtype=float)
        bn = basis_at_local_nodes(self.mesh, self.element, locs)
        U = u.reshape(-1, 3)
        H = np.stack([bn.interpolate(U[:, i].copy()).grad for i in range(3)])  # (3,3,ne,nloc)
        H = np.moveaxis(H, (0, 1), (-2, -1))  # (ne, nloc, 3, 3)
        eye = np.eye(3)
        if nonlinear:
            F = eye + H
            E = 0.5 * (np.einsum("...kI,...kJ->...IJ", F, F) - eye)
            S = lam * np.trace(E, axis1=-2, axis2=-1)[..., None, None] * eye + 2 * mu * E
            J = np.linalg.det(F)
            sig = np.einsum("...iI,...IJ,...jJ->...ij", F, S, F) / J[..., None, None]
        else:
            eps = 0.5 * (H + np.swapaxes(H, -1, -2))
            sig = lam * np.trace(eps, axis1=-2, axis2=-1)[..., None, None] * eye + 2 * mu * eps
        voigt = np.stack([sig[..., 0, 0], sig[..., 1, 1], sig[..., 2, 2], sig[..., 1, 2],
                          sig[..., 0, 2], sig[..., 0, 1]])  # (6, ne, nloc)
        avg = nodal_average(self.mesh, self.element, np.transpose(voigt, (0, 2, 1)),
                            self.volumes, self.edofs, self.nnodes)
        return avg.T.copy()

    def output_cells(self) -> np.ndarray:
        """Connectivity (e, nloc) in VTK/CalculiX order, positively oriented."""
        c = self.edofs.T.copy()
        if self.cell_type == "tetra10":
            p = self.points
            v = np.einsum("ei,ei->e", np.cross(p[c[:, 1]] - p[c[:, 0]], p[c[:, 2]] - p[c[:, 0]]),
                          p[c[:, 3]] - p[c[:, 0]])
            neg = v < 0
            c[neg] = c[neg][:, _TET10_FLIP]
        return c

    def near_nullspace(self) -> np.ndarray:
        """Rigid-body modes restricted to the free DOFs, shape (n_free, 6)."""
        return rigid_body_modes(self.points)[self.free_dofs]


def von_mises(stress: np.ndarray) -> np.ndarray:
    """Von Mises stress of Voigt stresses ``(..., 6)`` ``(xx, yy, zz, yz, xz, xy)``, Pa."""
    s = stress
    return np.sqrt(np.maximum(0.5 * ((s[..., 0] - s[..., 1]) ** 2 + (s[..., 1] - s[..., 2]) ** 2
                                     + (s[..., 2] - s[..., 0]) ** 2)
                              + 3 * (s[..., 3] ** 2 + s[..., 4] ** 2 + s[..., 5] ** 2), 0.0))


def _model(mesh: object, material: IsotropicMaterial | None, kw: dict) -> SolidModel:
    return mesh if isinstance(mesh, SolidModel) else SolidModel(mesh, material, **kw)


def solve_solid(
    mesh: MeshTet | MeshHex | tuple[np.ndarray, np.ndarray] | SolidModel,
    material: IsotropicMaterial | None = None,
    **kwargs: object,
) -> SolidResult:
    """Linear static 3D elasticity (TetP2 / HexS2).

    Parameters
    ----------
    mesh : MeshTet, MeshHex, (points, cells) or SolidModel
        See :class:`SolidModel`; a ready ``SolidModel`` is used as is.
    material : IsotropicMaterial, optional
    **kwargs
        Keyword arguments of :class:`SolidModel` (``cell_tags``, ``clamped_regions``,
        ``driven``, ``clamped_facets``, ``tractions``, ``prescribed``, ``options``).

    Returns
    -------
    SolidResult
    """
    t0 = time.perf_counter()
    model = _model(mesh, material, kwargs)
    K = model.linear_stiffness()
    t_asm = time.perf_counter() - t0
    u = np.zeros(model.ndof)
    angle = model.driven.angle if model.driven is not None else 0.0
    if model.driven is not None:
        u.reshape(-1, 3)[model.driven_nodes] = model.prescribed(angle, linear=True)
    u.reshape(-1, 3)[model.prescribed_nodes] = model.prescribed_values
    rhs = model.f_ext - K @ u
    free = model.free_dofs
    Kff = model.free_block(K)
    t_bc = time.perf_counter() - t0 - t_asm
    info: dict = {}
    solver = SPDSolver(model.options.solver, near_nullspace=model.near_nullspace())
    u[free] = solver.solve(Kff, rhs[free], info=info)
    t_solve = time.perf_counter() - t0 - t_asm - t_bc
    R = K @ u - model.f_ext
    R[free] = 0.0
    T = model.torque(R)
    t_lin = time.perf_counter() - t0
    stress = model.stress_at_nodes(u)
    info.update(assembly_time=t_asm, bc_time=t_bc, solve_time=t_solve, linear_time=t_lin,
                total_time=time.perf_counter() - t0)
    return SolidResult(
        points=model.points,
        cells=model.output_cells(),
        cell_type=model.cell_type,
        displacement=u.reshape(-1, 3).copy(),
        stress=stress,
        von_mises=von_mises(stress),
        reaction_torque=T,
        stiffness=T / angle if angle != 0 else float("nan"),
        reactions=R.reshape(-1, 3).copy(),
        ndof=model.ndof,
        solver_info=info,
    )


