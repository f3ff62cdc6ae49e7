"""The matching solvers: :func:`solve`, method listing, assignment and Sinkhorn."""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import Any, Union

import numpy as np
import numpy.typing as npt

from .. import _core
from ..errors import MatchingInputError, SolverSettingError
from .affinity import Affinity, _float_matrix

__all__ = [
    "MatchResult",
    "linear_assignment",
    "method_setting_docs",
    "method_settings",
    "methods",
    "sinkhorn",
    "solve",
    "two_opt",
]

AffinityLike = Union[Affinity, "npt.NDArray[np.float64]", Any]


@dataclass(frozen=True, eq=False)
class MatchResult:
    """A matching found by :func:`solve`.

    Attributes
    ----------
    assignment : numpy.ndarray of int64, shape (n1,)
        For each node of G1, its node of G2, or -1 when it is matched to a dummy node
        (only when ``n1 > n2``). Read-only.
    X : numpy.ndarray of float64, shape (n1, n2)
        The method's continuous solution before discretisation (its scale is the method's).
    objective : float
        ``vec(X)ᵀ K vec(X)`` of the discrete assignment.
    seconds : float
        Wall-clock time in the solver (padding and discretisation included).
    iterations : int
        Iterations of the method's main loop.
    converged : bool
        Whether the method met its stopping test before its iteration limit.
    method : str
        The method's name.
    """

    assignment: npt.NDArray[np.int64]
    X: npt.NDArray[np.float64]
    objective: float
    seconds: float
    iterations: int
    converged: bool
    method: str

    def to_dict(self) -> dict[str, Any]:
        """The result as JSON-ready values (without ``X``)."""
        return {
            "method": self.method,
            "assignment": self.assignment.tolist(),
            "objective": self.objective,
            "seconds": self.seconds,
            "iterations": self.iterations,
            "converged": self.converged,
        }


SDP_SETTINGS: dict[str, tuple[int, str]] = {
    "rounds": (100, "Gaussian samples drawn in the randomized rounding"),
    "seed": (0, "seed of the samples"),
}
"""The settings :func:`solve` passes to :func:`accord.matching.schellewald`."""


def methods() -> list[str]:
    """Names of the matching methods.

    ``"ipfp"`` is IPFP-U (uniform start; ``"ipfp-u"`` is accepted too) and ``"ipfp-s"``
    starts from SM. ``"fgm-u"`` and ``"fgm-d"`` (``"fgm"``) need a factorized
    :class:`Affinity`. ``"schellewald"`` is the SDP relaxation
    (:func:`accord.matching.schellewald`, needs cvxpy), for small graphs.

    Example
    -------
    >>> import accord.matching as M
    >>> M.methods()
    ['sm', 'smac', 'ipfp', 'ipfp-s', 'rrwm', 'ga', 'pm', 'sgm', 'fgm-u', 'fgm-d', 'schellewald']
    """
    return [*_core.match_methods(), "schellewald"]


def method_settings(name: str) -> dict[str, int | float]:
    """The settings of method ``name`` with their defaults (keyword arguments of :func:`solve`).

    Raises
    ------
    SolverSettingError
        For an unknown method.

    Example
    -------
    >>> import accord.matching as M
    >>> M.method_settings("rrwm")["alpha"], M.method_settings("rrwm")["beta"]
    (0.2, 30.0)
    """
    if name == "schellewald":
        return {k: v for k, (v, _) in SDP_SETTINGS.items()}
    return {k: (int(v) if is_int else v) for k, v, is_int, _ in _core.match_settings(name)}


def method_setting_docs(name: str) -> dict[str, str]:
    """One-line documentation of each setting of method ``name``."""
    if name == "schellewald":
        return {k: doc for k, (_, doc) in SDP_SETTINGS.items()}
    return {k: doc for k, _, _, doc in _core.match_settings(name)}


