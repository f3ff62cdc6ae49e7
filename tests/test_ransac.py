from __future__ import annotations

import inspect
from pathlib import Path

import numpy as np
import pytest

import accord
from accord import _core


def _problem(
    seed: int, n: int, outlier_ratio: float, noise: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = rng.uniform(-1, 1, 3)
    src = rng.uniform(-1, 1, (n, 3))
    dst = accord.transform_points(T, src) + rng.uniform(-noise, noise, (n, 3))
    k = round(n * outlier_ratio)
    dst[:k] = rng.uniform(-2, 2, (k, 3))
    inlier = np.arange(n) >= k
    return T, src, dst, inlier


def test_recovers_a_transform_at_50_percent_outliers() -> None:
    for seed in range(5):
        T, src, dst, inlier = _problem(seed, 300, 0.5, 0.005)
        r = accord.ransac(src, dst, 0.01, seed=seed)
        assert accord.rotation_error_deg(r.T_target_source, T) < 0.5
        assert accord.translation_error(r.T_target_source, T) < 0.005
        assert r.converged and r.models <= r.iterations
        found = np.zeros(300, dtype=bool)
        found[r.inliers] = True
        assert found[inlier].all()
        assert found[~inlier].sum() <= 2
        assert r.inliers.dtype == np.int64 and np.all(np.diff(r.inliers) > 0)


def test_deterministic_given_the_seed() -> None:
    _, src, dst, _ = _problem(1, 200, 0.8, 0.005)
    a = accord.ransac(src, dst, 0.01, seed=3)
    b = accord.ransac(src, dst, 0.01, seed=3)
    assert np.array_equal(a.T_target_source, b.T_target_source)
    assert np.array_equal(a.inliers, b.inliers) and a.iterations == b.iterations


def test_errors() -> None:
    p = np.eye(3)
    with pytest.raises(accord.GeometryError, match="need at least 3"):
        accord.ransac(p[:2], p[:2], 0.1)
    with pytest.raises(accord.GeometryError, match=r"shape \(n, 3\)"):
        accord.ransac(np.ones((5, 2)), np.ones((5, 2)), 0.1)
    with pytest.raises(accord.GeometryError, match="lengths differ"):
        accord.ransac(np.eye(3), np.ones((4, 3)), 0.1)
    with pytest.raises(accord.GeometryError, match="not finite"):
        accord.ransac(p, [[0, 0, 0], [1, np.nan, 0], [0, 1, 0]], 0.1)
    with pytest.raises(accord.GeometryError, match="inlier_threshold"):
        accord.ransac(p, p, 0.0)
    with pytest.raises(accord.GeometryError, match="confidence"):
        accord.ransac(p, p, 0.1, confidence=1.0)
    with pytest.raises(accord.GeometryError, match="max_iterations"):
        accord.ransac(p, p, 0.1, max_iterations=0)
    with pytest.raises(accord.GeometryError, match="seed"):
        accord.ransac(p, p, 0.1, seed=-1)
    line = np.outer(np.arange(10.0), [1.0, 0.0, 0.0])
    with pytest.raises(accord.GeometryError, match="no sample"):
        accord.ransac(line, line, 0.1, max_iterations=100)


def test_python_defaults_match_the_core() -> None:
    params = inspect.signature(accord.ransac).parameters
    for name, value in _core.ransac_defaults():
        assert params[name].default == value, name
        assert params[name].kind is inspect.Parameter.KEYWORD_ONLY


def test_real_bunny_pair(data_dir: Path) -> None:
    # bun315 -> bun000: 768 mutual FPFH pairs, 253 (33 %) inliers at 6 mm.
    folder = data_dir / "registration" / "fpfh_correspondences"
    rows = np.loadtxt(folder / "bunny_bun315_to_bun000.txt")
    T_gt = np.loadtxt(folder / "bunny_bun315_to_bun000.T_gt.txt")
    r = accord.ransac(rows[:, :3], rows[:, 3:6], 0.006)
    assert accord.registration_success(r.T_target_source, T_gt, "bunny")
    labelled = set(np.flatnonzero(rows[:, 6] == 1).tolist())
    assert len(labelled & set(r.inliers.tolist())) >= 0.9 * len(labelled)


def test_docstring_examples_run() -> None:
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module("accord._ransac"))
    assert result.attempted > 0 and result.failed == 0
