"""Joint matching + clustering benchmarks: Figs. 6-7 and the joint rows of Fig. 5.

The figures are those of Krahn, Bernard & Golyanik, "Convex Joint Graph Matching and
Clustering via Semidefinite Relaxations", 3DV 2021.

* **Figs. 6-7, synthetic.** Two primitives in 3-D, their corners as nodes (11 nodes: a
  triangular prism and a square pyramid; 28 nodes: a heptagonal prism and a 13-gon
  pyramid), Delaunay edges, edge affinity ``exp(-(l1 - l2)² / 2500)``. G2 is G1 under a
  random rotation and translation, with its node order permuted and Gaussian noise of
  standard deviation s on its coordinates; the clusters are the two primitives. The
  "non-uniform" set adds a clustered outlier blob of 5 nodes to the first primitive's
  cluster, placed between the two primitives (33 nodes). Per method and s: m-acc, c-acc
  (``sqrt(F1 F2)``) and m&c-acc (``(m-acc F1 F2)^(1/3)``), averaged over seeds.
  Methods: the joint SDP, the same without coupling, RRWM (or FGM-D where installed) +
  k-means on G1's coordinates carried to G2 by the matching, and SGM as Lyzinski et al.
  (cluster each graph by adjacency spectral embedding + k-means, pair the clusters, match
  inside each pair by FAQ).
* **Fig. 5, CMU House, joint rows.** The 3DV protocol: frames ``(i, i + gap)`` for the first
  pairs of every gap 0…90, second frame permuted; m-acc and time per pair of
  :func:`accord.matching.joint_match`.
* **Fig. 5, all pairs** (sections ``house-all``, ``hotel-all``; not in the default set, ≈1 h
  each): every pair of every gap 0…100, the joint SDP against RRWM and FGM-D on the same
  pairs, with a PNG; ``--cache FILE`` keeps finished pairs so a stopped run resumes.
* **Kronecker terms** (``kterms``): the joint method per ``k`` on the same 11- and 28-node
  instances, polished and paper's-rounding m-acc, c-acc and time: the sweeps' ``k``.
* **Does the coupling bind?**: the three coupling variants of :func:`accord.matching.joint`
  on the non-uniform instances: SDP optimum, coupling rows with non-zero duals, accuracy.
* **Why d = 2 misses (CMU House)**: for the embedding problem of Eq. 10 itself (no
  relaxation), its value at the ground truth against a local optimum (interleaved
  Procrustes / assignment, as the rounding does) started at the ground truth and the best
  of 30 random starts, per embedding dimension ``d``; then the SDP at ``d = 2`` and the same
  local search at larger ``d`` started from its rounding. Also the column generation
  (``support=``) against the full program.
* **Formulation choices**: solver time (CPU seconds, user + sys of this process, Clarabel runs
  two threads) of the split vs. unsplit blocks, Clarabel vs. SCS, the number of
  Kronecker terms, the tolerance, the KKT's iterative refinement and the coupled program
  solved whole vs. in parts (``decompose``), on one instance of each size.

Run ``python -m benchmarks.joint [--quick] [--sections choices,dims,coupling,kterms,
fig6-11,fig6-28,fig7-33,cmu,hotel,house-all,hotel-all] [--cache FILE]
[--out bench-results/joint.md]``.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import os
import platform
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext
from functools import partial
from pathlib import Path
from typing import Any, Callable

import numpy as np

import accord.matching as M
import accord.matching._conic as C

__all__ = ["cmu_rows", "main", "primitives", "synthetic_instance"]

_ALL_GAPS = "0,10,20,30,40,50,60,70,80,90,100"
PAPER_HOUSE_FIRST10 = [1, 1, 1, 1, 0.993, 1, 1, 1, 1, 0.937]


def _prism(sides: int, radius: float, height: float) -> np.ndarray:
    a = 2 * np.pi * np.arange(sides) / sides
    ring = np.stack([radius * np.cos(a), radius * np.sin(a)], axis=1)
    return np.vstack([np.c_[ring, np.zeros(sides)], np.c_[ring, np.full(sides, height)]])


def _pyramid(sides: int, radius: float, height: float) -> np.ndarray:
    a = 2 * np.pi * (np.arange(sides) + 0.5) / sides
    base = np.c_[radius * np.cos(a), radius * np.sin(a), np.zeros(sides)]
    return np.vstack([base, [[0.0, 0.0, height]]])


def primitives(nodes: int, outliers: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """The scene of ``nodes`` corners (11 or 28) plus ``outliers``; points and 0/1 clusters."""
    if nodes == 11:
        a, b = _prism(3, 60.0, 90.0), _pyramid(4, 70.0, 100.0)
    elif nodes == 28:
        a, b = _prism(7, 80.0, 110.0), _pyramid(13, 90.0, 120.0)
    else:
        raise ValueError("nodes must be 11 or 28")
    b = b + np.array([300.0, 40.0, 0.0])
    parts = [a, b]
    labels = [np.zeros(len(a), np.int64), np.ones(len(b), np.int64)]
    if outliers:
        rng = np.random.default_rng(12345)  # the same blob in every instance
        blob = np.array([170.0, 20.0, 50.0]) + rng.normal(0, 12.0, (outliers, 3))
        parts.append(blob)
        labels.append(np.zeros(outliers, np.int64))
    return np.vstack(parts), np.concatenate(labels)


def _rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def synthetic_instance(
    nodes: int, sigma: float, seed: int, outliers: int = 0
) -> dict[str, np.ndarray]:
    """One pair: ``P1``, ``P2`` (rotated, translated, permuted, noisy) and the ground truth."""
    rng = np.random.default_rng(seed)
    P, lab = primitives(nodes, outliers)
    n = len(P)
    perm = rng.permutation(n)  # node a of G2 is node perm[a] of G1
    Q = (P @ _rotation(rng).T + rng.uniform(-50, 50, 3))[perm] + rng.normal(0, sigma, (n, 3))
    return {"P1": P, "P2": Q, "truth": np.argsort(perm), "c1": lab, "c2": lab[perm]}


def _kmeans(X: np.ndarray, seed: int) -> np.ndarray:
    from scipy.cluster.vq import kmeans2

    _, lab = kmeans2(X, 2, seed=seed, minit="++")
    return np.asarray(lab, dtype=np.int64)


def _matched_kmeans(inst: dict[str, np.ndarray], method: str, seed: int) -> dict[str, Any]:
    K = M.point_affinity(inst["P1"], inst["P2"], factorized=method.startswith("fgm"))
    r = M.solve(K, method=method)
    c1 = _kmeans(inst["P1"], seed)
    c2 = np.zeros(len(inst["P2"]), np.int64)
    ok = r.assignment >= 0
    c2[r.assignment[ok]] = c1[ok]  # matched nodes share a cluster (the naive extension)
    return {"assignment": r.assignment, "c1": c1, "c2": c2, "seconds": r.seconds}


def _spectral_clusters(P: np.ndarray, seed: int) -> np.ndarray:
    from accord.matching.joint import _delaunay3

    n = len(P)
    e = _delaunay3(P)
    A = np.zeros((n, n))
    A[e[:, 0], e[:, 1]] = A[e[:, 1], e[:, 0]] = 1.0
    w, U = np.linalg.eigh(A)
    emb = U[:, np.argsort(-np.abs(w))[:2]] * np.sqrt(np.abs(w[np.argsort(-np.abs(w))[:2]]))
    return _kmeans(emb, seed)


def _sgm(inst: dict[str, np.ndarray], seed: int) -> dict[str, Any]:
    """Lyzinski et al. 2015: cluster both graphs, pair the clusters, match inside pairs."""
    t0 = time.perf_counter()
    K = M.point_affinity(inst["P1"], inst["P2"])
    D = K.to_dense()
    n1 = K.n1
    c1 = _spectral_clusters(inst["P1"], seed)
    c2 = _spectral_clusters(inst["P2"], seed)
    best: tuple[float, np.ndarray] | None = None
    for flip in (0, 1):
        assign = np.full(n1, -1, np.int64)
        for c in (0, 1):
            i = np.flatnonzero(c1 == c)
            j = np.flatnonzero(c2 == (c ^ flip))
            if len(i) == 0 or len(j) == 0:
                continue
            idx = (j[:, None] * n1 + i[None, :]).reshape(-1)  # a * n1 + i, G2-major
            sub = D[np.ix_(idx, idx)]
            r = M.solve(sub, len(i), len(j), method="sgm")
            ok = r.assignment >= 0
            assign[i[ok]] = j[r.assignment[ok]]
        obj = K.objective(assign)
        if best is None or obj > best[0]:
            best = (obj, assign)
    assert best is not None
    return {"assignment": best[1], "c1": c1, "c2": c2, "seconds": time.perf_counter() - t0}


def _joint(inst: dict[str, np.ndarray], coupling: str, k: int, **kw: Any) -> dict[str, Any]:
    """The paper's rounding; with ``polished``, also the default polished answer (same run)."""
    polished = kw.pop("polished", None)
    r = M.joint(inst["P1"], inst["P2"], k=k, coupling=coupling, refine=polished is not None, **kw)
    out: dict[str, Any] = {
        "assignment": r.rounded,
        "c1": r.clusters1,
        "c2": r.clusters2,
        "seconds": r.seconds,
        "active": r.coupling_active,
        "decomposed": r.decomposed,
    }
    if polished is not None:
        out["extra"] = {polished: {**out, "assignment": r.assignment}}
    return out


