"""Shared builders for the frame tests (cantilevers, a zig-zag network), with sanity tests."""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import NDArray

from flexure.fem import FrameLoadCase, FrameModel, RectangularSection

E = 193e9
NU = 0.3
G = E / (2.0 * (1.0 + NU))
RHO = 7900.0
L = 1e-3
SEC = RectangularSection(1e-4, 38e-6)


def cantilever(
    n: int = 10,
    length: float = L,
    section: RectangularSection = SEC,
    *,
    rho: float = RHO,
    shear_deformation: bool = False,
    q: NDArray[np.float64] | None = None,
    c: NDArray[np.float64] | None = None,
    local_strain: str = "shallow_arch",
) -> FrameModel:
    """Straight beam along x from the origin (optionally rigidly moved: x -> Q x + c)."""
    q = np.eye(3) if q is None else q
    c = np.zeros(3) if c is None else c
    nodes = np.zeros((n + 1, 3))
    nodes[:, 0] = np.linspace(0.0, length, n + 1)
    el = np.c_[np.arange(n), np.arange(1, n + 1)]
    return FrameModel(
        nodes @ q.T + c, el, section, E, G, rho=rho, orientation=q @ [0.0, 0.0, 1.0],
        shear_deformation=shear_deformation, local_strain=local_strain,  # type: ignore[arg-type]
    )  # fmt: skip


def zigzag(
    q: NDArray[np.float64] | None = None,
    c: NDArray[np.float64] | None = None,
    n_per_beam: int = 4,
) -> tuple[FrameModel, int, list[int]]:
    """Small planar zig-zag: 4 beams at +-30 deg to y, short connectors, a rigid pad.

    Returns the model (rigidly moved by ``Q, c``), the pad master node and clamped nodes.
    The pad master sits on the x axis (the intended rotation axis), off the beams.
    """
    q = np.eye(3) if q is None else q
    c = np.zeros(3) if c is None else c
    pts: list[list[float]] = [[0.0, 0.0, 0.0]]  # master of the pad
    el: list[tuple[int, int]] = []
    sec: list[RectangularSection] = []
    beam = RectangularSection(1e-4, 38e-6)
    conn = RectangularSection(2e-4, 38e-6)
    start = [2e-4, -4e-4, 0.0]
    pts.append(start)
    pad = [0, 1]
    prev = 1
    for k in range(4):
        ang = math.radians(30.0) * (1 if k % 2 == 0 else -1)
        d = np.array([math.sin(ang), math.cos(ang), 0.0]) * (1 if k % 2 == 0 else -1)
        p0 = np.array(pts[prev])
        for j in range(1, n_per_beam + 1):
            pts.append(list(p0 + d * L * j / n_per_beam))
            el.append((prev, len(pts) - 1))
            sec.append(beam)
            prev = len(pts) - 1
        if k < 3:  # connector along +x
            pts.append(list(np.array(pts[prev]) + np.array([1.5e-4, 0.0, 0.0])))
            el.append((prev, len(pts) - 1))
            sec.append(conn)
            prev = len(pts) - 1
    nodes = np.array(pts) @ q.T + c
    model = FrameModel(
        nodes, np.array(el), sec, E, G, rho=RHO, orientation=q @ [0.0, 0.0, 1.0],
        rigid_bodies=[pad],
    )  # fmt: skip
    return model, 0, [prev]


def random_rotation(rng: np.random.Generator) -> NDArray[np.float64]:
    """Uniform random proper rotation (QR of a Gaussian matrix)."""
    a, r = np.linalg.qr(rng.normal(size=(3, 3)))
    a = a * np.sign(np.diag(r))
    if np.linalg.det(a) < 0:
        a[:, 0] *= -1.0
    return a


def rotation_case(
    model: FrameModel, master: int, clamped: list[int], theta: NDArray[np.float64]
) -> FrameLoadCase:
    """Clamp ``clamped``; turn ``master`` by the rotation vector ``theta`` about itself."""
    return FrameLoadCase.create(
        model.n_nodes, clamped=clamped, prescribed={master: np.r_[0.0, 0.0, 0.0, theta]}
    )


def test_builders_are_consistent() -> None:
    m = cantilever(4)
    assert m.n_elements == 4 and np.isclose(m.lengths.sum(), L, rtol=1e-14)
    z, master, cl = zigzag()
    assert z.master[1] == master and cl == [z.n_nodes - 1]
    q = random_rotation(np.random.default_rng(0))
    assert np.allclose(q @ q.T, np.eye(3), atol=1e-14) and np.isclose(np.linalg.det(q), 1.0)


