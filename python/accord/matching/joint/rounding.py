"""Stages 5-6 of the method: rounding the relaxed ``X`` and ``R``, the polish, the clusters."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from ..affinity import Affinity
from ..maxcut import cut_value
from ..pmsdp import polar
from ..solve import linear_assignment, two_opt
from .embedding import Embedding

__all__ = ["ipfp_refine"]


def _interleave(
    emb: Embedding,
    start: npt.NDArray[np.int64] | None,
    rotations: list[npt.NDArray[np.float64]] | None,
    iters: int = 50,
) -> npt.NDArray[np.int64]:
    """Alternate Procrustes for every ``R_c`` and an assignment for ``X`` to a fixed point."""
    perm = start
    Rs = rotations
    for _ in range(iters):
        if perm is not None:
            Rs = [polar(Q[:, perm] @ P.T) for P, Q in emb]
        assert Rs is not None
        score = sum((R @ P).T @ Q for (P, Q), R in zip(emb, Rs))
        new = linear_assignment(np.asarray(score), maximize=True)
        if perm is not None and np.array_equal(new, perm):
            break
        perm = new
    assert perm is not None
    return perm


def ipfp_refine(
    K: Affinity, start: npt.NDArray[np.int64] | npt.NDArray[np.float64], iters: int = 50
) -> npt.NDArray[np.int64]:
    """IPFP (Leordeanu et al. 2009) on the Lawler objective from ``start``.

    ``start`` is a permutation (``(n1,)`` ints: never returns one with a lower
    ``vec(X)ᵀ K vec(X)``) or a relaxed ``X`` (``(n1, n2)``, e.g. an SDP's: the best
    permutation met on the way is returned).
    """
    n1, n2 = K.n1, K.n2

    def vec(perm: npt.NDArray[np.int64]) -> npt.NDArray[np.float64]:
        X = np.zeros((n1, n2))
        ok = perm >= 0
        X[np.flatnonzero(ok), perm[ok]] = 1.0
        return X.reshape(-1, order="F")

    if np.ndim(start) == 2:
        best, best_obj = None, -np.inf
        x = np.asarray(start, dtype=np.float64).reshape(-1, order="F")
    else:
        best, best_obj = np.asarray(start, dtype=np.int64), K.objective(start)
        x = vec(best)
    for _ in range(iters):
        Kx = K.matvec(x)
        b_perm = linear_assignment(Kx.reshape(n1, n2, order="F"), maximize=True)
        b = vec(b_perm)
        obj = K.objective(b_perm)
        if obj > best_obj:
            best, best_obj = b_perm, obj
        step = b - x
        C = float(Kx @ step)
        D = float(step @ K.matvec(step))
        if np.allclose(step, 0) or C <= 1e-12 * max(1.0, abs(best_obj)):
            break
        x = b if D >= 0 else x + min(-C / D, 1.0) * step
    assert best is not None
    return np.asarray(best, dtype=np.int64)


def _round_matching(
    K: Affinity,
    Xr: npt.NDArray[np.float64],
    Rs: list[npt.NDArray[np.float64]],
    emb: Embedding,
    refine: bool,
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """The best, by the Lawler objective, of three roundings of the SDP's answer.

    The candidates are the assignment of ``X`` and the interleavings started from it and
    from the relaxed ``R`` (``Rs``, one per embedding, made orthogonal here). Returns the
    best candidate and, with ``refine``, the best of the candidates each polished
    (:func:`_polish`) and of the polish from the relaxed ``X`` (the one that polishes best
    need not be the best before: on CMU House the plain assignment often is); without,
    the best candidate again.
    """
    plain = linear_assignment(Xr, maximize=True)
    Ro = [polar(R) for R in Rs]
    cands = [plain, _interleave(emb, plain, None), _interleave(emb, None, Ro)]
    best = cands[int(np.argmax([K.objective(c) for c in cands]))]
    if not refine:
        return best, best
    return best, _polish(K, cands, Xr)


def _polish(
    K: Affinity, cands: list[npt.NDArray[np.int64]], Xr: npt.NDArray[np.float64]
) -> npt.NDArray[np.int64]:
    """The best, by ``K``'s objective, of IPFP then 2-opt from every candidate and the relaxed X.

    IPFP started at the SDP's relaxed ``X`` itself adds the most on CMU Hotel's wide gaps
    (gap 70: m-acc 0.89 → 0.98 over 10 pairs, ``bench-results/joint-notes.md``). IPFP stops
    where no linear-assignment step improves; the 2-opt exchanges (:func:`two_opt`) climb
    on from there (Hotel, first 10 pairs: gaps 40 and 50 from 0.987 to 1.0, objective
    ratio 0.998 → 1.0; ≈1 ms per start at 30 nodes).
    """
    starts: list[npt.NDArray[np.int64] | npt.NDArray[np.float64]] = [*cands, Xr]
    polished = [two_opt(K, ipfp_refine(K, c)) for c in starts]
    return polished[int(np.argmax([K.objective(c) for c in polished]))]


def _best_cut(W: npt.NDArray[np.float64], labels: npt.NDArray[np.int64]) -> int:
    return int(np.argmax([cut_value(W, lab) for lab in labels]))


def _pick_clusters(
    w1: npt.NDArray[np.float64],
    w2: npt.NDArray[np.float64],
    l1: npt.NDArray[np.int64],
    l2: npt.NDArray[np.int64],
    perm: npt.NDArray[np.int64],
    n1: int,
    n2: int,
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """The candidate pair that best agrees with the matching, then has the largest cut."""
    real = np.flatnonzero((np.arange(len(perm)) < n1) & (perm < n2))
    best: tuple[float, float] | None = None
    pick = (l1[0], l2[0])
    pairs: list[tuple[Any, Any]] = (
        list(zip(l1, l2)) if len(l1) == len(l2) else [(a, b) for a in l1 for b in l2]
    )
    for a, b in pairs:
        agree = np.mean(a[real] == b[perm[real]]) if len(real) else 1.0
        agree = max(agree, 1.0 - agree)  # labels are defined up to a swap
        key = (float(agree), cut_value(w1, a) + cut_value(w2, b))
        if best is None or key > best:
            best, pick = key, (a, b)
    return (
        np.asarray(pick[0][:n1], dtype=np.int64).copy(),
        np.asarray(pick[1][:n2], dtype=np.int64).copy(),
    )
