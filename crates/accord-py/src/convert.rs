//! Conversions of Python/numpy values to the core's types, with range checks.
use crate::errors::{graph_error, invalid_graph};
use accord_core::graph::{Graph, GraphError};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;

/// A vertex count: `0 <= n <= MAX_VERTICES`.
pub fn vertex_count(py: Python<'_>, n: i64) -> PyResult<usize> {
    if n < 0 {
        return Err(invalid_graph(
            py,
            format!("the vertex count must be non-negative, got {n}"),
        ));
    }
    usize::try_from(n).map_err(|_| {
        graph_error(
            py,
            GraphError::TooManyVertices {
                n: usize::MAX,
                max: accord_core::graph::MAX_VERTICES,
            },
        )
    })
}

/// One vertex id of `g`, or `InvalidGraphError` naming `what` if it is out of range.
pub fn vertex(py: Python<'_>, g: &Graph, v: i64, what: &str) -> PyResult<u32> {
    if v < 0 || v as u64 >= g.n() as u64 {
        return Err(invalid_graph(
            py,
            format!(
                "{what} {v} is out of range for a graph with {} vertices",
                g.n()
            ),
        ));
    }
    Ok(v as u32)
}

/// A list of distinct vertex ids of `g`.
///
/// # Errors
/// `InvalidGraphError` for an id out of range or repeated.
pub fn vertex_list(
    py: Python<'_>,
    g: &Graph,
    vertices: &PyReadonlyArray1<'_, i64>,
) -> PyResult<Vec<u32>> {
    let n = g.n();
    let mut seen = vec![false; n];
    let mut out = Vec::with_capacity(vertices.len()?);
    for &v in vertices.as_array().iter() {
        let u = vertex(py, g, v, "vertex")?;
        if std::mem::replace(&mut seen[u as usize], true) {
            return Err(graph_error(py, GraphError::BadVertexList { v: u, n }));
        }
        out.push(u);
    }
    Ok(out)
}
