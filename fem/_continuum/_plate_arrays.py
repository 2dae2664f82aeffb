r"""The Arnold–Falk plate element's arrays in closed form, for all triangles at once.

:func:`flexure.fem._continuum._plate.solve_plate` assembled the element with scikit-fem
(two bases, three bilinear forms, the shear term as sparse products of element means):
the same matrices follow from each triangle's three barycentric gradients ``g_i``
(constant, ``sum_i g_i = 0``) and its area ``|T|``.

* Deflection ``w``, Crouzeix–Raviart: the basis function of the edge opposite vertex
  ``o`` is ``1 - 2 lambda_o``, its gradient ``-2 g_o``.  Edges in scikit-fem's local order
  ``(0, 1), (1, 2), (0, 2)`` (opposite vertices 2, 0, 1) and global numbering (edges sorted
  by their two vertex numbers, smaller first, as ``MeshTri.facets``).
* Rotations, Mini: ``lambda_i`` and the bubble ``b = 27 lambda_0 lambda_1 lambda_2``.
  With ``int lambda_0^a lambda_1^b lambda_2^c = 2 |T| a! b! c! / (a + b + c + 2)!``
  (e.g. Zienkiewicz & Taylor, *The Finite Element Method*, vol. 1, eq. 6.36):
  ``int grad lambda_i (x) grad b = 0`` (``b`` vanishes on the boundary),
  ``int grad b (x) grad b = 27^2 |T| / 180 sum_i g_i (x) g_i``, the element mean of
  ``lambda_i`` is 1/3 and of ``b`` is 27/60.
* Bending ``D int [theta_x,x^2 + theta_y,y^2 + 2 nu theta_x,x theta_y,y
  + (1 - nu)/2 (theta_x,y + theta_y,x)^2]`` and shear ``kappa G t |T|
  |grad w - P0 theta|^2`` as in :mod:`._plate`.

scikit-fem integrates the same polynomials exactly (the bubble's quartic product with
its order-4 rule), so both agree to round-off (``tests/fem/test_plate_arrays.py``).

Each bubble lives on one triangle, so its two unknowns are condensed statically
(:func:`condense_bubbles` in general, :func:`condensed_plate_arrays` in closed form; e.g.
Zienkiewicz & Taylor, vol. 1, sec. 10.7 on internal variables): every triangle's 11 x 11
matrix becomes the Schur complement on its 9 edge and vertex unknowns, exactly the same
minimum of the energy for those, with 40 % fewer unknowns and half the nonzeros in the
global system.  The bubbles carry no load (the
pressure loads ``w`` only), and the vertex values do not depend on them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import scipy.sparse as sp

__all__ = ["BUBBLE_MEAN", "PlateArrays", "PlateElement", "condense_bubbles",
           "condensed_plate_arrays", "edges", "plate_arrays", "plate_element"]

#: [True]: :func:`plate_element` uses the closed form; ``_CLOSED_FORM[:] = [False]``
#: switches to scikit-fem's quadrature (the reference the tests hold it to).
_CLOSED_FORM: list[bool] = [True]

#: The element mean of the Mini bubble ``27 lambda_0 lambda_1 lambda_2``.
BUBBLE_MEAN = 27.0 / 60.0
_BUBBLE_GRAD = 27.0**2 / 180.0  # int grad b (x) grad b = this |T| sum_i g_i (x) g_i
#: Opposite vertex of each local edge (0, 1), (1, 2), (0, 2).
_OPPOSITE = (2, 0, 1)
#: Local unknowns of each triangle's bubble (theta_x, theta_y), and the others.
_BUBBLE = np.array([6, 10])
_KEPT = np.array([0, 1, 2, 3, 4, 5, 7, 8, 9])


def edges(t: np.ndarray, nvertices: int) -> tuple[np.ndarray, np.ndarray]:
    """The edges of a triangulation, numbered as scikit-fem's ``MeshTri.facets``.

    Parameters
    ----------
    t : (3, ne) int
        Vertices of each triangle.
    nvertices : int

    Returns
    -------
    facets : (2, nedges) int64
        The two vertices of each edge, smaller first, edges in increasing order of that
        pair (lexicographic).
    t2f : (3, ne) int64
        Edge of each triangle's local edges ``(0, 1), (1, 2), (0, 2)``.
    """
    a = np.concatenate([t[0], t[1], t[0]]).astype(np.int64)
    b = np.concatenate([t[1], t[2], t[2]]).astype(np.int64)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    keys, inverse = np.unique(lo * nvertices + hi, return_inverse=True)
    facets = np.stack([keys // nvertices, keys % nvertices])
    return facets, inverse.reshape(3, -1)


@dataclass(frozen=True, eq=False)
class PlateArrays:
    """Every triangle's stiffness and shear map (:func:`plate_arrays`).

    Attributes
    ----------
    dofs : (ne, 11) int64
        Global unknowns of each triangle: its three edges' ``w`` (``t2f``), then
        ``theta_x`` at its three vertices and its bubble (``nw + t``, ``nw + nv + e``),
        then ``theta_y`` (``nw + nt + ...``), ``nt = nv + ne``.
    stiffness : (ne, 11, 11) float, N m/rad^2 per unknown pair
        Bending plus shear, symmetric.
    shear : (ne, 2, 11) float
        ``gamma_e = shear[e] @ u[dofs[e]]``: ``grad w - P0 theta`` on the triangle, rad.
    area : (ne,) float, m^2
    gradients : (ne, 3, 2) float, 1/m
        ``g_i``, the barycentric gradients.
    """

    dofs: np.ndarray
    stiffness: np.ndarray
    shear: np.ndarray
    area: np.ndarray
    gradients: np.ndarray


def plate_arrays(p: np.ndarray, t: np.ndarray, t2f: np.ndarray, nedges: int,
                 D: float, nu: float, alpha: float) -> PlateArrays:
    """The Arnold–Falk element's arrays of every triangle.

    Parameters
    ----------
    p : (2, nv) float, m
    t : (3, ne) int
    t2f : (3, ne) int
        From :func:`edges` (or ``MeshTri.t2f``).
    nedges : int
        Number of edges: the ``w`` unknowns come first.
    D : float, N m
        Bending stiffness ``E t^3 / (12 (1 - nu^2))``.
    nu : float
    alpha : float, N/m
        Shear stiffness ``kappa G t``.
    """
    area, g = _gradients(p, t)
    shear = _shear_map(g)
    k = np.matmul(np.transpose(shear, (0, 2, 1)), shear)
    k *= (alpha * area)[:, None, None]
    vertex, (b00, b11, b01) = _bending(g, area, D, nu)
    _add_vertex_bending(k, vertex, (3, 7))
    k[:, 6, 6] += b00
    k[:, 10, 10] += b11
    k[:, 6, 10] += b01
    k[:, 10, 6] += b01

    return PlateArrays(_dofs(t, t2f, nedges, p.shape[1]), k, shear, area, g)


def _gradients(p: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every triangle's area ``(ne,)`` and barycentric gradients ``g`` ``(ne, 3, 2)``."""
    ne = t.shape[1]
    x = p[:, t]  # (2, 3, ne)
    j00, j10 = x[0, 1] - x[0, 0], x[1, 1] - x[1, 0]  # J = [x1 - x0, x2 - x0]
    j01, j11 = x[0, 2] - x[0, 0], x[1, 2] - x[1, 0]
    det = j00 * j11 - j01 * j10
    area = 0.5 * np.abs(det)
    g = np.empty((ne, 3, 2))
    g[:, 1, 0], g[:, 1, 1] = j11 / det, -j01 / det  # grad lambda_1: first row of J^-1
    g[:, 2, 0], g[:, 2, 1] = -j10 / det, j00 / det
    g[:, 0] = -(g[:, 1] + g[:, 2])
    return area, g


