"""The package layout: one installed name, imports flowing cli -> flexure -> {geometry, fem}.

Every import counts: module level, inside functions and under ``TYPE_CHECKING``.
"""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parent.parent
#: Source folder -> installed package name (pyproject's package-dir).
FOLDERS = {"flexure": "flexure", "fem": "flexure.fem", "geometry": "flexure.geometry",
           "cli": "flexure.cli"}
#: Which layers each layer may import: cli -> flexure -> {geometry, fem}.
ALLOWED = {"cli": {"cli", "flexure", "geometry", "fem"}, "flexure": {"flexure", "geometry", "fem"},
           "geometry": {"geometry"}, "fem": {"fem"}}


def _modules() -> dict[str, Path]:
    mods = {}
    for folder, package in FOLDERS.items():
        base = ROOT / folder
        for f in sorted(base.rglob("*.py")):
            rel = f.relative_to(base).with_suffix("")
            if any((base / p).is_symlink() for p in rel.parents[0].parts[:1]):
                continue  # flexure/fem -> ../fem etc.: walked under its own folder
            parts = [*package.split("."), *rel.parts]
            if parts[-1] == "__init__":
                parts.pop()
            mods[".".join(parts)] = f
    return mods


MODULES = _modules()


def _layer(module: str) -> str:
    if module == "flexure.__main__":  # `python -m flexure`: the command, so the cli layer
        return "cli"
    for layer in ("cli", "fem", "geometry"):
        if module == f"flexure.{layer}" or module.startswith(f"flexure.{layer}."):
            return layer
    return "flexure"


def _known(name: str) -> str | None:
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _imports(module: str) -> set[str]:
    """Project modules that ``module`` imports anywhere in its file."""
    path = MODULES[module]
    is_package = path.name == "__init__.py"
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text("utf-8"))):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = module.split(".") if is_package else module.split(".")[:-1]
                parts = parts[: len(parts) - (node.level - 1)]
                base = ".".join([*parts, *([node.module] if node.module else [])])
            else:
                base = node.module or ""
            names = [base] + [f"{base}.{a.name}" for a in node.names]
        else:
            continue
        for name in names:
            target = _known(name)
            # A package's own ancestors (__init__ re-exports) are not arrows.
            if target and target != module and not module.startswith(target + "."):
                out.add(target)
    return out


GRAPH = {m: _imports(m) for m in MODULES}


def test_the_walk_sees_every_package() -> None:
    assert {"flexure", "flexure.fem", "flexure.geometry", "flexure.cli",
            "flexure.models._dispatch", "flexure.fem._frame._nonlinear"} <= set(MODULES)
    # The walk finds imports (a broken walk would pass the tests below vacuously).
    assert "flexure.fem" in GRAPH["flexure.models._beam"] or any(
        t.startswith("flexure.fem") for t in GRAPH["flexure.models._beam"])


def test_imports_flow_cli_to_flexure_to_geometry_and_fem() -> None:
    wrong = sorted(f"{m} -> {t}" for m, targets in GRAPH.items() for t in targets
                   if _layer(t) not in ALLOWED[_layer(m)])
    assert wrong == []


def test_no_import_cycles() -> None:
    # Tarjan's strongly connected components; any with more than one module is a cycle.
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    cycles: list[list[str]] = []
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10_000))

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in GRAPH[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in GRAPH:
        if v not in index:
            visit(v)
    assert cycles == []


def test_pyproject_lists_every_package() -> None:
    tool = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["tool"]["setuptools"]
    on_disk = {m for m, p in MODULES.items() if p.name == "__init__.py"}
    assert set(tool["packages"]) == on_disk
    assert tool["package-dir"] == {v: k for k, v in FOLDERS.items() if k != "flexure"}


@pytest.mark.skipif(not (ROOT / ".git").exists(), reason="needs the source tree")
def test_the_wheel_installs_one_top_level_name(tmp_path: Path) -> None:
    # pip builds the wheel exactly as `pip install .` would; it must hold `flexure`
    # (with flexure/fem, flexure/geometry, flexure/cli inside) and nothing named fem,
    # geometry or cli at the top, where it would shadow or be shadowed by other packages.
    # Built from a copy (pip builds in the tree's build/ folder, whose stale files from
    # earlier builds would end up in the wheel).
    src = tmp_path / "src"
    shutil.copytree(ROOT, src, symlinks=True, ignore=shutil.ignore_patterns(
        ".git", "build", "*.egg-info", ".venv", ".ci-venv*", "__pycache__", ".*_cache"))
    done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q",
                           "-w", str(tmp_path), str(src)], capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr
    (wheel,) = tmp_path.glob("flexure-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    top = {n.split("/")[0] for n in names}
    assert {t for t in top if not t.endswith(".dist-info")} == {"flexure"}
    for sub in ("fem/__init__.py", "fem/_frame/_nonlinear.py", "geometry/_polyops.py",
                "cli/_app.py", "models/_options.py", "py.typed"):
        assert f"flexure/{sub}" in names
    entry = next(n for n in names if n.endswith("entry_points.txt"))
    assert "flexure = flexure.cli:run" in zipfile.ZipFile(wheel).read(entry).decode()
