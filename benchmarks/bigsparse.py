"""Section 4: a 1 M-vertex, 10 M-edge sparse graph: read, k-cores and greedy, time and memory."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import numpy.typing as npt

import accord

from ._common import fmt_seconds, log, md_table
from ._worker import run_child

FULL = (1_000_000, 10_000_000)
QUICK = (100_000, 1_000_000)
PLANTED = 30
TARGET_SECONDS = 10.0
SEED = 7


def random_edges(n: int, m: int, planted: int, seed: int) -> npt.NDArray[np.int64]:
    """About ``m`` distinct uniform random edges plus a clique on ``planted`` random vertices."""
    rng = np.random.default_rng(seed)
    clique = rng.choice(n, size=planted, replace=False)
    iu, ju = np.triu_indices(planted, 1)
    keys = [np.minimum(clique[iu], clique[ju]) * n + np.maximum(clique[iu], clique[ju])]
    need = m - len(iu)
    # Draw a few more than needed; duplicates and loops are rare (m ≪ n²/2) and dropped.
    u = rng.integers(0, n, size=need + need // 100 + 100)
    v = rng.integers(0, n, size=len(u))
    ok = u != v
    u, v = u[ok], v[ok]
    drawn = np.unique(np.minimum(u, v) * n + np.maximum(u, v))
    keys.append(rng.permutation(drawn)[:need])
    all_keys = np.unique(np.concatenate(keys))
    return np.stack([all_keys // n, all_keys % n], axis=1)


def run(*, quick: bool) -> str:
    """Run the section and return its markdown."""
    n, m = QUICK if quick else FULL
    log(f"section 4 (big sparse graph): generating n={n}, m≈{m}")
    with tempfile.TemporaryDirectory(prefix="accord-bench-") as tmp:
        path = Path(tmp) / "big.txt"
        g = accord.Graph.from_edges(n, random_edges(n, m, PLANTED, SEED))
        accord.write_graph(g, path)
        del g
        size_mb = os.path.getsize(path) / 2**20
        log(f"  wrote {path.name} ({size_mb:.0f} MiB); timing in a subprocess")
        res = run_child({"job": "big", "path": str(path), "threads": None}, timeout=600)
    total = res["read"] + res["cores"] + res["greedy_wall"]
    log(
        f"  read {res['read']:.2f} s, cores {res['cores']:.2f} s, greedy {res['greedy_wall']:.2f} s"
    )
    met = "yes" if total <= TARGET_SECONDS else "**no**"
    rows = [
        ["`read_graph` (edge list)", fmt_seconds(res["read"]), f"{size_mb:.0f} MiB file"],
        ["`core_numbers`", fmt_seconds(res["cores"]), f"max core {res['max_core']}"],
        [
            '`max_clique(solver="greedy")`',
            fmt_seconds(res["greedy_wall"]),
            f"size {res['greedy_size']} (planted {PLANTED}); solver's own "
            f"`result.seconds` {fmt_seconds(res['greedy_seconds'])}",
        ],
        [f"**total** (target ≤ {TARGET_SECONDS:g} s: {met})", f"**{fmt_seconds(total)}**", ""],
    ]
    out = [
        "## 4. Big sparse graph",
        "",
        f"n = {res['n']:,} vertices, m = {res['m']:,} edges: uniform random edges plus a "
        f"planted {PLANTED}-clique (seed {SEED}), written by `accord.write_graph` to a temporary "
        "edge-list file, then read, decomposed and solved in a fresh subprocess with all threads. "
        "Wall-clock seconds of each Python call, one run."
        + (" **Quick mode: scaled down from 1 M / 10 M.**" if quick else ""),
        f"Peak resident memory of that process (VmHWM): **{res['peak_mib']:.0f} MiB**.",
        "",
        md_table(["step", "seconds", "notes"], rows),
        "",
    ]
    return "\n".join(out)