def _methods(
    k: int, schellewald: bool = False
) -> dict[str, Callable[[dict[str, np.ndarray], int], dict[str, Any]]]:
    base = "fgm-d" if "fgm-d" in M.methods() else "rrwm"
    out: dict[str, Callable[[dict[str, np.ndarray], int], dict[str, Any]]] = {
        "joint": lambda inst, s: _joint(inst, "joint", k, polished="joint + polish"),
        "joint w/o coupling": lambda inst, s: _joint(inst, "none", k),
    }
    if schellewald:  # the paper runs it on 11 nodes only (its runtime)
        out["Schellewald + clustering"] = lambda inst, s: _joint(
            inst, "joint", k, relaxation="schellewald", solver="scs"
        )
    out[f"{base.upper()} + k-means"] = lambda inst, s: _matched_kmeans(inst, base, s)
    out["SGM"] = _sgm
    return out


def synthetic_sweep(
    nodes: int, sigmas: list[float], seeds: int, k: int, outliers: int = 0
) -> dict[str, Any]:
    """Every method on ``seeds`` instances per noise level; mean metrics per s.

    On 11 nodes (without outliers) the paper's Schellewald + clustering baseline runs too.
    """
    methods = _methods(k, schellewald=nodes == 11 and outliers == 0)
    # rows derived from another method's run (the polished joint answer)
    names = [n for m in methods for n in (m, "joint + polish" if m == "joint" else None) if n]
    keys = ("m", "c", "mc", "seconds", "cpu", "active", "decomposed")
    out: dict[str, Any] = {"nodes": nodes + outliers, "sigmas": sigmas, "k": k, "methods": {}}
    for name in names:
        out["methods"][name] = {key: [] for key in keys}
    for sigma in sigmas:
        acc: dict[str, dict[str, list[float]]] = {name: {key: [] for key in keys} for name in names}
        for seed in range(seeds):
            inst = synthetic_instance(nodes, sigma, seed, outliers)
            for name, fn in methods.items():
                c0 = time.process_time()
                r = fn(inst, seed)
                cpu = time.process_time() - c0
                for row, res in ((name, r), *r.get("extra", {}).items()):
                    m = M.accuracy(res["assignment"], inst["truth"])
                    f1, f2 = M.fscore(res["c1"], inst["c1"]), M.fscore(res["c2"], inst["c2"])
                    a = acc[row]
                    a["m"].append(m)
                    a["c"].append(float(np.sqrt(f1 * f2)))
                    a["mc"].append(float(np.cbrt(m * f1 * f2)))
                    a["seconds"].append(res["seconds"])
                    a["cpu"].append(cpu)
                    a["active"].append(float(res.get("active", 0)))
                    a["decomposed"].append(float(res.get("decomposed", False)))
        for name in names:
            for key, vals in acc[name].items():
                out["methods"][name][key].append(float(np.mean(vals)))
        print(f"  {nodes + outliers} nodes, sigma {sigma}: done", file=sys.stderr, flush=True)
    return out


def _first_pairs(
    frames: np.ndarray, gaps: list[int], pairs: int, seed: int = 0
) -> Iterator[tuple[int, np.ndarray, np.ndarray, Any, np.ndarray]]:
    """``(gap, P1, P2, K, truth)`` for the first ``pairs`` pairs of every gap, P2 permuted."""
    rng = np.random.default_rng(seed)
    for gap in gaps:
        for i in range(min(pairs, len(frames) - gap)):
            perm = rng.permutation(frames.shape[1])
            a, b = frames[i], frames[i + gap][perm]
            yield gap, a, b, M.delaunay_affinity(a, b), np.argsort(perm)


