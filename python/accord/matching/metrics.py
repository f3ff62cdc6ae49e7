"""Evaluation of matchings against ground truth."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..errors import MatchingInputError
from .affinity import Affinity

__all__ = ["accuracy", "cluster_accuracy", "fscore", "joint_accuracy", "objective_ratio"]


def _assignment(a: npt.ArrayLike, what: str) -> npt.NDArray[np.int64]:
    arr = np.asarray(a)
    if arr.ndim != 1 or not (arr.size == 0 or np.issubdtype(arr.dtype, np.integer)):
        raise MatchingInputError(f"{what} must be a 1-D int array, got {arr.dtype} {arr.shape}")
    return arr.astype(np.int64)


def accuracy(assignment: npt.ArrayLike, truth: npt.ArrayLike) -> float:
    """Matching accuracy ``tr(XᵀX_gt) / tr(1ᵀX_gt)``.

    The fraction of ground-truth matches (entries of ``truth`` that are ``>= 0``) that
    ``assignment`` reproduces; 1.0 when ``truth`` has none.

    Example
    -------
    >>> import accord.matching as M
    >>> M.accuracy([1, 0, 2], [1, 2, -1])
    0.5
    """
    a, t = _assignment(assignment, "assignment"), _assignment(truth, "truth")
    if a.shape != t.shape:
        raise MatchingInputError(f"assignment has {a.shape} entries, truth {t.shape}")
    known = t >= 0
    if not known.any():
        return 1.0
    return float(np.mean(a[known] == t[known]))


def objective_ratio(K: Affinity, assignment: npt.ArrayLike, truth: npt.ArrayLike) -> float:
    """``objective(assignment) / objective(truth)`` under ``K``.

    Above 1, the assignment scores better than the ground truth: the model, not the
    solver, is at fault.

    Example
    -------
    >>> import numpy as np, accord.matching as M
    >>> P = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]])
    >>> M.objective_ratio(M.delaunay_affinity(P, P), [0, 1, 2], [0, 1, 2])
    1.0
    """
    best = K.objective(_assignment(truth, "truth"))
    if best == 0:
        raise MatchingInputError("the ground truth has objective 0; the ratio is undefined")
    return K.objective(_assignment(assignment, "assignment")) / best


def _labels(a: npt.ArrayLike, what: str) -> npt.NDArray[np.int64]:
    arr = np.asarray(a)
    if arr.ndim != 1 or arr.size < 2 or not np.issubdtype(arr.dtype, np.integer):
        raise MatchingInputError(
            f"{what} must be a 1-D int array of >= 2 labels, got {arr.dtype} {arr.shape}"
        )
    return arr.astype(np.int64)


def fscore(labels: npt.ArrayLike, truth: npt.ArrayLike) -> float:
    """Pairwise clustering F-score ``TP / (TP + (FP + FN) / 2)`` (Krahn et al. 2021, Eq. 20).

    Over all node pairs: TP pairs share a cluster in both ``labels`` and ``truth``, FP share
    one only in ``labels``, FN only in ``truth``. Invariant to renaming clusters; 1.0 when
    no pair shares a cluster in either.

    Raises
    ------
    MatchingInputError
        For label arrays that are not 1-D ints of the same length (at least 2).

    Example
    -------
    >>> import accord.matching as M
    >>> M.fscore([0, 0, 1, 1], [1, 1, 0, 0]), M.fscore([0, 0, 0, 1], [0, 0, 1, 1])
    (1.0, 0.4)
    """
    a, t = _labels(labels, "labels"), _labels(truth, "truth")
    if a.shape != t.shape:
        raise MatchingInputError(f"labels has {a.shape} entries, truth {t.shape}")
    iu = np.triu_indices(len(a), 1)
    same_a = (a[:, None] == a[None, :])[iu]
    same_t = (t[:, None] == t[None, :])[iu]
    tp = int(np.sum(same_a & same_t))
    fp = int(np.sum(same_a & ~same_t))
    fn = int(np.sum(~same_a & same_t))
    if tp + fp + fn == 0:
        return 1.0
    return tp / (tp + 0.5 * (fp + fn))


def cluster_accuracy(
    labels1: npt.ArrayLike, truth1: npt.ArrayLike, labels2: npt.ArrayLike, truth2: npt.ArrayLike
) -> float:
    """c-acc ``sqrt(F1 · F2)`` of two graphs' clusterings (Krahn et al. 2021, Eq. 17).

    Example
    -------
    >>> import accord.matching as M
    >>> M.cluster_accuracy([0, 0, 1, 1], [0, 0, 1, 1], [0, 0, 0, 1], [0, 0, 1, 1])
    0.6324555320336759
    """
    return float(np.sqrt(fscore(labels1, truth1) * fscore(labels2, truth2)))


def joint_accuracy(
    assignment: npt.ArrayLike,
    truth: npt.ArrayLike,
    labels1: npt.ArrayLike,
    truth1: npt.ArrayLike,
    labels2: npt.ArrayLike,
    truth2: npt.ArrayLike,
) -> float:
    """m&c-acc ``(m-acc · F1 · F2)^(1/3)`` (Krahn et al. 2021, Eq. 16).

    Example
    -------
    >>> import accord.matching as M
    >>> M.joint_accuracy([0, 1, 2, 3], [0, 1, 2, 3], [0, 0, 1, 1], [0, 0, 1, 1],
    ...                  [0, 0, 1, 1], [1, 1, 0, 0])
    1.0
    """
    m = accuracy(assignment, truth)
    return float(np.cbrt(m * fscore(labels1, truth1) * fscore(labels2, truth2)))
