//! Binding of `accord_core::registration`: the robust solve of `accord.register` and
//! `accord.register_correspondences` (graph, clique, transform, refit), as one core call.
use crate::args::{index_pairs, points3};
use crate::clique::solver_config;
use crate::consistency::consistency_error;
use crate::errors::{clique_error, raise};
use crate::features::feature_error;
use crate::geometry::{geometry_error, rigid_in, rigid_out};
use crate::interrupt::run_watched;
use crate::pointcloud::pointcloud_error;
use accord_core::monitor::Monitor;
use accord_core::registration::{self, RegistrationError, SolveSettings};
use numpy::{PyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `RegistrationError` -> the Python class of its cause (`RegistrationError` for too few or
/// degenerate consistent associations).
fn registration_error(py: Python<'_>, e: RegistrationError) -> PyErr {
    match e {
        RegistrationError::Consistency(e) => consistency_error(py, e),
        RegistrationError::Clique(e) => clique_error(py, e),
        RegistrationError::Geometry(e) => geometry_error(py, e),
        RegistrationError::Features(e) => feature_error(py, e),
        RegistrationError::PointCloud(e) => pointcloud_error(py, e),
        RegistrationError::Stopped => raise(py, "InternalError", e.to_string()),
        e => raise(py, "RegistrationError", e.to_string()),
    }
}

/// The robust solve of the associations `src[i] <-> dst[i]` (GIL released; Ctrl-C stops it;
/// `progress(fraction)` while the graph is built). Returns a dict: `T` (4x4), `inliers`,
/// `refit_rounds`, `refit_converged`, `graph_edges`, `seconds` (graph, clique, estimate) and
/// `clique` (the fields of `accord.CliqueResult`, its vertices as a list).
#[pyfunction]
#[pyo3(signature = (src, dst, endpoints, noise_bound, min_distance, solver, settings, time_limit, refine, threads, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn solve_correspondences<'py>(
    py: Python<'py>,
    src: PyReadonlyArray2<'py, f64>,
    dst: PyReadonlyArray2<'py, f64>,
    endpoints: Option<PyReadonlyArray2<'py, i64>>,
    noise_bound: f64,
    min_distance: f64,
    solver: &str,
    settings: &Bound<'py, PyDict>,
    time_limit: Option<f64>,
    refine: bool,
    threads: Option<Bound<'py, PyAny>>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = points3(py, &src, "src_pts", "RegistrationError")?;
    let q = points3(py, &dst, "dst_pts", "RegistrationError")?;
    let endpoints = endpoints
        .map(|e| index_pairs(py, &e, "endpoints", "ConsistencyError"))
        .transpose()?;
    let settings = SolveSettings {
        noise_bound,
        min_distance,
        solver: solver_config(py, solver, settings)?,
        time_limit: crate::args::time_limit(py, time_limit, "SolverSettingError")?,
        refine,
        max_refit_rounds: SolveSettings::new(noise_bound).max_refit_rounds,
        threads: crate::args::threads(py, threads.as_ref(), "ConsistencyError")?,
    };
    let progress = progress.filter(|p| !p.is_none());
    let monitor = Monitor::new();
    let solved = run_watched(py, &monitor, progress.as_ref(), || {
        registration::solve_correspondences(&p, &q, endpoints.as_deref(), &settings, &monitor)
    })?
    .map_err(|e| registration_error(py, e))?;
    crate::interrupt::settle(py)?;
    let out = PyDict::new(py);
    out.set_item("T", rigid_out(py, &solved.transform))?;
    out.set_item("inliers", indices(py, &solved.inliers))?;
    out.set_item("refit_rounds", solved.refit_rounds)?;
    out.set_item("refit_converged", solved.refit_converged)?;
    out.set_item("graph_edges", solved.graph_edges)?;
    let seconds = PyDict::new(py);
    seconds.set_item("graph", solved.seconds.graph)?;
    seconds.set_item("clique", solved.seconds.clique)?;
    seconds.set_item("estimate", solved.seconds.estimate)?;
    out.set_item("seconds", seconds)?;
    let c = &solved.clique;
    let clique = PyDict::new(py);
    clique.set_item("solver", c.solver.name())?;
    clique.set_item("size", c.vertices.len())?;
    let vertices: Vec<i64> = c.vertices.iter().map(|&v| i64::from(v)).collect();
    clique.set_item("vertices", vertices)?;
    clique.set_item("optimal", c.optimal)?;
    clique.set_item("upper_bound", c.upper_bound)?;
    clique.set_item("seconds", c.seconds)?;
    clique.set_item("nodes", c.stats.nodes)?;
    clique.set_item("timed_out", c.stats.timed_out)?;
    out.set_item("clique", clique)?;
    Ok(out)
}

/// The consensus refit from `t0` (4x4): a dict of `T`, `inliers`, `rounds`, `converged`.
#[pyfunction]
#[pyo3(signature = (src, dst, t0, bound, max_rounds))]
pub fn consensus_refit<'py>(
    py: Python<'py>,
    src: PyReadonlyArray2<'py, f64>,
    dst: PyReadonlyArray2<'py, f64>,
    t0: PyReadonlyArray2<'py, f64>,
    bound: f64,
    max_rounds: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let p = points3(py, &src, "src", "RegistrationError")?;
    let q = points3(py, &dst, "dst", "RegistrationError")?;
    if p.len() != q.len() {
        return Err(raise(
            py,
            "RegistrationError",
            format!("src and dst differ in length ({} vs {})", p.len(), q.len()),
        ));
    }
    let t0 = rigid_in(py, &t0, "T0")?;
    let r = py.detach(|| registration::consensus_refit(&p, &q, &t0, bound, max_rounds));
    let out = PyDict::new(py);
    out.set_item("T", rigid_out(py, &r.transform))?;
    out.set_item("inliers", indices(py, &r.inliers))?;
    out.set_item("rounds", r.rounds)?;
    out.set_item("converged", r.converged)?;
    Ok(out)
}

/// Indices as an int64 array.
fn indices<'py>(py: Python<'py>, v: &[u32]) -> Bound<'py, PyArray1<i64>> {
    PyArray1::from_vec(py, v.iter().map(|&i| i64::from(i)).collect())
}

/// Adds this module's functions to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(solve_correspondences, m)?)?;
    m.add_function(wrap_pyfunction!(consensus_refit, m)?)
}
