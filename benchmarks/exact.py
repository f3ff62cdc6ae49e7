"""Section 2: exact solving on DIMACS, SNAP and 3DMatch consistency graphs, against peers."""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass
from pathlib import Path

import accord

from . import datasets
from ._common import Runner, Summary, fmt_seconds, log, md_table


@dataclass(frozen=True)
class PeerSource:
    """Where quoted peer numbers come from, and what they include."""

    tag: str
    path: str
    date: str
    includes: str
    peers: tuple[str, ...]
    seconds: dict[str, tuple[float | None, ...]]


PEERS_2026_12_17 = PeerSource(
    tag="A",
    path="shared/notes/peers-2026-12-17.md",
    date="2026-12-17",
    includes="whole process including reading the graph, CPU s, 1 thread, median of 3",
    peers=("PMC", "MC-BRB", "LMC"),
    seconds={
        "gen200_p0.9_55": (1.15, 0.113, 0.453),
        "MANN_a27": (1.85, 0.194, 0.786),
        "hamming8-4": (0.0757, 0.124, 0.46),
        "keller4": (0.031, 0.0732, 0.421),
        "gen200_p0.9_44": (1.54, 2.1, 0.469),
        "p_hat500-3": (None, None, 12.7),
        "p_hat700-2": (7.08, 5.89, 1.14),
        "ego-Twitter": (1.03, 0.0905, 1.34),
        "soc-Slashdot0902": (0.797, 0.0563, 0.722),
        "cit-HepPh": (0.537, 0.0472, 0.712),
        "reg3dm-t025": (1.9, 0.87, 1.57),
        "reg3dm-t050": (6.41, 1.71, 4.69),
        "reg3dm-t100": (21.7, 10.9, 17.1),
    },
)
"""Peers measured on this machine on 2026-12-17 (None: over 60 s)."""

PEERS_NOTES_SECTION_3 = PeerSource(
    tag="B",
    path="shared/notes/maxclique-algorithms.md, section 3",
    date="date not recorded (already quoted in fd574d3, 2026-12-14)",
    includes="whole process including reading the graph, CPU s, median of 3, 60 s limit",
    peers=(
        "PMC t=1",
        "PMC t=2",
        "MC-BRB",
        "LMC",
        "Glasgow",
        "dOmega-LS",
        "dOmega-BS",
        "Cliquer",
        "cliquematch",
    ),
    seconds={
        "facebook_combined": (0.0533, 0.0667, 0.0111, 0.174, 0.174, 0.222, 0.103, 0.165, None),
        "wiki-Vote": (0.101, 0.113, 0.0362, 0.184, 0.165, 0.302, 0.243, 0.146, 0.664),
        "as-caida20071105": (0.0322, 0.0443, 0.0054, 0.159, 0.399, 0.0531, 0.055, 3.1, 0.137),
        "ca-CondMat-cc1": (0.0357, 0.0423, 0.0048, 0.163, 0.194, 0.0707, 0.0728, 1.46, 0.142),
        "cit-HepPh": (0.261, 0.274, 0.0285, 0.298, 1.15, 0.847, 0.812, 4.74, 0.395),
        "soc-Slashdot0902": (0.329, 0.346, 0.0364, 0.424, 2.91, 1.19, 1.39, 29.0, 9.78),
        "ego-Twitter": (0.504, 0.523, 0.0583, 0.605, 5.03, 1.88, 1.85, 24.3, None),
        "reg3dm-t025": (1.23, 1.51, 0.617, 0.893, 2.5, None, 5.92, 13.3, None),
        "reg3dm-t050": (5.26, 4.83, 1.3, 2.79, None, None, 11.5, None, None),
        "reg3dm-t100": (16.4, 15.2, 7.43, 10.9, None, None, 52.7, None, None),
        "C125.9": (0.049, 0.0691, 0.0395, 0.179, 0.0415, None, 1.69, 3.63, None),
        "brock200_2": (0.0193, 0.0304, 0.0471, 0.197, 0.0184, None, 0.543, 0.0088, 0.467),
        "brock200_4": (0.0911, 0.0936, 0.204, 0.21, 0.0493, None, None, 0.299, None),
        "keller4": (0.0178, 0.0343, 0.0613, 0.165, 0.0171, None, 2.26, 0.0517, 4.27),
        "p_hat300-1": (0.0117, 0.0229, 0.0159, 0.158, 0.0132, None, 0.133, 0.0047, 0.221),
        "p_hat300-2": (0.0359, 0.0478, 0.0851, 0.182, 0.0289, None, None, 0.149, None),
        "gen200_p0.9_55": (0.691, 0.45, 0.0699, 0.168, 0.178, None, None, 26.2, None),
        "gen200_p0.9_44": (0.906, 1.29, 1.34, 0.196, 1.78, None, None, None, None),
        "hamming8-4": (0.0505, 0.0632, 0.0929, 0.175, 0.052, None, 20.0, 0.0046, 39.2),
        "MANN_a27": (1.02, 1.22, 0.119, 0.315, 0.233, None, None, None, None),
        "p_hat300-3": (2.45, 2.46, 1.43, 0.321, 0.746, None, None, None, None),
        "brock400_4": (None, None, None, None, 51.0, None, None, None, None),
        "p_hat700-2": (5.17, 5.15, 4.61, 0.747, 1.7, None, None, None, None),
        "p_hat500-3": (None, None, None, 9.2, None, None, None, None, None),
    },
)
"""The earlier peer table (None: timeout or not run)."""

