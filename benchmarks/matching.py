"""CMU House/Hotel graph-matching benchmark (the FGM protocol) and a 1,000-node sparse run.

Protocol (FGM ``cmumAsgPair`` tag 1, and §5 of Krahn, Bernard & Golyanik, "Convex Joint
Graph Matching and Clustering via Semidefinite Relaxations", 3DV 2021): 30 landmarks,
every frame pair
``(i, i + gap)`` for ``gap = 0, 10, ..., 100``, the node order of the second frame randomly
permuted (seeded), Delaunay graphs, edge affinity ``exp(-(d1 - d2)^2 / 2500)``, no node
affinity. Reported per gap and method: the mean matching accuracy over all pairs (and over
the first 10 pairs, the 3DV subset), the mean objective ratio to the ground truth, and the
median solver time per pair (discretisation included; building ``K`` is timed separately).
FGM-U/FGM-D run on the factorized form of the same ``K`` (the graphs and ``Kq``), every other
method on its CSR form.

Further sections: Schellewald & Schnörr's SDP on 10-landmark sub-problems (the first 10
pairs per gap; a 30-node pair is a PSD block of side 901), a CPU-time comparison with
pygmtools on the same ``K`` (when it is installed), and a 1,000-node sparse run with its peak
memory. ``--out FILE.md`` writes the markdown section, ``--plots DIR`` the PNGs (matplotlib).

Run ``python -m benchmarks.matching [--data DIR] [--sequence house,hotel] [--out MD]
[--plots DIR] [--pygmtools] [--schellewald] [--json OUT]``.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import resource
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

import accord.matching as M

from ._common import log, machine_info, md_table

__all__ = [
    "cmu_benchmark",
    "large_benchmark",
    "main",
    "plot_cmu",
    "pygmtools_comparison",
    "schellewald_benchmark",
]

CLASSIC = [
    "ga",
    "ga-fgm",
    "pm",
    "pm-zass",
    "sm",
    "smac",
    "ipfp",
    "ipfp-s",
    "rrwm",
    "sgm",
    "fgm-u",
    "fgm-d",
]
"""The Fig. 5 methods (the paper's list, plus SGM and the variants FGM's benchmark runs)."""

TITLE = "Graph matching: CMU House/Hotel (Fig. 5 of Krahn et al. 2021, FGM protocol)"

VARIANTS: dict[str, tuple[str, dict[str, float]]] = {
    # FGM's benchmark GA (Cour's gmPosCGrad) scales K to entries summing to n1 n2 first;
    # the same beta schedule then runs at another effective temperature
    "ga-fgm": ("ga", {"normalize": 1}),
    # Zass & Shashua's own projection (nearestDSmax_RE, precision 0.01), as FGM runs PM
    "pm-zass": ("pm", {"projection": 1}),
}
"""Benchmark rows that are a method with non-default settings: ``name: (method, settings)``."""

PUBLISHED_HOUSE = {
    # FGM's committed result files (all pairs), see shared/notes/joint-matching-sdp.md §3
    "sm": [1, 0.985, 0.979, 0.957, 0.931, 0.914, 0.890, 0.826, 0.749, 0.637],
    "ipfp": [1, 1, 1, 0.998, 0.991, 1, 0.990, 0.987, 0.974, 0.956],
    "rrwm": [1, 1, 1, 1, 1, 1, 1, 1, 1, 0.997],
    "fgm-u": [1.0] * 10,
    "fgm-d": [1.0] * 10,
}
PUBLISHED_HOTEL = {
    "sm": [1, 0.946, 0.900, 0.800, 0.685, 0.526, 0.393, 0.309, 0.229, 0.164],
    "ipfp": [1, 0.999, 0.998, 0.992, 0.990, 0.969, 0.862, 0.816, 0.660, 0.439],
    "rrwm": [1, 1, 1, 1, 0.998, 0.993, 0.986, 0.963, 0.737, 0.421],
    "fgm-u": [1, 1, 1, 1, 0.999, 0.999, 0.986, 0.966, 0.805, 0.415],
}
PUBLISHED_HOUSE_GAP90 = {
    "ga": 0.537,
    "ga-fgm": 0.537,
    "pm": 0.489,
    "pm-zass": 0.489,
    "smac": 0.889,
}
"""FGM's published House accuracy at gap 90 (all pairs) for the methods without a full row."""
PUBLISHED_HOUSE_FIRST10_SM = [1, 0.993, 0.947, 0.870, 0.767, 0.677, 0.700, 0.677, 0.620, 0.610]


