"""Section 1: the DIMACS comparison of Table I of the CLIPPER+ paper.

Fathian & Summers, "CLIPPER+: A Fast Maximal Clique Algorithm for Robust Global
Registration", IEEE RA-L 2024.
"""

from __future__ import annotations

import statistics
from pathlib import Path

import accord

from . import datasets
from ._common import Runner, fmt_ms, log, md_table

GRAPHS = (
    "C125.9",
    "C250.9",
    "brock200_2",
    "brock200_4",
    "gen200_p0.9_44",
    "gen200_p0.9_55",
    "keller4",
    "p_hat300-1",
    "p_hat300-2",
)
QUICK_GRAPHS = ("C125.9", "keller4")

SOLVERS = (
    "pelillo",
    "ding",
    "belachew_gillis",
    "clipper",
    "greedy",
    "relax",
    "clipperplus",
    "exact",
)

PAPER_CLIPPERPLUS_SIZE = dict(zip(GRAPHS, (34, 42, 10, 16, 39, 55, 9, 8, 25)))
"""ω̂ of CLIPPER+ in Table I of the paper (Fathian & Summers 2024), r x ω_gt."""

PAPER_CLIPPERPLUS_MS = dict(zip(GRAPHS, (1.6, 8.7, 3.8, 3.6, 6.4, 3.7, 5.8, 10.7, 10.1)))
"""CLIPPER+ run times (ms) in Table I of the paper (Intel Core i9, C++ through MATLAB MEX)."""

CLIPPERP_MS = dict(zip(GRAPHS, (8.8, 35.6, 19.6, 18.9, 24.6, 19.7, 24.8, 28.6, 53.2)))
"""The reference C++ CLIPPER+ (``ariarobotics/clipperp`` a524943, one thread): CPU ms of the
whole process, reading its input included, median of 3, quoted from
``shared/notes/peers-2026-12-17.md`` (measured 2026-12-17 on the 2-core machine)."""

CLIPPERP_HEADING = "clipperp C++, quoted 2026-12-17 (whole process incl. reading, CPU ms)"
"""Column heading of the quoted reference times (not measured in the run)."""


def run(data: Path, runner: Runner, *, quick: bool) -> str:
    """Run the section and return its markdown."""
    optima = datasets.dimacs_optima(data)
    available = set(accord.solvers())
    solvers = [s for s in SOLVERS if s in available]
    missing = [s for s in SOLVERS if s not in available]
    graphs = QUICK_GRAPHS if quick else GRAPHS
    runs = 1 if quick else 5
    log(f"section 1 (CLIPPER+ Table I): {len(graphs)} graphs x {solvers}, {runs} run(s)")
    results = {}
    sizes = {}
    for name in graphs:
        g = datasets.load(data, name)
        sizes[name] = (g.n, g.m)
        for solver in solvers:
            results[name, solver] = runner.run(name, g, solver, threads=1, runs=runs)

    def cell_size(name: str, solver: str) -> str:
        s = results[name, solver]
        r = s.size / optima[name]
        mark = " (T/O)" if s.any_timeout else ""
        return f"{s.size} ({r:.2f}){mark}"

    def cell_time(name: str, solver: str) -> str:
        s = results[name, solver]
        return f"T/O {fmt_ms(s.median)}" if s.any_timeout else fmt_ms(s.median)

    size_rows = []
    time_rows = []
    for name in graphs:
        n, m = sizes[name]
        sparsity = 1 - m / (n * (n - 1) / 2)
        paper = PAPER_CLIPPERPLUS_SIZE[name]
        size_rows.append(
            [name, n, f"{sparsity:.2f}", optima[name]]
            + [cell_size(name, s) for s in solvers]
            + [f"{paper} ({paper / optima[name]:.2f})"]
        )
        time_rows.append(
            [name]
            + [cell_time(name, s) for s in solvers]
            + [PAPER_CLIPPERPLUS_MS[name], CLIPPERP_MS[name]]
        )
    mean_r = [
        f"**{statistics.mean(results[g, s].size / optima[g] for g in graphs):.3f}**"
        for s in solvers
    ]
    paper_r = statistics.mean(PAPER_CLIPPERPLUS_SIZE[g] / optima[g] for g in graphs)
    size_rows.append(["**mean r**", "", "", "", *mean_r, f"**{paper_r:.3f}**"])
    total_ms = [f"**{fmt_ms(sum(results[g, s].median for g in graphs))}**" for s in solvers]
    paper_total = sum(PAPER_CLIPPERPLUS_MS[g] for g in graphs)
    clipperp_total = sum(CLIPPERP_MS[g] for g in graphs)
    time_rows.append(
        ["**total**", *total_ms, f"**{paper_total:.1f}**", f"**{clipperp_total:.1f}**"]
    )

    out = [
        "## 1. CLIPPER+ Table I: DIMACS accuracy and time",
        "",
        f"Solvers run: {', '.join(f'`{s}`' for s in solvers)}."
        + (
            f" **Not available in this build** (not listed by `accord.solvers()`): "
            f"{', '.join(f'`{s}`' for s in missing)}."
            if missing
            else " All eight solvers of the comparison are available."
        ),
        f"Each solver single-threaded (`threads=1`), median of {runs} run(s) "
        f"(one run when a run exceeds {runner.long_run:g} s or times out), "
        f"time limit {runner.time_limit:g} s per run; (T/O) = stopped by the time limit, "
        "best clique so far reported. "
        "r = ω̂/ω with ω from `dimacs/OPTIMA.tsv`; s = sparsity 1 - m/(n(n-1)/2) as in the paper. "
        "The last column is the paper's CLIPPER+ result (Table I).",
        "",
        "### Clique size ω̂ (ratio r)",
        "",
        md_table(
            ["graph", "n", "s", "ω", *solvers, "paper CLIPPER+"],
            size_rows,
        ),
        "",
        "### Median solve time (ms, `result.seconds`)",
        "",
        md_table(
            ["graph", *solvers, "paper CLIPPER+, quoted (i9, MEX)", CLIPPERP_HEADING],
            time_rows,
        ),
        "",
        "The last two columns are quoted, not measured in this run: the paper's times are from "
        "a different machine (Intel Core i9) and include the MATLAB MEX call; the reference C++ "
        "CLIPPER+ (`ariarobotics/clipperp` a524943, one thread) is quoted from "
        "`shared/notes/peers-2026-12-17.md`, measured 2026-12-17 on the 2-core machine as the "
        "CPU time of its whole process, reading its input included, while the accord columns "
        "are the solve alone (`result.seconds`, wall clock, the graph already in memory). "
        "Compare the accord columns with each other, which were measured in the same run.",
        "",
    ]
    return "\n".join(out)
