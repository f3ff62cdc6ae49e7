"""The ``accord batch`` command: its arguments and its run function.

Kept beside the package so that ``accord/cli.py`` only hooks it in (``add_parser``); nothing
here imports Dask, tqdm or pyarrow until the command runs and needs them.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ..errors import ArgumentError

__all__ = ["EXIT_JOBS_FAILED", "add_parser", "run"]

#: Exit code when the batch ran but some jobs have a failed row (their errors are stored).
EXIT_JOBS_FAILED = 4


def add_parser(subparsers: Any) -> None:
    """Add the ``batch`` command to the ``accord`` command's subparsers."""
    p = subparsers.add_parser(
        "batch",
        help="run a JSON Lines manifest of jobs on a local pool or a Dask cluster",
        description='Run the jobs of MANIFEST (JSON Lines, one {"id", "task", "params"} '
        "object a line; tasks register, register_correspondences, maxclique, match) and store "
        "each result in the SQLite file --db as it finishes. A rerun skips jobs stored with the "
        "same input hash (file contents, settings, accord version), so an interrupted batch "
        "resumes. Exit code 0 when every job has a successful row, 4 when some failed (their "
        "error text is stored), 2 for a bad manifest or argument.",
    )
    p.add_argument("manifest", metavar="MANIFEST", help="JSON Lines file of jobs")
    p.add_argument("--db", required=True, metavar="FILE", help="SQLite result store")
    where = p.add_mutually_exclusive_group()
    where.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on the Dask cluster of this scheduler (e.g. tcp://host:8786); "
        "needs pip install 'accord[dask]'",
    )
    where.add_argument(
        "--dask",
        action="store_true",
        help="run on a new Dask LocalCluster (of --workers processes) instead of the local pool",
    )
    p.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="worker processes of the local pool or LocalCluster (default: the usable cores)",
    )
    p.add_argument("--retry-failed", action="store_true", help="rerun jobs stored as failed")
    p.add_argument(
        "--export",
        metavar="FILE",
        help="then write the whole store as a table: .csv, or .parquet (needs pyarrow)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the ``accord batch`` command; return its exit code."""
    from . import export, read_manifest
    from . import run as run_batch

    if args.workers is not None and args.workers < 1:
        raise ArgumentError(f"--workers {args.workers}: must be at least 1")
    if args.scheduler is not None and args.workers is not None:
        raise ArgumentError(
            "--workers sizes a local pool or LocalCluster, not --scheduler's cluster"
        )
    if args.export is not None and not args.export.lower().endswith((".csv", ".parquet")):
        raise ArgumentError(f"--export {args.export}: the file must end in .csv or .parquet")
    jobs = read_manifest(args.manifest)
    try:
        r = run_batch(
            jobs,
            args.db,
            client=args.scheduler,
            workers=args.workers,
            engine="dask" if args.dask or args.scheduler else "local",
            progress=not args.quiet,
            retry_failed=args.retry_failed,
        )
        exported = None if args.export is None else export(args.db, args.export)
    except ImportError as e:  # an optional dependency (Dask, pyarrow): one line, what to install
        print(f"accord: error: {e}", file=sys.stderr)
        return 2
    failed = r.failed + r.failed_stored
    summary = {
        "jobs": r.jobs,
        "ran": r.ran,
        "skipped": r.skipped,
        "failed": failed,
        "seconds": r.seconds,
        "engine": r.engine,
        "db": str(r.db),
        "run_id": r.run_id,
        "exported": exported,
    }
    if args.json:
        json.dump(summary, sys.stdout)
        sys.stdout.write("\n")
    if not args.quiet:
        extra = f", wrote {exported} rows to {args.export}" if exported is not None else ""
        retry = " (--retry-failed reruns them)" if r.failed_stored else ""
        print(
            f"accord batch: {r.jobs} jobs: {r.ran} ran, {r.skipped} already stored, "
            f"{failed} failed{retry}, {r.seconds:.1f} s on {r.engine}{extra}",
            file=sys.stderr,
        )
    return EXIT_JOBS_FAILED if failed else 0
