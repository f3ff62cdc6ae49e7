from __future__ import annotations

import inspect
from pathlib import Path

import numpy as np
import pytest

import accord
from accord import _core


def random_transform(rng: np.random.Generator, angle: float = np.pi) -> np.ndarray:
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    theta = rng.uniform(0, angle)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    T = np.eye(4)
    T[:3, :3] = np.eye(3) + np.sin(theta) * k + (1 - np.cos(theta)) * k @ k
    T[:3, 3] = rng.uniform(-2, 2, 3)
    return T


def test_estimate_rigid_recovers_transforms() -> None:
    rng = np.random.default_rng(0)
    for _ in range(20):
        T = random_transform(rng)
        src = rng.uniform(-1, 1, (40, 3))
        est = accord.estimate_rigid(src, accord.transform_points(T, src))
        assert est.shape == (4, 4) and est.dtype == np.float64
        assert accord.rotation_error_deg(est, T) < 1e-8
        assert accord.translation_error(est, T) < 1e-10
    w = rng.uniform(0.5, 2, 40)
    noisy = accord.transform_points(T, src) + rng.normal(scale=0.01, size=(40, 3))
    est = accord.estimate_rigid(src, noisy, weights=w)
    assert accord.rotation_error_deg(est, T) < 2 and accord.translation_error(est, T) < 0.03


def test_estimate_rigid_errors() -> None:
    p = np.eye(3)
    with pytest.raises(accord.GeometryError, match="need at least 3, got 2"):
        accord.estimate_rigid(p[:2], p[:2])
    with pytest.raises(accord.GeometryError, match=r"lengths differ \(3 vs 2\)"):
        accord.estimate_rigid(p, p[:2])
    line = np.outer(np.arange(5.0), [1, 2, 3])
    with pytest.raises(accord.GeometryError, match="collinear"):
        accord.estimate_rigid(line, line)
    q = p.copy()
    q[1, 1] = np.nan
    with pytest.raises(accord.GeometryError, match="target point 1 is not finite"):
        accord.estimate_rigid(p, q)
    with pytest.raises(accord.GeometryError, match="weight 2 is -1"):
        accord.estimate_rigid(p, p, weights=[1, 1, -1])
    with pytest.raises(accord.GeometryError, match=r"shape \(n, 3\)"):
        accord.estimate_rigid(np.zeros((3, 2)), np.zeros((3, 2)))
    assert issubclass(accord.GeometryError, ValueError)


def test_refine_gnc_with_70_percent_outliers() -> None:
    rng = np.random.default_rng(3)
    T = random_transform(rng)
    src = rng.uniform(-1, 1, (200, 3))
    dst = accord.transform_points(T, src) + rng.normal(scale=0.01, size=(200, 3))
    dst[:140] = rng.uniform(-2, 2, (140, 3))
    r = accord.refine_gnc(src, dst, noise_bound=0.05)
    assert isinstance(r, accord.GncResult) and r.converged
    assert accord.rotation_error_deg(r.T_target_source, T) < 1
    assert accord.translation_error(r.T_target_source, T) < 0.02
    assert set(range(140, 200)) - set(r.inliers.tolist()) == set() or len(r.inliers) >= 58
    assert np.count_nonzero(r.inliers < 140) <= 3
    assert r.weights.shape == (200,) and r.seconds >= 0
    start = accord.refine_gnc(src, dst, r.T_target_source, noise_bound=0.05)
    assert accord.rotation_error_deg(start.T_target_source, T) < 1
    with pytest.raises(accord.GeometryError, match="noise_bound"):
        accord.refine_gnc(src, dst, noise_bound=-1.0)
    with pytest.raises(accord.GeometryError, match="not a rigid transform"):
        accord.refine_gnc(src, dst, np.diag([1.0, 1.0, -1.0, 1.0]), noise_bound=0.1)
    with pytest.raises(TypeError):
        accord.refine_gnc(src, dst, None, 0.1)  # type: ignore[misc]


def surface(steps: int) -> tuple[np.ndarray, np.ndarray]:
    g = np.linspace(-1, 1, steps)
    x, y = (a.ravel() for a in np.meshgrid(g, g))
    z = 0.1 * np.sin(3 * x) * np.cos(2 * y)
    dx, dy = 0.3 * np.cos(3 * x) * np.cos(2 * y), -0.2 * np.sin(3 * x) * np.sin(2 * y)
    n = np.stack([-dx, -dy, np.ones_like(x)], 1)
    return np.stack([x, y, z], 1), n / np.linalg.norm(n, axis=1, keepdims=True)