def serpentine(n_per_beam: int = 8, n_beams: int = 8) -> tuple[FrameModel, int, list[int]]:
    """Centred serpentine pivot (pivot-layout-notes.md): 2 mirrored branches of ``n_beams``
    beams 1 mm x 0.1 mm x 38 um spanning y in [-L/2, L/2], pitch 0.2 mm, joined by 0.2 mm
    connectors; central rigid pad (master 0 on the x axis), outer ends clamped."""
    pitch = 2e-4
    pts: list[list[float]] = [[0.0, 0.0, 0.0]]
    el: list[tuple[int, int]] = []
    pad, clamped = [0], []
    for side in (1.0, -1.0):
        prev = -1
        for k in range(n_beams):
            x = side * pitch * (k + 1)
            ys = np.linspace(-L / 2, L / 2, n_per_beam + 1)
            if k % 2:
                ys = ys[::-1]
            ids = []
            for y in ys:
                pts.append([x, float(y), 0.0])
                ids.append(len(pts) - 1)
            if k == 0:
                pad.append(ids[0])
            else:
                pts.append([x - side * pitch / 2, float(ys[0]), 0.0])
                el += [(prev, len(pts) - 1), (len(pts) - 1, ids[0])]
            el += list(itertools.pairwise(ids))
            prev = ids[-1]
        clamped.append(prev)
    model = FrameModel(
        np.array(pts), np.array(el), SEC, E, G, rho=RHO, orientation=(0, 0, 1), rigid_bodies=[pad]
    )
    return model, 0, clamped


def rigid_serpentine(
    n_beams: int = 8, n_per_beam: int = 8, n_per_link: int = 2
) -> tuple[FrameModel, int, list[int]]:
    """Serpentine pivot with rigid connector pads (the layout of the paper's pivot).

    Per side (mirrored x -> -x): ``n_beams`` beams 1 mm x 0.1 mm x 38 um along y at
    x = 0.45, 0.65, ... mm, each between two rigid connector pads (master at y = +-0.55 mm,
    slaves at the beam end 50 um inward along y and at the link ends 50 um along x); 0.1 mm
    links (same section) join the pads alternately at the bottom and top. The central output
    pad (master 0 on the x axis) reaches the first links through 0.63 mm rigid arms; the
    outer ends attach to clamped pads (masters on the x axis at x = +-2.3 mm). Returns the
    model, the output master and the clamped masters.
    """
    pitch, half, inset, lk = 2e-4, 5.5e-4, 5e-5, 1e-4
    pts: list[list[float]] = [[0.0, 0.0, 0.0]]
    bodies: list[list[int]] = [[0]]
    el: list[tuple[int, int]] = []
    clamped: list[int] = []

    def node(p: list[float]) -> int:
        pts.append(p)
        return len(pts) - 1

    def chain(a: int, b: int, n: int) -> None:
        pa, pb = np.array(pts[a]), np.array(pts[b])
        prev = a
        for k in range(1, n):
            nxt = node(list(pa + (pb - pa) * k / n))
            el.append((prev, nxt))
            prev = nxt
        el.append((prev, b))

    for side in (1.0, -1.0):
        x0 = side * (0.45e-3 - pitch)  # the output arm ends one link before the first beam
        link_from = node([x0 + side * (pitch / 2 - lk / 2 - inset), -half, 0.0])
        bodies[0].append(link_from)
        y_start = -half
        for k in range(n_beams):
            x = side * 0.45e-3 + side * pitch * k
            y_end = -y_start
            m1 = node([x, y_start, 0.0])
            s_link = node([x - side * inset, y_start, 0.0])
            s_beam1 = node([x, y_start - np.sign(y_start) * inset, 0.0])
            m2 = node([x, y_end, 0.0])
            s_beam2 = node([x, y_end - np.sign(y_end) * inset, 0.0])
            s_next = node([x + side * inset, y_end, 0.0])
            bodies += [[m1, s_link, s_beam1], [m2, s_beam2, s_next]]
            chain(link_from, s_link, n_per_link)
            chain(s_beam1, s_beam2, n_per_beam)
            link_from, y_start = s_next, y_end
        ground = node([side * 2.3e-3, 0.0, 0.0])
        s_ground = node([side * (2.3e-3 - 0.3e-3), y_start, 0.0])
        bodies.append([ground, s_ground])
        chain(link_from, s_ground, n_per_link)
        clamped.append(ground)
    model = FrameModel(
        np.array(pts), np.array(el), SEC, E, G, rho=RHO, orientation=(0, 0, 1),
        rigid_bodies=bodies,
    )  # fmt: skip
    return model, 0, clamped