def cmu_rows(
    frames: np.ndarray, gaps: list[int], pairs: int, seed: int = 0, **kw: Any
) -> dict[str, Any]:
    """:func:`accord.matching.joint_match` on the first ``pairs`` pairs of every gap.

    Per gap: mean m-acc and mean objective ratio (over the ground truth's) of the paper's
    rounding (``rounded``) and of the polished answer (``assignment``, ``refine=True``),
    median wall and CPU seconds.
    """
    keys = ("acc", "refined", "ratio", "refined_ratio", "seconds", "cpu")
    runs: dict[int, dict[str, list[float]]] = {g: {k: [] for k in keys} for g in gaps}
    for gap, a, b, K, truth in _first_pairs(frames, gaps, pairs, seed):
        best = K.objective(truth)
        c0 = time.process_time()
        r = M.joint_match(a, b, K=K, refine=True, **kw)
        vals = runs[gap]
        vals["cpu"].append(time.process_time() - c0)
        vals["seconds"].append(r.seconds)
        assert r.rounded is not None
        vals["acc"].append(M.accuracy(r.rounded, truth))
        vals["refined"].append(M.accuracy(r.assignment, truth))
        vals["ratio"].append(K.objective(r.rounded) / best)
        vals["refined_ratio"].append(r.objective / best)
        if len(vals["acc"]) == min(pairs, len(frames) - gap):
            print(f"  CMU gap {gap}: m-acc {np.mean(vals['acc']):.3f}", file=sys.stderr, flush=True)
    res: dict[str, Any] = {"gaps": gaps, "pairs": pairs}
    for k in keys:
        f = np.median if k in ("seconds", "cpu") else np.mean
        res[k] = [float(f(runs[g][k])) for g in gaps]
    return res


def _cpu(fn: Callable[[], Any]) -> tuple[float, float, Any]:
    c0, t0 = time.process_time(), time.perf_counter()
    out = fn()
    return time.process_time() - c0, time.perf_counter() - t0, out


@contextmanager
def _kkt_refinement() -> Iterator[None]:
    """Clarabel's iterative refinement on at every tolerance (the default skips it at 1e-5)."""
    old = C._LOOSE
    C._LOOSE = float("inf")
    try:
        yield
    finally:
        C._LOOSE = old


def choices(frames: np.ndarray | None, quick: bool) -> list[tuple[str, str, float, float, float]]:
    """Formulation choices on one instance each: (instance, choice, cpu s, wall s, m-acc)."""
    rows: list[tuple[str, str, float, float, float]] = []
    refined = "eps 1e-5, KKT refinement on"
    synthetic: list[tuple[int, str, dict[str, Any], bool]] = [
        (11, "k=6, d<=2, split, Clarabel, eps 1e-8", {"k": 6, "split": True, "eps": None}, False),
        (
            11,
            "k=6, d<=2, unsplit, Clarabel, eps 1e-8",
            {"k": 6, "split": False, "eps": None},
            False,
        ),
        (11, "k=6, d<=2, auto, SCS, eps 1e-8", {"k": 6, "solver": "scs", "eps": None}, False),
        (11, "k=2, d<=2, auto, Clarabel, eps 1e-8", {"k": 2, "eps": None}, False),
        (11, "k=6, d<=3, auto, Clarabel, eps 1e-8", {"k": 6, "max_dim": 3, "eps": None}, False),
        (11, "k=3, d<=2, auto, Clarabel, eps 1e-5", {"k": 3}, False),
    ]
    for nodes, k in ((11, 4), (28, 3)):  # KKT refinement, decomposition, default settings
        base = f"k={k}, d<=2, auto, Clarabel"
        synthetic += [
            (nodes, f"{base}, {refined}, coupled whole", {"k": k, "decompose": False}, True),
            (nodes, f"{base}, {refined}", {"k": k}, True),
            (
                nodes,
                f"{base}, eps 1e-5{' (default)' if k == 4 else ' (k: the default is 4)'}",
                {"k": k},
                False,
            ),
        ]
    for nodes, label, kw, refine_kkt in synthetic[: 3 if quick else None]:
        inst = synthetic_instance(nodes, 2.0, 0)
        with _kkt_refinement() if refine_kkt else nullcontext():
            cpu, wall, r = _cpu(partial(M.joint, inst["P1"], inst["P2"], refine=False, **kw))
        acc = M.accuracy(r.assignment, inst["truth"])
        rows.append((f"{nodes} nodes, joint", label, cpu, wall, acc))
    if frames is not None:
        perm = np.random.default_rng(0).permutation(30)
        truth = np.argsort(perm)
        cmu: list[tuple[str, dict[str, Any], bool]] = [
            ("k=2, d=2, split, Clarabel, eps 1e-8", {"k": 2, "split": True, "eps": None}, False),
            ("k=2, d=2, unsplit, Clarabel, eps 1e-8", {"k": 2, "split": False, "eps": None}, False),
            (f"k=2, d=2, split, Clarabel, {refined}", {"k": 2, "split": True}, True),
        ]
        if not quick:
            cmu.append((f"k=7, d=2, split, Clarabel, {refined}", {"k": 7}, True))
            cmu.append((f"k=4, d=2, split, Clarabel, {refined}", {"k": 4}, True))
            cmu.append(("k=4, d=2, split, Clarabel, eps 1e-5 (default)", {"k": 4}, False))
        for label, kw, refine_kkt in cmu:
            with _kkt_refinement() if refine_kkt else nullcontext():
                cpu, wall, r = _cpu(
                    partial(M.joint_match, frames[0], frames[50][perm], refine=False, **kw)
                )
            rows.append(
                ("CMU House 0-50, match", label, cpu, wall, M.accuracy(r.assignment, truth))
            )
    return rows


def _choices_section(frames: np.ndarray | None, quick: bool) -> list[str]:
    print("formulation choices", file=sys.stderr, flush=True)
    rows = choices(frames, quick)
    out = [
        "### Formulation choices (one instance each; CPU = user + sys of the process)",
        "",
        "| instance | choice | CPU s | wall s | m-acc |",
        "|---|---|---|---|---|",
    ]
    out += [f"| {a} | {b} | {c:.2f} | {d:.2f} | {e:.3f} |" for a, b, c, d, e in rows]
    return [*out, ""]


def _embedding_value(emb: list[tuple[np.ndarray, np.ndarray]], perm: np.ndarray) -> float:
    """Eq. 10's objective at ``perm`` with each ``R_c`` optimal: Σ_c ‖Q_c Π P_cᵀ‖_*."""
    return float(sum(np.linalg.svd(Q[:, perm] @ P.T, compute_uv=False).sum() for P, Q in emb))


