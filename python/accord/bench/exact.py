"""Section 2: exact solving on DIMACS, SNAP and 3DMatch consistency graphs, against peers."""

from __future__ import annotations

from pathlib import Path

import accord

from . import datasets
from ._common import Runner, Summary, fmt_seconds, log, md_table

PEER_COLUMNS = ("pmc-t1", "pmc-t2", "mc-brb", "lmc")

PEER_SECONDS: dict[str, tuple[float | None, ...]] = {
    "facebook_combined": (0.0533, 0.0667, 0.0111, 0.174),
    "wiki-Vote": (0.101, 0.113, 0.0362, 0.184),
    "as-caida20071105": (0.0322, 0.0443, 0.0054, 0.159),
    "ca-CondMat-cc1": (0.0357, 0.0423, 0.0048, 0.163),
    "cit-HepPh": (0.261, 0.274, 0.0285, 0.298),
    "soc-Slashdot0902": (0.329, 0.346, 0.0364, 0.424),
    "ego-Twitter": (0.504, 0.523, 0.0583, 0.605),
    "reg3dm-t025": (1.23, 1.51, 0.617, 0.893),
    "reg3dm-t050": (5.26, 4.83, 1.3, 2.79),
    "reg3dm-t100": (16.4, 15.2, 7.43, 10.9),
    "C125.9": (0.049, 0.0691, 0.0395, 0.179),
    "brock200_2": (0.0193, 0.0304, 0.0471, 0.197),
    "brock200_4": (0.0911, 0.0936, 0.204, 0.21),
    "keller4": (0.0178, 0.0343, 0.0613, 0.165),
    "p_hat300-1": (0.0117, 0.0229, 0.0159, 0.158),
    "p_hat300-2": (0.0359, 0.0478, 0.0851, 0.182),
    "gen200_p0.9_55": (0.691, 0.45, 0.0699, 0.168),
    "gen200_p0.9_44": (0.906, 1.29, 1.34, 0.196),
    "hamming8-4": (0.0505, 0.0632, 0.0929, 0.175),
    "MANN_a27": (1.02, 1.22, 0.119, 0.315),
    "C250.9": (None, None, None, None),
    "p_hat300-3": (2.45, 2.46, 1.43, 0.321),
    "gen400_p0.9_55": (None, None, None, None),
    "brock400_4": (None, None, None, None),
    "p_hat700-2": (5.17, 5.15, 4.61, 0.747),
    "p_hat500-3": (None, None, None, 9.2),
    "brock400_1": (None, None, None, None),
    "keller5": (None, None, None, None),
}
"""Median CPU seconds of PMC (1 and 2 threads), MC-BRB and LMC measured on this kind of machine
(60 s limit; None = timeout or not run), from ``shared/notes/maxclique-algorithms.md`` section 3."""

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


def best_peer(name: str) -> tuple[float, str] | None:
    """The fastest peer time on ``name`` and the peer's name, if any peer finished."""
    times = [(t, p) for t, p in zip(PEER_SECONDS.get(name, ()), PEER_COLUMNS) if t is not None]
    return min(times) if times else None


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


def run(
    data: Path, runner: Runner, *, quick: bool, hard_limit: float, baseline_limit: float
) -> str:
    """Run the section and return its markdown."""
    available = set(accord.solvers())
    configs = [(s, t) for s, t in CONFIGS if s in available]
    missing = sorted({s for s, _ in CONFIGS if s not in available})
    graphs = graph_list(data, quick)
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
        peer = best_peer(name)
        peer_cell = f"{fmt_seconds(peer[0])} ({peer[1]})" if peer else "T/O"
        target = TARGETS.get(name, peer[0] if peer else None)
        target_cell = "—" if target is None else f"≤ {fmt_seconds(target)}"
        if name not in TARGETS and target is not None:
            target_cell += " (best peer)"
        met = "—"
        if head is not None and target is not None:
            met = "yes" if head.proven and head.median <= target else "**no**"
        rows.append([name, g.n, g.m, omega.get(name, "?"), *cells, peer_cell, target_cell, met])
    headers = [
        "graph",
        "n",
        "m",
        "ω (known)",
        *(f"{s} t={t}" if s == "exact" else s for s, t in configs),
        "best peer (s)",
        "target exact t=1 (s)",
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
        f"Cells: clique size, ✓ if proven optimal, then the median solve time in seconds "
        f"(`result.seconds`, reading excluded) of {runs} run(s), one run when a run exceeds "
        f"{runner.long_run:g} s; T/O = not proven within the limit ({runner.time_limit:g} s "
        "unless said otherwise; best size and proven upper bound shown); error = the solver "
        "refused the input (e.g. `ProblemTooLargeError`)."
        + reduced_note
        + (
            f" Not available in this build: {', '.join(f'`{s}`' for s in missing)}."
            if missing
            else ""
        ),
        "reg3dm-tXXX: consistency graphs of the 5,678 3DMatch correspondences "
        "(`registration/3dmatch_mac_correspondences/corr_data.txt`), edge {i, j} iff "
        "| ‖x_i - x_j‖ - ‖y_i - y_j‖ | ≤ 2τ, τ = 0.025 / 0.05 / 0.10 m, built with numpy in "
        "256-row blocks. ω (known): DIMACS `OPTIMA.tsv`, SNAP `sparse/README.md`, reg3dm: "
        "proven by the peers. Best peer: fastest of PMC (1 and 2 threads), MC-BRB and LMC in "
        "`shared/notes/maxclique-algorithms.md` section 3 (CPU seconds, measured on this kind of "
        "machine but not in this run). met? compares `exact` t=1 (proven, median) with the "
        "target.",
        "",
        md_table(headers, rows),
        "",
    ]
    return "\n".join(out)
