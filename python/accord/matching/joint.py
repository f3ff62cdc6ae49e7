"""Joint graph matching and two-way clustering by one SDP (Krahn, Bernard & Golyanik 2021).

Pipeline of Alg. 1 of "Convex Joint Graph Matching and Clustering via Semidefinite
Relaxations" (3DV 2021), for two point sets ``P1`` (``n1``) and ``P2`` (``n2``):

1. ``K``: the Lawler affinity of their Delaunay graphs (edge affinity
   ``exp(-(l1 - l2)² / sigma)``, no node affinity; 2-D through
   :func:`~accord.matching.delaunay_affinity`, 3-D through scipy's Delaunay), padded with
   dummy nodes to ``n = max(n1, n2)``; ``W1``, ``W2``: Euclidean distances (§2.1).
2. KPSVD: ``K ≈ Σ_{c<k} A_c ⊗ B_c`` (:mod:`~accord.matching.kpsvd`, Eq. 8).
3. HOPE embeddings of every ``B_c`` (G1) and ``A_c`` (G2) (:mod:`~accord.matching.hope`).
4. One SDP: the point-registration relaxation of every embedding pair sharing ``X``
   (:mod:`~accord.matching.pmsdp`, Eq. 10), the MAX-CUT relaxation of both graphs
   (:mod:`~accord.matching.maxcut`, Eq. 11) and the coupling (Eqs. 6, 12-14).
5. Rounding: ``X`` by linear assignment and interleaved Procrustes, the clusters by random
   hyperplanes.
6. (Default, not in the paper) every rounding of ``X``, and the relaxed ``X`` itself,
   polished by IPFP and 2-opt exchanges on ``K``, the best kept (``refine``).

The coupling
------------
Eq. 6 asks ``X_ij ≤ (y1_i y2_j + 1) / 2``: a matched pair lies in the same cluster.
``coupling="joint"`` (default) relaxes it exactly as written: the two graphs' Gram
matrices are the diagonal blocks of one ``[[1, yᵀ], [y, G]] ⪰ 0`` over the stacked
``y = [y1; y2]``, ``diag(G) = 1``, and ``X_ij ≤ (1 + G[i, n + j]) / 2`` reads the cross
block. Through ``z = (1 + y) / 2`` and ``L̄ = (11ᵀ + 1yᵀ + y1ᵀ + G) / 4`` this is the paper's
``[[1, zᵀ], [z, L̄]] ⪰ 0`` (Eq. 14) with ``diag(L̄) = z`` (``z_i² = z_i``) and with ``L̄``'s
diagonal blocks being the clustering's own lifts.

``coupling="paper"`` is Eqs. 11-14 literally: separate clustering blocks per graph, a
third block ``[[1, zᵀ], [z, L̄]] ⪰ 0`` with ``diag(L̄) = z`` tied, and ``X_ij ≤ L̄[i, n + j]``
(the cross block). ``L̄ = zzᵀ`` makes ``L̄[i, n + j] = 1`` only when both nodes have
``y = +1``, so Eq. 13 is *not* equivalent to Eq. 6: it allows matches inside the ``+1``
cluster only. ``coupling="none"`` drops the coupling (the paper's "without clustering
constraint" ablation): the matching and the two cuts are then separate SDPs.

Deviations from the published MATLAB code (see ``shared/notes/joint-matching-sdp.md``)
---------------------------------------------------------------------------------------
* The coupling uses the cross block ``(i, n + j)`` as Eq. 13 says, not ``(n + i, n + j)``,
  and ties ``diag(L̄) = z``; without the tie ``L̄`` can grow on its diagonal and the
  coupling never binds.
* Every Kronecker term's embedding reaches the SDP. For a symmetric ``K`` (every undirected
  affinity) the factors are symmetric, so HOPE's left and right embeddings coincide and only
  one of them is registered (registering both counts the same term twice). The published
  code passes ``U1, V1, U2, V2, U3, V3, U4`` for ``k = 7``: four terms, the first three
  twice.
* ``R`` is a full orthogonal matrix as in Eq. 10 (the published code declares it symmetric
  and banded); ``band`` restores the banding as an option.
* Each Maron block is split exactly into small blocks for larger graphs (see
  :mod:`~accord.matching.pmsdp`),
  and the program is assembled in vectorised form and passed to Clarabel/SCS directly
  (cvxpy's per-constraint compilation took longer than the solve); ``solver="mosek"``
  goes through cvxpy.
* ``coupling="joint"`` is solved in parts when that is exact (``decompose``, default):
  the matching SDP and the two cuts alone bound the coupled optimum from above, and a
  cross block ``C = V1 Q V2ᵀ`` (``V`` the cuts' Gram factors, ``‖Q‖₂ ≤ 1``, a small SDP)
  that satisfies ``X_ij ≤ (1 + C_ij) / 2`` at the matching's ``X`` reaches that bound. If
  none exists, the cuts are solved again coupled to that ``X`` with the whole Gram matrix
  free; if that still falls short of the bound by more than ten times the solver
  tolerance, the coupled program is solved whole. On the synthetic instances the coupling
  never lowers the optimum (``bench-results/joint.md``, "Does the coupling bind?"), and the
  28-node joint SDP takes ≈3.5 s instead of ≈9 s: the dense Gram block over both graphs
  (side ``2n + 1``) no longer sits in the matching's interior-point solve. A decomposed
  answer by the cross block reports ``coupling_active = 0`` (the separate programs'
  duals, with zero multipliers on the coupling, are then dual optimal for the coupled
  program); one by the re-solved cuts, that program's active rows.
* The matching term is scaled by ``1 / Σ_c ‖P_c‖_F ‖Q_c‖_F`` and each cut by
  ``1 / Σ_{u<v} W_uv``, so that both lie in ``[0, 1]`` and ``cluster_weight`` (default 1,
  the published weight) means the same on every instance.
* Rounding tries both interleavings (from ``X`` and from ``R``) and, in addition, the plain
  assignment of ``X``, and keeps the one with the best Lawler objective ``vec(X)ᵀ K vec(X)``
  (the problem being solved) rather than the lowest embedding residual. Clusters come from
  random hyperplanes through the Gram matrix (``sign(y)`` is 0 by symmetry), choosing
  the best cut among those that agree most with the rounded matching.
* By default (``refine=True``) each rounded matching, and the relaxed ``X`` itself, is then
  polished by IPFP and then 2-opt exchanges (:func:`~accord.matching.two_opt`) on the
  Lawler objective and the best kept, a local ascent from the SDP's answer on the problem
  the SDP relaxes: at the embedding dimension affordable here (``d = 2``) the embedding problem
  itself prefers wrong matchings (``bench-results/joint-dims.md``), and the polish corrects
  them (CMU House, first 10 pairs: m-acc 1.0 at gaps 0-90, ``bench-results/joint-cmu-k4.md``).
"""

