"""The benchmark command: quick mode end to end, and the consistency-graph builder."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from benchmarks import datasets

from conftest import needs


def test_consistency_edges_match_brute_force() -> None:
    rng = np.random.default_rng(3)
    src = rng.random((300, 3))
    dst = src + 0.02 * rng.standard_normal((300, 3))
    thresholds = (0.01, 0.05)
    got = datasets.consistency_edges(src, dst, thresholds, block=64)
    ds = np.linalg.norm(src[:, None] - src[None], axis=2)
    dd = np.linalg.norm(dst[:, None] - dst[None], axis=2)
    for threshold, edges in zip(thresholds, got):
        i, j = np.nonzero(np.triu(np.abs(ds - dd) <= threshold, 1))
        want = {(int(a), int(b)) for a, b in zip(i, j)}
        assert {(int(a), int(b)) for a, b in edges} == want


def test_missing_data_is_a_clear_error(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere"
    proc = subprocess.run(
        [sys.executable, "-m", "benchmarks", "maxclique", "--quick", "--data", str(missing)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert "benchmark data folder not found" in proc.stderr
    assert str(missing) in proc.stderr


def test_quick_mode_writes_every_section(data_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "bench.md"
    env = dict(os.environ, ACCORD_DATA=str(data_dir))
    proc = subprocess.run(
        [sys.executable, "-m", "benchmarks", "maxclique", "--quick", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    assert proc.returncode == 0, proc.stderr
    assert "section 1" in proc.stderr  # progress goes to stderr
    text = out.read_text(encoding="utf-8")
    for heading in (
        "## Machine and run",
        "## 1. CLIPPER+ Table I",
        "## 2. Exact solving",
        "## 3. Scale",
        "## 4. Big sparse graph",
    ):
        assert heading in text
    rows = [line for line in text.splitlines() if line.startswith("| ")]
    for graph in ("C125.9", "keller4", "brock200_2", "facebook_combined", "reg3dm-t025"):
        assert any(row.startswith(f"| {graph} |") for row in rows), graph
    assert any(row.startswith("| **mean r** |") for row in rows)
    # Quick mode's consistency graph still has the known clique number (τ = 0.025 m: ω = 53).
    reg = next(row for row in rows if row.startswith("| reg3dm-t025 |"))
    assert "| 53 |" in reg and "53 ✓" in reg
    assert any(row.startswith("| 2000 |") for row in rows)
    assert "**total**" in text


def test_joint_synthetic_sweep_runs_every_method() -> None:
    needs("clarabel")
    from benchmarks.joint import synthetic_sweep

    res = synthetic_sweep(11, [0.0], 1, 2)
    rows = res["methods"]
    assert {"joint", "joint + polish", "joint w/o coupling", "SGM"} <= set(rows)
    assert "Schellewald + clustering" in rows  # the paper's 11-node baseline
    for name, d in rows.items():
        assert len(d["m"]) == 1 and 0.0 <= d["m"][0] <= 1.0, name
        assert 0.0 <= d["c"][0] <= 1.0, name
    # on this noiseless instance the polished answer is the ground truth
    assert rows["joint + polish"]["m"][0] == 1.0


def test_joint_cmu_rows_on_house(data_dir: Path) -> None:
    needs("clarabel")
    from benchmarks.joint import cmu_rows

    import accord.matching as M

    res = cmu_rows(M.load_cmu("house", data_dir), [0, 50], 1, k=2, eps=1e-5)
    assert res["gaps"] == [0, 50] and len(res["acc"]) == 2
    assert res["acc"][0] == 1.0 and res["refined"][0] == 1.0  # frame against itself
    assert res["refined_ratio"][1] >= res["ratio"][1]  # the polish never lowers K's objective
    assert all(0.0 <= v <= 1.0 for v in res["acc"] + res["refined"])


def test_joint_all_pairs_section_resumes_from_its_cache(
    data_dir: Path, tmp_path: Path, monkeypatch: Any
) -> None:
    needs("clarabel")
    from benchmarks import joint as bench

    cache = tmp_path / "pairs.jsonl"
    first = bench.all_pairs_section("house", str(data_dir), 1, [109], tmp_path, cache)
    assert "| pairs | 2 |" in first  # frames (0, 109) and (1, 110)
    assert len(cache.read_text().splitlines()) == 2

    def no_rerun(*args: Any) -> None:
        raise AssertionError("a cached pair was solved again")

    monkeypatch.setattr(bench, "_all_pairs_run", no_rerun)
    again = bench.all_pairs_section("house", str(data_dir), 1, [109], tmp_path, cache)
    assert again == first
    with cache.open("a") as fh:
        fh.write("{not json\n")
    with pytest.raises(ValueError, match=r"pairs\.jsonl:3"):
        bench.all_pairs_section("house", str(data_dir), 1, [109], tmp_path, cache)


def test_joint_kterms_section_has_a_row_per_k() -> None:
    needs("clarabel")
    from benchmarks.joint import kterms_section

    out = kterms_section(11, [2, 3], [0.0], 1)
    rows = [
        line.split(" | ") for line in out if line.startswith("| 2 |") or line.startswith("| 3 |")
    ]
    assert len(rows) == 2
    for cells in rows:
        polished, rounded, c_acc = (float(v) for v in cells[1:4])
        assert 0.0 <= rounded <= 1.0 and 0.0 <= polished <= 1.0 and c_acc == 1.0


def test_exact_section_says_what_each_column_includes(data_dir: Path) -> None:
    from benchmarks import exact
    from benchmarks._common import Runner

    text = exact.run(
        data_dir, Runner(30.0), quick=True, hard_limit=5.0, baseline_limit=5.0, graphs=["keller4"]
    )
    header = next(line for line in text.splitlines() if line.startswith("| graph |"))
    assert "solve, wall s" in header and "read + solve, CPU s (in process)" in header
    assert "quoted: whole process" in header
    # every quoted source is named with its date, apart from the measured columns
    assert "`shared/notes/peers-2026-12-17.md`, measured 2026-12-17" in text
    assert "not measured in this run" in text
    row = next(line for line in text.splitlines() if line.startswith("| keller4 |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[4].startswith("11 ✓")
    assert float(cells[-4]) > 0  # read + solve was measured
    # best peer = the fastest of every peer of both sources (Glasgow in the earlier table)
    assert cells[-3] == "0.0171 Glasgow [B]"
    assert exact.best_peer("ego-Twitter") == (0.0583, "MC-BRB", exact.PEERS_NOTES_SECTION_3)


def test_startup_section_measures_every_process(data_dir: Path, tmp_path: Path) -> None:
    from benchmarks import startup

    out = tmp_path / "startup.md"
    assert startup.main(["--runs", "1", "--data", str(data_dir), "--out", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    for name in ("python -c pass", "import accord", "accord maxclique keller4"):
        row = next(line for line in text.splitlines() if line.startswith(f"| `{name}"))
        cpu = float(row.split("|")[2])
        assert 0 < cpu < 30, row
    assert "Quoted, not measured in this run" in text and "2026-12-17" in text
    cpu, wall = startup.measure([sys.executable, "-c", "pass"])
    assert cpu >= 0 and wall > 0
    with pytest.raises(RuntimeError, match="exited with 3"):
        startup.measure([sys.executable, "-c", "raise SystemExit(3)"])


def test_readsolve_section_reports_every_graph(data_dir: Path, tmp_path: Path) -> None:
    from benchmarks import readsolve

    out = tmp_path / "readsolve.md"
    assert readsolve.main(["--runs", "1", "--data", str(data_dir), "--out", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    for name, *_ in readsolve.GRAPHS:
        assert any(line.startswith(f"| {name} |") for line in text.splitlines()), name
    assert "| ego-Twitter | 71 |" in text
    # the best of every quoted peer, with its source: MC-BRB in the notes' section 3
    row = next(line for line in text.splitlines() if line.startswith("| ego-Twitter |"))
    assert "0.0583 MC-BRB [B]" in row and "measured 2026-12-17" in text
    assert readsolve.main(["--data", str(tmp_path / "absent")]) == 2
