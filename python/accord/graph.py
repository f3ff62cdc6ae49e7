"""The :class:`Graph` type and its constructors."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Union

from . import _core
from ._convert import as_index, bool_matrix, int64_array
from .errors import InvalidGraphError

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

__all__ = ["Graph"]

_MAX_VERTICES = 2**32 - 1
ArrayLike = Union["npt.ArrayLike", "list[Any]"]


class Graph:
    """An immutable undirected simple graph on the vertices ``0..n-1``.

    The graph is stored in compressed sparse row form with sorted neighbour lists; self-loops
    are dropped and duplicate edges merged on construction. ``len(g)`` is the number of
    vertices; two graphs are equal when they have the same vertices and edges. Graphs are
    not hashable (they compare by value but are usually large).

    Parameters
    ----------
    n : int
        Number of vertices.
    edges : array_like of int, shape (m, 2), optional
        0-based edges, as for :meth:`from_edges`. Default: no edges.

    Raises
    ------
    InvalidGraphError
        See :meth:`from_edges`.

    Example
    -------
    >>> import accord
    >>> g = accord.Graph(4, [[0, 1], [1, 2], [2, 0]])
    >>> g
    Graph(n=4, m=3)
    >>> g.neighbors(2).tolist()
    [0, 1]
    """

    __slots__ = ("_g",)
    _g: _core.Graph
    __hash__ = None  # type: ignore[assignment]

    def __init__(self, n: int = 0, edges: ArrayLike = ()) -> None:
        self._g = _from_edges(n, edges)

    @classmethod
    def _wrap(cls, core: _core.Graph) -> Graph:
        g = cls.__new__(cls)
        g._g = core
        return g

    @classmethod
    def from_edges(cls, n: int, edges: ArrayLike) -> Graph:
        """Build a graph on ``n`` vertices from an edge list.

        Parameters
        ----------
        n : int
            Number of vertices (ids are ``0..n-1``).
        edges : array_like of int, shape (m, 2)
            0-based endpoint pairs, in either direction. Self-loops are dropped and duplicate
            edges merged. An empty sequence means no edges.

        Returns
        -------
        Graph

        Raises
        ------
        InvalidGraphError
            If ``n`` is negative or not an integer, ``edges`` is not an integer array of shape
            ``(m, 2)``, or an endpoint is outside ``0..n-1`` (the message gives its position).

        Complexity
        ----------
        O(n + m log d) time, O(n + m) memory.

        Example
        -------
        >>> import accord
        >>> g = accord.Graph.from_edges(3, [[0, 1], [1, 0], [2, 2]])
        >>> (g.n, g.m)
        (3, 1)
        """
        return cls._wrap(_from_edges(n, edges))

    @classmethod
    def from_dense(cls, adj: ArrayLike) -> Graph:
        """Build a graph from a dense adjacency matrix.

        Parameters
        ----------
        adj : array_like, shape (n, n)
            A bool or 0/1 numeric matrix. Entry ``(i, j)`` or ``(j, i)`` set means the edge
            ``{i, j}``, so the matrix need not be symmetric; the diagonal is ignored.

        Returns
        -------
        Graph

        Raises
        ------
        InvalidGraphError
            If ``adj`` is not square, holds a value other than 0/1 (NaN included), or has a
            non-numeric dtype.

        Example
        -------
        >>> import numpy as np, accord
        >>> accord.Graph.from_dense(np.array([[0, 1, 1], [1, 0, 0], [1, 0, 0]])).m
        2
        """
        return cls._wrap(_core.Graph.from_dense(bool_matrix(adj, "the adjacency matrix")))

    @classmethod
    def from_scipy(cls, mat: Any) -> Graph:
        """Build a graph from a square scipy.sparse matrix or array.

        Every stored non-zero entry ``(i, j)`` is an edge ``{i, j}`` whatever its value (so a
        weighted consistency matrix can be passed as is); explicit zeros and the diagonal are
        ignored, and the matrix need not be symmetric.

        Parameters
        ----------
        mat : scipy.sparse matrix or array, shape (n, n)

        Returns
        -------
        Graph

        Raises
        ------
        InvalidGraphError
            If ``mat`` is not a scipy.sparse object, is not square, or stores a NaN.
        ImportError
            If scipy is not installed.

        Example
        -------
        >>> import scipy.sparse as sp, accord
        >>> accord.Graph.from_scipy(sp.coo_array(([1.0, 2.0], ([0, 1], [1, 2])), shape=(3, 3))).m
        2
        """
        import numpy as np
        import scipy.sparse as sp

        if not sp.issparse(mat):
            raise InvalidGraphError(
                f"expected a scipy.sparse matrix or array, got {type(mat).__name__}"
            )
        rows, cols = mat.shape
        if rows != cols:
            raise InvalidGraphError(f"the sparse matrix must be square, got shape {mat.shape}")
        coo = mat.tocoo()
        data = np.asarray(coo.data)
        if np.issubdtype(data.dtype, np.inexact) and np.isnan(data).any():
            k = int(np.flatnonzero(np.isnan(data))[0])
            raise InvalidGraphError(f"the sparse matrix has NaN at ({coo.row[k]}, {coo.col[k]})")
        keep = data != 0
        edges = np.stack([np.asarray(coo.row)[keep], np.asarray(coo.col)[keep]], axis=1)
        return cls._wrap(_core.Graph.from_edges(rows, edges.astype(np.int64)))

    @property
    def n(self) -> int:
        """Number of vertices."""
        return self._g.n

    @property
    def m(self) -> int:
        """Number of edges."""
        return self._g.m

    @property
    def density(self) -> float:
        """Edge density ``2 m / (n (n - 1))`` (0.0 when ``n < 2``)."""
        return self._g.density

    def degrees(self) -> npt.NDArray[np.int64]:
        """Degree of every vertex.

        Returns
        -------
        numpy.ndarray of int64, shape (n,)

        Example
        -------
        >>> import accord
        >>> accord.Graph(3, [[0, 1], [0, 2]]).degrees().tolist()
        [2, 1, 1]
        """
        return self._g.degrees()

    def neighbors(self, v: int) -> npt.NDArray[np.int64]:
        """Sorted neighbours of vertex ``v``.

        Parameters
        ----------
        v : int
            A vertex id in ``0..n-1``.

        Returns
        -------
        numpy.ndarray of int64

        Raises
        ------
        InvalidGraphError
            If ``v`` is not a vertex.

        Example
        -------
        >>> import accord
        >>> accord.Graph(3, [[2, 0], [1, 0]]).neighbors(0).tolist()
        [1, 2]
        """
        return self._g.neighbors(self._vertex(v))

    def has_edge(self, u: int, v: int) -> bool:
        """Whether ``{u, v}`` is an edge.

        Raises
        ------
        InvalidGraphError
            If ``u`` or ``v`` is not a vertex.

        Example
        -------
        >>> import accord
        >>> g = accord.Graph(3, [[0, 1]])
        >>> g.has_edge(1, 0), g.has_edge(1, 2)
        (True, False)
        """
        return self._g.has_edge(self._vertex(u), self._vertex(v))

    def edges(self) -> npt.NDArray[np.int64]:
        """Every edge once, as rows ``(u, v)`` with ``u < v`` in increasing order.

        Returns
        -------
        numpy.ndarray of int64, shape (m, 2)

        Example
        -------
        >>> import accord
        >>> accord.Graph(3, [[2, 1], [1, 0]]).edges().tolist()
        [[0, 1], [1, 2]]
        """
        return self._g.edges()

    def induced_subgraph(self, vertices: ArrayLike) -> Graph:
        """The subgraph induced by ``vertices``, relabelled so ``vertices[i]`` becomes ``i``.

        Parameters
        ----------
        vertices : array_like of int, shape (k,)
            Distinct vertex ids.

        Returns
        -------
        Graph
            A graph on ``k`` vertices.

        Raises
        ------
        InvalidGraphError
            If a vertex is out of range or repeated.

        Example
        -------
        >>> import accord
        >>> accord.Graph(4, [[0, 1], [1, 2], [2, 3]]).induced_subgraph([3, 2, 1]).edges().tolist()
        [[0, 1], [1, 2]]
        """
        return Graph._wrap(self._g.induced_subgraph(int64_array(vertices, "vertices", 1)))

    def to_scipy(self) -> Any:
        """The symmetric adjacency matrix as a ``scipy.sparse.csr_array`` of float64 ones.

        Raises
        ------
        ImportError
            If scipy is not installed.

        Example
        -------
        >>> import accord
        >>> a = accord.Graph(3, [[0, 1]]).to_scipy()
        >>> a.shape, a.nnz
        ((3, 3), 2)
        """
        import numpy as np
        import scipy.sparse as sp

        indptr, indices = self._g.csr()
        data = np.ones(len(indices), dtype=np.float64)
        return sp.csr_array((data, indices, indptr), shape=(self.n, self.n))

    def _vertex(self, v: object) -> int:
        v = as_index(v, "a vertex id")
        if not 0 <= v < self.n:
            raise InvalidGraphError(
                f"vertex {v} is out of range for a graph with {self.n} vertices"
            )
        return v

    def __len__(self) -> int:
        return self.n

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Graph):
            return NotImplemented
        return self._g == other._g

    def __repr__(self) -> str:
        return f"Graph(n={self.n}, m={self.m})"

    def __reduce__(self) -> tuple[Any, ...]:
        return (Graph.from_edges, (self.n, self.edges()))


def _from_edges(n: object, edges: object) -> _core.Graph:
    n = as_index(n, "the vertex count n")
    if n < 0:
        raise InvalidGraphError(f"the vertex count must be non-negative, got {n}")
    if n > _MAX_VERTICES:
        raise InvalidGraphError(
            f"{n} vertices exceed the limit of {_MAX_VERTICES} (vertex ids are u32)"
        )
    return _core.Graph.from_edges(n, int64_array(edges, "edges", 2))


def core_graph(g: object) -> _core.Graph:
    """The compiled graph inside ``g`` (private helper of the other modules)."""
    if not isinstance(g, Graph):
        raise TypeError(f"expected an accord.Graph, got {type(g).__name__}")
    return g._g
