"""Child process of the scale and big-graph sections, so each run's peak memory is its own.

Invoked as ``python -m benchmarks._worker JSON``; prints one JSON object on stdout.
"""

from __future__ import annotations

import gc
import json
import subprocess
import sys
import time
from typing import Any

__all__ = ["run_child"]


def _status_kib(key: str) -> int | None:
    """A ``VmRSS``/``VmHWM`` line of /proc/self/status in KiB (None off Linux)."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def _reset_peak() -> bool:
    """Reset VmHWM to the current RSS (Linux ≥ 4.0: write 5 to clear_refs)."""
    try:
        with open("/proc/self/clear_refs", "w", encoding="ascii") as f:
            f.write("5")
    except OSError:
        return False
    return True


def _peak_mib(*kib: int | None) -> float:
    """The process's peak RSS in MiB: the largest VmHWM seen, else ru_maxrss."""
    seen = [k for k in kib if k is not None]
    if seen:
        return max(seen) / 1024
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _solve(args: dict[str, Any]) -> dict[str, Any]:
    import numpy as np

    import accord

    edges = np.load(args["edges"])
    g = accord.Graph.from_edges(args["n"], edges)
    del edges
    gc.collect()
    base = _status_kib("VmRSS")
    load_peak = _status_kib("VmHWM")
    reset = _reset_peak()
    r = accord.max_clique(
        g, solver=args["solver"], time_limit=args["time_limit"], threads=args["threads"]
    )
    peak = _status_kib("VmHWM")
    return {
        "size": r.size,
        "optimal": r.optimal,
        "timed_out": r.timed_out,
        "seconds": r.seconds,
        "vertices": r.vertices.tolist() if args.get("want_vertices") else None,
        "solve_mib": (peak - base) / 1024 if reset and peak and base else None,
        "peak_mib": _peak_mib(load_peak, peak),
    }


def _big(args: dict[str, Any]) -> dict[str, Any]:
    import accord

    t0 = time.perf_counter()
    g = accord.read_graph(args["path"])
    t1 = time.perf_counter()
    cores = accord.core_numbers(g)
    t2 = time.perf_counter()
    r = accord.max_clique(g, solver="greedy", threads=args["threads"])
    t3 = time.perf_counter()
    return {
        "n": g.n,
        "m": g.m,
        "read": t1 - t0,
        "cores": t2 - t1,
        "max_core": int(cores.max()) if len(cores) else 0,
        "greedy_wall": t3 - t2,
        "greedy_seconds": r.seconds,
        "greedy_size": r.size,
        "peak_mib": _peak_mib(_status_kib("VmHWM")),
    }


def _consistency(args: dict[str, Any]) -> dict[str, Any]:
    """Build the consistency graph of ``n`` synthetic associations (5 % inliers)."""
    import numpy as np

    import accord

    rng = np.random.default_rng(args.get("seed", 0))
    n = args["n"]
    src = rng.uniform(0.0, 3.0, (n, 3))
    R, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    R *= np.sign(np.linalg.det(R))
    dst = rng.uniform(0.0, 3.0, (n, 3))
    k = n // 20
    dst[:k] = src[:k] @ R.T + rng.normal(scale=0.005, size=(k, 3))
    gc.collect()
    base = _status_kib("VmRSS")
    reset = _reset_peak()
    times = []
    m = 0
    for _ in range(args.get("runs", 3)):
        t0 = time.perf_counter()
        g = accord.consistency_graph(src, dst, args["noise_bound"], threads=args["threads"])
        times.append(time.perf_counter() - t0)
        m = g.m
        del g
    peak = _status_kib("VmHWM")
    times.sort()
    return {
        "n": n,
        "m": m,
        "seconds": times[len(times) // 2],
        "build_mib": (peak - base) / 1024 if reset and peak and base else None,
        "peak_mib": _peak_mib(peak),
    }


def main() -> None:
    """Run the job given as a JSON argument and print its JSON result."""
    args = json.loads(sys.argv[1])
    job = {"solve": _solve, "big": _big, "consistency": _consistency}[args["job"]]
    print(json.dumps(job(args)))


def run_child(args: dict[str, Any], timeout: float) -> dict[str, Any]:
    """Run a job in a fresh interpreter and return its JSON result.

    The child reports ``peak_mib``, its own peak resident memory (VmHWM): a fresh process per
    job makes it that job's peak, not the benchmark's.

    Raises
    ------
    RuntimeError
        If the child fails or exceeds ``timeout`` seconds (it is killed).
    """
    proc = subprocess.Popen(
        [sys.executable, "-m", "benchmarks._worker", json.dumps(args)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        raise RuntimeError(f"child {args['job']} exceeded {timeout:g} s and was killed") from None
    if proc.returncode != 0:
        raise RuntimeError(f"child {args['job']} failed ({proc.returncode}): {err.strip()[-500:]}")
    result: dict[str, Any] = json.loads(out)
    return result


if __name__ == "__main__":
    main()
