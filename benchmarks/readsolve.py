"""Read + exact solve in one process, one thread: the front-door table for sparse graphs.

For each graph, ``--runs`` times: :func:`accord.read_graph` then the exact solver with one
thread, timed by the process CPU clock (user + sys of every thread, so a parallel reader's
helpers count). Medians are reported for reading, solving and both. The reader's pool is
limited to one thread when ``RAYON_NUM_THREADS=1`` is set (as the command below does).

The peers' column is quoted, not measured in this run: the fastest of every peer in the
sources of :data:`benchmarks.exact.PEER_SOURCES` (whole processes, start-up and reading their
own input included, CPU seconds), with its source and date. accord's rows here exclude
interpreter start-up (see the start-up section for whole ``accord`` processes).

Run ``RAYON_NUM_THREADS=1 python -m benchmarks.readsolve [--runs 5] [--out FILE]``.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

import accord

from ._common import (
    data_dir,
    log,
    machine_info,
    md_table,
    require,
    runs_report_main,
)
from .exact import PEER_SOURCES, best_peer

__all__ = ["main"]

#: (graph, file under the data folder)
GRAPHS = [
    ("ego-Twitter", "sparse/ego-Twitter.txt"),
    ("soc-Slashdot0902", "sparse/soc-Slashdot0902.txt"),
    ("cit-HepPh", "sparse/cit-HepPh.txt"),
    ("gen200_p0.9_44", "dimacs/gen200_p0.9_44.clq"),
    ("keller4", "dimacs/keller4.clq"),
]

#: accord's read + solve CPU s at ef3c978 (the same notes), for the before/after comparison.
BEFORE = {"ego-Twitter": 0.201, "soc-Slashdot0902": 0.132, "cit-HepPh": 0.117}


def _one(path: Path) -> tuple[float, float, int, bool]:
    t0 = time.process_time()
    g = accord.read_graph(path)
    t1 = time.process_time()
    r = accord.max_clique(g, "exact", threads=1)
    t2 = time.process_time()
    return t1 - t0, t2 - t1, r.size, r.optimal


def run(runs: int, data: str | None) -> str:
    """Measure every graph and return the markdown report."""
    root = data_dir(data)
    rows = []
    for name, rel in GRAPHS:
        peer = best_peer(name)
        if peer is None:
            raise ValueError(f"no quoted peer time for {name}")
        peer_cpu = peer[0]
        path = require(root / rel)
        _one(path)  # warm-up: page cache
        reads, solves, totals = [], [], []
        for _ in range(runs):
            rd, sv, size, optimal = _one(path)
            reads.append(rd)
            solves.append(sv)
            totals.append(rd + sv)
        total = statistics.median(totals)
        log(f"{name}: read + solve {total:.4f} s CPU")
        before = BEFORE.get(name)
        rows.append(
            [
                name,
                f"{size}{'' if optimal else ' (not proven)'}",
                f"{statistics.median(reads):.4f}",
                f"{statistics.median(solves):.4f}",
                f"{total:.4f}",
                "" if before is None else f"{before:.3f}",
                f"{peer_cpu:.4f} {peer[1]} [{peer[2].tag}]",
                "✓" if total <= peer_cpu else "✗",
            ]
        )
    threads = os.environ.get("RAYON_NUM_THREADS", "all cores")
    command = f"RAYON_NUM_THREADS={threads} python -m benchmarks.readsolve --runs {runs}"
    headers = [
        "graph",
        "ω",
        "read, CPU s (this run)",
        "exact solve, 1 thread, CPU s (this run)",
        "read + solve, CPU s (this run, in process)",
        "accord at ef3c978, read + solve (quoted)",
        "best peer, quoted: whole process incl. reading, CPU s [source]",
        "at or below the peer",
    ]
    lines = [
        "# Read + solve in process: accord against the best peer's whole process",
        "",
        *(f"- {k}: {v}" for k, v in machine_info(command)),
        f"- reader threads (RAYON_NUM_THREADS): {threads}",
        "",
        f"Medians of {runs} runs after one warm-up. accord's columns exclude interpreter",
        "start-up; the peers' include their start-up and reading of their own input format",
        "(MC-BRB a binary one). The quoted columns were not measured in this run: the best",
        "peer is the fastest of every peer of every source below.",
        "",
        md_table(headers, rows),
        "",
        "Sources of the quoted peer numbers: "
        + "; ".join(
            f"[{src.tag}] `{src.path}`, measured {src.date}: {src.includes}; peers: "
            + ", ".join(src.peers)
            for src in PEER_SOURCES
        )
        + ". The accord column at ef3c978 is quoted from [A].",
    ]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Command line: ``python -m benchmarks.readsolve``."""
    return runs_report_main("readsolve", __doc__, 5, run, argv)


if __name__ == "__main__":
    sys.exit(main())