def _as_affinity(K: object, n1: int | None, n2: int | None) -> Affinity:
    if isinstance(K, Affinity):
        if (n1 is not None and n1 != K.n1) or (n2 is not None and n2 != K.n2):
            raise MatchingInputError(
                f"n1, n2 = {n1}, {n2} do not match the affinity's {K.n1}, {K.n2}"
            )
        return K
    if n1 is None or n2 is None:
        raise MatchingInputError("n1 and n2 are required when K is an array or scipy matrix")
    if type(K).__module__.startswith("scipy.sparse"):
        return Affinity.from_scipy(K, n1, n2)
    return Affinity.from_dense(np.asarray(K), n1, n2)


def solve(
    K: AffinityLike,
    n1: int | None = None,
    n2: int | None = None,
    method: str = "rrwm",
    **settings: float,
) -> MatchResult:
    """Match two graphs: maximise ``vec(X)ᵀ K vec(X)`` over (partial) permutations ``X``.

    Parameters
    ----------
    K : Affinity, numpy.ndarray or scipy.sparse matrix
        The Lawler affinity (an array is copied into an :class:`Affinity`; reuse one
        :class:`Affinity` to avoid the copy).
    n1, n2 : int, optional
        Node counts; required for arrays, checked for an :class:`Affinity`.
    method : str, default "rrwm"
        One of :func:`methods`. FGM (``"fgm-u"``, ``"fgm-d"``, ``"fgm"``) needs ``K`` in the
        factorized form (``delaunay_affinity(..., factorized=True)`` or
        ``affinity(..., factorized=True)``); ``"schellewald"`` solves an SDP
        (:func:`accord.matching.schellewald`; small graphs, needs cvxpy).
    **settings : int or float
        Method settings by name (see :func:`method_settings`).

    Returns
    -------
    MatchResult

    Raises
    ------
    SolverSettingError
        For an unknown method or setting, or a setting out of range.
    MatchingInputError
        For a bad ``K`` or ``n1``/``n2``, or FGM on a ``K`` that is not factorized.

    Notes
    -----
    When ``n1 ≠ n2`` the smaller graph is padded with dummy nodes of zero affinity.
    Continuous solutions are discretised by exact linear assignment. The GIL is released
    while the method runs.

    Example
    -------
    >>> import numpy as np, accord.matching as M
    >>> P = np.array([[0.0, 0.0], [100.0, 0.0], [0.0, 80.0], [130.0, 120.0]])
    >>> r = M.solve(M.delaunay_affinity(P, P[[2, 0, 3, 1]]), method="sm")
    >>> r.assignment.tolist()
    [1, 3, 0, 2]
    """
    if not isinstance(method, str):
        raise SolverSettingError(f"method must be a name (str), got {type(method).__name__}")
    if method == "schellewald":
        from .schellewald import schellewald

        unknown = sorted(set(settings) - set(SDP_SETTINGS))
        if unknown:
            raise SolverSettingError(
                f"method schellewald has no setting {unknown[0]!r}; its settings are: "
                + ", ".join(SDP_SETTINGS)
            )
        return schellewald(K, n1, n2, **settings)  # type: ignore[arg-type]
    k = _as_affinity(K, n1, n2)
    clean: dict[str, float] = {}
    for name, value in settings.items():
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
            raise SolverSettingError(f"setting {name} must be a number, got {type(value).__name__}")
        clean[name] = float(value)
    assignment, X, objective, iterations, converged, seconds, name = _core.match_solve(
        k.core, method, clean
    )
    assignment.setflags(write=False)
    return MatchResult(
        assignment=assignment,
        X=X,
        objective=objective,
        seconds=seconds,
        iterations=iterations,
        converged=converged,
        method=name,
    )


