"""Kronecker-product SVD of a Lawler affinity (Van Loan & Pitsianis 1993).

As in Eq. 8 of Krahn, Bernard & Golyanik, "Convex Joint Graph Matching and Clustering via
Semidefinite Relaxations", 3DV 2021.

``K = Σ_c A_c ⊗ B_c`` with ``A_c`` over the nodes of G2 (``n2 x n2``) and ``B_c`` over
those of G1 (``n1 x n1``), so that ``vec(X)ᵀ K vec(X) = Σ_c tr(Xᵀ B_c X A_cᵀ)`` for the
column-major ``vec(X)`` of an ``n1 x n2`` matching (the index convention of
:class:`~accord.matching.Affinity`): a sum of Koopmans-Beckmann QAPs (Eq. 9).

The rearrangement ``R(K)[(j, l), (i, k)] = K[j n1 + i, l n1 + k]`` turns Kronecker products
into rank-one matrices, so the SVD of ``R(K)`` gives the terms in order of their Frobenius
weight ``s_c``, and keeping ``k`` of them is the best ``k``-term approximation.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..errors import MatchingInputError, SolverSettingError
from .affinity import Affinity

__all__ = ["KronTerms", "kpsvd"]

# Below this side the full dense SVD of R(K) is cheaper than ARPACK.
_DENSE_SIDE = 1200


@dataclass(frozen=True, eq=False)
class KronTerms:
    """The ``k`` dominant Kronecker terms of ``K``.

    Attributes
    ----------
    A : numpy.ndarray, shape (k, n2, n2)
        The G2 factors, scaled by ``sqrt(s_c)``.
    B : numpy.ndarray, shape (k, n1, n1)
        The G1 factors, scaled by ``sqrt(s_c)``.
    sigma : numpy.ndarray, shape (k,)
        The singular values of the rearranged ``K``, descending.
    energy : float
        ``Σ_kept s_c² / ‖K‖_F²``: the share of ``K``'s squared Frobenius norm kept.
    """

    A: npt.NDArray[np.float64]
    B: npt.NDArray[np.float64]
    sigma: npt.NDArray[np.float64]
    energy: float

    @property
    def k(self) -> int:
        """Number of terms."""
        return len(self.sigma)

    def dense(self) -> npt.NDArray[np.float64]:
        """``Σ_c A_c ⊗ B_c`` as a dense ``(n1 n2, n1 n2)`` array."""
        n2, n1 = self.A.shape[1], self.B.shape[1]
        out = np.zeros((n1 * n2, n1 * n2))
        for a, b in zip(self.A, self.B):
            out += np.kron(a, b)
        return out


def _dense_affinity(K: object, n1: int | None, n2: int | None) -> tuple[np.ndarray, int, int]:
    if isinstance(K, Affinity):
        return K.to_dense(), K.n1, K.n2
    if n1 is None or n2 is None:
        raise MatchingInputError("n1 and n2 are required when K is an array")
    if type(K).__module__.startswith("scipy.sparse"):
        K = K.toarray()  # type: ignore[attr-defined]
    D = np.asarray(K, dtype=np.float64)
    if D.shape != (n1 * n2, n1 * n2):
        raise MatchingInputError(f"K must have shape ({n1 * n2}, {n1 * n2}), got {D.shape}")
    if not np.isfinite(D).all():
        raise MatchingInputError("K holds NaN or inf")
    return D, n1, n2


def kpsvd(
    K: Affinity | npt.ArrayLike, n1: int | None = None, n2: int | None = None, *, k: int = 7
) -> KronTerms:
    """The ``k`` dominant terms of the Kronecker-product SVD of ``K``.

    Parameters
    ----------
    K : Affinity or array_like, shape (n1 n2, n1 n2)
        The Lawler affinity (index ``a n1 + i`` for node ``i`` of G1 and ``a`` of G2).
    n1, n2 : int, optional
        Node counts; required for arrays.
    k : int, default 7
        Terms to keep (Krahn et al. 2021 use 7 on CMU House); fewer when ``K`` has lower rank.

    Returns
    -------
    KronTerms

    Raises
    ------
    MatchingInputError
        For a ``K`` of the wrong shape or with NaN/inf.
    SolverSettingError
        For ``k < 1``.

    Complexity
    ----------
    A dense SVD of the ``n2² x n1²`` rearrangement (ARPACK for the ``k`` leading triplets
    when a side exceeds 1200).

    Example
    -------
    >>> import numpy as np
    >>> from accord.matching.kpsvd import kpsvd
    >>> A, B = np.array([[0.0, 1.0], [1.0, 2.0]]), np.array([[1.0, 3.0], [3.0, 0.0]])
    >>> t = kpsvd(np.kron(A, B), 2, 2, k=3)
    >>> t.k, bool(np.allclose(t.dense(), np.kron(A, B)))
    (1, True)
    """
    if isinstance(k, bool) or not isinstance(k, numbers.Integral) or k < 1:
        raise SolverSettingError(f"k must be a positive integer, got {k!r}")
    D, n1, n2 = _dense_affinity(K, n1, n2)
    R = D.reshape(n2, n1, n2, n1).transpose(0, 2, 1, 3).reshape(n2 * n2, n1 * n1)
    total = float(np.sum(R * R))
    if total == 0.0:
        raise MatchingInputError("K is zero: there is nothing to factorise")
    # Only pairs of edges (and node pairs on the diagonal) are non-zero: factorise the
    # compressed rows and columns (160 x 160 instead of 900 x 900 for a CMU pair).
    rows = np.flatnonzero(np.any(R != 0, axis=1))
    cols = np.flatnonzero(np.any(R != 0, axis=0))
    Rc = R[np.ix_(rows, cols)]
    if max(Rc.shape) <= _DENSE_SIDE or k >= min(Rc.shape) - 1:
        Uc, s, Vtc = np.linalg.svd(Rc, full_matrices=False)
    else:
        from scipy.sparse.linalg import svds

        Uc, s, Vtc = svds(Rc, k=int(k))
        order = np.argsort(s)[::-1]
        Uc, s, Vtc = Uc[:, order], s[order], Vtc[order]
    U = np.zeros((R.shape[0], len(s)))
    U[rows] = Uc
    Vt = np.zeros((len(s), R.shape[1]))
    Vt[:, cols] = Vtc
    keep = int(min(k, np.count_nonzero(s > 1e-10 * s[0])))
    root = np.sqrt(s[:keep])
    A = (U[:, :keep] * root).T.reshape(keep, n2, n2)
    B = (Vt[:keep].T * root).T.reshape(keep, n1, n1)
    return KronTerms(A=A, B=B, sigma=s[:keep].copy(), energy=float(np.sum(s[:keep] ** 2) / total))
