"""accord.batch: jobs, manifests, the result store, the local pool and a real Dask cluster."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import accord
from accord import batch
from accord.batch import Job, JobError, ManifestError
from accord.cli import main
from conftest import needs


def _dense_graph(path: Path, n: int, p: float, seed: int) -> Path:
    rng = np.random.default_rng(seed)
    A = np.triu(rng.random((n, n)) < p, 1)
    accord.write_graph(accord.Graph.from_dense(A | A.T), path)
    return path


def _graph_jobs(folder: Path, count: int, *, slow: bool = False) -> list[Job]:
    """``count`` maxclique jobs; ``slow`` ones take ~0.1-0.3 s each (dense graphs, exact)."""
    jobs = []
    for i in range(count):
        path = folder / f"g{i}.mtx"
        if slow:
            _dense_graph(path, 150, 0.9, seed=i)
        else:
            g, _ = accord.random_consistency_graph(50, inlier_ratio=0.3, seed=i)
            accord.write_graph(g, path)
        jobs.append(Job(f"g{i}", "maxclique", {"graph": str(path), "threads": 1}))
    return jobs


def _correspondence_file(path: Path, seed: int) -> np.ndarray:
    """40 inliers and 20 outliers under a random rigid motion; returns the true T."""
    rng = np.random.default_rng(seed)
    _, _, T = accord.synthetic_scene(100, seed=seed)
    P = rng.uniform(-1, 1, (60, 3))
    Q = P @ T[:3, :3].T + T[:3, 3]
    Q[40:] = rng.uniform(-1, 1, (20, 3))
    np.savetxt(path, np.hstack([P, Q]))
    return T


def _write_manifest(path: Path, lines: list[Any]) -> Path:
    path.write_text("".join(json.dumps(x) + "\n" for x in lines))
    return path


def _rows(db: Path) -> dict[str, dict[str, Any]]:
    return {r["job_id"]: r for r in batch.results(db)}


def _count_rows(db: Path) -> int:
    import sqlite3

    if not db.exists():
        return 0
    con = sqlite3.connect(db, timeout=30)
    try:
        return int(con.execute("SELECT count(*) FROM results").fetchone()[0])
    except sqlite3.OperationalError:  # the table is not created yet
        return 0
    finally:
        con.close()


# --- the job model and the manifest -------------------------------------------------------------


def test_job_validates_task_and_params() -> None:
    with pytest.raises(JobError, match="unknown task 'nope'"):
        Job("a", "nope", {})
    with pytest.raises(JobError, match="needs graph"):
        Job("a", "maxclique", {})
    with pytest.raises(JobError, match="'solvr' is not a parameter of maxclique"):
        Job("a", "maxclique", {"graph": "g.mtx", "solvr": "exact"})
    with pytest.raises(JobError, match=r"params\.noise_bound: expected a finite number"):
        Job("a", "register_correspondences", {"correspondences": "c.txt", "noise_bound": "x"})
    with pytest.raises(JobError, match="ground_truth"):
        Job("a", "register", {"source": "s", "target": "t", "ground_truth": [[1, 0], [0, 1]]})
    with pytest.raises(JobError, match="non-empty string"):
        Job("", "maxclique", {"graph": "g.mtx"})


def test_input_hash_follows_file_contents_not_names(tmp_path: Path) -> None:
    (tmp_path / "a.txt").write_text("1 2\n")
    (tmp_path / "b.txt").write_text("1 2\n")
    ja = Job("x", "maxclique", {"graph": str(tmp_path / "a.txt")})
    jb = Job("x", "maxclique", {"graph": str(tmp_path / "b.txt")})
    assert ja.input_hash("1") == jb.input_hash("1")
    assert ja.input_hash("1") != ja.input_hash("2")  # the accord version
    jc = Job("x", "maxclique", {"graph": str(tmp_path / "a.txt"), "solver": "greedy"})
    assert jc.input_hash("1") != ja.input_hash("1")  # the settings
    (tmp_path / "b.txt").write_text("1 3\n")
    assert ja.input_hash("1") != jb.input_hash("1")  # the contents


def test_manifest_errors_name_file_and_line(tmp_path: Path, capsys: Any) -> None:
    good = {"id": "a", "task": "maxclique", "params": {"graph": "g.mtx"}}
    cases = [
        ("{not json", 2, "invalid JSON"),
        ({"id": "b", "task": "maxclique", "params": {"graph": 3}}, 2, "params.graph"),
        ({"id": "b", "task": "fly", "params": {}}, 2, "unknown task 'fly'"),
        ({"id": "a", "task": "maxclique", "params": {"graph": "h.mtx"}}, 2, "duplicate job id"),
        ({"id": "b", "params": {}}, 2, "missing 'task'"),
    ]
    for bad, line, what in cases:
        path = tmp_path / "jobs.jsonl"
        text = json.dumps(good) + "\n" + (bad if isinstance(bad, str) else json.dumps(bad)) + "\n"
        path.write_text(text)
        with pytest.raises(ManifestError, match=what) as e:
            batch.read_manifest(path)
        assert str(e.value).startswith(f"{path}:{line}:")
        assert main(["batch", str(path), "--db", str(tmp_path / "r.sqlite"), "--quiet"]) == 2
        err = capsys.readouterr().err.strip()
        assert err.count("\n") == 0 and f"{path}:{line}:" in err and what in err
    assert not (tmp_path / "r.sqlite").exists()  # nothing ran


def test_a_bad_store_is_a_one_line_error(tmp_path: Path, capsys: Any) -> None:
    manifest = tmp_path / "jobs.jsonl"
    batch.write_manifest(_graph_jobs(tmp_path, 1), manifest)
    (tmp_path / "text.sqlite").write_text("not a database, " * 100)
    (tmp_path / "other.sqlite").touch()
    import sqlite3

    con = sqlite3.connect(tmp_path / "other.sqlite")
    con.execute("CREATE TABLE results (x)")
    con.close()
    for db, what in (
        (tmp_path / "text.sqlite", "not an accord result store"),
        (tmp_path / "other.sqlite", "not an accord result store"),
        (tmp_path / "no" / "such" / "r.sqlite", "cannot open the result store"),
    ):
        with pytest.raises((batch.StoreError, OSError), match=what):
            batch.Store(db)
        assert main(["batch", str(manifest), "--db", str(db), "--quiet"]) == 2
        err = capsys.readouterr().err.strip()
        assert err.count("\n") == 0 and what in err and str(db) in err


def test_manifest_paths_are_relative_to_the_manifest(tmp_path: Path) -> None:
    sub = tmp_path / "data"
    sub.mkdir()
    path = _write_manifest(
        sub / "jobs.jsonl", [{"id": "a", "task": "maxclique", "params": {"graph": "g.mtx"}}]
    )
    (job,) = batch.read_manifest(path)
    assert job.params["graph"] == str(sub / "g.mtx")
    batch.write_manifest([job], tmp_path / "copy.jsonl")
    assert batch.read_manifest(tmp_path / "copy.jsonl") == [job]


# --- the local pool -----------------------------------------------------------------------------


def test_local_pool_runs_every_task(tmp_path: Path) -> None:
    g, planted = accord.random_consistency_graph(80, inlier_ratio=0.3, seed=3)
    accord.write_graph(g, tmp_path / "g.mtx")
    T = _correspondence_file(tmp_path / "corr.txt", seed=1)
    rng = np.random.default_rng(0)
    P1 = rng.uniform(0, 500, (20, 2))
    perm = rng.permutation(20)
    np.savetxt(tmp_path / "p1.txt", P1)
    np.savetxt(tmp_path / "p2.txt", P1[perm])
    source, target, T_scene = accord.synthetic_scene(8000, seed=4)
    accord.write_point_cloud(tmp_path / "s.ply", source)
    accord.write_point_cloud(tmp_path / "t.ply", target)
    jobs = [
        Job(
            "clique", "maxclique", {"graph": str(tmp_path / "g.mtx"), "solver": ["exact", "greedy"]}
        ),
        Job(
            "corr",
            "register_correspondences",
            {
                "correspondences": str(tmp_path / "corr.txt"),
                "noise_bound": 0.01,
                "ground_truth": T.tolist(),
                "threads": 1,
            },
        ),
        Job(
            "match",
            "match",
            {
                "points1": str(tmp_path / "p1.txt"),
                "points2": str(tmp_path / "p2.txt"),
                "truth": np.argsort(perm).tolist(),
            },
        ),
        Job(
            "scene",
            "register",
            {
                "source": str(tmp_path / "s.ply"),
                "target": str(tmp_path / "t.ply"),
                "ground_truth": T_scene.tolist(),
                "threads": 1,
            },
        ),
    ]
    db = tmp_path / "r.sqlite"
    r = batch.run(jobs, db, workers=2, progress=False)
    assert (r.jobs, r.ran, r.skipped, r.failed) == (4, 4, 0, 0) and r.ok
    rows = _rows(db)
    assert {row["status"] for row in rows.values()} == {"ok"}
    clique = rows["clique"]
    direct = accord.max_clique(g, "exact")
    assert clique["metrics"]["exact.size"] == direct.size
    assert clique["metrics"]["exact.optimal"] is True
    assert clique["result"]["cliques"][0]["vertices"] == direct.vertices.tolist()
    assert set(planted.tolist()) <= set(clique["result"]["cliques"][0]["vertices"])
    assert accord.is_clique(g, clique["result"]["cliques"][1]["vertices"])
    assert {"read", "exact", "exact.cpu", "greedy", "total"} <= set(clique["timings"])
    corr = rows["corr"]
    assert corr["metrics"]["inliers"] == 40
    assert corr["metrics"]["rotation_error_deg"] < 1e-6
    assert np.allclose(corr["result"]["T_target_source"], T, atol=1e-9)
    assert len(corr["result"]["clique"]["vertices"]) == corr["metrics"]["clique_size"]
    assert rows["match"]["metrics"]["accuracy"] == 1.0
    assert rows["scene"]["metrics"]["rotation_error_deg"] < 5.0
    assert {"voxel", "normals", "features", "clique"} & set(rows["scene"]["timings"])
    for row in rows.values():
        assert row["worker"].startswith("pid ") and row["host"]
        assert row["started"] <= row["finished"] and row["accord_version"] == accord.__version__
        assert row["input_hash"] == next(j for j in jobs if j.id == row["job_id"]).input_hash(
            accord.__version__
        )


def test_corrupt_input_gives_an_error_row_and_the_batch_goes_on(tmp_path: Path) -> None:
    jobs = _graph_jobs(tmp_path, 4)
    (tmp_path / "bad.mtx").write_text(
        "%%MatrixMarket matrix coordinate pattern symmetric\n3 3 1\n1 x\n"
    )
    jobs.insert(1, Job("bad", "maxclique", {"graph": str(tmp_path / "bad.mtx")}))
    jobs.append(Job("gone", "maxclique", {"graph": str(tmp_path / "missing.mtx")}))
    jobs.append(Job("badsolver", "maxclique", {"graph": str(tmp_path / "g0.mtx"), "solver": "no"}))
    db = tmp_path / "r.sqlite"
    r = batch.run(jobs, db, workers=2, progress=False)
    assert (r.ran, r.failed) == (7, 3) and not r.ok
    rows = _rows(db)
    assert [rows[f"g{i}"]["status"] for i in range(4)] == ["ok"] * 4
    assert rows["bad"]["status"] == "failed"
    assert rows["bad"]["error"].startswith("GraphFormatError:")
    assert f"{tmp_path / 'bad.mtx'}:3" in rows["bad"]["error"]
    assert rows["gone"]["error"].startswith("FileNotFoundError:")
    assert "missing.mtx" in rows["gone"]["error"]
    assert rows["badsolver"]["error"].startswith("SolverSettingError:")
    assert rows["bad"]["result"] is None and rows["bad"]["metrics"] == {}


def test_rerun_skips_stored_results_and_reruns_changed_inputs(tmp_path: Path) -> None:
    jobs = _graph_jobs(tmp_path, 5)
    db = tmp_path / "r.sqlite"
    first = batch.run(jobs, db, workers=2, progress=False)
    before = _rows(db)
    again = batch.run(jobs, db, workers=2, progress=False)
    assert (again.skipped, again.ran) == (5, 0)
    assert _rows(db) == before
    # a changed input file reruns that job only; the settings of a job count too
    _dense_graph(tmp_path / "g2.mtx", 30, 0.5, seed=9)
    jobs[4] = Job("g4", "maxclique", {"graph": jobs[4].params["graph"], "solver": "greedy"})
    third = batch.run(jobs, db, workers=2, progress=False)
    assert (third.skipped, third.ran) == (3, 2)
    after = _rows(db)
    assert len(after) == 5
    for job_id in ("g0", "g1", "g3"):
        assert after[job_id] == before[job_id]
    for job_id in ("g2", "g4"):
        assert after[job_id]["run_id"] == third.run_id != first.run_id
        assert after[job_id]["input_hash"] != before[job_id]["input_hash"]
        assert after[job_id]["attempts"] == 2
    assert after["g2"]["metrics"]["n"] == 30


def test_retry_failed(tmp_path: Path, capsys: Any) -> None:
    jobs = _graph_jobs(tmp_path, 3)
    jobs.append(Job("bad", "maxclique", {"graph": str(tmp_path / "g0.mtx"), "solver": "nosuch"}))
    manifest = tmp_path / "jobs.jsonl"
    batch.write_manifest(jobs, manifest)
    db = tmp_path / "r.sqlite"
    args = ["batch", str(manifest), "--db", str(db), "--workers", "2", "--quiet", "--json"]
    assert main(args) == 4
    first = json.loads(capsys.readouterr().out)
    assert (first["ran"], first["failed"]) == (4, 1)
    assert main(args) == 4  # a failed row is kept, and still reported
    again = json.loads(capsys.readouterr().out)
    assert (again["ran"], again["skipped"], again["failed"]) == (0, 4, 1)
    assert _rows(db)["bad"]["attempts"] == 1
    assert main([*args, "--retry-failed"]) == 4
    retried = json.loads(capsys.readouterr().out)
    assert (retried["ran"], retried["skipped"]) == (1, 3)
    rows = _rows(db)
    assert rows["bad"]["attempts"] == 2 and rows["bad"]["run_id"] == retried["run_id"]
    assert all(rows[f"g{i}"]["attempts"] == 1 for i in range(3))


def test_export_csv_and_parquet(tmp_path: Path, capsys: Any) -> None:
    import csv

    jobs = _graph_jobs(tmp_path, 3)
    jobs.append(Job("bad", "maxclique", {"graph": str(tmp_path / "g0.mtx"), "solver": "nosuch"}))
    manifest = tmp_path / "jobs.jsonl"
    batch.write_manifest(jobs, manifest)
    db = tmp_path / "r.sqlite"
    out = tmp_path / "r.csv"
    assert main(["batch", str(manifest), "--db", str(db), "--export", str(out), "--quiet"]) == 4
    with open(out, newline="") as f:
        table = list(csv.DictReader(f))
    assert sorted(r["job_id"] for r in table) == ["bad", "g0", "g1", "g2"]
    by_id = {r["job_id"]: r for r in table}
    stored = _rows(db)
    assert int(by_id["g1"]["metrics.size"]) == stored["g1"]["metrics"]["size"]
    assert by_id["bad"]["status"] == "failed" and by_id["bad"]["metrics.size"] == ""
    assert float(by_id["g0"]["timings.total"]) > 0
    assert main(["batch", str(manifest), "--db", str(db), "--export", "x.json"]) == 2
    capsys.readouterr()
    pq = needs("pyarrow.parquet")
    assert batch.export(db, tmp_path / "r.parquet") == 4
    t = pq.read_table(tmp_path / "r.parquet").to_pylist()
    assert {r["job_id"]: r["metrics.size"] for r in t} == {
        k: v["metrics"].get("size") for k, v in stored.items()
    }


def test_local_pool_survives_a_killed_worker(tmp_path: Path) -> None:
    jobs = _graph_jobs(tmp_path, 12, slow=True)
    db = tmp_path / "r.sqlite"
    killed: list[tuple[int, float]] = []

    def kill_one() -> None:
        import sqlite3

        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not killed:
            time.sleep(0.02)
            if _count_rows(db) >= 2:
                con = sqlite3.connect(db, timeout=30)
                pid = con.execute("SELECT pid FROM results LIMIT 1").fetchone()[0]
                con.close()
                os.kill(pid, signal.SIGKILL)  # a child of this test's own process pool
                killed.append((pid, time.time()))

    t = threading.Thread(target=kill_one)
    t.start()
    r = batch.run(jobs, db, workers=2, progress=False)
    t.join()
    assert killed, "the batch ended before a worker could be killed"
    pid, kill_time = killed[0]
    assert (r.ran, r.failed) == (12, 0)
    rows = _rows(db)
    assert sorted(rows) == sorted(j.id for j in jobs)
    assert all(row["status"] == "ok" and row["attempts"] == 1 for row in rows.values())
    # the batch went on past the kill, on a new pool
    assert any(row["pid"] != pid and row["started"] > kill_time for row in rows.values())


def test_driver_killed_mid_batch_resumes_without_recomputing(tmp_path: Path) -> None:
    jobs = _graph_jobs(tmp_path, 12, slow=True)
    manifest = tmp_path / "jobs.jsonl"
    batch.write_manifest(jobs, manifest)
    db = tmp_path / "r.sqlite"
    cmd = [sys.executable, "-m", "accord", "batch", str(manifest), "--db", str(db)]
    # its own session, so the driver and its pool die together, as with a lost machine
    proc = subprocess.Popen(
        [*cmd, "--workers", "2", "--quiet"], start_new_session=True, stderr=subprocess.PIPE
    )
    try:
        deadline = time.monotonic() + 60
        while _count_rows(db) < 3 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert proc.poll() is None, "the batch ended before the driver could be killed"
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    before = _rows(db)
    assert 3 <= len(before) < len(jobs)
    done = subprocess.run(
        [*cmd, "--workers", "2", "--json", "--quiet"], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["skipped"] == len(before) and summary["ran"] == len(jobs) - len(before)
    after = _rows(db)
    assert sorted(after) == sorted(j.id for j in jobs)
    for job_id, row in before.items():
        assert after[job_id] == row  # not recomputed: same run, times, worker
    assert all(row["attempts"] == 1 and row["status"] == "ok" for row in after.values())
    assert {row["run_id"] for job_id, row in after.items() if job_id not in before} == {
        summary["run_id"]
    }


def test_ctrl_c_stops_the_batch_and_keeps_what_finished(tmp_path: Path) -> None:
    jobs = _graph_jobs(tmp_path, 30, slow=True)
    manifest = tmp_path / "jobs.jsonl"
    batch.write_manifest(jobs, manifest)
    db = tmp_path / "r.sqlite"
    cmd = [sys.executable, "-m", "accord", "batch", str(manifest), "--db", str(db)]
    proc = subprocess.Popen(
        [*cmd, "--workers", "2", "--quiet"],
        start_new_session=True,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + 60
        while _count_rows(db) < 2 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert proc.poll() is None, "the batch ended before it could be interrupted"
        os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C at a terminal: the whole process group
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1] == "accord: interrupted"
    rows = _rows(db)
    assert 2 <= len(rows) < len(jobs)
    assert all(row["status"] == "ok" for row in rows.values())  # no job stored as failed
    with batch.Store(db) as s:
        (run_row,) = s._db.execute("SELECT finished, ran FROM runs").fetchall()
    assert run_row[0] is not None and run_row[1] == len(rows)


# --- a real Dask cluster ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def dask_client() -> Iterator[Any]:
    distributed = needs("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    )
    client = distributed.Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


def test_dask_local_cluster_runs_a_manifest(tmp_path: Path, dask_client: Any) -> None:
    jobs = _graph_jobs(tmp_path, 6)
    T = _correspondence_file(tmp_path / "corr.txt", seed=2)
    jobs.append(
        Job(
            "corr",
            "register_correspondences",
            {
                "correspondences": str(tmp_path / "corr.txt"),
                "noise_bound": 0.01,
                "ground_truth": T.tolist(),
            },
        )
    )
    db = tmp_path / "r.sqlite"
    r = batch.run(jobs, db, client=dask_client, progress=False)
    assert (r.ran, r.failed) == (7, 0) and r.engine.startswith("Dask at tcp://")
    rows = _rows(db)
    workers = set(dask_client.scheduler_info()["workers"])
    assert {row["worker"] for row in rows.values()} <= workers
    assert rows["corr"]["metrics"]["rotation_error_deg"] < 1e-6
    # by scheduler address: the rerun runs only the job whose file changed
    _dense_graph(tmp_path / "g0.mtx", 20, 0.5, seed=1)
    again = batch.run(jobs, db, client=dask_client.scheduler.address, progress=False)
    assert (again.skipped, again.ran, again.failed) == (6, 1, 0)
    assert batch.results(db, ["g0"])[0]["metrics"]["n"] == 20


def test_dask_worker_killed_mid_batch_every_job_one_row(tmp_path: Path, dask_client: Any) -> None:
    jobs = _graph_jobs(tmp_path, 10, slow=True)
    db = tmp_path / "r.sqlite"
    pids = dask_client.run(os.getpid)  # {worker address: pid}
    killed: list[tuple[str, list[str]]] = []

    def kill_busy_worker() -> None:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not killed:
            time.sleep(0.02)
            if _count_rows(db) < 2:
                continue
            busy = {w: keys for w, keys in dask_client.processing().items() if keys and w in pids}
            if busy:
                address, keys = next(iter(busy.items()))
                os.kill(pids[address], signal.SIGKILL)  # a worker of this test's LocalCluster
                killed.append((address, list(keys)))

    t = threading.Thread(target=kill_busy_worker)
    t.start()
    r = batch.run(jobs, db, client=dask_client, progress=False)
    t.join()
    assert killed, "the batch ended before a worker could be killed"
    assert (r.ran, r.failed) == (10, 0)
    rows = _rows(db)
    assert sorted(rows) == sorted(j.id for j in jobs)
    assert all(row["status"] == "ok" and row["attempts"] == 1 for row in rows.values())
    address, keys = killed[0]
    lost = {k for k in keys if k.startswith("accord-batch-")}
    assert lost, "the killed worker held no job"
    for key in lost:  # the jobs it was running were rerun elsewhere
        job_id = key[len("accord-batch-") : key.rindex("-")]
        assert rows[job_id]["worker"] != address


def test_missing_dask_names_the_extra(monkeypatch: Any, tmp_path: Path, capsys: Any) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)  # as if not installed
    jobs = _graph_jobs(tmp_path, 1)
    with pytest.raises(ImportError, match=r"pip install 'accord\[dask\]'"):
        batch.run(jobs, tmp_path / "r.sqlite", engine="dask", progress=False)
    manifest = tmp_path / "jobs.jsonl"
    batch.write_manifest(jobs, manifest)
    code = main(["batch", str(manifest), "--db", str(tmp_path / "r.sqlite"), "--dask"])
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "pip install 'accord[dask]'" in err


@pytest.mark.parametrize(
    "module",
    [
        "accord.batch",
        "accord.batch._job",
        "accord.batch._manifest",
        "accord.batch._store",
        "accord.batch._engine",
    ],
)
def test_docstring_examples_run(module: str) -> None:
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0 and result.attempted > 0


def test_importing_batch_and_the_cli_loads_no_optional_dependency() -> None:
    code = (
        "import sys, accord.batch, accord.cli; accord.cli._parser(); "
        "print([m for m in ('distributed', 'dask', 'tqdm', 'pyarrow') if m in sys.modules])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
