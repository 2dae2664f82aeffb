"""Beam-network model, load case and point-mass definitions (frozen dataclasses).

DOF convention: 6 per node, ``(ux, uy, uz, rx, ry, rz)`` in global axes; translations in m,
rotations in rad (linear: small rotation components; nonlinear: see :class:`FrameLoadCase`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexure.fem._errors import ModelError
from flexure.fem._frame._elements import LOCAL7, element_frames, local_mass, local_stiffness
from flexure.fem._frame._sections import GeneralSection, RectangularSection

__all__ = ["FrameLoadCase", "FrameModel", "FramePointMass"]

Section = RectangularSection | GeneralSection
_F = NDArray[np.float64]
_I = NDArray[np.int64]


def _per_element(value: ArrayLike, m: int, name: str) -> _F:
    a = np.asarray(value, dtype=float)
    if a.ndim == 0:
        a = np.full(m, float(a))
    if a.shape != (m,):
        raise ModelError(f"{name} must be a scalar or shape ({m},), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ModelError(f"{name} must be finite")
    return a


def _frozen(a: NDArray[Any]) -> NDArray[Any]:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class FrameModel:
    """A 3D beam network.

    Parameters
    ----------
    nodes : (n, 3) float, m
        Node coordinates.
    elements : (m, 2) int
        Node indices of each two-node beam element.
    sections : Section or sequence of m Sections
        :class:`RectangularSection` or :class:`GeneralSection`, one for all or one per element.
    E, G : float or (m,) float, Pa
        Young's and shear moduli.
    rho : float or (m,) float, kg/m^3
        Density (for the consistent mass matrix); 0 by default.
    orientation : (3,) or (m, 3) float, optional
        Reference vector per element: local z is its part normal to the element axis, local
        y = z x x. Default: global z, or global x for elements parallel to z.
    shear_deformation : bool
        Timoshenko (shear-flexible) bending stiffness when True (needs shear areas).
    rigid_links : (k, 2) int, optional
        Rows ``(master, slave)``: the slave node moves rigidly with the master, exactly also
        in the nonlinear solver (``x_s = x_m + R_m (X_s - X_m)``, ``R_s = R_m``). Chains are
        resolved to the ultimate master; a slave may not have supports (constrain the master).
    rigid_bodies : sequence of sequences of int, optional
        Each a set of nodes moving as one rigid body; its first node is the master.
    local_strain : {"shallow_arch", "linear"}
        Axial strain of the co-rotational element: ``"shallow_arch"`` adds the bending
        contribution ``(1/30)(2 t1^2 - t1 t2 + 2 t2^2)`` of each plane (Crisfield 1991, vol. 1,
        §7.3), which removes the O(theta_e^2) chord-length error of the linear local element
        (32-element cantilever under an end moment, theta = pi: tip error 3e-8 L instead of
        2.6e-4 L).
        The linear analysis is the same for both.

    Attributes (derived)
    --------------------
    frames : (m, 3, 3) float
        Initial element triads (columns local x, y, z).
    lengths : (m,) float, m
    master : (n,) int
        Independent node driving each node (itself if not a slave).
    """

    nodes: _F
    elements: _I
    sections: Section | Sequence[Section]
    E: float | _F
    G: float | _F
    rho: float | _F = 0.0
    orientation: _F | None = None
    shear_deformation: bool = False
    rigid_links: _I | Sequence[Sequence[int]] = ()
    rigid_bodies: Sequence[Sequence[int]] = ()
    local_strain: Literal["shallow_arch", "linear"] = "shallow_arch"
    frames: _F = field(init=False, repr=False)
    lengths: _F = field(init=False, repr=False)
    master: _I = field(init=False, repr=False)
    props: dict[str, _F] = field(init=False, repr=False)
    _cache: dict[Any, Any] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        nodes = np.asarray(self.nodes, dtype=float)
        if nodes.ndim != 2 or nodes.shape[1] != 3 or not np.all(np.isfinite(nodes)):
            raise ModelError(f"nodes must be a finite (n, 3) array, got shape {nodes.shape}")
        n = nodes.shape[0]
        el = np.asarray(self.elements)
        if el.size == 0:
            el = el.reshape(0, 2)
        if el.ndim != 2 or el.shape[1] != 2 or not np.issubdtype(el.dtype, np.integer):
            raise ModelError(f"elements must be an (m, 2) int array, got {el.shape} {el.dtype}")
        el = el.astype(np.int64)
        if el.size and (el.min() < 0 or el.max() >= n):
            raise ModelError("element node index out of range")
        m = el.shape[0]
        secs = self.sections
        seclist = (
            [secs] * m if isinstance(secs, RectangularSection | GeneralSection) else list(secs)
        )
        if len(seclist) != m:
            raise ModelError(f"need 1 or {m} sections, got {len(seclist)}")
        E = _per_element(self.E, m, "E")
        G = _per_element(self.G, m, "G")
        rho = _per_element(self.rho, m, "rho")
        if np.any(E <= 0) or np.any(G <= 0) or np.any(rho < 0):
            raise ModelError("E and G must be positive and rho non-negative")
        if self.orientation is None:
            d = nodes[el[:, 1]] - nodes[el[:, 0]]
            dn = d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-300)
            orient = np.tile([0.0, 0.0, 1.0], (m, 1))
            orient[np.abs(dn[:, 2]) > 0.999] = [1.0, 0.0, 0.0]
        else:
            orient = np.broadcast_to(np.asarray(self.orientation, dtype=float), (m, 3)).copy()
        frames, lengths = element_frames(nodes, el, orient)

        def col(name: str, default: float = np.nan) -> _F:
            vals = [getattr(s, name, None) for s in seclist]
            return np.array([default if v is None else float(v) for v in vals], dtype=float)

        A, Iy, Iz, J = col("area"), col("Iy"), col("Iz"), col("J")
        ip = col("polar_inertia")
        ip = np.where(np.isnan(ip), Iy + Iz, ip)
        asy, asz = col("shear_area_y", np.inf), col("shear_area_z", np.inf)
        if self.shear_deformation:
            phi_y = 12.0 * E * Iz / (G * asy * lengths**2)
            phi_z = 12.0 * E * Iy / (G * asz * lengths**2)
        else:
            phi_y = phi_z = np.zeros(m)
        props = {
            "E": E, "G": G, "rho": rho, "A": A, "Iy": Iy, "Iz": Iz, "J": J, "Ip": ip,
            "phi_y": phi_y, "phi_z": phi_z,
            "width": col("width"), "thickness": col("thickness"),
            "alpha": col("alpha"), "alpha_short": col("alpha_short"),
            "EA": E * A,
        }  # fmt: skip
        k12 = local_stiffness(lengths, E, G, A, Iy, Iz, J, phi_y, phi_z)
        props["K12"] = k12
        props["K7"] = np.ascontiguousarray(k12[:, LOCAL7[:, None], LOCAL7[None, :]])
        props["M12"] = local_mass(lengths, rho, A, Iy, Iz, ip)
        if self.local_strain not in ("shallow_arch", "linear"):
            raise ModelError(f"unknown local_strain {self.local_strain!r}")
        master = self._resolve_masters(n)
        object.__setattr__(self, "nodes", _frozen(nodes))
        object.__setattr__(self, "elements", _frozen(el))
        object.__setattr__(self, "sections", tuple(seclist))
        object.__setattr__(self, "E", _frozen(E))
        object.__setattr__(self, "G", _frozen(G))
        object.__setattr__(self, "rho", _frozen(rho))
        object.__setattr__(self, "orientation", _frozen(orient))
        object.__setattr__(self, "frames", _frozen(frames))
        object.__setattr__(self, "lengths", _frozen(lengths))
        object.__setattr__(self, "master", _frozen(master))
        object.__setattr__(self, "props", {k: _frozen(v) for k, v in props.items()})
        object.__setattr__(self, "_cache", {})

    def _resolve_masters(self, n: int) -> _I:
        parent = np.full(n, -1, dtype=np.int64)
        pairs: list[tuple[int, int]] = []
        links = np.asarray(self.rigid_links, dtype=np.int64)
        if links.size:
            if links.ndim != 2 or links.shape[1] != 2:
                raise ModelError("rigid_links must be a (k, 2) int array of (master, slave)")
            pairs += [(int(a), int(b)) for a, b in links]
        for body in self.rigid_bodies:
            body = [int(i) for i in body]
            pairs += [(body[0], s) for s in body[1:]]
        for mst, slv in pairs:
            if not (0 <= mst < n and 0 <= slv < n) or mst == slv:
                raise ModelError(f"bad rigid link (master {mst}, slave {slv})")
            if parent[slv] != -1 and parent[slv] != mst:
                raise ModelError(f"node {slv} is a slave of two masters")
            parent[slv] = mst
        root = np.arange(n, dtype=np.int64)
        for i in np.flatnonzero(parent >= 0):
            j, steps = int(i), 0
            while parent[j] >= 0:
                j = int(parent[j])
                steps += 1
                if steps > n:
                    raise ModelError("cyclic rigid links")
            root[i] = j
        return root

    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return int(self.nodes.shape[0])

    @property
    def n_elements(self) -> int:
        """Number of elements."""
        return int(self.elements.shape[0])


@dataclass(frozen=True, eq=False)
class FrameLoadCase:
    """Supports, prescribed motions and nodal loads.

    Parameters
    ----------
    fixed : (n, 6) bool
        DOFs whose value is prescribed (supports and imposed motions).
    prescribed : (n, 6) float, m and rad
        Values of the fixed DOFs (ignored elsewhere). Linear analysis: small displacements
        and rotation components. Nonlinear analysis: translations are scaled by the load
        factor exactly, ``x = X + lambda u``; a node whose three rotations are all fixed gets
        exactly ``R = exp(lambda theta)`` with ``theta`` its rotation *vector* (e.g.
        ``(pi/3, 0, 0)`` is 60 degrees about x); if only some rotations of a node are fixed,
        those components of the spatial spin increments are imposed (exact for zero values
        and for rotations about a fixed axis).
    forces : (n, 6) float, N and N m
        Nodal forces and moments in global axes (dead loads, scaled by the load factor).
    """

    fixed: NDArray[np.bool_]
    prescribed: _F
    forces: _F

    def __post_init__(self) -> None:
        fixed = np.asarray(self.fixed, dtype=bool)
        n = fixed.shape[0]
        vals = np.asarray(self.prescribed, dtype=float)
        forces = np.asarray(self.forces, dtype=float)
        for name, a in (("fixed", fixed), ("prescribed", vals), ("forces", forces)):
            if a.shape != (n, 6):
                raise ModelError(f"{name} must have shape ({n}, 6), got {a.shape}")
        vals = np.where(fixed, vals, 0.0)
        if not (np.all(np.isfinite(vals)) and np.all(np.isfinite(forces))):
            raise ModelError("prescribed values and forces must be finite")
        object.__setattr__(self, "fixed", _frozen(fixed))
        object.__setattr__(self, "prescribed", _frozen(vals))
        object.__setattr__(self, "forces", _frozen(forces))

    @classmethod
    def create(
        cls,
        n_nodes: int,
        *,
        clamped: Iterable[int] = (),
        fixed: Mapping[int, Iterable[int]] | None = None,
        prescribed: Mapping[int, ArrayLike] | None = None,
        forces: Mapping[int, ArrayLike] | None = None,
    ) -> FrameLoadCase:
        """Build a load case from per-node dictionaries.

        Parameters
        ----------
        n_nodes : int
        clamped : iterable of int
            Nodes with all six DOFs fixed at zero.
        fixed : mapping node -> iterable of DOF indices (0..5)
            DOFs fixed at zero.
        prescribed : mapping node -> (6,) float, m and rad
            Imposed values; ``nan`` entries stay free.
        forces : mapping node -> (6,) float, N and N m
        """
        fx = np.zeros((n_nodes, 6), dtype=bool)
        val = np.zeros((n_nodes, 6))
        f = np.zeros((n_nodes, 6))
        for i in clamped:
            fx[i] = True
        for i, dofs in (fixed or {}).items():
            fx[i, list(dofs)] = True
        for i, v in (prescribed or {}).items():
            v = np.asarray(v, dtype=float).reshape(6)
            mask = ~np.isnan(v)
            fx[i, mask] = True
            val[i, mask] = v[mask]
        for i, v in (forces or {}).items():
            f[i] += np.asarray(v, dtype=float).reshape(6)
        return cls(fx, val, f)


@dataclass(frozen=True)
class FramePointMass:
    """Lumped mass and rotary inertia attached to a node (for modal analysis).

    Parameters
    ----------
    node : int
    mass : float, kg
    inertia : (3,) or (3, 3) float, kg m^2, optional
        Rotary inertia about the node in global axes (diagonal or full, symmetric).
    """

    node: int
    mass: float
    inertia: Sequence[float] | Sequence[Sequence[float]] | _F | None = None

    def matrix(self) -> _F:
        """The (6, 6) nodal mass matrix, kg and kg m^2."""
        out = np.zeros((6, 6))
        out[:3, :3] = float(self.mass) * np.eye(3)
        if self.inertia is not None:
            j = np.asarray(self.inertia, dtype=float)
            out[3:, 3:] = np.diag(j) if j.shape == (3,) else j.reshape(3, 3)
        return out
