"""The ``accord`` command. It only parses arguments and calls the Python API.

Exit codes: 0 on success, 2 on bad input (an unreadable or malformed file, a bad argument),
with a one-line message on stderr, and 1 on an internal failure. With ``--json`` the only
thing on stdout is one JSON object; progress and warnings go to stderr.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
import warnings
from collections import Counter
from typing import Any, NoReturn, TextIO

import accord
import accord.matching

__all__ = ["main"]

EXIT_OK, EXIT_INTERNAL, EXIT_BAD_INPUT = 0, 1, 2


class _BadArgument(Exception):
    """A command-line argument that the parser accepted but the command cannot use."""


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr and exit code 2."""

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(EXIT_BAD_INPUT)


def main(argv: list[str] | None = None) -> int:
    """Run the ``accord`` command with ``argv`` (default ``sys.argv[1:]``); return the exit code.

    Example
    -------
    >>> from accord.cli import main
    >>> main(["solvers"])  # doctest: +SKIP
    0
    """
    args = _parser().parse_args(argv)
    warnings.showwarning = _show_warning
    try:
        code: int = args.run(args)
        sys.stdout.flush()
        return code
    except BrokenPipeError:
        # The reader (e.g. `head`) went away: not an error of ours; silence the final flush.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except (OSError, ValueError, _BadArgument) as e:
        return _fail(e, EXIT_BAD_INPUT)
    except accord.AccordError as e:
        return _fail(e, EXIT_INTERNAL)
    except KeyboardInterrupt:
        return _fail(KeyboardInterrupt("interrupted"), 130)


def _fail(e: BaseException, code: int) -> int:
    if isinstance(e, OSError) and e.filename is not None:
        message = f"{e.filename}: {e.strerror or e}"
    else:
        message = str(e)
    message = " ".join(message.split())  # one line, whatever the error said
    print(f"accord: error: {message}", file=sys.stderr)
    return code


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: TextIO | None = None,
    line: str | None = None,
) -> None:
    print(f"accord: warning: {message}", file=sys.stderr)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="accord", description="Maximum-clique-based robust data association.")
    p.add_argument("--version", action="version", version=f"accord {accord.__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    mc = sub.add_parser("maxclique", help="find a maximum clique of a graph file")
    _graph_arguments(mc)
    mc.add_argument("--solver", default="exact", help="solver name (see `accord solvers`)")
    mc.add_argument("--time-limit", type=float, metavar="S", help="wall-clock limit in seconds")
    mc.add_argument("--threads", type=int, metavar="N", help="worker threads (default: all)")
    mc.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a solver setting (repeatable); VALUE is true/false, an int or a float",
    )
    mc.add_argument("--json", action="store_true", help="print one JSON object")
    mc.set_defaults(run=_maxclique)

    co = sub.add_parser("cores", help="k-core decomposition of a graph file")
    _graph_arguments(co)
    co.add_argument("--json", action="store_true", help="print one JSON object")
    co.set_defaults(run=_cores)

    so = sub.add_parser("solvers", help="list the solvers and their settings")
    so.add_argument("--json", action="store_true", help="print one JSON object")
    so.set_defaults(run=_solvers)

    ma = sub.add_parser("match", help="match two 2-D point sets (Delaunay graphs)")
    ma.add_argument("points1", metavar="POINTS1", help="(n1, 2) points: .npy or text rows 'x y'")
    ma.add_argument("points2", metavar="POINTS2", help="(n2, 2) points: .npy or text rows 'x y'")
    ma.add_argument("--method", default="rrwm", help="method (see accord.matching.methods())")
    ma.add_argument(
        "--sigma", type=float, default=2500.0, help="edge affinity scale sigma^2 (default 2500)"
    )
    ma.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a method setting (repeatable); VALUE is a number",
    )
    ma.add_argument("--json", action="store_true", help="print one JSON object")
    ma.set_defaults(run=_match)

    de = sub.add_parser("demo", help="solve a random consistency graph with every solver")
    de.add_argument("--n", type=int, default=1000, help="number of associations (default 1000)")
    de.add_argument(
        "--inlier-ratio", type=float, default=0.05, help="fraction of inliers (default 0.05)"
    )
    de.add_argument(
        "--density", type=float, default=0.01, help="outlier edge probability (default 0.01)"
    )
    de.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    de.add_argument("--time-limit", type=float, metavar="S", help="per-solver limit in seconds")
    de.add_argument("--json", action="store_true", help="print one JSON object")
    de.set_defaults(run=_demo)
    return p


def _graph_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("graph", metavar="GRAPH", help="graph file (DIMACS, MatrixMarket, edge list)")
    p.add_argument("--format", help="file format (default: from the file name and contents)")


def _read(args: argparse.Namespace) -> accord.Graph:
    return accord.read_graph(args.graph, format=args.format)


def _parse_setting(item: str) -> tuple[str, accord.SettingValue]:
    key, sep, text = item.partition("=")
    if not sep or not key:
        raise _BadArgument(f"--set {item!r}: expected KEY=VALUE")
    lowered = text.strip().lower()
    if lowered in ("true", "false"):
        return key, lowered == "true"
    for kind in (int, float):
        try:
            return key, kind(text)
        except ValueError:
            pass
    raise _BadArgument(f"--set {item!r}: VALUE must be true, false, an integer or a number")


