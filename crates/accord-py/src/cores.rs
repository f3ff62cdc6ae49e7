//! Binding of `accord_core::cores`.
use crate::graph::PyGraph;
use accord_core::cores;
use numpy::PyArray1;
use pyo3::prelude::*;

type CoreArrays<'py> = (
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<i64>>,
    u32,
    usize,
);

fn to_i64(v: &[u32]) -> Vec<i64> {
    v.iter().map(|&x| x as i64).collect()
}

/// `(core, order, position, degeneracy, clique_tail)` of `g` (GIL released; O(n + m), so a
/// Ctrl-C raises when it returns).
#[pyfunction]
pub fn core_decomposition<'py>(
    py: Python<'py>,
    g: &Bound<'py, PyGraph>,
) -> PyResult<CoreArrays<'py>> {
    let graph = &g.get().inner;
    let c = py.detach(|| cores::core_decomposition(graph));
    crate::interrupt::settle(py)?;
    Ok((
        PyArray1::from_vec(py, to_i64(&c.core)),
        PyArray1::from_vec(py, to_i64(&c.order)),
        PyArray1::from_vec(py, to_i64(&c.position)),
        c.degeneracy,
        c.clique_tail,
    ))
}

/// `(degeneracy, clique_tail, [(core number, vertices with it), ...])`.
type CoreSummary = (u32, usize, Vec<(u32, usize)>);

/// `(degeneracy, clique_tail, [(core number, vertices with it), ...])` of `g`, without numpy:
/// `accord cores` prints this and starts without importing numpy.
#[pyfunction]
pub fn core_summary(py: Python<'_>, g: &Bound<'_, PyGraph>) -> PyResult<CoreSummary> {
    let graph = &g.get().inner;
    let summary = py.detach(|| {
        let c = cores::core_decomposition(graph);
        let mut counts = vec![0usize; c.degeneracy as usize + 1];
        for &k in &c.core {
            counts[k as usize] += 1;
        }
        let histogram = (0..).zip(counts).filter(|&(_, count)| count > 0).collect();
        (c.degeneracy, c.clique_tail, histogram)
    });
    py.check_signals()?;
    Ok(summary)
}
