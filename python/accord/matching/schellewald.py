"""The SDP relaxation of graph matching of Schellewald & Schnörr (2005), for small graphs.

Lift ``x = vec(X)`` (length ``N = n1 n2``) to ``Y = [[1, xᵀ], [x, Z]]`` with ``Z ≈ x xᵀ``
and maximise ``<K, Z>`` subject to

- ``Y ⪰ 0``, ``Y[0, 0] = 1`` and ``diag(Z) = x`` (``x_p² = x_p`` for binary ``x``);
- the assignment constraints on ``x`` (every node of the smaller graph matched once, every
  node of the larger at most once);
- the "gangster" zeros ``Z[(i,a),(i,b)] = 0`` (``a ≠ b``) and ``Z[(i,a),(j,a)] = 0``
  (``i ≠ j``): no node is matched twice, so those products vanish;
- optionally ``Z ≥ 0`` (``nonneg=True``; not in the original, and ``N²/2`` more constraints).

The optimum is an upper bound on ``max vec(X)ᵀ K vec(X)`` over matchings (reported as
``bound``). The matching is rounded from ``Y`` (Schellewald & Schnörr's probabilistic
reading: ``x`` is the mean and ``Z - x xᵀ`` the covariance of a Gaussian over assignments):
the linear assignment of ``x`` itself, of the leading eigenvector of ``Y``, and of ``rounds``
samples ``x + L g`` (``L Lᵀ = Z - x xᵀ``, ``g`` standard normal); the best by the true
objective is kept. The SDP has a PSD block of side ``N + 1``, so this is for small graphs:
about 10 nodes each with Clarabel, more with SCS.
"""

from __future__ import annotations

import importlib
import numbers
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ..errors import ProblemTooLargeError, SolverSettingError
from .affinity import Affinity
from .solve import AffinityLike, MatchResult, _as_affinity, linear_assignment

__all__ = ["SdpMatchResult", "gangster_free", "round_lifted", "schellewald"]

SOLVERS = ("CLARABEL", "SCS", "MOSEK")
MAX_DIM = 900
"""Largest ``n1 n2`` accepted (a PSD block of side 901)."""


@dataclass(frozen=True, eq=False)
class SdpMatchResult(MatchResult):
    """A :class:`MatchResult` of an SDP relaxation, with its bound.

    Attributes
    ----------
    bound : float
        The SDP optimum ``<K, Z>``: an upper bound on the best matching's objective
        (up to the solver's tolerance).
    status : str
        The solver's status (``"optimal"``, ``"optimal_inaccurate"``, ...).
    """

    bound: float = float("nan")
    status: str = ""


def _count(value: object, what: str, lo: int) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise SolverSettingError(f"{what} must be an integer, got {type(value).__name__}")
    if int(value) < lo:
        raise SolverSettingError(f"{what} must be >= {lo}, got {value}")
    return int(value)


