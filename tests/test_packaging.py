"""One list of packages, in pyproject.toml: the scripts install through its
extras and name none, and every package the tests import is declared there."""

from __future__ import annotations

import ast
import re
import sys
from importlib import metadata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11: the TOML reader pip carries
    from pip._vendor import tomli as tomllib


def _pyproject() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def _name(requirement: str) -> str:
    """The normalised distribution name of a requirement string."""
    name = re.match(r"[A-Za-z0-9][A-Za-z0-9._-]*", requirement).group(0)
    return re.sub(r"[-_.]+", "-", name).lower()


def test_no_script_installs_a_package_by_name():
    """pip and maturin in the scripts take their packages from pyproject (or a built
    wheel), never a literal list."""
    scripts = [*sorted((ROOT / "scripts").glob("*.sh")), ROOT / ".ci" / "run"]
    found = []
    for script in scripts:
        for line in script.read_text(encoding="utf-8").splitlines():
            code = line.split("#", 1)[0]
            m = re.search(r"pip install\s+(.*)", code)
            if not m:
                continue
            for arg in m.group(1).split():
                arg = arg.strip("\"'")
                if arg.startswith(("-", "$")) or arg.endswith(".whl"):
                    continue
                found.append(f"{script.name}: {arg}")
    assert not found, found


def _optional(node: ast.Try) -> bool:
    """A ``try`` whose handlers catch ImportError: its imports are optional."""
    caught = [ast.unparse(h.type) for h in node.handlers if h.type is not None]
    return any("ImportError" in c or "ModuleNotFoundError" in c for c in caught)


def _imports(node: ast.AST, names: set[str]) -> None:
    if isinstance(node, ast.Try) and _optional(node):
        for child in node.orelse + node.finalbody:  # the body and its fallback: optional
            _imports(child, names)
        return
    if isinstance(node, ast.Import):
        names |= {a.name.split(".")[0] for a in node.names}
    elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
        names.add(node.module.split(".")[0])
    for child in ast.iter_child_nodes(node):
        _imports(child, names)


def _imported_modules(folder: Path) -> set[str]:
    """Top-level modules imported by the files under ``folder`` (optional ones,
    imported in a ``try`` that catches ImportError, left out)."""
    names: set[str] = set()
    for path in folder.rglob("*.py"):
        _imports(ast.parse(path.read_text(encoding="utf-8")), names)
    return names


#: Modules whose distribution does not list them as its top-level names.
UNLISTED = {"coal": {"coal"}}


def test_every_package_the_tests_import_is_declared():
    project = _pyproject()["project"]
    declared = {_name(r) for r in project["dependencies"]}
    declared |= {_name(r) for r in project["optional-dependencies"]["test"]}
    local = {"smoothik", "conftest", "browser"} | {p.stem for p in (ROOT / "tests").glob("*.py")}
    # The benchmarks' own modules, which some tests put on sys.path (the mesh oracle,
    # the built-ins' frames, the MotionBenchMaker harness).
    local |= {"benchmarks"} | {p.stem for p in (ROOT / "benchmarks").rglob("*.py")}
    owners = metadata.packages_distributions()
    missing = []
    for module in sorted(_imported_modules(ROOT / "tests") - local):
        if module in sys.stdlib_module_names:
            continue
        # coal's wheel installs through a cmeel prefix and a .pth file, so its module
        # maps to no distribution's top-level names.
        dists = {_name(d) for d in owners.get(module, [])} or UNLISTED.get(module, set())
        if not dists:
            pytest.fail(f"the tests import {module}, which no installed distribution provides")
        if not dists & declared:
            missing.append(f"{module} ({', '.join(sorted(dists))})")
    assert not missing, f"imported by the tests, not in pyproject's test extra: {missing}"
