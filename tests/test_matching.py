from __future__ import annotations

import itertools
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import accord
import accord.matching as M
from conftest import needs


def permuted(n: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Random points, the same points permuted (G2 node a = G1 node perm[a]), the truth."""
    rng = np.random.default_rng(seed)
    P = rng.uniform(0, 1000, (n, 2))
    perm = rng.permutation(n)
    return P, P[perm], np.argsort(perm)


def test_index_convention() -> None:
    # one edge in each graph: K pairs (0,0)-(1,1) and (0,1)-(1,0); index a*n1 + i
    g = accord.Graph(2, [[0, 1]])
    K = M.affinity(g, g, node_aff=[[1.0, 2.0], [3.0, 4.0]], edge_aff=[[5.0]])
    D = K.to_dense()
    assert D.shape == (4, 4)
    assert np.allclose(np.diag(D), [1.0, 3.0, 2.0, 4.0])  # (0,0), (1,0), (0,1), (1,1)
    assert D[0, 3] == D[3, 0] == D[2, 1] == D[1, 2] == 5.0
    assert D[0, 1] == D[0, 2] == 0.0
    assert K.objective([0, 1]) == 1.0 + 4.0 + 2 * 5.0


def test_dense_sparse_scipy_agree() -> None:
    needs("scipy")
    rng = np.random.default_rng(1)
    g1, g2 = (
        accord.Graph(
            n, [[u, v] for u, v in itertools.combinations(range(n), 2) if rng.random() < 0.5]
        )
        for n in (5, 6)
    )
    node = rng.random((5, 6))
    edge = rng.random((g1.m, g2.m))
    Ks = M.affinity(g1, g2, node_aff=node, edge_aff=edge)
    Kd = M.affinity(g1, g2, node_aff=node, edge_aff=edge, sparse=False)
    assert Ks.kind == "sparse" and Kd.kind == "dense"
    assert np.array_equal(Ks.to_dense(), Kd.to_dense())
    assert np.array_equal(Ks.to_scipy().toarray(), Ks.to_dense())
    again = M.Affinity.from_scipy(Ks.to_scipy(), 5, 6)
    assert np.array_equal(again.to_dense(), Ks.to_dense())
    x = rng.random(30)
    assert np.allclose(Ks.matvec(x), Ks.to_dense() @ x)
    # solve accepts arrays and scipy matrices too
    r1 = M.solve(Ks, method="sm")
    r2 = M.solve(Ks.to_dense(), 5, 6, method="sm")
    r3 = M.solve(Ks.to_scipy(), 5, 6, method="sm")
    assert r1.assignment.tolist() == r2.assignment.tolist() == r3.assignment.tolist()


def test_koopmans_beckmann_is_the_lawler_form() -> None:
    g = accord.Graph(4, [[0, 1], [1, 2], [2, 3]])
    A = np.zeros((4, 4))
    for u, v in g.edges():
        A[u, v] = A[v, u] = 1.0
    kb = M.Affinity.koopmans_beckmann(A, A)
    assert np.array_equal(kb.to_dense(), M.affinity(g, g).to_dense())
    assert kb.kind == "koopmans-beckmann"


@pytest.mark.parametrize("method", [m for m in M.methods() if m != "schellewald"])
def test_every_method_recovers_a_permutation(method: str) -> None:
    # schellewald (an SDP with a PSD block of side 226 here) is tested on small graphs in
    # test_matching_fgm.py; FGM needs the factorized form
    P, Q, truth = permuted(15, seed=2)
    K = M.delaunay_affinity(P, Q, factorized=method.startswith("fgm"))
    r = M.solve(K, 15, 15, method=method)
    assert M.accuracy(r.assignment, truth) == 1.0
    assert (
        r.method == method and r.seconds >= 0 and r.iterations >= (method != "pm")
    )  # pm: one-shot, 0 steps
    assert r.X.shape == (15, 15) and r.assignment.dtype == np.int64
    assert not r.assignment.flags.writeable
    assert r.objective == pytest.approx(K.objective(truth))
    assert M.objective_ratio(K, r.assignment, truth) == pytest.approx(1.0)
    json.dumps(r.to_dict())


def test_unequal_sizes_and_dummies() -> None:
    P, _, _ = permuted(14, seed=3)
    K = M.delaunay_affinity(P[:10], P)
    r = M.solve(K, method="rrwm")
    assert r.assignment.shape == (10,) and len(set(r.assignment.tolist())) == 10
    K2 = M.delaunay_affinity(P, P[:10])
    r2 = M.solve(K2, method="ipfp")
    assert (r2.assignment == -1).sum() == 4
    assert K.padded(14, 14).n1 == 14


def test_settings_and_errors() -> None:
    assert M.method_settings("rrwm") == {
        "alpha": 0.2,
        "beta": 30.0,
        "max_iter": 300,
        "tol": 1e-25,
        "sinkhorn_iter": 100,
        "sinkhorn_tol": 1e-3,
    }
    for m in M.methods():
        assert M.method_settings(m).keys() == M.method_setting_docs(m).keys()
    P, Q, _ = permuted(8, seed=4)
    K = M.delaunay_affinity(P, Q)
    with pytest.raises(accord.SolverSettingError, match="unknown matching method"):
        M.solve(K, method="nope")
    with pytest.raises(accord.SolverSettingError, match="has no setting"):
        M.solve(K, method="sm", gamma=1.0)
    with pytest.raises(accord.SolverSettingError, match="alpha"):
        M.solve(K, method="rrwm", alpha=2.0)
    with pytest.raises(accord.SolverSettingError, match="integer"):
        M.solve(K, method="sm", max_iter=1.5)
    with pytest.raises(accord.SolverSettingError):
        M.delaunay_affinity(P, Q, sigma=-1.0)
    with pytest.raises(accord.MatchingInputError, match="shape"):
        M.delaunay_affinity(P[:, :1], Q)
    with pytest.raises(accord.MatchingInputError, match="non-finite"):
        M.delaunay_affinity(np.full((3, 2), np.nan), Q)
    with pytest.raises(accord.MatchingInputError, match="not symmetric"):
        M.Affinity.from_dense(np.triu(np.ones((4, 4))), 2, 2)
    with pytest.raises(accord.MatchingInputError, match="n1 and n2"):
        M.solve(np.eye(4))
    with pytest.raises(accord.MatchingInputError, match="do not match"):
        M.solve(K, 3, 8)
    with pytest.raises(accord.MatchingInputError, match="edge"):
        M.affinity((3, [[0, 5]]), (3, [[0, 1]]))
    with pytest.raises(accord.MatchingInputError, match="repeated"):
        M.affinity((3, [[0, 1], [1, 0]]), (3, [[0, 1]]))
    with pytest.raises(accord.MatchingInputError, match="edge_aff"):
        M.affinity((3, [[0, 1]]), (3, [[0, 1]]), edge_aff=np.ones((2, 1)))
    with pytest.raises(accord.MatchingInputError):
        K.objective([0, 0, 1, 2, 3, 4, 5, 6])
    assert issubclass(accord.MatchingInputError, ValueError)


def test_dense_conversion_of_a_huge_k_is_refused() -> None:
    rng = np.random.default_rng(5)
    K = M.delaunay_affinity(rng.random((200, 2)), rng.random((200, 2)))
    with pytest.raises(accord.ProblemTooLargeError):
        K.to_dense()


def test_linear_assignment_against_brute_force() -> None:
    rng = np.random.default_rng(6)
    for nr, nc in [(3, 3), (2, 5), (5, 2), (4, 4), (1, 3)]:
        cost = rng.normal(size=(nr, nc))
        cols = M.linear_assignment(cost)
        best = min(
            sum(cost[i, p[i]] for i in range(nr))
            if nr <= nc
            else sum(cost[p[j], j] for j in range(nc))
            for p in itertools.permutations(range(max(nr, nc)), min(nr, nc))
        )
        total = sum(cost[i, c] for i, c in enumerate(cols) if c >= 0)
        assert total == pytest.approx(best)
        assert (cols >= 0).sum() == min(nr, nc)
        mx = M.linear_assignment(cost, maximize=True)
        assert sum(cost[i, c] for i, c in enumerate(mx) if c >= 0) == pytest.approx(
            -min(
                sum(-cost[i, p[i]] for i in range(nr))
                if nr <= nc
                else sum(-cost[p[j], j] for j in range(nc))
                for p in itertools.permutations(range(max(nr, nc)), min(nr, nc))
            )
        )
    with pytest.raises(accord.MatchingInputError):
        M.linear_assignment([[1.0, np.inf]])


def test_sinkhorn_and_edges() -> None:
    S = M.sinkhorn(np.random.default_rng(7).uniform(0.1, 1, (4, 4)))
    assert np.allclose(S.sum(0), 1) and np.allclose(S.sum(1), 1)
    with pytest.raises(accord.MatchingInputError):
        M.sinkhorn([[-1.0, 1.0]])
    e = M.delaunay_edges(np.random.default_rng(8).random((50, 2)))
    assert e.shape[1] == 2 and (e[:, 0] < e[:, 1]).all() and len(e) <= 3 * 50 - 6


def test_load_points_and_cli(tmp_path: Path) -> None:
    P, Q, truth = permuted(12, seed=9)
    np.savetxt(tmp_path / "a.txt", P)
    np.save(tmp_path / "b.npy", Q)
    assert np.allclose(M.load_points(tmp_path / "a.txt"), P)
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "accord",
            "match",
            str(tmp_path / "a.txt"),
            str(tmp_path / "b.npy"),
            "--method",
            "ipfp",
            "--json",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["assignment"] == truth.tolist() and out["method"] == "ipfp"
    assert out["n1"] == out["n2"] == 12
    (tmp_path / "bad.txt").write_text("1 2 3\n4 5 6\n")
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "accord",
            "match",
            str(tmp_path / "bad.txt"),
            str(tmp_path / "b.npy"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 2 and "(n, 2)" in p.stderr and p.stdout == ""
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "accord",
            "match",
            str(tmp_path / "a.txt"),
            str(tmp_path / "b.npy"),
            "--method",
            "nope",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 2 and "unknown matching method" in p.stderr


def test_cmu_house_pairs(data_dir: Path) -> None:
    frames = M.load_cmu("house", data_dir)
    assert frames.shape == (111, 30, 2)
    assert M.load_cmu("hotel", data_dir).shape == (101, 30, 2)
    rng = np.random.default_rng(0)
    perm = rng.permutation(30)
    K = M.delaunay_affinity(frames[0], frames[50][perm])
    for method in ("rrwm", "ipfp"):
        r = M.solve(K, method=method)
        assert M.accuracy(r.assignment, np.argsort(perm)) == 1.0
    with pytest.raises(accord.MatchingInputError):
        M.load_cmu("willow", data_dir)


@pytest.mark.parametrize(
    "module",
    [
        "accord.matching",
        "accord.matching.affinity",
        "accord.matching.solve",
        "accord.matching.metrics",
    ],
)
def test_docstring_examples_run(module: str) -> None:
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0 and result.attempted > 0


def test_public_names_are_documented() -> None:
    import types

    for name in M.__all__:
        obj = getattr(M, name)
        if isinstance(obj, (type, types.FunctionType)):
            assert obj.__doc__, name


def test_empty_and_tiny_problems() -> None:
    empty = np.zeros((0, 2))
    for method in M.methods():
        if method == "schellewald":
            needs("cvxpy")
        f = method.startswith("fgm")
        r = M.solve(M.delaunay_affinity(empty, empty, factorized=f), method=method)
        assert r.assignment.shape == (0,) and r.objective == 0.0
        K = M.delaunay_affinity([[0.0, 0.0]], [[5.0, 5.0], [1.0, 1.0]], factorized=f)
        r = M.solve(K, method=method)
        assert r.assignment.shape == (1,) and 0 <= r.assignment[0] < 2


def test_benchmark_script_runs(data_dir: Path) -> None:
    from benchmarks import matching as bench

    frames = M.load_cmu("house", data_dir)[:12]
    res = bench.cmu_benchmark(frames, ["sm", "rrwm", "ga-fgm", "pm-zass"], [0, 10])
    assert res["methods"]["rrwm"]["acc"] == [1.0, 1.0]
    assert res["methods"]["ga-fgm"]["acc"][0] == 1.0  # a variant row: GA with normalize=1
    assert res["methods"]["pm-zass"]["acc"][0] == 1.0  # PM with the authors' projection
    assert res["methods"]["sm"]["pairs"] == [12, 2]
    big = bench.large_benchmark(60, ["ipfp"])
    assert big["methods"]["ipfp"]["acc"] == 1.0 and big["nnz"] > 0


def _exchange_neighbours(a: np.ndarray, n2: int) -> list[np.ndarray]:
    """Every matching one 2-opt move away: two rows trade partners, or a row takes a free node."""
    out = []
    for i in range(len(a)):
        for j in range(i + 1, len(a)):
            b = a.copy()
            b[[i, j]] = b[[j, i]]
            out.append(b)
        for c in set(range(n2)) - set(a.tolist()):
            b = a.copy()
            b[i] = c
            out.append(b)
    return out


@pytest.mark.parametrize("form", ["dense", "sparse", "factorized"])
def test_two_opt_is_a_local_optimum_that_never_loses(form: str) -> None:
    rng = np.random.default_rng(3)
    for trial in range(30):
        n1, n2 = (int(v) for v in rng.integers(2, 6, 2))
        P1, P2 = rng.uniform(0, 100, (n1, 2)), rng.uniform(0, 100, (n2, 2))
        K = M.delaunay_affinity(P1, P2, sigma=800.0, factorized=form == "factorized")
        if form == "dense":
            K = M.Affinity.from_dense(K.to_dense(), n1, n2)
        start = np.full(n1, -1, dtype=np.int64)
        m = min(n1, n2) - int(rng.integers(0, 2))
        start[rng.permutation(n1)[:m]] = rng.permutation(n2)[:m]
        out = M.two_opt(K, start)
        value = K.objective(out)
        assert value >= K.objective(start) - 1e-12, trial
        for b in _exchange_neighbours(out, n2):
            assert K.objective(b) <= value + 1e-9 * max(1.0, value), (trial, b, out)


def test_two_opt_climbs_past_ipfp_and_rejects_bad_input() -> None:
    from accord.matching.joint import ipfp_refine

    P1, P2, truth = permuted(25, 4)
    rng = np.random.default_rng(0)
    K = M.delaunay_affinity(P1, P2 + rng.normal(0, 12.0, P2.shape))
    gains = []
    for seed in range(5):
        start = np.random.default_rng(seed).permutation(25)
        ipfp = ipfp_refine(K, start)
        polished = M.two_opt(K, ipfp)
        gains.append(K.objective(polished) - K.objective(ipfp))
    assert min(gains) >= 0.0 and max(gains) > 0.0  # IPFP's fixed points are not 2-opt optima
    assert M.two_opt(K, truth, max_swaps=0).tolist() == truth.tolist()
    from accord.errors import MatchingInputError, SolverSettingError

    for bad in (
        truth[:-1],
        np.r_[truth[:-1], truth[0]],
        truth.astype(float),
        np.r_[truth[:-1], -2],
    ):
        with pytest.raises(MatchingInputError, match="assignment"):
            M.two_opt(K, bad)
    with pytest.raises(MatchingInputError, match="Affinity"):
        M.two_opt(K.to_dense(), truth)  # type: ignore[arg-type]
    with pytest.raises(SolverSettingError, match="max_swaps"):
        M.two_opt(K, truth, max_swaps=-1)


def test_cli_two_opt_polishes_the_method_answer(tmp_path: Path) -> None:
    P, Q, _truth = permuted(15, seed=2)
    Q = Q + np.random.default_rng(0).normal(0, 25.0, Q.shape)
    np.savetxt(tmp_path / "a.txt", P)
    np.savetxt(tmp_path / "b.txt", Q)

    def run(*extra: str) -> subprocess.CompletedProcess[str]:
        cmd = [sys.executable, "-m", "accord", "match", str(tmp_path / "a.txt")]
        cmd += [str(tmp_path / "b.txt"), *extra]
        return subprocess.run(cmd, capture_output=True, text=True, timeout=120)

    p = run("--method", "sm", "--two-opt", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    K = M.delaunay_affinity(P, Q)
    assert out["two_opt"]["method_assignment"] == M.solve(K, method="sm").assignment.tolist()
    assert out["objective"] >= out["two_opt"]["method_objective"]
    assert out["objective"] == pytest.approx(K.objective(np.array(out["assignment"])))
    assert out["assignment"] == M.two_opt(K, M.solve(K, method="sm").assignment).tolist()
    p = run("--method", "sm", "--two-opt")
    assert p.returncode == 0 and "2-opt: objective" in p.stdout
    p = run("--method", "joint", "--two-opt")
    assert p.returncode == 2 and "--two-opt" in p.stderr
