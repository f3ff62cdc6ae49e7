"""FGM-U/FGM-D on the factorized affinity, and Schellewald & Schnörr's SDP relaxation."""

from __future__ import annotations

import itertools
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

import accord
import accord.matching as M
from conftest import needs


def permuted(n: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    P = rng.uniform(0, 500, (n, 2))
    perm = rng.permutation(n)
    return P, P[perm], np.argsort(perm)


def brute_force(K: M.Affinity) -> float:
    return max(K.objective(np.array(p)) for p in itertools.permutations(range(K.n1)))


def random_graphs(
    rng: np.random.Generator, n: int, directed: bool
) -> tuple[tuple[int, np.ndarray], tuple[int, np.ndarray], np.ndarray, np.ndarray]:
    pairs = itertools.permutations(range(n), 2) if directed else itertools.combinations(range(n), 2)
    all_pairs = list(pairs)
    e1 = np.array([p for p in all_pairs if rng.random() < 0.5], dtype=np.int64).reshape(-1, 2)
    e2 = np.array([p for p in all_pairs if rng.random() < 0.5], dtype=np.int64).reshape(-1, 2)
    return (n, e1), (n, e2), rng.random((n, n)), rng.random((len(e1), len(e2)))


def test_factorized_form_is_the_same_matrix() -> None:
    rng = np.random.default_rng(0)
    for directed in (False, True):
        g1, g2, node, edge = random_graphs(rng, 5, directed)
        kw = {"node_aff": node, "edge_aff": edge, "directed": directed}
        Kf = M.affinity(g1, g2, factorized=True, **kw)
        Ks = M.affinity(g1, g2, **kw)
        assert Kf.kind == "factorized" and Ks.kind == "sparse"
        assert np.allclose(Kf.to_dense(), Ks.to_dense())
        x = rng.random(25)
        assert np.allclose(Kf.matvec(x), Ks.matvec(x))
        assert Kf.nnz == Ks.nnz
        assert Kf.padded(6, 7).to_dense().shape == (42, 42)
    P, Q, truth = permuted(12, 1)
    Kf, Ks = M.delaunay_affinity(P, Q, factorized=True), M.delaunay_affinity(P, Q)
    assert Kf.objective(truth) == pytest.approx(Ks.objective(truth))
    # every classic method runs on the factorized form and gives the same answer
    for m in ("sm", "ipfp", "rrwm"):
        assert np.array_equal(M.solve(Kf, method=m).assignment, M.solve(Ks, method=m).assignment)


@pytest.mark.parametrize("method", ["fgm-u", "fgm-d", "fgm"])
def test_fgm_recovers_a_noiseless_permuted_delaunay_matching(method: str) -> None:
    P, Q, truth = permuted(20, 2)
    K = M.delaunay_affinity(P, Q, factorized=True)
    r = M.solve(K, method=method)
    assert M.accuracy(r.assignment, truth) == 1.0
    assert r.objective == pytest.approx(K.objective(truth))
    assert r.method == ("fgm-d" if method == "fgm" else method)
    assert r.iterations >= 101  # at least one Frank-Wolfe step per alpha


def test_fgm_objective_at_least_sm_on_random_instances() -> None:
    rng = np.random.default_rng(3)
    wins = 0
    for trial in range(6):
        directed = trial % 2 == 1
        g1, g2, _, edge = random_graphs(rng, 9, directed)
        K = M.affinity(g1, g2, edge_aff=edge, directed=directed, factorized=True)
        sm = M.solve(K, method="sm").objective
        d = M.solve(K, method="fgm-d").objective
        assert d >= sm - 1e-9
        if not directed:
            u = M.solve(K, method="fgm-u").objective
            assert u >= sm - 1e-9
        wins += d > sm + 1e-9
    assert wins >= 1  # FGM is not merely tied with SM


def test_fgm_with_unequal_sizes_uses_dummies() -> None:
    P, _, _ = permuted(14, 4)
    K = M.delaunay_affinity(P[:10], P, factorized=True)
    r = M.solve(K, method="fgm-d")
    assert r.assignment.tolist() == list(range(10))
    r2 = M.solve(M.delaunay_affinity(P, P[:10], factorized=True), method="fgm-u")
    assert (r2.assignment == -1).sum() == 4
    assert r2.assignment[:10].tolist() == list(range(10))


def test_fgm_house_pair(data_dir: Path) -> None:
    frames = M.load_cmu("house", data_dir)
    perm = np.random.default_rng(5).permutation(30)
    K = M.delaunay_affinity(frames[0], frames[90][perm], factorized=True)
    truth = np.argsort(perm)
    for m in ("fgm-u", "fgm-d"):
        r = M.solve(K, method=m)
        assert M.accuracy(r.assignment, truth) == 1.0


def test_fgm_bad_inputs() -> None:
    P, Q, _ = permuted(8, 6)
    with pytest.raises(accord.MatchingInputError, match="factorized"):
        M.solve(M.delaunay_affinity(P, Q), method="fgm-d")
    with pytest.raises(accord.MatchingInputError, match="factorized"):
        M.solve(M.Affinity.from_dense(np.eye(4), 2, 2), method="fgm-u")
    g = (3, np.array([[0, 1], [1, 2]]))
    Kd = M.affinity(g, g, directed=True, factorized=True)
    with pytest.raises(accord.MatchingInputError, match="undirected"):
        M.solve(Kd, method="fgm-u")
    assert M.solve(Kd, method="fgm-d").assignment.tolist() == [0, 1, 2]
    with pytest.raises(accord.MatchingInputError, match="edge_aff"):
        M.affinity(g, g, edge_aff=np.ones((3, 2)), factorized=True)
    with pytest.raises(accord.MatchingInputError, match="self-loop"):
        M.affinity((2, np.array([[1, 1]])), g, factorized=True)
    with pytest.raises(accord.MatchingInputError, match="non-finite"):
        M.affinity(g, g, edge_aff=np.full((2, 2), np.nan), factorized=True)
    Kf = M.delaunay_affinity(P, Q, factorized=True)
    with pytest.raises(accord.SolverSettingError, match="steps"):
        M.solve(Kf, method="fgm-d", steps=1)
    with pytest.raises(accord.SolverSettingError, match="has no setting"):
        M.solve(Kf, method="fgm-u", alpha=0.5)
    assert M.method_settings("fgm")["steps"] == 101


@pytest.fixture
def cvxpy() -> ModuleType:
    return needs("cvxpy")


@pytest.mark.usefixtures("cvxpy")
def test_schellewald_equals_brute_force_on_tiny_instances() -> None:
    rng = np.random.default_rng(7)
    # noiseless permuted Delaunay graphs: the relaxation is tight
    for n in (4, 5):
        P, Q, truth = permuted(n, n)
        K = M.delaunay_affinity(P, Q)
        r = M.schellewald(K)
        assert r.assignment.tolist() == truth.tolist()
        assert r.objective == pytest.approx(brute_force(K))
        assert r.bound >= r.objective - 1e-6 and r.status == "optimal"
    # random dense symmetric affinities: rounded = brute-force optimum <= SDP bound
    for _ in range(3):
        A = rng.random((16, 16))
        K = M.Affinity.from_dense((A + A.T) / 2, 4, 4)
        r = M.solve(K, method="schellewald", rounds=50)
        best = brute_force(K)
        assert r.objective == pytest.approx(best)
        assert isinstance(r, M.SdpMatchResult) and r.bound >= best - 1e-5


@pytest.mark.usefixtures("cvxpy")
def test_schellewald_rectangular_and_solvers() -> None:
    P, _, _ = permuted(5, 8)
    K = M.delaunay_affinity(P[:3], P)
    r = M.schellewald(K, solver="SCS")
    assert r.assignment.tolist() == [0, 1, 2]
    r2 = M.schellewald(M.delaunay_affinity(P, P[:3]), nonneg=True)
    assert (r2.assignment == -1).sum() == 2 and r2.assignment[:3].tolist() == [0, 1, 2]


@pytest.mark.usefixtures("cvxpy")
def test_schellewald_bad_inputs() -> None:
    P, Q, _ = permuted(4, 9)
    K = M.delaunay_affinity(P, Q)
    with pytest.raises(accord.SolverSettingError, match="solver"):
        M.schellewald(K, solver="nope")
    with pytest.raises(accord.SolverSettingError, match="rounds"):
        M.schellewald(K, rounds=-1)
    with pytest.raises(accord.SolverSettingError, match="has no setting"):
        M.solve(K, method="schellewald", beta=1.0)
    with pytest.raises(accord.MatchingInputError, match="n1 and n2"):
        M.schellewald(np.eye(16))
    with pytest.raises(accord.MatchingInputError, match="symmetric"):
        M.schellewald(np.triu(np.ones((16, 16))), 4, 4)
    rng = np.random.default_rng(0)
    big = M.delaunay_affinity(rng.random((31, 2)), rng.random((30, 2)))
    with pytest.raises(accord.ProblemTooLargeError, match="PSD"):
        M.schellewald(big)