PEER_SOURCES = (PEERS_2026_12_17, PEERS_NOTES_SECTION_3)

TARGETS = {
    "reg3dm-t025": 0.15,
    "reg3dm-t050": 0.3,
    "reg3dm-t100": 1.0,
    "ego-Twitter": 0.06,
    "soc-Slashdot0902": 0.04,
    "gen200_p0.9_44": 0.2,
    "gen200_p0.9_55": 0.07,
    "MANN_a27": 0.12,
    "p_hat500-3": 9.0,
    "p_hat700-2": 0.75,
}
"""Target seconds for ``exact`` (one thread); other graphs: at most the best peer time."""

CONFIGS = (("exact", 1), ("exact", 2), ("mcq", 1), ("parra_bustos", 1))
"""(solver, threads) columns; solvers absent from ``accord.solvers()`` are left out."""

QUICK_GRAPHS = ("brock200_2", "facebook_combined", "reg3dm-t025")


def best_peer(name: str) -> tuple[float, str, PeerSource] | None:
    """The fastest quoted peer time on ``name``, with the peer's name and the source.

    Every peer of every source counts; None if no peer finished.
    """
    times = [
        (t, peer, src)
        for src in PEER_SOURCES
        for t, peer in zip(src.seconds.get(name, ()), src.peers)
        if t is not None
    ]
    return min(times, key=lambda x: x[0]) if times else None


def graph_list(data: Path, quick: bool) -> list[str]:
    """The graphs of the section, in table order."""
    if quick:
        return list(QUICK_GRAPHS)
    regs = [datasets.reg_name(t) for t in datasets.REG_TAUS]
    return datasets.dimacs_graphs(data) + datasets.sparse_graphs(data) + regs


def known_omega(data: Path) -> dict[str, int]:
    """ω of every benchmark graph that has a published or peer-proven value."""
    omega = dict(datasets.dimacs_optima(data))
    omega.update(datasets.sparse_omega(data))
    omega.update({datasets.reg_name(t): w for t, w in datasets.REG_OMEGA.items()})
    return omega


def cell(s: Summary) -> str:
    """``size ✓ seconds`` for a proven result, ``size (ub U) T/O`` for a timeout."""
    if s.error is not None:
        return f"error: {s.error}"
    if s.proven:
        return f"{s.size} ✓ {fmt_seconds(s.median)}"
    if s.any_timeout:
        return f"{s.size} (ub {s.upper_bound}) T/O"
    return f"{s.size} ✗ {fmt_seconds(s.median)}"


BASELINES = ("mcq", "parra_bustos")
"""The textbook exact solvers, run with ``baseline_limit`` (they are not the product)."""


def graph_file(data: Path, name: str) -> Path | None:
    """The file ``name`` is read from, or None for a graph built in memory (reg3dm)."""
    for path in (data / "dimacs" / f"{name}.clq", data / "sparse" / f"{name}.txt"):
        if path.is_file():
            return path
    return None


def read_and_solve_cpu(path: Path, runs: int, time_limit: float) -> float:
    """Median CPU seconds of ``read_graph`` + ``max_clique`` (exact, one thread) in process.

    CPU of every thread of this process over ``runs`` runs: what the peers' whole-process
    numbers compare with, less the interpreter's start-up.
    """
    times = []
    for _ in range(runs):
        start = time.process_time()
        g = accord.read_graph(path)
        accord.max_clique(g, solver="exact", threads=1, time_limit=time_limit)
        times.append(time.process_time() - start)
    return statistics.median(times)


