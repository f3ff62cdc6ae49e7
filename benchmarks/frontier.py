"""The exact solver at the frontier (issue 18): hard DIMACS graphs, old vs new settings.

``python -m benchmarks.frontier [--out bench-results/frontier.md]`` runs ``exact`` with the
local-search path off (``local_search=False``: the solver before issue 18) and on (the
defaults), one thread, in the same process and run, and the defaults with two threads; it
reports CPU seconds (user + sys of the whole process, all threads) and wall seconds, medians
of ``--runs`` runs (one run when a run exceeds ``--long-run`` seconds or times out), the load
average before every measurement, the issue's targets and, in separate columns, the
published CliSAT and MoMC times quoted from the issue text. ``--regression`` adds the other
graphs of the exact table (DIMACS, SNAP, 3DMatch consistency graphs) for the ≤ 5 % check.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import accord

from . import datasets
from ._common import DataMissingError, data_dir, fmt_seconds, log, machine_info, md_table

FRONTIER = (
    "gen400_p0.9_55",
    "keller5",
    "brock400_4",
    "C250.9",
    "brock400_1",
    "p_hat500-3",
    "p_hat700-2",
    "gen200_p0.9_44",
    "MANN_a27",
    "sanr200_0.9",
)
"""The graphs of issue 18, in its order."""

TARGETS = {
    "gen400_p0.9_55": 1.0,
    "keller5": 60.0,
    "brock400_4": 20.0,
    "C250.9": 150.0,
    "brock400_1": 150.0,
    "p_hat500-3": 8.0,
}
"""Issue 18's targets: one thread, CPU seconds on this machine."""

QUOTED_SOURCE = (
    "CliSAT appendix Table 1 (`psanse/CliSAT`, `bin/CliSAT_appendix.pdf`; San Segundo, Furini, "
    "Álvarez & Pardalos, EJOR 307(3), 2023), as quoted in issue 18: the authors' machine, one "
    "thread, seconds; not measured here"
)

QUOTED = {
    "gen400_p0.9_55": (0.1, 1.1),
    "keller5": (23.1, 157.7),
    "brock400_4": (14.8, 19.0),
    "brock400_1": (137.6, 112.8),
    "C250.9": (128.9, 130.6),
    "p_hat500-3": (6.6, 9.3),
    "p_hat700-2": (0.3, 0.8),
    "sanr200_0.9": (1.2, 1.3),
}
"""(CliSAT, MoMC) seconds from the issue text."""

OLD = {"local_search": False}
NEW: dict[str, bool] = {}


@dataclass
class Runs:
    """Repeated runs of one configuration on one graph."""

    cpu: list[float] = field(default_factory=list)
    wall: list[float] = field(default_factory=list)
    load: list[float] = field(default_factory=list)
    size: int = 0
    proven: bool = True
    upper_bound: int = 0
    nodes: int = 0

    def cell(self) -> str:
        """``CPU / wall`` medians, or the bound reached when not proven."""
        if not self.cpu:
            return "not run"
        cpu, wall = statistics.median(self.cpu), statistics.median(self.wall)
        runs = f" ({len(self.cpu)} run{'s' if len(self.cpu) > 1 else ''})"
        if not self.proven:
            return (
                f"T/O after {fmt_seconds(max(self.cpu))} CPU / {fmt_seconds(max(self.wall))} s "
                f"wall: {self.size} (ub {self.upper_bound})"
            )
        return f"{fmt_seconds(cpu)} / {fmt_seconds(wall)}{runs}"

    @property
    def median_cpu(self) -> float:
        """Median CPU seconds (inf when not proven)."""
        return statistics.median(self.cpu) if self.cpu and self.proven else float("inf")

    @property
    def median_wall(self) -> float:
        """Median wall seconds (inf when not proven)."""
        return statistics.median(self.wall) if self.wall and self.proven else float("inf")


def measure(
    g: accord.Graph,
    threads: int,
    settings: dict[str, bool],
    runs: int,
    time_limit: float,
    long_run: float,
) -> Runs:
    """Runs ``exact`` ``runs`` times (once if a run is long or times out)."""
    out = Runs()
    for _ in range(runs):
        out.load.append(os.getloadavg()[0])
        cpu0, wall0 = time.process_time(), time.perf_counter()
        r = accord.max_clique(g, solver="exact", threads=threads, time_limit=time_limit, **settings)
        out.cpu.append(time.process_time() - cpu0)
        out.wall.append(time.perf_counter() - wall0)
        out.size, out.upper_bound, out.nodes = r.size, r.upper_bound, r.nodes
        out.proven = out.proven and r.optimal
        if not r.optimal or out.wall[-1] > long_run:
            break
    return out


def load_cell(*runs: Runs) -> str:
    """The range of 1-minute load averages seen before the runs."""
    loads = [x for r in runs for x in r.load]
    if not loads:
        return "—"
    lo, hi = min(loads), max(loads)
    return f"{lo:.1f}" if abs(hi - lo) < 0.05 else f"{lo:.1f} to {hi:.1f}"