def _shear_map(g: np.ndarray) -> np.ndarray:
    """``(ne, 2, 11)``: ``grad w - P0 theta`` of each triangle on its unknowns (x, then y):
    the Crouzeix-Raviart gradients of its edges' ``w`` and minus the element means of
    the Mini functions (1/3 at the vertices, :data:`BUBBLE_MEAN` for the bubble)."""
    gw = -2.0 * g[:, list(_OPPOSITE)]  # (ne, 3, 2): CR gradients, local edges
    mean = np.array([1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, BUBBLE_MEAN])
    shear = np.zeros((g.shape[0], 2, 11))
    shear[:, 0, :3], shear[:, 1, :3] = gw[:, :, 0], gw[:, :, 1]
    shear[:, 0, 3:7] = -mean
    shear[:, 1, 7:11] = -mean
    return shear


def _bending(g: np.ndarray, area: np.ndarray, D: float, nu: float
             ) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray],
                        tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """The bending term's blocks: between the vertices ``(theta_x theta_x, theta_y
    theta_y, theta_x theta_y)``, each ``(ne, 3, 3)``, and the bubble's 2 x 2 ``(b_xx,
    b_yy, b_xy)``, each ``(ne,)``.

    D int [...] over the triangle of the Mini functions a, b (3 vertices, bubble):
    int psi_a,k psi_b,l is |T| g_ak g_bl between vertices, 0 between a vertex and the
    bubble, and (27^2 / 180) |T| sum_i g_ik g_il for the bubble."""
    c = 0.5 * (1.0 - nu)
    gx, gy = g[:, :, 0], g[:, :, 1]
    da = D * area
    xx = da[:, None, None] * (gx[:, :, None] * gx[:, None, :])
    yy = da[:, None, None] * (gy[:, :, None] * gy[:, None, :])
    xy = da[:, None, None] * (gx[:, :, None] * gy[:, None, :])  # g_ax g_by
    bub = _BUBBLE_GRAD * da
    bxx = bub * np.einsum("ei,ei->e", gx, gx)
    byy = bub * np.einsum("ei,ei->e", gy, gy)
    bxy = bub * np.einsum("ei,ei->e", gx, gy)
    vertex = (xx + c * yy, yy + c * xx,
              nu * xy + c * np.transpose(xy, (0, 2, 1)))  # rows theta_x, columns theta_y
    return vertex, (bxx + c * byy, byy + c * bxx, (nu + c) * bxy)


