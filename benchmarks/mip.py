"""Maximum clique as a mixed-integer program: the MIP-MC and MIP-MVC baselines.

Parra Bustos, Chin, Neumann, Friedrich & Katzmann, "A Practical Maximum Clique Algorithm
for Matching with Pairwise Constraints" (2019), Sec. 2.1, write the maximum clique of the
consistency graph
``G = (V, E)`` as

- **MIP-MC**, eq. (6): maximise ``sum_i x_i`` subject to ``x_i + x_j <= 1`` for every
  non-edge ``(i, j)`` of ``G``, ``x`` binary; the clique is ``{i : x_i = 1}``;
- **MIP-MVC**, eq. (7): the minimum vertex cover of the inconsistency graph (the complement
  of ``G``): minimise ``sum_i y_i`` subject to ``y_i + y_j >= 1`` for every edge of the
  complement, ``y`` binary; the clique is ``{i : y_i = 0}``.

The paper solves both with Gurobi under a 1-hour limit. Here they go to HiGHS through
:func:`scipy.optimize.milp`, with a time limit given per call (the benchmarks use seconds to
minutes, not an hour, and say so). Both programs have one constraint per non-edge, so their size is
``n(n-1)/2 - m``; :data:`DEFAULT_MAX_CONSTRAINTS` guards the memory of very large ones.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from accord import Graph, is_clique
from accord.errors import InternalError, ProblemTooLargeError

__all__ = ["DEFAULT_MAX_CONSTRAINTS", "FORMULATIONS", "MipResult", "mip_max_clique", "non_edges"]

FORMULATIONS = ("mc", "mvc")
"""The two programs: ``"mc"`` (eq. 6) and ``"mvc"`` (eq. 7)."""

DEFAULT_MAX_CONSTRAINTS = 5_000_000
"""Largest number of constraints (non-edges) built by default: about 0.5 GB for the sparse
constraint matrix and HiGHS's copy of it."""


@dataclass(frozen=True, eq=False)
class MipResult:
    """The outcome of :func:`mip_max_clique`.

    Attributes
    ----------
    formulation : {"mc", "mvc"}
    vertices : numpy.ndarray of int64
        The best clique HiGHS found (sorted; empty if it found no feasible point in time).
    size : int
    optimal : bool
        Whether HiGHS proved it maximum within the time limit.
    upper_bound : int
        The clique-number bound implied by HiGHS's dual bound (``n`` if it has none).
    timed_out : bool
        Whether the time limit stopped HiGHS.
    constraints : int
        Rows of the program (non-edges of the graph).
    build_seconds : float
        Time to build the constraint matrix.
    seconds : float
        Time in :func:`scipy.optimize.milp` (presolve and branch and bound).
    message : str
        HiGHS's status message.
    """

    formulation: str
    vertices: npt.NDArray[np.int64]
    size: int
    optimal: bool
    upper_bound: int
    timed_out: bool
    constraints: int
    build_seconds: float
    seconds: float
    message: str


def non_edges(g: Graph) -> npt.NDArray[np.int64]:
    """The pairs ``(i, j)``, ``i < j``, that are not edges of ``g``, as an ``(k, 2)`` array.

    Example
    -------
    >>> import accord
    >>> from benchmarks.mip import non_edges
    >>> non_edges(accord.Graph.from_edges(3, [[0, 1]])).tolist()
    [[0, 2], [1, 2]]
    """
    n = g.n
    adj = np.zeros((n, n), dtype=bool)
    e = g.edges()
    adj[e[:, 0], e[:, 1]] = True
    adj[e[:, 1], e[:, 0]] = True
    i, j = np.nonzero(np.triu(~adj, 1))
    return np.stack([i, j], axis=1).astype(np.int64)