from __future__ import annotations

import numbers
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from ..errors import MatchingInputError, ProblemTooLargeError, SolverSettingError
from ._conic import ConicProgram, ConicSolution
from .affinity import Affinity, affinity, delaunay_affinity
from .hope import hope
from .kpsvd import KronTerms, kpsvd
from .maxcut import (
    add_gram,
    cut_objective,
    cut_value,
    gram,
    gram_factor,
    hyperplane_labels,
    weights,
)
from .pmsdp import Registration, add_registration, polar, reduced_costs
from .schellewald import MAX_DIM, gangster_free, round_lifted
from .solve import linear_assignment, solve, two_opt

__all__ = [
    "COUPLINGS",
    "RELAXATIONS",
    "JointResult",
    "ipfp_refine",
    "joint",
    "joint_match",
    "point_affinity",
]

COUPLINGS = ("joint", "paper", "none")
"""Coupling variants of :func:`joint` (see the module docs)."""

RELAXATIONS = ("embedding", "schellewald")
"""Matching relaxations of :func:`joint`: the paper's embedding SDP, or Schellewald's lift."""


@dataclass(frozen=True, eq=False)
class JointResult:
    """A matching (and clustering) by :func:`joint` or :func:`joint_match`.

    Attributes
    ----------
    assignment : numpy.ndarray of int64, shape (n1,)
        Node of G2 matched to each node of G1, ``-1`` for a dummy.
    clusters1, clusters2 : numpy.ndarray of int64 or None
        0/1 cluster labels of the nodes of G1 and G2 (``None`` for :func:`joint_match`).
    objective : float
        ``vec(X)ᵀ K vec(X)`` of the assignment (the Lawler objective, Eq. 2).
    seconds : float
        Wall-clock time of the whole call (``K``, KPSVD, HOPE, SDP, rounding).
    sdp_seconds : float
        Time inside the SDP solver(s).
    sdp_value : float
        Optimum of the relaxation (in the normalised units described in the module docs).
    status : str
        The solver's status.
    dims : tuple of int
        Embedding dimension of each registered Kronecker term.
    coupling_active : int
        Coupling inequalities with a dual value above ``1e-6`` (0 without coupling): the
        number of constraints that bind at the optimum.
    X : numpy.ndarray, shape (n, n)
        The relaxed ``X`` (with dummy rows/columns when ``n1 ≠ n2``).
    stages : dict
        Seconds per stage.
    rounded : numpy.ndarray of int64
        The paper's rounding alone, before the IPFP + 2-opt polish (``refine``).
    pairs, rounds : int
        Size of the final support and number of SDP solves (see ``support`` in
        :func:`joint`).
    decomposed : bool
        Whether the coupled optimum came from the matching and the cuts solved apart
        (``decompose`` in :func:`joint`).
    """

    assignment: npt.NDArray[np.int64]
    clusters1: npt.NDArray[np.int64] | None
    clusters2: npt.NDArray[np.int64] | None
    objective: float
    seconds: float
    sdp_seconds: float
    sdp_value: float
    status: str
    dims: tuple[int, ...]
    coupling_active: int
    X: npt.NDArray[np.float64]
    stages: dict[str, float] = field(default_factory=dict)
    rounded: npt.NDArray[np.int64] | None = None
    """The paper's rounding before the IPFP + 2-opt polish (equal to ``assignment`` when
    ``refine=False``)."""
    pairs: int = 0
    """Pairs ``(i, j)`` in the SDP's final support (``n²`` without column generation)."""
    rounds: int = 1
    """SDP solves of the column generation (1 without it)."""
    decomposed: bool = False
    """Whether the coupled optimum came from the parts (``decompose`` in :func:`joint`)."""

    def to_dict(self) -> dict[str, Any]:
        """The result as JSON-ready values (without ``X``)."""
        return {
            "method": "joint" if self.clusters1 is not None else "joint-match",
            "assignment": self.assignment.tolist(),
            "rounded": None if self.rounded is None else self.rounded.tolist(),
            "clusters1": None if self.clusters1 is None else self.clusters1.tolist(),
            "clusters2": None if self.clusters2 is None else self.clusters2.tolist(),
            "objective": self.objective,
            "seconds": self.seconds,
            "sdp_seconds": self.sdp_seconds,
            "sdp_value": self.sdp_value,
            "status": self.status,
            "dims": list(self.dims),
            "coupling_active": self.coupling_active,
            "pairs": self.pairs,
            "rounds": self.rounds,
            "decomposed": self.decomposed,
            "stages": dict(self.stages),
        }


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


@dataclass(frozen=True)
class _Settings:
    k: int
    threshold: float
    max_dim: int | None
    dims: tuple[int, ...] | None
    band: int | None
    split: bool | None
    solver: str
    eps: float | None
    coupling: str
    cluster_weight: float
    tries: int
    seed: int
    support: int | None
    verbose: bool = False
    decompose: bool = True
    relaxation: str = "embedding"


