"""Atomic writes: nothing (not even a temporary file) is left behind on failure."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import meshio
import pytest

import geometry as g

from .conftest import THICKNESS, rect


@pytest.fixture(scope="module")
def small() -> g.Outline:
    return g.build_outline(
        [rect(0, 0, 1, 0.2), rect(0, 0, 0.2, 1)],
        [g.Circle((0.5e-3, 0.1e-3), 0.05e-3)],
        fillet_radius=20e-6,
    )


def _writers(o: g.Outline) -> dict[str, Callable[[Path], Path]]:
    m2 = g.mesh_outline(o, 1e-4)
    solid = g.extrude(o, THICKNESS)
    return {
        "dxf": lambda p: g.write_dxf(o, p),
        "svg": lambda p: g.write_svg(o, p),
        "png": lambda p: g.write_png(o, p, dpi=30),
        "stl": lambda p: g.write_solid(solid, p),
        "vtu": lambda p: g.write_mesh(m2, p),
        "msh": lambda p: g.write_mesh(g.extrude_mesh(m2, THICKNESS), p),
    }


@pytest.mark.parametrize("ext", ["dxf", "svg", "png", "stl", "vtu", "msh"])
def test_missing_or_non_folder_parent_raises_and_leaves_nothing(
    small: g.Outline, tmp_path: Path, ext: str
) -> None:
    write = _writers(small)[ext]
    blocker = tmp_path / "afile"
    blocker.write_text("x")
    with pytest.raises(OSError, match=r"cannot write .*afile.*is not a folder"):
        write(blocker / f"part.{ext}")
    with pytest.raises(OSError, match=r"cannot write .*nowhere.*does not exist"):
        write(tmp_path / "nowhere" / f"part.{ext}")
    assert sorted(os.listdir(tmp_path)) == ["afile"]


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root ignores permissions")
def test_read_only_folder(
    small: g.Outline, tmp_path: Path
) -> None:  # pragma: no cover - root in CI
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        with pytest.raises(PermissionError, match=r"cannot write .*not writable"):
            g.write_dxf(small, ro / "part.dxf")
        assert os.listdir(ro) == []
    finally:
        ro.chmod(0o700)


def test_failure_mid_write_leaves_no_file(
    small: g.Outline, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    write_bytes = Path.write_bytes

    def broken_write(self: Path, data: bytes) -> int:
        write_bytes(self, data[:10])  # partial content, then the disk "fails"
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Path, "write_bytes", broken_write)
    with pytest.raises(OSError, match="No space"):
        g.write_dxf(small, tmp_path / "part.dxf")
    assert os.listdir(tmp_path) == []


def test_failure_keeps_previous_file(
    small: g.Outline, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "m.vtu"
    g.write_mesh(g.mesh_outline(small, 1e-4), target)
    before = target.read_bytes()

    def broken(filename: str | os.PathLike[str], *a: object, **k: object) -> None:
        Path(filename).write_bytes(b"<VTKFile")
        raise RuntimeError("interrupted")

    monkeypatch.setattr(meshio, "write", broken)
    with pytest.raises(RuntimeError, match="interrupted"):
        g.write_mesh(g.mesh_outline(small, 5e-5), target)
    assert target.read_bytes() == before
    assert os.listdir(tmp_path) == ["m.vtu"]


def test_failure_in_rename_removes_temporary(
    small: g.Outline, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def no_replace(src: str, dst: str) -> None:
        raise OSError(5, "I/O error")

    monkeypatch.setattr("flexure.geometry._atomic.os.replace", no_replace)
    with pytest.raises(OSError, match="I/O error"):
        g.write_svg(small, tmp_path / "part.svg")
    assert os.listdir(tmp_path) == []


def test_success_overwrites_with_normal_permissions(small: g.Outline, tmp_path: Path) -> None:
    target = tmp_path / "part.svg"
    target.write_text("old")
    g.write_svg(small, target)
    assert target.read_text().startswith("<?xml")
    mask = os.umask(0)
    os.umask(mask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~mask
    assert os.listdir(tmp_path) == ["part.svg"]


@pytest.mark.parametrize("umask", [0o022, 0o077])
def test_written_files_get_the_umask_permissions(
    small: g.Outline, tmp_path: Path, umask: int
) -> None:
    # A written file gets the mode of any file the user creates, 0o666 & ~umask
    # (POSIX open(2) with mode 0o666), not mkstemp's private 0o600.
    writers = _writers(small)
    old = os.umask(umask)
    try:
        paths = [write(tmp_path / f"part.{ext}") for ext, write in writers.items()]
        paths.append(g.atomic_write_bytes(tmp_path / "raw.bin", b"x"))
    finally:
        os.umask(old)
    assert {p.name: oct(p.stat().st_mode & 0o777) for p in paths} == {
        p.name: oct(0o666 & ~umask) for p in paths}
