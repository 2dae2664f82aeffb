r"""Reissner–Mindlin plate bending on triangles: the Arnold–Falk element.

Theory choice
-------------
The pivots are strips of width ``b`` = 0.1 mm and thickness ``t`` = 38 µm (``b/t`` = 2.6).
A Kirchhoff plate gives the thin-strip torsion constant ``J = b t^3 / 3``, about 30 % stiffer
than the Saint-Venant value ``beta b t^3`` (``beta`` = 0.2535 at b/t = 2.63; Timoshenko &
Goodier, *Theory of Elasticity*, §109), because it cannot relax the twisting moment at
the free edges.  Reissner–Mindlin (first-order shear) theory has an edge boundary layer of
width ``~t / sqrt(12 kappa)`` and, for an infinitely long strip, the closed form (derived
from ``M_xy' = Q_x``, ``Q_x = kappa G t (w_x - theta_x)``, free edges ``M_xy = 0``)

.. math::  J_{RM} = \frac{b t^3}{3}\left[1 - \frac{\tanh(\lambda b/2)}{\lambda b/2}\right],
           \qquad \lambda = \sqrt{12\kappa}/t,

which with ``kappa = 5/6`` gives ``J_RM / J_SV`` = 0.995 at b/t = 2.6 (Saint-Venant's
``1 - 0.630 t/b`` against ``1 - 0.632 t/b`` for thin strips).  So we use Reissner–Mindlin
theory with the shear correction factor ``kappa = 5/6`` (Reissner 1945; the energy-consistent
value for a parabolic shear-stress profile); ``kappa -> infinity`` recovers Kirchhoff theory.

Element
-------
Locking-free Arnold–Falk triangle (D. N. Arnold & R. S. Falk, "A uniformly accurate finite
element method for the Reissner–Mindlin plate", SIAM J. Numer. Anal. 26 (1989) 1276–1290):

* deflection ``w``: non-conforming piecewise linears (Crouzeix–Raviart, DOF at edge
  midpoints; ``skfem.ElementTriCR``);
* rotations ``theta``: continuous piecewise linears plus a cubic bubble per component
  (``skfem.ElementTriMini``);
* shear energy with the rotation projected on piecewise constants,
  ``kappa G t sum_T |T| |grad w - P0 theta|^2``.

It converges uniformly in ``t`` (no shear locking): first order in energy, second order
for ``w`` in L2.  The matrices are written in closed form from each triangle's barycentric
gradients (:mod:`._plate_arrays`; scikit-fem's bases and quadrature are the reference
they are tested against, and the path used for ``intorder < 4``).  Sign convention:
``theta -> grad w`` in the Kirchhoff limit, i.e. the in-plane displacement is
``u = -z theta``; moments ``M = int z sigma dz``.

Stress recovery
---------------
Curvatures ``sym grad theta`` and the (piecewise-constant) shear forces are evaluated at the
vertices of each triangle and averaged at each mesh vertex weighted by triangle area
(patch averaging).  Surface stresses are ``sigma(±t/2) = ±6 M / t^2``; the transverse
shear stress is parabolic through the thickness and vanishes on the free faces, so the top
and bottom von Mises stresses (plane stress) contain bending only.  The mid-plane peak
shear stress ``1.5 |Q| / t`` is returned separately.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from skfem import ElementTriMini, MeshTri

from flexure.fem._continuum._common import (
    IsotropicMaterial,
    RigidRotation,
    check_tags,
    nodal_average,
    reduce_system,
    region_elements,
)
from flexure.fem._continuum._plate_arrays import PlateArrays, plate_element
from flexure.fem._continuum._solvers import SolverOptions, solve_spd
from flexure.fem._errors import ModelError

__all__ = ["PlateOptions", "PlateResult", "as_mesh_tri", "solve_plate"]


@dataclass(frozen=True)
class PlateOptions:
    """Options of :func:`solve_plate`.

    Attributes
    ----------
    shear_correction : float
        Shear correction factor ``kappa`` (default 5/6). A very large value (e.g. 1e6)
        gives the Kirchhoff limit.
    intorder : int
        Quadrature order (4 integrates the bubble-bubble bending term exactly).
    solver : SolverOptions
        Linear solver options.
    """

    shear_correction: float = 5.0 / 6.0
    intorder: int = 4
    solver: SolverOptions = field(default_factory=SolverOptions)


@dataclass(frozen=True)
class PlateResult:
    """Linear plate solution.  Nodal fields are patch-averaged at the mesh vertices.

    Attributes
    ----------
    points : ndarray, shape (n, 2), float, m
    triangles : ndarray, shape (e, 3), int
    w : ndarray, shape (n,), float, m
        Deflection along +z.
    rotations : ndarray, shape (n, 2), float, rad
        ``(theta_x, theta_y)``, equal to ``grad w`` in the Kirchhoff limit (the rotation
        vector is ``(theta_y, -theta_x, 0)``).
    moments : ndarray, shape (n, 3), float, N·m/m
        ``(M_xx, M_yy, M_xy)``, ``M = int z sigma dz``.
    shear_forces : ndarray, shape (n, 2), float, N/m
        ``(Q_x, Q_y)``.
    stress_top, stress_bottom : ndarray, shape (n, 3), float, Pa
        ``(sigma_xx, sigma_yy, sigma_xy)`` at z = +t/2 and z = -t/2.
    von_mises_top, von_mises_bottom : ndarray, shape (n,), float, Pa
    shear_stress_max : ndarray, shape (n,), float, Pa
        Mid-plane transverse shear stress ``1.5 |Q| / t``.
    reaction_torque : float, N·m
        Torque applied by the drive to the plate about the driven axis (nan if no drive).
    stiffness : float, N·m/rad
        ``reaction_torque / angle`` (nan if no drive or zero angle).
    w_edge : ndarray, shape (nfacets,), float, m
        Raw Crouzeix–Raviart DOFs (deflection at the edge midpoints ``mesh.facets``).
    ndof : int
        Total number of unknowns.
    solver_info : dict
    """

    points: np.ndarray
    triangles: np.ndarray
    w: np.ndarray
    rotations: np.ndarray
    moments: np.ndarray
    shear_forces: np.ndarray
    stress_top: np.ndarray
    stress_bottom: np.ndarray
    von_mises_top: np.ndarray
    von_mises_bottom: np.ndarray
    shear_stress_max: np.ndarray
    reaction_torque: float
    stiffness: float
    w_edge: np.ndarray
    ndof: int
    solver_info: dict


def as_mesh_tri(mesh: MeshTri | tuple[np.ndarray, np.ndarray]) -> MeshTri:
    """A ``MeshTri`` from a mesh or ``(points (n, 2) m, triangles (e, 3) int)``."""
    if isinstance(mesh, MeshTri):
        return mesh
    try:
        p, t = mesh
    except (TypeError, ValueError) as exc:
        raise ModelError("mesh must be a MeshTri or (points, triangles)") from exc
    p = np.asarray(p, dtype=float)
    t = np.asarray(t, dtype=np.int64)
    if p.ndim != 2 or p.shape[1] != 2 or t.ndim != 2 or t.shape[1] != 3:
        raise ModelError(f"bad triangle mesh shapes {p.shape}, {t.shape}")
    return MeshTri(p.T.copy(), t.T.copy())


def _von_mises_plane(s: np.ndarray) -> np.ndarray:
    sx, sy, sxy = s[..., 0], s[..., 1], s[..., 2]
    return np.sqrt(np.maximum(sx**2 - sx * sy + sy**2 + 3 * sxy**2, 0.0))


def solve_plate(
    mesh: MeshTri | tuple[np.ndarray, np.ndarray],
    thickness: float,
    material: IsotropicMaterial | None = None,
    *,
    cell_tags: np.ndarray | None = None,
    clamped_regions: Sequence[int] = (),
    driven: RigidRotation | None = None,
    clamped_facets: np.ndarray | None = None,
    simply_supported_facets: np.ndarray | None = None,
    pressure: float | np.ndarray = 0.0,
    options: PlateOptions | None = None,
) -> PlateResult:
    """Linear static Reissner–Mindlin bending of a planar outline (Arnold–Falk element).

    Parameters
    ----------
    mesh : MeshTri or (points (n, 2) float m, triangles (e, 3) int)
        Mid-plane triangulation in the xy plane.
    thickness : float, m
    material : IsotropicMaterial, optional
        Default 301 stainless steel, E = 193 GPa, nu = 0.3.
    cell_tags : ndarray, shape (e,), int, optional
        Region tag per triangle (0 free, others pads).
    clamped_regions : sequence of int
        Tags whose triangles are fully clamped (w = 0, theta = 0).
    driven : RigidRotation, optional
        Region turned rigidly about an in-plane axis: ``w = angle * d`` with ``d`` the
        signed distance ``a_x (y - y0) - a_y (x - x0)``, ``theta = grad w``.
    clamped_facets : ndarray, int, optional
        Indices into ``mesh.facets`` (e.g. from ``mesh.facets_satisfying``) clamped.
    simply_supported_facets : ndarray, int, optional
        Facets with hard simple support: ``w = 0`` and tangential rotation zero.
    pressure : float or ndarray shape (e,), Pa
        Uniform (or per-triangle) transverse load along +z.
    options : PlateOptions, optional

    Returns
    -------
    PlateResult

    Raises
    ------
    ModelError
        Bad inputs or insufficient supports.
    """
    t0 = time.perf_counter()
    m = as_mesh_tri(mesh)
    mat = material or IsotropicMaterial()
    opts = options or PlateOptions()
    if not thickness > 0:
        raise ModelError("thickness must be positive")
    tags = check_tags(cell_tags, m.nelements)
    t = float(thickness)
    E, nu = mat.E, mat.nu
    D = E * t**3 / (12 * (1 - nu**2))
    alpha = opts.shear_correction * mat.G * t

    el = plate_element(m, D, nu, alpha, opts.intorder)
    nw, nt, area = el.nw, el.nt, el.area
    ndof = nw + 2 * nt

    q = np.broadcast_to(np.asarray(pressure, dtype=float), (m.nelements,))
    f = np.zeros(ndof)
    if np.any(q):  # int q phi over each triangle, phi = 1 - 2 lambda_o: q |T| / 3
        np.add.at(f, el.t2f.ravel(), np.tile(q * area / 3.0, 3))

    # --- supports ------------------------------------------------------------------------
    fixed_val: dict[int, float] = {}
    g = np.zeros(ndof)  # d(prescribed)/d(angle) for the reaction torque
    t2f = el.t2f
    tri = m.t

    def fix_elements(elems: np.ndarray) -> np.ndarray:
        dw = np.unique(t2f[:, elems])
        dt = np.unique(el.rotation_dofs[:, elems])
        return np.concatenate([dw, nw + dt, nw + nt + dt])

    for reg in clamped_regions:
        for d in fix_elements(region_elements(tags, reg, m.nelements)):
            fixed_val[int(d)] = 0.0
    if clamped_facets is not None:
        fc = np.asarray(clamped_facets, dtype=np.int64)
        verts = np.unique(m.facets[:, fc])
        for d in np.concatenate([fc, nw + verts, nw + nt + verts]):
            fixed_val[int(d)] = 0.0
    T = None
    if simply_supported_facets is not None:
        fs = np.asarray(simply_supported_facets, dtype=np.int64)
        for d in fs:
            fixed_val[int(d)] = 0.0
        T = _simple_support_transform(m, fs, nw, nt, fixed_val)
    angle = np.nan
    if driven is not None:
        a = driven.unit_axis(dim=2)
        p0 = driven.point3()
        elems = region_elements(tags, driven.region, m.nelements)
        dw = np.unique(t2f[:, elems])
        xm = el.edge_midpoints[:, dw]
        gw = a[0] * (xm[1] - p0[1]) - a[1] * (xm[0] - p0[0])
        dofs_t = np.unique(el.rotation_dofs[:, elems])
        is_vertex = dofs_t < m.nvertices  # Mini: vertex DOFs first, bubbles after
        gx = np.where(is_vertex, -a[1], 0.0)
        gy = np.where(is_vertex, a[0], 0.0)
        dd = np.concatenate([dw, nw + dofs_t, nw + nt + dofs_t])
        gg = np.concatenate([gw, gx, gy])
        if any(int(d) in fixed_val for d in dd):
            raise ModelError("driven region touches a clamped/supported region")
        g[dd] = gg
        angle = float(driven.angle)
        for d, v in zip(dd, gg, strict=True):
            fixed_val[int(d)] = angle * v
    if not fixed_val:
        raise ModelError("no supports: the plate is free")
    fixed = np.fromiter(fixed_val.keys(), dtype=np.int64)
    uval = np.fromiter(fixed_val.values(), dtype=float)
    # the condensed unknowns are in the others' matrix: held at zero, not used
    extra = np.setdiff1d(el.condensed, fixed, assume_unique=True)
    fixed, uval = np.concatenate([fixed, extra]), np.concatenate([uval, np.zeros(extra.size)])

    info: dict = {}
    ut = np.zeros(ndof)
    ut[fixed] = uval
    arrays = el.elements
    if arrays is not None and T is None:
        # The closed form's triangles: the free block assembled from them directly (no
        # whole matrix, no slicing), the prescribed values' loads and the reactions by
        # element products.
        Kff, rhs, free = _free_system(arrays, ndof, fixed, ut, f)
        ut[free] = solve_spd(Kff, rhs, opts.solver, info=info)
        u = ut
        R = _element_product(arrays, u, ndof) - f
        gam = np.einsum("eaj,ej->ae", arrays.shear, u[arrays.dofs])  # (2, ne)
    else:
        K = el.K
        Kt, ft = (K, f) if T is None else ((T.T @ K @ T).tocsr(), T.T @ f)
        Kff, rhs, free = reduce_system(Kt, ft, fixed, uval)
        ut[free] = solve_spd(Kff, rhs, opts.solver, info=info)
        u = ut if T is None else T @ ut
        R = K @ u - f
        gam = (el.B @ u).reshape(2, -1)
    torque = float(R @ g) if driven is not None else np.nan
    stiff = torque / angle if driven is not None and angle != 0 else np.nan

    # --- recovery ------------------------------------------------------------------------
    ww = u[:nw]
    thx, thy = u[nw : nw + nt], u[nw + nt :]
    wv, ix, iy, kxx_, kyy_, kxy_ = el.at_vertices(ww, thx, thy)
    Mxx = -D * (kxx_ + nu * kyy_)
    Myy = -D * (kyy_ + nu * kxx_)
    Mxy = -D * (1 - nu) * kxy_
    Qe = alpha * gam  # (2, ne)
    fields = np.stack([wv, ix, iy, Mxx, Myy, Mxy,
                       np.broadcast_to(Qe[0][:, None], wv.shape),
                       np.broadcast_to(Qe[1][:, None], wv.shape)])  # (8, ne, 3)
    avg = nodal_average(m, ElementTriMini(), np.transpose(fields, (0, 2, 1)), area, tri,
                        m.nvertices)
    mom = avg[3:6].T
    st = 6.0 * mom / t**2
    sb = -st
    Q = avg[6:8].T
    return PlateResult(
        points=m.p.T.copy(),
        triangles=m.t.T.copy(),
        w=avg[0],
        rotations=avg[1:3].T.copy(),
        moments=mom,
        shear_forces=Q,
        stress_top=st,
        stress_bottom=sb,
        von_mises_top=_von_mises_plane(st),
        von_mises_bottom=_von_mises_plane(sb),
        shear_stress_max=1.5 * np.linalg.norm(Q, axis=1) / t,
        reaction_torque=torque,
        stiffness=stiff,
        w_edge=ww.copy(),
        ndof=ndof,
        solver_info={**info, "total_time": time.perf_counter() - t0},
    )


def _simple_support_transform(
    m: MeshTri, facets: np.ndarray, nw: int, nt: int, fixed_val: dict[int, float]
) -> sp.csr_matrix:
    """Map for hard simple support ``theta . t = 0`` at the vertices of ``facets``.

    At a vertex on one straight support line ``theta = s n`` (normal ``n``): the theta_x
    column of the identity becomes ``(n_x, n_y)`` and theta_y is fixed to zero.  Where
    supported facets of different directions meet (corners), both components are fixed.
    """
    ndof = nw + 2 * nt
    x = m.p[:, m.facets[:, facets]]  # (2, 2, nf)
    tvec = x[:, 1] - x[:, 0]
    tvec = tvec / np.linalg.norm(tvec, axis=0)
    S = np.zeros((m.nvertices, 2, 2))
    for k in range(2):
        np.add.at(S, m.facets[k, facets], np.einsum("in,jn->nij", tvec, tvec))
    verts = np.unique(m.facets[:, facets])
    rows = list(range(ndof))
    cols = list(range(ndof))
    vals = [1.0] * ndof
    for v in verts:
        lam, vec = np.linalg.eigh(S[v])
        if lam[0] > 1e-6 * lam[1]:  # corner: two directions
            fixed_val[nw + v] = 0.0
            fixed_val[nw + nt + v] = 0.0
            continue
        n = vec[:, 0]  # normal to the support line (null direction of t t^T)
        vals[nw + v] = n[0]
        rows.append(nw + nt + v)
        cols.append(nw + v)
        vals.append(n[1])
        vals[nw + nt + v] = 0.0
        fixed_val[nw + nt + v] = 0.0
    return sp.csr_matrix((vals, (rows, cols)), shape=(ndof, ndof))


def _element_product(arrays: PlateArrays, u: np.ndarray, n: int) -> np.ndarray:
    """``K u`` (n,) from the triangles' matrices: ``sum_e k_e u[dofs_e]`` scattered."""
    ku = np.einsum("eij,ej->ei", arrays.stiffness, u[arrays.dofs])
    return np.bincount(arrays.dofs.ravel(), weights=ku.ravel(), minlength=n)


