"""accord.batch on this machine: per-job overhead, a worker kill at scale, and scaling.

Sections (issue 14's targets):

1. **Overhead**: 1,000 trivial jobs (``maxclique`` with the greedy solver on an 8-vertex graph
   file of its own) on the local pool and on a Dask LocalCluster, two worker processes each.
   The overhead per job is the wall-clock time of :func:`accord.batch.run` divided by the jobs
   (hashing the input, shipping the job, running it, storing the row in its own transaction):
   the jobs' own work is a few microseconds, so this is the engine's cost. The local pool's
   start-up is included; the LocalCluster is started before the clock (it is the user's
   cluster). A rerun with everything stored gives the cost of skipping a job.
2. **A worker killed at scale**: 10,000 ``register_correspondences`` jobs (20 putative
   correspondences, 14 of them inliers, each job its own file) on a 2-worker LocalCluster; one
   worker process is killed (SIGKILL) a third of the way in. Checked: one row per job, none
   failed, no id twice, and each job's inlier count equals its planted inliers.
3. **Scaling**: graphs of the bunny outlier sweep (:mod:`benchmarks.bunny_sweep`, every
   solver in turn on each graph, one thread) on LocalClusters of 1 and 2 workers: wall-clock
   time, speed-up and throughput per worker.

CPU seconds are user + sys: the driver's (this process), the workers' and the scheduler's (by
``getrusage`` inside each Dask process) and the jobs' own (as stored). The machine is shared
with other work, so wall-clock times are inflated unevenly; the load average is given per
section.

Run ``python -m benchmarks.batch [--quick] [--out FILE]``.
"""

from __future__ import annotations

import argparse
import os
import shlex
import signal
import sqlite3
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

import accord
import accord.batch
from accord.batch import Job

from ._common import DataMissingError, data_dir, fmt_ms, log, machine_info, md_table

__all__ = ["main"]


def _load() -> str:
    try:
        return ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def _rusage_cpu() -> float:
    """CPU seconds (user + sys) of the calling process."""
    import resource

    r = resource.getrusage(resource.RUSAGE_SELF)
    return float(r.ru_utime + r.ru_stime)


def _cluster_cpu(client: Any) -> float:
    """CPU seconds used so far by the scheduler and every worker process of ``client``."""
    workers = client.run(_rusage_cpu)
    return float(sum(workers.values())) + float(client.run_on_scheduler(_rusage_cpu))


def _local_cluster(workers: int) -> Any:
    import importlib

    distributed: Any = importlib.import_module("distributed")
    cluster = distributed.LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0"
    )
    return distributed.Client(cluster), cluster


def _trivial_jobs(folder: Path, n: int) -> list[Job]:
    folder.mkdir(parents=True, exist_ok=True)
    jobs = []
    for i in range(n):
        path = folder / f"t{i:05d}.mtx"
        # an 8-cycle with one chord, a different chord per job: tiny and distinct
        edges = [[k, (k + 1) % 8] for k in range(8)] + [[i % 8, (i + 3) % 8]]
        accord.write_graph(accord.Graph.from_edges(8, np.array(edges)), path)
        jobs.append(
            Job(f"t{i:05d}", "maxclique", {"graph": str(path), "solver": "greedy", "threads": 1})
        )
    return jobs


def _job_seconds(db: Path) -> tuple[float, float]:
    """Mean stored wall and CPU seconds of a job."""
    rows = accord.batch.results(db)
    return (
        statistics.fmean(r["timings"]["total"] for r in rows),
        statistics.fmean(r["cpu_seconds"] for r in rows),
    )


