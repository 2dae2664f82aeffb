"""Atomic VTU / XDMF output of plate and solid results via meshio (ParaView-ready).

Files are written to a temporary name in the destination directory and moved into place
with ``os.replace`` so that a reader never sees a partial file.  For XDMF with HDF5
heavy data (meshio writes ``<name>.h5`` next to ``<name>.xdmf`` and references it by
basename) both files are written in a temporary sub-directory under their final names and
moved: first the ``.h5``, then the ``.xdmf``.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Literal

import meshio
import numpy as np

from flexure.fem._errors import ModelError

__all__ = ["write_mesh_fields", "write_plate_result", "write_solid_result"]


def write_mesh_fields(
    path: str | os.PathLike[str],
    points: np.ndarray,
    cells: np.ndarray,
    cell_type: str,
    point_data: Mapping[str, np.ndarray],
    cell_data: Mapping[str, np.ndarray] | None = None,
    *,
    xdmf_data_format: Literal["HDF", "XML", "Binary"] = "HDF",
) -> Path:
    """Write a mesh with point (and cell) fields to ``.vtu`` or ``.xdmf``, atomically.

    Parameters
    ----------
    path : path-like
        Destination; the suffix (``.vtu`` or ``.xdmf``) selects the format.
    points : ndarray, shape (n, 2) or (n, 3), float, m
    cells : ndarray, shape (e, k), int
        Connectivity in VTK order for ``cell_type`` (e.g. ``"triangle"``, ``"tetra10"``).
    cell_type : str
        meshio cell type.
    point_data : mapping of str to ndarray, shape (n,) or (n, c)
        Nodal fields (e.g. ``"displacement"`` (n, 3) m, ``"von_mises"`` (n,) Pa).
    cell_data : mapping of str to ndarray, shape (e,) or (e, c), optional
    xdmf_data_format : {"HDF", "XML", "Binary"}
        Heavy-data storage for XDMF.

    Returns
    -------
    Path
        The written file.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".vtu", ".xdmf"):
        raise ModelError(f"unsupported output suffix {suffix!r} (use .vtu or .xdmf)")
    p = np.asarray(points, dtype=float)
    if p.shape[1] == 2:
        p = np.column_stack([p, np.zeros(len(p))])
    n = p.shape[0]
    pdata = {}
    for k, v in point_data.items():
        a = np.ascontiguousarray(v, dtype=float)
        if a.shape[0] != n:
            raise ModelError(f"point field {k!r} has {a.shape[0]} rows, mesh has {n} points")
        pdata[k] = a
    cdata = {k: [np.ascontiguousarray(v)] for k, v in (cell_data or {}).items()}
    mesh = meshio.Mesh(p, [(cell_type, np.asarray(cells, dtype=np.int64))],
                       point_data=pdata, cell_data=cdata)
    path.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".vtu":
        fd, tmp = tempfile.mkstemp(suffix=".vtu", prefix=f".{path.stem}.", dir=path.parent)
        os.close(fd)
        try:
            meshio.vtu.write(tmp, mesh, binary=True)
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
        return path
    tmpdir = tempfile.mkdtemp(prefix=f".{path.stem}.", dir=path.parent)
    try:
        target = Path(tmpdir) / path.name
        meshio.xdmf.write(target, mesh, data_format=xdmf_data_format)
        h5 = target.with_suffix(".h5")
        if h5.exists():
            os.replace(h5, path.with_suffix(".h5"))
        os.replace(target, path)
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)
    return path


def write_solid_result(path: str | os.PathLike[str], result: object, **kw: object) -> Path:
    """Write a :class:`SolidResult` or :class:`NonlinearSolidResult`.

    Point data: ``displacement`` (n, 3) m, ``stress`` (n, 6) Pa (xx, yy, zz, yz, xz, xy),
    ``von_mises`` (n,) Pa.  Tet meshes are written as ``tetra10``; hex meshes as linear
    ``hexahedron`` on the corner nodes (mid-side nodes are then unused points).
    """
    r = result
    cells, ctype = r.cells, r.cell_type  # type: ignore[attr-defined]
    if ctype == "hexahedron20":
        cells, ctype = cells[:, :8], "hexahedron"
    data = {"displacement": r.displacement, "stress": r.stress,  # type: ignore[attr-defined]
            "von_mises": r.von_mises}  # type: ignore[attr-defined]
    return write_mesh_fields(path, r.points, cells, ctype, data, **kw)  # type: ignore[attr-defined,arg-type]


def write_plate_result(path: str | os.PathLike[str], result: object, **kw: object) -> Path:
    """Write a :class:`PlateResult` on its triangles (points at z = 0).

    Point data: ``displacement`` (n, 3) m (0, 0, w), ``rotations`` (n, 2) rad,
    ``moments`` (n, 3) N·m/m, ``stress_top``/``stress_bottom`` (n, 3) Pa,
    ``von_mises_top``/``von_mises_bottom`` (n,) Pa, ``shear_stress_max`` (n,) Pa.
    """
    r = result
    n = len(r.w)  # type: ignore[attr-defined]
    disp = np.column_stack([np.zeros(n), np.zeros(n), r.w])  # type: ignore[attr-defined]
    data = {"displacement": disp}
    for k in ("rotations", "moments", "stress_top", "stress_bottom", "von_mises_top",
              "von_mises_bottom", "shear_stress_max"):
        data[k] = getattr(r, k)
    return write_mesh_fields(path, r.points, r.triangles, "triangle", data, **kw)  # type: ignore[attr-defined,arg-type]
