"""The registration benchmarks: the bunny sweep's instances and CLI, Parra Bustos et al. Table 1."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from benchmarks import bunny_sweep, table1_001

import accord
import accord.batch


def test_bunny_problem_follows_the_protocol() -> None:
    rng = np.random.default_rng(0)
    bunny = rng.uniform(-0.1, 0.1, (1000, 3))
    eps = 0.004
    for ratio in (0.0, 0.3, 0.98):
        src, dst, n_in = bunny_sweep.bunny_problem(bunny, eps, ratio, rng)
        assert src.shape == dst.shape == (200, 3)
        assert n_in == 200 - round(200 * ratio)
        # Inliers keep their pairwise distances up to the noise (|noise| <= eps/2 per axis).
        ds = np.linalg.norm(src[:n_in, None] - src[None, :n_in], axis=2)
        dd = np.linalg.norm(dst[:n_in, None] - dst[None, :n_in], axis=2)
        assert np.abs(ds - dd).max() <= np.sqrt(3) * eps + 1e-12
        # Distinct inlier points; clutter within 1 m of the moved bunny's centroid.
        assert len({tuple(p) for p in src[:n_in]}) == n_in
        if n_in:
            centre = dst[:n_in].mean(axis=0)
            assert np.linalg.norm(dst - centre, axis=1).max() < 1.0 + 0.2


def test_bunny_sweep_cli(data_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "sweep.md"
    env = dict(os.environ, ACCORD_DATA=str(data_dir))
    cmd = [sys.executable, "-m", "benchmarks.bunny_sweep", "--runs", "1", "--step", "49"]
    cmd += [
        "--solvers",
        "greedy,clipperplus",
        "--out",
        str(out),
        "--json",
        str(tmp_path / "r.json"),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 0, proc.stderr
    text = out.read_text(encoding="utf-8")
    assert "## CLIPPER+ Figs. 3-5" in text
    rows = {line.split(" | ")[0] for line in text.splitlines() if line.startswith("| ")}
    assert {"| exact", "| greedy", "| clipperplus"} <= rows
    for fig in ("fig3_accuracy_all", "fig4_mean_accuracy", "fig5_mean_runtime"):
        png = tmp_path / f"bunny_{fig}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"(bunny_{fig}.png)" in text


@pytest.mark.parametrize("module", ["bunny_sweep", "table1_001"])
def test_missing_data_is_exit_code_2(module: str, tmp_path: Path) -> None:
    missing = tmp_path / "nowhere"
    proc = subprocess.run(
        [sys.executable, "-m", f"benchmarks.{module}", "--data", str(missing), "--no-plots"]
        if module == "bunny_sweep"
        else [sys.executable, "-m", f"benchmarks.{module}", "--data", str(missing)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert "benchmark data folder not found" in proc.stderr


def test_bunny_ground_truth_convention(data_dir: Path) -> None:
    # The fpfh_correspondences folder ships T_gt of each pair, copied from bun.conf's reading.
    folder = data_dir / "registration"
    poses = table1_001.bunny_poses(folder / "stanford_bunny_scans")
    for src, dst in table1_001.PAIRS:
        t = np.linalg.inv(poses[dst]) @ poses[src]
        want = np.loadtxt(folder / "fpfh_correspondences" / f"bunny_{src}_to_{dst}.T_gt.txt")
        assert np.allclose(t, want, atol=1e-6), (src, dst)


def test_best_correspondences_register_a_bunny_pair(data_dir: Path) -> None:
    folder = data_dir / "registration" / "stanford_bunny_scans"
    poses = table1_001.bunny_poses(folder)
    t_gt = np.linalg.inv(poses["bun000"]) @ poses["bun045"]
    ps, fs = table1_001.scan_features(folder / "bun045.ply", 0.003)
    pt, ft = table1_001.scan_features(folder / "bun000.ply", 0.003)
    assert np.isfinite(fs).all() and fs.shape == (len(ps), 33)
    c = table1_001.correspondences(fs, ft, 1000)
    dist = np.linalg.norm(fs[c[:, 0]] - ft[c[:, 1]], axis=1)
    assert len(c) == 1000 and np.all(np.diff(dist) >= 0)
    src, dst = ps[c[:, 0]], pt[c[:, 1]]
    g = accord.consistency_graph(src, dst, noise_bound=0.002)
    r = accord.max_clique(g, solver="exact")
    t = accord.estimate_rigid(src[r.vertices], dst[r.vertices])
    assert accord.registration_success(t, t_gt, "bunny")


def test_registration_benchmark_runs_through_the_batch_store_and_resumes(
    data_dir: Path, tmp_path: Path
) -> None:
    env = dict(os.environ, ACCORD_DATA=str(data_dir))
    db = tmp_path / "reg.sqlite"
    out = tmp_path / "reg.md"
    cmd = [sys.executable, "-m", "benchmarks.registration", "--quick", "--runs", "1"]
    cmd += ["--db", str(db), "--out", str(out), "--quiet"]
    first = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)
    assert first.returncode == 0, first.stderr
    text = out.read_text(encoding="utf-8")
    assert "5 run now, 0 found in the store" in text
    rows = [line for line in text.splitlines() if line.startswith("| bun045→bun000 |")]
    assert len(rows) == 2 and all(" | yes |" in row for row in rows), rows  # raw and given
    assert "| 0.05 | 1,567,895 | 149 |" in text  # the 3DMatch set's graph and clique
    # a rerun with the same store reports from it without registering again
    again = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)
    assert again.returncode == 0, again.stderr
    assert "0 run now, 5 found in the store" in out.read_text(encoding="utf-8")
    stored = accord.batch.results(db)
    assert len(stored) == 5 and all(r["status"] == "ok" for r in stored)