def _add_vertex_bending(k: np.ndarray, vertex: tuple[np.ndarray, np.ndarray, np.ndarray],
                        at: tuple[int, int]) -> None:
    """Add :func:`_bending`'s vertex blocks to ``k`` (ne, m, m) in place, the three
    ``theta_x`` unknowns from local index ``at[0]``, the three ``theta_y`` from ``at[1]``."""
    kxx, kyy, kxy = vertex
    x, y = slice(at[0], at[0] + 3), slice(at[1], at[1] + 3)
    k[:, x, x] += kxx
    k[:, y, y] += kyy
    k[:, x, y] += kxy
    k[:, y, x] += np.transpose(kxy, (0, 2, 1))


def _dofs(t: np.ndarray, t2f: np.ndarray, nedges: int, nv: int) -> np.ndarray:
    """``(ne, 11)`` global unknowns of each triangle: its 3 edges' ``w``, then
    ``theta_x`` and ``theta_y`` of its 3 vertices and its bubble."""
    ne = t.shape[1]
    nt = nv + ne
    rot = np.empty((ne, 4), dtype=np.int64)
    rot[:, :3] = t.T
    rot[:, 3] = nv + np.arange(ne)
    return np.concatenate([t2f.T.astype(np.int64), nedges + rot, nedges + nt + rot], axis=1)


def condensed_plate_arrays(p: np.ndarray, t: np.ndarray, t2f: np.ndarray, nedges: int,
                           D: float, nu: float, alpha: float) -> PlateArrays:
    r"""The element of :func:`plate_arrays` with its bubbles condensed, in closed form:
    the result of :func:`condense_bubbles` (to round-off) without the 11 x 11 matrices.

    The bubble unknowns couple to the others through the shear term only (``int grad
    lambda_i (x) grad b = 0``), and each shear row holds its bubble with the same
    coefficient ``-beta`` (``beta`` = :data:`BUBBLE_MEAN`).  With the bubbles' bending
    block ``B_b`` (2 x 2) and ``a = kappa G t |T| beta^2``, their block is
    ``k_bb = a I + B_b`` and eliminating them leaves the shear map
    ``s_c -> Q s_c`` with ``Q = B_b (a I + B_b)^{-1}`` (symmetric: ``B_b`` and
    ``(a I + B_b)^{-1}`` commute), and the stiffness ``bending_cc + kappa G t |T|
    s_c^T Q s_c``: the shear modulus reduced, direction by direction, by how much the
    bubble's bending resists.

    Returns
    -------
    PlateArrays
        ``dofs`` (ne, 9) (``plate_arrays``' without the bubbles), ``stiffness``
        (ne, 9, 9) (symmetrised), ``shear`` (ne, 2, 9), ``area``, ``gradients``.
    """
    area, g = _gradients(p, t)
    vertex, (b00, b11, b01) = _bending(g, area, D, nu)  # B_b = [[b00, b01], [b01, b11]]
    a = alpha * area * BUBBLE_MEAN**2
    m00, m11 = a + b00, a + b11  # k_bb = a I + B_b
    det = m00 * m11 - b01 * b01
    q00 = (b00 * m11 - b01 * b01) / det  # Q = B_b k_bb^-1
    q11 = (b11 * m00 - b01 * b01) / det
    q01 = a * b01 / det
    s = _shear_map(g)[:, :, _KEPT]  # the shear map of the kept unknowns
    sc = np.empty_like(s)
    sc[:, 0] = q00[:, None] * s[:, 0] + q01[:, None] * s[:, 1]
    sc[:, 1] = q01[:, None] * s[:, 0] + q11[:, None] * s[:, 1]
    aa = (alpha * area)[:, None, None]
    k = aa * (s[:, 0, :, None] * sc[:, 0, None, :])
    k += aa * (s[:, 1, :, None] * sc[:, 1, None, :])
    _add_vertex_bending(k, vertex, (3, 6))
    k = 0.5 * (k + np.transpose(k, (0, 2, 1)))
    dofs = _dofs(t, t2f, nedges, p.shape[1])
    return PlateArrays(dofs[:, _KEPT], k, sc, area, g)


