//! Binding of `accord_core::consistency`: the consistency-graph builders and candidates.
use crate::args::{index_pairs, matrix, points3};
use crate::errors::raise;
use crate::graph::PyGraph;
use accord_core::consistency::{
    all_to_all as core_all_to_all, build_graph, BuildSettings, ConsistencyError, ConsistencyGraph,
    DistanceSettings, Distinct, Invariant, PairwiseDistance, PointNormal, PointNormalSettings,
    Weighting,
};
use numpy::{PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

/// `ConsistencyError` -> `accord.ConsistencyError`, or `InternalError` for a thread failure.
pub fn consistency_error(py: Python<'_>, e: ConsistencyError) -> PyErr {
    let class = match e {
        ConsistencyError::ThreadPool { .. } => "InternalError",
        _ => "ConsistencyError",
    };
    raise(py, class, e.to_string())
}

type RawGraph<'py> = (PyGraph, Option<Bound<'py, PyArray1<f64>>>, f64, f64);

fn build<'py, I: Invariant>(
    py: Python<'py>,
    inv: I,
    endpoints: Option<Vec<(u32, u32)>>,
    weighted: bool,
    threads: Option<usize>,
) -> PyResult<RawGraph<'py>> {
    let settings = BuildSettings {
        threads,
        weighted,
        ..Default::default()
    };
    let result: Result<ConsistencyGraph, ConsistencyError> = match endpoints {
        None => py.detach(|| build_graph(&inv, &settings)),
        Some(e) => {
            let (s, t): (Vec<u32>, Vec<u32>) = e.into_iter().unzip();
            let d = Distinct::new(inv, s, t).map_err(|e| consistency_error(py, e))?;
            py.detach(|| build_graph(&d, &settings))
        }
    };
    let cg = result.map_err(|e| consistency_error(py, e))?;
    let weights = cg.weights.map(|w| PyArray1::from_vec(py, w));
    Ok((
        PyGraph::new(cg.graph),
        weights,
        cg.seconds_pairs,
        cg.seconds_graph,
    ))
}

/// Pairwise-distance consistency graph: `(graph, weights or None, sweep s, csr s)`.
#[pyfunction]
#[pyo3(signature = (src, dst, epsilon, min_distance, sigma, endpoints, threads))]
#[allow(clippy::too_many_arguments)]
pub fn distance_graph<'py>(
    py: Python<'py>,
    src: PyReadonlyArray2<'py, f64>,
    dst: PyReadonlyArray2<'py, f64>,
    epsilon: f64,
    min_distance: f64,
    sigma: Option<f64>,
    endpoints: Option<PyReadonlyArray2<'py, i64>>,
    threads: Option<usize>,
) -> PyResult<RawGraph<'py>> {
    let p = points3(py, &src, "src_pts", "ConsistencyError")?;
    let q = points3(py, &dst, "dst_pts", "ConsistencyError")?;
    let endpoints = endpoints
        .map(|e| index_pairs(py, &e, "endpoints", "ConsistencyError"))
        .transpose()?;
    let settings = DistanceSettings {
        epsilon,
        min_distance,
        weighting: sigma.map_or(Weighting::Binary, |sigma| Weighting::Gaussian { sigma }),
    };
    let inv = PairwiseDistance::new(&p, &q, &settings).map_err(|e| consistency_error(py, e))?;
    build(py, inv, endpoints, sigma.is_some(), threads)
}

/// Point + normal consistency graph: `(graph, weights or None, sweep s, csr s)`.
#[pyfunction]
#[pyo3(signature = (src, src_normals, dst, dst_normals, epsilon, max_angle, min_distance, oriented, sigmas, endpoints, threads))]
#[allow(clippy::too_many_arguments)]
pub fn point_normal_graph<'py>(
    py: Python<'py>,
    src: PyReadonlyArray2<'py, f64>,
    src_normals: PyReadonlyArray2<'py, f64>,
    dst: PyReadonlyArray2<'py, f64>,
    dst_normals: PyReadonlyArray2<'py, f64>,
    epsilon: f64,
    max_angle: f64,
    min_distance: f64,
    oriented: bool,
    sigmas: Option<(f64, f64)>,
    endpoints: Option<PyReadonlyArray2<'py, i64>>,
    threads: Option<usize>,
) -> PyResult<RawGraph<'py>> {
    let p = points3(py, &src, "src_pts", "ConsistencyError")?;
    let n = points3(py, &src_normals, "src_normals", "ConsistencyError")?;
    let q = points3(py, &dst, "dst_pts", "ConsistencyError")?;
    let m = points3(py, &dst_normals, "dst_normals", "ConsistencyError")?;
    let endpoints = endpoints
        .map(|e| index_pairs(py, &e, "endpoints", "ConsistencyError"))
        .transpose()?;
    let settings = PointNormalSettings {
        epsilon,
        max_angle,
        min_distance,
        oriented,
        sigmas,
    };
    let inv = PointNormal::new(&p, &n, &q, &m, &settings).map_err(|e| consistency_error(py, e))?;
    build(py, inv, endpoints, sigmas.is_some(), threads)
}

/// Every `(s, t)` pair, source-major, as an `(n_src * n_dst, 2)` int64 array.
#[pyfunction]
pub fn all_to_all<'py>(
    py: Python<'py>,
    n_src: usize,
    n_dst: usize,
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let pairs = core_all_to_all(n_src, n_dst).map_err(|e| consistency_error(py, e))?;
    let flat: Vec<i64> = pairs
        .iter()
        .flat_map(|&(s, t)| [s as i64, t as i64])
        .collect();
    matrix(py, pairs.len(), 2, flat, "pair array")
}

/// Adds this module's functions to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(distance_graph, m)?)?;
    m.add_function(wrap_pyfunction!(point_normal_graph, m)?)?;
    m.add_function(wrap_pyfunction!(all_to_all, m)?)
}