def _free_system(arrays: PlateArrays, n: int, fixed: np.ndarray, u_fixed: np.ndarray,
                 f: np.ndarray) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray]:
    """``(K_ff (CSR), f_f - K_fd u_d, free)`` (:func:`._common.reduce_system`'s) from the
    triangles' matrices: only the entries between free unknowns are assembled.

    ``u_fixed`` (n,) holds the prescribed values at ``fixed`` (zero elsewhere)."""
    is_free = np.ones(n, dtype=bool)
    is_free[fixed] = False
    free = np.flatnonzero(is_free)
    # int32 where it fits: the index type scipy.sparse keeps (no converted copies)
    number = np.full(n, -1, dtype=np.int32 if n < 2**31 else np.int64)
    number[free] = np.arange(free.size)
    fd = number[arrays.dofs]  # (ne, m): free numbers, -1 where prescribed
    both = (fd[:, :, None] >= 0) & (fd[:, None, :] >= 0)
    k = arrays.stiffness
    rows = np.broadcast_to(fd[:, :, None], k.shape)[both]
    cols = np.broadcast_to(fd[:, None, :], k.shape)[both]
    kff = sp.csr_matrix((k[both], (rows, cols)), shape=(free.size, free.size))
    rhs = (f - _element_product(arrays, u_fixed, n))[free]
    return kff, rhs, free

