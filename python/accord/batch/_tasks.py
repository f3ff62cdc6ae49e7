"""What a worker runs: one job through the public API, caught and timed, as a result record.

Runs in the worker process (a process-pool child or a Dask worker); it imports accord there,
never Dask itself unless the worker is a Dask worker.
"""

from __future__ import annotations

import os
import socket
import sys
import time
import traceback
from typing import Any

from ._job import Job

__all__ = ["execute", "run_task"]

Outcome = tuple[dict[str, Any], dict[str, Any], dict[str, float]]
"""(result, metrics, timings) of a task."""


def _worker_name() -> str:
    if "distributed" in sys.modules:  # a Dask worker has imported it already
        try:
            from distributed import get_worker

            return str(get_worker().address)
        except ValueError:  # not inside a Dask task
            pass
    return f"pid {os.getpid()}"


def execute(job: Job, input_hash: str) -> dict[str, Any]:
    """Run ``job``; return its record for the store, with the error text if it raised.

    Every exception of the task (bad input, a solver error, a bug) becomes a failed record so
    that the batch goes on; only the death of the process itself escapes (the engine handles it).
    """
    from .. import __version__

    started = time.time()
    wall, cpu = time.perf_counter(), time.process_time()
    record: dict[str, Any] = {
        "job_id": job.id,
        "task": job.task,
        "input_hash": input_hash,
        "params": job.params,
        "worker": _worker_name(),
        "host": socket.gethostname(),
        "pid": os.getpid(),
        "accord_version": __version__,
        "started": started,
    }
    try:
        result, metrics, timings = run_task(job)
        record.update(status="ok", result=result, metrics=metrics, error=None)
    except Exception as e:  # recorded, not raised: one bad job must not stop the batch
        tb = traceback.extract_tb(e.__traceback__)
        where = f" (at {tb[-1].filename}:{tb[-1].lineno})" if tb else ""
        message = " ".join(str(e).split())
        record.update(
            status="failed",
            result=None,
            metrics={},
            error=f"{type(e).__name__}: {message}{where}",
        )
        timings = {}
    timings["total"] = time.perf_counter() - wall
    record.update(
        timings=timings,
        cpu_seconds=time.process_time() - cpu,
        finished=time.time(),
    )
    return record


def run_task(job: Job) -> Outcome:
    """Run the API call of ``job``; return (result, metrics, timings)."""
    if job.task == "register":
        return _register(job.params)
    if job.task == "register_correspondences":
        return _register_correspondences(job.params)
    if job.task == "maxclique":
        return _maxclique(job.params)
    if job.task == "match":
        return _match(job.params)
    raise AssertionError(f"unhandled task {job.task}")  # Job validates the name


def _registration(r: Any, p: dict[str, Any]) -> Outcome:
    import accord

    result = r.to_dict()
    result["clique"]["vertices"] = r.clique.vertices.tolist()
    metrics: dict[str, Any] = {
        "correspondences": len(r.correspondences),
        "inliers": len(r.inliers),
        "clique_size": r.clique.size,
        "clique_optimal": r.clique.optimal,
        "graph_edges": r.graph_edges,
    }
    for name in ("accepted", "confidence", "reason"):  # present in newer versions
        if hasattr(r, name):
            metrics[name] = getattr(r, name)
    if "ground_truth" in p:
        import numpy as np

        T_gt = np.asarray(p["ground_truth"])
        metrics["rotation_error_deg"] = accord.rotation_error_deg(r.T_target_source, T_gt)
        metrics["translation_error"] = accord.translation_error(r.T_target_source, T_gt)
    timings = {k: float(v) for k, v in r.timings.items() if k != "total"}
    return result, metrics, timings


_REG_COMMON = ("min_distance", "solver", "time_limit", "refine", "threads")


def _register(p: dict[str, Any]) -> Outcome:
    import accord

    keys = (
        *_REG_COMMON,
        *("voxel", "noise_bound", "k", "mutual", "ratio", "normal_neighbors"),
        *("feature_neighbors", "icp"),
    )
    kw = {k: p[k] for k in keys if k in p}
    if "viewpoint" in p:
        kw["viewpoint"] = tuple(p["viewpoint"])
    r = accord.register(p["source"], p["target"], **kw)
    return _registration(r, p)