def _dims_section(frames: np.ndarray, quick: bool) -> list[str]:
    """Why d = 2 misses: the embedding problem against d, and column generation."""
    from accord.matching.kpsvd import kpsvd

    joint_mod = sys.modules["accord.matching.joint"]
    print("dims", file=sys.stderr, flush=True)
    rng = np.random.default_rng(0)
    k = 7
    dims = [2, 3, 4, 6, 10]
    out = [
        "### Why d = 2 misses: Eq. 10 against the embedding dimension (CMU House, k = 7)",
        "",
        "Frames (0, gap), second one permuted. f = Σ_c ‖Q_c Xᵀ P_cᵀ‖_* is Eq. 10's objective "
        "with every R_c optimal (larger is better). 'local from gt' is the fixed point of the "
        "interleaved Procrustes / assignment started at the ground truth; 'best of 30' the "
        "best fixed point from 30 random permutations. The ground truth is a fixed point "
        "(acc 1.00) only from d = 6 on: at the d = 2 the SDP can afford, Eq. 10 itself prefers a "
        "wrong matching, and local search cannot find the right one at larger d.",
        "",
        "| gap | d | f(gt) | f(local from gt) | its m-acc | f(best of 30) | its m-acc |",
        "|---|---|---|---|---|---|---|",
    ]
    gaps = [50, 90] if quick else [20, 50, 90]
    pairs = []
    for gap in gaps:
        perm = rng.permutation(frames.shape[1])
        truth = np.argsort(perm)
        a, b = frames[0], frames[gap][perm]
        K = M.delaunay_affinity(a, b)
        terms = kpsvd(K, k=k)
        pairs.append((gap, a, b, K, terms, truth))
        for d in dims:
            s = joint_mod._settings(
                k, 0.93, None, (d,), None, None, "clarabel", None, "none", 1.0, 1, 0
            )
            emb = joint_mod._embeddings(terms, s)
            loc = joint_mod._interleave(emb, truth, None)
            starts = [joint_mod._interleave(emb, rng.permutation(30), None) for _ in range(30)]
            best = max(starts, key=lambda q: _embedding_value(emb, q))
            out.append(
                f"| {gap} | {d} | {_embedding_value(emb, truth):.3f} | "
                f"{_embedding_value(emb, loc):.3f} | {np.mean(loc == truth):.2f} | "
                f"{_embedding_value(emb, best):.3f} | {np.mean(best == truth):.2f} |"
            )
    out += [
        "",
        "The SDP at d = 2 (k = 7, eps 1e-5), then the same local search at larger d started "
        "from its rounding, and the column generation (`support=6`: start from 6 spectral "
        "candidates per node, grow by negative reduced costs until certified):",
        "",
        "| gap | SDP m-acc | then d=4 | d=6 | d=10 | full: pairs, SDP s | support=6: pairs, "
        "solves, SDP s | same optimum |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for gap, a, b, K, terms, truth in pairs[-2:]:
        full = M.joint_match(a, b, K=K, k=k, eps=1e-5, refine=False)
        cells = [f"{M.accuracy(full.assignment, truth):.3f}"]
        for d in (4, 6, 10):
            s = joint_mod._settings(
                k, 0.93, None, (d,), None, None, "clarabel", None, "none", 1.0, 1, 0
            )
            emb = joint_mod._embeddings(terms, s)
            q = joint_mod._interleave(emb, np.asarray(full.assignment), None)
            cells.append(f"{np.mean(q == truth):.3f}")
        cg = M.joint_match(a, b, K=K, k=k, eps=1e-5, support=6, refine=False)
        same = abs(cg.sdp_value - full.sdp_value) <= 1e-4 * max(1.0, abs(full.sdp_value))
        out.append(
            f"| {gap} | " + " | ".join(cells) + f" | {full.pairs}, {full.sdp_seconds:.1f} | "
            f"{cg.pairs}, {cg.rounds}, {cg.sdp_seconds:.1f} | {'yes' if same else 'NO'} |"
        )
    return [*out, ""]


def _hotel_section(data: str, pairs: int, k: int, gaps: list[int]) -> list[str]:
    """The joint rows on CMU Hotel at ``gaps``, against RRWM and FGM-D on the same pairs."""
    frames = M.load_cmu("hotel", data)
    print("CMU Hotel", file=sys.stderr, flush=True)
    rows: dict[str, list[float]] = {
        k: [] for k in ("joint", "+ polish", "rrwm", "fgm-d", "obj joint+polish", "obj rrwm", "s")
    }
    runs: dict[int, dict[str, list[float]]] = {g: {key: [] for key in rows} for g in gaps}
    for gap, a, b, K, truth in _first_pairs(frames, gaps, pairs):
        run = _all_pairs_run(a, b, K, truth, k)  # the same runs as the all-pairs section
        for key in rows:
            runs[gap][key].append(run[key])
    for gap in gaps:
        for key, vals in runs[gap].items():
            rows[key].append(float(np.median(vals) if key == "s" else np.mean(vals)))
        print(f"  Hotel gap {gap}: joint {rows['joint'][-1]:.3f}", file=sys.stderr, flush=True)
    out = [
        f"### CMU Hotel, gaps {gaps[0]}-{gaps[-1]} (first {pairs} pairs per gap; gap 100 has "
        "one pair)",
        "",
        f"`joint_match(k={k}, max_dim=2, eps=1e-5)`: the paper's rounding ('joint', `r.rounded`) "
        "and the default polished answer ('+ polish', `r.assignment`) of the same solve, "
        "and RRWM / FGM-D on the same permuted pairs. 'obj' rows: Lawler objective over the "
        "ground truth's (mean).",
        "",
    ]
    labels = {"s": "median s/pair (joint)"}
    out += _gap_table(gaps, [(labels.get(key, key), vals, ".3f") for key, vals in rows.items()])
    return [*out, ""]


def _gap_table(gaps: list[int], rows: list[tuple[str, list[float], str]]) -> list[str]:
    """A markdown table with one column per gap; rows are ``(label, values, format)``."""
    out = ["| | " + " | ".join(str(g) for g in gaps) + " |", "|---" * (len(gaps) + 1) + "|"]
    for label, vals, fmt in rows:
        out.append(f"| {label} | " + " | ".join(format(v, fmt) for v in vals) + " |")
    return out


def _pyplot() -> Any:
    """The pyplot module on the Agg backend, or ``None`` when matplotlib is missing."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    return plt


def _all_pairs(
    frames: np.ndarray, gaps: list[int], seed: int = 0
) -> Iterator[tuple[int, int, np.ndarray, np.ndarray, Any, np.ndarray]]:
    """``(gap, i, P1, P2, K, truth)`` for every pair ``(i, i + gap)``, P2 permuted.

    Each pair's permutation comes from its own generator (``seed, gap, i``), so a resumed
    run (``--cache``) sees the same pairs as an uninterrupted one.
    """
    for gap in gaps:
        for i in range(len(frames) - gap):
            perm = np.random.default_rng([seed, gap, i]).permutation(frames.shape[1])
            a, b = frames[i], frames[i + gap][perm]
            yield gap, i, a, b, M.delaunay_affinity(a, b), np.argsort(perm)


ALL_PAIRS_KEYS = ("joint", "+ polish", "rrwm", "fgm-d", "obj joint", "obj joint+polish", "obj rrwm")


def _all_pairs_run(
    a: np.ndarray, b: np.ndarray, K: Any, truth: np.ndarray, k: int
) -> dict[str, float]:
    """One pair: the joint SDP (paper's rounding and polished), RRWM and FGM-D."""
    best = K.objective(truth)
    c0 = time.process_time()
    r = M.joint_match(a, b, K=K, k=k, eps=1e-5)
    cpu = time.process_time() - c0
    assert r.rounded is not None
    rr = M.solve(K, len(a), len(b), method="rrwm")
    fd = M.solve(M.delaunay_affinity(a, b, factorized=True), len(a), len(b), method="fgm-d")
    return {
        "joint": M.accuracy(r.rounded, truth),
        "+ polish": M.accuracy(r.assignment, truth),
        "rrwm": M.accuracy(rr.assignment, truth),
        "fgm-d": M.accuracy(fd.assignment, truth),
        "obj joint": K.objective(r.rounded) / best,
        "obj joint+polish": r.objective / best,
        "obj rrwm": K.objective(rr.assignment) / best,
        "s": r.seconds,
        "cpu": cpu,
    }


def _all_pairs_batch(
    sequence: str,
    frames: np.ndarray,
    gaps: list[int],
    k: int,
    db: Path,
    **where: Any,
) -> dict[tuple[int, int], dict[str, float]]:
    """The all-pairs runs as :mod:`accord.batch` jobs: three per pair, stored in ``db``.

    Each pair's two point sets go to ``.npy`` files beside ``db``; the jobs are the joint SDP
    (``joint-match``), RRWM and FGM-D (``match`` tasks with the ground truth, for the
    accuracy). The store keys them by their inputs, settings and accord version, so a rerun
    (after a stop, on more gaps) computes only what is missing. ``where`` goes to
    :func:`accord.batch.run` (``client``, ``workers``, ``engine``).
    """
    import accord.batch

    folder = db.with_name(f"{db.name}.{sequence}-pairs")
    folder.mkdir(parents=True, exist_ok=True)
    jobs, pairs = [], []
    for gap, i, a, b, K, truth in _all_pairs(frames, gaps):
        base = f"{sequence}-g{gap:03d}-i{i:03d}"
        p1, p2 = folder / f"{base}-1.npy", folder / f"{base}-2.npy"
        np.save(p1, a)
        np.save(p2, b)
        common = {"points1": str(p1), "points2": str(p2), "truth": truth.tolist()}
        joint = {"method": "joint-match", "settings": {"k": k, "eps": 1e-5}}
        jobs += [
            accord.batch.Job(f"{base}-joint-k{k}", "match", {**common, **joint}),
            accord.batch.Job(f"{base}-rrwm", "match", {**common, "method": "rrwm"}),
            accord.batch.Job(f"{base}-fgm-d", "match", {**common, "method": "fgm-d"}),
        ]
        pairs.append((gap, i, K, truth, base))
    r = accord.batch.run(jobs, db, **where)
    print(
        f"CMU {sequence}: {r.jobs} jobs on {r.engine}: {r.ran} run, {r.skipped} stored",
        file=sys.stderr,
        flush=True,
    )
    rows = {row["job_id"]: row for row in accord.batch.results(db, [j.id for j in jobs])}
    done: dict[tuple[int, int], dict[str, float]] = {}
    for gap, i, K, truth, base in pairs:
        jr, rr, fd = rows[f"{base}-joint-k{k}"], rows[f"{base}-rrwm"], rows[f"{base}-fgm-d"]
        for row in (jr, rr, fd):
            if row["status"] != "ok":
                raise RuntimeError(f"{row['job_id']}: {row['error']}")
        best = K.objective(truth)
        rounded = np.asarray(jr["result"]["rounded"])
        done[(gap, i)] = {
            "joint": M.accuracy(rounded, truth),
            "+ polish": jr["metrics"]["accuracy"],
            "rrwm": rr["metrics"]["accuracy"],
            "fgm-d": fd["metrics"]["accuracy"],
            "obj joint": K.objective(rounded) / best,
            "obj joint+polish": jr["metrics"]["objective"] / best,
            "obj rrwm": rr["metrics"]["objective"] / best,
            "s": jr["result"]["seconds"],
            "cpu": jr["cpu_seconds"],  # the whole job: reading the two files and the solve
        }
    return done


def all_pairs_section(
    sequence: str,
    data: str,
    k: int,
    gaps: list[int],
    out_dir: Path,
    cache: Path | None,
    *,
    db: Path | None = None,
    **where: Any,
) -> list[str]:
    """Fig. 5's all-pairs protocol for the joint SDP on ``sequence`` (house or hotel).

    Every pair of every gap, against RRWM and FGM-D on the same permuted pairs. With
    ``cache`` (a JSON-lines file) each finished pair is appended as it completes and
    pairs already there are not run again, so a stopped run resumes where it stopped.
    With ``db`` instead, the pairs run as :mod:`accord.batch` jobs (on a local pool, or a
    Dask cluster through ``where``: ``client``, ``workers``, ``engine``), stored in that
    SQLite file under a key that includes the inputs, settings and accord version.
    """
    import json

    frames = M.load_cmu(sequence, data)
    done: dict[tuple[int, int], dict[str, float]] = {}
    if db is not None:
        if cache is not None:
            raise ValueError("give --cache or --db, not both")
        done = _all_pairs_batch(sequence, frames, gaps, k, db, **where)
    if cache is not None and cache.exists():
        for line_no, line in enumerate(cache.read_text().splitlines(), 1):
            try:
                rec = json.loads(line)
                if rec["sequence"] == sequence and rec["k"] == k:
                    done[(int(rec["gap"]), int(rec["i"]))] = rec["values"]
            except (ValueError, KeyError, TypeError) as exc:
                raise ValueError(f"{cache}:{line_no}: not a cached pair ({exc})") from exc
    total = sum(max(len(frames) - g, 0) for g in gaps)
    print(f"CMU {sequence}, all {total} pairs ({len(done)} cached)", file=sys.stderr, flush=True)
    runs: dict[int, list[dict[str, float]]] = {g: [] for g in gaps}
    started, fresh = time.perf_counter(), 0
    for gap, i, a, b, K, truth in _all_pairs(frames, gaps):
        vals = done.get((gap, i))
        if vals is None:
            vals = _all_pairs_run(a, b, K, truth, k)
            fresh += 1
            if cache is not None:
                rec = {"sequence": sequence, "k": k, "gap": gap, "i": i, "values": vals}
                with cache.open("a") as fh:
                    fh.write(json.dumps(rec) + "\n")
        runs[gap].append(vals)
        if len(runs[gap]) == len(frames) - gap:
            rate = (time.perf_counter() - started) / max(fresh, 1)
            print(
                f"  {sequence} gap {gap}: {len(runs[gap])} pairs, joint+polish "
                f"{np.mean([v['+ polish'] for v in runs[gap]]):.3f}, rrwm "
                f"{np.mean([v['rrwm'] for v in runs[gap]]):.3f} ({rate:.1f} s/new pair)",
                file=sys.stderr,
                flush=True,
            )
    gaps = [g for g in gaps if runs[g]]
    rows = {
        key: [float(np.mean([v[key] for v in runs[g]])) for g in gaps] for key in ALL_PAIRS_KEYS
    }
    wall = [float(np.median([v["s"] for v in runs[g]])) for g in gaps]
    cpu = [float(np.median([v["cpu"] for v in runs[g]])) for g in gaps]
    out = [
        f"### Fig. 5, CMU {sequence.capitalize()}, all pairs: the joint SDP against RRWM and FGM-D",
        "",
        f"Every frame pair (i, i + gap), {sum(len(runs[g]) for g in gaps)} pairs, the second "
        f"frame permuted (its own seed per pair). `joint_match(k={k}, max_dim=2, eps=1e-5)`: "
        "the paper's rounding ('joint', `r.rounded`) and the default polished answer "
        "('+ polish', `r.assignment`: IPFP then 2-opt) of the same solve; RRWM and FGM-D on "
        "the same pairs. "
        "'obj' rows: Lawler objective over the ground truth's (mean); 'first 10 pairs' rows: "
        "the same runs restricted to pairs i = 0…9 of each gap (the 3DV protocol's pairs). "
        "Times: the joint method's, median per pair.",
        "",
    ]
    table = [("pairs", [float(len(runs[g])) for g in gaps], ".0f")]
    table += [(key, means, ".3f") for key, means in rows.items()]
    for key in ("joint", "+ polish", "rrwm", "fgm-d"):  # the 3DV protocol's subset
        first = [float(np.mean([v[key] for v in runs[g][:10]])) for g in gaps]
        table.append((f"{key}, first 10 pairs", first, ".3f"))
    table += [("median wall s/pair", wall, ".1f"), ("median CPU s/pair", cpu, ".1f")]
    out += [*_gap_table(gaps, table), ""]
    png = out_dir / f"joint-{sequence}-all.png"
    if _plot_gaps(gaps, rows, png, f"CMU {sequence}, all pairs"):
        out += [f"![CMU {sequence}, all pairs]({png.name})", ""]
    return out


def _plot_gaps(gaps: list[int], rows: dict[str, list[float]], path: Path, title: str) -> bool:
    plt = _pyplot()
    if plt is None:
        return False
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4))
    for ax, prefix, label in ((axes[0], "", "m-acc"), (axes[1], "obj ", "objective ratio")):
        for key, vals in rows.items():
            if key.startswith("obj ") == bool(prefix):
                ax.plot(gaps, vals, marker="o", label=key.removeprefix("obj "))
        ax.set_xlabel("frame gap")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylim(-0.02, 1.02)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def kterms_section(nodes: int, ks: list[int], sigmas: list[float], seeds: int) -> list[str]:
    """How many Kronecker terms? The joint method per ``k`` on the same synthetic instances.

    Mean m-acc of the polished answer (the default) and of the paper's rounding, mean c-acc,
    median wall and CPU seconds; the runs interleave the values of ``k`` instance by
    instance, so machine load hits them alike.
    """
    print(f"Kronecker terms, {nodes} nodes", file=sys.stderr, flush=True)
    keys = ("polished", "rounded", "c", "wall", "cpu")
    runs: dict[int, dict[str, list[float]]] = {k: {key: [] for key in keys} for k in ks}
    for sigma in sigmas:
        for seed in range(seeds):
            inst = synthetic_instance(nodes, sigma, seed)
            for k in ks:
                c0, t0 = time.process_time(), time.perf_counter()
                r = M.joint(inst["P1"], inst["P2"], k=k)
                wall, cpu = time.perf_counter() - t0, time.process_time() - c0
                assert r.rounded is not None and r.clusters1 is not None
                assert r.clusters2 is not None
                f1, f2 = M.fscore(r.clusters1, inst["c1"]), M.fscore(r.clusters2, inst["c2"])
                vals = runs[k]
                vals["polished"].append(M.accuracy(r.assignment, inst["truth"]))
                vals["rounded"].append(M.accuracy(r.rounded, inst["truth"]))
                vals["c"].append(float(np.sqrt(f1 * f2)))
                vals["wall"].append(wall)
                vals["cpu"].append(cpu)
    count = len(sigmas) * seeds
    out = [
        f"### Kronecker terms on {nodes} nodes ({count} instances: sigma "
        f"{', '.join(f'{v:g}' for v in sigmas)}, {seeds} seeds each)",
        "",
        "`M.joint(P1, P2, k=k)` with every other setting at its default, on the Fig. 6 "
        "instances. 'polished' is the default answer (IPFP then 2-opt), 'rounded' the "
        "paper's rounding alone.",
        "",
        "| k | m-acc polished | m-acc rounded | c-acc | median wall s | median CPU s |",
        "|---|---|---|---|---|---|",
    ]
    for k in ks:
        v = runs[k]
        out.append(
            f"| {k} | {np.mean(v['polished']):.3f} | {np.mean(v['rounded']):.3f} | "
            f"{np.mean(v['c']):.3f} | {np.median(v['wall']):.3f} | {np.median(v['cpu']):.3f} |"
        )
    return [*out, ""]