def run(
    data: Path,
    runner: Runner,
    *,
    quick: bool,
    hard_limit: float,
    baseline_limit: float,
    graphs: list[str] | None = None,
) -> str:
    """Run the section and return its markdown (``graphs``: only these, in this order)."""
    available = set(accord.solvers())
    configs = [(s, t) for s, t in CONFIGS if s in available]
    missing = sorted({s for s, _ in CONFIGS if s not in available})
    graphs = graph_list(data, quick) if graphs is None else graphs
    omega = known_omega(data)
    runs = 1 if quick else 3
    log(f"section 2 (exact solving): {len(graphs)} graphs x {configs}, {runs} run(s)")
    hard = Runner(min(hard_limit, runner.time_limit), runner.long_run)
    baseline = Runner(min(baseline_limit, runner.time_limit), runner.long_run)
    rows = []
    reduced = []
    for name in graphs:
        g = datasets.load(data, name)
        cells = []
        head: Summary | None = None
        for solver, threads in configs:
            # The headline configuration gets the full limit; when it times out, the others
            # are run with the shorter limit so that the whole benchmark fits its budget.
            use = hard if head is not None and head.any_timeout else runner
            if use is runner and solver in BASELINES:
                use = baseline
            s = use.run(name, g, solver, threads=threads, runs=runs)
            if head is None:
                head = s
            elif use is hard:
                reduced.append(name)
            cells.append(cell(s))
        path = graph_file(data, name)
        if path is None:
            read_cell = "— (built in memory)"
        elif head is not None and head.proven:
            read_cell = fmt_seconds(read_and_solve_cpu(path, runs, runner.time_limit))
        else:
            read_cell = "— (not proven)"
        peer = best_peer(name)
        peer_cell = f"{fmt_seconds(peer[0])} {peer[1]} [{peer[2].tag}]" if peer else "none finished"
        target = TARGETS.get(name, peer[0] if peer else None)
        target_cell = "—" if target is None else f"≤ {fmt_seconds(target)}"
        if name not in TARGETS and target is not None:
            target_cell += " (best peer)"
        met = "—"
        if head is not None and target is not None:
            met = "yes" if head.proven and head.median <= target else "**no**"
        rows.append(
            [name, g.n, g.m, omega.get(name, "?"), *cells, read_cell, peer_cell, target_cell, met]
        )
    headers = [
        "graph",
        "n",
        "m",
        "ω (known)",
        *(
            f"{s} t={t}: solve, wall s" if s == "exact" else f"{s}: solve, wall s"
            for s, t in configs
        ),
        "exact t=1: read + solve, CPU s (in process)",
        "best peer, quoted: whole process, CPU s [source]",
        "target exact t=1 solve (s)",
        "met?",
    ]
    reduced_note = (
        f" On graphs where `exact` with one thread timed out ({', '.join(sorted(set(reduced)))}), "
        f"the other columns were run with a {hard.time_limit:g} s limit to keep the benchmark "
        "within its time budget."
        if reduced
        else ""
    )
    baselines = [s for s, _ in configs if s in BASELINES]
    if baselines:
        reduced_note += (
            f" The textbook baselines ({', '.join(f'`{s}`' for s in baselines)}) run with a "
            f"{baseline.time_limit:g} s limit (T/O in their columns means > "
            f"{baseline.time_limit:g} s) so that the benchmark fits in 20 minutes."
        )
    out = [
        "## 2. Exact solving",
        "",
        "What each column includes (measured in this run unless marked quoted): the solver "
        f"columns give the clique size, ✓ if proven optimal, then the median solve time in "
        f"seconds of {runs} run(s) (`result.seconds`: wall clock of `max_clique` alone, the graph "
        "already in memory; no reading, no process start-up), one run when a run exceeds "
        f"{runner.long_run:g} s; T/O = not proven within the limit ({runner.time_limit:g} s "
        "unless said otherwise; best size and proven upper bound shown); error = the solver "
        "refused the input (e.g. `ProblemTooLargeError`). *read + solve* is the median CPU time "
        "(all threads of this process) of `read_graph` on the file plus `max_clique(solver="
        '"exact", threads=1)`, in one process without the interpreter\'s start-up; graphs built '
        "in memory (reg3dm) have no file to read. *best peer, quoted* is not measured in this "
        "run: it is the fastest of every peer listed in the source, as published there (whole "
        "process, reading its own input format included, CPU seconds); compare it with *read + "
        "solve*."
        + reduced_note
        + (
            f" Not available in this build: {', '.join(f'`{s}`' for s in missing)}."
            if missing
            else ""
        ),
        "",
        "Sources of the quoted peer numbers: "
        + "; ".join(
            f"[{src.tag}] `{src.path}`, measured {src.date}: {src.includes}; peers: "
            + ", ".join(src.peers)
            for src in PEER_SOURCES
        )
        + ".",
        "",
        "reg3dm-tXXX: consistency graphs of the 5,678 3DMatch correspondences "
        "(`registration/3dmatch_mac_correspondences/corr_data.txt`), edge {i, j} iff "
        "| ‖x_i - x_j‖ - ‖y_i - y_j‖ | ≤ 2τ, τ = 0.025 / 0.05 / 0.10 m, built with numpy in "
        "256-row blocks. ω (known): DIMACS `OPTIMA.tsv`, SNAP `sparse/README.md`, reg3dm: "
        "proven by the peers. met? compares `exact` t=1 (proven, median solve) with the "
        "target.",
        "",
        md_table(headers, rows),
        "",
    ]
    return "\n".join(out)