def _check(
    k: object,
    threshold: object,
    max_dim: object,
    band: object,
    solver: object,
    coupling: object,
    cluster_weight: object,
    tries: object,
) -> None:
    def positive_int(v: object, what: str, allow_none: bool = False, zero: bool = False) -> None:
        if allow_none and v is None:
            return
        lo = 0 if zero else 1
        if isinstance(v, bool) or not isinstance(v, numbers.Integral) or int(v) < lo:
            raise SolverSettingError(f"{what} must be an integer >= {lo}, got {v!r}")

    positive_int(k, "k")
    positive_int(max_dim, "max_dim", allow_none=True)
    positive_int(band, "band", allow_none=True, zero=True)
    positive_int(tries, "tries")
    if isinstance(threshold, bool) or not isinstance(threshold, numbers.Real):
        raise SolverSettingError(f"threshold must be a number, got {threshold!r}")
    if not 0 < float(threshold) <= 1:
        raise SolverSettingError(f"threshold must be in (0, 1], got {threshold}")
    if not isinstance(solver, str):
        raise SolverSettingError(f"solver must be a name, got {type(solver).__name__}")
    if coupling not in COUPLINGS:
        raise SolverSettingError(f"coupling must be one of {COUPLINGS}, got {coupling!r}")
    if (
        isinstance(cluster_weight, bool)
        or not isinstance(cluster_weight, numbers.Real)
        or not np.isfinite(float(cluster_weight))
        or float(cluster_weight) < 0
    ):
        raise SolverSettingError(f"cluster_weight must be >= 0, got {cluster_weight!r}")


def _embeddings(
    terms: KronTerms, s: _Settings
) -> list[tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]]:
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


def _interleave(
    emb: list[tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]],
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


@dataclass(frozen=True, eq=False)
class _Matching:
    """The matching part of a program: ``X`` (``-1`` off the support) and its rows."""

    xv: npt.NDArray[np.int64]
    regs: list[Registration]
    row_sums: npt.NDArray[np.int64]
    col_sums: npt.NDArray[np.int64]
    lift: tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.int64]] | None = None
    """Schellewald's lift: ``(p, q, var)``, ``Z[p, q]`` (``p > q``) at ``x[var]``."""

    def lifted(self, x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """``Y = [[1, xᵀ], [x, Z]]`` of Schellewald's lift (``x = vec(X)``, column-major)."""
        assert self.lift is not None
        p, q, z = self.lift
        xf = self.relaxed(x).reshape(-1, order="F")
        Y = np.zeros((len(xf) + 1, len(xf) + 1))
        Y[0, 0] = 1.0
        Y[0, 1:] = Y[1:, 0] = xf
        Y[1 + np.arange(len(xf)), 1 + np.arange(len(xf))] = xf
        Y[1 + p, 1 + q] = Y[1 + q, 1 + p] = x[z]
        return Y

    @property
    def pairs(self) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
        ii, jj = np.nonzero(self.xv >= 0)
        return ii.astype(np.int64), jj.astype(np.int64)

    def relaxed(self, x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        out: npt.NDArray[np.float64] = np.where(self.xv >= 0, x[np.maximum(self.xv, 0)], 0.0)
        return out


def _build_matching(
    prog: ConicProgram,
    n: int,
    emb: list[tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]],
    band: int | None,
    split: bool | None,
    support: npt.NDArray[np.bool_] | None = None,
) -> _Matching:
    xv, row_sums, col_sums = _doubly_stochastic(prog, n, support)
    scale = sum(float(np.linalg.norm(P) * np.linalg.norm(Q)) for P, Q in emb) or 1.0
    regs = [add_registration(prog, xv, P, Q, 1.0 / scale, band, split) for P, Q in emb]
    return _Matching(xv, regs, row_sums, col_sums)


def _doubly_stochastic(
    prog: ConicProgram, n: int, support: npt.NDArray[np.bool_] | None
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """``X ≥ 0`` with unit row and column sums on ``support``: its indices and sum rows."""
    xv = np.full((n, n), -1, dtype=np.int64)
    keep = np.ones((n, n), bool) if support is None else support
    ii, jj = np.nonzero(keep)
    xv[ii, jj] = prog.variables(len(ii))
    x = xv[ii, jj]
    row_sums = prog.equal(n, ii, x, 1.0, 1.0)  # rows sum to 1
    col_sums = prog.equal(n, jj, x, 1.0, 1.0)  # columns sum to 1
    prog.less(len(ii), np.arange(len(ii)), x, -1.0, 0.0)  # X >= 0
    return xv, row_sums, col_sums


def _build_lifted(prog: ConicProgram, n: int, K: Affinity) -> _Matching:
    """Schellewald & Schnörr's lift of ``x = vec(X)`` (see :mod:`~accord.matching.schellewald`).

    ``[[1, xᵀ], [x, Z]] ⪰ 0`` with ``diag(Z) = x``, the gangster zeros and ``X`` doubly
    stochastic; maximises ``<K, Z> / (n λ_max(K))``, at most 1 on permutations
    (``xᵀKx ≤ ‖x‖² λ_max`` with ``‖x‖² = n``) like the cuts' normalised terms.
    """
    xv, row_sums, col_sums = _doubly_stochastic(prog, n, None)
    xf = xv.reshape(-1, order="F")  # x_p at p = j n + i, K's order
    N = n * n
    p, q = gangster_free(n)
    z = prog.variables(len(p))
    blk = prog.psd([N + 1])[0]
    idx = 1 + np.arange(N)
    prog.psd_const(blk, 0, 0, 1.0)
    prog.psd_entry(blk, idx, 0, xf)
    prog.psd_entry(blk, idx, idx, xf)  # diag(Z) = x
    prog.psd_entry(blk, 1 + p, 1 + q, z)
    Kd = K.to_dense()
    lam = float(np.linalg.eigvalsh((Kd + Kd.T) / 2.0)[-1])
    scale = n * lam if lam > 0 else 1.0
    prog.minimise(xf, -np.diag(Kd) / scale)
    prog.minimise(z, -(Kd[p, q] + Kd[q, p]) / scale)
    return _Matching(xv, [], row_sums, col_sums, lift=(p, q, z))


def _initial_support(K: Affinity, n: int, per_node: int) -> npt.NDArray[np.bool_]:
    """The ``per_node`` best partners of every node by spectral matching, plus its assignment.

    Scores are the leading eigenvector of ``K`` (SM, Leordeanu & Hebert 2005, through
    :func:`~accord.matching.solve`); its assignment keeps the support's doubly stochastic
    polytope non-empty.
    """
    sm = solve(K, n, n, method="sm")
    S = np.asarray(sm.X)
    keep = np.zeros((n, n), bool)
    t = min(per_node, n)
    rows = np.argsort(-S, axis=1)[:, :t]
    keep[np.arange(n)[:, None], rows] = True
    cols = np.argsort(-S, axis=0)[:t, :]
    keep[cols, np.arange(n)[None, :]] = True
    keep[np.arange(n), sm.assignment] = True
    return keep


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
    n: int,
    Xr: npt.NDArray[np.float64],
    x: npt.NDArray[np.float64],
    regs: list[Registration],
    emb: list[tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]],
    refine: bool,
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """The best, by the Lawler objective, of three roundings of the SDP's answer.

    The candidates are the assignment of ``X`` and the interleavings started from it and
    from the relaxed ``R``. Returns the best candidate and, with ``refine``, the best of the
    candidates each polished (:func:`_polish`) and of the polish from the relaxed ``X``
    (the one that polishes best need not be the best before: on CMU House the plain
    assignment often is); without, the best candidate again.
    """
    plain = linear_assignment(Xr, maximize=True)
    Rs = []
    for reg in regs:
        r = np.zeros(reg.d * reg.d)
        r[reg.kept] = x[reg.r]
        Rs.append(polar(r.reshape(reg.d, reg.d, order="F")))
    cands = [plain, _interleave(emb, plain, None), _interleave(emb, None, Rs)]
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
) -> tuple[
    Affinity, list[tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]], dict[str, float]
]:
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


