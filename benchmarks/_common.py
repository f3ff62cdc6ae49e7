"""Shared pieces of the benchmarks: data folder, machine header, timing, markdown tables."""

from __future__ import annotations

import datetime as _dt
import os
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import accord

__all__ = [
    "REPO",
    "DataMissingError",
    "Runner",
    "Summary",
    "data_dir",
    "fmt_seconds",
    "log",
    "machine_info",
    "md_table",
    "runs_report_main",
]


REPO = Path(__file__).resolve().parents[1]
"""The repository root: the default data folder is ``REPO/../shared/data``, the commit its HEAD."""

_START = time.perf_counter()


class DataMissingError(RuntimeError):
    """The benchmark data folder (or a file in it) is missing."""


def log(message: str) -> None:
    """A progress line on stderr, stamped with the seconds since the benchmark started."""
    print(f"[bench {time.perf_counter() - _START:7.1f} s] {message}", file=sys.stderr, flush=True)


def data_dir(explicit: str | os.PathLike[str] | None = None) -> Path:
    """The benchmark data folder: ``explicit``, ``$ACCORD_DATA`` or ``<repo>/../shared/data``.

    Raises
    ------
    DataMissingError
        If the folder does not exist (the message says how to point at it).
    """
    if explicit is not None:
        path = Path(explicit)
    elif "ACCORD_DATA" in os.environ:
        path = Path(os.environ["ACCORD_DATA"])
    else:
        path = REPO.parent / "shared" / "data"
    if not path.is_dir():
        raise DataMissingError(
            f"benchmark data folder not found: {path} "
            "(set ACCORD_DATA or pass --data to the folder holding dimacs/, sparse/, registration/)"
        )
    return path


def require(path: Path) -> Path:
    """``path`` if it exists, else :class:`DataMissingError` naming it."""
    if not path.exists():
        raise DataMissingError(f"benchmark data file missing: {path}")
    return path


