from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import accord


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "accord", *args], capture_output=True, text=True, timeout=300
    )


def one_line_error(p: subprocess.CompletedProcess[str], code: int = 2) -> str:
    assert p.returncode == code, p.stderr
    assert p.stdout == ""
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in p.stderr, p.stderr
    return lines[0]


def test_solvers_lists_every_solver() -> None:
    p = run("solvers")
    assert p.returncode == 0
    for name in accord.solvers():
        kind = "exact" if accord.solver_is_exact(name) else "heuristic"
        assert f"{name} ({kind})" in p.stdout
        for key in accord.solver_settings(name):
            assert key in p.stdout
    info = json.loads(run("solvers", "--json").stdout)["solvers"]
    assert list(info) == accord.solvers()
    for name, d in info.items():
        assert d["exact"] == accord.solver_is_exact(name)
        assert d["settings"] == accord.solver_settings(name)


def test_demo_registers_and_prints_a_row_per_solver() -> None:
    p = run("demo", "--points", "8000", "--seed", "2")
    assert p.returncode == 0, p.stderr
    assert "registration: rotation error" in p.stdout and "(success" in p.stdout
    rows = [line.split() for line in p.stdout.splitlines()]
    solver_rows = [r for r in rows if r and r[0] in accord.solvers()]
    assert [r[0] for r in solver_rows] == accord.solvers()
    sizes = {r[0]: int(r[1]) for r in solver_rows}
    exact = [r for r in solver_rows if accord.solver_is_exact(r[0])]
    assert all(r[2] == "yes" for r in exact)
    assert len({sizes[r[0]] for r in exact}) == 1
    assert all(size <= sizes["exact"] for size in sizes.values())
    # a progress line per stage on stderr
    for stage in ("downsample", "normals", "features", "matching", "graph", "clique"):
        assert f"accord: {stage}" in p.stderr


def test_demo_json() -> None:
    p = run("demo", "--points", "8000", "--seed", "1", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert [r["solver"] for r in out["solvers"]] == accord.solvers()
    assert out["success"] is True and out["rotation_error_deg"] < 5.0
    assert out["registration"]["clique"]["size"] == out["solvers"][0]["size"]
    assert p.stderr == ""


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["demo", "--points", "-3"], "n_points"),
        (["demo", "--points", "x"], "--points"),
        (["register", "a.ply"], "SOURCE and TARGET"),
        (["register", "--correspondences", "c.txt"], "--noise-bound"),
        (["register", "a.ply", "b.ply", "--correspondences", "c.txt"], "not both"),
        (["register", "/nonexistent/a.ply", "/nonexistent/b.ply"], "a.ply"),
        (["maxclique"], "GRAPH"),
        (["frobnicate"], "frobnicate"),
        (["maxclique", "g.clq", "--set", "novalue"], "KEY=VALUE"),
        (["maxclique", "g.clq", "--threads", "many"], "--threads"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(args: list[str], needle: str) -> None:
    assert needle in one_line_error(run(*args))


def test_register_json_uses_the_field_names_of_design(tmp_path: Path) -> None:
    # DESIGN.md: {"T_target_source", "correspondences", "inliers", "accepted", "confidence",
    # "reason", "seconds": {stage: s, ...}}
    rng = np.random.default_rng(3)
    src = rng.uniform(-1, 1, (80, 3))
    dst = src + np.array([0.2, -0.1, 0.3])
    dst[60:] = rng.uniform(-1, 1, (20, 3))
    np.savetxt(tmp_path / "c.txt", np.c_[src, dst])
    p = run("register", "--correspondences", str(tmp_path / "c.txt"), "--noise-bound", "0.01",
            "--json")  # fmt: skip
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    design = {"T_target_source", "correspondences", "inliers", "accepted", "confidence", "reason"}
    assert design | {"seconds"} <= set(out) and "timings" not in out
    assert np.asarray(out["T_target_source"]).shape == (4, 4)
    assert isinstance(out["correspondences"], int) and out["inliers"] <= out["correspondences"]
    stages = out["seconds"]
    assert stages and all(isinstance(s, float) and s >= 0.0 for s in stages.values())
    assert {"graph", "clique", "total"} <= set(stages), stages


def test_maxclique_json_uses_the_field_names_of_design(tmp_path: Path) -> None:
    (tmp_path / "g.clq").write_text("p edge 4 4\ne 1 2\ne 2 3\ne 1 3\ne 3 4\n")
    out = json.loads(run("maxclique", str(tmp_path / "g.clq"), "--json").stdout)
    design = {"n", "m", "solver", "size", "vertices", "optimal", "upper_bound", "seconds"}
    assert design <= set(out)
    assert out["vertices"] == [0, 1, 2] and out["optimal"] is True


def test_exit_2_only_for_bad_input(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from accord.cli import main

    (tmp_path / "g.clq").write_text("p edge 2 1\ne 1 2\n")
    graph = str(tmp_path / "g.clq")

    def failing(error: Exception) -> Any:
        def read_graph(*args: object, **kwargs: object) -> None:
            raise error

        return read_graph

    # accord's errors that blame the input: exit 2
    monkeypatch.setattr(accord, "read_graph", failing(accord.GraphFormatError("g.clq:1: bad")))
    assert main(["maxclique", graph]) == 2
    # a plain ValueError is accord's own failure, not the input's: exit 1
    monkeypatch.setattr(accord, "read_graph", failing(ValueError("an internal slip")))
    assert main(["maxclique", graph]) == 1
    monkeypatch.setattr(accord, "read_graph", failing(accord.InternalError("a bug")))
    assert main(["maxclique", graph]) == 1
    # a file that cannot be opened is bad input
    monkeypatch.undo()
    assert main(["maxclique", str(tmp_path / "absent.clq")]) == 2