def _coupling_section(sigmas: list[float], seeds: int) -> list[str]:
    """Does the coupling bind? The three couplings on the non-uniform 33-node instances."""
    print("coupling", file=sys.stderr, flush=True)
    out = [
        "### Does the coupling bind? (33 nodes, non-uniform clusters, k = 3)",
        "",
        "SDP optimum (normalised units: matching term + both cuts, each in [0, 1]), coupling "
        "rows with a dual > 1e-6, m-acc and c-acc, per coupling variant. 'joint' is Eq. 6 "
        "relaxed through one Gram matrix over both graphs (the default), 'paper' is Eqs. "
        "12-14 as printed (separate L̄ with diag(L̄) = z, X_ij ≤ L̄[i, n+j]), 'none' drops it."
        " 'joint' is solved in parts (`decompose`): 0 active rows there means the uncoupled "
        "optimum, with a cross block found for it, is the coupled optimum (its duals, zero on "
        "the coupling, are dual optimal); 'paper' is solved whole.",
        "",
        "| sigma | seed | coupling | SDP value | active rows | m-acc | c-acc | CPU s |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for sigma in sigmas[:: max(1, len(sigmas) // 3)]:
        for seed in range(min(seeds, 2)):
            inst = synthetic_instance(28, sigma, seed, 5)
            for coupling in ("joint", "paper", "none"):
                c0 = time.process_time()
                r = M.joint(inst["P1"], inst["P2"], k=3, coupling=coupling, refine=False)
                cpu = time.process_time() - c0
                assert r.clusters1 is not None and r.clusters2 is not None
                m = M.accuracy(r.assignment, inst["truth"])
                c = M.cluster_accuracy(r.clusters1, inst["c1"], r.clusters2, inst["c2"])
                out.append(
                    f"| {sigma:g} | {seed} | {coupling} | {r.sdp_value:.4f} | "
                    f"{r.coupling_active} | {m:.3f} | {c:.3f} | {cpu:.1f} |"
                )
    return [*out, ""]


def _plot(res: dict[str, Any], path: Path, title: str) -> bool:
    plt = _pyplot()
    if plt is None:
        return False
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.4))
    for ax, key, label in zip(axes, ("m", "c", "mc"), ("m-acc", "c-acc", "m&c-acc")):
        for name, d in res["methods"].items():
            ax.plot(res["sigmas"], d[key], marker="o", label=name)
        ax.set_xlabel("noise sigma")
        ax.set_ylabel(label)
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def _sweep_table(res: dict[str, Any]) -> str:
    sig = res["sigmas"]
    lines = [
        "| method | metric | "
        + " | ".join(f"sigma={v:g}" for v in sig)
        + " | median wall s | median CPU s |",
        "|---|---" + "|---" * len(sig) + "|---|---|",
    ]
    for name, d in res["methods"].items():
        for key, label in (("m", "m-acc"), ("c", "c-acc"), ("mc", "m&c-acc")):
            cells = " | ".join(f"{v:.3f}" for v in d[key])
            sec = (
                f"{np.median(d['seconds']):.2f} | {np.median(d['cpu']):.2f}" if key == "m" else " |"
            )
            lines.append(f"| {name} | {label} | {cells} | {sec} |")
    return "\n".join(lines)


