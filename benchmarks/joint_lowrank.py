"""The joint SDP's solvers against each other: default settings, the embedding size, Fig. 6.

* ``default``: :func:`accord.matching.joint` with its default settings (and ``k`` given by
  ``--ks``) on CMU House and Hotel, the 3DV protocol (first ``--pairs`` pairs of every gap,
  second frame permuted): m-acc per gap, median wall and CPU (user + sys) seconds per pair.
* ``dims``: the paper's rounding alone (``refine=False``) of :func:`accord.matching.joint_match`
  per embedding dimension ``d`` and solver (``clarabel`` at the dimensions it affords,
  ``lowrank`` at all), on the pairs of ``--dim-gaps``: m-acc, seconds, the certified gap.
* ``fig6``: the 11- and 28-node synthetic instances of Fig. 6 (``benchmarks.joint``) at the
  paper's ``k`` and ``d`` (11 nodes: ``k = 6``, ``d = 3``; 28 nodes: ``k = 7``, ``d = 6``),
  matching SDP by ``lowrank`` with its primal value, dual bound and gap, against Clarabel
  where it finishes.

Run ``python -m benchmarks.joint_lowrank [--sections default,dims,fig6] [--pairs 10]
[--out bench-results/joint-lowrank.md]`` with ``OPENBLAS_NUM_THREADS=1`` (on a loaded
2-core machine OpenBLAS threads spin: the lowrank solver ran 20x slower without it).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import os
import platform
import subprocess
import sys
import time
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

import accord.matching as M

from .joint import synthetic_instance

__all__ = ["main"]

GAPS = list(range(0, 100, 10))
PAPER = [1, 1, 1, 1, 0.993, 1, 1, 1, 1, 0.937]
"""3DV House "Ours" (HOPE + PM-SDP), first 10 pairs of every gap."""


def _pairs(frames: np.ndarray, gaps: list[int], pairs: int, seed: int = 0) -> Any:
    rng = np.random.default_rng(seed)
    for gap in gaps:
        for i in range(min(pairs, len(frames) - gap)):
            perm = rng.permutation(frames.shape[1])
            yield gap, frames[i], frames[i + gap][perm], np.argsort(perm)


def _timed(fn: Any) -> tuple[float, float, Any]:
    c0 = time.process_time()
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, time.process_time() - c0, out


def _load() -> str:
    return " / ".join(f"{x:.1f}" for x in os.getloadavg())


def default_section(
    data: str, pairs: int, ks: list[int | None], names: list[str], gaps: list[int]
) -> list[str]:
    out = ["## `M.joint` with its default settings (3DV protocol)", ""]
    for name in names:
        frames = M.load_cmu(name, data)
        for k in ks:
            kw: dict[str, Any] = {} if k is None else {"k": k}
            acc: dict[int, list[float]] = {g: [] for g in gaps}
            wall: list[float] = []
            cpu: list[float] = []
            load0 = _load()
            for gap, a, b, truth in _pairs(frames, gaps, pairs):
                w, c, r = _timed(partial(M.joint, a, b, **kw))
                acc[gap].append(M.accuracy(r.assignment, truth))
                wall.append(w)
                cpu.append(c)
                print(f"  {name} gap {gap}: {acc[gap][-1]:.3f} {w:.1f}s", file=sys.stderr)
            label = "default (k = 4)" if k is None else f"k = {k}"
            print(f"  {name} {label}: {np.median(wall):.2f} s", file=sys.stderr, flush=True)
            out += [
                f"**{name}, {label}**: median {np.median(wall):.2f} s wall, "
                f"{np.median(cpu):.2f} s CPU per pair (max {max(wall):.1f} s); "
                f"load average before / after: {load0} / {_load()}",
                "",
                "| gap | " + " | ".join(str(g) for g in gaps) + " |",
                "|---|" + "---|" * len(gaps),
                "| m-acc | " + " | ".join(f"{np.mean(acc[g]):.3f}" for g in gaps) + " |",
            ]
            if name == "house":
                paper = [str(PAPER[GAPS.index(g)]) if g in GAPS else "-" for g in gaps]
                out.append("| paper (3DV, House) | " + " | ".join(paper) + " |")
            out.append("")
    return out


def dims_section(data: str, pairs: int, gaps: list[int], dims: list[int], k: int) -> list[str]:
    frames = M.load_cmu("house", data)
    out = [
        f"## The paper's rounding alone per embedding dimension (House, k = {k})",
        "",
        f"Gaps {gaps}, first {pairs} pairs each; `refine=False`; the certified gap is "
        "`sdp_bound - sdp_value` (lowrank: its dual and primal bounds).",
        "",
        "| d | solver | "
        + " | ".join(f"m-acc gap {g}" for g in gaps)
        + " | median wall s | median CPU s | median gap | load |",
        "|---|---|" + "---|" * (len(gaps) + 4),
    ]
    for d in dims:
        for solver in ("clarabel", "lowrank") if d <= 2 else ("lowrank",):
            acc: dict[int, list[float]] = {g: [] for g in gaps}
            wall, cpu, gap_ = [], [], []
            for gap, a, b, truth in _pairs(frames, gaps, pairs):
                w, c, r = _timed(
                    partial(
                        M.joint_match,
                        a,
                        b,
                        k=k,
                        dims=(d,),
                        max_dim=None,
                        refine=False,
                        solver=solver,
                        eps=1e-4 if solver == "lowrank" else 1e-5,
                    )
                )
                acc[gap].append(M.accuracy(r.rounded, truth))
                wall.append(w)
                cpu.append(c)
                if r.sdp_bound is not None:
                    gap_.append(r.sdp_bound - r.sdp_value)
                print(
                    f"  d {d} {solver} gap {gap}: {acc[gap][-1]:.3f} {w:.1f}s {r.status}",
                    file=sys.stderr,
                    flush=True,
                )
            g = f"{np.median(gap_):.2e}" if gap_ else "(solved)"
            out.append(
                f"| {d} | {solver} | "
                + " | ".join(f"{np.mean(acc[x]):.3f}" for x in gaps)
                + f" | {np.median(wall):.1f} | {np.median(cpu):.1f} | {g} | {_load()} |"
            )
    return [*out, ""]


def fig6_section(seeds: int, sigma: float) -> list[str]:
    out = [
        "## Fig. 6 synthetic instances at the paper's k and d (matching SDP)",
        "",
        f"Noise sigma = {sigma}, seeds 0-{seeds - 1}. `lowrank`: primal (feasible) value, "
        "dual bound, gap; Clarabel's optimum where it finishes.",
        "",
        "| nodes | k | d | seed | lowrank primal | lowrank dual | gap | lowrank s | "
        "m-acc (rounded) | Clarabel optimum | Clarabel s |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for nodes, k, d in ((11, 6, 3), (28, 7, 6)):
        for seed in range(seeds):
            inst = synthetic_instance(nodes, sigma, seed)
            truth = inst["truth"]
            w, _, r = _timed(
                partial(
                    M.joint_match,
                    inst["P1"],
                    inst["P2"],
                    k=k,
                    dims=(d,),
                    max_dim=None,
                    refine=False,
                    solver="lowrank",
                    eps=1e-4,
                )
            )
            ref, ref_s = "-", "-"
            if nodes == 11:
                w2, _, r2 = _timed(
                    partial(
                        M.joint_match,
                        inst["P1"],
                        inst["P2"],
                        k=k,
                        dims=(d,),
                        max_dim=None,
                        refine=False,
                        eps=1e-7,
                    )
                )
                ref, ref_s = f"{r2.sdp_value:.5f}", f"{w2:.1f}"
            bound = r.sdp_bound if r.sdp_bound is not None else float("nan")
            out.append(
                f"| {nodes} | {k} | {d} | {seed} | {r.sdp_value:.5f} | {bound:.5f} | "
                f"{bound - r.sdp_value:.2e} | {w:.1f} | {M.accuracy(r.rounded, truth):.3f} | "
                f"{ref} | {ref_s} |"
            )
            print(f"  fig6 {nodes} seed {seed}: {w:.1f}s", file=sys.stderr, flush=True)
    return [*out, ""]


def _commit() -> str:
    try:
        return subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main(argv: list[str] | None = None) -> int:
    """Run the chosen sections and write the markdown report."""
    p = argparse.ArgumentParser(prog="python -m benchmarks.joint_lowrank", description=__doc__)
    p.add_argument("--data", default=os.environ.get("ACCORD_DATA", "../shared/data"))
    p.add_argument("--sections", default="default,dims,fig6")
    p.add_argument("--pairs", type=int, default=10)
    p.add_argument("--ks", default="default", help="k values of the default section")
    p.add_argument("--cmu", default="house,hotel", help="sequences of the default section")
    p.add_argument("--gaps", default=",".join(map(str, GAPS)), help="gaps of the default section")
    p.add_argument("--dims", default="2,6,10")
    p.add_argument("--dim-gaps", default="0,50,90")
    p.add_argument("--dim-pairs", type=int, default=2)
    p.add_argument("--dim-k", type=int, default=4)
    p.add_argument("--seeds", type=int, default=2)
    p.add_argument("--sigma", type=float, default=1.0)
    p.add_argument("--out", type=Path, default=Path("bench-results/joint-lowrank.md"))
    args = p.parse_args(argv)
    sections = args.sections.split(",")
    lines = [
        "# The joint SDP's solvers: default settings, embedding size, Fig. 6",
        "",
        f"Commit {_commit()}, {platform.node()} ({os.cpu_count()} cores, shared with other "
        f"sessions), {_dt.datetime.now(_dt.timezone.utc):%Y-%m-%d %H:%M} UTC, "
        f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}.",
        "",
        f"Command: `python -m benchmarks.joint_lowrank {' '.join(argv or sys.argv[1:])}`",
        "",
    ]
    if "default" in sections:
        ks = [None if k == "default" else int(k) for k in args.ks.split(",")]
        gaps = [int(g) for g in args.gaps.split(",")]
        lines += default_section(args.data, args.pairs, ks, args.cmu.split(","), gaps)
    if "dims" in sections:
        gaps = [int(g) for g in args.dim_gaps.split(",")]
        dims = [int(d) for d in args.dims.split(",")]
        lines += dims_section(args.data, args.dim_pairs, gaps, dims, args.dim_k)
    if "fig6" in sections:
        lines += fig6_section(args.seeds, args.sigma)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
