"""Start-up cost of the ``accord`` command and of ``import accord``, in whole-process CPU.

A command-line call pays for the interpreter, the imports and the work; for a small graph the
first two dominate. This measures, interleaved over ``--runs`` rounds, the CPU time (user + sys,
from ``wait4``) and the wall time of each process below and reports medians:

- ``python -c pass``: the interpreter's own floor, the same for any Python front end;
- ``python -c "import accord"`` and, for reference, ``python -c "import numpy"``;
- ``accord --version``, ``accord maxclique GRAPH --json --threads 1`` and ``accord cores GRAPH
  --json`` on DIMACS ``keller4`` (171 vertices, 9,435 edges; read + solve inside the process
  take about 0.015 s).

The peers' figures for keller4 are whole processes too (reading their own input), quoted from
measurements made on this machine on 2026-12-17 (``shared/notes/peers-2026-12-17.md``), not
measured in this run.

Run ``python -m benchmarks.startup [--runs 9] [--out bench-results/startup.md]``.
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

from ._common import (
    DataMissingError,
    data_dir,
    log,
    machine_info,
    md_table,
    require,
    runs_report_main,
)

__all__ = ["main", "measure"]

#: Targets of the front-door issue, CPU seconds of the whole process.
TARGETS = {"import accord": 0.15, "accord maxclique keller4 --json --threads 1": 0.15}

#: Whole-process CPU seconds on keller4, 1 thread, median of 3, measured on this machine on
#: 2026-12-17 (shared/notes/peers-2026-12-17.md); accord's was measured at commit ef3c978.
QUOTED_KELLER4 = [
    ("accord at ef3c978 (before lazy imports)", 0.69),
    ("PMC (jingnanshi/pmc a2dfd61, -t 1)", 0.031),
    ("MC-BRB (LijunChang/MC-BRB 26da843, binary input)", 0.0732),
    ("LMC (Jiang, Li & Manyà 2016)", 0.421),
]


def measure(argv: list[str]) -> tuple[float, float]:
    """CPU seconds (user + sys) and wall seconds of one run of ``argv`` (output discarded).

    Raises
    ------
    RuntimeError
        If the process exits with a non-zero code.
    """
    start = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    proc.returncode = os.waitstatus_to_exitcode(status)
    stderr = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} exited with {proc.returncode}: {stderr.strip()}")
    return usage.ru_utime + usage.ru_stime, wall


def _commands(graph: Path) -> list[tuple[str, list[str]]]:
    exe = shutil.which("accord")
    if exe is None:
        raise DataMissingError("the accord command is not on PATH (pip install . first)")
    py = sys.executable
    g = str(graph)
    return [
        ("python -c pass", [py, "-c", "pass"]),
        ("import numpy", [py, "-c", "import numpy"]),
        ("import accord", [py, "-c", "import accord"]),
        ("accord --version", [exe, "--version"]),
        (
            "accord maxclique keller4 --json --threads 1",
            [exe, "maxclique", g, "--json", "--threads", "1"],
        ),
        ("accord cores keller4 --json", [exe, "cores", g, "--json"]),
    ]


def run(runs: int, data: str | None) -> str:
    """Run the measurements and return the markdown report."""
    graph = require(data_dir(data) / "dimacs" / "keller4.clq")
    commands = _commands(graph)
    samples: dict[str, list[tuple[float, float]]] = {name: [] for name, _argv in commands}
    for _name, argv in commands:  # one warm-up round: page cache, pyc files
        measure(argv)
    for i in range(runs):
        log(f"round {i + 1}/{runs}")
        for name, argv in commands:
            samples[name].append(measure(argv))
    rows = []
    for name, _ in commands:
        cpu = statistics.median(c for c, _ in samples[name])
        wall = statistics.median(w for _, w in samples[name])
        target = TARGETS.get(name)
        verdict = "" if target is None else (f"≤ {target} ✓" if cpu <= target else f"> {target} ✗")
        rows.append([f"`{name}`", f"{cpu:.3f}", f"{wall:.3f}", verdict])
    quoted = [[name, f"{cpu:.3f}"] for name, cpu in QUOTED_KELLER4]
    command = f"python -m benchmarks.startup --runs {runs}"
    lines = [
        "# Start-up: the accord command and import accord",
        "",
        *(f"- {k}: {v}" for k, v in machine_info(command)),
        "",
        "## Measured in this run",
        "",
        f"Whole processes, median of {runs} interleaved rounds after one warm-up round; CPU is",
        "user + sys of the process (and its threads), wall includes process creation. The",
        "`accord` rows include the interpreter, the imports, reading the file, the solve and the",
        "JSON output.",
        "",
        md_table(["process", "CPU s", "wall s", "target (CPU s)"], rows),
        "",
        "## Quoted, not measured in this run",
        "",
        "Whole-process CPU seconds on keller4 with one thread (each reads its own input format),",
        "median of 3, measured on this 2-core machine on 2026-12-17",
        "(`shared/notes/peers-2026-12-17.md`):",
        "",
        md_table(["process (quoted 2026-12-17)", "CPU s"], quoted),
        "",
        "`accord maxclique` and `accord --version` import neither numpy nor the matching layer",
        "(the package's public names load on first use); `accord cores` still imports numpy for",
        "its core-number array.",
    ]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Command line: ``python -m benchmarks.startup``."""
    return runs_report_main(
        "startup", __doc__, 9, run, argv, errors=(DataMissingError, RuntimeError)
    )


if __name__ == "__main__":
    sys.exit(main())