def ratio(a: float, b: float) -> str:
    """``a / b`` with two digits, or — when either is unknown."""
    if not (a < float("inf") and b < float("inf")) or b <= 0:
        return "—"
    return f"{a / b:.2f}"


def run(
    data: Path,
    graphs: list[str],
    *,
    runs: int,
    time_limit: float,
    old_limit: float,
    long_run: float,
    two_threads: bool,
    old_runs: bool = True,
) -> tuple[list[list[str]], list[str]]:
    """Measures ``graphs``; returns the table rows and the names that are not in the data."""
    omega = dict(datasets.dimacs_optima(data))
    omega.update(datasets.sparse_omega(data))
    omega.update({datasets.reg_name(t): w for t, w in datasets.REG_OMEGA.items()})
    rows, missing = [], []
    for name in graphs:
        try:
            g = datasets.load(data, name)
        except DataMissingError:
            missing.append(name)
            continue
        old = Runs()
        if old_runs:
            log(f"{name}: old (local_search=False), 1 thread")
            old = measure(g, 1, OLD, runs, old_limit, long_run)
        log(f"{name}: new (defaults), 1 thread")
        new = measure(g, 1, NEW, runs, time_limit, long_run)
        two = Runs()
        if two_threads:
            log(f"{name}: new, 2 threads")
            two = measure(g, 2, NEW, runs, time_limit, long_run)
        target = TARGETS.get(name)
        met = "—"
        if target is not None:
            met = "yes" if new.median_cpu <= target else "**no**"
        clisat, momc = QUOTED.get(name, (None, None))
        rows.append(
            [
                name,
                str(g.n),
                str(omega.get(name, "?")),
                old.cell(),
                new.cell(),
                ratio(new.median_cpu, old.median_cpu),
                f"{old.nodes:,} / {new.nodes:,}" if old.cpu else f"— / {new.nodes:,}",
                two.cell(),
                ratio(new.median_wall, two.median_wall),
                "—" if target is None else f"≤ {fmt_seconds(target)}",
                met,
                load_cell(old, new, two),
                "—" if clisat is None else fmt_seconds(clisat),
                "—" if momc is None else fmt_seconds(momc),
            ]
        )
    return rows, missing


HEADERS = [
    "graph",
    "n",
    "ω",
    "old t=1: CPU / wall s",
    "new t=1: CPU / wall s",
    "new/old CPU",
    "nodes old / new",
    "new t=2: CPU / wall s",
    "speed-up t=2 (wall)",
    "target t=1 CPU s",
    "met?",
    "load (1 min)",
    "quoted: CliSAT s",
    "quoted: MoMC s",
]


def _tables(text: str) -> list[tuple[list[str], list[list[str]]]]:
    """The markdown tables of ``text``: (header cells, row cells) each."""
    out: list[tuple[list[str], list[list[str]]]] = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("| ") and i + 1 < len(lines) and lines[i + 1].startswith("|---"):
            head = [c.strip() for c in lines[i].strip().strip("|").split("|")]
            rows = []
            i += 2
            while i < len(lines) and lines[i].startswith("| "):
                rows.append([c.strip() for c in lines[i].strip().strip("|").split("|")])
                i += 1
            out.append((head, rows))
        else:
            i += 1
    return out


def combine(reports: list[Path], regression: list[Path], command: str = "") -> str:
    """One report from several runs of this module.

    Their provenance blocks, the rows of the frontier runs in one table (issue 18's order)
    and the regression runs' rows in another; columns a run did not have are shown as —.
    """
    blocks: list[str] = []
    frontier_rows: list[list[str]] = []
    regression_rows: list[list[str]] = []
    for path, kind in [(p, "frontier") for p in reports] + [(p, "regression") for p in regression]:
        text = path.read_text(encoding="utf-8")
        info = [line for line in text.splitlines() if line.startswith("- ")]
        blocks.append(f"Run `{path.name}` ({kind}):")
        blocks += info
        blocks.append("")
        for head, rows in _tables(text):
            for row in rows:
                cells = dict(zip(head, row))
                full = [cells.get(h, "—") for h in HEADERS]
                (frontier_rows if kind == "frontier" else regression_rows).append(full)
    order = {name: i for i, name in enumerate(FRONTIER)}
    frontier_rows.sort(key=lambda r: order.get(r[0], len(order)))
    first = reports[0].read_text(encoding="utf-8") if reports else ""
    explain = [
        line
        for line in first.splitlines()
        if line.startswith("`exact`, graph already") or line.startswith("Quoted columns")
    ]
    return "\n".join(
        [
            "## The exact solver at the frontier (issue 18)",
            "",
            *[x for line in explain for x in (line, "")],
            "The rows come from the runs below (each with its own command, date, commit and "
            "load); a graph measured in two runs has two rows."
            + (f" Merged by `{command}`." if command else ""),
            "",
            *blocks,
            "### Issue 18's graphs",
            "",
            md_table(HEADERS, frontier_rows),
            "",
            "### The other graphs of the exact table (the ≤ 5 % regression check)",
            "",
            md_table(HEADERS, regression_rows),
            "",
        ]
    )


