"""Cold start: ``import flexure`` and ``flexure --help`` load no heavy library (issue 13).

The package ``__init__``s export their names lazily (``geometry/_lazy.py``): every name of
every ``__all__`` must still resolve, and the names the ``__init__`` imports for type
checkers (under ``TYPE_CHECKING``) must be exactly those, from the same modules.
Timings: ``bench/bench_import.py``.
"""

from __future__ import annotations

import ast
import importlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

PACKAGES = ["flexure", "flexure.design", "flexure.models", "flexure.dynamics",
            "flexure.studies", "flexure.studies.sweeps", "flexure.studies.synthesis",
            "flexure.reporting", "flexure.io", "flexure.visuals", "flexure.fem",
            "flexure.fem._frame", "flexure.fem._continuum", "flexure.geometry"]
#: Imported by none of the cheap entry points below.
HEAVY = ("matplotlib", "pint", "trimesh", "manifold3d", "skfem", "meshio", "ezdxf", "triangle",
         "scipy", "numba", "llvmlite")


@pytest.mark.parametrize("package", PACKAGES)
def test_every_exported_name_resolves(package: str) -> None:
    module = importlib.import_module(package)
    assert module.__all__, package
    assert len(set(module.__all__)) == len(module.__all__)
    missing = [name for name in module.__all__ if not hasattr(module, name)]
    assert missing == []
    assert set(module.__all__) <= set(dir(module))
    with pytest.raises(AttributeError, match="no attribute"):
        module.no_such_name  # noqa: B018


def _type_checking_imports(package: str) -> dict[str, tuple[str, str]]:
    """Exported name -> (module, attribute) of the ``if TYPE_CHECKING:`` imports."""
    path = Path(importlib.import_module(package).__file__ or "")
    out: dict[str, tuple[str, str]] = {}
    for node in ast.parse(path.read_text("utf-8")).body:
        if not (isinstance(node, ast.If) and isinstance(node.test, ast.Name)
                and node.test.id == "TYPE_CHECKING"):
            continue
        for stmt in node.body:
            assert isinstance(stmt, ast.ImportFrom) and stmt.module, ast.dump(stmt)
            for alias in stmt.names:
                if alias.name == "*":
                    for name in importlib.import_module(stmt.module).__all__:
                        out[name] = (stmt.module, name)
                else:
                    out[alias.asname or alias.name] = (stmt.module, alias.name)
    return out


@pytest.mark.parametrize("package", PACKAGES)
def test_type_checking_imports_are_the_exports(package: str) -> None:
    module = importlib.import_module(package)
    imports = _type_checking_imports(package)
    assert sorted(imports) == sorted(module.__all__)
    for name, (source, attr) in imports.items():
        assert getattr(module, name) is getattr(importlib.import_module(source), attr), name


def test_subpackages_are_attributes_on_first_use() -> None:
    _, modules = _fresh("import flexure; flexure.models.AnalysisOptions; flexure.geometry")
    assert "flexure.models._options" in modules


def test_the_two_lazy_helpers_are_one_file() -> None:
    # geometry and fem import only themselves, so each has its copy; flexure uses geometry's.
    def code(path: Path) -> str:
        tree = ast.parse(path.read_text("utf-8"))
        tree.body = tree.body[1:]  # the docstring, which names the other copy
        return ast.dump(tree)

    assert code(ROOT / "geometry" / "_lazy.py") == code(ROOT / "fem" / "_lazy.py")


def _fresh(code: str) -> tuple[str, set[str]]:
    """Run ``code`` in a new interpreter; return its stdout and the modules it imported."""
    script = (f"import sys, json\n{code}\n"
              "print('\\nMODULES ' + json.dumps(sorted(sys.modules)))")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    out, _, modules = done.stdout.rpartition("\nMODULES ")
    return out, set(json.loads(modules))


def _heavy(modules: set[str], allowed: tuple[str, ...] = ()) -> list[str]:
    return sorted(m for m in modules if m.split(".")[0] in HEAVY and
                  m.split(".")[0] not in allowed)


def test_import_flexure_loads_no_heavy_library() -> None:
    _, modules = _fresh("import flexure")
    assert _heavy(modules) == []
    assert "numpy" not in modules


def test_a_preset_loads_no_heavy_library() -> None:
    out, modules = _fresh("import flexure; print(flexure.preset('bhushan-tomlin').n_beams_total)")
    assert out.strip() == "16"
    assert _heavy(modules) == []


def test_a_design_file_needs_pint_only(tmp_path: Path) -> None:
    path = tmp_path / "pivot.toml"
    out, modules = _fresh(f"import flexure; d = flexure.preset('bhushan-tomlin');"
                          f"flexure.save_design(d, {str(path)!r});"
                          f"print(flexure.load_design({str(path)!r}) == d)")
    assert out.strip() == "True"
    # pint itself imports scipy (and dask) when they are installed, to support them.
    assert _heavy(modules, allowed=("pint", "scipy")) == []


def test_help_loads_neither_numpy_nor_the_library() -> None:
    out, modules = _fresh("from flexure.cli import main\n"
                          "try:\n    main(['--help'])\nexcept SystemExit:\n    pass")
    assert "synthesize" in out and "stroke" in out
    assert _heavy(modules) == [] and "numpy" not in modules
    assert not any(m.startswith("flexure.cli._cmd_") for m in modules)
