"""Assemble ``BENCHMARK.md`` from the per-benchmark reports in ``bench-results/``.

Each benchmark writes its own markdown report (and PNG plots) into ``bench-results/``; this
puts them together: a summary of every target table at the top, then one numbered section per
benchmark (:data:`SECTIONS`), each made of its reports with their headings shifted under the
section's and made unique, so that regenerating keeps the structure. A report keeps its own
provenance block (machine, date, commit, command, load).

Run ``python -m benchmarks.assemble [--results bench-results] [--out BENCHMARK.md]``.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from dataclasses import dataclass
from pathlib import Path

__all__ = ["SECTIONS", "TARGETS", "Part", "Section", "Target", "assemble", "headings", "main"]


@dataclass(frozen=True)
class Part:
    """One report in ``bench-results/`` and the command that regenerates it."""

    file: str
    command: str
    title: str = ""
    """Heading of the part inside a section of several parts (replaces the report's own)."""
    short: str = ""
    """Appended to a heading of the part that an earlier part already used (default: title)."""


@dataclass(frozen=True)
class Section:
    """One benchmark: a numbered ``##`` section of ``BENCHMARK.md``."""

    title: str
    parts: tuple[Part, ...]


@dataclass(frozen=True)
class Target:
    """A table of targets inside a report, summarised in one row at the top.

    The table is the first one in ``file`` whose header has every column named here.
    ``met``: the column of the verdict (``yes``/``✓`` counts as met); empty: the verdict is
    the ``✓``/``✗`` in the target cell, or else measured ≤ the target's number.
    ``target``: a column, or ``"=TEXT"`` for one target that every row shares.
    """

    file: str
    what: str
    label: str
    measured: str
    target: str
    met: str = ""
    only: str = ""
    """Only the rows whose label starts with this."""


_CLIQUE = "python -m benchmarks maxclique --out bench-results/maxclique.md"
_JOINT = "python -m benchmarks.joint"

SECTIONS = (
    Section(
        "Maximum clique: CLIPPER+ Table I, exact solving, scale, a big sparse graph",
        (Part("maxclique.md", _CLIQUE),),
    ),
    Section(
        "Read + solve in process against the best peer",
        (
            Part(
                "readsolve.md",
                "RAYON_NUM_THREADS=1 python -m benchmarks.readsolve "
                "--out bench-results/readsolve.md",
            ),
        ),
    ),
    Section(
        "Start-up of the accord command",
        (Part("startup.md", "python -m benchmarks.startup --out bench-results/startup.md"),),
    ),
    Section(
        "`exact` on dense graphs: incremental MaxSAT reasoning (written by hand)",
        (Part("dense.md", "cargo run --release --example solve (commands in the section)"),),
    ),
    Section(
        "`exact` at the frontier: local search and colour bound on hard DIMACS graphs",
        (
            Part(
                "frontier.md",
                "python -m benchmarks.frontier (each run's arguments, and the --combine "
                "that merged them, are in the part)",
            ),
        ),
    ),
    Section(
        "The canonical maximum clique: its cost",
        (
            Part(
                "canonical.md",
                "target/release/examples/solve GRAPH exact RUNS 2 canonical=true|false "
                "(by hand: the part gives the graphs and runs)",
            ),
        ),
    ),
    Section(
        "Registration: real pairs, end to end",
        (
            Part(
                "registration.md",
                "python -m benchmarks.registration --out bench-results/registration.md",
            ),
        ),
    ),
    Section(
        "Registration: accept or reject (precision and recall)",
        (
            Part(
                "acceptance.md", "python -m benchmarks.acceptance --out bench-results/acceptance.md"
            ),
        ),
    ),
    Section(
        "CLIPPER+ Figs. 3-5: the Stanford-bunny outlier sweep",
        (
            Part(
                "registration_sweep.md",
                "python -m benchmarks.bunny_sweep --out bench-results/registration_sweep.md",
                "One process: 50 outlier ratios x 50 runs",
            ),
            Part(
                "bunny_sweep_batch.md",
                "python -m benchmarks.bunny_sweep --scheduler ADDRESS ... (command in the part)",
                "Through accord.batch on a LocalCluster: 10 ratios x 10 runs",
                "accord.batch",
            ),
        ),
    ),
    Section(
        "Table 1 of Parra Bustos et al. (2019) on the Stanford-bunny scan pairs",
        (
            Part(
                "table1_001.md", "python -m benchmarks.table1_001 --out bench-results/table1_001.md"
            ),
        ),
    ),
    Section(
        "Graph matching: CMU House/Hotel (Fig. 5 of Krahn et al. 2021, FGM protocol)",
        (
            Part(
                "matching.md",
                "python -m benchmarks.matching (see the part for its arguments)",
                "The Fig. 5 methods, pygmtools and a 1,000-node run",
            ),
            Part(
                "matching-fgm-variants.md",
                "python -m benchmarks.matching --methods ga,ga-fgm,pm,pm-zass --large 0 "
                "--title ... (the command is in the part)",
                "FGM's GA and PM variants against ours",
                "FGM variants",
            ),
        ),
    ),
    Section(
        "Joint graph matching and clustering (Krahn et al. 2021, Figs. 5-7)",
        (
            Part(
                "joint.md",
                f"{_JOINT} --seeds 2 --sigmas 0,5,10,15,20 "
                "--sections choices,coupling,kterms,fig6-11,fig6-28,fig7-33",
                "Synthetic instances: formulation choices, coupling, Kronecker terms, Figs. 6-7",
            ),
            Part("joint-dims.md", f"{_JOINT} --sections dims", "The embedding dimension d"),
            Part(
                "joint-cmu-k4.md",
                f"{_JOINT} --sections cmu --pairs 10 --k 4",
                "CMU House, first 10 pairs per gap, k = 4 (the default)",
            ),
            Part(
                "joint-cmu-k7.md",
                f"{_JOINT} --sections cmu --pairs 10 --k 7",
                "CMU House, first 10 pairs per gap, k = 7 (the paper's)",
            ),
            Part(
                "joint-hotel.md",
                f"{_JOINT} --sections hotel --pairs 10 --k 4 "
                "--hotel-gaps 0,10,20,30,40,50,60,70,80,90,100",
                "CMU Hotel, first 10 pairs per gap",
            ),
            Part(
                "joint-house-all.md",
                f"{_JOINT} --sections house-all --k 4 --cache FILE "
                "--out bench-results/joint-house-all.md",
                "CMU House, all pairs",
            ),
            Part(
                "joint-hotel-all.md",
                f"{_JOINT} --sections hotel-all --k 4 --cache FILE "
                "--out bench-results/joint-hotel-all.md",
                "CMU Hotel, all pairs",
            ),
            Part(
                "joint-lowrank.md",
                "OPENBLAS_NUM_THREADS=1 python -m benchmarks.joint_lowrank (arguments in the part)",
                "The solvers: default settings, embedding size d, Fig. 6 with the duality gap",
            ),
            Part(
                "joint-notes.md",
                "written by hand: how to read the joint parts, what is still short",
                "How to read the joint parts, and what is still short (written by hand)",
            ),
        ),
    ),
    Section(
        "accord.batch: overhead, a worker killed at scale, scaling",
        (Part("batch.md", "python -m benchmarks.batch --out bench-results/batch.md"),),
    ),
)
"""The sections of ``BENCHMARK.md``, in order."""

TARGETS = (
    Target(
        "maxclique.md",
        "`exact`, 1 thread, solve time (DIMACS, SNAP, 3DMatch graphs)",
        "graph",
        "exact t=1: solve, wall s",
        "target exact t=1 solve (s)",
        "met?",
    ),
    Target(
        "maxclique.md",
        "1 M vertices, 10 M edges: read + cores + greedy",
        "step",
        "seconds",
        "=≤ 10 s",
        only="**total**",
    ),
    Target(
        "readsolve.md",
        "read + solve, 1 thread, in process, against the best quoted peer",
        "graph",
        "read + solve, CPU s (this run, in process)",
        "best peer, quoted: whole process incl. reading, CPU s [source]",
        "at or below the peer",
    ),
    Target("startup.md", "start-up, whole process", "process", "CPU s", "target (CPU s)"),
    Target(
        "dense.md",
        "`exact` on dense graphs (issue 2), 1 thread, CPU s",
        "graph",
        "after (s)",
        "target",
        "met?",
    ),
    Target(
        "frontier.md",
        "`exact` on the hard DIMACS graphs (issue 18), 1 thread, CPU s",
        "graph",
        "new t=1: CPU / wall s",
        "target t=1 CPU s",
        "met?",
    ),
    Target(
        "registration.md",
        "`accord.register` on real pairs",
        "pair",
        "RE °",
        "=bunny RE < 5° and TE < 1 cm; LiDAR RE < 5° and TE < 60 cm",
        "success",
    ),
    Target(
        "registration.md",
        "3DMatch correspondence set, end to end",
        "τ m",
        "total s (file read excluded)",
        "target s",
    ),
    Target(
        "matching.md",
        "graph matching: dense K, 1,000 nodes, repeated points (issue 15)",
        "target",
        "measured",
        "=",
        "met?",
    ),
    Target(
        "joint-notes.md",
        "joint matching + clustering (issue 4)",
        "target",
        "measured",
        "=",
        "met?",
    ),
)
"""The target tables summarised at the top of ``BENCHMARK.md``.

A report with a new table of targets adds its entry here (and a report of a new benchmark
its :class:`Section` above); ``tests/test_benchmark_md.py`` checks that every entry finds its
table.
"""

_FENCE = re.compile(r"^(```|~~~)")
_HEADING = re.compile(r"^(#{1,6}) (.*)$")
_IMAGE = re.compile(r"(!\[[^\]]*\]\()([^)/:]+\.png\))")
"""A markdown image linked by a bare file name."""


def headings(text: str) -> list[tuple[int, str]]:
    """The (level, text) of every markdown heading of ``text`` outside code blocks."""
    out = []
    fenced = False
    for line in text.splitlines():
        if _FENCE.match(line):
            fenced = not fenced
            continue
        m = None if fenced else _HEADING.match(line)
        if m:
            out.append((len(m.group(1)), m.group(2).strip()))
    return out


def _shift(text: str, top: int, title: str) -> list[str]:
    """The lines of ``text`` with its headings moved under a heading of level ``top - 1``.

    The first heading is replaced by ``title`` at level ``top`` (dropped when ``title`` is
    empty); every later heading moves by the same number of levels.
    """
    lines = text.splitlines()
    fenced = False
    delta: int | None = None
    out: list[str] = []
    for line in lines:
        if _FENCE.match(line):
            fenced = not fenced
        m = None if fenced else _HEADING.match(line)
        if m is None:
            out.append(line)
        elif delta is None:
            delta = top - len(m.group(1))
            if title:
                out.append(f"{'#' * top} {title}")
        else:
            out.append(f"{'#' * min(6, max(top + 1, len(m.group(1)) + delta))} {m.group(2)}")
    return out


def _tables(text: str) -> list[tuple[list[str], list[list[str]]]]:
    """Every markdown table of ``text`` as (header, rows)."""

    def cells(line: str) -> list[str]:
        return [c.strip() for c in line.strip().strip("|").split("|")]

    out = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("|") and i + 1 < len(lines) and lines[i + 1].startswith("|--"):
            header = cells(lines[i])
            rows = []
            i += 2
            while i < len(lines) and lines[i].startswith("|"):
                rows.append(cells(lines[i]))
                i += 1
            out.append((header, rows))
        else:
            i += 1
    return out


def _number(cell: str) -> float | None:
    m = re.search(r"[-+]?\d[\d,]*\.?\d*(?:e[-+]?\d+)?", cell.replace("**", ""))
    return None if m is None else float(m.group(0).replace(",", ""))


def _verdict(measured: str, target: str, met: str | None) -> bool | None:
    """Met (True), missed (False) or no target (None)."""
    if met is not None:
        if met.strip() in ("", "—"):
            return None
        return met.lower().startswith(("yes", "✓"))
    if "✓" in target or "✗" in target:
        return "✓" in target
    t, v = _number(target), _number(measured)
    if t is None or v is None:
        return None
    return v <= t


def _summary_row(target: Target, text: str, section: str, command: str) -> list[str] | None:
    for header, rows in _tables(text):
        fixed = target.target.startswith("=")
        need = [target.label, target.measured, *([] if fixed else [target.target])]
        if target.met:
            need.append(target.met)
        if not all(c in header for c in need):
            continue
        col = {c: header.index(c) for c in need}
        met: list[str] = []
        missed: list[str] = []
        for row in rows:
            if len(row) != len(header):
                continue
            cell_t = target.target[1:] if fixed else row[col[target.target]]
            if not row[col[target.label]].startswith(target.only):
                continue
            verdict = _verdict(
                row[col[target.measured]], cell_t, row[col[target.met]] if target.met else None
            )
            if verdict is None:
                continue
            label = row[col[target.label]].replace("**", "")
            shown = f"{label}: {row[col[target.measured]].replace('**', '')}"
            if not fixed:
                shown += f" (target {cell_t})"
            (met if verdict else missed).append(shown)
        total = len(met) + len(missed)
        if total == 0:
            return None
        listed = missed if total > 3 else met + missed
        detail = "; ".join(listed)
        if fixed and target.target[1:]:
            detail = "; ".join(x for x in (f"target {target.target[1:]}", detail) if x)
        verdict_cell = f"{len(met)} of {total}" + (" ✓" if not missed else "")
        return [target.what, verdict_cell, detail or "—", section, f"`{command}`"]
    return None


def _anchor(title: str) -> str:
    """The GitHub anchor of a heading."""
    slug = re.sub(r"[^\w\- ]", "", title.lower()).replace(" ", "-")
    return "#" + slug


def assemble(results: Path, images: str = "") -> str:
    """The whole report; parts that are missing are listed as not run.

    ``images`` is prepended to the plots the parts link by bare file name (``![..](x.png)``,
    beside the part in ``results``), so that they resolve from where the report is written.
    """
    body: list[str] = []
    contents: list[str] = []
    summary: list[list[str]] = []
    missing: list[str] = []
    seen = {"accord benchmarks", "Summary of the targets", "Contents"}
    number = 0
    for section in SECTIONS:
        present = [p for p in section.parts if (results / p.file).is_file()]
        missing += [f"- `{p.file}`: not generated (`{p.command}`)" for p in section.parts]
        missing = [m for m in missing if not any(f"`{p.file}`" in m for p in present)]
        if not present:
            continue
        number += 1
        title = f"{number}. {section.title}"
        seen.add(title)
        contents.append(f"- [{title}]({_anchor(title)})")
        body += ["", "---", "", f"## {title}", ""]
        several = len(section.parts) > 1
        for part in present:
            text = (results / part.file).read_text(encoding="utf-8").strip() + "\n"
            if images:
                text = _IMAGE.sub(lambda m: f"{m.group(1)}{images}/{m.group(2)}", text)
            for target in TARGETS:
                if target.file == part.file:
                    row = _summary_row(target, text, f"[{number}]({_anchor(title)})", part.command)
                    if row is not None:
                        summary.append(row)
            lines = _shift(text, 3 if several else 2, part.title if several else "")
            if not several:
                while lines and not lines[0].strip():
                    del lines[0]
                lines = [f"Regenerate: `{part.command}`", "", *lines]
            else:
                at = next(i for i, ln in enumerate(lines) if ln.startswith("### "))
                lines[at + 1 : at + 1] = ["", f"Regenerate: `{part.command}`"]
            context = part.short or part.title or section.title
            fenced = False
            for i, line in enumerate(lines):
                if _FENCE.match(line):
                    fenced = not fenced
                m = None if fenced else _HEADING.match(line)
                if m is None:
                    continue
                text_h = m.group(2).strip()
                if text_h in seen:
                    text_h = f"{text_h} ({context})"
                k = 2
                while text_h in seen:
                    text_h, k = f"{m.group(2).strip()} ({context}, {k})", k + 1
                seen.add(text_h)
                lines[i] = f"{m.group(1)} {text_h}"
            body += [*lines, ""]
    head = [
        "# accord benchmarks",
        "",
        "Assembled by `python -m benchmarks.assemble` from the reports in `bench-results/`. "
        "Each section is one benchmark; each of its reports begins with the machine, date, "
        "accord commit, command and load of the run that produced it. The machines are shared "
        "and noisy: compare numbers within one table of one run. Peer and paper numbers that "
        "were not measured in the run are in columns headed *quoted*, with their date and "
        "source (`benchmarks/README.md` says what is measured, quoted and written by hand).",
        "",
        "## Summary of the targets",
        "",
        "One row per table of targets; the misses are listed (every row when there are at "
        "most three), with the measured value and its target.",
        "",
        "| what | met | measured (target) | section | command |",
        "|---|---|---|---|---|",
        *("| " + " | ".join(c.replace("|", "\\|") for c in row) + " |" for row in summary),
        "",
        "## Contents",
        "",
        *contents,
    ]
    known = {p.file for section in SECTIONS for p in section.parts}
    missing += [
        f"- `{f.name}`: a report no section lists (add it to `benchmarks.assemble.SECTIONS`)"
        for f in sorted(results.glob("*.md"))
        if f.name not in known
    ]
    if missing:
        head += ["", "Not in this file:", *missing]
    return "\n".join([*head, *body]).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    """Command line: ``python -m benchmarks.assemble``."""
    ap = argparse.ArgumentParser(prog="python -m benchmarks.assemble", description=__doc__)
    ap.add_argument("--results", default="bench-results", help="folder of the reports")
    ap.add_argument("--out", default="BENCHMARK.md", help="file to write ('-' = stdout)")
    args = ap.parse_args(argv)
    results = Path(args.results)
    where = Path.cwd() if args.out == "-" else Path(args.out).resolve().parent
    report = assemble(results, os.path.relpath(results.resolve(), where).replace(os.sep, "/"))
    if args.out == "-":
        sys.stdout.write(report)
    else:
        Path(args.out).write_text(report, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