def condense_bubbles(a: PlateArrays) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every triangle's bubble unknowns condensed statically, by each 11 x 11 matrix's
    Schur complement: the general form of :func:`condensed_plate_arrays` (which
    :func:`plate_element` uses; the tests hold the two to each other).

    With ``k = [[k_cc, k_cb], [k_bc, k_bb]]`` (``b`` the two bubble unknowns, ``c`` the
    nine others), the bubbles that minimise the energy for given ``u_c`` and no bubble
    load are ``u_b = -X u_c``, ``X = k_bb^-1 k_bc``, and the energy is that of the Schur
    complement ``k_cc - k_cb X``; the shear map becomes ``s_c - s_b X``.

    Parameters
    ----------
    a : PlateArrays

    Returns
    -------
    dofs : (ne, 9) int64
        ``a.dofs`` without the bubbles.
    stiffness : (ne, 9, 9) float
        The Schur complements (symmetrised).
    shear : (ne, 2, 9) float
        ``gamma_e = shear[e] @ u[dofs[e]]`` with the bubbles condensed.
    """
    k = a.stiffness
    rows = k[:, _BUBBLE]  # (ne, 2, 11): the bubbles' rows, taken once
    kbb = rows[:, :, _BUBBLE]  # (ne, 2, 2), positive definite
    kbc = rows[:, :, _KEPT]  # (ne, 2, 9)
    det = kbb[:, 0, 0] * kbb[:, 1, 1] - kbb[:, 0, 1] * kbb[:, 1, 0]
    inv = np.empty_like(kbb)
    inv[:, 0, 0], inv[:, 1, 1] = kbb[:, 1, 1] / det, kbb[:, 0, 0] / det
    inv[:, 0, 1], inv[:, 1, 0] = -kbb[:, 0, 1] / det, -kbb[:, 1, 0] / det
    x = np.matmul(inv, kbc)
    kc = k[:, _KEPT[:, None], _KEPT] - np.matmul(np.transpose(kbc, (0, 2, 1)), x)
    kc = 0.5 * (kc + np.transpose(kc, (0, 2, 1)))
    sc = a.shear[:, :, _KEPT] - np.matmul(a.shear[:, :, _BUBBLE], x)
    return a.dofs[:, _KEPT], kc, sc


@dataclass(frozen=True, eq=False)
class PlateElement:
    """The element on one mesh: what :func:`._plate.solve_plate` needs.

    Attributes
    ----------
    nw, nt : int
        Unknowns of ``w`` (edges) and of each rotation component (vertices, then one
        bubble per triangle); the system has ``nw + 2 nt`` in that order.
    area : (ne,) float, m^2
    t2f : (3, ne) int
        Edge (``w`` unknown) of each triangle's local edges.
    rotation_dofs : (4, ne) int
        Rotation unknown (of one component) of each triangle's vertices and bubble.
    edge_midpoints : (2, nw) float, m
    condensed : (k,) int64
        Unknowns condensed statically into the others (:func:`condense_bubbles`; empty
        on scikit-fem's path): their rows and columns of ``K`` and columns of ``B`` are
        zero, a solve fixes them at zero, and ``at_vertices`` does not use them.
    at_vertices : callable
        ``at_vertices(w, theta_x, theta_y)``: from the unknowns (``w`` (nw,),
        ``theta_x``, ``theta_y`` (nt,)), ``w``, ``theta_x``, ``theta_y`` and the
        curvatures ``theta_x,x``, ``theta_y,y``, ``(theta_x,y + theta_y,x) / 2`` at each
        triangle's vertices, each (ne, 3).
    elements : PlateArrays or None
        The closed form's per-triangle arrays (``dofs`` (ne, m), ``stiffness``
        (ne, m, m), ``shear`` (ne, 2, m)), from which ``K`` and ``B`` are assembled, and
        from which a solve may assemble only the block it needs; None on scikit-fem's
        path.
    matrices : (K, B) or None
        scikit-fem's assembled matrices (None in closed form).

    ``K`` ((nw + 2 nt, nw + 2 nt) sparse float, CSR: bending plus shear stiffness) and
    ``B`` ((2 ne, nw + 2 nt) sparse float, CSR: ``grad w - P0 theta`` per triangle, x
    components, then y) are properties, assembled on first use.
    """

    nw: int
    nt: int
    area: np.ndarray
    t2f: np.ndarray
    rotation_dofs: np.ndarray
    edge_midpoints: np.ndarray
    condensed: np.ndarray
    at_vertices: Callable[[np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, ...]]
    elements: PlateArrays | None = None
    matrices: tuple[sp.csr_matrix, sp.csr_matrix] | None = None

    @cached_property
    def K(self) -> sp.csr_matrix:
        if self.matrices is not None:
            return self.matrices[0]
        assert self.elements is not None
        dofs, k = self.elements.dofs, self.elements.stiffness
        n, m = self.nw + 2 * self.nt, dofs.shape[1]
        rows = np.repeat(dofs, m, axis=1).ravel()
        cols = np.tile(dofs, (1, m)).ravel()
        return sp.csr_matrix((k.ravel(), (rows, cols)), shape=(n, n))

    @cached_property
    def B(self) -> sp.csr_matrix:
        if self.matrices is not None:
            return self.matrices[1]
        assert self.elements is not None
        dofs, shear = self.elements.dofs, self.elements.shear
        ne, m = dofs.shape
        return sp.csr_matrix((np.concatenate([shear[:, 0].ravel(), shear[:, 1].ravel()]),
                              (np.repeat(np.arange(2 * ne), m), np.tile(dofs.ravel(), 2))),
                             shape=(2 * ne, self.nw + 2 * self.nt))


def plate_element(mesh: Any, D: float, nu: float, alpha: float, intorder: int = 4, *,
                  condense: bool = True) -> PlateElement:
    """The Arnold–Falk element assembled on ``mesh`` (a ``skfem.MeshTri``).

    In closed form (:func:`plate_arrays`), its bubbles condensed
    (:func:`condensed_plate_arrays`) unless ``condense`` is False, where ``intorder >= 4``
    (scikit-fem's rule of that order is exact for every term), else with scikit-fem's
    bases and quadrature of order ``intorder``.  ``D``, ``nu``, ``alpha`` as in
    :func:`plate_arrays`.
    """
    if _CLOSED_FORM[0] and intorder >= 4:
        return _closed_form(mesh, D, nu, alpha, condense)
    return _quadrature(mesh, D, nu, alpha, intorder)


def _closed_form(mesh: Any, D: float, nu: float, alpha: float, condense: bool
                 ) -> PlateElement:
    p, t = mesh.p, mesh.t
    nv, ne = p.shape[1], t.shape[1]
    facets, t2f = edges(t, nv)
    nw, nt = facets.shape[1], nv + ne
    a = (condensed_plate_arrays if condense else plate_arrays)(p, t, t2f, nw, D, nu, alpha)
    bubble = nv + np.arange(ne)  # each triangle's bubble, of each rotation component
    rotation_dofs = np.vstack([t, bubble]).astype(np.int64)
    condensed = (np.concatenate([nw + bubble, nw + nt + bubble]) if condense
                 else np.zeros(0, dtype=np.int64))
    g = a.gradients

    def at_vertices(w: np.ndarray, tx: np.ndarray, ty: np.ndarray
                    ) -> tuple[np.ndarray, ...]:
        we = w[t2f]  # (3, ne): local edges (0, 1), (1, 2), (0, 2)
        # phi_edge(vertex) = 1 - 2 lambda_opposite(vertex): -1 at the opposite vertex
        wv = np.stack([we[0] - we[1] + we[2], we[0] + we[1] - we[2],
                       -we[0] + we[1] + we[2]], axis=1)
        vx, vy = tx[t].T, ty[t].T  # (ne, 3); the bubble and its gradient vanish at
        # the vertices: the curvatures there are those of the linear part
        sx = np.einsum("ei,eik->ek", vx, g)
        sy = np.einsum("ei,eik->ek", vy, g)
        const = (sx[:, 0], sy[:, 1], 0.5 * (sx[:, 1] + sy[:, 0]))
        return (wv, vx, vy, *(np.repeat(c[:, None], 3, axis=1) for c in const))

    mid = 0.5 * (p[:, facets[0]] + p[:, facets[1]])
    return PlateElement(nw, nt, a.area, t2f, rotation_dofs, mid, condensed, at_vertices,
                        elements=a)


def _quadrature(mesh: Any, D: float, nu: float, alpha: float, intorder: int
                ) -> PlateElement:
    from skfem import BilinearForm, CellBasis, ElementTriCR, ElementTriMini, asm

    from flexure.fem._continuum._common import basis_at_local_nodes

    bw = CellBasis(mesh, ElementTriCR(), intorder=intorder)
    bt = CellBasis(mesh, ElementTriMini(), intorder=intorder)
    nw, nt = bw.N, bt.N
    c = (1 - nu) / 2

    @BilinearForm
    def kxx(u: Any, v: Any, _: Any) -> Any:
        return D * (u.grad[0] * v.grad[0] + c * u.grad[1] * v.grad[1])

    @BilinearForm
    def kyy(u: Any, v: Any, _: Any) -> Any:
        return D * (u.grad[1] * v.grad[1] + c * u.grad[0] * v.grad[0])

    @BilinearForm
    def kxy(u: Any, v: Any, _: Any) -> Any:  # rows: theta_x test v, columns: theta_y trial u
        return D * (nu * v.grad[0] * u.grad[1] + c * v.grad[1] * u.grad[0])

    Kxx, Kyy, Kxy = asm(kxx, bt), asm(kyy, bt), asm(kxy, bt)
    Zw = sp.csr_matrix((nw, nw))
    Kb = sp.bmat([[Zw, None, None], [None, Kxx, Kxy], [None, Kxy.T, Kyy]], format="csr")
    gwx, gwy = _mean_matrix(bw, grad=True)
    (pt,) = _mean_matrix(bt, grad=False)
    zero = sp.csr_matrix(pt.shape)
    B = sp.bmat([[gwx, -pt, zero], [gwy, zero, -pt]], format="csr")
    area = bt.dx.sum(axis=1)
    Ks = B.T @ sp.diags(np.tile(alpha * area, 2)) @ B
    K = (Kb + Ks).tocsr()
    vloc = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    bwv = basis_at_local_nodes(mesh, ElementTriCR(), vloc)
    btv = basis_at_local_nodes(mesh, ElementTriMini(), vloc)

    def at_vertices(w: np.ndarray, tx: np.ndarray, ty: np.ndarray
                    ) -> tuple[np.ndarray, ...]:
        ix, iy = btv.interpolate(tx), btv.interpolate(ty)
        return (np.asarray(bwv.interpolate(w)), np.asarray(ix), np.asarray(iy),
                ix.grad[0], iy.grad[1], 0.5 * (ix.grad[1] + iy.grad[0]))

    return PlateElement(nw, nt, area, mesh.t2f, bt.element_dofs, bw.doflocs,
                        np.zeros(0, dtype=np.int64), at_vertices, matrices=(K, B))


def _mean_matrix(basis: Any, grad: bool) -> list[sp.csr_matrix]:
    """Element means of basis values (or gradient components): list of (ne, N) matrices."""
    ne = basis.nelems
    area = basis.dx.sum(axis=1)
    comps = 2 if grad else 1
    out = []
    for c in range(comps):
        vals = np.empty((basis.Nbfun, ne))
        for i in range(basis.Nbfun):
            phi = basis.basis[i][0]
            v = phi.grad[c] if grad else np.asarray(phi)
            vals[i] = (v * basis.dx).sum(axis=1) / area
        rows = np.broadcast_to(np.arange(ne), vals.shape)
        out.append(sp.csr_matrix((vals.ravel(), (rows.ravel(), basis.element_dofs.ravel())),
                                 shape=(ne, basis.N)))
    return out
