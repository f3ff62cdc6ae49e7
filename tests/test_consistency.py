"""Consistency graphs: the builders against numpy references, weights, distinctness, the
Python-callback path, errors, and the real 3DMatch correspondences."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import accord
from conftest import needs


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def associations(n: int, inliers: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    src = rng.random((n, 3))
    rot = random_rotation(rng)
    dst = rng.random((n, 3))
    k = int(n * inliers)
    dst[:k] = src[:k] @ rot.T + [0.5, -1.0, 2.0] + rng.uniform(-0.01, 0.01, (k, 3))
    return src, dst


def naive_edges(src, dst, eps, dmin=0.0):
    i, j = np.triu_indices(len(src), 1)
    a = np.linalg.norm(src[i] - src[j], axis=1)
    b = np.linalg.norm(dst[i] - dst[j], axis=1)
    keep = (np.abs(a - b) <= eps) & (a >= dmin) & (b >= dmin)
    return np.stack([i[keep], j[keep]], axis=1), np.abs(a - b)[keep]


@pytest.mark.parametrize("dmin", [0.0, 0.3])
@pytest.mark.parametrize("threads", [None, 1, 2])
def test_matches_numpy_reference(dmin: float, threads: int | None) -> None:
    src, dst = associations(300, 0.2, 1)
    g = accord.consistency_graph(src, dst, noise_bound=0.02, min_distance=dmin, threads=threads)
    expect, _ = naive_edges(src, dst, 0.04, dmin)
    assert isinstance(g, accord.Graph)
    assert g.n == 300
    np.testing.assert_array_equal(g.edges(), expect)


def test_weighted_graph() -> None:
    src, dst = associations(250, 0.3, 2)
    beta = 0.02
    w = accord.consistency_graph(src, dst, beta, weighted=True)
    assert isinstance(w, accord.WeightedGraph)
    assert w.graph == accord.consistency_graph(src, dst, beta)
    expect, c = naive_edges(src, dst, 2 * beta)
    np.testing.assert_array_equal(w.graph.edges(), expect)
    # default sigma = noise_bound
    np.testing.assert_allclose(w.weights, np.exp(-(c**2) / (2 * beta**2)), rtol=1e-12)
    assert not w.weights.flags.writeable
    w2 = accord.consistency_graph(src, dst, beta, weighted=True, sigma=0.5 * beta)
    np.testing.assert_allclose(w2.weights, np.exp(-(c**2) / (2 * (0.5 * beta) ** 2)), rtol=1e-12)
    needs("scipy")
    a = w.to_scipy()
    assert a.shape == (250, 250) and (a != a.T).nnz == 0
    assert a[expect[0, 0], expect[0, 1]] == w.weights[0]


def test_inliers_are_the_maximum_clique() -> None:
    src, dst = associations(200, 0.25, 3)
    # noise up to 0.01 per coordinate: at most 0.01 * sqrt(3) per point
    g = accord.consistency_graph(src, dst, noise_bound=0.0175)
    r = accord.max_clique(g, solver="exact")
    assert set(range(50)) <= set(r.vertices.tolist())


def test_distinctness_with_all_to_all() -> None:
    rng = np.random.default_rng(4)
    cloud = rng.random((8, 3))
    target = (cloud @ random_rotation(rng).T)[:6]
    # a near-duplicate of target point 0: (s, 0) and (s, 6) agree on distances (0 vs 1e-4)
    target = np.r_[target, target[:1] + 1e-4]
    pairs = accord.all_to_all(8, 7)
    assert pairs.shape == (56, 2) and pairs.dtype == np.int64
    p, q = cloud[pairs[:, 0]], target[pairs[:, 1]]
    plain = accord.consistency_graph(p, q, noise_bound=1e-3)
    g = accord.consistency_graph(p, q, noise_bound=1e-3, endpoints=pairs)
    for u, v in plain.edges():
        shares = pairs[u, 0] == pairs[v, 0] or pairs[u, 1] == pairs[v, 1]
        assert g.has_edge(u, v) == (not shares)
    assert g.m < plain.m
    assert accord.max_clique(plain, solver="exact").size == 7  # (0, 0) and (0, 6) together
    r = accord.max_clique(g, solver="exact")
    assert r.size == 6 and {i * 7 + i for i in range(1, 6)} <= set(r.vertices.tolist())


def test_point_normal_graph() -> None:
    rng = np.random.default_rng(5)
    p = rng.random((80, 3))
    n = rng.normal(size=(80, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    rot = random_rotation(rng)
    q, m = p @ rot.T + 1.0, n @ rot.T
    m[40:] = rng.normal(size=(40, 3))
    g = accord.point_normal_consistency_graph(p, n, q, m, 1e-6, 0.05)
    assert g.induced_subgraph(np.arange(40)).m == 40 * 39 // 2
    # the distance test alone joins everything; the normals remove most outlier pairs
    assert accord.consistency_graph(p, q, 1e-6).m == 80 * 79 // 2
    assert g.m < 40 * 39 // 2 + 200
    flipped = accord.point_normal_consistency_graph(p, n, q, -m, 1e-6, 0.05, oriented=False)
    assert flipped.induced_subgraph(np.arange(40)).m == 40 * 39 // 2
    with pytest.raises(accord.ConsistencyError, match="source normals row 3 is zero"):
        bad = n.copy()
        bad[3] = 0.0
        accord.point_normal_consistency_graph(p, bad, q, m, 0.01, 0.05)


def test_callback_path_equals_builtin_and_batches() -> None:
    src, dst = associations(120, 0.3, 6)
    calls: list[int] = []

    def same_distance(i: np.ndarray, j: np.ndarray) -> np.ndarray:
        assert i.dtype == np.int64 and j.dtype == np.int64 and (i < j).all()
        calls.append(len(i))
        a = np.linalg.norm(src[i] - src[j], axis=1)
        b = np.linalg.norm(dst[i] - dst[j], axis=1)
        return np.abs(a - b) <= 0.04

    expect = accord.consistency_graph(src, dst, noise_bound=0.02)
    pairs = 120 * 119 // 2
    for batch in [1000, 7, 119, 10**6]:
        calls.clear()
        g = accord.consistency_graph_from_invariant(src, dst, same_distance, batch=batch)
        assert g == expect
        assert sum(calls) == pairs
        assert len(calls) == math.ceil(pairs / batch)
        assert max(calls) <= batch


def test_callback_errors() -> None:
    src = np.zeros((5, 3))
    with pytest.raises(accord.ConsistencyError, match="bool mask"):
        accord.consistency_graph_from_invariant(src, src, lambda i, j: np.ones(len(i)))
    with pytest.raises(accord.ConsistencyError, match="bool mask"):
        accord.consistency_graph_from_invariant(src, src, lambda i, j: np.ones(3, dtype=bool))
    with pytest.raises(ZeroDivisionError):
        accord.consistency_graph_from_invariant(src, src, lambda i, j: 1 / 0)
    with pytest.raises(accord.ConsistencyError, match="differ in length"):
        accord.consistency_graph_from_invariant(src, src[:4], lambda i, j: i < j)
    with pytest.raises(accord.ConsistencyError, match="at least 2"):
        accord.consistency_graph_from_invariant(src[:1], src[:1], lambda i, j: i < j)
    with pytest.raises(accord.ConsistencyError, match="batch"):
        accord.consistency_graph_from_invariant(src, src, lambda i, j: i < j, batch=0)
    g = accord.consistency_graph_from_invariant(src, src, lambda i, j: j - i == 1)
    assert g.edges().tolist() == [[0, 1], [1, 2], [2, 3], [3, 4]]


def test_bad_input() -> None:
    ok = np.random.default_rng(0).random((10, 3))
    nan = ok.copy()
    nan[7, 1] = np.nan
    with pytest.raises(accord.ConsistencyError, match="target points row 7"):
        accord.consistency_graph(ok, nan, 0.1)
    with pytest.raises(accord.ConsistencyError, match="10 rows vs 9 rows"):
        accord.consistency_graph(ok, ok[:9], 0.1)
    with pytest.raises(accord.ConsistencyError, match=r"shape \(n, 3\)"):
        accord.consistency_graph(ok[:, :2], ok[:, :2], 0.1)
    with pytest.raises(accord.ConsistencyError, match="at least 2"):
        accord.consistency_graph(ok[:1], ok[:1], 0.1)
    with pytest.raises(accord.ConsistencyError, match="numeric"):
        accord.consistency_graph([["a", "b", "c"]] * 3, ok[:3], 0.1)
    for kwargs in [
        {"noise_bound": -1.0},
        {"noise_bound": float("nan")},
        {"noise_bound": 0.1, "min_distance": -1},
        {"noise_bound": 0.1, "sigma": 0.1},
        {"noise_bound": 0.1, "weighted": True, "sigma": 0.0},
        {"noise_bound": 0.1, "threads": 0},
        {"noise_bound": 0.1, "threads": 10**6},
        {"noise_bound": 0.1, "threads": 2**70},
        {"noise_bound": 0.1, "endpoints": np.zeros((9, 2), dtype=int)},
        {"noise_bound": 0.1, "endpoints": -np.ones((10, 2), dtype=int)},
    ]:
        with pytest.raises(accord.ConsistencyError):
            accord.consistency_graph(ok, ok, **kwargs)  # type: ignore[call-overload]
    assert issubclass(accord.ConsistencyError, ValueError)
    with pytest.raises(accord.ConsistencyError):
        accord.all_to_all(-1, 3)
    with pytest.raises(accord.ConsistencyError, match="exceed"):
        accord.all_to_all(2**20, 2**20)
    assert accord.all_to_all(0, 5).shape == (0, 2)


def test_real_3dmatch(data_dir: Path) -> None:
    corr = np.loadtxt(data_dir / "registration/3dmatch_mac_correspondences/corr_data.txt")
    src, dst = corr[:, :3], corr[:, 3:]
    for tau, m in [(0.025, 809_605), (0.05, 1_567_895), (0.1, 2_902_607)]:
        g = accord.consistency_graph(src, dst, noise_bound=tau)
        assert (g.n, g.m) == (5678, m)
        if tau == 0.05:
            r = accord.max_clique(g, solver="exact", threads=2)
            assert r.optimal and r.size == 149
