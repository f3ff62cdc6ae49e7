"""Consistency graphs of point associations, and candidate associations.

Association ``i`` pairs a source point ``src_pts[i]`` with a target point ``dst_pts[i]``. Two
associations are consistent when a rigid motion could explain both: their endpoint distances
agree, ``| ||p_i - p_j|| - ||q_i - q_j|| | <= 2 * noise_bound`` (each point is off by at most
``noise_bound``, so a distance by at most twice that; TEASER++'s convention). The
consistency graph has an edge per consistent pair; its maximum clique (:func:`max_clique`)
is the largest mutually consistent set of associations.

Example
-------
>>> import numpy as np, accord
>>> rng = np.random.default_rng(0)
>>> src = rng.random((50, 3))
>>> dst = src + [1.0, 2.0, 3.0]           # a pure translation ...
>>> dst[40:] = rng.random((10, 3))        # ... and 10 outliers
>>> g = accord.consistency_graph(src, dst, noise_bound=0.01)
>>> r = accord.max_clique(g)
>>> r.size >= 40 and set(range(40)) <= set(r.vertices.tolist())
True
"""

from __future__ import annotations

import operator
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, Callable, Literal, overload

import numpy as np
import numpy.typing as npt

from . import _checks, _core
from .errors import ConsistencyError
from .graph import ArrayLike, Graph

__all__ = [
    "WeightedGraph",
    "all_to_all",
    "consistency_graph",
    "consistency_graph_from_invariant",
    "point_normal_consistency_graph",
]

Progress = Callable[[float], object]
"""A progress callback: ``fn(fraction)`` with the fraction of the work done, in ``[0, 1]``."""

PairTest = Callable[[npt.NDArray[np.int64], npt.NDArray[np.int64]], Any]
"""A vectorised consistency test: ``fn(i, j) -> bool mask`` for index arrays ``i < j``."""


@dataclass(frozen=True, eq=False)
class WeightedGraph:
    """A consistency graph with a weight per edge (CLIPPER's weighted consistency).

    Attributes
    ----------
    graph : Graph
        One vertex per association, one edge per consistent pair.
    weights : numpy.ndarray of float64, shape (m,)
        ``weights[k]`` is the weight, in ``(0, 1]``, of the edge ``graph.edges()[k]``
        (edges listed with ``u < v`` in increasing order). Read-only.
    """

    graph: Graph
    weights: npt.NDArray[np.float64]

    def to_scipy(self) -> Any:
        """The symmetric weighted adjacency matrix as a ``scipy.sparse.csr_array``.

        Raises
        ------
        ImportError
            If scipy is not installed.
        """
        import scipy.sparse as sp

        e = self.graph.edges()
        n = self.graph.n
        rows = np.concatenate([e[:, 0], e[:, 1]])
        cols = np.concatenate([e[:, 1], e[:, 0]])
        data = np.concatenate([self.weights, self.weights])
        return sp.csr_array((data, (rows, cols)), shape=(n, n))


