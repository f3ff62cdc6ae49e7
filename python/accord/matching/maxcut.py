"""Two-way clustering by the Goemans-Williamson MAX-CUT SDP.

As in Eqs. 3, 5 and 11 of Krahn, Bernard & Golyanik, "Convex Joint Graph Matching and
Clustering via Semidefinite Relaxations", 3DV 2021.

``max Σ_{u,v} W_uv (1 - y_u y_v)`` over ``y ∈ {-1, 1}^n`` is relaxed to a Gram matrix
``G ≈ y yᵀ``: ``[[1, yᵀ], [y, G]] ⪰ 0``, ``diag(G) = 1``, ``-1 ≤ y ≤ 1`` (the paper's form;
``y`` carries no weight in the objective, so by the ``y → -y`` symmetry an interior-point
solver returns ``y ≈ 0`` and the labels come from ``G`` by random hyperplanes, not from
``sign(y)``). :func:`maxcut` solves one graph; :func:`accord.matching.joint` puts both
graphs' Gram matrices into one block so the coupling with the matching can reach them.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..errors import MatchingInputError, SolverSettingError
from ._conic import ConicProgram

__all__ = ["CutResult", "add_gram", "cut_value", "hyperplane_labels", "maxcut"]


@dataclass(frozen=True, eq=False)
class CutResult:
    """A two-way clustering by :func:`maxcut`.

    Attributes
    ----------
    labels : numpy.ndarray of int64, shape (n,)
        0/1 cluster of each node.
    cut : float
        ``Σ_{u<v} W_uv [labels_u ≠ labels_v]`` of the labels.
    bound : float
        The SDP optimum ``Σ_{u<v} W_uv (1 - G_uv) / 2``, an upper bound on every cut.
    gram : numpy.ndarray, shape (n, n)
        The relaxed ``G``.
    seconds : float
        Solver time.
    """

    labels: npt.NDArray[np.int64]
    cut: float
    bound: float
    gram: npt.NDArray[np.float64]
    seconds: float


def weights(W: npt.ArrayLike, what: str = "W") -> npt.NDArray[np.float64]:
    """``W`` checked: square, finite, symmetric, non-negative."""
    w = np.asarray(W, dtype=np.float64)
    if w.ndim != 2 or w.shape[0] != w.shape[1] or w.shape[0] < 2:
        raise MatchingInputError(f"{what} must be a square matrix of side >= 2, got {w.shape}")
    if not np.isfinite(w).all():
        raise MatchingInputError(f"{what} holds NaN or inf")
    if not np.allclose(w, w.T, atol=1e-9 * max(1.0, float(np.abs(w).max()))):
        raise MatchingInputError(f"{what} must be symmetric")
    if (w < 0).any():
        raise MatchingInputError(f"{what} must be non-negative")
    return w


def add_gram(prog: ConicProgram, m: int) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """One block ``[[1, yᵀ], [y, G]] ⪰ 0`` with ``diag(G) = 1`` and ``-1 ≤ y ≤ 1``.

    Returns ``(y, G)`` with ``G`` an ``m x m`` index array (``-1`` on the diagonal, which is
    the constant 1).
    """
    y = prog.variables(m)
    p, q = np.tril_indices(m, -1)
    g = prog.variables(len(p))
    G = np.full((m, m), -1, dtype=np.int64)
    G[p, q] = g
    G[q, p] = g
    blk = prog.psd([m + 1])[0]
    prog.psd_const(blk, 0, 0, 1.0)
    prog.psd_entry(blk, np.arange(m) + 1, 0, y)
    prog.psd_const(blk, np.arange(m) + 1, np.arange(m) + 1, 1.0)
    prog.psd_entry(blk, p + 1, q + 1, g)
    prog.less(2 * m, np.arange(2 * m), np.concatenate([y, y]), np.repeat([1.0, -1.0], m), 1.0)
    return y, G


def cut_objective(
    prog: ConicProgram, G: npt.NDArray[np.int64], W: npt.NDArray[np.float64], weight: float
) -> float:
    """Maximise ``weight · Σ_{u<v} W_uv (1 - G_uv) / 2``; returns the constant part."""
    p, q = np.tril_indices(len(W), -1)
    prog.minimise(G[p, q], weight * W[p, q] / 2.0)
    return float(weight * W[p, q].sum() / 2.0)


def cut_value(W: npt.NDArray[np.float64], labels: npt.ArrayLike) -> float:
    """``Σ_{u<v} W_uv [labels_u ≠ labels_v]``."""
    lab = np.asarray(labels)
    return float(np.sum(W * (lab[:, None] != lab[None, :])) / 2.0)


def gram_factor(G: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """``V`` with ``V Vᵀ ≈ G`` (negative eigenvalues clipped)."""
    w, U = np.linalg.eigh((G + G.T) / 2.0)
    out: npt.NDArray[np.float64] = U * np.sqrt(np.clip(w, 0.0, None))
    return out


def hyperplane_labels(
    G: npt.NDArray[np.float64], tries: int, rng: np.random.Generator
) -> npt.NDArray[np.int64]:
    """``tries`` random-hyperplane roundings of ``G`` (Goemans & Williamson), one per row.

    The first row is the sign pattern of ``G``'s leading eigenvector.
    """
    V = gram_factor(G)
    dirs = rng.standard_normal((V.shape[1], tries))
    dirs[:, 0] = 0.0
    dirs[-1, 0] = 1.0  # eigh sorts ascending: the last column is the leading one
    out: npt.NDArray[np.int64] = ((V @ dirs) >= 0).T.astype(np.int64)
    return out


def maxcut(W: npt.ArrayLike, *, solver: str = "scs", tries: int = 200, seed: int = 0) -> CutResult:
    """Two clusters of one graph by the Goemans-Williamson SDP and hyperplane rounding.

    Parameters
    ----------
    W : array_like, shape (n, n)
        Symmetric non-negative weights (the paper's Euclidean distances: the cut separates
        far-apart nodes).
    solver : str, default "scs"
        ``"scs"`` (first-order; on this one dense PSD block of side ``n`` it was far faster
        than the interior-point Clarabel at ``n = 100``),
        ``"clarabel"``, ``"mosek"`` or ``"cvxpy:NAME"``.
    tries : int, default 200
        Random hyperplanes; the best cut is kept.
    seed : int, default 0

    Returns
    -------
    CutResult

    Raises
    ------
    MatchingInputError
        For a ``W`` that is not square, finite, symmetric and non-negative.
    SolverSettingError
        For an unknown solver or ``tries < 1``.

    Example
    -------
    >>> import numpy as np
    >>> from accord.matching.maxcut import maxcut
    >>> P = np.array([[0.0, 0], [0, 1], [1, 0], [9, 9], [9, 10], [10, 9]])
    >>> W = np.linalg.norm(P[:, None] - P[None], axis=2)
    >>> lab = maxcut(W).labels
    >>> bool(lab[0] == lab[1] == lab[2] != lab[3] == lab[4] == lab[5])
    True
    """
    w = weights(W)
    if isinstance(tries, bool) or not isinstance(tries, numbers.Integral) or tries < 1:
        raise SolverSettingError(f"tries must be a positive integer, got {tries!r}")
    prog = ConicProgram()
    _, G = add_gram(prog, len(w))
    const = cut_objective(prog, G, w, 1.0)
    sol = prog.solve(solver)
    Gv = gram(sol.x, G)
    cands = hyperplane_labels(Gv, int(tries), np.random.default_rng(seed))
    cuts = [cut_value(w, c) for c in cands]
    best = int(np.argmax(cuts))
    return CutResult(
        labels=cands[best],
        cut=float(cuts[best]),
        bound=float(const - sol.objective),
        gram=Gv,
        seconds=sol.seconds,
    )


def gram(x: npt.NDArray[np.float64], G: npt.NDArray[np.int64]) -> npt.NDArray[np.float64]:
    """The values of a Gram index array (``-1`` entries are the constant 1)."""
    out: npt.NDArray[np.float64] = np.where(G >= 0, x[np.maximum(G, 0)], 1.0)
    return out