def _register_correspondences(p: dict[str, Any]) -> Outcome:
    import accord
    from accord.registration import load_correspondences

    t0 = time.perf_counter()
    data = load_correspondences(p["correspondences"])
    read = time.perf_counter() - t0
    kw = {k: p[k] for k in _REG_COMMON if k in p}
    r = accord.register_correspondences(data[:, :3], data[:, 3:], p["noise_bound"], **kw)
    result, metrics, timings = _registration(r, p)
    return result, metrics, {"read": read, **timings}


def _maxclique(p: dict[str, Any]) -> Outcome:
    import accord

    t0 = time.perf_counter()
    g = accord.read_graph(p["graph"], format=p.get("format"))
    timings: dict[str, float] = {"read": time.perf_counter() - t0}
    solver = p.get("solver", "exact")
    names = [solver] if isinstance(solver, str) else solver
    cliques: list[dict[str, Any]] = []
    metrics: dict[str, Any] = {"n": g.n, "m": g.m}
    for name in names:
        cpu = time.process_time()
        r = accord.max_clique(
            g,
            name,
            time_limit=p.get("time_limit"),
            threads=p.get("threads"),
            **p.get("settings", {}),
        )
        cpu = time.process_time() - cpu
        if not accord.is_clique(g, r.vertices):
            raise accord.InternalError(f"{name} returned a non-clique")
        cliques.append(r.to_dict())
        # one solver: plain metric names; several: prefixed by the solver
        prefix = "" if isinstance(solver, str) else f"{name}."
        metrics.update(
            {
                f"{prefix}size": r.size,
                f"{prefix}optimal": r.optimal,
                f"{prefix}upper_bound": r.upper_bound,
                f"{prefix}timed_out": r.timed_out,
            }
        )
        timings[name] = r.seconds
        timings[f"{name}.cpu"] = cpu
    return {"n": g.n, "m": g.m, "cliques": cliques}, metrics, timings


def _match(p: dict[str, Any]) -> Outcome:
    import accord.matching as M

    method = p.get("method", "rrwm")
    sigma = p.get("sigma", 2500.0)
    settings = dict(p.get("settings", {}))
    joint = method in ("joint", "joint-match")
    t0 = time.perf_counter()
    dims = (2, 3) if joint else (2,)
    p1 = M.load_points(p["points1"], dims=dims)
    p2 = M.load_points(p["points2"], dims=dims)
    timings: dict[str, float] = {"read": time.perf_counter() - t0}
    if joint:
        if p.get("two_opt"):
            raise _bad_match("two_opt: the joint methods polish by default (refine=true)")
        fn = M.joint if method == "joint" else M.joint_match
        jr = fn(p1, p2, sigma=sigma, **settings)
        result = jr.to_dict()
        assignment, objective = jr.assignment, jr.objective
        timings["solve"] = jr.seconds
    else:
        for key, value in settings.items():
            if isinstance(value, (bool, str)):
                raise _bad_match(f"settings.{key}: matching settings are numbers")
        t0 = time.perf_counter()
        K = M.delaunay_affinity(p1, p2, sigma=sigma, factorized=method.startswith("fgm"))
        timings["affinity"] = time.perf_counter() - t0
        r = M.solve(K, K.n1, K.n2, method, **settings)
        timings["solve"] = r.seconds
        result = r.to_dict()
        assignment, objective = r.assignment, r.objective
        if p.get("two_opt"):
            t0 = time.perf_counter()
            assignment = M.two_opt(K, r.assignment)
            timings["two_opt"] = time.perf_counter() - t0
            objective = K.objective(assignment)
            result.update(
                method_assignment=result["assignment"],
                method_objective=result["objective"],
                assignment=assignment.tolist(),
                objective=objective,
            )
    metrics: dict[str, Any] = {"n1": len(p1), "n2": len(p2), "objective": float(objective)}
    if "truth" in p:
        import numpy as np

        metrics["accuracy"] = M.accuracy(assignment, np.asarray(p["truth"]))
    return result, metrics, timings


def _bad_match(message: str) -> Exception:
    """A :class:`accord.MatchingInputError` (bad match settings) with ``message``."""
    from ..errors import MatchingInputError

    return MatchingInputError(message)
