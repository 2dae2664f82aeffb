"""Write the files of a design: cut files, solids, FE meshes and a drawing."""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from flexure import geometry
from flexure._errors import DesignError
from flexure._resources import ResourceEstimate, check_resources
from flexure._validate import check_layers, check_length
from flexure.design._layout import Layout, layout
from flexure.design._pivots import LeafPivot, PivotDesign, SerpentinePivot
from flexure.design._summary import outline
from flexure.geometry._estimate import BYTES_PER_TRIANGLE

__all__ = ["EXPORT_FORMATS", "default_fillet_mesh_size", "default_mesh_size", "export",
           "fillet_refinement", "mesh_regions", "mesh_resources", "pivot_meshes"]

#: What :func:`export` can write.
EXPORT_FORMATS = ("dxf", "svg", "stl", "mesh", "png")

#: Solid files and their length unit: STL and PLY carry none and shops read mm; glTF
#: (GLB) is defined in metres, so viewers show it at size only in m.
SOLID_UNITS: tuple[tuple[str, Literal["m", "mm"]], ...] = (
    ("stl", "mm"), ("ply", "mm"), ("glb", "m"))


def default_mesh_size(design: PivotDesign) -> float:
    """Default FE mesh size, m: a quarter of the narrowest beam or gap."""
    if isinstance(design, SerpentinePivot):
        return min(design.beam_width, design.gap) / 4
    if isinstance(design, LeafPivot):
        return design.width / 4
    raise TypeError(design)  # pragma: no cover


#: Fillet edge of the default mesh, in fillet radii (r / 4: the plate's peak von Mises
#: within ~1 % of a uniform mesh of that size; see tests/flexure/test_fillet_mesh.py).
FILLET_ELEMENTS_PER_RADIUS = 4.0


def default_fillet_mesh_size(design: PivotDesign, mesh_size: float | None = None
                             ) -> float | None:
    """Default element edge on the fillets, m (None: sharp corners, nothing to refine).

    ``fillet_radius / 4`` at the default mesh size, scaled with ``mesh_size`` when a
    finer or coarser mesh is asked for (so that mesh studies refine the fillets too),
    and never coarser than the mesh itself.
    """
    r = design.fillet_radius
    if r <= 0:
        return None
    h0 = default_mesh_size(design)
    h = h0 if mesh_size is None else float(mesh_size)
    return min(h, r / FILLET_ELEMENTS_PER_RADIUS * h / h0)


def fillet_refinement(design: PivotDesign, mesh_size: float,
                      fillet_mesh_size: float | None, refine: bool = True
                      ) -> tuple[float | None, float]:
    """``(arc_edge, arc_radius_max)`` for :func:`geometry.mesh_outline`, m.

    ``fillet_mesh_size`` None: :func:`default_fillet_mesh_size`.  ``arc_edge`` is
    None (uniform mesh) if ``refine`` is False, the design has sharp corners or the
    fillet size is not finer than ``mesh_size``.
    """
    if not refine:
        return None, math.inf
    f = default_fillet_mesh_size(design, mesh_size) if fillet_mesh_size is None \
        else check_length("fillet_mesh_size", fillet_mesh_size)
    if f is None or design.fillet_radius <= 0 or f >= mesh_size:
        return None, math.inf
    # Arcs up to the fillet radius (kerf compensation makes inner fillets smaller);
    # the pads' bolt holes are larger and keep the coarse mesh.
    return f, design.fillet_radius * (1 + 1e-6)


def mesh_regions(lay: Layout) -> dict[str, NDArray[np.float64]]:
    """Named pad polygons for mesh tagging: ``output``, ``base-0``, ``base-1``, ..."""
    regions: dict[str, NDArray[np.float64]] = {}
    for role, polys in lay.regions.items():
        for i, poly in enumerate(polys):
            regions[role if role == "output" else f"{role}-{i}"] = poly
    return regions


def pivot_meshes(design: PivotDesign, mesh_size: float | None = None,
                 layers: int = 2, fillet_mesh_size: float | None = None,
                 refine_fillets: bool = False, layer_grading: float = 1.0
                 ) -> tuple[geometry.TriMesh2D, geometry.TetMesh]:
    """Return the 2D triangle mesh and 3D tetrahedral mesh of a design, pads tagged.

    Parameters
    ----------
    design : PivotDesign
    mesh_size : float, m, optional
        Largest element edge (default :func:`default_mesh_size`).
    layers : int
        Element layers through the thickness, in [1, 16] (as the solid model's
        :class:`~flexure.SolidModelOptions`).
    fillet_mesh_size : float, m, optional
        Element edge on the fillets with ``refine_fillets`` (default
        :func:`default_fillet_mesh_size`).
    refine_fillets : bool
        Grade the mesh from ``fillet_mesh_size`` at the fillets (default: uniform).
    layer_grading : float
        Ratio of the thickest (middle) to the thinnest (surface) layer, in [1, 100], 1
        with <= 2 layers (:func:`geometry.layer_levels`; default 1: uniform).

    Raises
    ------
    DesignError
        A value out of range (``field`` names it).
    """
    h = default_mesh_size(design) if mesh_size is None else mesh_size
    if not (np.isfinite(h) and h > 0):
        raise DesignError(f"mesh_size = {h!r} must be a finite length > 0", field="mesh_size")
    layers, layer_grading = check_layers(layers, layer_grading)
    lay = layout(design)
    out = outline(design, lay=lay)
    arc_edge, arc_radius = fillet_refinement(design, h, fillet_mesh_size, refine_fillets)
    check_resources(mesh_resources(out, h, layers, arc_edge, arc_radius))
    tri = geometry.mesh_outline(out, h, regions=mesh_regions(lay),
                                arc_edge=arc_edge, arc_radius_max=arc_radius)
    return tri, geometry.extrude_mesh(tri, design.thickness, layers=layers,
                                      grading=layer_grading)