def _solve(prog: ConicProgram, s: _Settings) -> ConicSolution:
    sol = prog.solve(s.solver, eps=s.eps, verbose=s.verbose)
    if not np.all(np.isfinite(sol.x)):
        raise SolverSettingError(f"{s.solver} returned no solution (status {sol.status})")
    return sol


def _settings(
    k: int,
    threshold: float,
    max_dim: int | None,
    dims: tuple[int, ...] | None,
    band: int | None,
    split: bool | None,
    solver: str,
    eps: float | None,
    coupling: str,
    cluster_weight: float,
    tries: int,
    seed: int,
    support: int | None = None,
    verbose: bool = False,
    decompose: bool = True,
    relaxation: str = "embedding",
) -> _Settings:
    _check(k, threshold, max_dim, band, solver, coupling, cluster_weight, tries)
    if support is not None and (
        isinstance(support, bool) or not isinstance(support, numbers.Integral) or support < 1
    ):
        raise SolverSettingError(f"support must be an integer >= 1 or None, got {support!r}")
    if relaxation not in RELAXATIONS:
        raise SolverSettingError(f"relaxation must be one of {RELAXATIONS}, got {relaxation!r}")
    if relaxation == "schellewald" and support is not None:
        raise SolverSettingError("support (column generation) needs relaxation='embedding'")
    if dims is not None:
        dims = tuple(int(d) for d in dims)
        if not dims or min(dims) < 1:
            raise SolverSettingError(f"dims must be positive integers, got {dims!r}")
    return _Settings(
        int(k),
        float(threshold),
        max_dim,
        dims,
        band,
        None if split is None else bool(split),
        solver.lower(),
        eps,
        str(coupling),
        float(cluster_weight),
        int(tries),
        int(seed),
        None if support is None else int(support),
        bool(verbose),
        bool(decompose),
        str(relaxation),
    )


_CERTIFY_TOL = 1e-7
"""Reduced costs above ``-_CERTIFY_TOL`` (objective normalised to [0, 1]) count as >= 0."""


@dataclass(frozen=True, eq=False)
class _Run:
    prog: ConicProgram
    sol: ConicSolution
    mat: _Matching
    extra: Any
    seconds: float
    rounds: int


def _column_generation(
    build: Callable[[ConicProgram, npt.NDArray[np.bool_] | None], tuple[_Matching, Any]],
    Kp: Affinity,
    n: int,
    s: _Settings,
) -> _Run:
    """Solve the SDP on a small support of ``X`` and grow it until its optimum is certified.

    The support starts from :func:`_initial_support`; after each solve the reduced cost of
    every left-out pair (:func:`~accord.matching.pmsdp.reduced_costs`) is checked, the
    pairs with a negative one join the support, and the SDP is solved again. When none is
    left, the dual of the restricted program is feasible for the full one, so both have the
    same optimum: the result is the full relaxation's, at the cost of the support's.
    Solvers reached through cvxpy return no PSD duals; they solve the full program.
    """
    direct = s.solver in ("clarabel", "scs")  # the solvers that return PSD duals
    support = None
    if s.support is not None and s.support < n and direct:
        support = _initial_support(Kp, n, s.support)
    seconds = 0.0
    rounds = 0
    while True:
        prog = ConicProgram()
        mat, extra = build(prog, support)
        sol = _solve(prog, s)
        seconds += sol.seconds
        rounds += 1
        if support is None or bool(support.all()):
            break
        if sol.cone_duals is None:  # no certificate possible: solve the full program
            support = None
            continue
        z = sol.cone_duals
        base = z[mat.row_sums][:, None] + z[mat.col_sums][None, :]
        rho = reduced_costs(prog, sol, mat.regs, base)
        grow = ~support & (rho < -_CERTIFY_TOL)
        if not grow.any():
            break
        support = support | grow
    return _Run(prog, sol, mat, extra, seconds, rounds)


