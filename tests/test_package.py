"""The package as a whole: public names, docstring examples, type stubs."""

from __future__ import annotations

import doctest
import importlib
import shutil
import subprocess
import sys
import types

import pytest

import accord

MODULES = ["accord", "accord.graph", "accord.cores", "accord.clique", "accord.errors"]
MODULES += ["accord.generators", "accord.io", "accord.cli"]
MODULES += ["accord.geometry", "accord.pointcloud"]
MODULES += ["accord.consistency", "accord.features"]


def test_public_names_are_exported_and_documented() -> None:
    for name in accord.__all__:
        obj = getattr(accord, name)
        if isinstance(obj, (type, types.FunctionType)):
            assert obj.__doc__, name
    assert issubclass(accord.GraphFormatError, accord.AccordError)
    assert issubclass(accord.GraphFormatError, ValueError)
    assert issubclass(accord.InvalidGraphError, ValueError)
    assert issubclass(accord.SolverSettingError, ValueError)
    assert not issubclass(accord.InternalError, ValueError)


@pytest.mark.parametrize("module", MODULES)
def test_docstring_examples_run(module: str) -> None:
    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0


def test_stubs_match_the_compiled_module() -> None:
    pytest.importorskip("mypy")
    p = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "accord._core"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0, p.stdout + p.stderr


def test_console_script_is_installed() -> None:
    exe = shutil.which("accord")
    if exe is None:
        pytest.skip("the accord command is not on PATH (package not installed with pip)")
    p = subprocess.run([exe, "solvers"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0 and "greedy" in p.stdout
