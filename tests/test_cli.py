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


def test_demo_prints_a_row_per_solver() -> None:
    p = run("demo", "--n", "400", "--seed", "2")
    assert p.returncode == 0, p.stderr
    rows = [line.split() for line in p.stdout.splitlines()]
    solver_rows = [r for r in rows if r and r[0] in accord.solvers()]
    assert [r[0] for r in solver_rows] == accord.solvers()
    _, planted = accord.random_consistency_graph(400, seed=2)
    for r in solver_rows:
        assert r[1].isdigit() and r[-1] in ("yes", "no")
    exact = [r for r in solver_rows if accord.solver_is_exact(r[0])]
    assert all(r[2] == "yes" and r[-1] == "yes" and int(r[1]) == len(planted) for r in exact)


def test_demo_json() -> None:
    p = run("demo", "--n", "300", "--seed", "1", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert [r["solver"] for r in out["results"]] == accord.solvers()
    assert out["n"] == 300 and out["planted"] == 15


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["demo", "--n", "-3"], "non-negative"),
        (["demo", "--n", "x"], "--n"),
        (["maxclique"], "GRAPH"),
        (["frobnicate"], "frobnicate"),
        (["maxclique", "g.clq", "--set", "novalue"], "KEY=VALUE"),
        (["maxclique", "g.clq", "--threads", "many"], "--threads"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(args: list[str], needle: str) -> None:
    assert needle in one_line_error(run(*args))