def _assignment(perm: npt.NDArray[np.int64], n1: int, n2: int) -> npt.NDArray[np.int64]:
    out: npt.NDArray[np.int64] = np.asarray(perm[:n1], dtype=np.int64).copy()
    out[out >= n2] = -1
    out.setflags(write=False)
    return out


def joint_match(
    P1: npt.ArrayLike,
    P2: npt.ArrayLike,
    *,
    K: Affinity | None = None,
    sigma: float = 2500.0,
    k: int = 4,
    threshold: float = 0.93,
    max_dim: int | None = 2,
    dims: tuple[int, ...] | None = None,
    band: int | None = None,
    split: bool | None = None,
    solver: str = "clarabel",
    eps: float | None = 1e-5,
    refine: bool = True,
    support: int | None = None,
    verbose: bool = False,
) -> JointResult:
    """Graph matching alone by the embedding SDP of Krahn et al. 2021 (§3.2, no clustering).

    The parameters are those of :func:`joint` without the clustering ones; the default
    ``k = 4`` (the paper uses 7): on CMU House (first 10 pairs of every gap) the polished
    answer is as accurate with 4 terms (m-acc 1.0 at every gap) in half the time (≈6 s
    per pair, ``bench-results/joint-cmu-k4.md``).

    Example
    -------
    >>> import numpy as np, accord.matching as M
    >>> rng = np.random.default_rng(1)
    >>> P = rng.uniform(0, 300, (8, 2)); perm = rng.permutation(8)
    >>> r = M.joint_match(P, P[perm], k=2)
    >>> M.accuracy(r.assignment, np.argsort(perm))
    1.0
    """
    t0 = time.perf_counter()
    s = _settings(
        k, threshold, max_dim, dims, band, split, solver, eps, "none", 1.0, 1, 0, support, verbose
    )
    a, b, K, n = _prepare(P1, P2, K, sigma)
    Kp, emb, stages = _embed(K, n, s, t0)
    t = time.perf_counter()

    def build(prog: ConicProgram, sup: npt.NDArray[np.bool_] | None) -> tuple[_Matching, Any]:
        return _build_matching(prog, n, emb, s.band, s.split, sup), None

    run = _column_generation(build, Kp, n, s)
    stages["sdp"] = run.seconds
    stages["build"] = time.perf_counter() - t - run.seconds
    t = time.perf_counter()
    Xr = run.mat.relaxed(run.sol.x)
    rounded, perm = _round_matching(Kp, n, Xr, run.sol.x, run.mat.regs, emb, refine)
    stages["rounding"] = time.perf_counter() - t
    assignment = _assignment(perm, len(a), len(b))
    return JointResult(
        assignment=assignment,
        clusters1=None,
        clusters2=None,
        objective=K.objective(assignment),
        seconds=time.perf_counter() - t0,
        sdp_seconds=run.seconds,
        sdp_value=-run.sol.objective,
        status=run.sol.status,
        dims=tuple(P.shape[0] for P, _ in emb),
        coupling_active=0,
        X=Xr,
        stages=stages,
        rounded=_assignment(rounded, len(a), len(b)),
        pairs=int(np.count_nonzero(run.mat.xv >= 0)),
        rounds=run.rounds,
    )


