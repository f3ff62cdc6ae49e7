//! Binding of `accord_core::consistency`: the consistency-graph builders and candidates.
use crate::args::{index_pairs, matrix, points3};
use crate::errors::raise;
use crate::graph::PyGraph;
use crate::interrupt::run_watched;
use accord_core::consistency::{
    all_to_all as core_all_to_all, build_graph_monitored, BuildSettings, ConsistencyError,
    ConsistencyGraph, DistanceSettings, Distinct, Invariant, PairwiseDistance, PointNormal,
    PointNormalSettings, Weighting,
};
use accord_core::monitor::Monitor;
use numpy::{PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use std::time::Duration;

/// `ConsistencyError` -> `accord.ConsistencyError`, `TimeLimitError` for an expired limit,
/// or `InternalError` for a thread failure (or a stop that nobody requested).
pub fn consistency_error(py: Python<'_>, e: ConsistencyError) -> PyErr {
    let class = match e {
        ConsistencyError::ThreadPool { .. } | ConsistencyError::Stopped => "InternalError",
        ConsistencyError::TimeLimit { .. } => "TimeLimitError",
        _ => "ConsistencyError",
    };
    raise(py, class, e.to_string())
}

type RawGraph<'py> = (PyGraph, Option<Bound<'py, PyArray1<f64>>>, f64, f64);

/// How a build is run: threads, time limit and progress callback, as given from Python.
struct Run<'a, 'py> {
    threads: Option<usize>,
    time_limit: Option<Duration>,
    progress: Option<&'a Bound<'py, PyAny>>,
}

impl<'a, 'py> Run<'a, 'py> {
    fn new(
        py: Python<'py>,
        threads: Option<&Bound<'py, PyAny>>,
        time_limit: Option<f64>,
        progress: Option<&'a Bound<'py, PyAny>>,
    ) -> PyResult<Self> {
        let progress = progress.filter(|p| !p.is_none());
        if let Some(p) = progress {
            if !p.is_callable() {
                return Err(raise(
                    py,
                    "ConsistencyError",
                    format!("progress must be None or a callable, got {}", p.repr()?),
                ));
            }
        }
        Ok(Run {
            threads: crate::args::threads(py, threads, "ConsistencyError")?,
            time_limit: crate::args::time_limit(py, time_limit, "ConsistencyError")?,
            progress,
        })
    }
}

/// Builds on a worker (Ctrl-C and a `progress` exception stop it; see `crate::interrupt`).
fn build<'py, I: Invariant + Sync>(
    py: Python<'py>,
    inv: I,
    endpoints: Option<Vec<(u32, u32)>>,
    weighted: bool,
    run: Run<'_, 'py>,
) -> PyResult<RawGraph<'py>> {
    let settings = BuildSettings {
        threads: run.threads,
        weighted,
        ..Default::default()
    };
    let monitor = Monitor::new();
    let go = |inv: &(dyn Invariant + Sync)| {
        run_watched(py, &monitor, run.progress, || {
            build_graph_monitored(inv, &settings, run.time_limit, &monitor)
        })
    };
    let result: Result<ConsistencyGraph, ConsistencyError> = match endpoints {
        None => go(&inv)?,
        Some(e) => {
            let (s, t): (Vec<u32>, Vec<u32>) = e.into_iter().unzip();
            let d = Distinct::new(inv, s, t).map_err(|e| consistency_error(py, e))?;
            go(&d)?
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
#[pyo3(signature = (src, dst, epsilon, min_distance, sigma, endpoints, threads, time_limit=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn distance_graph<'py>(
    py: Python<'py>,
    src: PyReadonlyArray2<'py, f64>,
    dst: PyReadonlyArray2<'py, f64>,
    epsilon: f64,
    min_distance: f64,
    sigma: Option<f64>,
    endpoints: Option<PyReadonlyArray2<'py, i64>>,
    threads: Option<Bound<'py, PyAny>>,
    time_limit: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<RawGraph<'py>> {
    let run = Run::new(py, threads.as_ref(), time_limit, progress.as_ref())?;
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
    build(py, inv, endpoints, sigma.is_some(), run)
}

/// Point + normal consistency graph: `(graph, weights or None, sweep s, csr s)`.
#[pyfunction]
#[pyo3(signature = (src, src_normals, dst, dst_normals, epsilon, max_angle, min_distance, oriented, sigmas, endpoints, threads, time_limit=None, progress=None))]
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
    threads: Option<Bound<'py, PyAny>>,
    time_limit: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<RawGraph<'py>> {
    let run = Run::new(py, threads.as_ref(), time_limit, progress.as_ref())?;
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
    build(py, inv, endpoints, sigmas.is_some(), run)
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
