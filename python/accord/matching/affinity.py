"""Affinity matrices of the Lawler QAP: :class:`Affinity` and its constructors."""

from __future__ import annotations

import numbers
from typing import Any, Union

import numpy as np
import numpy.typing as npt

from .. import _core
from .._convert import as_array
from ..errors import MatchingInputError
from ..graph import Graph, core_graph

__all__ = ["Affinity", "GraphLike", "affinity", "delaunay_affinity", "delaunay_edges"]

GraphLike = Union[Graph, "tuple[int, Any]"]
"""An :class:`accord.Graph`, or ``(n, edges)`` with an ``(m, 2)`` int array of edges."""


def _float_matrix(data: object, what: str, shape: tuple[int | None, int | None]) -> Any:
    a = as_array(data, what) if not isinstance(data, np.ndarray) else data
    if a.dtype == np.bool_ or not (
        np.issubdtype(a.dtype, np.floating) or np.issubdtype(a.dtype, np.integer)
    ):
        raise MatchingInputError(f"{what} must be numbers, got dtype {a.dtype}")
    want = "x".join("n" if s is None else str(s) for s in shape)
    if a.ndim != 2 or any(s is not None and s != t for s, t in zip(shape, a.shape)):
        raise MatchingInputError(f"{what} must have shape ({want}), got {a.shape}")
    return np.ascontiguousarray(a, dtype=np.float64)


def _count(value: object, what: str) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise MatchingInputError(f"{what} must be an integer, got {type(value).__name__}")
    if int(value) < 0:
        raise MatchingInputError(f"{what} must be >= 0, got {value}")
    return int(value)


def _points(data: object, what: str) -> Any:
    return _float_matrix(data, what, (None, 2))


