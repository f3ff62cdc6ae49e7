from __future__ import annotations

import numpy as np
import pytest
from benchmarks.mip import mip_max_clique, non_edges

import accord
from conftest import random_graph


@pytest.mark.parametrize("formulation", ["mc", "mvc"])
def test_mip_matches_the_exact_solver(formulation: str) -> None:
    for seed, (n, p) in enumerate([(12, 0.3), (20, 0.5), (25, 0.7), (30, 0.9), (18, 1.0)]):
        g = random_graph(n, p, seed)
        want = accord.max_clique(g, solver="exact")
        got = mip_max_clique(g, formulation, time_limit=30)  # type: ignore[arg-type]
        assert got.optimal and not got.timed_out, got.message
        assert got.size == want.size == got.upper_bound, (seed, formulation)
        assert accord.is_clique(g, got.vertices)
        assert got.constraints == n * (n - 1) // 2 - g.m


def test_mip_on_a_planted_consistency_graph() -> None:
    g, planted = accord.random_consistency_graph(60, inlier_ratio=0.3, seed=2)
    want = accord.max_clique(g, solver="exact").size
    for formulation in ("mc", "mvc"):
        r = mip_max_clique(g, formulation, time_limit=30)  # type: ignore[arg-type]
        assert r.optimal and r.size == want >= len(planted)


def test_non_edges_and_errors() -> None:
    g = random_graph(15, 0.4, 7)
    pairs = {tuple(p) for p in non_edges(g).tolist()}
    want = {(i, j) for i in range(15) for j in range(i + 1, 15) if not g.has_edge(i, j)}
    assert pairs == want
    empty = accord.Graph.from_edges(4, np.empty((0, 2), dtype=np.int64))
    assert mip_max_clique(empty, "mc", time_limit=5).size == 1
    with pytest.raises(ValueError, match="formulation"):
        mip_max_clique(g, "lp", time_limit=5)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="time_limit"):
        mip_max_clique(g, "mc", time_limit=0)
    with pytest.raises(accord.ProblemTooLargeError, match="constraints"):
        mip_max_clique(g, "mc", max_constraints=10)


def test_docstring_examples_run() -> None:
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module("benchmarks.mip"))
    assert result.attempted > 0 and result.failed == 0
