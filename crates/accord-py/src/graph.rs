//! `accord._core.Graph`: a frozen wrapper of `accord_core::graph::Graph`.
use crate::convert::{vertex, vertex_count, vertex_list};
use crate::errors::{graph_error, invalid_graph, raise};
use accord_core::graph::{Graph, GraphError};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// An undirected simple graph (immutable). Built by the constructors of `accord.Graph`.
#[pyclass(name = "Graph", module = "accord._core", frozen, eq)]
#[derive(PartialEq)]
pub struct PyGraph {
    pub inner: Graph,
}

impl PyGraph {
    pub fn new(inner: Graph) -> PyGraph {
        PyGraph { inner }
    }
}

#[pymethods]
impl PyGraph {
    /// Graph on `n` vertices from an `(m, 2)` int64 array of 0-based edges.
    #[staticmethod]
    fn from_edges(py: Python<'_>, n: i64, edges: PyReadonlyArray2<'_, i64>) -> PyResult<PyGraph> {
        let n = vertex_count(py, n)?;
        let shape = edges.shape();
        if shape[1] != 2 {
            return Err(invalid_graph(
                py,
                format!(
                    "edges must have shape (m, 2), got ({}, {})",
                    shape[0], shape[1]
                ),
            ));
        }
        let a = edges.as_array();
        let mut pairs = Vec::with_capacity(shape[0]);
        for (index, row) in a.outer_iter().enumerate() {
            let (u, v) = (row[0], row[1]);
            if u < 0 || v < 0 || u as u64 >= n as u64 || v as u64 >= n as u64 {
                return Err(graph_error(
                    py,
                    GraphError::VertexOutOfRange { index, u, v, n },
                ));
            }
            pairs.push((u as u32, v as u32));
        }
        let g = py
            .detach(|| Graph::from_edges(n, pairs))
            .map_err(|e| graph_error(py, e))?;
        Ok(PyGraph::new(g))
    }

    /// Graph from a square `(n, n)` bool adjacency matrix (diagonal ignored).
    #[staticmethod]
    fn from_dense(py: Python<'_>, adj: PyReadonlyArray2<'_, bool>) -> PyResult<PyGraph> {
        let shape = adj.shape();
        if shape[0] != shape[1] {
            return Err(invalid_graph(
                py,
                format!(
                    "the adjacency matrix must be square, got shape ({}, {})",
                    shape[0], shape[1]
                ),
            ));
        }
        let n = shape[0];
        let flat: Vec<bool> = adj.as_array().iter().copied().collect();
        let g = py
            .detach(|| Graph::from_dense(n, &flat))
            .map_err(|e| graph_error(py, e))?;
        Ok(PyGraph::new(g))
    }

    /// Number of vertices.
    #[getter]
    fn n(&self) -> usize {
        self.inner.n()
    }

    /// Number of edges.
    #[getter]
    fn m(&self) -> usize {
        self.inner.m()
    }

    /// Edge density 2m / (n (n - 1)).
    #[getter]
    fn density(&self) -> f64 {
        self.inner.density()
    }

    /// Degrees as an `(n,)` int64 array.
    fn degrees<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let g = &self.inner;
        let d: Vec<i64> = (0..g.n() as u32).map(|v| g.degree(v) as i64).collect();
        PyArray1::from_vec(py, d)
    }

    /// Sorted neighbours of `v` as an int64 array.
    fn neighbors<'py>(&self, py: Python<'py>, v: i64) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let v = vertex(py, &self.inner, v, "vertex")?;
        let nb: Vec<i64> = self.inner.neighbors(v).iter().map(|&w| w as i64).collect();
        Ok(PyArray1::from_vec(py, nb))
    }

    /// Whether `{u, v}` is an edge.
    fn has_edge(&self, py: Python<'_>, u: i64, v: i64) -> PyResult<bool> {
        let u = vertex(py, &self.inner, u, "vertex")?;
        let v = vertex(py, &self.inner, v, "vertex")?;
        Ok(self.inner.has_edge(u, v))
    }

    /// Every edge once, as an `(m, 2)` int64 array with `u < v`, sorted.
    fn edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let flat: Vec<i64> = self
            .inner
            .edges()
            .flat_map(|(u, v)| [u as i64, v as i64])
            .collect();
        let m = flat.len() / 2;
        let arr = Array2::from_shape_vec((m, 2), flat)
            .map_err(|e| raise(py, "InternalError", format!("edge array: {e}")))?;
        Ok(PyArray2::from_owned_array(py, arr))
    }

    /// The CSR arrays `(indptr, indices)` as int64 arrays.
    fn csr<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<i64>>) {
        let (offsets, adj) = self.inner.csr();
        let indptr: Vec<i64> = offsets.iter().map(|&o| o as i64).collect();
        let indices: Vec<i64> = adj.iter().map(|&w| w as i64).collect();
        (
            PyArray1::from_vec(py, indptr),
            PyArray1::from_vec(py, indices),
        )
    }

    /// Subgraph induced by distinct `vertices`, relabelled in the given order.
    fn induced_subgraph(
        &self,
        py: Python<'_>,
        vertices: PyReadonlyArray1<'_, i64>,
    ) -> PyResult<PyGraph> {
        let list = vertex_list(py, &self.inner, &vertices)?;
        let g = py
            .detach(|| self.inner.induced_subgraph(&list))
            .map_err(|e| graph_error(py, e))?;
        Ok(PyGraph::new(g))
    }

    fn __repr__(&self) -> String {
        format!("Graph(n={}, m={})", self.inner.n(), self.inner.m())
    }
}
