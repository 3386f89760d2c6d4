"""The type stubs _core.pyi agree with the compiled module (mypy.stubtest)."""

import inspect
import subprocess
import sys
from pathlib import Path

import pytest

import smoothik

ALLOWLIST = Path(__file__).parent / "stubtest-allowlist.txt"


def test_stubtest_finds_no_mismatch():
    """mypy's stubtest compares every name and signature of smoothik._core with _core.pyi."""
    pytest.importorskip("mypy")
    result = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "smoothik._core", "--allowlist", str(ALLOWLIST)],
        capture_output=True,
        text=True,
        cwd=Path(smoothik.__file__).parent.parent,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_package_exports_match_all():
    """__all__ lists exactly the public names the package defines."""
    public = {
        n for n, v in vars(smoothik).items() if not n.startswith("_") and not inspect.ismodule(v)
    }
    assert set(smoothik.__all__) == public | {"__version__", "analytic", "robots", "path"}


def test_py_typed_ships():
    """The package is marked as typed."""
    assert (Path(smoothik.__file__).parent / "py.typed").exists()
