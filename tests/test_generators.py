from __future__ import annotations

import numpy as np
import pytest

import accord
from accord.generators import _decode_pairs


@pytest.mark.parametrize("n", [2, 3, 7, 50])
def test_pair_decoding_matches_triu(n: int) -> None:
    iu, ju = np.triu_indices(n, 1)
    pairs = _decode_pairs(n, np.arange(n * (n - 1) // 2))
    assert pairs[:, 0].tolist() == iu.tolist() and pairs[:, 1].tolist() == ju.tolist()


def test_random_consistency_graph() -> None:
    g, planted = accord.random_consistency_graph(1000, inlier_ratio=0.05, density=0.01, seed=7)
    assert g.n == 1000 and len(planted) == 50
    assert planted.tolist() == sorted(set(planted.tolist()))
    assert accord.is_clique(g, planted)
    # outside the clique, the density is close to the requested one
    outside = (g.m - 50 * 49 // 2) / (1000 * 999 / 2 - 50 * 49 / 2)
    assert outside == pytest.approx(0.01, rel=0.1)
    again = accord.random_consistency_graph(1000, inlier_ratio=0.05, density=0.01, seed=7)
    assert again.graph == g and again.clique.tolist() == planted.tolist()


def test_edge_cases_and_errors() -> None:
    assert accord.random_consistency_graph(0, seed=1).graph.n == 0
    g, c = accord.random_consistency_graph(10, inlier_ratio=1.0, density=0.0, seed=1)
    assert g.m == 45 and len(c) == 10
    g, c = accord.random_consistency_graph(10, inlier_ratio=0.0, density=1.0, seed=1)
    assert g.m == 45 and len(c) == 0
    with pytest.raises(accord.InvalidGraphError, match="inlier_ratio"):
        accord.random_consistency_graph(10, inlier_ratio=1.5)
    with pytest.raises(accord.InvalidGraphError, match="density"):
        accord.random_consistency_graph(10, density=float("nan"))
    with pytest.raises(accord.InvalidGraphError, match="non-negative"):
        accord.random_consistency_graph(-5)