def _lower_pairs(
    n1: int, n2: int
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.bool_]]:
    """Index pairs ``p > q`` of ``Z`` and whether they share a node (row or column of X)."""
    p, q = np.tril_indices(n1 * n2, -1)
    shared = (p % n1 == q % n1) | (p // n1 == q // n1)
    return p.astype(np.int64), q.astype(np.int64), shared


def _gangster(n1: int, n2: int) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """Index pairs of ``Z`` that vanish on matchings (shared row or column)."""
    p, q, shared = _lower_pairs(n1, n2)
    return p[shared], q[shared]


def round_lifted(
    Y: npt.NDArray[np.float64], K: Affinity, rounds: int, seed: int
) -> npt.NDArray[np.int64]:
    """The best matching, by ``K``'s objective, read from a lifted ``Y = [[1, xᵀ], [x, Z]]``.

    Candidates: the linear assignment of ``x``, of the leading eigenvector of ``Y``, and of
    ``rounds`` Gaussian samples ``x + L g`` with ``L Lᵀ = Z - x xᵀ`` (Schellewald &
    Schnörr's reading of ``Y`` as mean and second moment).
    """
    n1, n2 = K.n1, K.n2
    xv = Y[0, 1:]
    candidates = [xv]
    _, V = np.linalg.eigh(Y)
    top = V[:, -1] * np.sign(V[0, -1] or 1.0)
    candidates.append(top[1:])
    if rounds:
        cov = Y[1:, 1:] - np.outer(xv, xv)
        cw, cV = np.linalg.eigh((cov + cov.T) / 2)
        L = cV * np.sqrt(np.clip(cw, 0.0, None))
        rng = np.random.default_rng(seed)
        samples = xv[None, :] + rng.standard_normal((rounds, len(xv))) @ L.T
        candidates.extend(samples)
    best, best_obj = None, -np.inf
    for cand in candidates:
        a = linear_assignment(cand.reshape((n1, n2), order="F"), maximize=True)
        obj = K.objective(a)
        if obj > best_obj:
            best, best_obj = a, obj
    assert best is not None
    return np.asarray(best, dtype=np.int64)


def gangster_free(n: int) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """Index pairs ``p > q`` of ``Z`` (``n x n`` matchings) that the gangster rule keeps."""
    p, q, shared = _lower_pairs(n, n)
    return p[~shared], q[~shared]


def schellewald(
    K: AffinityLike,
    n1: int | None = None,
    n2: int | None = None,
    *,
    solver: str = "CLARABEL",
    rounds: int = 100,
    seed: int = 0,
    nonneg: bool = False,
    verbose: bool = False,
) -> SdpMatchResult:
    """Match two small graphs by the SDP relaxation of Schellewald & Schnörr (2005).

    Parameters
    ----------
    K : Affinity, numpy.ndarray or scipy.sparse matrix
        The Lawler affinity (any form; it is densified).
    n1, n2 : int, optional
        Node counts; required for arrays.
    solver : {"CLARABEL", "SCS", "MOSEK"}, default "CLARABEL"
        The cvxpy solver (MOSEK needs a licence).
    rounds : int, default 100
        Gaussian samples drawn in the randomized rounding (0: only the deterministic ones).
    seed : int, default 0
        Seed of the samples.
    nonneg : bool, default False
        Also impose ``Z ≥ 0``.
    verbose : bool, default False
        Let the solver print its log.

    Returns
    -------
    SdpMatchResult
        ``X`` is the relaxed ``x`` as an ``(n1, n2)`` matrix; ``iterations`` the solver's.

    Raises
    ------
    MatchingInputError
        For a bad ``K``, ``n1`` or ``n2``.
    ProblemTooLargeError
        When ``n1 n2`` exceeds 900.
    SolverSettingError
        For an unknown or missing solver or a bad setting.
    ModuleNotFoundError
        When cvxpy is not installed (``pip install accord[sdp]``).

    Example
    -------
    >>> import numpy as np, accord.matching as M
    >>> P = np.array([[0.0, 0.0], [100.0, 0.0], [0.0, 80.0], [130.0, 120.0]])
    >>> r = M.schellewald(M.delaunay_affinity(P, P[[2, 0, 3, 1]]))
    >>> r.assignment.tolist(), bool(r.bound >= r.objective - 1e-6)
    ([1, 3, 0, 2], True)
    """
    cp: Any = importlib.import_module("cvxpy")
    if not isinstance(solver, str) or solver.upper() not in SOLVERS:
        raise SolverSettingError(f"solver must be one of {', '.join(SOLVERS)}, got {solver!r}")
    solver = solver.upper()
    if solver not in cp.installed_solvers():
        raise SolverSettingError(f"solver {solver} is not installed (cvxpy has none of that name)")
    rounds = _count(rounds, "rounds", 0)
    seed = _count(seed, "seed", 0)
    k = _as_affinity(K, n1, n2)
    n1, n2 = k.n1, k.n2
    N = n1 * n2
    if N == 0:  # nothing to match
        empty = np.full(n1, -1, dtype=np.int64)
        empty.setflags(write=False)
        return SdpMatchResult(
            assignment=empty,
            X=np.zeros((n1, n2)),
            objective=0.0,
            seconds=0.0,
            iterations=0,
            converged=True,
            method="schellewald",
            bound=0.0,
            status="optimal",
        )
    if N > MAX_DIM:
        raise ProblemTooLargeError(
            f"the SDP has a PSD block of side n1 n2 + 1 = {N + 1}; at most {MAX_DIM + 1} is "
            "accepted (use an iterative method for larger graphs)"
        )
    start = time.perf_counter()
    Kd = k.to_dense()
    Y = cp.Variable((N + 1, N + 1), symmetric=True)
    x = Y[0, 1:]
    Z = Y[1:, 1:]
    X = cp.reshape(x, (n1, n2), order="F")
    rows, cols = cp.sum(X, axis=1), cp.sum(X, axis=0)
    cons = [Y >> 0, Y[0, 0] == 1, cp.diag(Z) == x]
    cons += [rows == 1, cols <= 1] if n1 <= n2 else [rows <= 1, cols == 1]
    r, c = _gangster(n1, n2)
    if len(r):
        cons.append(Z[r, c] == 0)
    if nonneg:
        cons.append(Y >= 0)
    prob = cp.Problem(cp.Maximize(cp.sum(cp.multiply(Kd, Z))), cons)
    prob.solve(solver=solver, verbose=bool(verbose))
    if Y.value is None:
        raise SolverSettingError(f"solver {solver} returned no solution (status {prob.status})")
    Yv = np.asarray(Y.value)
    xv = Yv[0, 1:]
    best = round_lifted(Yv, k, rounds, seed)
    best_obj = k.objective(best)
    best.setflags(write=False)
    stats = prob.solver_stats
    return SdpMatchResult(
        assignment=best,
        X=xv.reshape((n1, n2), order="F"),
        objective=float(best_obj),
        seconds=time.perf_counter() - start,
        iterations=int(stats.num_iters or 0) if stats is not None else 0,
        converged=prob.status == "optimal",
        method="schellewald",
        bound=float(prob.value),
        status=str(prob.status),
    )
