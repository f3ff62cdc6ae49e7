"""HOPE node embeddings with the common-neighbour proximity (Ou et al. 2016).

As used in §A of Krahn, Bernard & Golyanik, "Convex Joint Graph Matching and Clustering via
Semidefinite Relaxations", 3DV 2021.

``S = A A`` is factorised by a truncated SVD ``S ≈ U_d Σ_d V_dᵀ``; the left embedding is
``U_d Σ_d^{1/2}`` and the right one ``V_d Σ_d^{1/2}`` (Eq. 18), one point per node. The
dimension ``d`` is the smallest whose cumulative normalised singular values reach a
threshold (the published code uses 0.93 on CMU House). Points are returned as columns
(``d x n``) and centred, the form the point-registration SDP takes.

For a symmetric ``A`` (every factor of an undirected affinity), ``S = A²`` is positive
semidefinite, so ``U = V`` and the two embeddings coincide up to the sign of each
coordinate: :attr:`Embedding.symmetric` says so, and :func:`accord.matching.joint` then
registers one of them instead of the same points twice.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..errors import MatchingInputError, SolverSettingError

__all__ = ["Embedding", "hope", "hope_rank"]


@dataclass(frozen=True, eq=False)
class Embedding:
    """A HOPE embedding of one graph.

    Attributes
    ----------
    left, right : numpy.ndarray, shape (d, n)
        ``(U_d Σ_d^{1/2})ᵀ`` and ``(V_d Σ_d^{1/2})ᵀ``, each centred (zero mean over nodes).
    singular_values : numpy.ndarray, shape (n,)
        All singular values of ``S``, descending.
    symmetric : bool
        Whether ``left`` and ``right`` agree up to the sign of each row.
    """

    left: npt.NDArray[np.float64]
    right: npt.NDArray[np.float64]
    singular_values: npt.NDArray[np.float64]
    symmetric: bool

    @property
    def dim(self) -> int:
        """The embedding dimension ``d``."""
        return int(self.left.shape[0])


def _square(A: npt.ArrayLike, what: str) -> npt.NDArray[np.float64]:
    a = np.asarray(A, dtype=np.float64)
    if a.ndim != 2 or a.shape[0] != a.shape[1] or a.shape[0] == 0:
        raise MatchingInputError(f"{what} must be a non-empty square matrix, got {a.shape}")
    if not np.isfinite(a).all():
        raise MatchingInputError(f"{what} holds NaN or inf")
    return a


def hope_rank(singular_values: npt.ArrayLike, threshold: float) -> int:
    """The smallest ``d`` with ``Σ_{c<=d} s_c / Σ s_c >= threshold`` (at least 1).

    Example
    -------
    >>> from accord.matching.hope import hope_rank
    >>> hope_rank([4.0, 3.0, 2.0, 1.0], 0.75)
    3
    """
    s = np.asarray(singular_values, dtype=np.float64)
    if isinstance(threshold, bool) or not isinstance(threshold, numbers.Real):
        raise SolverSettingError(f"threshold must be a number, got {type(threshold).__name__}")
    if not 0.0 < threshold <= 1.0:
        raise SolverSettingError(f"threshold must be in (0, 1], got {threshold}")
    total = float(s.sum())
    if total <= 0.0:
        return 1
    cum = np.cumsum(s) / total
    return int(min(len(s), np.searchsorted(cum, threshold - 1e-12) + 1))


def hope(
    A: npt.ArrayLike, *, dim: int | None = None, threshold: float = 0.93, min_dim: int = 2
) -> Embedding:
    """The HOPE common-neighbour embedding of a (weighted, possibly signed) adjacency ``A``.

    Parameters
    ----------
    A : array_like, shape (n, n)
        Adjacency or any square node-affinity matrix (a Kronecker factor of ``K``).
    dim : int, optional
        The dimension; default: chosen by ``threshold`` and ``min_dim``.
    threshold : float, default 0.93
        Cumulative singular-value share that fixes ``d`` when ``dim`` is not given.
    min_dim : int, default 2
        Lower bound on the chosen ``d`` (the published code's).

    Returns
    -------
    Embedding

    Raises
    ------
    MatchingInputError
        For a non-square or non-finite ``A``.
    SolverSettingError
        For a ``dim``/``min_dim`` below 1 or above ``n``, or a threshold outside (0, 1].

    Example
    -------
    >>> import numpy as np
    >>> from accord.matching.hope import hope
    >>> A = np.array([[0, 1, 1, 0], [1, 0, 1, 0], [1, 1, 0, 1], [0, 0, 1, 0]], float)
    >>> e = hope(A, dim=2)
    >>> e.left.shape, e.symmetric, bool(np.allclose(e.left.sum(axis=1), 0))
    ((2, 4), True, True)
    """
    a = _square(A, "A")
    n = a.shape[0]
    for value, what in ((dim, "dim"), (min_dim, "min_dim")):
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise SolverSettingError(f"{what} must be an integer, got {value!r}")
        if not 1 <= value <= n:
            raise SolverSettingError(f"{what} must be in 1..{n}, got {value}")
    S = a @ a
    U, s, Vt = np.linalg.svd(S)
    d = int(dim) if dim is not None else max(int(min_dim), hope_rank(s, threshold))
    root = np.sqrt(s[:d])
    left = (U[:, :d] * root).T
    right = (Vt[:d].T * root).T
    # U = V up to a sign per column exactly when S is symmetric positive semidefinite.
    signs = np.sign(np.sum(left * right, axis=1))
    signs[signs == 0] = 1.0
    scale = max(float(np.abs(left).max()), 1e-300)
    symmetric = bool(np.allclose(left, right * signs[:, None], atol=1e-8 * scale, rtol=0))
    left = left - left.mean(axis=1, keepdims=True)
    right = right - right.mean(axis=1, keepdims=True)
    return Embedding(left=left, right=right, singular_values=s, symmetric=symmetric)
