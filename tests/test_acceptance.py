"""The accept/reject decision of a registration (accord.acceptance, issue 13)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import accord
from accord.acceptance import ALPHA, clique_tail, effective_density
from test_cli import run
from test_registration import outlier_correspondences


def test_the_random_graph_tail() -> None:
    # the first-moment bound falls with k, and the effective density puts it at 1 at omega
    tails = [clique_tail(500, k, 0.3) for k in range(2, 30)]
    assert all(a >= b for a, b in zip(tails, tails[1:])) and tails[-1] < 1e-20
    for m, omega in ((100, 5), (5000, 12)):
        p = effective_density(m, omega)
        assert 0.0 < p < 1.0
        assert clique_tail(m, omega, p) == pytest.approx(1.0)
        assert clique_tail(m, omega + 3, p) < ALPHA
    assert clique_tail(10, 11, 0.5) == 0.0 and clique_tail(10, 1, 0.5) == 1.0


def test_a_true_synthetic_scene_is_accepted() -> None:
    source, target, T = accord.synthetic_scene(8000, seed=4)
    r = accord.register(source, target)
    assert accord.rotation_error_deg(r.T_target_source, T) < 3.0
    assert r.accepted and r.reason == "" and r.confidence > 1.0 - ALPHA
    a = r.acceptance
    assert a is not None and a.agreeing >= a.needed > max(a.null_cliques)
    assert "accept" in r.timings
    d = json.loads(json.dumps(r.to_dict()))
    assert d["accepted"] is True and d["reason"] == "" and 0.0 <= d["confidence"] <= 1.0
    assert d["acceptance"]["agreeing"] == a.agreeing


def test_correspondences_with_an_alignment_are_accepted() -> None:
    src, dst, _, _ = outlier_correspondences(n=300, outlier_ratio=0.9, seed=2)
    r = accord.register_correspondences(src, dst, noise_bound=0.01)
    assert r.accepted and r.confidence > 1.0 - ALPHA


def test_shuffled_and_random_correspondences_are_rejected() -> None:
    src, dst, _, _ = outlier_correspondences(n=300, outlier_ratio=0.5, seed=1)
    rng = np.random.default_rng(7)
    for seed in range(6):
        r = accord.register_correspondences(src, dst[rng.permutation(300)], 0.01)
        assert not r.accepted, seed
        assert "shuffled" in r.reason and r.confidence < 1.0 - ALPHA
    # pure noise at a generous bound: consistent sets exist, but no more than chance gives
    for seed in range(6):
        g = np.random.default_rng(seed)
        r = accord.register_correspondences(
            g.uniform(-1, 1, (400, 3)), g.uniform(-1, 1, (400, 3)), 0.05
        )
        assert not r.accepted and r.reason, seed


def test_unrelated_clouds_are_rejected() -> None:
    # two different random terrains, and a random cloud against a terrain
    a, _, _ = accord.synthetic_scene(4000, seed=1)
    _, b, _ = accord.synthetic_scene(4000, seed=2)
    r = accord.register(a, b)
    assert not r.accepted and r.reason and r.confidence < 1.0 - ALPHA
    u = np.random.default_rng(0).uniform(b.min(axis=0), b.max(axis=0), (3000, 3))
    try:
        r = accord.register(u, b)
    except accord.RegistrationError as e:  # no three consistent associations: no transform
        assert "at least 3" in str(e)
    else:
        assert not r.accepted


def test_a_mirror_image_is_rejected() -> None:
    # 13 associations agree with the best rotation, more than chance (p ~ 1e-11), but a
    # reflection explains 62 of the 98 consistent ones
    source, target, _ = accord.synthetic_scene(8000, seed=4)
    r = accord.register(source * [-1.0, 1.0, 1.0], target)
    assert not r.accepted and "mirror" in r.reason and r.confidence < ALPHA
    src, dst, _, _ = outlier_correspondences(n=300, outlier_ratio=0.5, seed=1)
    r = accord.register_correspondences(src * [1.0, -1.0, 1.0], dst, 0.01)
    assert not r.accepted and "mirror" in r.reason


def test_alpha_is_checked() -> None:
    src, dst, _, _ = outlier_correspondences(n=100)
    for bad in (0.0, 1.0, -1.0, "x"):
        with pytest.raises(accord.RegistrationError, match="alpha"):
            accord.register_correspondences(src, dst, 0.01, alpha=bad)  # type: ignore[arg-type]


def test_a_real_bunny_pair_is_accepted_and_its_mirror_rejected(data_dir: Path) -> None:
    scans = data_dir / "registration" / "stanford_bunny_scans"
    s = accord.read_point_cloud(scans / "bun045.ply").points
    t = accord.read_point_cloud(scans / "bun000.ply").points
    T = np.loadtxt(
        data_dir / "registration" / "fpfh_correspondences" / "bunny_bun045_to_bun000.T_gt.txt"
    )
    r = accord.register(s, t, voxel=0.003)
    assert r.accepted and accord.registration_success(r.T_target_source, T, "bunny")
    r = accord.register(s * [-1.0, 1.0, 1.0], t, voxel=0.003)
    assert not r.accepted and "mirror" in r.reason


def test_cli_exit_code_3_when_rejected(tmp_path: Path) -> None:
    src, dst, _, _ = outlier_correspondences(n=300, outlier_ratio=0.5, seed=1)
    np.savetxt(tmp_path / "c.txt", np.c_[src, dst[np.random.default_rng(0).permutation(300)]])
    args = ("register", "--correspondences", str(tmp_path / "c.txt"), "--noise-bound", "0.01")
    p = run(*args, "--quiet")
    assert p.returncode == 3, p.stderr
    lines = p.stderr.strip().splitlines()
    assert (
        len(lines) == 1
        and lines[0].startswith("accord: rejected: ")
        and "Traceback" not in p.stderr
    )
    assert "decision: REJECTED" in p.stdout
    p = run(*args, "--quiet", "--json")
    assert p.returncode == 3
    d = json.loads(p.stdout)
    assert d["accepted"] is False and d["reason"] and d["T_target_source"]
    np.savetxt(tmp_path / "c.txt", np.c_[src, dst])
    p = run(*args, "--quiet")
    assert p.returncode == 0 and "decision: accepted" in p.stdout and p.stderr == ""


def test_the_benchmark_says_when_its_data_is_missing(tmp_path: Path) -> None:
    from benchmarks import acceptance

    assert acceptance.main(["--data", str(tmp_path / "nowhere"), "--out", "-"]) == 2