def _git(*args: str) -> str:
    try:
        out = subprocess.run(
            ["git", "-C", str(REPO), *args], capture_output=True, text=True, timeout=10, check=True
        )
    except (OSError, subprocess.SubprocessError):
        return ""
    return out.stdout.strip()


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine_info(command: str) -> list[tuple[str, str]]:
    """Key/value lines describing the machine, the code version and the command."""
    commit = _git("rev-parse", "--short=12", "HEAD") or "unknown"
    if _git("status", "--porcelain", "--untracked-files=no"):
        commit += " (with uncommitted changes)"
    branch = _git("rev-parse", "--abbrev-ref", "HEAD")
    try:
        affinity = len(os.sched_getaffinity(0))
    except AttributeError:
        affinity = os.cpu_count() or 0
    try:
        load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        load = "n/a"
    return [
        ("CPU", _cpu_model()),
        ("cores", f"{os.cpu_count()} logical ({affinity} usable by this process)"),
        ("date", _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")),
        ("accord commit", f"{commit}" + (f" on branch `{branch}`" if branch else "")),
        ("accord version", accord.__version__),
        ("python / platform", f"{platform.python_version()} / {platform.platform()}"),
        ("load average at start (1, 5, 15 min)", load),
        ("command", f"`{command}`"),
    ]


def md_table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A GitHub markdown table."""
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def fmt_seconds(s: float) -> str:
    """Seconds with three significant digits."""
    if s >= 100:
        return f"{s:.0f}"
    return f"{s:.3g}"


def fmt_ms(s: float) -> str:
    """Seconds shown as milliseconds with three significant digits."""
    ms = 1000.0 * s
    return f"{ms:.0f}" if ms >= 100 else f"{ms:.3g}"


@dataclass
class Summary:
    """The runs of one solver configuration on one graph."""

    solver: str
    threads: int | None
    sizes: list[int] = field(default_factory=list)
    seconds: list[float] = field(default_factory=list)
    optimal: list[bool] = field(default_factory=list)
    timed_out: list[bool] = field(default_factory=list)
    upper_bounds: list[int] = field(default_factory=list)
    error: str | None = None
    """The error that stopped the runs (e.g. ``ProblemTooLargeError``), if any."""

    @property
    def runs(self) -> int:
        """Number of runs."""
        return len(self.seconds)

    @property
    def size(self) -> int:
        """Largest clique found over the runs (the solvers are deterministic, so all agree)."""
        return max(self.sizes)

    @property
    def median(self) -> float:
        """Median solve time in seconds."""
        return statistics.median(self.seconds)

    @property
    def proven(self) -> bool:
        """Whether every run proved optimality."""
        return all(self.optimal)

    @property
    def any_timeout(self) -> bool:
        """Whether some run hit the time limit."""
        return any(self.timed_out)

    @property
    def upper_bound(self) -> int:
        """The smallest proven upper bound over the runs."""
        return min(self.upper_bounds)


class Runner:
    """Runs solvers with a time limit and caches the runs, so sections can share them.

    A configuration is run ``runs`` times, but only once when a run exceeds ``long_run``
    seconds or hits the time limit (a median of slow runs is not worth the budget).
    """

    def __init__(self, time_limit: float, long_run: float = 10.0) -> None:
        self.time_limit = time_limit
        self.long_run = long_run
        self._cache: dict[tuple[str, str, int | None], Summary] = {}

    def run(
        self,
        key: str,
        graph: accord.Graph | Callable[[], accord.Graph],
        solver: str,
        *,
        threads: int | None,
        runs: int,
    ) -> Summary:
        """At least ``runs`` runs (fewer for slow ones) of ``solver`` on ``graph``, summarised."""
        summary = self._cache.setdefault((key, solver, threads), Summary(solver, threads))
        g: accord.Graph | None = None
        while summary.runs < runs and summary.error is None:
            if summary.runs and (summary.any_timeout or max(summary.seconds) > self.long_run):
                break
            if g is None:
                g = graph() if callable(graph) else graph
            try:
                r = accord.max_clique(g, solver=solver, time_limit=self.time_limit, threads=threads)
            except accord.AccordError as e:
                summary.error = type(e).__name__
                log(f"  {key}: {solver}: {type(e).__name__}: {e}")
                return summary
            summary.sizes.append(r.size)
            summary.seconds.append(r.seconds)
            summary.optimal.append(r.optimal)
            summary.timed_out.append(r.timed_out)
            summary.upper_bounds.append(r.upper_bound)
        if summary.error is not None:
            return summary
        t = "" if threads is None else f" threads={threads}"
        status = "timeout" if summary.any_timeout else ("optimal" if summary.proven else "")
        log(
            f"  {key}: {solver}{t}: size {summary.size} {status} "
            f"median {fmt_seconds(summary.median)} s over {summary.runs} run(s)"
        )
        return summary


def runs_report_main(
    name: str,
    doc: str | None,
    runs_default: int,
    run: Callable[[int, str | None], str],
    argv: list[str] | None,
    errors: tuple[type[Exception], ...] = (DataMissingError,),
) -> int:
    """The command line of a one-report benchmark: ``--runs``, ``--data``, ``--out``.

    Calls ``run(runs, data)`` and prints or writes the markdown it returns; the errors in
    ``errors`` are one line on stderr and exit code 2.
    """
    import argparse

    ap = argparse.ArgumentParser(prog=f"python -m benchmarks.{name}", description=doc)
    ap.add_argument("--runs", type=int, default=runs_default, help=f"runs (default {runs_default})")
    ap.add_argument("--data", help="data folder (default: $ACCORD_DATA or ../shared/data)")
    ap.add_argument("--out", help="write the markdown report here (default: stdout)")
    args = ap.parse_args(argv)
    if args.runs < 1:
        ap.error("--runs must be at least 1")
    try:
        report = run(args.runs, args.data)
    except errors as e:
        print(f"benchmarks.{name}: error: {e}", file=sys.stderr)
        return 2
    if args.out:
        Path(args.out).write_text(report, encoding="utf-8")
        log(f"wrote {args.out}")
    else:
        sys.stdout.write(report)
    return 0
