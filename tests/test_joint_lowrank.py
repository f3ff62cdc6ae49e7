"""The first-order solver of the embedding SDP (joint.lowrank) and its certificate."""

from __future__ import annotations

import importlib
import sys

import numpy as np
import pytest

import accord.matching as M
from accord.errors import SolverSettingError
from accord.matching._conic import ConicProgram
from accord.matching.kpsvd import kpsvd
from conftest import needs

needs("clarabel")

J = sys.modules["accord.matching.joint"]
LR = importlib.import_module("accord.matching.joint.lowrank")


def instance(n: int, k: int, d: int, noise: float, seed: int):  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(seed)
    P = rng.uniform(0, 300, (n, 2))
    perm = rng.permutation(n)
    Q = P[perm] + rng.normal(0, noise, (n, 2))
    K = M.delaunay_affinity(P, Q)
    s = J._settings(k, 0.93, None, (d,), None, None, "clarabel", 1e-9, "none", 1.0, 1, 0)
    emb = J._embeddings(kpsvd(K, k=k), s)
    weight = 1.0 / sum(float(np.linalg.norm(a) * np.linalg.norm(b)) for a, b in emb)
    return K, emb, weight, np.argsort(perm)


def clarabel_optimum(emb, weight: float, n: int) -> float:  # type: ignore[no-untyped-def]
    prog = ConicProgram()
    J._build_matching(prog, n, emb, None, None, None)
    sol = prog.solve("clarabel", eps=1e-9)
    assert sol.status in ("Solved", "AlmostSolved")
    # _build_matching weighs by 1 / Σ ‖P‖‖Q‖, the same weight as here
    return -sol.objective


def random_problem(emb, weight: float, n: int, rng: np.random.Generator):  # type: ignore[no-untyped-def]
    embs = []
    for (d, C), (P, Q) in zip(LR._weights(emb, weight), emb):
        m = d * d
        embs.append(
            LR._Emb(
                d=d,
                m=m,
                C=C,
                nu=rng.normal(0, 0.01, (n, m)),
                P=P * weight,
                Q=Q,
                N=np.eye(d + 1) + rng.normal(0, 0.2, (n, d + 1, d + 1)),
                S1=rng.normal(0, 0.1, (d, d)),
                S2=rng.normal(0, 0.1, (d, d)),
            )
        )
    prob = LR._Problem(embs, n)
    prob.X = rng.dirichlet(np.ones(n), size=n)
    return prob


def test_any_point_gives_valid_bounds() -> None:
    """Both bounds hold at arbitrary (far from optimal) iterates: they are certificates."""
    n = 7
    _, emb, weight, _ = instance(n, 2, 2, 5.0, 0)
    opt = clarabel_optimum(emb, weight, n)
    rng = np.random.default_rng(1)
    for _ in range(5):
        prob = random_problem(emb, weight, n, rng)
        assert prob.dual_bound() >= opt - 1e-6
        prob.value_grad(prob.pack())  # sets the primal B from the smoothing
        primal, X, _ = prob.primal_bound()
        assert primal <= opt + 1e-6
        assert np.allclose(X.sum(axis=0), 1) and np.allclose(X.sum(axis=1), 1) and X.min() >= 0
        perm = rng.permutation(n)
        assert LR._integral_value(LR._weights(emb, weight), perm) <= opt + 1e-6


def test_gradient_matches_finite_differences() -> None:
    n = 6
    _, emb, weight, _ = instance(n, 2, 2, 5.0, 2)
    rng = np.random.default_rng(3)
    prob = random_problem(emb, weight, n, rng)
    prob.eps = 0.05
    v = prob.pack()
    _, g = prob.value_grad(v)
    for _ in range(3):
        dv = rng.normal(size=v.shape)
        h = 1e-6
        fd = (prob.value_grad(v + h * dv)[0] - prob.value_grad(v - h * dv)[0]) / (2 * h)
        assert fd == pytest.approx(float(g @ dv), rel=1e-5, abs=1e-8)


def test_solver_brackets_the_interior_point_optimum() -> None:
    n = 8
    _, emb, weight, _ = instance(n, 2, 2, 8.0, 4)
    opt = clarabel_optimum(emb, weight, n)
    res = LR.solve_embedding_sdp(emb, weight, max_outer=2, inner=100)
    assert res.primal <= opt + 1e-6 and opt <= res.dual + 1e-6
    assert res.gap >= 0
    assert res.X.shape == (n, n) and len(res.R) == len(emb)


def test_noiseless_instance_is_certified() -> None:
    """Without noise the relaxation is tight: the gap closes and X rounds to the truth."""
    n = 5
    _, emb, weight, truth = instance(n, 1, 2, 0.0, 5)
    res = LR.solve_embedding_sdp(emb, weight, tol=5e-3, max_outer=3, inner=300)
    assert res.status == "solved" and res.gap <= 5e-3 * max(1.0, abs(res.dual))
    assert res.primal == pytest.approx(1.0)  # the truth's value: the relaxation is tight
    assert np.array_equal(M.linear_assignment(res.X, maximize=True), truth)


def test_joint_match_lowrank_reports_the_bound() -> None:
    rng = np.random.default_rng(6)
    P = rng.uniform(0, 300, (7, 2))
    perm = rng.permutation(7)
    # a loose gap (eps) stops it early; the polish still finds the truth
    r = M.joint_match(P, P[perm], k=1, dims=(3,), max_dim=None, solver="lowrank", eps=0.05)
    assert r.sdp_bound is not None and r.sdp_bound >= r.sdp_value - 1e-9
    assert r.status.startswith("lowrank")
    assert M.accuracy(r.assignment, np.argsort(perm)) == 1.0
    with pytest.raises(SolverSettingError, match="lowrank"):
        M.joint_match(P, P[perm], k=1, solver="lowrank", band=1)
