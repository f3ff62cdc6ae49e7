"""CMU House/Hotel graph-matching benchmark (the FGM protocol) and a 1,000-node sparse run.

Protocol (FGM ``cmumAsgPair`` tag 1, and 002_…txt §5): 30 landmarks, every frame pair
``(i, i + gap)`` for ``gap = 0, 10, ..., 100``, the node order of the second frame randomly
permuted (seeded), Delaunay graphs, edge affinity ``exp(-(d1 - d2)^2 / 2500)``, no node
affinity. Reported per gap and method: the mean matching accuracy over all pairs (and over
the first 10 pairs, the 3DV subset), the mean objective ratio to the ground truth, and the
median solver time per pair (discretisation included; building ``K`` is timed separately).

Run ``python -m accord.bench.matching [--data DIR] [--sequence house] [--json OUT]``.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

import accord.matching as M

__all__ = ["cmu_benchmark", "large_benchmark", "main"]

PUBLISHED_HOUSE = {
    # FGM's committed result files (all pairs), see shared/notes/joint-matching-sdp.md §3
    "sm": [1, 0.985, 0.979, 0.957, 0.931, 0.914, 0.890, 0.826, 0.749, 0.637],
    "ipfp": [1, 1, 1, 0.998, 0.991, 1, 0.990, 0.987, 0.974, 0.956],
    "rrwm": [1, 1, 1, 1, 1, 1, 1, 1, 1, 0.997],
}
PUBLISHED_HOTEL = {
    "sm": [1, 0.946, 0.900, 0.800, 0.685, 0.526, 0.393, 0.309, 0.229, 0.164],
    "ipfp": [1, 0.999, 0.998, 0.992, 0.990, 0.969, 0.862, 0.816, 0.660, 0.439],
    "rrwm": [1, 1, 1, 1, 0.998, 0.993, 0.986, 0.963, 0.737, 0.421],
}
PUBLISHED_HOUSE_FIRST10_SM = [1, 0.993, 0.947, 0.870, 0.767, 0.677, 0.700, 0.677, 0.620, 0.610]


def cmu_benchmark(
    frames: np.ndarray,
    methods: list[str],
    gaps: list[int],
    seed: int = 0,
    sigma: float = 2500.0,
) -> dict[str, Any]:
    """Run every method on every frame pair of every gap; return per-gap summaries."""
    rng = np.random.default_rng(seed)
    out: dict[str, Any] = {"gaps": gaps, "methods": {}, "build_ms": []}
    per: dict[str, dict[str, list[list[float]]]] = {
        m: {"acc": [], "ratio": [], "ms": []} for m in methods
    }
    for gap in gaps:
        pairs = [(i, i + gap) for i in range(len(frames) - gap)]
        acc: dict[str, list[float]] = {m: [] for m in methods}
        ratio: dict[str, list[float]] = {m: [] for m in methods}
        ms: dict[str, list[float]] = {m: [] for m in methods}
        for i, j in pairs:
            n = frames.shape[1]
            perm = rng.permutation(n)  # node a of G2 is landmark perm[a]
            truth = np.argsort(perm)
            t0 = time.perf_counter()
            K = M.delaunay_affinity(frames[i], frames[j][perm], sigma=sigma)
            out["build_ms"].append((time.perf_counter() - t0) * 1e3)
            best = K.objective(truth)
            for m in methods:
                r = M.solve(K, method=m)
                acc[m].append(M.accuracy(r.assignment, truth))
                ratio[m].append(r.objective / best)
                ms[m].append(r.seconds * 1e3)
        for m in methods:
            per[m]["acc"].append(acc[m])
            per[m]["ratio"].append(ratio[m])
            per[m]["ms"].append(ms[m])
    for m in methods:
        out["methods"][m] = {
            "acc": [float(np.mean(a)) for a in per[m]["acc"]],
            "acc_first10": [float(np.mean(a[:10])) for a in per[m]["acc"]],
            "ratio": [float(np.mean(r)) for r in per[m]["ratio"]],
            "median_ms": float(statistics.median(x for g in per[m]["ms"] for x in g)),
            "pairs": [len(a) for a in per[m]["acc"]],
        }
    out["median_build_ms"] = float(statistics.median(out.pop("build_ms")))
    return out


def large_benchmark(n: int, methods: list[str], seed: int = 0) -> dict[str, Any]:
    """Match ``n`` random points (Delaunay, sparse K) to a permuted, jittered copy."""
    rng = np.random.default_rng(seed)
    side = 30.0 * np.sqrt(n)  # keeps the mean edge length near CMU's (~50 px) scale
    P = rng.uniform(0, side, (n, 2))
    perm = rng.permutation(n)
    Q = P[perm] + rng.normal(0, 0.5, (n, 2))
    truth = np.argsort(perm)
    t0 = time.perf_counter()
    K = M.delaunay_affinity(P, Q)
    build = time.perf_counter() - t0
    res: dict[str, Any] = {"n": n, "nnz": K.nnz, "build_s": build, "methods": {}}
    for m in methods:
        r = M.solve(K, method=m)
        res["methods"][m] = {
            "acc": M.accuracy(r.assignment, truth),
            "seconds": r.seconds,
            "iterations": r.iterations,
        }
    return res


def pygmtools_comparison(
    frames: np.ndarray, gaps: list[int], pairs_per_gap: int = 10, seed: int = 0
) -> dict[str, Any]:
    """Time pygmtools (numpy backend) and accord on the same K, same pairs, same clock.

    Per pair and method: ``perf_counter`` around the whole call (pygmtools: solver +
    ``pygm.hungarian`` on the dense K; accord: :func:`accord.matching.solve` on the sparse K,
    Python overhead included). Requires ``pygmtools``; not a dependency of accord.
    """
    pygm: Any = importlib.import_module("pygmtools")
    pygm.set_backend("numpy")
    rng = np.random.default_rng(seed)
    names = {"sm": pygm.sm, "ipfp": pygm.ipfp, "rrwm": pygm.rrwm}
    ms: dict[str, dict[str, list[float]]] = {m: {"pygmtools": [], "accord": []} for m in names}
    acc: dict[str, dict[str, list[float]]] = {m: {"pygmtools": [], "accord": []} for m in names}
    for gap in gaps:
        for i in range(min(pairs_per_gap, len(frames) - gap)):
            n = frames.shape[1]
            perm = rng.permutation(n)
            truth = np.argsort(perm)
            K = M.delaunay_affinity(frames[i], frames[i + gap][perm])
            Kd = K.to_dense()[None]
            nn = np.array([n])
            for m, fn in names.items():
                t0 = time.perf_counter()
                X = pygm.hungarian(fn(Kd, nn, nn))
                ms[m]["pygmtools"].append((time.perf_counter() - t0) * 1e3)
                acc[m]["pygmtools"].append(M.accuracy(np.argmax(X[0], axis=1), truth))
                t0 = time.perf_counter()
                r = M.solve(K, method=m)
                ms[m]["accord"].append((time.perf_counter() - t0) * 1e3)
                acc[m]["accord"].append(M.accuracy(r.assignment, truth))
    return {
        m: {
            "median_ms": {k: float(statistics.median(v)) for k, v in ms[m].items()},
            "speedup": statistics.median(ms[m]["pygmtools"]) / statistics.median(ms[m]["accord"]),
            "mean_acc": {k: float(np.mean(v)) for k, v in acc[m].items()},
            "pairs": len(ms[m]["accord"]),
        }
        for m in names
    }


def _table(res: dict[str, Any]) -> str:
    gaps = res["gaps"]
    lines = ["| method | " + " | ".join(str(g) for g in gaps) + " | median ms/pair |"]
    lines.append("|---" * (len(gaps) + 2) + "|")
    for m, d in res["methods"].items():
        cells = " | ".join(f"{a:.3f}" for a in d["acc"])
        lines.append(f"| {m} | {cells} | {d['median_ms']:.3f} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    p = argparse.ArgumentParser(prog="python -m accord.bench.matching", description=__doc__)
    p.add_argument("--data", default=os.environ.get("ACCORD_DATA", "../shared/data"))
    p.add_argument("--sequence", default="house", choices=["house", "hotel"])
    p.add_argument("--methods", default=",".join(M.methods()))
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--large", type=int, default=1000, help="nodes of the sparse run (0: skip)")
    p.add_argument("--pygmtools", action="store_true", help="also time pygmtools on the same pairs")
    p.add_argument("--json", type=Path, help="also write the results to this file")
    args = p.parse_args(argv)
    methods = args.methods.split(",")
    frames = M.load_cmu(args.sequence, args.data)
    gaps = list(range(0, 101, 10))
    res: dict[str, Any] = {"sequence": args.sequence, "seed": args.seed}
    res["cmu"] = cmu_benchmark(frames, methods, gaps, seed=args.seed)
    print(f"CMU {args.sequence}: mean matching accuracy over all pairs (i, i + gap)")
    print(_table(res["cmu"]))
    print(f"median K build: {res['cmu']['median_build_ms']:.3f} ms/pair")
    published = PUBLISHED_HOUSE if args.sequence == "house" else PUBLISHED_HOTEL
    print("\nreproduction vs FGM's published all-pairs numbers (gaps 0..90):")
    for m, pub in published.items():
        if m in res["cmu"]["methods"]:
            ours = res["cmu"]["methods"][m]["acc"][: len(pub)]
            worst = max(abs(a - b) for a, b in zip(ours, pub))
            print(f"  {m}: max |ours - published| = {worst:.3f}")
    if args.sequence == "house" and "sm" in res["cmu"]["methods"]:
        f10 = res["cmu"]["methods"]["sm"]["acc_first10"][:10]
        worst = max(abs(a - b) for a, b in zip(f10, PUBLISHED_HOUSE_FIRST10_SM))
        print(f"  sm, first 10 pairs (3DV): max |ours - published| = {worst:.3f}")
    if args.pygmtools:
        cmp = pygmtools_comparison(frames, gaps[:10], seed=args.seed)
        res["pygmtools"] = cmp
        print("\npygmtools (numpy backend, dense K) vs accord, first 10 pairs of gaps 0..90:")
        for m, d in cmp.items():
            t, a = d["median_ms"], d["mean_acc"]
            print(
                f"  {m}: pygmtools {t['pygmtools']:.2f} ms, accord {t['accord']:.3f} ms "
                f"({d['speedup']:.0f}x); m-acc {a['pygmtools']:.3f} vs {a['accord']:.3f}"
            )
    if args.large:
        big = large_benchmark(args.large, ["ipfp", "rrwm"], seed=args.seed)
        res["large"] = big
        print(f"\n{big['n']} nodes, sparse K: nnz = {big['nnz']}, built in {big['build_s']:.2f} s")
        for m, d in big["methods"].items():
            print(f"  {m}: acc {d['acc']:.3f} in {d['seconds']:.2f} s ({d['iterations']} it)")
    if args.json:
        args.json.write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
