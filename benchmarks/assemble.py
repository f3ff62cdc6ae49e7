"""Assemble ``BENCHMARK.md`` from the per-benchmark reports in ``bench-results/``.

Each benchmark writes its own markdown report (and PNG plots) into ``bench-results/``; this
concatenates them, in a fixed order, after the maximum-clique report, so that one file holds
every table with the command, machine and date of the run that produced it.

Run ``python -m benchmarks.assemble [--results bench-results] [--out BENCHMARK.md]``.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from pathlib import Path

__all__ = ["PARTS", "assemble", "main"]

#: (file in bench-results/, the command that regenerates it)
PARTS = [
    ("maxclique.md", "python -m benchmarks maxclique --out bench-results/maxclique.md"),
    ("startup.md", "python -m benchmarks.startup --out bench-results/startup.md"),
    (
        "readsolve.md",
        "RAYON_NUM_THREADS=1 python -m benchmarks.readsolve --out bench-results/readsolve.md",
    ),
    ("dense.md", "cargo run --release --example solve (commands in the section)"),
    ("registration.md", "python -m benchmarks.registration --out bench-results/registration.md"),
    ("acceptance.md", "python -m benchmarks.acceptance --out bench-results/acceptance.md"),
    (
        "registration_sweep.md",
        "python -m benchmarks.bunny_sweep --out bench-results/registration_sweep.md",
    ),
    ("table1_001.md", "python -m benchmarks.table1_001 --out bench-results/table1_001.md"),
    ("matching.md", "python -m benchmarks.matching (see the section for its arguments)"),
    (
        "matching-fgm-variants.md",
        "python -m benchmarks.matching --methods ga,ga-fgm,pm,pm-zass --large 0 --title ... "
        "(the command is in the section)",
    ),
    (
        "joint.md",
        "python -m benchmarks.joint --seeds 2 --sigmas 0,5,10,15,20 "
        "--sections choices,coupling,kterms,fig6-11,fig6-28,fig7-33",
    ),
    ("joint-dims.md", "python -m benchmarks.joint --sections dims"),
    ("joint-cmu-k4.md", "python -m benchmarks.joint --sections cmu --pairs 10 --k 4"),
    ("joint-cmu-k7.md", "python -m benchmarks.joint --sections cmu --pairs 10 --k 7"),
    (
        "joint-hotel.md",
        "python -m benchmarks.joint --sections hotel --pairs 10 --k 4 "
        "--hotel-gaps 0,10,20,30,40,50,60,70,80,90,100",
    ),
    (
        "joint-house-all.md",
        "python -m benchmarks.joint --sections house-all --k 4 --cache FILE "
        "--out bench-results/joint-house-all.md",
    ),
    (
        "joint-hotel-all.md",
        "python -m benchmarks.joint --sections hotel-all --k 4 --cache FILE "
        "--out bench-results/joint-hotel-all.md",
    ),
    (
        "joint-lowrank.md",
        "OPENBLAS_NUM_THREADS=1 python -m benchmarks.joint_lowrank (arguments in the section)",
    ),
    ("joint-notes.md", "written by hand: how to read the joint parts, what is still short"),
    ("batch.md", "python -m benchmarks.batch --out bench-results/batch.md"),
    (
        "bunny_sweep_batch.md",
        "python -m benchmarks.bunny_sweep --scheduler ADDRESS ... (command in the section)",
    ),
]


def assemble(results: Path, images: str = "") -> str:
    """The concatenated report; parts that are missing are listed as not run.

    ``images`` is prepended to the plots the parts link by bare file name (``![..](x.png)``,
    beside the part in ``results``), so that they resolve from where the report is written.
    """
    chunks = []
    index = ["", "## Contents", ""]
    missing = []
    for name, command in PARTS:
        path = results / name
        if not path.is_file():
            missing.append(f"- `{name}`: not generated (`{command}`)")
            continue
        text = path.read_text(encoding="utf-8").strip() + "\n"
        if images:
            text = _IMAGE.sub(lambda m: f"{m.group(1)}{images}/{m.group(2)}", text)
        first = next((ln for ln in text.splitlines() if ln.startswith("#")), name)
        index.append(f"- {first.lstrip('#').strip()} (`{name}`) — `{command}`")
        chunks.append(text)
    if missing:
        index += ["", "Not in this file:", *missing]
    head, *rest = chunks if chunks else ["# accord benchmarks\n"]
    # the index goes after the first part's introduction (before its first "## ")
    lines = head.splitlines()
    cut = next((i for i, ln in enumerate(lines) if ln.startswith("## ")), len(lines))
    out = [*lines[:cut], *index, "", *lines[cut:]]
    for part in rest:
        out += ["", "---", "", part.rstrip()]
    return "\n".join(out) + "\n"


_IMAGE = re.compile(r"(!\[[^\]]*\]\()([^)/:]+\.png\))")
"""A markdown image linked by a bare file name."""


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