class Affinity:
    """A Lawler affinity matrix ``K`` (``n1 n2 x n1 n2``), held by the compiled core.

    Entry ``a * n1 + i`` of a vector stands for the pair (node ``i`` of G1, node ``a`` of G2),
    i.e. ``vec(X)`` in column-major order, as in FGM and pygmtools. ``K`` is symmetric; its
    diagonal holds node affinities and its off-diagonal entries the affinities of pairs of
    edges. Build one with :func:`affinity`, :func:`delaunay_affinity`,
    :meth:`from_dense`, :meth:`from_scipy` or :meth:`koopmans_beckmann`; it never crosses
    into Python as a big array unless asked (:meth:`to_dense`, :meth:`to_scipy`).

    Storage forms (:attr:`kind`): ``"dense"``, ``"sparse"`` (CSR), ``"koopmans-beckmann"``
    (``A2 (x) A1 + diag``), and ``"factorized"``: the two graphs with the node affinity
    ``Kp`` and the dense edge affinity ``Kq``, i.e. FGM's
    ``K = diag(vec Kp) + (G2 (x) G1) diag(vec Kq) (H2 (x) H1)ᵀ``
    (``affinity(..., factorized=True)``, ``delaunay_affinity(..., factorized=True)``). Every
    method runs on every form; FGM (``"fgm-u"``, ``"fgm-d"``) needs the factorized one.

    Example
    -------
    >>> import numpy as np, accord.matching as M
    >>> K = M.Affinity.from_dense(np.eye(4), 2, 2)
    >>> K.n1, K.n2, K.kind, K.nnz
    (2, 2, 'dense', 4)
    """

    __slots__ = ("_inner",)

    def __init__(self, inner: _core.Affinity) -> None:
        if not isinstance(inner, _core.Affinity):
            raise TypeError("use affinity(), delaunay_affinity() or Affinity.from_dense()")
        self._inner = inner

    @staticmethod
    def from_dense(K: npt.ArrayLike, n1: int, n2: int) -> Affinity:
        """``K`` from a dense symmetric ``(n1 n2, n1 n2)`` array.

        Raises
        ------
        MatchingInputError
            For a wrong shape, NaN/inf, or an asymmetric ``K``.
        ProblemTooLargeError
            Past 2^28 entries.
        """
        n1, n2 = _count(n1, "n1"), _count(n2, "n2")
        d = n1 * n2
        return Affinity(_core.Affinity.from_dense(_float_matrix(K, "K", (d, d)), n1, n2))

    @staticmethod
    def from_scipy(K: Any, n1: int, n2: int) -> Affinity:
        """``K`` from a symmetric scipy.sparse matrix of shape ``(n1 n2, n1 n2)``.

        Raises
        ------
        MatchingInputError
            For a wrong shape, NaN/inf, or an asymmetric ``K``.
        """
        import scipy.sparse as sp

        n1, n2 = _count(n1, "n1"), _count(n2, "n2")
        if not sp.issparse(K):
            raise MatchingInputError(f"K must be a scipy.sparse matrix, got {type(K).__name__}")
        d = n1 * n2
        if K.shape != (d, d):
            raise MatchingInputError(f"K must have shape ({d}, {d}), got {K.shape}")
        csr = sp.csr_matrix(K, dtype=np.float64, copy=True)
        csr.sum_duplicates()
        csr.sort_indices()
        return Affinity(
            _core.Affinity.from_csr(
                n1,
                n2,
                csr.indptr.astype(np.int64),
                csr.indices.astype(np.int64),
                np.ascontiguousarray(csr.data, dtype=np.float64),
            )
        )

    @staticmethod
    def koopmans_beckmann(
        A1: npt.ArrayLike, A2: npt.ArrayLike, node_aff: npt.ArrayLike | None = None
    ) -> Affinity:
        """``K = A2 (x) A1 + diag(vec N)``: ``vec(X)ᵀ K vec(X) = tr(Xᵀ A1 X A2ᵀ) + <N, X>``.

        ``A1`` (``n1 x n1``) and ``A2`` (``n2 x n2``) are symmetric weighted adjacency
        matrices; ``K`` is applied from them without being formed.

        Example
        -------
        >>> import numpy as np, accord.matching as M
        >>> A = np.array([[0.0, 1.0], [1.0, 0.0]])
        >>> M.Affinity.koopmans_beckmann(A, A).objective([0, 1])
        2.0
        """
        a1 = _float_matrix(A1, "A1", (None, None))
        a2 = _float_matrix(A2, "A2", (None, None))
        node = None
        if node_aff is not None:
            node = _float_matrix(node_aff, "node_aff", (a1.shape[0], a2.shape[0]))
        return Affinity(_core.Affinity.koopmans_beckmann(a1, a2, node))

    @property
    def n1(self) -> int:
        """Nodes of G1."""
        return self._inner.n1

    @property
    def n2(self) -> int:
        """Nodes of G2."""
        return self._inner.n2

    @property
    def kind(self) -> str:
        """Storage form: ``"dense"``, ``"sparse"``, ``"koopmans-beckmann"`` or ``"factorized"``."""
        return self._inner.kind

    @property
    def nnz(self) -> int:
        """Number of non-zero entries of ``K``."""
        return self._inner.nnz()

    def to_dense(self) -> npt.NDArray[np.float64]:
        """``K`` as a dense ``(n1 n2, n1 n2)`` float64 array (at most 2^28 entries)."""
        return self._inner.to_dense()

    def to_scipy(self) -> Any:
        """``K`` as a ``scipy.sparse.csr_matrix``."""
        import scipy.sparse as sp

        indptr, indices, data = self._inner.to_csr()
        d = self.n1 * self.n2
        return sp.csr_matrix((data, indices, indptr), shape=(d, d))

    def matvec(self, x: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """``K x`` for a vector of length ``n1 n2``."""
        v = np.ascontiguousarray(np.asarray(x, dtype=np.float64).reshape(-1))
        return self._inner.matvec(v)

    def objective(self, assignment: npt.ArrayLike) -> float:
        """``vec(X)ᵀ K vec(X)`` of an assignment (``(n1,)`` ints: node of G2, or -1).

        Raises
        ------
        MatchingInputError
            For a wrong length or a node of G2 out of range or used twice.
        """
        a = np.asarray(assignment)
        if a.ndim != 1 or not np.issubdtype(a.dtype, np.integer):
            raise MatchingInputError(f"assignment must be a 1-D int array, got {a.dtype} {a.shape}")
        return self._inner.objective(np.ascontiguousarray(a, dtype=np.int64))

    def padded(self, p1: int, p2: int) -> Affinity:
        """The same ``K`` with dummy nodes (zero affinity) up to ``p1`` and ``p2`` nodes."""
        return Affinity(self._inner.padded(_count(p1, "p1"), _count(p2, "p2")))

    @property
    def core(self) -> _core.Affinity:
        """The compiled object (for :func:`accord.matching.solve`)."""
        return self._inner

    def __repr__(self) -> str:
        return f"Affinity(n1={self.n1}, n2={self.n2}, kind={self.kind!r})"


def _graph(g: object, what: str) -> tuple[int, npt.NDArray[np.int64]]:
    if isinstance(g, Graph):
        return g.n, core_graph(g).edges()
    if isinstance(g, tuple) and len(g) == 2:
        n = _count(g[0], f"{what}[0] (node count)")
        e = np.asarray(g[1])
        if e.size == 0:
            return n, np.empty((0, 2), dtype=np.int64)
        if e.ndim != 2 or e.shape[1] != 2 or not np.issubdtype(e.dtype, np.integer):
            raise MatchingInputError(f"{what} edges must be an (m, 2) int array, got {e.shape}")
        return n, np.ascontiguousarray(e, dtype=np.int64)
    raise MatchingInputError(
        f"{what} must be an accord.Graph or (n, edges), got {type(g).__name__}"
    )


def affinity(
    g1: GraphLike,
    g2: GraphLike,
    *,
    node_aff: npt.ArrayLike | None = None,
    edge_aff: npt.ArrayLike | None = None,
    directed: bool = False,
    sparse: bool = True,
    factorized: bool = False,
) -> Affinity:
    """The Lawler affinity ``K`` of two attributed graphs.

    Parameters
    ----------
    g1, g2 : accord.Graph or (n, edges)
        The graphs. For an :class:`accord.Graph` the edge order is ``g.edges()`` (sorted,
        ``u < v``); for ``(n, edges)`` it is the given ``(m, 2)`` array's.
    node_aff : array_like, shape (n1, n2), optional
        Affinity of node ``i`` of G1 with node ``a`` of G2 (the diagonal of ``K``).
        Default: none (zero diagonal).
    edge_aff : array_like, shape (m1, m2), optional
        Affinity of edge ``e`` of G1 with edge ``f`` of G2. Default: 1 for every pair.
    directed : bool, default False
        Undirected edges ``{i, j}``, ``{a, b}`` support both ``(i→a, j→b)`` and
        ``(i→b, j→a)``; directed ones only the orientation-preserving pair.
    sparse : bool, default True
        Store ``K`` in CSR form (only pairs of edges contribute off the diagonal), or dense.
    factorized : bool, default False
        Keep the graphs and affinities instead of ``K`` (FGM's factorisation, the form
        ``method="fgm-u"``/``"fgm-d"`` needs; ``O(n1 n2 + m1 m2)`` memory). Overrides
        ``sparse``.

    Returns
    -------
    Affinity

    Raises
    ------
    MatchingInputError
        For bad edges (out of range, self-loops, repeats) or affinities of the wrong shape or
        with NaN/inf.

    Example
    -------
    >>> import accord, accord.matching as M
    >>> g = accord.Graph(3, [[0, 1], [1, 2]])
    >>> K = M.affinity(g, g)
    >>> K.nnz, K.objective([0, 1, 2])
    (16, 4.0)
    """
    n1, e1 = _graph(g1, "g1")
    n2, e2 = _graph(g2, "g2")
    node = None if node_aff is None else _float_matrix(node_aff, "node_aff", (n1, n2))
    edge = None
    if edge_aff is not None:
        edge = _float_matrix(edge_aff, "edge_aff", (len(e1), len(e2)))
    if factorized:
        return Affinity(_core.Affinity.factorized(n1, e1, n2, e2, node, edge, bool(directed)))
    return Affinity(
        _core.Affinity.from_edges(n1, e1, n2, e2, node, edge, bool(directed), bool(sparse))
    )


def delaunay_affinity(
    P1: npt.ArrayLike, P2: npt.ArrayLike, sigma: float = 2500.0, *, factorized: bool = False
) -> Affinity:
    """The CMU House/Hotel setting of FGM: Delaunay graphs of two 2-D point sets.

    Edge weights are Euclidean lengths, and the affinity of edges of lengths ``d1`` and
    ``d2`` is ``exp(-(d1 - d2)^2 / sigma)``; there is no node affinity. ``sigma`` is the
    scale σ² itself (2500 pixels² in FGM and in Krahn et al. 2021), not its square root.

    Parameters
    ----------
    P1, P2 : array_like, shape (n1, 2) and (n2, 2)
        The points (collinear sets are joined along their line).
    sigma : float, default 2500.0
        σ² in pixels².
    factorized : bool, default False
        Return the same ``K`` as its factors (the two Delaunay graphs and the ``m1 x m2``
        edge affinity), the form FGM needs, instead of CSR.

    Returns
    -------
    Affinity
        ``K`` of side ``n1 n2``, sparse (or factorized).

    Raises
    ------
    MatchingInputError
        For arrays that are not ``(n, 2)`` or hold NaN/inf.
    SolverSettingError
        For a ``sigma`` that is not positive and finite.

    Example
    -------
    >>> import numpy as np, accord.matching as M
    >>> P = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]])
    >>> M.delaunay_affinity(P, P[::-1]).nnz
    36
    """
    if isinstance(sigma, (bool, np.bool_)) or not isinstance(sigma, numbers.Real):
        from ..errors import SolverSettingError

        raise SolverSettingError(f"sigma must be a number, got {type(sigma).__name__}")
    p1, p2 = _points(P1, "P1"), _points(P2, "P2")
    if factorized:
        return Affinity(_core.Affinity.delaunay_factorized(p1, p2, float(sigma)))
    return Affinity(_core.Affinity.delaunay(p1, p2, float(sigma)))


def delaunay_edges(P: npt.ArrayLike) -> npt.NDArray[np.int64]:
    """The Delaunay edges of ``(n, 2)`` points as an ``(m, 2)`` int64 array (``u < v``, sorted).

    Example
    -------
    >>> import numpy as np, accord.matching as M
    >>> M.delaunay_edges(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])).tolist()
    [[0, 1], [0, 2], [1, 2]]
    """
    return _core.delaunay_edges(_points(P, "P"))
