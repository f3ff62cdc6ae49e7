"""The ``accord`` command. It only parses arguments and calls the Python API.

Exit codes: 0 on success, 2 on bad input (an unreadable or malformed file, a bad argument),
with a one-line message on stderr, 3 when ``accord register`` rejects its result as
unreliable (one line on stderr gives the reason; ``--json`` still prints the result), 1 on an
internal failure (and for ``accord demo``, a failed registration), 130 on Ctrl-C (one line,
``accord: interrupted``). With ``--json`` the only thing on stdout is one JSON object; progress
and warnings go to stderr.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
import warnings
from typing import Any, NoReturn, TextIO

import accord

# The commands import what they need inside their function (accord's own names load lazily),
# so that `accord maxclique` and `accord cores` start without numpy, scipy or the matching layer.

__all__ = ["main"]

EXIT_OK, EXIT_INTERNAL, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130
EXIT_REJECTED = 3  # a registration rejected as unreliable (DESIGN.md)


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
    try:
        return _main(argv)
    except KeyboardInterrupt:
        # Ctrl-C anywhere in the command (start-up imports included): one line, no traceback.
        print("accord: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


def _main(argv: list[str] | None) -> int:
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
    except (OSError, _BadArgument) as e:
        return _fail(e, EXIT_BAD_INPUT)
    except accord.AccordError as e:
        # accord's errors that blame the input are ValueErrors too (accord.errors)
        return _fail(e, EXIT_BAD_INPUT if isinstance(e, ValueError) else EXIT_INTERNAL)
    except ValueError as e:  # not one of accord's: a failure of accord, not of the input
        return _fail(e, EXIT_INTERNAL)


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
    mc.add_argument("--threads", type=_threads, metavar="N", help="worker threads (default: all)")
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

    ma = sub.add_parser(
        "match",
        help="match two 2-D point sets (Delaunay graphs)",
        description="Match the Delaunay graphs of two point sets. --method joint runs the "
        "joint matching + two-way clustering SDP of Krahn et al. 2021 (2-D or 3-D points; "
        "settings by "
        "--set: numbers k, max_dim, threshold, band, cluster_weight, tries, seed, support, "
        "eps; true/false refine, decompose, split; names solver (clarabel, scs, mosek), "
        "coupling (joint, paper, none), relaxation (embedding, schellewald)), joint-match "
        "the same SDP without the clustering.",
    )
    ma.add_argument("points1", metavar="POINTS1", help="(n1, 2) points: .npy or text rows 'x y'")
    ma.add_argument("points2", metavar="POINTS2", help="(n2, 2) points: .npy or text rows 'x y'")
    ma.add_argument(
        "--method",
        default="rrwm",
        help="method (see accord.matching.methods()), or joint / joint-match",
    )
    ma.add_argument(
        "--sigma", type=float, default=2500.0, help="edge affinity scale sigma^2 (default 2500)"
    )
    ma.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a method setting (repeatable); VALUE is a number (joint / joint-match also "
        "take true/false flags and names, see above)",
    )
    ma.add_argument(
        "--two-opt",
        action="store_true",
        help="polish the method's matching by 2-opt exchanges (accord.matching.two_opt); "
        "the joint methods polish by default (--set refine=false turns it off)",
    )
    ma.add_argument("--json", action="store_true", help="print one JSON object")
    ma.set_defaults(run=_match)

    rg = sub.add_parser(
        "register",
        help="register two point clouds (or one correspondence file)",
        description="Estimate T_target_source from two point-cloud files (PLY, PCD, XYZ, "
        "NPY, KITTI .bin) by FPFH correspondences and a maximum clique; or, with "
        "--correspondences, from one file of putative correspondences. Progress goes to "
        "stderr, one line per stage.",
    )
    rg.add_argument("source", metavar="SOURCE", nargs="?", help="source point cloud file")
    rg.add_argument("target", metavar="TARGET", nargs="?", help="target point cloud file")
    rg.add_argument(
        "--correspondences",
        metavar="FILE",
        help="text or .npy rows 'xs ys zs xt yt zt' (instead of SOURCE TARGET)",
    )
    rg.add_argument("--voxel", type=float, metavar="V", help="voxel size (default: automatic)")
    rg.add_argument(
        "--noise-bound", type=float, metavar="B", help="noise bound (default: the voxel size)"
    )
    rg.add_argument("--k", type=int, default=1, help="candidates per source point (default 1)")
    rg.add_argument(
        "--no-mutual", action="store_true", help="do not require mutual nearest neighbours"
    )
    rg.add_argument("--ratio", type=float, help="Lowe's ratio test threshold, e.g. 0.9")
    rg.add_argument("--solver", default="exact", help="clique solver (default exact)")
    rg.add_argument(
        "--time-limit",
        type=float,
        default=10.0,
        metavar="S",
        help="time limit of the graph and clique stages together (10 s)",
    )
    rg.add_argument("--icp", action="store_true", help="finish with point-to-plane ICP")
    rg.add_argument("--no-refine", action="store_true", help="skip the GNC-TLS refinement")
    rg.add_argument("--threads", type=_threads, metavar="N", help="worker threads (default: all)")
    rg.add_argument(
        "--drop-invalid",
        action="store_true",
        help="skip points (or correspondences) with NaN/infinite coordinates",
    )
    rg.add_argument("-o", "--output", metavar="T.txt", help="write the 4x4 transform here")
    rg.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    rg.add_argument("--json", action="store_true", help="print one JSON object")
    rg.set_defaults(run=_register)

    de = sub.add_parser(
        "demo",
        help="register a synthetic scene end to end, then run every solver on its graph",
    )
    de.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    de.add_argument("--points", type=int, default=20000, help="points per scan (default 20000)")
    de.add_argument(
        "--outlier-ratio", type=float, default=0.05, help="clutter fraction (default 0.05)"
    )
    de.add_argument("--time-limit", type=float, metavar="S", help="per-solver limit in seconds")
    de.add_argument("--json", action="store_true", help="print one JSON object")
    de.set_defaults(run=_demo)

    from accord.batch._cli import add_parser as _add_batch_parser

    _add_batch_parser(sub)
    return p


def _threads(text: str) -> int:
    """``--threads N``, checked at parse time by the rule of every ``threads=`` argument."""
    from accord import _core

    try:
        count = _core.check_threads(int(text))
    except ValueError as e:  # not an integer, or out of range (SolverSettingError)
        raise argparse.ArgumentTypeError(
            str(e) if isinstance(e, accord.AccordError) else f"not an integer: {text!r}"
        ) from None
    assert count is not None
    return count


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
    from accord.clique import solve_to_dict

    settings = dict(_parse_setting(item) for item in args.set)
    g = _read(args)
    # the numpy-free form of accord.max_clique: the same checks, errors and values
    r = solve_to_dict(g, args.solver, time_limit=args.time_limit, threads=args.threads, **settings)
    if args.json:
        _print_json({"n": g.n, "m": g.m, **r})
    else:
        status = "optimal" if r["optimal"] else f"upper bound {r['upper_bound']}"
        if r["timed_out"]:
            status += ", time limit reached"
        print(f"graph: n = {g.n}, m = {g.m}")
        print(f"{r['solver']}: clique of size {r['size']} ({status}) in {r['seconds']:.3f} s")
        print("vertices (0-based):", " ".join(map(str, r["vertices"])))
    return EXIT_OK


def _match(args: argparse.Namespace) -> int:
    import accord.matching

    if args.method in ("joint", "joint-match"):
        if args.two_opt:
            raise _BadArgument("--two-opt: the joint methods polish by default (refine=true)")
        return _match_joint(args)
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
    out = {"n1": K.n1, "n2": K.n2, **r.to_dict()}
    if args.two_opt:
        t0 = time.perf_counter()
        polished = accord.matching.two_opt(K, r.assignment)
        out["two_opt"] = {
            "method_assignment": out["assignment"],
            "method_objective": r.objective,
            "seconds": time.perf_counter() - t0,
        }
        out["assignment"], out["objective"] = polished.tolist(), K.objective(polished)
    if args.json:
        _print_json(out)
    else:
        print(f"G1: {K.n1} points, G2: {K.n2} points, K: {K.nnz} non-zeros")
        print(
            f"{r.method}: objective {r.objective:.6g} in {r.seconds * 1e3:.2f} ms "
            f"({r.iterations} iterations{'' if r.converged else ', not converged'})"
        )
        if args.two_opt:
            print(
                f"2-opt: objective {out['objective']:.6g} "
                f"in {out['two_opt']['seconds'] * 1e3:.2f} ms"
            )
        print("assignment (node of POINTS2 for each node of POINTS1, -1 = none):")
        print(" ".join(map(str, out["assignment"])))
    return EXIT_OK


_JOINT_INT = ("k", "max_dim", "band", "tries", "seed", "support")
_JOINT_FLOAT = ("threshold", "cluster_weight", "eps")
_JOINT_BOOL = ("refine", "decompose", "split")
_JOINT_WORD = ("solver", "coupling", "relaxation")
_JOINT_MATCH_ONLY = ("cluster_weight", "tries", "seed", "decompose", "coupling", "relaxation")


def _joint_settings(args: argparse.Namespace) -> dict[str, Any]:
    """``--set`` items of joint / joint-match: numbers, true/false flags and names."""
    kw: dict[str, Any] = {}
    keys: tuple[str, ...] = _JOINT_INT + _JOINT_FLOAT + _JOINT_BOOL + _JOINT_WORD
    if args.method == "joint-match":
        keys = tuple(k for k in keys if k not in _JOINT_MATCH_ONLY)
    for item in args.set:
        key, sep, text = item.partition("=")
        if not sep or not key:
            raise _BadArgument(f"--set {item!r}: expected KEY=VALUE")
        if key not in keys:
            known = ", ".join(keys)
            raise _BadArgument(f"--set {key}: not a setting of {args.method} (known: {known})")
        if key in _JOINT_WORD:
            kw[key] = text
            continue
        _, value = _parse_setting(item)
        if key in _JOINT_BOOL:
            if not isinstance(value, bool):
                raise _BadArgument(f"--set {item!r}: {key} is true or false")
            kw[key] = value
        elif isinstance(value, bool):
            raise _BadArgument(f"--set {item!r}: {key} is a number")
        elif key in _JOINT_INT:
            if int(value) != value:
                raise _BadArgument(f"--set {key}={value}: {key} is an integer")
            kw[key] = int(value)
        else:
            kw[key] = float(value)
    return kw


def _match_joint(args: argparse.Namespace) -> int:
    import accord.matching

    kw = _joint_settings(args)
    p1 = accord.matching.load_points(args.points1, dims=(2, 3))
    p2 = accord.matching.load_points(args.points2, dims=(2, 3))
    if args.method == "joint":
        r = accord.matching.joint(p1, p2, sigma=args.sigma, **kw)
    else:
        r = accord.matching.joint_match(p1, p2, sigma=args.sigma, **kw)
    if args.json:
        _print_json({"n1": len(p1), "n2": len(p2), **r.to_dict()})
        return EXIT_OK
    print(f"G1: {len(p1)} points, G2: {len(p2)} points, embedding dims {list(r.dims)}")
    print(
        f"{args.method}: objective {r.objective:.6g} in {r.seconds:.2f} s "
        f"(SDP {r.sdp_seconds:.2f} s, {r.status})"
    )
    print("assignment (node of POINTS2 for each node of POINTS1, -1 = none):")
    print(" ".join(map(str, r.assignment.tolist())))
    if r.clusters1 is not None and r.clusters2 is not None:
        print("clusters of POINTS1:", " ".join(map(str, r.clusters1.tolist())))
        print("clusters of POINTS2:", " ".join(map(str, r.clusters2.tolist())))
    return EXIT_OK


def _cores(args: argparse.Namespace) -> int:
    from accord.cores import core_summary  # numpy-free

    g = _read(args)
    c = core_summary(g)
    histogram = c["core_histogram"].items()
    if args.json:
        _print_json(
            {
                "n": g.n,
                "m": g.m,
                "degeneracy": c["degeneracy"],
                "clique_tail": c["clique_tail"],
                "core_histogram": {str(k): count for k, count in histogram},
            }
        )
    else:
        print(f"graph: n = {g.n}, m = {g.m}")
        print(f"degeneracy: {c['degeneracy']} (clique number <= {c['degeneracy'] + 1})")
        print(f"clique found while peeling: {c['clique_tail']} vertices")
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


def _register(args: argparse.Namespace) -> int:
    from accord.registration import load_correspondences

    progress = None if args.quiet else True
    common = {
        "solver": args.solver,
        "time_limit": args.time_limit,
        "refine": not args.no_refine,
        "threads": args.threads,
        "progress": progress,
        "drop_non_finite": args.drop_invalid,
    }
    if args.correspondences is not None:
        if args.source is not None or args.target is not None:
            raise _BadArgument("give SOURCE TARGET or --correspondences FILE, not both")
        if args.noise_bound is None:
            raise _BadArgument("--correspondences needs --noise-bound")
        for flag, used in (("--voxel", args.voxel is not None), ("--icp", args.icp)):
            if used:
                raise _BadArgument(f"{flag} does not apply to --correspondences")
        data = load_correspondences(args.correspondences)
        r = accord.register_correspondences(data[:, :3], data[:, 3:], args.noise_bound, **common)
    else:
        if args.source is None or args.target is None:
            raise _BadArgument("give SOURCE and TARGET point cloud files (or --correspondences)")
        r = accord.register(
            args.source,
            args.target,
            voxel=args.voxel,
            noise_bound=args.noise_bound,
            k=args.k,
            mutual=not args.no_mutual,
            ratio=args.ratio,
            icp=args.icp,
            **common,
        )
    T = r.T_target_source
    if args.output is not None:
        import numpy as np

        np.savetxt(args.output, T, fmt="%.10g")
    if args.json:
        _print_json(r.to_dict())
    else:
        status = "optimal" if r.clique.optimal else "not proven optimal"
        print(
            f"clique: {r.clique.size} of {len(r.correspondences)} associations ({status}), "
            f"{len(r.inliers)} inliers, {r.timings['total']:.3f} s"
        )
        verdict = "accepted" if r.accepted else "REJECTED"
        print(f"decision: {verdict} (confidence {r.confidence:.6g})")
        print("T_target_source:")
        for row in T:
            print("  " + " ".join(f"{x:>13.8f}" for x in row))
    if not r.accepted:
        sys.stdout.flush()
        print(f"accord: rejected: {' '.join(r.reason.split())}", file=sys.stderr)
        return EXIT_REJECTED
    return EXIT_OK


def _demo(args: argparse.Namespace) -> int:
    start = time.perf_counter()
    source, target, T_gt = accord.synthetic_scene(
        args.points, outlier_ratio=args.outlier_ratio, seed=args.seed
    )
    made = time.perf_counter() - start
    reg = accord.register(source, target, progress=None if args.json else True)
    re = accord.rotation_error_deg(reg.T_target_source, T_gt)
    te = accord.translation_error(reg.T_target_source, T_gt)
    ok = accord.registration_success(
        reg.T_target_source, T_gt, max_rotation_deg=5.0, max_translation=0.05
    )
    # every solver on the registration's consistency graph
    pairs = reg.correspondences
    g = accord.consistency_graph(
        reg.source_points[pairs[:, 0]],
        reg.target_points[pairs[:, 1]],
        reg.noise_bound,
        endpoints=pairs,
    )
    rows: list[dict[str, Any]] = []
    for name in accord.solvers():
        r = accord.max_clique(g, name, time_limit=args.time_limit)
        row = r.to_dict()
        del row["vertices"]
        rows.append(row)
    if args.json:
        _print_json(
            {
                "scene": {"points": [len(source), len(target)], "seed": args.seed},
                "registration": reg.to_dict(),
                "rotation_error_deg": re,
                "translation_error": te,
                "success": ok,
                "graph": {"n": g.n, "m": g.m},
                "solvers": rows,
            }
        )
        return EXIT_OK if ok else EXIT_INTERNAL
    print(
        f"scene: two scans of a random terrain, {len(source):,} and {len(target):,} points, "
        f"{args.outlier_ratio:.0%} clutter, a random rigid motion (seed {args.seed}, "
        f"made in {made * 1e3:.0f} ms)"
    )
    print(
        f"registration: rotation error {re:.3f} deg, translation error {te:.4f} "
        f"({'success' if ok else 'FAILURE'}: RE < 5 deg, TE < 0.05), "
        f"{reg.timings['total'] * 1e3:.0f} ms end to end"
    )
    print(
        f"\nevery solver on its consistency graph (n = {g.n}, m = {g.m:,}, "
        f"density {g.density:.3f}):"
    )
    header = f"{'solver':<16} {'size':>5} {'optimal':>8} {'bound':>6} {'ms':>9}"
    print(header)
    print("-" * len(header))
    for row in rows:
        print(
            f"{row['solver']:<16} {row['size']:>5} {'yes' if row['optimal'] else 'no':>8} "
            f"{row['upper_bound']:>6} {row['seconds'] * 1e3:>9.2f}"
        )
    # the demo is the newcomer's check that the install works: a failed registration fails it
    return EXIT_OK if ok else EXIT_INTERNAL


def _print_json(obj: dict[str, Any]) -> None:
    json.dump(obj, sys.stdout)
    sys.stdout.write("\n")