def _points(data: object, what: str) -> npt.NDArray[np.float64]:
    try:
        a = np.asarray(data, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ConsistencyError(f"{what} must be a numeric (n, 3) array: {e}") from None
    if a.ndim != 2 or a.shape[1] != 3:
        raise ConsistencyError(f"{what} must have shape (n, 3), got {a.shape}")
    return np.ascontiguousarray(a)


def _nonneg(value: object, what: str) -> float:
    return _checks.nonneg(value, what, ConsistencyError)


def _time_limit(value: object) -> float | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ConsistencyError(f"time_limit must be a number of seconds or None, got {value!r}")
    return float(value)


def _endpoints(endpoints: object, n: int) -> npt.NDArray[np.int64] | None:
    if endpoints is None:
        return None
    e = np.asarray(endpoints)
    if e.dtype == np.bool_ or not np.issubdtype(e.dtype, np.integer) or e.shape != (n, 2):
        raise ConsistencyError(
            f"endpoints must be an integer array of shape ({n}, 2), got {e.dtype} {e.shape}"
        )
    return np.ascontiguousarray(e, dtype=np.int64)


@overload
def consistency_graph(
    src_pts: ArrayLike,
    dst_pts: ArrayLike,
    noise_bound: float,
    *,
    min_distance: float = ...,
    weighted: Literal[False] = ...,
    sigma: float | None = ...,
    endpoints: ArrayLike | None = ...,
    threads: int | None = ...,
    time_limit: float | None = ...,
    progress: Progress | None = ...,
) -> Graph: ...
@overload
def consistency_graph(
    src_pts: ArrayLike,
    dst_pts: ArrayLike,
    noise_bound: float,
    *,
    min_distance: float = ...,
    weighted: Literal[True],
    sigma: float | None = ...,
    endpoints: ArrayLike | None = ...,
    threads: int | None = ...,
    time_limit: float | None = ...,
    progress: Progress | None = ...,
) -> WeightedGraph: ...
def consistency_graph(
    src_pts: ArrayLike,
    dst_pts: ArrayLike,
    noise_bound: float,
    *,
    min_distance: float = 0.0,
    weighted: bool = False,
    sigma: float | None = None,
    endpoints: ArrayLike | None = None,
    threads: int | None = None,
    time_limit: float | None = None,
    progress: Progress | None = None,
) -> Graph | WeightedGraph:
    """Build the pairwise-distance consistency graph of point associations.

    Associations ``i`` and ``j`` are joined iff ``c = | ||p_i - p_j|| - ||q_i - q_j|| |`` is at
    most ``2 * noise_bound`` and both distances are at least ``min_distance``.

    Parameters
    ----------
    src_pts, dst_pts : array_like of float, shape (n, 3)
        The associated points: ``src_pts[i] <-> dst_pts[i]``.
    noise_bound : float
        Per-point noise bound β (units of the points, ``>= 0``); the threshold is ``2 β``.
    min_distance : float, default 0.0
        Pairs closer than this in either cloud are not edges.
    weighted : bool, default False
        Also return CLIPPER's weight ``exp(-c² / 2sigma²)`` of every edge; the edges are the same.
    sigma : float, optional
        sigma of the weights; default ``noise_bound`` (half the threshold, CLIPPER's ratio).
    endpoints : array_like of int, shape (n, 2), optional
        The (source, target) point indices of each association, e.g. from :func:`all_to_all`
        or :func:`match_features`. When given, associations sharing a source or a target
        point are never edges (the distinctness constraint of a one-to-one matching).
    threads : int, optional
        Worker threads, ``1 <= threads <= max(64, 4 * cores)`` (at most 1024); default all
        cores.
    time_limit : float, optional
        Seconds the build may take; when it passes, :class:`TimeLimitError` is raised (no
        partial graph: one missing edges would give a wrong maximum clique). Default: none.
    progress : callable, optional
        Called as ``progress(fraction)`` with the fraction of the pairs tested, at most 10
        times a second while the build runs and with ``1.0`` when all pairs are tested (on
        the calling thread, so it may print or update a widget; an exception it raises
        stops the build and propagates). Ctrl-C stops the build too (``KeyboardInterrupt``).

    Returns
    -------
    Graph
        When ``weighted`` is false.
    WeightedGraph
        When ``weighted`` is true: the same graph and one weight per edge.

    Raises
    ------
    ConsistencyError
        Mismatched shapes, NaN or infinite coordinates (the row is named), fewer than 2
        associations, a negative or NaN setting, bad ``endpoints``, ``threads``,
        ``time_limit`` or ``progress``.
    TimeLimitError
        ``time_limit`` passed before the graph was complete.

    Complexity
    ----------
    O(n²) pair tests in parallel (a few ms per million pairs and thread), O(n + m) memory
    (about 16 bytes per edge at peak); the GIL is released.

    Example
    -------
    >>> import accord
    >>> src = [[0, 0, 0], [1, 0, 0], [0, 2, 0]]
    >>> dst = [[5, 5, 5], [5, 6, 5], [5, 5, 9]]
    >>> accord.consistency_graph(src, dst, noise_bound=0.05).edges().tolist()
    [[0, 1]]
    >>> w = accord.consistency_graph(src, [[0, 0, 0], [1.05, 0, 0], [0, 2, 0]], 0.05, weighted=True)
    >>> w.graph.m, w.weights.round(3).tolist()
    (3, [0.607, 1.0, 0.901])
    """
    p = _points(src_pts, "src_pts")
    q = _points(dst_pts, "dst_pts")
    beta = _nonneg(noise_bound, "noise_bound")
    dmin = _nonneg(min_distance, "min_distance")
    s: float | None = None
    if weighted:
        s = beta if sigma is None else _nonneg(sigma, "sigma")
    elif sigma is not None:
        raise ConsistencyError("sigma is only used with weighted=True")
    e = _endpoints(endpoints, len(p))
    g, w, _, _ = _core.distance_graph(
        p, q, 2.0 * beta, dmin, s, e, threads, _time_limit(time_limit), progress
    )
    graph = Graph._wrap(g)
    if not weighted:
        return graph
    assert w is not None
    w.setflags(write=False)
    return WeightedGraph(graph, w)


def point_normal_consistency_graph(
    src_pts: ArrayLike,
    src_normals: ArrayLike,
    dst_pts: ArrayLike,
    dst_normals: ArrayLike,
    noise_bound: float,
    max_angle: float,
    *,
    min_distance: float = 0.0,
    oriented: bool = True,
    endpoints: ArrayLike | None = None,
    threads: int | None = None,
    time_limit: float | None = None,
    progress: Progress | None = None,
) -> Graph:
    """Build the consistency graph of oriented-point associations ``(p, n) <-> (q, m)``.

    For a pair ``(i, j)`` with ``u = p_j - p_i``, the invariant is the point-pair feature:
    the distance ``||u||`` and the angles ``∠(n_i, u)``, ``∠(n_j, u)``, ``∠(n_i, n_j)``. The
    pair is an edge iff the distances differ by at most ``2 * noise_bound``, each angle by at
    most ``max_angle`` (radians), and both distances are ``>= min_distance`` and non-zero.

    Parameters
    ----------
    src_pts, src_normals, dst_pts, dst_normals : array_like of float, shape (n, 3)
        Points and normals (normalised here; a zero normal is an error).
    noise_bound : float
        Per-point noise bound β; the distance threshold is ``2 β``.
    max_angle : float
        Largest accepted difference of each angle, in radians.
    min_distance : float, default 0.0
        Pairs closer than this in either cloud are not edges.
    oriented : bool, default True
        Whether normals are consistently oriented; if false, angles are between lines
        (the normals' signs are ignored).
    endpoints : array_like of int, shape (n, 2), optional
        As in :func:`consistency_graph` (distinctness).
    threads, time_limit, progress
        As in :func:`consistency_graph`.

    Returns
    -------
    Graph

    Raises
    ------
    ConsistencyError
        As :func:`consistency_graph`, and for a zero normal.
    TimeLimitError
        ``time_limit`` passed before the graph was complete.

    Example
    -------
    >>> import accord
    >>> p = [[0, 0, 0], [1, 0, 0]]; n = [[0, 0, 1], [0, 0, 1]]
    >>> accord.point_normal_consistency_graph(p, n, p, [[0, 0, 1], [1, 0, 0]], 0.01, 0.1).m
    0
    """
    p = _points(src_pts, "src_pts")
    n = _points(src_normals, "src_normals")
    q = _points(dst_pts, "dst_pts")
    m = _points(dst_normals, "dst_normals")
    beta = _nonneg(noise_bound, "noise_bound")
    angle = _nonneg(max_angle, "max_angle")
    dmin = _nonneg(min_distance, "min_distance")
    e = _endpoints(endpoints, len(p))
    g, _, _, _ = _core.point_normal_graph(
        p,
        n,
        q,
        m,
        2.0 * beta,
        angle,
        dmin,
        bool(oriented),
        None,
        e,
        threads,
        _time_limit(time_limit),
        progress,
    )
    return Graph._wrap(g)


def _pair_batches(
    n: int, batch: int
) -> Iterator[tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]]:
    """The pairs ``i < j`` of ``0..n-1`` in lexicographic order, ``batch`` at a time."""
    i, j = 0, 1
    while i < n - 1:
        rows, lo, hi = [], [], []
        total = 0
        while i < n - 1 and total < batch:
            take = min(n - j, batch - total)
            rows.append(i)
            lo.append(j)
            hi.append(j + take)
            total += take
            j += take
            if j == n:
                i += 1
                j = i + 1
        counts = np.asarray(hi, dtype=np.int64) - np.asarray(lo, dtype=np.int64)
        ii = np.repeat(np.asarray(rows, dtype=np.int64), counts)
        starts = np.cumsum(counts) - counts
        jj = np.arange(total, dtype=np.int64) + np.repeat(
            np.asarray(lo, dtype=np.int64) - starts, counts
        )
        yield ii, jj