def test_refine_icp_point_to_plane_and_point() -> None:
    target, normals = surface(100)
    rng = np.random.default_rng(5)
    T = random_transform(rng, angle=0.5)
    patch = surface(61)[0]
    patch = patch[(np.abs(patch[:, 0]) < 0.8) & (np.abs(patch[:, 1]) < 0.8)]
    source = accord.transform_points(np.linalg.inv(T), patch)
    delta = random_transform(rng, angle=np.radians(4))
    delta[:3, 3] = [0.03, -0.02, 0.01]
    T0 = delta @ T
    r = accord.refine_icp(
        source, accord.PointCloud(target, normals), T0, max_distance=0.2, max_iterations=100
    )
    assert isinstance(r, accord.IcpResult) and r.method == "point_to_plane" and r.converged
    assert accord.rotation_error_deg(r.T_target_source, T) < 0.1
    assert accord.translation_error(r.T_target_source, T) < 2e-3
    assert r.fitness == 1.0 and r.correspondences == len(source)
    p = accord.refine_icp(source, target, T0, max_distance=0.2, max_iterations=1000, threads=1)
    assert p.method == "point_to_point"
    # Point-to-point creeps along a smooth surface: it improves on the start, but the
    # increment tolerance stops it well before point-to-plane's accuracy.
    assert accord.rotation_error_deg(p.T_target_source, T) < accord.rotation_error_deg(T0, T)
    assert accord.translation_error(p.T_target_source, T) < accord.translation_error(T0, T)
    with pytest.raises(accord.GeometryError, match="ICP correspondences"):
        accord.refine_icp(source + 100, target, max_distance=0.1)
    with pytest.raises(accord.GeometryError, match="max_correspondence_distance"):
        accord.refine_icp(source, target, max_distance=0.0)
    with pytest.raises(accord.GeometryError, match="lengths differ"):
        accord.refine_icp(source, target, target_normals=normals[1:], max_distance=0.1)


def test_python_defaults_match_the_core() -> None:
    for fn, defaults in [
        (accord.refine_gnc, _core.gnc_defaults()),
        (accord.refine_icp, _core.icp_defaults()),
    ]:
        params = inspect.signature(fn).parameters
        for name, value in defaults:
            assert params[name].default == value, (fn.__name__, name)
            assert params[name].kind is inspect.Parameter.KEYWORD_ONLY


def test_errors_and_success_presets() -> None:
    assert accord.SUCCESS_PRESETS == {
        "3dmatch": (15.0, 0.30),
        "lidar": (5.0, 0.60),
        "bunny": (5.0, 0.01),
    }
    T = np.eye(4)
    c, s = np.cos(np.radians(10)), np.sin(np.radians(10))
    T[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    T[:3, 3] = [0.2, 0, 0]
    assert abs(accord.rotation_error_deg(T, np.eye(4)) - 10) < 1e-9
    assert abs(accord.rotation_error_deg(T[:3, :3], np.eye(3)) - 10) < 1e-9
    assert abs(accord.translation_error(T, np.eye(4)) - 0.2) < 1e-12
    assert accord.registration_success(T, np.eye(4), "3dmatch")
    assert not accord.registration_success(T, np.eye(4), "kitti")
    assert accord.registration_success(
        T, np.eye(4), "bunny", max_rotation_deg=11, max_translation=1
    )
    with pytest.raises(accord.GeometryError, match="unknown success preset"):
        accord.registration_success(T, np.eye(4), "nope")
    with pytest.raises(accord.GeometryError, match=r"\(4, 4\)"):
        accord.translation_error(np.eye(3), np.eye(4))


def test_lidar_pair_icp_from_identity(data_dir: Path) -> None:
    d = data_dir / "registration" / "lidar_small_gicp"
    source = accord.voxel_downsample(accord.read_point_cloud(d / "source.ply"), 0.25)
    target = accord.read_point_cloud(d / "target.ply")
    T_gt = np.loadtxt(d / "T_target_source.txt")
    r = accord.refine_icp(source, target, max_distance=1.0)
    assert accord.registration_success(r.T_target_source, T_gt, "lidar")
    assert accord.rotation_error_deg(r.T_target_source, T_gt) < 0.5
    assert accord.translation_error(r.T_target_source, T_gt) < 0.1


def test_gnc_warm_start_on_real_3dmatch_correspondences(data_dir: Path) -> None:
    d = data_dir / "registration" / "3dmatch_mac_correspondences"
    pairs = np.loadtxt(d / "corr_data.txt")
    T_gt = np.loadtxt(d / "GTmat.txt")
    src, dst = pairs[:, :3], pairs[:, 3:]
    inlier = np.linalg.norm(accord.transform_points(T_gt, src) - dst, axis=1) < 0.1
    assert inlier.sum() == 210
    start = accord.estimate_rigid(src[inlier][:10], dst[inlier][:10])
    assert not accord.registration_success(start, T_gt)
    r = accord.refine_gnc(src, dst, start, noise_bound=0.1)
    assert accord.registration_success(r.T_target_source, T_gt, "3dmatch")
    cold = accord.refine_gnc(src, dst, start, noise_bound=0.1, warm_start_bound=np.inf)
    assert not accord.registration_success(cold.T_target_source, T_gt)
