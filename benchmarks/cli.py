"""Command line of the benchmarks: ``python -m benchmarks maxclique [--quick] [--out FILE]``."""

from __future__ import annotations

import argparse
import shlex
import sys

from ._common import DataMissingError


def main(argv: list[str] | None = None) -> int:
    """Parse the arguments, run the benchmark and write its report; return the exit code."""
    from . import maxclique

    parser = argparse.ArgumentParser(
        prog="python -m benchmarks", description="Regenerate accord's benchmark tables."
    )
    sub = parser.add_subparsers(dest="benchmark", required=True)
    mc = sub.add_parser("maxclique", help="maximum-clique solvers (BENCHMARK.md)")
    mc.add_argument("--quick", action="store_true", help="small subset, one run each")
    mc.add_argument(
        "--out",
        default="BENCHMARK-maxclique.md",
        help="markdown report to write ('-' for stdout; default %(default)s)",
    )
    mc.add_argument("--data", help="data folder (default $ACCORD_DATA or <repo>/../shared/data)")
    mc.add_argument(
        "--time-limit", type=float, default=60.0, help="seconds per solver run (default 60)"
    )
    mc.add_argument(
        "--hard-limit",
        type=float,
        default=10.0,
        help="seconds per run for the other exact columns where `exact` t=1 timed out (default 10)",
    )
    mc.add_argument(
        "--baseline-limit",
        type=float,
        default=20.0,
        help="seconds per run of the textbook exact baselines mcq and parra_bustos (default 20)",
    )
    mc.add_argument(
        "--sections",
        default=",".join(maxclique.SECTIONS),
        help=f"comma-separated subset of {','.join(maxclique.SECTIONS)} (default: all)",
    )
    args = parser.parse_args(argv)
    sections = tuple(s.strip() for s in args.sections.split(",") if s.strip())
    unknown = [s for s in sections if s not in maxclique.SECTIONS]
    if unknown:
        parser.error(f"unknown section(s) {unknown}; choose from {list(maxclique.SECTIONS)}")
    if min(args.time_limit, args.hard_limit, args.baseline_limit) <= 0:
        parser.error("--time-limit, --hard-limit and --baseline-limit must be positive")
    command = shlex.join(
        ["python", "-m", "benchmarks", *sys.argv[1:]]
        if argv is None
        else ["python", "-m", "benchmarks", *argv]
    )
    try:
        report = maxclique.run(
            quick=args.quick,
            data=args.data,
            time_limit=args.time_limit,
            hard_limit=args.hard_limit,
            baseline_limit=args.baseline_limit,
            sections=sections,
            command=command,
        )
    except DataMissingError as e:
        print(f"benchmarks: {e}", file=sys.stderr)
        return 2
    maxclique.write(report, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
