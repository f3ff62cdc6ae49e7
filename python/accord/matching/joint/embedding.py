"""Stages 1-3 of the method: the points' affinity ``K``, its KPSVD and the HOPE embeddings."""

from __future__ import annotations

import numbers
import time

import numpy as np
import numpy.typing as npt

from ...errors import MatchingInputError, ProblemTooLargeError, SolverSettingError
from ..affinity import Affinity, affinity, delaunay_affinity
from ..hope import hope
from ..kpsvd import KronTerms, kpsvd
from ..schellewald import MAX_DIM
from .settings import _Settings

__all__ = ["point_affinity"]

Embedding = list[tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]]
"""The ``(P_c, Q_c)`` point pairs (``d_c x n``, G1 and G2) of the registered terms."""


def _points(P: npt.ArrayLike, what: str) -> npt.NDArray[np.float64]:
    a = np.asarray(P, dtype=np.float64) if not isinstance(P, np.ndarray) else P
    if a.dtype == np.bool_ or not np.issubdtype(a.dtype, np.number):
        raise MatchingInputError(f"{what} must be numbers, got dtype {a.dtype}")
    a = np.asarray(a, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] not in (2, 3) or a.shape[0] < 3:
        raise MatchingInputError(
            f"{what} must have shape (n, 2) or (n, 3) with n >= 3, got {a.shape}"
        )
    if not np.isfinite(a).all():
        raise MatchingInputError(f"{what} holds NaN or inf")
    return a


def _delaunay3(P: npt.NDArray[np.float64]) -> npt.NDArray[np.int64]:
    from scipy.spatial import Delaunay

    # QJ joggles coplanar corners (prisms, pyramids), which plain Qhull rejects.
    tri = Delaunay(P, qhull_options="QJ")
    s = tri.simplices
    pairs = np.concatenate([s[:, [a, b]] for a in range(4) for b in range(a + 1, 4)])
    pairs = np.sort(pairs, axis=1)
    out: npt.NDArray[np.int64] = np.unique(pairs, axis=0).astype(np.int64)
    return out


def point_affinity(
    P1: npt.ArrayLike, P2: npt.ArrayLike, sigma: float = 2500.0, *, factorized: bool = False
) -> Affinity:
    """The Delaunay affinity of two 2-D or 3-D point sets (the CMU setting in 2-D).

    Edge weights are Euclidean lengths, edge affinity ``exp(-(l1 - l2)² / sigma)``, no node
    affinity. 2-D sets use :func:`~accord.matching.delaunay_affinity`; 3-D sets the edges of
    scipy's Delaunay tetrahedralisation. ``factorized=True`` keeps the graphs' factors
    (what FGM needs, see :func:`~accord.matching.affinity`).

    Raises
    ------
    MatchingInputError
        For point arrays of different dimension, or not ``(n, 2)``/``(n, 3)``.
    """
    a, b = _points(P1, "P1"), _points(P2, "P2")
    if a.shape[1] != b.shape[1]:
        raise MatchingInputError(f"P1 is {a.shape[1]}-D and P2 {b.shape[1]}-D")
    if a.shape[1] == 2:
        return delaunay_affinity(a, b, sigma=sigma, factorized=factorized)
    if not (isinstance(sigma, numbers.Real) and np.isfinite(sigma) and sigma > 0):
        raise SolverSettingError(f"sigma must be positive and finite, got {sigma!r}")
    e1, e2 = _delaunay3(a), _delaunay3(b)
    l1 = np.linalg.norm(a[e1[:, 0]] - a[e1[:, 1]], axis=1)
    l2 = np.linalg.norm(b[e2[:, 0]] - b[e2[:, 1]], axis=1)
    aff = np.exp(-((l1[:, None] - l2[None, :]) ** 2) / float(sigma))
    return affinity((len(a), e1), (len(b), e2), edge_aff=aff, factorized=factorized)


def _distances(P: npt.NDArray[np.float64], n: int) -> npt.NDArray[np.float64]:
    W = np.zeros((n, n))
    m = len(P)
    W[:m, :m] = np.linalg.norm(P[:, None, :] - P[None, :, :], axis=2)
    return W


def _pad(W: npt.NDArray[np.float64], m: int, n: int, what: str) -> npt.NDArray[np.float64]:
    if W.shape != (m, m):
        raise MatchingInputError(f"{what} must be {m} x {m}, got {W.shape}")
    out = np.zeros((n, n))
    out[:m, :m] = W
    return out


def _embeddings(terms: KronTerms, s: _Settings) -> Embedding:
    """The ``(P_c, Q_c)`` point pairs (G1, G2), one per registered embedding."""
    out = []
    n = terms.B.shape[1]
    for c in range(terms.k):
        if s.dims is not None:
            d = min(s.dims[c] if c < len(s.dims) else s.dims[-1], n)
            e1, e2 = hope(terms.B[c], dim=d), hope(terms.A[c], dim=d)
        else:
            e1, e2 = (
                hope(terms.B[c], threshold=s.threshold),
                hope(terms.A[c], threshold=s.threshold),
            )
            d = max(e1.dim, e2.dim)  # the published rule: unify to the larger rank
            if s.max_dim is not None:
                d = min(d, s.max_dim)
            e1, e2 = hope(terms.B[c], dim=d), hope(terms.A[c], dim=d)
        out.append((e1.left, e2.left))
        if not (e1.symmetric and e2.symmetric):
            out.append((e1.right, e2.right))
    return out


def _prepare(
    P1: npt.ArrayLike, P2: npt.ArrayLike, K: Affinity | None, sigma: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], Affinity, int]:
    a, b = _points(P1, "P1"), _points(P2, "P2")
    if K is None:
        K = point_affinity(a, b, sigma)
    elif not isinstance(K, Affinity):
        raise MatchingInputError(f"K must be an accord.matching.Affinity, got {type(K).__name__}")
    if (K.n1, K.n2) != (len(a), len(b)):
        raise MatchingInputError(f"K is for {K.n1} x {K.n2} nodes, the points {len(a)} x {len(b)}")
    return a, b, K, max(len(a), len(b))


def _embed(
    K: Affinity, n: int, s: _Settings, t0: float
) -> tuple[Affinity, Embedding, dict[str, float]]:
    """``K`` padded to ``n x n``, its embeddings (KPSVD + HOPE) and the first stage times."""
    Kp = K if n == K.n1 == K.n2 else K.padded(n, n)
    stages: dict[str, float] = {"affinity": time.perf_counter() - t0}
    t = time.perf_counter()
    if s.relaxation == "schellewald":
        if n * n > MAX_DIM:
            raise ProblemTooLargeError(
                f"Schellewald's lift has a PSD block of side n² + 1 = {n * n + 1}; at most "
                f"{MAX_DIM + 1} is accepted (use relaxation='embedding')"
            )
        return Kp, [], stages
    emb = _embeddings(kpsvd(Kp, k=s.k), s)
    stages["kpsvd+hope"] = time.perf_counter() - t
    return Kp, emb, stages
