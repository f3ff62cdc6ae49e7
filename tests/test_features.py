"""Normals, FPFH and descriptor matching through the Python API."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import accord


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def bumpy_surface(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(-1, 1, (2, n))
    z = 0.3 * np.sin(2 * x) * np.cos(3 * y)
    zx = 0.6 * np.cos(2 * x) * np.cos(3 * y)
    zy = -0.9 * np.sin(2 * x) * np.sin(3 * y)
    nrm = np.stack([-zx, -zy, np.ones(n)], axis=1)
    return np.stack([x, y, z], axis=1), nrm / np.linalg.norm(nrm, axis=1, keepdims=True)


def test_normals_of_a_plane_and_a_sphere() -> None:
    rng = np.random.default_rng(0)
    rot = random_rotation(rng)
    plane = np.c_[rng.uniform(-1, 1, (1500, 2)), np.zeros(1500)] @ rot.T + [0, 0, 5]
    axis = rot[:, 2]
    for kwargs in [{"k": 20}, {"radius": 0.2, "k": None}, {"radius": 0.2, "k": 12}]:
        n = accord.estimate_normals(plane, **kwargs)  # type: ignore[arg-type]
        assert n.shape == (1500, 3)
        np.testing.assert_allclose(np.abs(n @ axis), 1.0, atol=1e-9)
        assert (np.einsum("ij,ij->i", n, -plane) >= 0).all()  # towards the origin
    v = rng.normal(size=(3000, 3))
    sphere = 2.0 * v / np.linalg.norm(v, axis=1, keepdims=True)
    n = accord.estimate_normals(sphere, k=20, viewpoint=(0, 0, 0), threads=1)
    cos = np.einsum("ij,ij->i", n, -sphere / 2.0)
    assert np.median(cos) > 0.9995 and cos.min() > 0.98
    un = accord.estimate_normals(sphere, k=20, viewpoint=None)
    np.testing.assert_allclose(np.abs(np.einsum("ij,ij->i", n, un)), 1.0, atol=1e-12)


def test_fpfh_mass_and_invariance() -> None:
    pts, nrm = bumpy_surface(2500, 1)
    f = accord.fpfh(pts, nrm, radius=0.12)
    assert f.shape == (2500, 33) and f.dtype == np.float64
    np.testing.assert_allclose(f.reshape(-1, 3, 11).sum(axis=2), 200.0, rtol=1e-12)
    rng = np.random.default_rng(2)
    rot = random_rotation(rng)
    f2 = accord.fpfh(pts @ rot.T + [1, 2, 3], nrm @ rot.T, radius=0.12, threads=1)
    diff = np.abs(f - f2).sum(axis=1)
    assert np.quantile(diff, 0.99) < 1e-6 and diff.max() < 60
    capped = accord.fpfh(pts, nrm, radius=0.12, max_neighbors=10)
    assert not np.allclose(capped, f)


def test_feature_pipeline_recovers_a_rigid_motion() -> None:
    # descriptors of a cloud and of its moved copy match point for point
    pts, _ = bumpy_surface(3000, 3)
    rng = np.random.default_rng(4)
    rot = random_rotation(rng)
    moved = pts @ rot.T + [0.5, 0.0, -1.0]
    n1 = accord.estimate_normals(pts, k=20, viewpoint=(0, 0, 10))
    n2 = n1 @ rot.T  # the same orientation, seen from the moved viewpoint
    d1 = accord.fpfh(pts, n1, radius=0.15)
    d2 = accord.fpfh(moved, n2, radius=0.15)
    pairs = accord.match_features(d1, d2)
    correct = (pairs[:, 0] == pairs[:, 1]).mean()
    assert len(pairs) > 2500 and correct > 0.99
    g = accord.consistency_graph(pts[pairs[:, 0]], moved[pairs[:, 1]], 1e-6, endpoints=pairs)
    r = accord.max_clique(g, solver="greedy")
    assert (pairs[r.vertices, 0] == pairs[r.vertices, 1]).all()


def brute(a: np.ndarray, b: np.ndarray, k: int, mutual: bool, ratio: float | None) -> list:
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    fwd = np.argsort(d, axis=1, kind="stable")
    back = np.argsort(d.T, axis=1, kind="stable")[:, :k]
    out = []
    for s in range(len(a)):
        for t in fwd[s, :k]:
            if ratio is not None and not d[s, t] < ratio * d[s, fwd[s, k]]:
                continue
            if mutual and s not in back[t]:
                continue
            out.append([s, int(t)])
    return out


@pytest.mark.parametrize("dim", [33, 4])
def test_matching_agrees_with_brute_force(dim: int) -> None:
    rng = np.random.default_rng(dim)
    a = rng.random((120, dim))
    b = np.r_[a[:80] + rng.normal(0, 0.02, (80, dim)), rng.random((50, dim))]
    methods = ["auto", "kdtree", "brute"] if dim == 33 else ["auto", "brute"]
    for k in [1, 2]:
        for mutual in [True, False]:
            for ratio in [None, 0.9]:
                expect = brute(a, b, k, mutual, ratio)
                for method in methods:
                    got = accord.match_features(
                        a, b, k=k, mutual=mutual, ratio=ratio, method=method
                    )
                    assert got.dtype == np.int64 and got.shape[1] == 2
                    assert got.tolist() == expect, (k, mutual, ratio, method)


def test_feature_errors() -> None:
    pts = np.random.default_rng(0).random((40, 3))
    bad = pts.copy()
    bad[5, 2] = np.inf
    with pytest.raises(accord.FeatureError, match="row 5"):
        accord.estimate_normals(bad)
    with pytest.raises(accord.FeatureError, match="at least 30"):
        accord.estimate_normals(pts[:10])
    with pytest.raises(accord.FeatureError, match="shape"):
        accord.estimate_normals(pts[:, :2])
    with pytest.raises(accord.FeatureError):
        accord.estimate_normals(pts, k=2)
    with pytest.raises(accord.FeatureError):
        accord.estimate_normals(pts, k=None)
    with pytest.raises(accord.FeatureError):
        accord.estimate_normals(pts, radius=-1.0)
    n = accord.estimate_normals(pts, k=10)
    with pytest.raises(accord.FeatureError, match="40 rows vs 39"):
        accord.fpfh(pts, n[:39], radius=0.2)
    n_nan = n.copy()
    n_nan[0] = np.nan
    with pytest.raises(accord.FeatureError, match="normals row 0"):
        accord.fpfh(pts, n_nan, radius=0.2)
    with pytest.raises(accord.FeatureError):
        accord.fpfh(pts, n, radius=0.0)
    d = np.random.default_rng(1).random((10, 33))
    with pytest.raises(accord.FeatureError, match="differ"):
        accord.match_features(d, d[:, :5])
    with pytest.raises(accord.FeatureError, match="row 3"):
        d_nan = d.copy()
        d_nan[3, 0] = np.nan
        accord.match_features(d_nan, d)
    for kwargs in [{"k": 0}, {"ratio": 1.5}, {"ratio": 0.0}, {"method": "annoy"}, {"threads": 0}]:
        with pytest.raises(accord.FeatureError):
            accord.match_features(d, d, **kwargs)  # type: ignore[arg-type]
    with pytest.raises(accord.FeatureError, match="33"):
        accord.match_features(d[:, :5], d[:, :5], method="kdtree")
    with pytest.raises(accord.FeatureError, match="need at least 2"):
        accord.match_features(d, d[:1], ratio=0.8)
    assert issubclass(accord.FeatureError, ValueError)


def test_agrees_with_open3d() -> None:
    # tests/data/open3d_reference.npz: Open3D 0.20's estimate_normals (hybrid radius 0.3,
    # max_nn 30) and compute_fpfh_feature (hybrid radius 0.4, max_nn 100) on 400 points
    ref = np.load(Path(__file__).parent / "data" / "open3d_reference.npz")
    pts, n_ref, f_ref = ref["points"], ref["normals"], ref["fpfh"]
    n = accord.estimate_normals(pts, radius=0.3, k=30, viewpoint=None)
    # the same lines (Open3D leaves the sign to its eigen solver)
    np.testing.assert_allclose(np.abs(np.einsum("ij,ij->i", n, n_ref)), 1.0, atol=1e-9)
    f = accord.fpfh(pts, n_ref, radius=0.4, max_neighbors=100)
    np.testing.assert_allclose(f, f_ref, rtol=0, atol=1e-9)


def test_degenerate_neighbourhoods_and_limits() -> None:
    same = np.ones((40, 3))
    assert np.isnan(accord.estimate_normals(same, k=10)).all()  # no plane through one point
    line = np.c_[np.arange(40.0), np.zeros(40), np.zeros(40)]
    assert np.isnan(accord.estimate_normals(line, k=5)).all()
    with pytest.raises(accord.FeatureError):
        accord.estimate_normals(same, k=2**70)
    with pytest.raises(accord.FeatureError):
        accord.estimate_normals(same, k=10, threads=10**6)
    with pytest.raises(accord.FeatureError):
        accord.fpfh(same, same, radius=1.0, max_neighbors=2**64)
    assert accord.fpfh(np.zeros((0, 3)), np.zeros((0, 3)), radius=1.0).shape == (0, 33)
