"""Point-set input of the Delaunay affinities, and the spectral solvers' eigenvector."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import accord.matching as M
from accord.cli import main as cli_main
from accord.errors import DuplicatePointError, MatchingInputError
from conftest import needs


def jittered(n: int, seed: int, noise: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Random points, a permuted copy with Gaussian noise (G2 node a = G1 node perm[a]), truth."""
    rng = np.random.default_rng(seed)
    P = rng.uniform(0, 30.0 * np.sqrt(n), (n, 2))
    perm = rng.permutation(n)
    return P, P[perm] + rng.normal(0, noise, (n, 2)), np.argsort(perm)


def test_a_repeated_point_raises_naming_both_indices() -> None:
    P, Q, _ = jittered(12, 0, 0.5)
    Q[7] = Q[2]
    for factorized in (False, True):
        with pytest.raises(DuplicatePointError, match=r"P2: point 7 repeats point 2"):
            M.delaunay_affinity(P, Q, factorized=factorized)
    # the pair is named the same way whichever copy comes first
    Q[[2, 7]] = Q[[7, 2]]
    with pytest.raises(DuplicatePointError, match=r"P2: point 7 repeats point 2"):
        M.delaunay_affinity(P, Q)
    P[[0, 5, 9]] = P[4]
    with pytest.raises(DuplicatePointError, match=r"point 4 repeats point 0.*2 more"):
        M.delaunay_edges(P)
    with pytest.raises(DuplicatePointError) as info:
        M.delaunay_affinity(P, P[::-1].copy())
    assert isinstance(info.value, MatchingInputError) and isinstance(info.value, ValueError)
    assert str(info.value).startswith("P1:")


def test_identical_points_raise() -> None:
    P = np.full((6, 2), 3.25)
    with pytest.raises(DuplicatePointError, match="all 6 points are identical"):
        M.delaunay_affinity(P, P)
    # -0.0 and 0.0 are one point
    with pytest.raises(DuplicatePointError, match="point 1 repeats point 0"):
        M.delaunay_edges(np.array([[0.0, -0.0], [-0.0, 0.0], [1.0, 2.0]]))
    # distinct points, collinear or not, still give graphs
    assert M.delaunay_edges(np.array([[0.0, 0.0], [2.0, 2.0], [1.0, 1.0]])).tolist() == [
        [0, 2],
        [1, 2],
    ]


def _residual(K: M.Affinity, X: np.ndarray) -> float:
    x = X.ravel(order="F")
    x = x / np.linalg.norm(x)
    y = K.matvec(x)
    theta = float(x @ y)
    return float(np.linalg.norm(y - theta * x) / abs(theta))


def test_sm_eigenvector_converges_on_dense_and_sparse_k() -> None:
    P, Q, _ = jittered(30, 1, 0.5)
    Ks = M.delaunay_affinity(P, Q)
    Kd = M.Affinity.from_dense(Ks.to_dense(), 30, 30)
    rs, rd = M.solve(Ks, method="sm"), M.solve(Kd, method="sm")
    assert rs.converged and rd.converged
    assert np.array_equal(rs.assignment, rd.assignment)
    assert _residual(Ks, rs.X) <= 1e-6 and _residual(Ks, rd.X) <= 1e-6
    # it is the leading eigenvector: ARPACK's agrees up to sign
    needs("scipy")
    from scipy.sparse.linalg import eigsh

    V = eigsh(Ks.to_scipy(), k=1, which="LA", tol=1e-12)[1]
    top = V[:, 0] * np.sign(V[:, 0].sum())
    x = rs.X.ravel(order="F")
    assert abs(float(x @ top)) / np.linalg.norm(x) > 1 - 1e-9
    # and SM's answer is that eigenvector's linear assignment
    best = M.linear_assignment(top.reshape(30, 30, order="F"), maximize=True)
    assert np.array_equal(rs.assignment, best)


def test_sm_converges_in_fewer_products_than_power_iteration() -> None:
    # 150 nodes: K's top eigenvalues are 31.30 and 29.94 (ratio 0.957, from ARPACK), so power
    # iteration needs about 310 products to reach 1e-6; restarted Lanczos needs far fewer
    P, Q, _ = jittered(150, 2, 0.5)
    K = M.delaunay_affinity(P, Q)
    for method in ("sm", "smac"):
        r = M.solve(K, method=method)
        assert r.converged and r.iterations < 150, (method, r.iterations)
    r = M.solve(K, method="sm")
    assert _residual(K, r.X) <= 1e-6
    # the limit is honoured and reported
    r = M.solve(K, method="sm", max_iter=5)
    assert (r.iterations, r.converged) == (5, False)


def test_the_match_command_exits_2_on_repeated_points(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    P, Q, _ = jittered(8, 3, 0.5)
    P[5] = P[1]
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    np.savetxt(a, P)
    np.savetxt(b, Q)
    assert cli_main(["match", str(a), str(b)]) == 2
    err = capsys.readouterr().err
    assert "P1: point 5 repeats point 1" in err
