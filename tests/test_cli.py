from __future__ import annotations

import json
import subprocess
import sys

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
