from __future__ import annotations

import itertools
import threading

import numpy as np
import pytest

import accord
from conftest import random_graph


def brute_force_omega(g: accord.Graph) -> int:
    """The clique number by exhaustive search (n <= 14)."""
    adj = {(int(u), int(v)) for u, v in g.edges()}
    best = 0 if g.n == 0 else 1
    for k in range(2, g.n + 1):
        if not any(
            all((a, b) in adj for a, b in itertools.combinations(c, 2))
            for c in itertools.combinations(range(g.n), k)
        ):
            break
        best = k
    return best


def is_maximal(g: accord.Graph, clique: list[int]) -> bool:
    members = set(clique)
    return not any(all(g.has_edge(v, c) for c in clique) for v in range(g.n) if v not in members)


SMALL_GRAPHS = [
    (n, p, seed)
    for seed, (n, p) in enumerate(itertools.product([0, 1, 2, 5, 9, 14], [0.2, 0.5, 0.9]))
]


def test_solver_listing() -> None:
    names = accord.solvers()
    assert names and len(set(names)) == len(names)
    assert "greedy" in names and not accord.solver_is_exact("greedy")
    assert any(accord.solver_is_exact(s) for s in names)
    for s in names:
        settings = accord.solver_settings(s)
        docs = accord.solver_setting_docs(s)
        assert settings.keys() == docs.keys()
        assert all(isinstance(v, (bool, int, float)) for v in settings.values())
        assert all(docs.values())
    with pytest.raises(accord.SolverSettingError, match="unknown solver"):
        accord.solver_settings("nope")


@pytest.mark.parametrize("solver", accord.solvers())
@pytest.mark.parametrize(("n", "p", "seed"), SMALL_GRAPHS)
def test_against_brute_force(solver: str, n: int, p: float, seed: int) -> None:
    g = random_graph(n, p, seed)
    omega = brute_force_omega(g)
    r = accord.max_clique(g, solver)
    vertices = r.vertices.tolist()
    assert r.solver == solver
    assert vertices == sorted(set(vertices)) and r.size == len(vertices)
    assert r.vertices.dtype == np.int64
    assert accord.is_clique(g, r.vertices)
    assert is_maximal(g, vertices)
    assert r.size <= omega <= r.upper_bound
    assert r.seconds >= 0 and r.nodes >= 0 and not r.timed_out
    if accord.solver_is_exact(solver):
        assert r.size == omega and r.optimal and r.upper_bound == omega
    if r.optimal:
        assert r.size == omega


@pytest.mark.parametrize("solver", accord.solvers())
def test_planted_clique_is_recovered(solver: str) -> None:
    g, planted = accord.random_consistency_graph(500, inlier_ratio=0.06, density=0.02, seed=3)
    r = accord.max_clique(g, solver, threads=1)
    assert accord.is_clique(g, r.vertices)
    if accord.solver_is_exact(solver):
        assert r.optimal and r.vertices.tolist() == planted.tolist()


def test_result_is_frozen_and_serialisable() -> None:
    r = accord.max_clique(accord.Graph(3, [[0, 1], [1, 2]]), "greedy")
    with pytest.raises(AttributeError):
        r.size = 5  # type: ignore[misc]
    with pytest.raises(ValueError):
        r.vertices[0] = 7
    d = r.to_dict()
    assert d["vertices"] == r.vertices.tolist() and d["size"] == 2
    assert set(d) >= {"solver", "size", "vertices", "optimal", "upper_bound", "seconds"}


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), float("inf"), "1", True, 1e300])
def test_time_limit_validation(bad: object) -> None:
    g = accord.Graph(3)
    with pytest.raises(accord.SolverSettingError, match="time_limit"):
        accord.max_clique(g, "greedy", time_limit=bad)  # type: ignore[arg-type]


@pytest.mark.parametrize("bad", [0, -2, 1.5, "2", True])
def test_threads_validation(bad: object) -> None:
    g = accord.Graph(3)
    with pytest.raises(accord.SolverSettingError, match="threads"):
        accord.max_clique(g, "greedy", threads=bad)  # type: ignore[arg-type]


def test_time_limit_and_threads_accepted() -> None:
    g = random_graph(40, 0.5, seed=5)
    for solver in accord.solvers():
        r = accord.max_clique(g, solver, time_limit=30, threads=np.int64(2))
        assert accord.is_clique(g, r.vertices)


def test_setting_errors() -> None:
    g = accord.Graph(3)
    with pytest.raises(accord.SolverSettingError, match='unknown solver "nope"; choose one of'):
        accord.max_clique(g, "nope")
    with pytest.raises(accord.SolverSettingError, match="greedy has no setting"):
        accord.max_clique(g, "greedy", bogus=1)
    with pytest.raises(accord.SolverSettingError, match="must be a bool, int or float"):
        accord.max_clique(g, "greedy", bogus="x")  # type: ignore[arg-type]
    with pytest.raises(accord.SolverSettingError, match="solver must be a name"):
        accord.max_clique(g, 3)  # type: ignore[arg-type]


@pytest.mark.parametrize("solver", accord.solvers())
def test_settings_forwarded_by_name(solver: str) -> None:
    g = random_graph(14, 0.5, seed=9)
    defaults = accord.solver_settings(solver)
    # every default is accepted back, and an unknown name lists the valid ones
    r = accord.max_clique(g, solver, **defaults)
    assert accord.is_clique(g, r.vertices)
    with pytest.raises(accord.SolverSettingError) as info:
        accord.max_clique(g, solver, not_a_setting=1)
    for name in defaults:
        assert name in str(info.value)
    for name, value in defaults.items():
        if isinstance(value, bool):
            with pytest.raises(accord.SolverSettingError, match=name):
                accord.max_clique(g, solver, **{name: 1.5})
            r = accord.max_clique(g, solver, **{name: np.bool_(not value)})
            assert accord.is_clique(g, r.vertices)


def test_is_clique() -> None:
    g = accord.Graph(4, [[0, 1], [1, 2], [0, 2], [2, 3]])
    assert accord.is_clique(g, [0, 1, 2]) and accord.is_clique(g, []) and accord.is_clique(g, [3])
    assert not accord.is_clique(g, [0, 1, 3])
    with pytest.raises(accord.InvalidGraphError, match="repeated"):
        accord.is_clique(g, [0, 0])
    with pytest.raises(accord.InvalidGraphError, match="out of range"):
        accord.is_clique(g, [4])
    with pytest.raises(accord.InvalidGraphError, match="integers"):
        accord.is_clique(g, [0.5])


def test_concurrent_solves_agree() -> None:
    # Solves run with the GIL released; two at once must agree with a sequential one.
    g, _ = accord.random_consistency_graph(2000, inlier_ratio=0.02, density=0.05, seed=4)
    solver = next(s for s in accord.solvers() if accord.solver_is_exact(s))
    expected = accord.max_clique(g, solver).vertices.tolist()
    results: list[list[int]] = []
    threads = [
        threading.Thread(
            target=lambda: results.append(accord.max_clique(g, solver).vertices.tolist())
        )
        for _ in range(2)
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == [expected, expected]
