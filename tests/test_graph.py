from __future__ import annotations

import pickle

import numpy as np
import pytest
import scipy.sparse as sp

import accord
from conftest import random_graph


def test_from_edges_merges_duplicates_and_drops_loops() -> None:
    g = accord.Graph.from_edges(5, [[3, 1], [1, 3], [0, 4], [4, 4], [1, 0]])
    assert (g.n, g.m, len(g)) == (5, 3, 5)
    assert g.edges().tolist() == [[0, 1], [0, 4], [1, 3]]
    assert g.edges().dtype == np.int64
    assert g.neighbors(1).tolist() == [0, 3]
    assert g.degrees().tolist() == [2, 2, 0, 1, 1]
    assert g.has_edge(3, 1) and g.has_edge(1, 3) and not g.has_edge(2, 3)
    assert g.density == pytest.approx(3 / 10)
    assert repr(g) == "Graph(n=5, m=3)"


@pytest.mark.parametrize("dtype", [np.int8, np.uint16, np.int32, np.int64, np.uint64])
def test_from_edges_accepts_any_integer_dtype(dtype: type) -> None:
    g = accord.Graph.from_edges(3, np.array([[0, 1], [2, 1]], dtype=dtype))
    assert g.edges().tolist() == [[0, 1], [1, 2]]


def test_empty_inputs() -> None:
    assert accord.Graph.from_edges(0, []).n == 0
    assert accord.Graph.from_edges(4, np.empty((0, 2), dtype=np.int32)).m == 0
    assert accord.Graph(3).edges().shape == (0, 2)
    assert accord.Graph.from_dense(np.zeros((0, 0))).n == 0
    assert accord.Graph(0).density == 0.0


@pytest.mark.parametrize(
    ("n", "edges", "match"),
    [
        (3, [[0, -1]], r"edge 0 \(0, -1\) names a vertex outside 0..3"),
        (3, [[0, 1], [1, 3]], r"edge 1 \(1, 3\)"),
        (3, [[0.0, 1.0]], "must be integers, got dtype float64"),
        (3, [[True, False]], "must be integers, got dtype bool"),
        (3, [["a", "b"]], "must be integers"),
        (3, [[0, 1, 2]], r"shape \(m, 2\), got \(1, 3\)"),
        (3, [0, 1], r"shape \(m, 2\), got \(2,\)"),
        (3, [[0, 1], [2]], "not a rectangular array"),
        (-1, [], "non-negative, got -1"),
        (2.5, [], "must be an integer, got float"),
        (2**40, [], "exceed the limit"),
        (3, np.array([[0, 2**63]], dtype=np.uint64), "too large"),
    ],
)
def test_from_edges_rejects_bad_input(n: object, edges: object, match: str) -> None:
    with pytest.raises(accord.InvalidGraphError, match=match) as info:
        accord.Graph.from_edges(n, edges)  # type: ignore[arg-type]
    assert isinstance(info.value, ValueError) and isinstance(info.value, accord.AccordError)


def test_from_dense() -> None:
    a = np.array([[0, 1, 1, 0], [0, 0, 1, 0], [0, 0, 1, 1], [0, 0, 0, 0]])
    g = accord.Graph.from_dense(a)
    assert g.edges().tolist() == [[0, 1], [0, 2], [1, 2], [2, 3]]
    assert accord.Graph.from_dense(a.astype(bool)) == g
    assert accord.Graph.from_dense(a.astype(float).T) == g
    # a non-contiguous view
    big = np.zeros((8, 8), dtype=bool)
    big[::2, ::2] = a.astype(bool)
    assert accord.Graph.from_dense(big[::2, ::2]) == g


@pytest.mark.parametrize(
    ("adj", "match"),
    [
        (np.zeros((2, 3)), r"square \(n, n\) matrix, got shape \(2, 3\)"),
        (np.zeros(4), "square"),
        (np.array([[0, 2], [2, 0]]), r"only 0 and 1, got 2 at \(0, 1\)"),
        (np.array([[0, np.nan], [1, 0]]), r"NaN at \(0, 1\)"),
        (np.array([["a", "b"], ["c", "d"]]), "dtype <U1"),
    ],
)
def test_from_dense_rejects_bad_input(adj: object, match: str) -> None:
    with pytest.raises(accord.InvalidGraphError, match=match):
        accord.Graph.from_dense(adj)  # type: ignore[arg-type]


def test_scipy_round_trip() -> None:
    g = random_graph(30, 0.3, seed=1)
    a = g.to_scipy()
    assert a.shape == (30, 30) and a.nnz == 2 * g.m
    assert (a != a.T).nnz == 0
    assert accord.Graph.from_scipy(a) == g
    for fmt in ("csr", "csc", "coo", "lil", "dok"):
        assert accord.Graph.from_scipy(sp.csr_matrix(a).asformat(fmt)) == g


def test_from_scipy_values_and_errors() -> None:
    m = sp.coo_array(([2.5, 0.0, 1.0, 3.0], ([0, 1, 2, 3], [1, 2, 2, 0])), shape=(4, 4))
    # any stored non-zero is an edge; explicit zeros and the diagonal are ignored
    assert accord.Graph.from_scipy(m).edges().tolist() == [[0, 1], [0, 3]]
    with pytest.raises(accord.InvalidGraphError, match="square"):
        accord.Graph.from_scipy(sp.csr_array((2, 3)))
    with pytest.raises(accord.InvalidGraphError, match="NaN"):
        accord.Graph.from_scipy(sp.coo_array(([np.nan], ([0], [1])), shape=(2, 2)))
    with pytest.raises(accord.InvalidGraphError, match=r"scipy\.sparse"):
        accord.Graph.from_scipy(np.eye(2))


def test_vertex_arguments_are_checked() -> None:
    g = accord.Graph(3, [[0, 1]])
    for bad in (-1, 3, 2**70):
        with pytest.raises(accord.InvalidGraphError, match="out of range"):
            g.neighbors(bad)
        with pytest.raises(accord.InvalidGraphError, match="out of range"):
            g.has_edge(0, bad)
    with pytest.raises(accord.InvalidGraphError, match="must be an integer"):
        g.neighbors(1.0)  # type: ignore[arg-type]
    assert g.neighbors(np.int32(0)).tolist() == [1]


def test_induced_subgraph() -> None:
    g = accord.Graph(4, [[0, 1], [1, 2], [2, 3], [0, 2]])
    s = g.induced_subgraph([3, 2, 0])
    assert s.edges().tolist() == [[0, 1], [1, 2]]
    assert g.induced_subgraph([]).n == 0
    with pytest.raises(accord.InvalidGraphError, match="repeated"):
        g.induced_subgraph([1, 1])
    with pytest.raises(accord.InvalidGraphError, match="out of range"):
        g.induced_subgraph([0, 4])
    with pytest.raises(accord.InvalidGraphError, match="out of range"):
        g.induced_subgraph([-1])


def test_equality_and_pickle() -> None:
    g = random_graph(20, 0.5, seed=2)
    h = accord.Graph.from_edges(20, g.edges()[:, ::-1])
    assert g == h and not (g != h)
    assert g != accord.Graph(20)
    assert g != "graph"
    assert pickle.loads(pickle.dumps(g)) == g
    with pytest.raises(TypeError):
        hash(g)


def test_api_functions_want_a_graph() -> None:
    with pytest.raises(TypeError, match=r"expected an accord\.Graph"):
        accord.core_numbers([[0, 1]])  # type: ignore[arg-type]