def consistency_graph_from_invariant(
    src: ArrayLike,
    dst: ArrayLike,
    fn: PairTest,
    *,
    batch: int = 65536,
) -> Graph:
    """Build a consistency graph from a vectorised Python test of index pairs.

    ``fn(i, j)`` receives two int64 arrays of equal length (``i < j`` elementwise, at most
    ``batch`` pairs, in lexicographic order) and returns a boolean mask: which pairs are
    consistent. It is called once per batch, never once per pair, so a numpy expression over
    ``src[i]``, ``src[j]``, ``dst[i]``, ``dst[j]`` runs at numpy speed. ``src`` and ``dst``
    give the number of associations (their first dimensions must agree); ``fn`` indexes
    whatever arrays it closes over.

    Parameters
    ----------
    src, dst : array_like, shape (n, ...)
        The two sides of the ``n`` associations (any trailing shape).
    fn : callable
        ``fn(i, j) -> mask``, mask of shape ``(len(i),)`` and dtype bool.
    batch : int, default 65536
        Pairs per call (memory per call is a few arrays of this length).

    Returns
    -------
    Graph

    Raises
    ------
    ConsistencyError
        Mismatched first dimensions, fewer than 2 associations, a bad ``batch``, or a
        returned mask of the wrong shape or dtype. Exceptions raised by ``fn`` propagate.

    Complexity
    ----------
    ``n (n - 1) / 2 / batch`` calls of ``fn``; O(n + m + batch) memory.

    Example
    -------
    >>> import numpy as np, accord
    >>> src = np.array([[0.0, 0, 0], [1, 0, 0], [0, 2, 0]])
    >>> dst = src + 5.0
    >>> def same_distance(i, j):
    ...     a = np.linalg.norm(src[i] - src[j], axis=1)
    ...     b = np.linalg.norm(dst[i] - dst[j], axis=1)
    ...     return np.abs(a - b) <= 0.1
    >>> accord.consistency_graph_from_invariant(src, dst, same_distance).m
    3
    """
    try:
        n_src, n_dst = len(src), len(dst)  # type: ignore[arg-type]
    except TypeError:
        raise ConsistencyError("src and dst must be sequences or arrays") from None
    if n_src != n_dst:
        raise ConsistencyError(f"src and dst differ in length: {n_src} vs {n_dst}")
    if n_src < 2:
        raise ConsistencyError(f"at least 2 associations are needed, got {n_src}")
    if isinstance(batch, bool) or not isinstance(batch, (int, np.integer)) or batch < 1:
        raise ConsistencyError(f"batch must be an integer >= 1, got {batch!r}")
    n = operator.index(n_src)
    parts: list[npt.NDArray[np.int64]] = []
    for ii, jj in _pair_batches(n, int(batch)):
        mask = np.asarray(fn(ii, jj))
        if mask.dtype != np.bool_ or mask.shape != ii.shape:
            raise ConsistencyError(
                f"fn must return a bool mask of shape {ii.shape}, got {mask.dtype} {mask.shape}"
            )
        if mask.any():
            parts.append(np.stack([ii[mask], jj[mask]], axis=1))
    edges = np.concatenate(parts) if parts else np.empty((0, 2), dtype=np.int64)
    return Graph.from_edges(n, edges)