def joint(
    P1: npt.ArrayLike,
    P2: npt.ArrayLike,
    *,
    K: Affinity | None = None,
    W1: npt.ArrayLike | None = None,
    W2: npt.ArrayLike | None = None,
    sigma: float = 2500.0,
    k: int = 4,
    threshold: float = 0.93,
    max_dim: int | None = 2,
    dims: tuple[int, ...] | None = None,
    band: int | None = None,
    split: bool | None = None,
    coupling: str = "joint",
    cluster_weight: float = 1.0,
    solver: str = "clarabel",
    eps: float | None = 1e-5,
    refine: bool = True,
    tries: int = 200,
    seed: int = 0,
    support: int | None = None,
    decompose: bool = True,
    relaxation: str = "embedding",
    verbose: bool = False,
) -> JointResult:
    """Match two point sets' Delaunay graphs and split each in two clusters, jointly.

    Parameters
    ----------
    P1, P2 : array_like, shape (n1, 2|3) and (n2, 2|3)
        Node coordinates; they give the graphs (Delaunay) and the clustering weights.
    K : Affinity, optional
        A ready-made affinity for the two graphs (default: :func:`point_affinity`).
    W1, W2 : array_like, optional
        Intra-graph weights for the cut (default: Euclidean distances, §2.1).
    sigma : float, default 2500.0
        Edge-affinity scale s² (pixels² for CMU).
    k : int, default 4
        Kronecker terms kept (the paper: 7 for CMU and 28 nodes, 6 for 11 nodes). With the
        default polish 4 is as accurate as the paper's counts at a fraction of the time:
        11 nodes, 50 instances: m-acc 0.707 (k = 4) against 0.691 (k = 6) in 0.46 s
        against 0.57 s; 28 nodes, 10 instances: 0.636 with k = 7 in 9.4 s, 0.707 with
        k = 5 in 5.9 s, 0.564 with k = 3 in 3.3 s; CMU House: 1.0 at every gap with k = 4
        (``bench-results/joint.md``, Kronecker terms; ``joint-cmu-k4.md``). The paper's
        rounding alone (``refine=False``) gains from more terms.
    threshold : float, default 0.93
        HOPE energy threshold that picks each term's dimension (then unified over the two
        graphs, at least 2).
    max_dim : int or None, default 2
        Cap on that dimension (the lift grows as ``d⁴``; ``None``: no cap).
    dims : tuple of int, optional
        Fixed dimension per term instead (the last one repeats).
    band : int, optional
        Keep only entries ``|row - col| <= band`` of each ``R`` (the published code's Rtol).
    split : bool, optional
        Split each Maron block into per-pair blocks (exact; default: where measured faster,
        see :func:`~accord.matching.pmsdp.split_pays`).
    coupling : {"joint", "paper", "none"}, default "joint"
        See the module docs.
    cluster_weight : float, default 1.0
        Weight of the (normalised) cuts against the (normalised) matching term.
    solver : str, default "clarabel"
        ``"clarabel"``, ``"scs"`` (both called directly), ``"mosek"`` or ``"cvxpy:NAME"``.
    eps : float or None, default 1e-5
        Solver tolerance (gap and feasibility); ``None``: the solver's own (1e-8 for
        Clarabel). 1e-5 saves a fifth of the iterations on CMU House with the same
        matchings (``bench-results/joint.md``, formulation choices).
    refine : bool, default True
        Polish each rounding of the SDP's answer, and the relaxed ``X`` itself, by IPFP on
        the Lawler objective (:func:`ipfp_refine`) and then 2-opt exchanges
        (:func:`~accord.matching.two_opt`), and keep the best (never lower than the best
        unpolished rounding). Not part of the paper's method: ``False`` gives the
        paper's rounding alone. On CMU House (first 10 pairs of every gap) the polish lifts
        m-acc from ≈0.67 to 1.0 at the large gaps (``bench-results/joint-cmu-k4.md``).
    tries : int, default 200
        Random hyperplanes for the cluster rounding.
    seed : int, default 0
        Seed of the hyperplanes.
    support : int, optional
        Solve by column generation: start from the ``support`` best partners of every node
        by spectral matching, and add left-out pairs whose reduced cost is negative until
        none is (:func:`~accord.matching.pmsdp.reduced_costs`). The optimum is the full
        relaxation's (certified by the dual), reached through smaller programs when the
        relaxed ``X`` is sparse. Default ``None``: every pair from the start. On CMU House
        (``k = 7``, ``d = 2``) the dual is degenerate, the support grows to ~835 of 900
        pairs and the solve takes longer (``bench-results/joint.md``), hence the default.
    decompose : bool, default True
        Solve a coupled program (``coupling`` ``"joint"`` or ``"paper"``) in parts when that
        is exact: the matching SDP and the two cuts alone bound its optimum; the cuts
        coupled to that matching's ``X`` (``X`` fixed) reach the bound when the coupling
        costs nothing at the optimum, and the parts together are then an optimum of the
        coupled program (within the solver tolerance, ``JointResult.decomposed``).
        Otherwise the coupled program is solved whole. The coupling's dense Gram block
        over both graphs no longer meets the matching's blocks in one interior-point
        solve (``bench-results/joint.md``, formulation choices). ``False``: always
        solve the coupled program whole.
    relaxation : {"embedding", "schellewald"}, default "embedding"
        The matching part of the SDP: the paper's embedding relaxation (Eq. 10), or the
        lift of Schellewald & Schnörr (2005) (:func:`~accord.matching.schellewald`, a PSD
        block of side ``n² + 1``), which with the cuts and the coupling is the paper's
        "Schellewald with clustering" baseline of Fig. 6 (left). The lift's term is
        ``<K, Z> / (n λ_max(K))``, at most 1 on permutations; ``k``, ``threshold``,
        ``max_dim``, ``dims``, ``band``, ``split`` and ``support`` do not apply. Its
        matching is rounded as :func:`~accord.matching.schellewald` does (``tries``
        Gaussian samples), then polished (``refine``). Use ``solver="scs"`` beyond about
        8 nodes: an interior-point solver's time grows as ``n¹²`` there.
    verbose : bool, default False
        Let the SDP solver print its iterations (on stdout), for long solves.

    Returns
    -------
    JointResult

    Raises
    ------
    MatchingInputError
        For bad point arrays, a ``K`` or ``W`` of the wrong size.
    ProblemTooLargeError
        For Schellewald's lift beyond 30 nodes (``n² > 900``).
    SolverSettingError
        For a setting out of range, an unknown or missing solver, or a solver failure.

    Example
    -------
    >>> import numpy as np, accord.matching as M
    >>> rng = np.random.default_rng(0)
    >>> P = np.vstack([rng.uniform(0, 100, (5, 2)), rng.uniform(400, 500, (5, 2))])
    >>> perm = rng.permutation(10)
    >>> r = M.joint(P, P[perm], k=2)
    >>> M.accuracy(r.assignment, np.argsort(perm))
    1.0
    >>> M.fscore(r.clusters1, [0] * 5 + [1] * 5)
    1.0
    """
    t0 = time.perf_counter()
    s = _settings(
        k,
        threshold,
        max_dim,
        dims,
        band,
        split,
        solver,
        eps,
        coupling,
        cluster_weight,
        tries,
        seed,
        support,
        verbose,
        decompose,
        relaxation,
    )
    a, b, K, n = _prepare(P1, P2, K, sigma)
    n1, n2 = len(a), len(b)
    w1 = _distances(a, n) if W1 is None else _pad(weights(W1, "W1"), n1, n, "W1")
    w2 = _distances(b, n) if W2 is None else _pad(weights(W2, "W2"), n2, n, "W2")
    Kp, emb, stages = _embed(K, n, s, t0)

    t = time.perf_counter()
    w = s.cluster_weight
    norm1, norm2 = max(w1.sum() / 2.0, 1e-300), max(w2.sum() / 2.0, 1e-300)

    def cuts(
        prog: ConicProgram, xv: npt.NDArray[np.int64], xfix: npt.NDArray[np.float64] | None
    ) -> tuple[float, npt.NDArray[np.int64], list[npt.NDArray[np.int64]]]:
        """Both cuts and the coupling on ``X``'s variables ``xv``, or on a fixed ``xfix``.

        Returns the objective's constant, the coupling rows and the Gram index arrays
        (one over both graphs for ``"joint"``, one per graph for ``"paper"``).
        """
        if s.coupling == "joint":
            _, G = add_gram(prog, 2 * n)
            const = cut_objective(prog, G[:n, :n], w1, w / norm1)
            const += cut_objective(prog, G[n:, n:], w2, w / norm2)
            ii, jj = np.nonzero(xv >= 0)
            rows = np.arange(len(ii))
            # X_ij - G[i, n + j] / 2 <= 1/2 (a left-out pair has X_ij = 0: always true)
            if xfix is not None:
                crows = prog.less(len(ii), rows, G[ii, n + jj], -0.5, 0.5 - xfix[ii, jj])
                return const, crows, [G]
            crows = prog.less(
                len(ii),
                np.concatenate([rows, rows]),
                np.concatenate([xv[ii, jj], G[ii, n + jj]]),
                np.concatenate([np.ones(len(ii)), -0.5 * np.ones(len(ii))]),
                0.5,
            )
            return const, crows, [G]
        y1, G1 = add_gram(prog, n)
        y2, G2 = add_gram(prog, n)
        const = cut_objective(prog, G1, w1, w / norm1)
        const += cut_objective(prog, G2, w2, w / norm2)
        crows = _paper_coupling(prog, xv, np.concatenate([y1, y2]), n)
        return const, crows, [G1, G2]

    def build(prog: ConicProgram, sup: npt.NDArray[np.bool_] | None) -> tuple[_Matching, Any]:
        if s.relaxation == "schellewald":
            mat = _build_lifted(prog, n, Kp)
        else:
            mat = _build_matching(prog, n, emb, s.band, s.split, sup)
        if coupled:
            return mat, cuts(prog, mat.xv, None)
        return mat, (0.0, np.zeros(0, dtype=np.int64), [])

    def separate_cuts() -> tuple[float, float, list[npt.NDArray[np.float64]]]:
        """The two cuts as their own SDPs: their value, seconds and Gram matrices."""
        value = seconds = 0.0
        out = []
        for W_, norm in ((w1, norm1), (w2, norm2)):
            sub = ConicProgram()
            _, Gs = add_gram(sub, n)
            value += cut_objective(sub, Gs, W_, w / norm)
            # SCS is 100x faster than Clarabel on MAX-CUT at n = 100, but less accurate;
            # Clarabel takes 0.2 s at n = 30
            cut_solver = "scs" if s.solver == "clarabel" and n > 50 else s.solver
            ssol = sub.solve(cut_solver, verbose=s.verbose)
            seconds += ssol.seconds
            value -= ssol.objective
            out.append(gram(ssol.x, Gs))
        return value, seconds, out

    tol = 10.0 * (s.eps if s.eps is not None else 1e-7)
    coupled = s.coupling != "none"
    decomposed = False
    sdp_seconds = 0.0
    active = 0
    status = ""
    grams: list[npt.NDArray[np.float64]] = []
    if s.coupling == "joint" and s.decompose:
        # The matching and the cuts alone bound the coupled optimum from above; it is
        # reached when a cross block couples the cuts' Gram matrices to the matching's X.
        coupled = False
        run = _column_generation(build, Kp, n, s)
        bound, cut_seconds, sep = separate_cuts()
        sdp_seconds = run.seconds + cut_seconds
        status = run.sol.status
        Xs = run.mat.relaxed(run.sol.x)
        cross = _cross_block(sep[0], sep[1], Xs, tol, s.solver)
        if cross is not None:
            C, seconds = cross
            sdp_seconds += seconds
            grams = [np.block([[sep[0], C], [C.T, sep[1]]])]
            value = -run.sol.objective + bound
            decomposed = True
        else:
            # the cuts coupled to this X, with every Gram entry free
            prog_c = ConicProgram()
            const_c, crows_c, gram_c = cuts(prog_c, run.mat.xv, Xs)
            sol_c = _solve(prog_c, s)
            sdp_seconds += sol_c.seconds
            if bound - (const_c - sol_c.objective) <= tol * (1.0 + abs(bound)):
                grams = [gram(sol_c.x, gram_c[0])]
                value = -run.sol.objective + const_c - sol_c.objective
                active = int(np.count_nonzero(np.abs(sol_c.duals[crows_c]) > 1e-6))
                if sol_c.status != status:
                    status = f"{status}; {sol_c.status}"
                decomposed = True
        coupled = not decomposed
    if not decomposed:
        run = _column_generation(build, Kp, n, s)
        sdp_seconds += run.seconds
        const, coupling_rows, gram_idx = run.extra
        value = const - run.sol.objective
        status = run.sol.status
        grams = [gram(run.sol.x, G) for G in gram_idx]
        if len(coupling_rows):
            active = int(np.count_nonzero(np.abs(run.sol.duals[coupling_rows]) > 1e-6))
        if s.coupling == "none":
            cut_value_, cut_seconds, grams = separate_cuts()
            value += cut_value_
            sdp_seconds += cut_seconds
    sol = run.sol
    stages["build"] = time.perf_counter() - t - sdp_seconds
    stages["sdp"] = sdp_seconds

    t = time.perf_counter()
    Xr = run.mat.relaxed(sol.x)
    if run.mat.lift is not None:
        rounded = round_lifted(run.mat.lifted(sol.x), Kp, s.tries, s.seed)
        perm = _polish(Kp, [rounded], Xr) if refine else rounded
    else:
        rounded, perm = _round_matching(Kp, n, Xr, sol.x, run.mat.regs, emb, refine)
    rng = np.random.default_rng(s.seed)
    if s.coupling == "joint":
        labels = hyperplane_labels(grams[0], s.tries, rng)
        l1, l2 = labels[:, :n], labels[:, n:]
    else:
        l1 = hyperplane_labels(grams[0], s.tries, rng)
        l2 = hyperplane_labels(grams[1], s.tries, rng)
        if s.coupling == "none":
            l1, l2 = l1[[_best_cut(w1, l1)]], l2[[_best_cut(w2, l2)]]
    c1, c2 = _pick_clusters(w1, w2, l1, l2, perm, n1, n2)
    stages["rounding"] = time.perf_counter() - t
    assignment = _assignment(perm, n1, n2)
    c1.setflags(write=False)
    c2.setflags(write=False)
    return JointResult(
        assignment=assignment,
        clusters1=c1,
        clusters2=c2,
        objective=K.objective(assignment),
        seconds=time.perf_counter() - t0,
        sdp_seconds=sdp_seconds,
        sdp_value=float(value),
        status=status,
        dims=tuple(P.shape[0] for P, _ in emb),
        coupling_active=active,
        X=Xr,
        stages=stages,
        rounded=_assignment(rounded, n1, n2),
        pairs=int(np.count_nonzero(run.mat.xv >= 0)),
        rounds=run.rounds,
        decomposed=decomposed,
    )


