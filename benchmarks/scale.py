"""Section 3: solvers on random registration-like graphs of growing size, time and memory."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

import accord

from ._common import fmt_seconds, log, md_table
from ._worker import run_child

SIZES = ((1_000, 0.05), (5_000, 0.02), (20_000, 0.01), (50_000, 0.005))
"""(n, density of the non-planted pairs): m ≈ density n²/2 stays under ~10 M."""

QUICK_SIZES = ((1_000, 0.05), (2_000, 0.03))
SEED = 20240


def planted_size(n: int) -> int:
    """The planted clique: 5 % of n, at most 200 vertices."""
    return min(round(0.05 * n), 200)


def run(*, quick: bool, time_limit: float) -> str:
    """Run the section and return its markdown."""
    solvers = accord.solvers()
    sizes = QUICK_SIZES if quick else SIZES
    log(f"section 3 (scale): n = {[n for n, _ in sizes]} x {solvers}, one subprocess per run")
    rows = []
    skipped: dict[str, str] = {}
    last: dict[str, tuple[float, int]] = {}
    with tempfile.TemporaryDirectory(prefix="accord-bench-") as tmp:
        for n, density in sizes:
            k = planted_size(n)
            g, planted = accord.random_consistency_graph(
                n, inlier_ratio=k / n, density=density, seed=SEED + n
            )
            path = Path(tmp) / f"scale-{n}.npy"
            np.save(path, g.edges().astype(np.int32))
            m = g.m
            del g
            log(f"  n={n}: m={m}, planted clique {k}")
            for solver in solvers:
                if solver in skipped:
                    rows.append([n, m, k, solver, "skipped", "", "", ""])
                    continue
                prev = last.get(solver)
                if prev is not None:
                    predicted = prev[0] * m / prev[1]
                    if predicted > time_limit / 2:
                        skipped[solver] = (
                            f"predicted {fmt_seconds(predicted)} s at n={n} "
                            f"(time x m growth from the previous size)"
                        )
                        rows.append([n, m, k, solver, "skipped", "", "", ""])
                        continue
                try:
                    res = run_child(
                        {
                            "job": "solve",
                            "edges": str(path),
                            "n": n,
                            "solver": solver,
                            "threads": None,
                            "time_limit": time_limit,
                            "want_vertices": True,
                        },
                        timeout=time_limit * 3 + 60,
                    )
                except RuntimeError as e:
                    error = str(e).strip().splitlines()[-1][:120]
                    log(f"  n={n}: {solver}: failed: {error}")
                    skipped[solver] = f"failed at n={n}: {error}"
                    rows.append([n, m, k, solver, "error", "", "", ""])
                    continue
                found = set(planted.tolist()) <= set(res["vertices"])
                last[solver] = (res["seconds"], m)
                if res["timed_out"]:
                    skipped[solver] = f"timed out ({time_limit:g} s) at n={n}"
                status = "T/O" if res["timed_out"] else ("✓" if res["optimal"] else "")
                log(
                    f"  n={n}: {solver}: size {res['size']} {status} "
                    f"{fmt_seconds(res['seconds'])} s, peak {res['peak_mib']:.0f} MiB"
                )
                solve_mib = res["solve_mib"]
                rows.append(
                    [
                        n,
                        m,
                        k,
                        solver,
                        f"{res['size']} {status}".strip(),
                        "yes" if found else "no",
                        fmt_seconds(res["seconds"]) + (" (T/O)" if res["timed_out"] else ""),
                        f"{res['peak_mib']:.0f}"
                        + ("" if solve_mib is None else f" (+{max(solve_mib, 0):.1f})"),
                    ]
                )
    notes = "".join(f"\n- `{s}`: skipped at larger n — {why}." for s, why in skipped.items())
    out = [
        "## 3. Scale: random registration-like graphs",
        "",
        "`accord.random_consistency_graph(n, inlier_ratio=k/n, density=p)`: a planted clique of "
        "k = min(5 % of n, 200) inliers, every other pair an edge with probability p "
        f"(seed {SEED}+n). Each run is a fresh subprocess (`python -m benchmarks._worker`), "
        "so the peak memory is that solver's: the process peak RSS (VmHWM) in MiB, and in "
        "brackets the growth during the solve alone (VmHWM reset after building the graph). "
        f"All threads (default `threads`), {time_limit:g} s limit, one run per cell. "
        "A solver is skipped at the next size when it timed out, or when its time scaled by "
        f"the growth of m would exceed {time_limit / 2:g} s." + notes,
        "",
        md_table(
            ["n", "m", "planted k", "solver", "size", "planted found?", "time (s)", "peak MiB"],
            rows,
        ),
        "",
    ]
    return "\n".join(out)