def two_opt(
    K: Affinity, assignment: npt.ArrayLike, *, max_swaps: int | None = None
) -> npt.NDArray[np.int64]:
    """Polish a matching by 2-opt: exchange partners of two nodes while ``vec(X)ᵀKvec(X)`` rises.

    Each round tries every exchange of the partners of two nodes of G1 (either may be
    unmatched, or take a node of G2 nobody has) and applies the best one, until none
    raises the objective (or ``max_swaps`` exchanges, default ``10 (n1 + n2)``). The
    answer never scores below ``assignment`` and no single exchange improves it; it
    climbs past IPFP's fixed points, which only see linear-assignment steps. A round
    costs ``O(max(n1, n2)²)`` entry lookups of ``K`` and one product ``K x`` (Rust, GIL
    released).

    Parameters
    ----------
    K : Affinity
    assignment : (n1,) int array
        Partner in G2 of every node of G1, ``-1`` for unmatched.

    Raises
    ------
    MatchingInputError
        For a non-Affinity ``K``, or an assignment of the wrong length, with a node out of
        range or used twice.

    Example
    -------
    >>> import numpy as np, accord.matching as M
    >>> P = np.array([[0.0, 0.0], [100.0, 0.0], [0.0, 80.0], [130.0, 120.0], [60.0, 200.0]])
    >>> K = M.delaunay_affinity(P, P)
    >>> M.two_opt(K, [1, 0, 2, 3, 4]).tolist()
    [0, 1, 2, 3, 4]
    """
    if not isinstance(K, Affinity):
        raise MatchingInputError(f"K must be an accord.matching.Affinity, got {type(K).__name__}")
    a = np.asarray(assignment)
    if a.ndim != 1 or not np.issubdtype(a.dtype, np.integer):
        raise MatchingInputError(
            f"assignment must be a 1-D int array of nodes of G2 or -1, got {a.dtype} {a.shape}"
        )
    if a.size and a.min() < -1:
        i = int(np.argmin(a))
        raise MatchingInputError(
            f"invalid assignment: entry {i} is {int(a[i])} (a node of G2, or -1 for unmatched)"
        )
    if max_swaps is not None and (
        isinstance(max_swaps, bool) or not isinstance(max_swaps, numbers.Integral) or max_swaps < 0
    ):
        raise SolverSettingError(f"max_swaps must be a non-negative integer, got {max_swaps!r}")
    out, _value, _swaps, _converged = _core.match_two_opt(
        K.core, np.ascontiguousarray(a, dtype=np.int64), max_swaps
    )
    out.setflags(write=False)
    return out


def linear_assignment(cost: npt.ArrayLike, *, maximize: bool = False) -> npt.NDArray[np.int64]:
    """Exact linear assignment of a rectangular ``(nr, nc)`` cost matrix.

    Returns the column of each row (``-1`` for the ``nr - nc`` rows left out when
    ``nr > nc``), minimising (or maximising) the total. Shortest augmenting paths
    (Jonker-Volgenant / Crouse), like ``scipy.optimize.linear_sum_assignment``.

    Raises
    ------
    MatchingInputError
        For a non-2-D or non-finite ``cost``.

    Example
    -------
    >>> import accord.matching as M
    >>> M.linear_assignment([[4.0, 1.0, 3.0], [2.0, 0.0, 5.0]]).tolist()
    [1, 0]
    """
    cols, _total = _core.linear_assignment(_float_matrix(cost, "cost", (None, None)), maximize)
    return cols


def sinkhorn(
    X: npt.ArrayLike, *, max_iter: int = 1000, tol: float = 1e-9
) -> npt.NDArray[np.float64]:
    """Sinkhorn-Knopp normalisation of a non-negative ``(n1, n2)`` matrix.

    Rows are scaled to sum 1 and columns to ``n1 / n2`` alternately, until every row sum
    is within ``tol`` of 1 or ``max_iter`` passes. Zero rows and columns stay zero.

    Example
    -------
    >>> import numpy as np, accord.matching as M
    >>> S = M.sinkhorn(np.array([[1.0, 2.0], [3.0, 2.0]]))
    >>> np.allclose(S.sum(axis=0), 1) and np.allclose(S.sum(axis=1), 1)
    True
    """
    if isinstance(max_iter, bool) or not isinstance(max_iter, numbers.Integral) or max_iter < 0:
        raise SolverSettingError(f"max_iter must be a non-negative integer, got {max_iter!r}")
    out, _passes = _core.sinkhorn_normalize(
        _float_matrix(X, "X", (None, None)), int(max_iter), float(tol)
    )
    return out