def overhead(tmp: Path, n: int, reps: int) -> tuple[list[list[str]], dict[str, float]]:
    """Section 1: rows of the overhead table and the medians per engine (seconds per job)."""
    jobs = _trivial_jobs(tmp / "trivial", n)
    rows: list[list[str]] = []
    medians: dict[str, float] = {}
    client, cluster = _local_cluster(2)
    try:
        for engine in ("local pool, 2 processes", "Dask LocalCluster, 2 workers"):
            per_job, driver, cluster_cpu, skip = [], [], [], []
            job_wall = job_cpu = 0.0
            for rep in range(reps):
                db = tmp / f"overhead-{engine[:4]}-{rep}.sqlite"
                kw: dict[str, Any] = (
                    {"workers": 2} if engine.startswith("local") else {"client": client}
                )
                c0 = _cluster_cpu(client) if "client" in kw else 0.0
                d0 = time.process_time()
                r = accord.batch.run(jobs, db, progress=False, **kw)
                driver.append((time.process_time() - d0) / n)
                if "client" in kw:
                    cluster_cpu.append((_cluster_cpu(client) - c0) / n)
                if r.ran != n or r.failed:
                    raise accord.InternalError(f"overhead run: {r}")
                per_job.append(r.seconds / n)
                s = accord.batch.run(jobs, db, progress=False, **kw)
                if s.skipped != n:
                    raise accord.InternalError(f"overhead rerun skipped {s.skipped} of {n}")
                skip.append(s.seconds / n)
                job_wall, job_cpu = _job_seconds(db)
            medians[engine] = statistics.median(per_job)
            log(f"overhead, {engine}: {1e3 * medians[engine]:.2f} ms per job")
            rows.append(
                [
                    engine,
                    str(n),
                    f"{fmt_ms(medians[engine])} ({', '.join(fmt_ms(x) for x in per_job)})",
                    fmt_ms(statistics.median(driver)),
                    fmt_ms(statistics.median(cluster_cpu)) if cluster_cpu else "n/a",
                    f"{1e6 * job_wall:.0f} / {1e6 * job_cpu:.0f}",
                    fmt_ms(statistics.median(skip)),
                ]
            )
    finally:
        client.close()
        cluster.close()
    return rows, medians


def _correspondence_jobs(folder: Path, n: int) -> tuple[list[Job], dict[str, int]]:
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(0)
    jobs, planted = [], {}
    for i in range(n):
        q = rng.normal(size=4)
        w, x, y, z = q / np.linalg.norm(q)
        R = np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )
        P = rng.uniform(-1, 1, (20, 3))
        Q = P @ R.T + rng.uniform(-1, 1, 3)
        Q[14:] = rng.uniform(-2, 2, (6, 3))  # 6 outliers
        job_id = f"c{i:05d}"
        path = folder / f"{job_id}.txt"
        np.savetxt(path, np.hstack([P, Q]), fmt="%.9f")
        jobs.append(
            Job(
                job_id,
                "register_correspondences",
                {"correspondences": str(path), "noise_bound": 0.01, "threads": 1},
            )
        )
        planted[job_id] = 14
    return jobs, planted


def worker_kill(tmp: Path, n: int) -> list[tuple[str, str]]:
    """Section 2: key/value lines."""
    jobs, planted = _correspondence_jobs(tmp / "corr", n)
    db = tmp / "kill.sqlite"
    client, cluster = _local_cluster(2)
    pids = client.run(os.getpid)
    killed: list[tuple[str, int, float]] = []

    def count() -> int:
        if not db.exists():
            return 0
        con = sqlite3.connect(db, timeout=30)
        try:
            return int(con.execute("SELECT count(*) FROM results").fetchone()[0])
        except sqlite3.OperationalError:
            return 0
        finally:
            con.close()

    def kill() -> None:
        while not killed:
            time.sleep(0.05)
            done = count()
            if done >= n // 3:
                busy = [w for w, keys in client.processing().items() if keys and w in pids]
                if busy:
                    os.kill(pids[busy[0]], signal.SIGKILL)  # a worker of our own LocalCluster
                    killed.append((busy[0], done, time.time()))

    try:
        load = _load()
        t = threading.Thread(target=kill, daemon=True)
        t.start()
        d0, c0 = time.process_time(), _cluster_cpu(client)
        r = accord.batch.run(jobs, db, client=client, progress=False)
        driver = time.process_time() - d0
        cpu = _cluster_cpu(client) - c0  # the killed worker's CPU is lost with it
        t.join(timeout=5)
    finally:
        client.close()
        cluster.close()
    con = sqlite3.connect(db)
    total, distinct = con.execute("SELECT count(*), count(DISTINCT job_id) FROM results").fetchone()
    failed = con.execute("SELECT count(*) FROM results WHERE status != 'ok'").fetchone()[0]
    attempts = con.execute("SELECT max(attempts) FROM results").fetchone()[0]
    ids = {row[0] for row in con.execute("SELECT job_id FROM results")}
    con.close()
    rows = {row["job_id"]: row for row in accord.batch.results(db)}
    wrong = sum(rows[j]["metrics"].get("inliers") != k for j, k in planted.items() if j in rows)
    lost = len(set(planted) - ids)
    log(f"worker kill: {total} rows, {lost} lost, {total - distinct} duplicated, {failed} failed")
    if not killed:
        raise accord.InternalError("the batch ended before a worker could be killed")
    address, at, _ = killed[0]
    return [
        ("load average at start", load),
        ("jobs", f"{n:,} register_correspondences (20 correspondences each, 14 inliers)"),
        ("worker killed", f"`{address}` (SIGKILL) when {at:,} rows were stored"),
        ("wall-clock", f"{r.seconds:.1f} s ({1e3 * r.seconds / n:.2f} ms per job)"),
        ("CPU", f"driver {driver:.1f} s, scheduler + surviving workers {cpu:.1f} s"),
        ("rows stored", f"{total:,} ({distinct:,} distinct job ids)"),
        ("lost / duplicated / failed rows", f"{lost} / {total - distinct} / {failed}"),
        ("rows stored more than once (attempts > 1)", "none" if attempts == 1 else str(attempts)),
        ("jobs whose inliers differ from the planted 14", str(wrong)),
    ]


