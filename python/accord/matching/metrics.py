"""Evaluation of matchings against ground truth."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..errors import MatchingInputError
from .affinity import Affinity

__all__ = ["accuracy", "objective_ratio"]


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