def _cross_block(
    G1: npt.NDArray[np.float64],
    G2: npt.NDArray[np.float64],
    X: npt.NDArray[np.float64],
    tol: float,
    solver: str,
) -> tuple[npt.NDArray[np.float64], float] | None:
    """A cross block ``C`` that couples two cut Gram matrices to a relaxed matching, if any.

    Wanted: ``[[G1, C], [Cᵀ, G2]] ⪰ 0`` and ``X_ij ≤ (1 + C_ij) / 2`` for every pair.
    With ``G1 ⪰ V1 V1ᵀ`` and ``G2 ⪰ V2 V2ᵀ`` (their dominant eigenpairs, ``G - V Vᵀ ⪰ 0``),
    every ``C = V1 Q V2ᵀ`` with ``‖Q‖₂ ≤ 1`` keeps the block PSD, so a small SDP over ``Q``
    (side ``rank G1 + rank G2``) decides it: maximise the least slack ``t`` of the
    coupling. Returns ``C`` and the solver's seconds when ``t ≥ -tol``, else ``None``
    (either no ``C`` exists or one needs the dropped eigenvectors: the caller then
    solves the coupled cuts in full).
    """

    def factor(G: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        V = gram_factor(G)  # column c: eigenvector times sqrt(eigenvalue), clipped at 0
        w = (V * V).sum(axis=0)
        out: npt.NDArray[np.float64] = V[:, w > 1e-6 * max(float(w.max()), 1e-300)]
        return out

    V1, V2 = factor(G1), factor(G2)
    r1, r2 = V1.shape[1], V2.shape[1]
    ii, jj = np.nonzero(X > 0)
    prog = ConicProgram()
    q = prog.variables(r1 * r2)  # Q[a, b] at a * r2 + b
    t = prog.variables(1)
    blk = prog.psd([r1 + r2])[0]
    prog.psd_const(blk, np.arange(r1 + r2), np.arange(r1 + r2), 1.0)
    a, b = np.divmod(np.arange(r1 * r2), r2)
    prog.psd_entry(blk, r1 + b, a, q)
    # t - (V1 Q V2ᵀ)_ij <= 1 - 2 X_ij, and t <= 1 to keep the program bounded
    coef = (V1[ii][:, a] * V2[jj][:, b]).ravel()
    rows = np.repeat(np.arange(len(ii)), r1 * r2)
    prog.less(
        len(ii),
        np.concatenate([rows, np.arange(len(ii))]),
        np.concatenate([np.tile(q, len(ii)), np.repeat(t, len(ii))]),
        np.concatenate([-coef, np.ones(len(ii))]),
        1.0 - 2.0 * X[ii, jj],
    )
    prog.less(1, [0], t, 1.0, 1.0)
    prog.minimise(t, -1.0)
    sol = prog.solve(solver if solver in ("clarabel", "scs") else "clarabel")
    if not np.all(np.isfinite(sol.x)):
        return None
    Q = sol.x[q].reshape(r1, r2)
    # the solver's answer may sit just outside ‖Q‖₂ <= 1: scale it in, then recheck
    Q = Q / max(1.0, float(np.linalg.norm(Q, 2)))
    C = V1 @ Q @ V2.T
    if np.any(X[ii, jj] > (1.0 + C[ii, jj]) / 2.0 + tol):
        return None
    return C, sol.seconds


def _pad(W: npt.NDArray[np.float64], m: int, n: int, what: str) -> npt.NDArray[np.float64]:
    if W.shape != (m, m):
        raise MatchingInputError(f"{what} must be {m} x {m}, got {W.shape}")
    out = np.zeros((n, n))
    out[:m, :m] = W
    return out


def _paper_coupling(
    prog: ConicProgram, xv: npt.NDArray[np.int64], y: npt.NDArray[np.int64], n: int
) -> npt.NDArray[np.int64]:
    """Eqs. 12-14: ``[[1, zᵀ], [z, L̄]] ⪰ 0``, ``z = (1 + y)/2 = diag(L̄)``, ``X_ij ≤ L̄[i, n+j]``."""
    m = 2 * n
    p, q = np.tril_indices(m, -1)
    lv = prog.variables(len(p))
    L = np.full((m, m), -1, dtype=np.int64)
    L[p, q] = lv
    L[q, p] = lv
    blk = prog.psd([m + 1])[0]
    idx = np.arange(m)
    prog.psd_const(blk, 0, 0, 1.0)
    # z_u = (1 + y_u) / 2 in the border and on the diagonal (the tie diag(L̄) = z)
    for col in (0, idx + 1):
        prog.psd_const(blk, idx + 1, col, 0.5)
        prog.psd_entry(blk, idx + 1, col, y, 0.5)
    prog.psd_entry(blk, p + 1, q + 1, lv)
    ii, jj = np.nonzero(xv >= 0)
    rows = np.arange(len(ii))
    return prog.less(
        len(ii),
        np.concatenate([rows, rows]),
        np.concatenate([xv[ii, jj], L[n + jj, ii]]),
        np.concatenate([np.ones(len(ii)), -np.ones(len(ii))]),
        0.0,
    )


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
