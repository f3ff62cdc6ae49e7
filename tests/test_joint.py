"""The joint SDP (Krahn, Bernard & Golyanik 2021, §3): KPSVD, HOPE, MAX-CUT, PM-SDP, joint."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import accord.matching as M
from accord.cli import main as cli_main
from accord.errors import MatchingInputError, ProblemTooLargeError, SolverSettingError
from accord.matching._conic import ConicProgram
from accord.matching.hope import hope, hope_rank
from accord.matching.kpsvd import kpsvd
from accord.matching.maxcut import maxcut
from accord.matching.pmsdp import add_registration, reduced_costs
from conftest import needs

cp = needs("cvxpy")
needs("clarabel")
needs("scs")

J = sys.modules["accord.matching.joint"]


def sym(rng: np.random.Generator, n: int) -> np.ndarray:
    a = rng.normal(size=(n, n))
    return a + a.T


def two_blobs(rng: np.random.Generator, sizes: tuple[int, int]) -> np.ndarray:
    return np.vstack([rng.uniform(0, 100, (sizes[0], 2)), rng.uniform(400, 500, (sizes[1], 2))])


# -- KPSVD --------------------------------------------------------------------------------
def test_kpsvd_reconstructs_a_sum_of_kronecker_products() -> None:
    rng = np.random.default_rng(0)
    n1, n2 = 4, 5
    K = sum(np.kron(sym(rng, n2), sym(rng, n1)) for _ in range(3))
    t = kpsvd(K, n1, n2, k=10)
    assert t.k == 3  # the rank of the rearrangement
    assert t.A.shape == (3, n2, n2) and t.B.shape == (3, n1, n1)
    assert np.allclose(t.dense(), K, atol=1e-9)
    assert t.energy == pytest.approx(1.0)
    one = kpsvd(K, n1, n2, k=1)  # best single term: its energy is s1² / Σs²
    assert one.energy == pytest.approx(t.sigma[0] ** 2 / np.sum(t.sigma**2))
    assert np.linalg.norm(one.dense() - K) < np.linalg.norm(K)


def test_kpsvd_of_a_delaunay_affinity_keeps_the_objective() -> None:
    rng = np.random.default_rng(1)
    P = rng.uniform(0, 300, (9, 2))
    perm = rng.permutation(9)
    K = M.delaunay_affinity(P, P[perm] + rng.normal(0, 3, (9, 2)))
    t = kpsvd(K, k=81)
    assert np.allclose(t.dense(), K.to_dense(), atol=1e-9)
    assign = rng.permutation(9)
    X = np.zeros((9, 9))
    X[np.arange(9), assign] = 1
    kb = sum(np.trace(X.T @ b @ X @ a.T) for a, b in zip(t.A, t.B))
    assert kb == pytest.approx(K.objective(assign))
    assert all(np.allclose(b, b.T) for b in t.B)  # undirected: symmetric factors


def test_kpsvd_bad_input() -> None:
    with pytest.raises(MatchingInputError):
        kpsvd(np.zeros((5, 5)), 2, 2)
    with pytest.raises(MatchingInputError):
        kpsvd(np.zeros((4, 4)), 2, 2)  # zero K
    with pytest.raises(SolverSettingError):
        kpsvd(np.eye(4), 2, 2, k=0)


# -- HOPE ---------------------------------------------------------------------------------
def test_hope_factorises_the_common_neighbour_proximity() -> None:
    rng = np.random.default_rng(2)
    A = sym(rng, 7)
    e = hope(A, dim=7)
    assert e.symmetric and e.dim == 7
    C = np.eye(7) - 1 / 7  # the embeddings are centred, i.e. C S C is factorised
    assert np.allclose(e.left.T @ e.right, C @ (A @ A) @ C, atol=1e-8)
    assert np.allclose(e.left.mean(axis=1), 0) and np.allclose(e.right.mean(axis=1), 0)
    assert not hope(rng.normal(size=(6, 6)), dim=3).symmetric


def test_hope_rank_by_energy() -> None:
    assert hope_rank([5.0, 3.0, 1.0, 1.0], 0.5) == 1
    assert hope_rank([5.0, 3.0, 1.0, 1.0], 0.8) == 2
    assert hope_rank([5.0, 3.0, 1.0, 1.0], 1.0) == 4
    A = np.diag([10.0, 1.0, 1.0, 1.0, 1.0])  # S = A² puts 100 / 104 on the first value
    assert hope(A, threshold=0.9, min_dim=1).dim == 1
    assert hope(A, threshold=0.9).dim == 2  # min_dim
    with pytest.raises(SolverSettingError):
        hope(A, threshold=1.5)
    with pytest.raises(SolverSettingError):
        hope(A, dim=6)
    with pytest.raises(MatchingInputError):
        hope(np.ones((2, 3)))


# -- MAX-CUT ------------------------------------------------------------------------------
@pytest.mark.parametrize("solver", ["scs", "clarabel"])
def test_goemans_williamson_recovers_a_planted_split(solver: str) -> None:
    rng = np.random.default_rng(3)
    n = 24
    truth = np.repeat([0, 1], n // 2)
    pin, pout = 0.1, 0.7  # a cut maximises the weight between the two sides
    prob = np.where(truth[:, None] == truth[None, :], pin, pout)
    W = np.triu(rng.random((n, n)) < prob, 1) * rng.uniform(0.5, 1.0, (n, n))
    W = W + W.T
    r = maxcut(W, solver=solver)
    assert M.fscore(r.labels, truth) == 1.0
    assert r.cut <= r.bound + 1e-4
    assert r.cut >= 0.878 * r.bound  # the Goemans-Williamson guarantee


def test_maxcut_solvers_agree_and_cvxpy_route() -> None:
    rng = np.random.default_rng(4)
    P = rng.normal(size=(10, 2))
    W = np.linalg.norm(P[:, None] - P[None], axis=2)
    b = [maxcut(W, solver=s).bound for s in ("clarabel", "scs", "cvxpy:CLARABEL")]
    assert b[1] == pytest.approx(b[0], rel=1e-3)
    assert b[2] == pytest.approx(b[0], rel=1e-6)


def test_maxcut_bad_input() -> None:
    with pytest.raises(MatchingInputError):
        maxcut(np.array([[0.0, 1.0], [2.0, 0.0]]))  # asymmetric
    with pytest.raises(MatchingInputError):
        maxcut(-np.ones((3, 3)))
    with pytest.raises(SolverSettingError):
        maxcut(np.ones((3, 3)), solver="nope")


# -- PM-SDP: the split blocks have the optimum of Maron's blocks ---------------------------
def test_split_registration_blocks_are_exact() -> None:
    rng = np.random.default_rng(5)
    n, d = 4, 2
    P = rng.normal(size=(d, n))
    Q = (np.linalg.qr(rng.normal(size=(d, d)))[0] @ P)[:, rng.permutation(n)]
    Q = Q + rng.normal(0, 0.3, Q.shape)  # noisy, so the relaxation is not trivially tight

    prog = ConicProgram()
    xv = prog.variables(n * n).reshape(n, n)
    rows = np.arange(n)
    prog.equal(n, np.repeat(rows, n), xv.ravel(), 1.0, 1.0)
    prog.equal(n, np.tile(rows, n), xv.ravel(), 1.0, 1.0)
    prog.less(n * n, np.arange(n * n), xv.ravel(), -1.0, 0.0)
    add_registration(prog, xv, P, Q, 1.0, split=True)
    split = -prog.solve("clarabel").objective

    # Maron et al.'s unsplit block per point i of G1, modelled directly in cvxpy
    X = cp.Variable((n, n), nonneg=True)
    r = cp.Variable(d * d)
    B = cp.Variable((d * d, d * d), symmetric=True)
    Ys = [cp.Variable((n, d * d)) for _ in range(n)]
    cons = [cp.sum(X, axis=0) == 1, cp.sum(X, axis=1) == 1]
    obj = 0
    for i in range(n):
        x = X[i, :]
        Mi = cp.bmat(
            [
                [
                    np.ones((1, 1)),
                    cp.reshape(x, (1, n), order="F"),
                    cp.reshape(r, (1, d * d), order="F"),
                ],
                [cp.reshape(x, (n, 1), order="F"), cp.diag(x), Ys[i]],
                [cp.reshape(r, (d * d, 1), order="F"), Ys[i].T, B],
            ]
        )
        cons += [(Mi + Mi.T) / 2 >> 0, cp.sum(Ys[i], axis=0) == r]
        C = np.stack([np.outer(Q[:, j], P[:, i]).reshape(-1, order="F") for j in range(n)])
        obj = obj + cp.sum(cp.multiply(C, Ys[i]))
    for s1 in range(d):
        for s2 in range(s1, d):
            cons.append(sum(B[a + s1 * d, a + s2 * d] for a in range(d)) == float(s1 == s2))
            cons.append(sum(B[s1 + a * d, s2 + a * d] for a in range(d)) == float(s1 == s2))
    unsplit = cp.Problem(cp.Maximize(obj), cons).solve(solver="CLARABEL")
    assert split == pytest.approx(unsplit, rel=1e-5, abs=1e-6)


# -- joint --------------------------------------------------------------------------------
def test_column_generation_certifies_the_full_optimum() -> None:
    rng = np.random.default_rng(11)
    P = two_blobs(rng, (5, 5))
    perm = rng.permutation(10)
    Q = P[perm] + rng.normal(0, 15, P.shape)
    full = M.joint_match(P, Q, k=2, eps=None)
    grown = M.joint_match(P, Q, k=2, support=2, eps=None)
    assert full.pairs == 100 and full.rounds == 1
    assert grown.sdp_value == pytest.approx(full.sdp_value, rel=1e-5, abs=1e-6)
    assert grown.rounds >= 1 and grown.pairs <= 100
    tied = M.joint(P, Q, k=2, coupling="joint", eps=None)
    tied_grown = M.joint(P, Q, k=2, coupling="joint", support=2, eps=None)
    assert tied_grown.sdp_value == pytest.approx(tied.sdp_value, rel=1e-5, abs=1e-6)

    # the certificate is not vacuous: at the full optimum every reduced cost is >= 0, and a
    # support that misses the optimum shows a negative one
    K = M.point_affinity(P, Q)
    s = J._settings(2, 0.93, 2, None, None, True, "clarabel", None, "none", 1.0, 1, 0, None)
    emb = J._embeddings(kpsvd(K, k=2), s)

    def rho(support: np.ndarray | None) -> tuple[float, np.ndarray]:
        prog = ConicProgram()
        mat = J._build_matching(prog, 10, emb, None, True, support)
        sol = prog.solve("clarabel")
        z = sol.cone_duals
        base = z[mat.row_sums][:, None] + z[mat.col_sums][None, :]
        return -sol.objective, reduced_costs(prog, sol, mat.regs, base)

    best, r_full = rho(None)
    assert r_full.min() > -1e-7
    tiny = np.eye(10, dtype=bool)[np.argsort(rng.permutation(10))]  # one random permutation
    value, r_tiny = rho(tiny)
    assert value < best - 1e-6
    assert (r_tiny[~tiny] < -1e-7).any()


def test_joint_recovers_matching_and_clusters_on_a_noiseless_instance() -> None:
    rng = np.random.default_rng(6)
    P = two_blobs(rng, (6, 5))
    truth_c = np.repeat([0, 1], [6, 5])
    perm = rng.permutation(11)
    truth = np.argsort(perm)
    r = M.joint(P, P[perm], k=2)
    assert r.assignment.dtype == np.int64 and r.assignment.shape == (11,)
    assert M.accuracy(r.assignment, truth) == 1.0
    assert M.fscore(r.clusters1, truth_c) == 1.0
    assert M.fscore(r.clusters2, truth_c[perm]) == 1.0
    assert r.objective == pytest.approx(M.point_affinity(P, P[perm]).objective(truth))
    assert r.seconds > 0 and r.status in ("Solved", "AlmostSolved")
    assert set(np.unique(r.clusters1)) == {0, 1}


def test_coupling_only_tightens_the_relaxation() -> None:
    rng = np.random.default_rng(7)
    P = two_blobs(rng, (4, 4))
    perm = rng.permutation(8)
    Q = P[perm] + rng.normal(0, 20, P.shape)
    # optima compared to 1e-5: the solver's own tight tolerance, not the default 1e-5
    free = M.joint(P, Q, k=1, coupling="none", eps=None)
    tied = M.joint(P, Q, k=1, coupling="joint", eps=None)
    paper = M.joint(P, Q, k=1, coupling="paper", eps=None)
    assert free.coupling_active == 0
    assert tied.sdp_value <= free.sdp_value + 1e-5
    assert paper.sdp_value <= free.sdp_value + 1e-5
    for r in (free, tied, paper):
        assert sorted(r.assignment.tolist()) == list(range(8))


def test_cross_block_couples_low_rank_cuts_to_a_matching() -> None:
    y1 = np.repeat([1.0, -1.0], [3, 3])
    perm = np.array([2, 0, 1, 4, 5, 3])  # stays inside the clusters
    y2 = y1[np.argsort(perm)]  # node perm[i] of G2 is node i of G1
    G1, G2 = np.outer(y1, y1), np.outer(y2, y2)
    X = np.zeros((6, 6))
    X[np.arange(6), perm] = 1.0
    out = J._cross_block(G1, G2, X, 1e-6, "clarabel")
    assert out is not None
    C = out[0]
    assert np.linalg.eigvalsh(np.block([[G1, C], [C.T, G2]])).min() > -1e-6
    assert np.all(X <= (1.0 + C) / 2.0 + 1e-6)
    X[0, perm[0]], X[0, 3] = 0.5, 0.5  # half of node 0 goes to the other cluster
    assert J._cross_block(G1, G2, X, 1e-6, "clarabel") is None


def test_decomposition_reaches_the_coupled_optimum() -> None:
    rng = np.random.default_rng(15)
    for seed in range(3):
        P = two_blobs(rng, (5, 4))
        perm = rng.permutation(9)
        Q = P[perm] + rng.normal(0, 15 * seed, P.shape)
        whole = M.joint(P, Q, k=2, decompose=False, eps=None)
        parts = M.joint(P, Q, k=2, eps=None)
        assert not whole.decomposed
        assert parts.decomposed, seed  # two far-apart blobs: the coupling costs nothing
        assert parts.sdp_value == pytest.approx(whole.sdp_value, abs=1e-5), seed
        assert M.accuracy(parts.assignment, whole.assignment) == 1.0


def test_decomposition_equals_the_whole_program_on_random_weights() -> None:
    # random cut weights and cluster weights (the coupling then binds, and the parts fall
    # back to the whole program): the optimum is the coupled program's
    rng = np.random.default_rng(18)
    for trial in range(4):
        n = int(rng.integers(5, 8))
        P = rng.uniform(0, 300, (n, 2))
        perm = rng.permutation(n)
        W1 = sym(rng, n) ** 2
        W2 = sym(rng, n) ** 2
        np.fill_diagonal(W1, 0.0)
        np.fill_diagonal(W2, 0.0)
        kw = {"k": 1, "W1": W1, "W2": W2, "cluster_weight": float(rng.choice([0.3, 3.0]))}
        Q = P[perm] + rng.normal(0, 10, P.shape)
        whole = M.joint(P, Q, decompose=False, eps=None, **kw)
        parts = M.joint(P, Q, eps=None, **kw)
        assert parts.sdp_value == pytest.approx(whole.sdp_value, abs=2e-6), trial


def test_decomposition_falls_back_when_the_coupling_binds() -> None:
    rng = np.random.default_rng(16)
    P = two_blobs(rng, (4, 4))
    perm = rng.permutation(8)
    # G2's cut weights pull its clusters across the matching: {0, 1, 4, 5} against the rest
    side = np.isin(np.argsort(perm), [0, 1, 4, 5])
    W2 = np.where(side[:, None] != side[None, :], 500.0, 1.0)
    np.fill_diagonal(W2, 0.0)
    kw = {"k": 1, "W2": W2, "cluster_weight": 3.0, "eps": None}
    free = M.joint(P, P[perm], coupling="none", **kw)
    whole = M.joint(P, P[perm], decompose=False, **kw)
    parts = M.joint(P, P[perm], **kw)
    assert whole.sdp_value < free.sdp_value - 1e-4  # the coupling costs something
    assert not parts.decomposed
    assert parts.sdp_value == pytest.approx(whole.sdp_value, abs=1e-6)


def test_schellewald_relaxation_with_clustering() -> None:
    rng = np.random.default_rng(17)
    P = two_blobs(rng, (3, 3))
    perm = rng.permutation(6)
    truth = np.argsort(perm)
    r = M.joint(P, P[perm], relaxation="schellewald", eps=None)
    assert M.accuracy(r.assignment, truth) == 1.0 and r.dims == ()
    assert M.fscore(r.clusters1, [0, 0, 0, 1, 1, 1]) == 1.0
    assert M.fscore(r.clusters2, np.repeat([0, 1], 3)[perm]) == 1.0
    # the lifted term alone is Schellewald's SDP, scaled by 1 / (n λ_max(K))
    Q = P[perm] + rng.normal(0, 10, P.shape)
    K = M.point_affinity(P, Q)
    alone = M.joint(P, Q, relaxation="schellewald", coupling="none", cluster_weight=0.0, eps=None)
    lam = np.linalg.eigvalsh(K.to_dense())[-1]
    assert alone.sdp_value * 6 * lam == pytest.approx(M.schellewald(K).bound, rel=1e-5)
    with pytest.raises(SolverSettingError, match="support"):
        M.joint(P, Q, relaxation="schellewald", support=2)
    with pytest.raises(SolverSettingError, match="relaxation"):
        M.joint(P, Q, relaxation="lifted")
    big = rng.uniform(0, 100, (31, 2))
    with pytest.raises(ProblemTooLargeError, match="side"):
        M.joint(big, big, relaxation="schellewald")


def test_joint_match_and_dummies() -> None:
    rng = np.random.default_rng(8)
    P = rng.uniform(0, 300, (8, 2))
    perm = rng.permutation(8)
    r = M.joint_match(P, P[perm], k=2)
    assert r.clusters1 is None and M.accuracy(r.assignment, np.argsort(perm)) == 1.0
    # G1 has two extra nodes: they go to dummies
    big = np.vstack([P, [[900.0, 900.0], [950.0, 10.0]]])
    r = M.joint_match(big, P[perm], k=2)
    assert r.assignment.shape == (10,)
    assert np.count_nonzero(r.assignment == -1) == 2
    assert sorted(r.assignment[r.assignment >= 0].tolist()) == list(range(8))


def test_joint_3d_points_and_scs() -> None:
    rng = np.random.default_rng(9)
    P = np.vstack([rng.uniform(0, 100, (4, 3)), rng.uniform(400, 500, (4, 3))])
    perm = rng.permutation(8)
    r = M.joint_match(P, P[perm], k=2, solver="scs")
    assert M.accuracy(r.assignment, np.argsort(perm)) == 1.0
    r = M.joint(P, P[perm], k=1, coupling="none", solver="scs")
    assert M.fscore(r.clusters1, np.repeat([0, 1], 4)) == 1.0


def test_the_default_polish_never_lowers_the_objective() -> None:
    rng = np.random.default_rng(14)
    for seed in range(3):
        P = rng.uniform(0, 300, (9, 2))
        perm = rng.permutation(9)
        Q = P[perm] + rng.normal(0, 25, P.shape)
        plain = M.joint_match(P, Q, k=2, refine=False)
        polished = M.joint_match(P, Q, k=2)  # refine=True by default
        assert polished.objective >= plain.objective - 1e-9, seed
        assert polished.sdp_value == pytest.approx(plain.sdp_value, rel=1e-6)


def test_ipfp_from_a_relaxed_start() -> None:
    rng = np.random.default_rng(19)
    P = rng.uniform(0, 300, (9, 2))
    perm = rng.permutation(9)
    K = M.point_affinity(P, P[perm] + rng.normal(0, 5, P.shape))
    truth = np.argsort(perm)
    X = np.full((9, 9), 1.0 / 9.0)  # the barycentre of the doubly stochastic matrices
    out = J.ipfp_refine(K, X)
    assert out.dtype == np.int64 and sorted(out.tolist()) == list(range(9))
    # from a relaxed X near the truth, the best permutation met is at least as good as it
    near = 0.8 * np.eye(9)[truth] + 0.2 * X
    assert K.objective(J.ipfp_refine(K, near)) >= K.objective(truth) - 1e-9
    # a permutation start is never made worse
    start = rng.permutation(9)
    assert K.objective(J.ipfp_refine(K, start)) >= K.objective(start) - 1e-12


def test_verbose_shows_the_solver_log(capfd: pytest.CaptureFixture[str]) -> None:
    P = np.random.default_rng(13).uniform(0, 100, (6, 2))
    M.joint_match(P, P[::-1], k=1)
    assert "Clarabel" not in capfd.readouterr().out
    M.joint_match(P, P[::-1], k=1, verbose=True)
    assert "Clarabel" in capfd.readouterr().out


def test_cli_joint(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rng = np.random.default_rng(12)
    P = np.vstack([rng.uniform(0, 100, (5, 3)), rng.uniform(400, 500, (5, 3))])  # 3-D
    perm = rng.permutation(10)
    np.savetxt(tmp_path / "a.txt", P)
    np.save(tmp_path / "b.npy", P[perm])

    def run(*extra: str) -> subprocess.CompletedProcess[str]:
        cmd = [sys.executable, "-m", "accord", "match", str(tmp_path / "a.txt")]
        cmd += [str(tmp_path / "b.npy"), *extra]
        return subprocess.run(cmd, capture_output=True, text=True, timeout=300)

    p = run("--method", "joint", "--set", "k=2", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["method"] == "joint" and out["n1"] == 10
    assert out["assignment"] == np.argsort(perm).tolist()
    assert M.fscore(np.array(out["clusters1"]), np.repeat([0, 1], 5)) == 1.0
    p = run("--method", "joint-match", "--set", "k=2")
    assert p.returncode == 0, p.stderr
    assert "joint-match: objective" in p.stdout and "clusters" not in p.stdout
    p = run("--method", "joint", "--set", "coupling=none", "--set", "refine=false", "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["rounded"] == json.loads(p.stdout)["assignment"]
    bad_items = (
        ("k=1.5", "is an integer"),
        ("colour=1", "not a setting"),
        ("k=0", "k"),
        ("refine=1", "true or false"),
        ("eps=true", "is a number"),
        ("coupling=sometimes", "coupling"),
        ("relaxation=lifted", "relaxation"),
    )
    # bad settings in process: the same parser and exit codes, without a process per case
    a, b = str(tmp_path / "a.txt"), str(tmp_path / "b.npy")
    for bad, words in bad_items:
        code = cli_main(["match", a, b, "--method", "joint", "--set", bad])
        err = capsys.readouterr()
        assert code == 2 and words in err.err and err.out == "", (bad, err.err)
    code = cli_main(["match", a, b, "--method", "joint-match", "--set", "coupling=none"])
    assert code == 2 and "not a setting of joint-match" in capsys.readouterr().err


def test_joint_bad_input() -> None:
    P = np.random.default_rng(10).uniform(0, 100, (6, 2))
    with pytest.raises(MatchingInputError):
        M.joint(P[:, :1], P)
    with pytest.raises(MatchingInputError):
        M.joint(P, P[:, [0, 1, 1]])  # 2-D against 3-D
    with pytest.raises(MatchingInputError):
        M.joint(np.array([[0.0, np.nan], [1, 1], [2, 0]]), P)
    with pytest.raises(MatchingInputError):
        M.joint(P, P, K=M.delaunay_affinity(P[:5], P[:5]))
    with pytest.raises(MatchingInputError):
        M.joint(P, P, W1=np.ones((5, 5)))
    with pytest.raises(SolverSettingError):
        M.joint(P, P, coupling="sometimes")
    with pytest.raises(SolverSettingError):
        M.joint(P, P, solver="gurobi-please")
    with pytest.raises(SolverSettingError):
        M.joint(P, P, k=0)
    with pytest.raises(SolverSettingError):
        M.joint(P, P, cluster_weight=-1.0)


# -- metrics ------------------------------------------------------------------------------
def test_clustering_metrics() -> None:
    assert M.fscore([0, 0, 1, 1], [1, 1, 0, 0]) == 1.0
    # pairs: TP {01}, FP {02, 12}, FN {23} -> 1 / (1 + 1.5)
    assert M.fscore([0, 0, 0, 1], [0, 0, 1, 1]) == pytest.approx(0.4)
    assert M.cluster_accuracy([0, 1], [0, 1], [0, 0], [1, 1]) == 1.0
    m = M.joint_accuracy([0, 1, 2, 3], [0, 1, 3, 2], [0, 0, 0, 1], [0, 0, 1, 1], [0, 1], [0, 1])
    assert m == pytest.approx((0.5 * 0.4 * 1.0) ** (1 / 3))
    with pytest.raises(MatchingInputError):
        M.fscore([0, 1, 1], [0, 1])
    with pytest.raises(MatchingInputError):
        M.fscore([0.5, 1.0], [0, 1])


@pytest.mark.parametrize(
    "module",
    [
        "accord.matching.kpsvd",
        "accord.matching.hope",
        "accord.matching.maxcut",
        "accord.matching.joint",
    ],
)
def test_docstring_examples_run(module: str) -> None:
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0 and result.attempted > 0