#: Peak memory per tetrahedron of the extruded mesh and its VTU/XDMF/MSH writers.
BYTES_PER_TET = 400


def mesh_resources(sheet: geometry.Outline, mesh_size: float, layers: int,
                   arc_edge: float | None = None, arc_radius_max: float = math.inf
                   ) -> ResourceEstimate:
    """Expected size of :func:`pivot_meshes` (triangles + tetrahedra, memory), unbuilt."""
    est = geometry.estimate_mesh(sheet, mesh_size, arc_edge=arc_edge,
                                 arc_radius_max=arc_radius_max)
    tets = 3 * layers * est.triangles
    return ResourceEstimate(what="FE mesh", elements=est.triangles + tets, dof=0,
                            memory=BYTES_PER_TRIANGLE * est.triangles + BYTES_PER_TET * tets)


def _check_writable(folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    fd, probe = tempfile.mkstemp(prefix=".flexure-probe-", dir=folder)
    os.close(fd)
    os.unlink(probe)


def export(design: PivotDesign, out_dir: str | os.PathLike[str], *,
           formats: Sequence[str] = EXPORT_FORMATS, name: str = "pivot",
           mesh_size: float | None = None, layers: int = 2, layer_grading: float = 1.0,
           fillet_mesh_size: float | None = None, refine_fillets: bool = False
           ) -> list[Path]:
    """Write the chosen files of a design into ``out_dir`` (created); return their paths.

    Every file is written atomically.  All geometry is built and checked
    before the first file is written, so an invalid design writes nothing.

    Files
    -----
    ``dxf``: ``NAME.dxf`` cut file (mm, layer CUT, true arcs, kerf-compensated
    when ``design.kerf > 0``); ``svg``: ``NAME.svg`` (mm); ``stl``:
    ``NAME.stl`` and ``NAME.ply`` of the solid in mm (they carry no unit; shops and
    slicers read mm) and ``NAME.glb`` in m (glTF is defined in metres);
    ``mesh``: ``NAME-2d.{vtu,xdmf,msh}`` triangle and ``NAME-3d.{vtu,xdmf,msh}``
    tetrahedral FE meshes (in m, pad regions tagged: cell data ``region`` and, for the
    names, ``region_<name>`` = 1 in that region; ``.msh`` physical names); ``png``: ``NAME.png``
    drawing with the main dimensions.

    The FE meshes are those of :func:`pivot_meshes`: ``mesh_size``, ``layers`` through
    the thickness graded by ``layer_grading`` (thickest / thinnest layer), and with
    ``refine_fillets`` the in-plane mesh graded from ``fillet_mesh_size`` at the
    fillets -- the solid model's mesh for the same options (before its reduction to
    the flexible part of one branch).
    """
    unknown = [f for f in formats if f not in EXPORT_FORMATS]
    if unknown:
        raise DesignError(f"unknown export format(s) {unknown} (allowed: {EXPORT_FORMATS})")
    check_layers(layers, layer_grading)  # also when no mesh is written: a bad value is an error
    folder = Path(out_dir)
    lay = layout(design)
    designed = outline(design, lay=lay)
    cut = outline(design, cutting=True, lay=lay) if design.kerf > 0 else designed
    solid = geometry.extrude(designed, design.thickness) if "stl" in formats else None
    meshes = pivot_meshes(design, mesh_size, layers, fillet_mesh_size, refine_fillets,
                          layer_grading) if "mesh" in formats else None
    _check_writable(folder)
    written: list[Path] = []
    if "dxf" in formats:
        written.append(geometry.write_dxf(cut, folder / f"{name}.dxf"))
    if "svg" in formats:
        written.append(geometry.write_svg(cut, folder / f"{name}.svg"))
    if solid is not None:
        for ext, units in SOLID_UNITS:
            written.append(geometry.write_solid(solid, folder / f"{name}.{ext}", units=units))
    if meshes is not None:
        tri, tet = meshes
        for label, mesh in (("2d", tri), ("3d", tet)):
            for ext in ("vtu", "xdmf", "msh"):
                written.append(geometry.write_mesh(mesh, folder / f"{name}-{label}.{ext}"))
    if "png" in formats:
        title = f"{design.kind} pivot, t = {design.thickness * 1e6:.4g} um"
        written.append(geometry.write_png(designed, folder / f"{name}.png",
                                          dimensions=lay.dimensions, title=title))
    return [Path(p) for p in written]