def cmu_benchmark(
    frames: np.ndarray,
    methods: list[str],
    gaps: list[int],
    seed: int = 0,
    sigma: float = 2500.0,
) -> dict[str, Any]:
    """Run every method on every frame pair of every gap; return per-gap summaries.

    Times are the solver's wall clock (``MatchResult.seconds``) and the process CPU time
    (user + sys, ``time.process_time``) around the call, per pair.
    """
    rng = np.random.default_rng(seed)
    out: dict[str, Any] = {"gaps": gaps, "methods": {}, "build_ms": []}
    per: dict[str, dict[str, list[list[float]]]] = {
        m: {"acc": [], "ratio": [], "ms": [], "cpu_ms": []} for m in methods
    }
    fgm = any(m.startswith("fgm") for m in methods)
    for gap in gaps:
        pairs = [(i, i + gap) for i in range(len(frames) - gap)]
        cur: dict[str, dict[str, list[float]]] = {
            m: {"acc": [], "ratio": [], "ms": [], "cpu_ms": []} for m in methods
        }
        for i, j in pairs:
            n = frames.shape[1]
            perm = rng.permutation(n)  # node a of G2 is landmark perm[a]
            truth = np.argsort(perm)
            t0 = time.perf_counter()
            K = M.delaunay_affinity(frames[i], frames[j][perm], sigma=sigma)
            out["build_ms"].append((time.perf_counter() - t0) * 1e3)
            Kf = (
                M.delaunay_affinity(frames[i], frames[j][perm], sigma=sigma, factorized=True)
                if fgm
                else K
            )
            best = K.objective(truth)
            for m in methods:
                base, settings = VARIANTS.get(m, (m, {}))
                c0 = time.process_time()
                Km = Kf if m.startswith("fgm") else K
                r = M.solve(Km, Km.n1, Km.n2, base, **settings)
                cpu = time.process_time() - c0
                cur[m]["acc"].append(M.accuracy(r.assignment, truth))
                cur[m]["ratio"].append(r.objective / best)
                cur[m]["ms"].append(r.seconds * 1e3)
                cur[m]["cpu_ms"].append(cpu * 1e3)
        for m in methods:
            for key in per[m]:
                per[m][key].append(cur[m][key])
        log(f"gap {gap}: " + ", ".join(f"{m} {np.mean(cur[m]['acc']):.3f}" for m in methods))
    for m in methods:
        out["methods"][m] = {
            "acc": [float(np.mean(a)) for a in per[m]["acc"]],
            "acc_first10": [float(np.mean(a[:10])) for a in per[m]["acc"]],
            "ratio": [float(np.mean(r)) for r in per[m]["ratio"]],
            "ratio_first10": [float(np.mean(r[:10])) for r in per[m]["ratio"]],
            "median_ms": float(statistics.median(x for g in per[m]["ms"] for x in g)),
            "median_cpu_ms": float(statistics.median(x for g in per[m]["cpu_ms"] for x in g)),
            "pairs": [len(a) for a in per[m]["acc"]],
        }
    out["median_build_ms"] = float(statistics.median(out.pop("build_ms")))
    return out


