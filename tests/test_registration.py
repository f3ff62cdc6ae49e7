from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

import accord
from test_cli import one_line_error, run


def outlier_correspondences(
    n: int = 300, outlier_ratio: float = 0.7, noise: float = 0.002, seed: int = 0
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    src = rng.uniform(-1, 1, (n, 3))
    T = np.eye(4)
    T[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    if np.linalg.det(T[:3, :3]) < 0:
        T[:3, 0] *= -1
    T[:3, 3] = rng.normal(size=3)
    dst = src @ T[:3, :3].T + T[:3, 3] + rng.normal(scale=noise / 2, size=(n, 3))
    n_out = int(outlier_ratio * n)
    out = rng.choice(n, n_out, replace=False)
    dst[out] = rng.uniform(-2, 2, (n_out, 3))
    inliers = np.setdiff1d(np.arange(n), out)
    return src, dst, T, inliers


def test_register_correspondences_recovers_the_transform() -> None:
    src, dst, T, inliers = outlier_correspondences()
    r = accord.register_correspondences(src, dst, noise_bound=0.01)
    assert accord.rotation_error_deg(r.T_target_source, T) < 0.5
    assert accord.translation_error(r.T_target_source, T) < 0.01
    assert r.clique.optimal and r.clique.size >= len(inliers) - 2
    assert set(r.inliers.tolist()) <= set(range(len(src)))
    assert len(set(r.inliers.tolist()) & set(inliers.tolist())) >= len(inliers) - 2
    assert list(r.timings) == ["graph", "clique", "estimate", "accept", "total"]
    assert r.accepted and r.reason == ""
    assert np.array_equal(r.correspondences[:, 0], np.arange(len(src)))
    d = r.to_dict()
    json.dumps(d)
    assert d["clique"]["size"] == r.clique.size and d["voxel"] is None


def test_register_correspondences_at_99_percent_outliers() -> None:
    src, dst, T, _ = outlier_correspondences(n=2000, outlier_ratio=0.99, seed=3)
    r = accord.register_correspondences(src, dst, noise_bound=0.01)
    assert accord.rotation_error_deg(r.T_target_source, T) < 1.0
    assert r.clique.size >= 18


def test_the_transform_does_not_depend_on_threads() -> None:
    src, dst, _, _ = outlier_correspondences(n=800, outlier_ratio=0.8, seed=5)
    a = accord.register_correspondences(src, dst, noise_bound=0.02, threads=1)
    b = accord.register_correspondences(src, dst, noise_bound=0.02, threads=2)
    assert np.array_equal(a.T_target_source, b.T_target_source)
    assert np.array_equal(a.inliers, b.inliers)


def test_progress_callback_sees_every_stage() -> None:
    seen: list[tuple[str, float, str]] = []
    src, dst, _, _ = outlier_correspondences(n=100)
    accord.register_correspondences(
        src, dst, 0.01, progress=lambda s, t, info: seen.append((s, t, info))
    )
    assert [s for s, _, _ in seen] == ["graph", "clique", "estimate", "accept"]
    assert all(t >= 0 and isinstance(info, str) for _, t, info in seen)


def test_register_synthetic_scene() -> None:
    source, target, T = accord.synthetic_scene(8000, seed=4)
    r = accord.register(source, target)
    assert accord.rotation_error_deg(r.T_target_source, T) < 3.0
    assert accord.translation_error(r.T_target_source, T) < 0.05
    assert r.voxel is not None and r.noise_bound == r.voxel
    assert list(r.timings)[:6] == ["read", "downsample", "normals", "features", "matching", "graph"]
    # the correspondences index the returned key points
    c = r.correspondences
    assert c[:, 0].max() < len(r.source_points) and c[:, 1].max() < len(r.target_points)
    # with ICP: still right
    ri = accord.register(source, target, icp=True)
    assert ri.icp is not None and accord.rotation_error_deg(ri.T_target_source, T) < 3.0


def test_viewpoints() -> None:
    source, target, T = accord.synthetic_scene(8000, seed=4)
    # moving the target cloud (and its viewpoint with it) changes nothing
    M = np.eye(4)
    M[:3, 3] = [5.0, -3.0, 2.0]
    moved = target + M[:3, 3]
    r = accord.register(source, moved, viewpoint=((0, 0, 0), tuple(M[:3, 3])))
    assert accord.rotation_error_deg(r.T_target_source, M @ T) < 3.0
    with pytest.raises(accord.RegistrationError, match="viewpoint"):
        accord.register(source, target, viewpoint=(1.0, 2.0))


def test_register_reads_files(tmp_path: Path) -> None:
    source, target, T = accord.synthetic_scene(8000, seed=6)
    accord.write_point_cloud(tmp_path / "s.ply", source)
    accord.write_point_cloud(tmp_path / "t.pcd", target)
    r = accord.register(tmp_path / "s.ply", str(tmp_path / "t.pcd"))
    assert accord.rotation_error_deg(r.T_target_source, T) < 3.0


def test_auto_voxel_aims_at_the_point_count() -> None:
    source, _, _ = accord.synthetic_scene(20000, seed=0)
    for want in (1000, 4000):
        v = accord.auto_voxel(source, want)
        got = len(accord.voxel_downsample(source, v))
        assert want / 2 < got < want * 2
    with pytest.raises(accord.RegistrationError, match="empty"):
        accord.auto_voxel(np.zeros((0, 3)))
    with pytest.raises(accord.RegistrationError, match="all equal"):
        accord.auto_voxel(np.zeros((5, 3)))


def test_the_default_voxel_considers_both_clouds() -> None:
    from accord.registration import MAX_EXTENT_RATIO, pair_voxel

    source, target, T = accord.synthetic_scene(8000, seed=4)
    assert pair_voxel(source, target) == pair_voxel(target, source)
    # a sparse target: the voxel suits it too, not just the denser source
    sparse = target[::8]
    v = pair_voxel(source, sparse)
    assert v < accord.auto_voxel(sparse) * 1.01 and v >= accord.auto_voxel(source) * 0.5
    # a scale mismatch (millimetres against metres) is an error naming both extents
    with pytest.raises(accord.RegistrationError, match=r"source extent .* target extent .*units"):
        accord.register(source, target * 1000.0)
    # within the ratio it registers; with a voxel given, the check is the user's
    assert MAX_EXTENT_RATIO >= 10
    r = accord.register(source, target, voxel=pair_voxel(source, target))
    assert accord.rotation_error_deg(r.T_target_source, T) < 3.0


def test_a_tiny_cloud_gets_a_usable_voxel() -> None:
    source, _, T = accord.synthetic_scene(8000, seed=0)
    a = source[np.random.default_rng(0).choice(len(source), 50, replace=False)]
    v = accord.auto_voxel(a)
    assert len(accord.voxel_downsample(a, v)) >= 35  # it keeps most points (was 3.1e-06)
    r = accord.register(a, a @ T[:3, :3].T + T[:3, 3])
    assert r.accepted and accord.rotation_error_deg(r.T_target_source, T) < 3.0


def test_bad_input_gives_a_clear_error() -> None:
    src, dst, _, _ = outlier_correspondences(n=50)
    E = accord.RegistrationError
    with pytest.raises(E, match="empty"):
        accord.register(np.zeros((0, 3)), dst)
    bad = src.copy()
    bad[7, 1] = math.nan
    with pytest.raises(E, match="row 7 is not finite"):
        accord.register_correspondences(bad, dst, 0.01)
    bad[7, 1] = math.inf
    with pytest.raises(E, match="row 7"):
        accord.register(src, bad)
    with pytest.raises(E, match="same shape"):
        accord.register_correspondences(src, dst[:-1], 0.01)
    with pytest.raises(E, match="at least 3"):
        accord.register_correspondences(src[:2], dst[:2], 0.01)
    with pytest.raises(E, match="noise_bound"):
        accord.register_correspondences(src, dst, -1.0)
    with pytest.raises(E, match="voxel"):
        accord.register(src, dst, voxel=0.0)
    with pytest.raises(E, match="progress"):
        accord.register_correspondences(src, dst, 0.01, progress="yes")  # type: ignore[arg-type]
    with pytest.raises(ValueError):
        accord.register_correspondences(src[:, :2], dst[:, :2], 0.01)
    # pure noise: no three mutually consistent associations within a tiny bound
    rng = np.random.default_rng(0)
    with pytest.raises(E, match="at least 3 are needed"):
        accord.register_correspondences(rng.uniform(size=(20, 3)), rng.uniform(size=(20, 3)), 1e-9)
    # collinear inliers: the rotation about their line is undetermined
    line = np.c_[np.linspace(0, 1, 10), np.zeros(10), np.zeros(10)]
    with pytest.raises(E, match="rotation"):
        accord.register_correspondences(line, line + 1.0, 0.01)
    with pytest.raises(accord.PointCloudFormatError):
        accord.register(Path(__file__), Path(__file__))


def test_cli_register_files_and_correspondences(tmp_path: Path) -> None:
    source, target, T = accord.synthetic_scene(8000, seed=2)
    accord.write_point_cloud(tmp_path / "s.ply", source)
    accord.write_point_cloud(tmp_path / "t.ply", target)
    out = tmp_path / "T.txt"
    p = run("register", str(tmp_path / "s.ply"), str(tmp_path / "t.ply"), "-o", str(out))
    assert p.returncode == 0, p.stderr
    assert "T_target_source" in p.stdout and "accord: clique" in p.stderr
    assert accord.rotation_error_deg(np.loadtxt(out), T) < 3.0
    p = run("register", str(tmp_path / "s.ply"), str(tmp_path / "t.ply"), "--json", "--quiet")
    assert p.returncode == 0 and p.stderr == ""
    d = json.loads(p.stdout)
    assert accord.rotation_error_deg(np.array(d["T_target_source"]), T) < 3.0
    src, dst, _, _ = outlier_correspondences()
    np.savetxt(tmp_path / "c.txt", np.c_[src, dst])
    p = run("register", "--correspondences", str(tmp_path / "c.txt"), "--noise-bound", "0.01")
    assert p.returncode == 0, p.stderr
    (tmp_path / "bad.txt").write_text("1 2 3\n")
    msg = one_line_error(
        run("register", "--correspondences", str(tmp_path / "bad.txt"), "--noise-bound", "1")
    )
    assert "6 numbers" in msg


BUNNY = [("bun090", "bun000"), ("bun180", "bun270"), ("bun090", "bun045")]


@pytest.mark.parametrize(("s", "t"), BUNNY)
def test_real_bunny_pairs_end_to_end(data_dir: Path, s: str, t: str) -> None:
    reg = data_dir / "registration"
    r = accord.register(
        reg / "stanford_bunny_scans" / f"{s}.ply",
        reg / "stanford_bunny_scans" / f"{t}.ply",
        voxel=0.003,
    )
    T = np.loadtxt(reg / "fpfh_correspondences" / f"bunny_{s}_to_{t}.T_gt.txt")
    assert accord.registration_success(r.T_target_source, T, "bunny")
    assert r.accepted, r.reason


def test_real_lidar_pair_end_to_end(data_dir: Path) -> None:
    d = data_dir / "registration" / "lidar_small_gicp"
    r = accord.register(d / "source.ply", d / "target.ply", voxel=0.3)
    T = np.loadtxt(d / "T_target_source.txt")
    assert accord.registration_success(r.T_target_source, T, "lidar")
    assert r.accepted, r.reason


def test_real_3dmatch_correspondences(data_dir: Path) -> None:
    d = data_dir / "registration" / "3dmatch_mac_correspondences"
    c = np.loadtxt(d / "corr_data.txt")
    T = np.loadtxt(d / "GTmat.txt")
    r = accord.register_correspondences(c[:, :3], c[:, 3:], noise_bound=0.05, threads=1)
    assert r.clique.size == 149 and r.clique.optimal
    # The canonical maximum clique's refit ends at a fixed point 6.25 deg from the ground truth
    # (another of the 149-cliques ends at one 1.2 deg from it): within 3DMatch's success rule.
    assert accord.rotation_error_deg(r.T_target_source, T) < 7.0
    assert accord.registration_success(r.T_target_source, T, "3dmatch")
    assert r.accepted, r.reason
    # the same clique and, bit for bit, the same transform at any thread count
    for threads in (2, 4):
        other = accord.register_correspondences(
            c[:, :3], c[:, 3:], noise_bound=0.05, threads=threads
        )
        assert other.clique.vertices.tolist() == r.clique.vertices.tolist(), threads
        assert np.array_equal(other.T_target_source, r.T_target_source), threads
        assert np.array_equal(other.inliers, r.inliers), threads


def test_consensus_refit_reports_rounds_and_fixed_point() -> None:
    from accord.registration import _consensus

    rng = np.random.default_rng(4)
    src = rng.uniform(-1, 1, (60, 3))
    dst = src + np.array([0.2, 0.0, -0.1])
    dst[40:] = rng.uniform(-1, 1, (20, 3))
    T0 = np.eye(4)
    T0[:3, 3] = [0.19, 0.01, -0.1]  # close to the truth: the refit converges
    r = _consensus(src, dst, T0, 0.05)
    assert r.converged and r.rounds >= 2 and set(range(40)) <= set(r.inliers.tolist())
    np.testing.assert_allclose(r.T[:3, 3], [0.2, 0.0, -0.1], atol=1e-9)
    # a round limit too small to reach the fixed point is reported as not converged
    short = _consensus(src, dst, T0, 0.05, max_rounds=1)
    assert not short.converged and short.rounds == 1
    # and the Registration carries both
    reg = accord.register_correspondences(src, dst, noise_bound=0.05)
    assert reg.refit_converged and reg.refit_rounds >= 1
    assert reg.to_dict()["refit"] == {"rounds": reg.refit_rounds, "converged": True}


def _shared_pairs(data_dir: Path) -> list[tuple[str, Path, Path, dict[str, float]]]:
    """Every raw cloud pair of the shared data: bunny scans, LiDAR, 3DMatch fragments, FGR."""
    reg = data_dir / "registration"
    pairs = [
        (
            f"{s}-{t}",
            reg / "stanford_bunny_scans" / f"{s}.ply",
            reg / "stanford_bunny_scans" / f"{t}.ply",
            {"voxel": 0.003},
        )
        for s, t in BUNNY
    ]
    lidar = reg / "lidar_small_gicp"
    pairs.append(("lidar", lidar / "source.ply", lidar / "target.ply", {"voxel": 0.3}))
    for scene in sorted((reg / "3dmatch_fragments").iterdir()):
        if scene.is_dir():
            a, b = sorted(scene.glob("cloud_bin_*.ply"), key=lambda p: int(p.stem.split("_")[-1]))
            pairs.append((scene.name, a, b, {}))
    for d in sorted((reg / "fgr_synthetic").glob("noise*")):
        pairs.append((d.name, d / "Depth_0000.ply", d / "Depth_0001.ply", {}))
    return pairs


# All 37 pairs at 1, 2 and 4 threads take ~3 min here (ACCORD_ALL_PAIRS=1 runs them); by
# default the test takes every raw pair but 27 of the 30 FGR ones (every tenth is kept).
ALL_PAIRS = os.environ.get("ACCORD_ALL_PAIRS") == "1"


def test_every_shared_pair_gives_the_same_answer_at_1_2_and_4_threads(data_dir: Path) -> None:
    # the canonical maximum clique and a deterministic refit: bit-identical clique vertices and
    # T_target_source at any thread count (issue 16)
    pairs = _shared_pairs(data_dir)
    assert len(pairs) >= 3 + 1 + 3 + 30, [p[0] for p in pairs]
    fgr = [p for p in pairs if p[0].startswith("noise")]
    if not ALL_PAIRS:
        pairs = [p for p in pairs if p not in fgr] + fgr[::10]
    for name, source, target, settings in pairs:
        a = accord.register(source, target, threads=1, **settings)
        for threads in (2, 4):
            b = accord.register(source, target, threads=threads, **settings)
            assert b.clique.vertices.tolist() == a.clique.vertices.tolist(), (name, threads)
            assert np.array_equal(b.T_target_source, a.T_target_source), (name, threads)
            assert np.array_equal(b.correspondences, a.correspondences), (name, threads)