def mip_max_clique(
    g: Graph,
    formulation: Literal["mc", "mvc"] = "mc",
    *,
    time_limit: float = 60.0,
    max_constraints: int = DEFAULT_MAX_CONSTRAINTS,
    presolve: bool = True,
) -> MipResult:
    """A maximum clique of ``g`` by HiGHS on the MIP-MC or MIP-MVC program.

    Parameters
    ----------
    g : Graph
    formulation : {"mc", "mvc"}
        Eq. (6) (maximum clique) or eq. (7) (minimum vertex cover of the complement).
    time_limit : float
        Seconds given to HiGHS (> 0); when they run out the best clique found so far is
        returned with ``optimal = False``.
    max_constraints : int
        Refuse programs with more constraints (non-edges) than this.
    presolve : bool
        HiGHS's presolve. On these programs it does not honour the time limit (measured: a
        30 s limit ran over 5 minutes on a 1,000-vertex graph with 350,000 non-edges, and 15 s
        for a 5 s limit at 56,000); off, the limit holds to within the LP set-up time.

    Returns
    -------
    MipResult

    Raises
    ------
    ValueError
        Unknown formulation or a time limit that is not positive.
    ProblemTooLargeError
        More than ``max_constraints`` non-edges.
    InternalError
        HiGHS returned a point that is not a clique (or not a cover).

    Example
    -------
    >>> import accord
    >>> from benchmarks.mip import mip_max_clique
    >>> g = accord.Graph.from_edges(4, [[0, 1], [0, 2], [1, 2], [2, 3]])
    >>> r = mip_max_clique(g, "mvc", time_limit=10)
    >>> r.vertices.tolist(), r.optimal
    ([0, 1, 2], True)
    """
    from scipy.optimize import Bounds, LinearConstraint, milp
    from scipy.sparse import csr_array

    if formulation not in FORMULATIONS:
        raise ValueError(f"formulation must be one of {FORMULATIONS}, got {formulation!r}")
    if not (math.isfinite(time_limit) and time_limit > 0):
        raise ValueError(f"time_limit must be finite and > 0, got {time_limit!r}")
    n = g.n
    count = n * (n - 1) // 2 - g.m
    if count > max_constraints:
        raise ProblemTooLargeError(
            f"the MIP has {count} constraints (non-edges), more than max_constraints = "
            f"{max_constraints}"
        )
    t0 = time.perf_counter()
    pairs = non_edges(g)
    k = len(pairs)
    rows = np.repeat(np.arange(k, dtype=np.int64), 2)
    a = csr_array((np.ones(2 * k), (rows, pairs.ravel())), shape=(k, n))
    if formulation == "mc":
        c = -np.ones(n)
        constraints = [LinearConstraint(a, -np.inf, 1.0)] if k else []
    else:
        c = np.ones(n)
        constraints = [LinearConstraint(a, 1.0, np.inf)] if k else []
    build = time.perf_counter() - t0
    t1 = time.perf_counter()
    res: Any = milp(
        c,
        integrality=np.ones(n),
        bounds=Bounds(0.0, 1.0),
        constraints=constraints,
        options={"time_limit": float(time_limit), "disp": False, "presolve": bool(presolve)},
    )
    seconds = time.perf_counter() - t1
    optimal = res.status == 0
    timed_out = res.status == 1
    if res.x is None:
        chosen = np.empty(0, dtype=np.int64)
    else:
        x = np.asarray(res.x) > 0.5
        chosen = np.flatnonzero(x if formulation == "mc" else ~x).astype(np.int64)
    if not is_clique(g, chosen):
        raise InternalError(f"HiGHS ({formulation}) returned a point that is not a clique")
    dual = getattr(res, "mip_dual_bound", None)
    if optimal:
        bound = len(chosen)
    elif dual is None or not np.isfinite(dual):
        bound = n
    elif formulation == "mc":
        bound = min(n, math.floor(-dual + 1e-6))
    else:
        bound = min(n, n - math.ceil(dual - 1e-6))
    return MipResult(
        formulation=formulation,
        vertices=chosen,
        size=len(chosen),
        optimal=optimal,
        upper_bound=max(bound, len(chosen)),
        timed_out=timed_out,
        constraints=k,
        build_seconds=build,
        seconds=seconds,
        message=str(res.message),
    )