def _maxclique(args: argparse.Namespace) -> int:
    settings = dict(_parse_setting(item) for item in args.set)
    g = _read(args)
    r = accord.max_clique(
        g, args.solver, time_limit=args.time_limit, threads=args.threads, **settings
    )
    if args.json:
        _print_json({"n": g.n, "m": g.m, **r.to_dict()})
    else:
        status = "optimal" if r.optimal else f"upper bound {r.upper_bound}"
        if r.timed_out:
            status += ", time limit reached"
        print(f"graph: n = {g.n}, m = {g.m}")
        print(f"{r.solver}: clique of size {r.size} ({status}) in {r.seconds:.3f} s")
        print("vertices (0-based):", " ".join(map(str, r.vertices.tolist())))
    return EXIT_OK


def _match(args: argparse.Namespace) -> int:
    settings: dict[str, float] = {}
    for item in args.set:
        key, value = _parse_setting(item)
        if isinstance(value, bool):
            raise _BadArgument(f"--set {item!r}: matching settings are numbers")
        settings[key] = value
    p1 = accord.matching.load_points(args.points1)
    p2 = accord.matching.load_points(args.points2)
    # FGM needs the graphs' factors, every other method runs on the CSR form
    fgm = args.method.startswith("fgm")
    K = accord.matching.delaunay_affinity(p1, p2, sigma=args.sigma, factorized=fgm)
    r = accord.matching.solve(K, K.n1, K.n2, args.method, **settings)
    if args.json:
        _print_json({"n1": K.n1, "n2": K.n2, **r.to_dict()})
    else:
        print(f"G1: {K.n1} points, G2: {K.n2} points, K: {K.nnz} non-zeros")
        print(
            f"{r.method}: objective {r.objective:.6g} in {r.seconds * 1e3:.2f} ms "
            f"({r.iterations} iterations{'' if r.converged else ', not converged'})"
        )
        print("assignment (node of POINTS2 for each node of POINTS1, -1 = none):")
        print(" ".join(map(str, r.assignment.tolist())))
    return EXIT_OK


def _cores(args: argparse.Namespace) -> int:
    g = _read(args)
    c = accord.core_decomposition(g)
    histogram = sorted(Counter(c.core.tolist()).items())
    if args.json:
        _print_json(
            {
                "n": g.n,
                "m": g.m,
                "degeneracy": c.degeneracy,
                "clique_tail": c.clique_tail,
                "core_histogram": {str(k): count for k, count in histogram},
            }
        )
    else:
        print(f"graph: n = {g.n}, m = {g.m}")
        print(f"degeneracy: {c.degeneracy} (clique number <= {c.degeneracy + 1})")
        print(f"clique found while peeling: {c.clique_tail} vertices")
        print("core  vertices")
        for k, count in histogram:
            print(f"{k:>4}  {count}")
    return EXIT_OK


def _solvers(args: argparse.Namespace) -> int:
    names = accord.solvers()
    if args.json:
        info = {
            name: {
                "exact": accord.solver_is_exact(name),
                "settings": accord.solver_settings(name),
                "docs": accord.solver_setting_docs(name),
            }
            for name in names
        }
        _print_json({"solvers": info})
        return EXIT_OK
    for name in names:
        print(f"{name} ({'exact' if accord.solver_is_exact(name) else 'heuristic'})")
        docs = accord.solver_setting_docs(name)
        for key, default in accord.solver_settings(name).items():
            print(f"    {key} = {json.dumps(default)}    {docs[key]}")
    return EXIT_OK


def _demo(args: argparse.Namespace) -> int:
    start = time.perf_counter()
    g, planted = accord.random_consistency_graph(
        args.n, inlier_ratio=args.inlier_ratio, density=args.density, seed=args.seed
    )
    made = time.perf_counter() - start
    planted_set = set(planted.tolist())
    rows: list[dict[str, Any]] = []
    for name in accord.solvers():
        r = accord.max_clique(g, name, time_limit=args.time_limit)
        rows.append({**r.to_dict(), "recovered": planted_set <= set(r.vertices.tolist())})
    if args.json:
        for row in rows:
            del row["vertices"]
        _print_json({"n": g.n, "m": g.m, "planted": len(planted), "results": rows})
        return EXIT_OK
    print(
        f"consistency graph: n = {g.n} associations, {len(planted)} inliers "
        f"({args.inlier_ratio:.0%}), m = {g.m} edges, density {g.density:.4f} "
        f"(made in {made * 1e3:.0f} ms, seed {args.seed})"
    )
    header = f"{'solver':<16} {'size':>5} {'optimal':>8} {'bound':>6} {'ms':>9}  recovered"
    print(header)
    print("-" * len(header))
    for row in rows:
        print(
            f"{row['solver']:<16} {row['size']:>5} {'yes' if row['optimal'] else 'no':>8} "
            f"{row['upper_bound']:>6} {row['seconds'] * 1e3:>9.2f}  "
            f"{'yes' if row['recovered'] else 'no'}"
        )
    return EXIT_OK


def _print_json(obj: dict[str, Any]) -> None:
    json.dump(obj, sys.stdout)
    sys.stdout.write("\n")