def scaling(
    tmp: Path, ratios: list[float], runs: int, reps: int
) -> tuple[list[list[str]], float, list[tuple[str, str]]]:
    """Section 3: table rows, the speed-up, and notes."""
    from .bunny_sweep import load_bunny, sweep_jobs

    bunny, eps = load_bunny(data_dir(None), 0)
    jobs, _, _ = sweep_jobs(
        bunny,
        eps,
        tmp / "bunny",
        ratios=ratios,
        runs=runs,
        solvers=accord.solvers(),
        time_limit=10.0,
        seed=0,
    )
    walls: dict[int, list[float]] = {}
    rows = []
    for workers in (1, 2):
        client, cluster = _local_cluster(workers)
        walls[workers] = []
        cpus, job_cpu = [], 0.0
        load = _load()
        try:
            for rep in range(reps):
                db = tmp / f"scale-{workers}-{rep}.sqlite"
                d0, c0 = time.process_time(), _cluster_cpu(client)
                r = accord.batch.run(jobs, db, client=client, progress=False)
                cpus.append(time.process_time() - d0 + _cluster_cpu(client) - c0)
                if r.ran != len(jobs) or r.failed:
                    raise accord.InternalError(f"scaling run: {r}")
                walls[workers].append(r.seconds)
                job_cpu = sum(row["cpu_seconds"] for row in accord.batch.results(db))
        finally:
            client.close()
            cluster.close()
        wall = statistics.median(walls[workers])
        cpu = statistics.median(cpus)
        log(f"scaling, {workers} worker(s): {wall:.1f} s")
        rows.append(
            [
                str(workers),
                str(len(jobs)),
                f"{wall:.1f} ({', '.join(f'{w:.1f}' for w in walls[workers])})",
                f"{cpu:.1f}",
                f"{job_cpu:.1f}",
                f"{cpu / wall:.2f}",
                f"{len(jobs) / wall:.2f}",
                f"{len(jobs) / wall / workers:.2f}",
                f"{len(jobs) / job_cpu:.2f}",
                load,
            ]
        )
    speedup = statistics.median(walls[1]) / statistics.median(walls[2])
    per_job_cpu = job_cpu / len(jobs)
    notes = [
        (
            "jobs",
            f"{len(jobs)} bunny-sweep graphs ({len(ratios)} outlier ratios x {runs} runs), "
            f"each job every solver of accord.solvers() in turn, one thread",
        ),
        ("mean CPU per job (the jobs' own)", f"{1e3 * per_job_cpu:.0f} ms"),
    ]
    return rows, speedup, notes


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; returns the exit code."""
    p = argparse.ArgumentParser(prog="python -m benchmarks.batch", description=__doc__)
    p.add_argument("--quick", action="store_true", help="fewer jobs (a smoke run)")
    p.add_argument("--out", default="-", help="markdown report ('-': stdout)")
    p.add_argument("--reps", type=int, default=3, help="repetitions of the timed runs")
    p.add_argument(
        "--sections",
        default="overhead,kill,scaling",
        help="comma-separated subset of overhead, kill, scaling (default: all)",
    )
    args = p.parse_args(argv)
    sections = set(args.sections.split(","))
    if not sections <= {"overhead", "kill", "scaling"} or args.reps < 1:
        p.error("--sections takes overhead, kill, scaling; --reps must be >= 1")
    try:
        import importlib

        importlib.import_module("distributed")
    except ImportError:
        print("benchmarks.batch: needs Dask: pip install 'accord[dask]'", file=sys.stderr)
        return 2
    try:
        data_dir(None)
    except DataMissingError as e:
        print(f"benchmarks.batch: {e}", file=sys.stderr)
        return 2
    command = shlex.join(["python", "-m", "benchmarks.batch", *(argv or sys.argv[1:])])
    header = machine_info(command)
    n_trivial, n_kill = (200, 1000) if args.quick else (1000, 10_000)
    ratios = [k / 100 for k in range(0, 99, 20 if args.quick else 10)]
    runs = 2 if args.quick else 6
    lines = ["## accord.batch: overhead, a worker kill at scale, scaling", ""]
    lines += [f"- {k}: {v}" for k, v in header]
    lines += [
        "- the machine is shared with other sessions (compiles, tests): wall-clock times are "
        "inflated unevenly; the load average is given per section",
        "",
    ]
    with tempfile.TemporaryDirectory(prefix="accord-bench-batch-") as d:
        tmp = Path(d)
        if "overhead" in sections:
            lines += _overhead_section(tmp, n_trivial, args.reps)
        if "kill" in sections:
            kill = worker_kill(tmp, n_kill)
            lines += [
                f"### 2. {n_kill:,} jobs, one worker killed mid-batch (2-worker LocalCluster)",
                "",
            ]
            lines += [f"- {k}: {v}" for k, v in kill]
            lines.append("")
        if "scaling" in sections:
            lines += _scaling_section(tmp, ratios, runs, args.reps)
    text = "\n".join(lines)
    if args.out == "-":
        print(text)
    else:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8")
        log(f"wrote {out}")
    return 0


def _overhead_section(tmp: Path, n_trivial: int, reps: int) -> list[str]:
    load = _load()
    rows, medians = overhead(tmp, n_trivial, reps)
    lines = [
        f"### 1. Overhead per job ({n_trivial:,} trivial jobs, median of {reps})",
        "",
        f"Load average at start: {load}. Targets: <= 20 ms per job on the local pool, "
        "<= 50 ms on a LocalCluster.",
        "",
        md_table(
            [
                "engine",
                "jobs",
                "ms per job (runs)",
                "driver CPU ms per job",
                "scheduler + workers CPU ms per job",
                "job's own wall / CPU µs",
                "ms per skipped job (rerun)",
            ],
            rows,
        ),
        "",
    ]
    for engine, target in (
        ("local pool, 2 processes", 0.020),
        ("Dask LocalCluster, 2 workers", 0.050),
    ):
        ok = "meets" if medians[engine] <= target else "MISSES"
        lines.append(
            f"- {engine}: {fmt_ms(medians[engine])} ms per job, {ok} the "
            f"{1e3 * target:.0f} ms target"
        )
    lines.append("")
    return lines


def _scaling_section(tmp: Path, ratios: list[float], runs: int, reps: int) -> list[str]:
    rows, speedup, notes = scaling(tmp, ratios, runs, reps)
    lines = ["### 3. Scaling: the bunny sweep on 1 and 2 LocalCluster workers", ""]
    lines += [f"- {k}: {v}" for k, v in notes]
    lines += [
        "",
        md_table(
            [
                "workers",
                "jobs",
                "wall s (runs)",
                "CPU s (driver + scheduler + workers)",
                "CPU s of the jobs",
                "CPU obtained (cores: CPU s / wall s)",
                "jobs/s",
                "jobs/s per worker",
                "jobs per CPU-second of a worker",
                "load average at start",
            ],
            rows,
        ),
        "",
        f"- speed-up 1 -> 2 workers: {speedup:.2f}x (target >= 1.8x on the 2-core machine: "
        f"{'met' if speedup >= 1.8 else 'MISSED'})",
        "- on a shared machine the speed-up is bounded by the CPU the workers obtain (column "
        "'CPU obtained'): two workers can only run twice as fast as one if they get twice the "
        "CPU; 'jobs per CPU-second of a worker' is the throughput to size a cluster by",
        "",
    ]
    return lines


if __name__ == "__main__":
    sys.exit(main())
