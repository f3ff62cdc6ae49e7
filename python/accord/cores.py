"""k-core numbers and the degeneracy order."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from . import _core
from .graph import Graph, core_graph

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

__all__ = [
    "CoreDecomposition",
    "core_decomposition",
    "core_numbers",
    "core_summary",
    "degeneracy_order",
]


@dataclass(frozen=True, eq=False)
class CoreDecomposition:
    """The k-core decomposition of a graph (Batagelj & Zaversnik, 2003).

    Attributes
    ----------
    core : numpy.ndarray of int64, shape (n,)
        ``core[v]`` is the largest k such that ``v`` belongs to the k-core.
    order : numpy.ndarray of int64, shape (n,)
        Vertices in smallest-last (peeling) order, by non-decreasing core number; every vertex
        has at most ``degeneracy`` neighbours later in the order.
    position : numpy.ndarray of int64, shape (n,)
        ``position[v]`` is the index of ``v`` in ``order``.
    degeneracy : int
        The largest core number (0 for an empty graph). ``degeneracy + 1`` bounds the clique
        number from above.
    clique_tail : int
        Length of the longest suffix of ``order`` that forms a clique when peeling reaches it
        (a lower bound on the clique number; 0 for an empty graph).
    """

    core: npt.NDArray[np.int64]
    order: npt.NDArray[np.int64]
    position: npt.NDArray[np.int64]
    degeneracy: int
    clique_tail: int


def core_decomposition(g: Graph) -> CoreDecomposition:
    """Compute core numbers, the degeneracy order and the degeneracy of ``g``.

    Parameters
    ----------
    g : Graph

    Returns
    -------
    CoreDecomposition

    Complexity
    ----------
    O(n + m) time (bucket peeling); the GIL is released.

    Example
    -------
    >>> import accord
    >>> c = accord.core_decomposition(accord.Graph(4, [[0, 1], [1, 2], [2, 0], [2, 3]]))
    >>> c.core.tolist(), c.degeneracy, c.clique_tail
    ([2, 2, 2, 1], 2, 3)
    """
    core, order, position, degeneracy, tail = _core.core_decomposition(core_graph(g))
    for a in (core, order, position):
        a.setflags(write=False)
    return CoreDecomposition(core, order, position, degeneracy, tail)


def core_numbers(g: Graph) -> npt.NDArray[np.int64]:
    """Core number of every vertex of ``g``.

    Parameters
    ----------
    g : Graph

    Returns
    -------
    numpy.ndarray of int64, shape (n,)

    Example
    -------
    >>> import accord
    >>> accord.core_numbers(accord.Graph(4, [[0, 1], [1, 2], [2, 0], [2, 3]])).tolist()
    [2, 2, 2, 1]
    """
    return _core.core_decomposition(core_graph(g))[0]


def degeneracy_order(g: Graph) -> npt.NDArray[np.int64]:
    """The vertices of ``g`` in degeneracy (smallest-last) order.

    Parameters
    ----------
    g : Graph

    Returns
    -------
    numpy.ndarray of int64, shape (n,)
        A permutation of ``0..n-1`` with non-decreasing core numbers.

    Example
    -------
    >>> import accord
    >>> int(accord.degeneracy_order(accord.Graph(4, [[0, 1], [1, 2], [2, 0], [2, 3]]))[0])
    3
    """
    return _core.core_decomposition(core_graph(g))[1]


def core_summary(g: Graph) -> dict[str, Any]:
    """The degeneracy, the peeling clique and the number of vertices of each core number.

    What ``accord cores`` prints, computed without importing numpy (the command starts
    faster); :func:`core_decomposition` gives the per-vertex arrays.

    Returns
    -------
    dict
        ``degeneracy`` (int), ``clique_tail`` (int, as in :class:`CoreDecomposition`) and
        ``core_histogram``: ``{core number: vertices}`` for every core number that occurs, in
        increasing order.

    Example
    -------
    >>> import accord
    >>> g = accord.Graph.from_edges(4, [(0, 1), (1, 2), (2, 0)])
    >>> accord.cores.core_summary(g)
    {'degeneracy': 2, 'clique_tail': 3, 'core_histogram': {0: 1, 2: 3}}
    """
    degeneracy, tail, histogram = _core.core_summary(core_graph(g))
    return {
        "degeneracy": degeneracy,
        "clique_tail": tail,
        "core_histogram": dict(histogram),
    }
