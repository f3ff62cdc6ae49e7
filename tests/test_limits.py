"""Limits and guards: thread counts, consistency-graph time limits and progress, readable
error messages (issue 12, items 4 and 7, and the graph stage of "every limit honoured")."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import accord
import accord.matching

#: A thread count above every machine's cap (the cap is at most 1024).
TOO_MANY = 3000


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "accord", *args], capture_output=True, text=True, timeout=300
    )


def one_line_error(p: subprocess.CompletedProcess[str], code: int = 2) -> str:
    assert p.returncode == code, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in p.stderr, p.stderr
    return lines[0]


# --- threads -------------------------------------------------------------------------------

CLOUD = np.random.default_rng(0).random((200, 3))
NORMALS = np.tile([0.0, 0.0, 1.0], (200, 1))
GRAPH = accord.Graph.from_edges(3, [[0, 1], [1, 2]])

#: Every public function that takes ``threads``, called with a given value.
THREADED: dict[str, Callable[[Any], object]] = {
    "max_clique": lambda t: accord.max_clique(GRAPH, threads=t),
    "consistency_graph": lambda t: accord.consistency_graph(CLOUD, CLOUD, 0.01, threads=t),
    "point_normal_consistency_graph": lambda t: accord.point_normal_consistency_graph(
        CLOUD, NORMALS, CLOUD, NORMALS, 0.01, 0.1, threads=t
    ),
    "estimate_normals": lambda t: accord.estimate_normals(CLOUD, k=10, threads=t),
    "fpfh": lambda t: accord.fpfh(CLOUD, NORMALS, radius=0.3, threads=t),
    "match_features": lambda t: accord.match_features(CLOUD, CLOUD, threads=t),
    "refine_icp": lambda t: accord.refine_icp(CLOUD, CLOUD, max_distance=0.1, threads=t),
    "register_correspondences": lambda t: accord.register_correspondences(
        CLOUD, CLOUD + 1.0, 0.01, threads=t
    ),
}


@pytest.mark.parametrize("name", sorted(THREADED))
@pytest.mark.parametrize("bad", [0, -1, TOO_MANY, 100_000, 2.0, True, "4"])
def test_every_threads_argument_is_bounded(name: str, bad: object) -> None:
    with pytest.raises(accord.AccordError, match="threads must be None") as e:
        THREADED[name](bad)
    assert isinstance(e.value, ValueError)


@pytest.mark.parametrize("name", sorted(THREADED))
def test_threads_up_to_the_cap_are_accepted(name: str) -> None:
    cap = accord._core.check_threads(64)  # 64 is always allowed
    assert cap == 64
    THREADED[name](np.int64(2))
    THREADED[name](None)


def test_the_cap_is_64_at_least_and_1024_at_most() -> None:
    cores = os.cpu_count() or 1
    cap = min(max(64, 4 * cores), 1024)
    assert accord._core.check_threads(cap) == cap
    with pytest.raises(accord.SolverSettingError, match=f"from 1 to {cap}, got {cap + 1}"):
        accord._core.check_threads(cap + 1)


def test_cli_threads_above_the_cap_is_exit_2_before_reading() -> None:
    # the file does not exist: the message is about --threads, so nothing was read
    for command in ("maxclique", "register"):
        line = one_line_error(run(command, "missing.clq", "--threads", str(TOO_MANY)))
        assert "--threads" in line and f"got {TOO_MANY}" in line, line
    line = one_line_error(run("maxclique", "missing.clq", "--threads", "two"))
    assert "--threads" in line and "'two'" in line, line


# --- consistency graph: time limit and progress --------------------------------------------

#: 60,000 associations: 1.8e9 pairs, seconds of work on one thread.
BIG = np.random.default_rng(3).random((60_000, 3))


def test_consistency_graph_time_limit_raises_a_typed_error() -> None:
    with pytest.raises(accord.TimeLimitError, match=r"time limit of 0.05 s \(.* pairs tested\)"):
        accord.consistency_graph(BIG, BIG[::-1], 1e-4, threads=1, time_limit=0.05)
    with pytest.raises(accord.TimeLimitError):
        accord.point_normal_consistency_graph(
            BIG,
            np.tile([0.0, 0.0, 1.0], (len(BIG), 1)),
            BIG[::-1],
            np.tile([0, 1.0, 0], (len(BIG), 1)),
            1e-4,
            0.1,
            threads=1,
            time_limit=0.05,
        )
    assert issubclass(accord.TimeLimitError, accord.AccordError)
    assert not issubclass(accord.TimeLimitError, ValueError)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), "1"])
def test_consistency_graph_rejects_a_bad_time_limit(bad: object) -> None:
    with pytest.raises(accord.ConsistencyError, match="time_limit"):
        accord.consistency_graph(CLOUD, CLOUD, 0.01, time_limit=bad)  # type: ignore[arg-type]


def test_a_generous_time_limit_gives_the_same_graph() -> None:
    full = accord.consistency_graph(CLOUD, CLOUD, 0.01)
    limited = accord.consistency_graph(CLOUD, CLOUD, 0.01, time_limit=600.0)
    assert np.array_equal(full.edges(), limited.edges())


def test_progress_is_reported_rising_and_ends_at_one() -> None:
    seen: list[float] = []
    g = accord.consistency_graph(
        BIG[:12_000], BIG[:12_000][::-1], 1e-4, threads=1, progress=seen.append
    )
    assert g.n == 12_000
    assert seen and seen[-1] == 1.0
    assert all(0.0 <= a <= b <= 1.0 for a, b in zip(seen, seen[1:])), seen
    # a small graph: at least the final call
    small: list[float] = []
    accord.consistency_graph(CLOUD, CLOUD, 0.01, progress=small.append)
    assert small == [1.0]


def test_an_exception_in_progress_stops_the_build() -> None:
    class Cancel(Exception):
        pass

    def cancel(fraction: float) -> None:
        raise Cancel(fraction)

    with pytest.raises(Cancel):
        accord.consistency_graph(BIG, BIG[::-1], 1e-4, threads=1, progress=cancel)
    with pytest.raises(accord.ConsistencyError, match="progress must be None or a callable"):
        accord.consistency_graph(CLOUD, CLOUD, 0.01, progress=3)  # type: ignore[arg-type]


def test_register_time_limit_covers_the_graph_stage() -> None:
    with pytest.raises(accord.TimeLimitError):
        accord.register_correspondences(BIG, BIG + 0.5, 1e-4, threads=1, time_limit=0.05)


# --- messages (item 7) ---------------------------------------------------------------------


def test_tiny_voxel_error_is_short() -> None:
    with pytest.raises(accord.GeometryError) as e:
        accord.voxel_downsample(CLOUD * 1000.0, 1e-300)
    message = str(e.value)
    assert "voxel 1e-300 is too small" in message and len(message) < 150, message


def test_two_opt_names_the_problem_with_the_assignment() -> None:
    pts = np.random.default_rng(0).random((5, 2))
    K = accord.matching.delaunay_affinity(pts, pts)
    cases = {
        "node 0 of G2 is assigned twice, at entries 0 and 1": [0, 0, 1, 2, 3],
        "entry 4 is node 9, but G2 has 5 nodes": [0, 1, 2, 3, 9],
        "3 entries, expected 5": [0, 1, 2],
        "entry 3 is -5": [0, 1, 2, -5, 4],
    }
    for says, assignment in cases.items():
        with pytest.raises(accord.MatchingInputError, match=says):
            accord.matching.two_opt(K, assignment)


def _scene_with_a_nan_row(tmp_path: Path) -> tuple[Path, Path]:
    source, target, _ = accord.synthetic_scene(n_points=4000, seed=1)
    s = np.array(source, dtype=np.float64)
    s[7] = np.nan
    src, dst = tmp_path / "s.xyz", tmp_path / "t.xyz"
    np.savetxt(src, s)
    np.savetxt(dst, np.asarray(target, dtype=np.float64))
    return src, dst


def test_a_nan_row_names_the_drop_option_that_exists(tmp_path: Path) -> None:
    src, dst = _scene_with_a_nan_row(tmp_path)
    line = one_line_error(run("register", str(src), str(dst), "--quiet"))
    assert "--drop-invalid" in line and "drop_non_finite=True" in line, line
    with pytest.raises(accord.PointCloudFormatError, match="drop_non_finite=True"):
        accord.read_point_cloud(src)
    r = accord.register(str(src), str(dst), drop_non_finite=True)
    assert r.clique.size >= 3


def test_drop_invalid_for_correspondences(tmp_path: Path) -> None:
    rng = np.random.default_rng(4)
    src = rng.uniform(-1, 1, (60, 3))
    dst = src + np.array([0.5, 0.0, 0.0])
    src[3, 1] = np.inf
    dst[10, 0] = np.nan
    with pytest.raises(accord.RegistrationError, match=r"src_pts row 3 .*--drop-invalid"):
        accord.register_correspondences(src, dst, 0.01)
    r = accord.register_correspondences(src, dst, 0.01, drop_non_finite=True)
    assert len(r.correspondences) == 58 and r.clique.size == 58
    path = tmp_path / "c.txt"
    np.savetxt(path, np.hstack([src, dst]))
    line = one_line_error(run("register", "--correspondences", str(path), "--noise-bound", "0.01"))
    assert "--drop-invalid" in line, line
    p = run(
        "register",
        "--correspondences",
        str(path),
        "--noise-bound",
        "0.01",
        "--quiet",
        "--drop-invalid",
        "--json",
    )
    assert p.returncode == 0, p.stderr