def schellewald_benchmark(
    frames: np.ndarray,
    gaps: list[int],
    pairs_per_gap: int = 10,
    nodes: int = 10,
    solver: str = "SCS",
    others: tuple[str, ...] = ("rrwm", "fgm-d"),
    seed: int = 0,
) -> dict[str, Any]:
    """Schellewald's SDP on the first ``nodes`` landmarks of the first pairs of every gap.

    The same sub-problems (Delaunay graphs of the ``nodes`` landmarks) go to ``others`` for
    comparison. Reports mean m-acc, mean objective ratio to the ground truth, mean
    (bound - objective) / objective of the SDP, and median CPU seconds per pair.
    """
    rng = np.random.default_rng(seed)
    names = ["schellewald", *others]
    res: dict[str, Any] = {"gaps": gaps, "nodes": nodes, "solver": solver, "methods": {}}
    acc: dict[str, list[list[float]]] = {m: [] for m in names}
    ratio: dict[str, list[list[float]]] = {m: [] for m in names}
    cpu: dict[str, list[float]] = {m: [] for m in names}
    gapped: list[float] = []
    for gap in gaps:
        ga: dict[str, list[float]] = {m: [] for m in names}
        gr: dict[str, list[float]] = {m: [] for m in names}
        for i in range(min(pairs_per_gap, len(frames) - gap)):
            perm = rng.permutation(nodes)
            truth = np.argsort(perm)
            P, Q = frames[i][:nodes], frames[i + gap][:nodes][perm]
            K = M.delaunay_affinity(P, Q)
            Kf = M.delaunay_affinity(P, Q, factorized=True)
            best = K.objective(truth)
            for m in names:
                c0 = time.process_time()
                if m == "schellewald":
                    r: M.MatchResult = M.schellewald(K, solver=solver)
                    assert isinstance(r, M.SdpMatchResult)
                    gapped.append((r.bound - r.objective) / max(r.objective, 1e-12))
                else:
                    r = M.solve(Kf if m.startswith("fgm") else K, method=m)
                cpu[m].append(time.process_time() - c0)
                ga[m].append(M.accuracy(r.assignment, truth))
                gr[m].append(r.objective / best)
        for m in names:
            acc[m].append(ga[m])
            ratio[m].append(gr[m])
        log(f"schellewald gap {gap}: " + ", ".join(f"{m} {np.mean(ga[m]):.3f}" for m in names))
    for m in names:
        res["methods"][m] = {
            "acc": [float(np.mean(a)) for a in acc[m]],
            "ratio": [float(np.mean(r)) for r in ratio[m]],
            "median_cpu_s": float(statistics.median(cpu[m])),
        }
    res["mean_relative_gap"] = float(np.mean(gapped))
    res["max_relative_gap"] = float(np.max(gapped))
    return res