def _commit() -> str:
    """The checkout's commit (marked when it has uncommitted changes), as the reports give it."""
    from ._common import machine_info

    return dict(machine_info("")).get("accord commit", "unknown")


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    p = argparse.ArgumentParser(prog="python -m benchmarks.joint", description=__doc__)
    p.add_argument("--data", default=os.environ.get("ACCORD_DATA", "../shared/data"))
    p.add_argument("--quick", action="store_true", help="few seeds, noise levels and pairs")
    p.add_argument("--seeds", type=int, default=None)
    p.add_argument("--pairs", type=int, default=None, help="CMU pairs per gap (3DV: 10)")
    p.add_argument("--sigmas", default=None, help="comma-separated noise levels")
    p.add_argument(
        "--sections",
        default="choices,dims,coupling,kterms,fig6-11,fig6-28,fig7-33,cmu,hotel",
        help="comma-separated sections to run",
    )
    p.add_argument("--k", type=int, default=7, help="Kronecker terms (cmu and hotel sections)")
    p.add_argument(
        "--hotel-gaps",
        default="80,90,100",
        help="comma-separated frame gaps of the hotel section (the stretch target's: 80-100)",
    )
    p.add_argument(
        "--all-gaps",
        default=_ALL_GAPS,
        help="comma-separated frame gaps of the house-all and hotel-all sections",
    )
    p.add_argument(
        "--cache",
        type=Path,
        default=None,
        help="JSON-lines file of finished all-pairs runs: appended to, and reused on a re-run "
        "(keyed by sequence, k, gap and pair; start a new file after changing the code)",
    )
    p.add_argument(
        "--db",
        type=Path,
        default=None,
        help="run the all-pairs sections as accord.batch jobs stored in this SQLite file "
        "(keyed by inputs, settings and accord version; a rerun resumes)",
    )
    where = p.add_mutually_exclusive_group()
    where.add_argument(
        "--scheduler", metavar="ADDRESS", help="with --db: run the jobs on this Dask cluster"
    )
    where.add_argument("--dask", action="store_true", help="with --db: on a Dask LocalCluster")
    p.add_argument("--workers", type=int, help="with --db: local pool / LocalCluster processes")
    p.add_argument("--out", type=Path, default=Path("bench-results/joint.md"))
    args = p.parse_args(argv)
    if (args.scheduler or args.dask or args.workers) and args.db is None:
        p.error("--scheduler, --dask and --workers run batch jobs: give --db too")
    if args.db is not None and args.cache is not None:
        p.error("give --cache or --db, not both")
    quick = args.quick
    seeds = args.seeds or (1 if quick else 3)
    pairs = args.pairs or (1 if quick else 10)
    sigmas = [0.0, 4.0, 8.0] if quick else [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
    if args.sigmas:
        sigmas = [float(v) for v in args.sigmas.split(",")]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    try:
        frames: np.ndarray | None = M.load_cmu("house", args.data)
    except FileNotFoundError:
        frames = None

    parts = [
        "## Joint graph matching and clustering (Krahn et al. 2021, Figs. 5-7)",
        "",
        f"Command: `python -m benchmarks.joint{' --quick' if quick else ''}"
        f"{f' --seeds {args.seeds}' if args.seeds else ''}"
        f"{f' --pairs {args.pairs}' if args.pairs else ''}"
        f"{f' --sigmas {args.sigmas}' if args.sigmas else ''}"
        f"{f' --k {args.k}' if args.k != 7 else ''}"
        f"{f' --hotel-gaps {args.hotel_gaps}' if args.hotel_gaps != '80,90,100' else ''}"
        f"{f' --all-gaps {args.all_gaps}' if args.all_gaps != _ALL_GAPS else ''}"
        f"{f' --db {args.db}' if args.db else ''}"
        f"{f' --scheduler {args.scheduler}' if args.scheduler else ''}"
        f"{' --dask' if args.dask else ''}"
        f"{f' --workers {args.workers}' if args.workers else ''}"
        f" --sections {args.sections}`; "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores (shared, loaded "
        f"by other jobs), {_dt.date.today().isoformat()}. Timings are wall-clock seconds "
        "per pair unless marked CPU.",
        "",
        f"accord commit {_commit()}; settings: k = {args.k}, seeds {seeds}, pairs per gap "
        f"{pairs}, noise levels {', '.join(f'{v:g}' for v in sigmas)}, all-pairs gaps "
        f"{args.all_gaps}.",
        "",
    ]
    todo = set(args.sections.split(","))
    if "choices" in todo:
        parts += _choices_section(frames, quick)
        args.out.write_text("\n".join(parts) + "\n")
    if "dims" in todo and frames is not None:
        parts += _dims_section(frames, quick)
        args.out.write_text("\n".join(parts) + "\n")
    if "coupling" in todo:
        parts += _coupling_section(sigmas, seeds)
        args.out.write_text("\n".join(parts) + "\n")
    if "kterms" in todo:
        ksig = [0.0, 5.0, 10.0, 15.0, 20.0]
        parts += kterms_section(11, [3, 4, 5, 6], ksig, 2 if quick else 10)
        parts += kterms_section(28, [3, 5, 7], ksig, 1 if quick else 2)
        args.out.write_text("\n".join(parts) + "\n")

    sweeps = [
        ("fig6-11", 11, 0, 4, "Fig. 6 (left): 11 nodes, Gaussian noise"),
        ("fig6-28", 28, 0, 3, "Fig. 6 (right): 28 nodes, Gaussian noise"),
        ("fig7-33", 28, 5, 3, "Fig. 7: 28 nodes + 5 clustered outliers (non-uniform clusters)"),
    ]
    for tag, nodes, outl, k, title in sweeps:
        if tag not in todo:
            continue
        print(title, file=sys.stderr, flush=True)
        res = synthetic_sweep(nodes, sigmas, seeds, k, outl)
        png = args.out.parent / f"joint-{tag}.png"
        plotted = _plot(res, png, title)
        active = res["methods"]["joint"]["active"]
        parts_ = res["methods"]["joint"]["decomposed"]
        sch = (
            " 'Schellewald + clustering' is the paper's baseline: Schellewald & Schnörr's lift "
            "(PSD side n² + 1) with the same cuts and coupling (`relaxation='schellewald'`, "
            "SCS), its own rounding."
            if "Schellewald + clustering" in res["methods"]
            else ""
        )
        parts += [
            f"### {title}",
            "",
            f"{seeds} seed(s) per sigma; joint SDP with k = {k} Kronecker terms, HOPE d ≤ 2, "
            "Clarabel; 'joint' is the paper's rounding (`refine=False`), 'joint + polish' the same "
            "with the polish (IPFP then 2-opt, `refine=True`, the default)."
            + sch
            + " Share of instances whose coupled optimum came from the parts (`decompose`), "
            "per sigma: "
            + ", ".join(f"{a:.2f}" for a in parts_)
            + "; coupling inequalities active (dual > 1e-6) in the program that gave the "
            "optimum, mean per sigma: " + ", ".join(f"{a:.0f}" for a in active) + ".",
            "",
            _sweep_table(res),
            "",
        ]
        if plotted:
            parts += [f"![{title}]({png.name})", ""]
        args.out.write_text("\n".join(parts) + "\n")  # partial results survive a stop

    if frames is not None and "cmu" in todo:
        gaps = list(range(0, 91, 10))
        print("CMU House", file=sys.stderr, flush=True)
        cmu = cmu_rows(frames, gaps, pairs, k=args.k, eps=1e-5)
        parts += [
            f"### Fig. 5, CMU House, joint rows ({pairs} first pair(s) per gap; 3DV protocol,"
            f" k = {args.k})",
            "",
            f"`joint_match(k={args.k}, max_dim=2, eps=1e-5)`: 'joint SDP' is the paper's "
            "rounding (`r.rounded`), '+ polish' the answer with the default polish "
            "(`r.assignment`, `refine=True`: each rounding polished by IPFP then 2-opt on K, "
            "best kept), from the same solve.",
            "",
            "| | " + " | ".join(str(g) for g in gaps) + " |",
            "|---" * (len(gaps) + 1) + "|",
            "| paper (first 10, MOSEK, ≈1.5 h/pair) | "
            + " | ".join(f"{v:g}" for v in PAPER_HOUSE_FIRST10)
            + " |",
            "| joint SDP m-acc | " + " | ".join(f"{v:.3f}" for v in cmu["acc"]) + " |",
            "| + polish m-acc | " + " | ".join(f"{v:.3f}" for v in cmu["refined"]) + " |",
            "| joint SDP objective ratio | " + " | ".join(f"{v:.3f}" for v in cmu["ratio"]) + " |",
            "| + polish objective ratio | "
            + " | ".join(f"{v:.3f}" for v in cmu["refined_ratio"])
            + " |",
            "| median wall s/pair | " + " | ".join(f"{v:.1f}" for v in cmu["seconds"]) + " |",
            "| median CPU s/pair | " + " | ".join(f"{v:.1f}" for v in cmu["cpu"]) + " |",
            "",
        ]
    if "hotel" in todo:
        hotel_gaps = [int(g) for g in args.hotel_gaps.split(",")]
        parts += _hotel_section(args.data, pairs, args.k, hotel_gaps)
    for sequence in ("house", "hotel"):
        if f"{sequence}-all" in todo:
            all_gaps = [int(g) for g in args.all_gaps.split(",")]
            batch: dict[str, Any] = {}
            if args.db is not None:
                engine = "dask" if args.dask or args.scheduler else "local"
                batch = {"db": args.db, "client": args.scheduler, "workers": args.workers}
                batch["engine"] = engine
            parts += all_pairs_section(
                sequence, args.data, args.k, all_gaps, args.out.parent, args.cache, **batch
            )
            args.out.write_text("\n".join(parts) + "\n")
    parts.append(f"Total benchmark time: {time.perf_counter() - started:.0f} s.")
    text = "\n".join(parts) + "\n"
    args.out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