def main(argv: list[str] | None = None) -> int:
    """The command line."""
    ap = argparse.ArgumentParser(prog="python -m benchmarks.frontier", description=__doc__)
    ap.add_argument("--data", help="data folder (default: $ACCORD_DATA or ../shared/data)")
    ap.add_argument("--out", help="write the markdown here (default: stdout)")
    ap.add_argument("--runs", type=int, default=3, help="runs per configuration (default 3)")
    ap.add_argument("--time-limit", type=float, default=300.0, help="new runs (s, default 300)")
    ap.add_argument("--old-limit", type=float, default=60.0, help="old runs (s, default 60)")
    ap.add_argument(
        "--long-run", type=float, default=20.0, help="one run only above this (s, default 20)"
    )
    ap.add_argument("--graphs", help="comma-separated graph names (default: issue 18's)")
    ap.add_argument("--no-two-threads", action="store_true", help="skip the 2-thread runs")
    ap.add_argument("--no-old", action="store_true", help="skip the old-settings runs")
    ap.add_argument(
        "--regression",
        action="store_true",
        help="the other graphs of the exact table instead (DIMACS, SNAP, 3DMatch)",
    )
    ap.add_argument(
        "--combine",
        nargs="+",
        metavar="REPORT",
        help="instead of measuring: merge these reports of earlier runs into one",
    )
    ap.add_argument(
        "--combine-regression",
        nargs="*",
        default=[],
        metavar="REPORT",
        help="with --combine: the reports of --regression runs",
    )
    args = ap.parse_args(argv)
    if args.combine:
        merged = "python -m benchmarks.frontier " + " ".join(
            argv if argv is not None else sys.argv[1:]
        )
        report = combine(
            [Path(p) for p in args.combine],
            [Path(p) for p in args.combine_regression],
            merged.strip(),
        )
        if args.out:
            Path(args.out).write_text(report, encoding="utf-8")
        else:
            sys.stdout.write(report)
        return 0
    if args.runs < 1:
        ap.error("--runs must be at least 1")
    command = "python -m benchmarks.frontier " + " ".join(
        argv if argv is not None else sys.argv[1:]
    )
    info = machine_info(command.strip())  # at the start: the date and load of the start
    try:
        data = data_dir(args.data)
        if args.graphs:
            graphs = args.graphs.split(",")
        elif args.regression:
            regs = [datasets.reg_name(t) for t in datasets.REG_TAUS]
            every = datasets.dimacs_graphs(data) + datasets.sparse_graphs(data) + regs
            graphs = [x for x in every if x not in FRONTIER]
        else:
            graphs = list(FRONTIER)
        rows, missing = run(
            data,
            graphs,
            runs=args.runs,
            time_limit=args.time_limit,
            old_limit=args.old_limit,
            long_run=args.long_run,
            two_threads=not args.no_two_threads,
            old_runs=not args.no_old,
        )
    except DataMissingError as e:
        print(f"benchmarks.frontier: error: {e}", file=sys.stderr)
        return 2
    lines = [
        "## The exact solver at the frontier (issue 18)",
        "",
        *(f"- {k}: {v}" for k, v in info),
        "",
        "`exact`, graph already in memory. *old*: `local_search=False` (the solver before "
        "issue 18); *new*: the defaults (a node-budgeted sequential probe, then on hard dense "
        "graphs an iterated-greedy colour bound and a tabu local search for the initial "
        "clique). CPU = user + sys of the whole process (all threads) over the call, wall = "
        f"its elapsed time; medians of up to {args.runs} runs, one run when a run exceeds "
        f"{args.long_run:g} s or times out (old runs: {args.old_limit:g} s limit, new: "
        f"{args.time_limit:g} s). *load* is the 1-minute load average before each run: the "
        "machine is shared, so wall times are noisy and CPU seconds are what counts. "
        "*new/old CPU* < 1 is faster; *nodes* are the search nodes of the last t=1 run (equal "
        "counts: the same search, so a CPU difference is noise); *speed-up t=2* = new wall "
        "t=1 / new wall t=2.",
        "",
        f"Quoted columns: {QUOTED_SOURCE}.",
        "",
        md_table(HEADERS, rows),
        "",
    ]
    if missing:
        lines += [f"Not in the data folder, not run: {', '.join(missing)}.", ""]
    report = "\n".join(lines)
    if args.out:
        Path(args.out).write_text(report, encoding="utf-8")
        log(f"wrote {args.out}")
    else:
        sys.stdout.write(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