def _peak_rss_mb() -> float:
    """Peak resident set size of this process so far, in MiB (Linux: ru_maxrss in KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def large_benchmark(
    n: int, methods: list[str], seed: int = 0, factorized: bool = False
) -> dict[str, Any]:
    """Match ``n`` random points (Delaunay, sparse K) to a permuted, jittered copy.

    ``factorized=True`` also runs the methods on the factorized form of the same ``K``.
    ``peak_rss_mb`` is the process's peak RSS after each stage (an upper bound on the stage's
    own use: it includes everything the process did before).
    """
    rng = np.random.default_rng(seed)
    side = 30.0 * np.sqrt(n)  # keeps the mean edge length near CMU's (~50 px) scale
    P = rng.uniform(0, side, (n, 2))
    perm = rng.permutation(n)
    Q = P[perm] + rng.normal(0, 0.5, (n, 2))
    truth = np.argsort(perm)
    forms = ["sparse", "factorized"] if factorized else ["sparse"]
    res: dict[str, Any] = {"n": n, "forms": {}}
    for form in forms:
        t0 = time.perf_counter()
        K = M.delaunay_affinity(P, Q, factorized=form == "factorized")
        build = time.perf_counter() - t0
        d: dict[str, Any] = {"build_s": build, "methods": {}, "rss_after_build_mb": _peak_rss_mb()}
        if form == "sparse":
            res["nnz"] = K.nnz
            res["build_s"] = build
        for m in methods:
            c0 = time.process_time()
            r = M.solve(K, method=m)
            d["methods"][m] = {
                "acc": M.accuracy(r.assignment, truth),
                "seconds": r.seconds,
                "cpu_s": time.process_time() - c0,
                "iterations": r.iterations,
                "peak_rss_mb": _peak_rss_mb(),
            }
        res["forms"][form] = d
        del K
    res["methods"] = res["forms"]["sparse"]["methods"]
    return res


def pygmtools_comparison(
    frames: np.ndarray, gaps: list[int], pairs_per_gap: int = 10, seed: int = 0
) -> dict[str, Any]:
    """CPU time of pygmtools (numpy backend) and accord on the same K, same pairs, same run.

    Per pair and method, ``time.process_time`` (user + sys of the whole process, so BLAS
    threads count) around the whole call: pygmtools' solver on the dense K followed by
    ``pygm.hungarian`` (SM, RRWM; its IPFP returns a permutation), and
    :func:`accord.matching.solve` on the sparse K (Python overhead and LAP included).
    Each call is repeated 3 times and the fastest kept. Requires ``pygmtools``.
    """
    pygm: Any = importlib.import_module("pygmtools")
    pygm.set_backend("numpy")
    rng = np.random.default_rng(seed)
    names = {"sm": pygm.sm, "ipfp": pygm.ipfp, "rrwm": pygm.rrwm}
    ms: dict[str, dict[str, list[float]]] = {m: {"pygmtools": [], "accord": []} for m in names}
    acc: dict[str, dict[str, list[float]]] = {m: {"pygmtools": [], "accord": []} for m in names}

    def cpu_ms(fn: Any, *fargs: Any) -> tuple[float, Any]:
        best, out = float("inf"), None
        for _ in range(3):
            c0 = time.process_time()
            out = fn(*fargs)
            best = min(best, time.process_time() - c0)
        return best * 1e3, out

    for gap in gaps:
        for i in range(min(pairs_per_gap, len(frames) - gap)):
            n = frames.shape[1]
            perm = rng.permutation(n)
            truth = np.argsort(perm)
            K = M.delaunay_affinity(frames[i], frames[i + gap][perm])
            Kd = K.to_dense()[None]
            nn = np.array([n])
            for m, fn in names.items():
                if m == "ipfp":
                    t, X = cpu_ms(fn, Kd, nn, nn)
                else:
                    t, X = cpu_ms(lambda k, a, b, f=fn: pygm.hungarian(f(k, a, b)), Kd, nn, nn)
                ms[m]["pygmtools"].append(t)
                acc[m]["pygmtools"].append(M.accuracy(np.argmax(X[0], axis=1), truth))
                t, r = cpu_ms(M.solve, K, None, None, m)
                ms[m]["accord"].append(t)
                acc[m]["accord"].append(M.accuracy(r.assignment, truth))
    return {
        m: {
            "median_cpu_ms": {k: float(statistics.median(v)) for k, v in ms[m].items()},
            "speedup": statistics.median(ms[m]["pygmtools"]) / statistics.median(ms[m]["accord"]),
            "mean_acc": {k: float(np.mean(v)) for k, v in acc[m].items()},
            "pairs": len(ms[m]["accord"]),
        }
        for m in names
    }


def plot_cmu(res: dict[str, Any], sequence: str, path: Path) -> None:
    """PNG of m-acc and objective ratio against the gap, one line per method."""
    matplotlib: Any = importlib.import_module("matplotlib")
    matplotlib.use("Agg")
    plt: Any = importlib.import_module("matplotlib.pyplot")

    gaps = res["gaps"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for m, d in res["methods"].items():
        axes[0].plot(gaps, d["acc"], marker="o", ms=3, label=m)
        axes[1].plot(gaps, d["ratio"], marker="o", ms=3, label=m)
    axes[0].set(xlabel="frame gap", ylabel="m-acc", title=f"CMU {sequence}: matching accuracy")
    axes[1].set(xlabel="frame gap", ylabel="objective / ground truth", title="objective ratio")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _gap_table(res: dict[str, Any], key: str, timing: bool = True) -> str:
    gaps = res["gaps"]
    headers = ["method", *(str(g) for g in gaps)]
    if timing:
        headers += ["median ms/pair (wall)", "median CPU ms/pair"]
    rows = []
    for m, d in res["methods"].items():
        row = [m, *(f"{a:.3f}" for a in d[key])]
        if timing:
            row += [f"{d['median_ms']:.2f}", f"{d['median_cpu_ms']:.2f}"]
        rows.append(row)
    return md_table(headers, rows)


def _reproduction(res: dict[str, Any], sequence: str) -> list[str]:
    published = PUBLISHED_HOUSE if sequence == "house" else PUBLISHED_HOTEL
    lines = []
    for m, pub in published.items():
        if m in res["methods"]:
            ours = res["methods"][m]["acc"][: len(pub)]
            worst = max(abs(a - b) for a, b in zip(ours, pub))
            lines.append(f"- {m}: max |ours - published| over gaps 0..90 = {worst:.3f}")
    gaps = res["gaps"]
    if sequence == "house" and 90 in gaps:
        for m, pub90 in PUBLISHED_HOUSE_GAP90.items():
            if m in res["methods"]:
                ours90 = res["methods"][m]["acc"][gaps.index(90)]
                lines.append(
                    f"- {m}, gap 90 (the only published value): ours {ours90:.3f}, "
                    f"published {pub90:.3f}, |difference| {abs(ours90 - pub90):.3f}"
                )
    if sequence == "house" and "sm" in res["methods"]:
        f10 = res["methods"]["sm"]["acc_first10"][:10]
        worst = max(abs(a - b) for a, b in zip(f10, PUBLISHED_HOUSE_FIRST10_SM))
        lines.append(f"- sm, first 10 pairs (3DV protocol): max |ours - published| = {worst:.3f}")
    return lines


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    p = argparse.ArgumentParser(prog="python -m benchmarks.matching", description=__doc__)
    p.add_argument("--data", default=os.environ.get("ACCORD_DATA", "../shared/data"))
    p.add_argument("--sequence", default="house,hotel", help="comma-separated: house, hotel")
    p.add_argument("--methods", default=",".join(CLASSIC))
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--large", type=int, default=1000, help="nodes of the sparse run (0: skip)")
    p.add_argument("--pygmtools", action="store_true", help="also time pygmtools on the same K")
    p.add_argument(
        "--schellewald", action="store_true", help="also run the SDP on 10-landmark sub-problems"
    )
    p.add_argument("--out", type=Path, help="write the markdown section to this file")
    p.add_argument("--plots", type=Path, help="write PNG plots into this folder")
    p.add_argument("--json", type=Path, help="also write the results to this file")
    p.add_argument("--title", default=TITLE, help="heading of the markdown section")
    args = p.parse_args(argv)
    methods = args.methods.split(",")
    sequences = [q for q in args.sequence.split(",") if q]
    for q in sequences:
        if q not in ("house", "hotel"):
            p.error(f"unknown sequence {q!r}")
    command = "python -m benchmarks.matching " + " ".join(
        argv if argv is not None else sys.argv[1:]
    )
    md = [f"## {args.title}", ""]
    md += [f"- {k}: {v}" for k, v in machine_info(command)]
    md += [
        "",
        "30 landmarks, all frame pairs (i, i + gap), second frame's nodes randomly permuted, "
        "Delaunay graphs, edge affinity exp(-(d1 - d2)^2 / 2500), no node affinity. m-acc = "
        "fraction of ground-truth matches found; objective ratio = vec(X)ᵀKvec(X) of the answer "
        "over that of the ground truth (> 1: the method found a better-scoring, wrong matching). "
        "FGM-U/FGM-D run on the factorized form of K, the others on CSR. Times per pair: the "
        "solver's wall clock and the process CPU time (user + sys) around `M.solve`, on a "
        "2-core machine shared with other jobs (wall times are inflated by the load, CPU times "
        "much less).",
        "",
    ]
    res: dict[str, Any] = {"seed": args.seed}
    gaps = list(range(0, 101, 10))
    for seq in sequences:
        frames = M.load_cmu(seq, args.data)
        log(f"CMU {seq}: {len(frames)} frames, methods {methods}")
        cmu = cmu_benchmark(frames, methods, gaps, seed=args.seed)
        res[seq] = cmu
        md += [f"### CMU {seq}: m-acc, all pairs", "", _gap_table(cmu, "acc"), ""]
        md += [f"### CMU {seq}: objective ratio, all pairs", "", _gap_table(cmu, "ratio", False)]
        md += ["", f"### CMU {seq}: m-acc, first 10 pairs per gap (the 3DV protocol)", ""]
        md += [_gap_table(cmu, "acc_first10", False), ""]
        md += [f"Reproduction of FGM's published all-pairs numbers ({seq}):", ""]
        md += _reproduction(cmu, seq)
        md += ["", f"Median K build (CSR): {cmu['median_build_ms']:.3f} ms/pair.", ""]
        if args.plots:
            args.plots.mkdir(parents=True, exist_ok=True)
            png = args.plots / f"matching-{seq}.png"
            plot_cmu(cmu, seq, png)
            md += [f"![CMU {seq}: m-acc and objective ratio]({png.name})", ""]
    if args.schellewald:
        frames = M.load_cmu("house", args.data)
        log("Schellewald SDP on 10-landmark CMU House sub-problems")
        sch = schellewald_benchmark(frames, gaps[:10], seed=args.seed)
        res["schellewald"] = sch
        md += [
            "### Schellewald & Schnörr SDP: CMU House, first 10 landmarks, first 10 pairs",
            "",
            f"A 30-node pair is an SDP with a PSD block of side 901 (too slow for 100 pairs "
            f"here), so the relaxation runs on the Delaunay graphs of the first "
            f"{sch['nodes']} landmarks (PSD side {sch['nodes'] ** 2 + 1}), solver "
            f"{sch['solver']}, with RRWM and FGM-D on the same sub-problems. SDP bound vs "
            f"rounded objective: mean relative gap {sch['mean_relative_gap']:.2e}, max "
            f"{sch['max_relative_gap']:.2e}.",
            "",
        ]
        rows = [
            [m, *(f"{a:.3f}" for a in d["acc"]), f"{d['median_cpu_s'] * 1e3:.1f}"]
            for m, d in sch["methods"].items()
        ]
        md += [md_table(["method", *map(str, gaps[:10]), "median CPU ms/pair"], rows), ""]
        rows = [[m, *(f"{a:.3f}" for a in d["ratio"])] for m, d in sch["methods"].items()]
        md += ["Objective ratio:", "", md_table(["method", *map(str, gaps[:10])], rows), ""]
    if args.pygmtools:
        try:
            importlib.import_module("pygmtools")
        except ImportError:
            md += ["### Speed against pygmtools", "", "pygmtools is not installed: skipped.", ""]
        else:
            frames = M.load_cmu("house", args.data)
            log("pygmtools comparison")
            cmp = pygmtools_comparison(frames, gaps[:10], seed=args.seed)
            res["pygmtools"] = cmp
            pyv = importlib.import_module("pygmtools").__version__
            md += [
                "### Speed against pygmtools (CMU House, first 10 pairs of gaps 0..90)",
                "",
                f"pygmtools {pyv}, numpy backend, dense K; accord on the sparse K. Median "
                "CPU ms per 30-node pair (user + sys, best of 3 calls), same pairs, same "
                "process; pygmtools includes its Hungarian step for SM and RRWM.",
                "",
            ]
            rows = []
            for m, d in cmp.items():
                t, a = d["median_cpu_ms"], d["mean_acc"]
                rows.append(
                    [
                        m,
                        f"{t['pygmtools']:.2f}",
                        f"{t['accord']:.3f}",
                        f"{d['speedup']:.0f}x",
                        f"{a['pygmtools']:.3f}",
                        f"{a['accord']:.3f}",
                    ]
                )
            headers = ["method", "pygmtools ms", "accord ms", "speed-up"]
            md += [md_table([*headers, "m-acc pygmtools", "m-acc accord"], rows), ""]
    if args.large:
        log(f"{args.large}-node sparse run")
        big = large_benchmark(args.large, ["ipfp", "rrwm"], seed=args.seed, factorized=True)
        res["large"] = big
        md += [
            f"### {big['n']} nodes, sparse K (Delaunay of random points, jittered copy)",
            "",
            f"K has {big['nnz']:,} non-zeros (a dense K would have {big['n'] ** 4:,} entries, "
            f"{big['n'] ** 4 * 8 / 2**40:.1f} TiB); CSR built in {big['build_s']:.2f} s. Peak "
            "RSS is the process's (cumulative) maximum after each step.",
            "",
        ]
        rows = []
        for form, d in big["forms"].items():
            for m, r in d["methods"].items():
                rows.append(
                    [
                        form,
                        m,
                        f"{r['acc']:.3f}",
                        f"{r['seconds']:.2f}",
                        f"{r['cpu_s']:.2f}",
                        r["iterations"],
                        f"{r['peak_rss_mb']:.0f}",
                    ]
                )
        headers = ["K form", "method", "m-acc", "wall s", "CPU s", "iterations"]
        md += [md_table([*headers, "peak RSS MiB"], rows), ""]
    text = "\n".join(md) + "\n"
    print(text)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text)
    if args.json:
        args.json.write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