def all_to_all(n_src: int, n_dst: int) -> npt.NDArray[np.int64]:
    """Every source point with every target point as candidate associations.

    Without descriptors the candidates are all ``n_src * n_dst`` pairs (Parra Bustos et al.,
    footnote 2); pass the result as ``endpoints`` to :func:`consistency_graph` so that
    associations sharing a point are not edges.

    Parameters
    ----------
    n_src, n_dst : int
        Numbers of source and target points.

    Returns
    -------
    numpy.ndarray of int64, shape (n_src * n_dst, 2)
        Rows ``(s, t)``, source-major.

    Raises
    ------
    ConsistencyError
        If a count is negative or the product exceeds 2³² - 1.

    Example
    -------
    >>> import accord
    >>> accord.all_to_all(2, 3).tolist()
    [[0, 0], [0, 1], [0, 2], [1, 0], [1, 1], [1, 2]]
    """
    counts = []
    for v, what in [(n_src, "n_src"), (n_dst, "n_dst")]:
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
            raise ConsistencyError(f"{what} must be a non-negative integer, got {v!r}")
        counts.append(int(v))
    if counts[0] * counts[1] > 2**32 - 1:
        raise ConsistencyError(f"{counts[0]} x {counts[1]} candidates exceed the limit 2^32 - 1")
    return _core.all_to_all(counts[0], counts[1])
