from __future__ import annotations

import numpy as np

import accord
from conftest import random_graph


def naive_cores(g: accord.Graph) -> list[int]:
    alive = set(range(g.n))
    deg = {v: int(d) for v, d in enumerate(g.degrees())}
    core = [0] * g.n
    k = 0
    while alive:
        v = min(alive, key=lambda x: (deg[x], x))
        k = max(k, deg[v])
        core[v] = k
        alive.remove(v)
        for w in g.neighbors(v).tolist():
            if w in alive:
                deg[w] -= 1
    return core


def test_core_decomposition_matches_reference() -> None:
    for seed in range(20):
        g = random_graph(1 + seed * 2, 0.1 + 0.04 * seed, seed)
        c = accord.core_decomposition(g)
        assert c.core.tolist() == naive_cores(g)
        assert accord.core_numbers(g).tolist() == c.core.tolist()
        assert accord.degeneracy_order(g).tolist() == c.order.tolist()
        assert sorted(c.order.tolist()) == list(range(g.n))
        assert all(c.order[c.position[v]] == v for v in range(g.n))
        assert np.all(np.diff(c.core[c.order]) >= 0)
        assert c.degeneracy == max(c.core.tolist())
        tail = c.order[g.n - c.clique_tail :]
        assert accord.is_clique(g, tail)


def test_empty_graph() -> None:
    c = accord.core_decomposition(accord.Graph(0))
    assert c.core.shape == (0,) and c.degeneracy == 0 and c.clique_tail == 0
