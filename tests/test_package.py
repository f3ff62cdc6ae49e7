"""The package as a whole: public names, docstring examples, type stubs."""

from __future__ import annotations

import doctest
import importlib
import shutil
import subprocess
import sys
import types
from pathlib import Path

import pytest

import accord
from conftest import needs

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
    needs("mypy")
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


def test_public_names_resolve_lazily() -> None:
    # `import accord` loads no numpy; each public name imports its module on first use
    code = (
        "import sys, accord\n"
        "assert 'numpy' not in sys.modules, 'import accord imported numpy'\n"
        "missing = [n for n in accord.__all__ if not hasattr(accord, n)]\n"
        "assert not missing, missing\n"
        "assert set(accord.__all__) <= set(dir(accord))\n"
        "import accord.matching\n"
        "assert accord.matching.solve is not None\n"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    # a submodule imported before the name it exports must not shadow that name (a submodule
    # import sets the package attribute of the same name)
    code = (
        "import importlib, accord\n"
        "for module in set(accord._EXPORTS.values()):\n"
        "    importlib.import_module('accord.' + module)\n"
        "for name, module in accord._EXPORTS.items():\n"
        "    expected = getattr(importlib.import_module('accord.' + module), name)\n"
        "    assert getattr(accord, name) is expected, name\n"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    with pytest.raises(AttributeError, match="no attribute 'nonexistent'"):
        _ = accord.nonexistent  # type: ignore[attr-defined]


@pytest.mark.parametrize(
    ("command", "expected"),
    [
        (["maxclique", "--json", "--threads", "1"], '"vertices": [0, 1, 2, 3]'),
        (["cores", "--json"], '"core_histogram": {"1": 1, "3": 4}'),
    ],
)
def test_graph_commands_do_not_import_numpy(
    tmp_path: Path, command: list[str], expected: str
) -> None:
    graph = tmp_path / "k4.clq"  # K4 and a pendant vertex
    graph.write_text("p edge 5 7\ne 1 2\ne 1 3\ne 1 4\ne 2 3\ne 2 4\ne 3 4\ne 4 5\n")
    argv = [command[0], str(graph), *command[1:]]
    code = (
        "import sys\n"
        "from accord.cli import main\n"
        f"code = main({argv!r})\n"
        "assert code == 0, code\n"
        f"assert 'numpy' not in sys.modules, 'accord {command[0]} imported numpy'\n"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert expected in p.stdout
