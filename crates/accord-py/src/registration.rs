//! Binding of `accord_core::registration`: the robust solve of `accord.register` and
//! `accord.register_correspondences` (graph, clique, transform, refit), as one core call.
use crate::args::{index_pairs, matrix, points3};
use crate::clique::{clique_dict, solver_config};
use crate::consistency::consistency_error;
use crate::errors::{clique_error, raise};
use crate::features::feature_error;
use crate::geometry::{geometry_error, icp_dict, points_out, rigid_in, rigid_out};
use crate::interrupt::run_watched;
use crate::pointcloud::pointcloud_error;
use accord_core::monitor::Monitor;
use accord_core::registration::{self, RegisterSettings, RegistrationError, SolveSettings, Solved};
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

/// The arguments of the robust solve, as Python gives them.
struct SolveArgs<'a, 'py> {
    noise_bound: f64,
    min_distance: f64,
    solver: &'a str,
    settings: &'a Bound<'py, PyDict>,
    time_limit: Option<f64>,
    refine: bool,
}

impl SolveArgs<'_, '_> {
    /// The core's settings (`threads` checked with the error class `class`).
    fn settings(
        &self,
        py: Python<'_>,
        threads: Option<&Bound<'_, PyAny>>,
        class: &str,
    ) -> PyResult<SolveSettings> {
        Ok(SolveSettings {
            noise_bound: self.noise_bound,
            min_distance: self.min_distance,
            solver: solver_config(py, self.solver, self.settings)?,
            time_limit: crate::args::time_limit(py, self.time_limit, "SolverSettingError")?,
            refine: self.refine,
            max_refit_rounds: SolveSettings::new(self.noise_bound).max_refit_rounds,
            threads: crate::args::threads(py, threads, class)?,
        })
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
    let settings = SolveArgs {
        noise_bound,
        min_distance,
        solver,
        settings,
        time_limit,
        refine,
    }
    .settings(py, threads.as_ref(), "ConsistencyError")?;
    let progress = progress.filter(|p| !p.is_none());
    let monitor = Monitor::new();
    let solved = run_watched(py, &monitor, progress.as_ref(), || {
        registration::solve_correspondences(&p, &q, endpoints.as_deref(), &settings, &monitor)
    })?
    .map_err(|e| registration_error(py, e))?;
    crate::interrupt::settle(py)?;
    solved_dict(py, &solved)
}

/// A `Solved` as the dict `solve_correspondences` returns.
fn solved_dict<'py>(py: Python<'py>, solved: &Solved) -> PyResult<Bound<'py, PyDict>> {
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
    out.set_item("clique", clique_dict(py, &solved.clique)?)?;
    Ok(out)
}

/// The registration of two clouds (GIL released; Ctrl-C stops it): `accord.register` without
/// reading, the automatic voxel and the accept/reject test, which Python adds. Returns a dict:
/// `T` (after ICP when it ran), `solve` (the dict of `solve_correspondences`, whose `T` is the
/// transform before ICP), `downsampled` (points after the voxel grid), `source_points`,
/// `target_points` (those with a normal), `correspondences`, `icp` (None or the fields of
/// `accord.IcpResult`) and `seconds` of every stage.
#[pyfunction]
#[pyo3(signature = (source, target, voxel, noise_bound, k, mutual, ratio, normal_neighbors, feature_neighbors, viewpoints, min_distance, solver, settings, time_limit, refine, icp, threads, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn register_clouds<'py>(
    py: Python<'py>,
    source: PyReadonlyArray2<'py, f64>,
    target: PyReadonlyArray2<'py, f64>,
    voxel: f64,
    noise_bound: f64,
    k: usize,
    mutual: bool,
    ratio: Option<f64>,
    normal_neighbors: usize,
    feature_neighbors: usize,
    viewpoints: (Option<[f64; 3]>, Option<[f64; 3]>),
    min_distance: f64,
    solver: &str,
    settings: &Bound<'py, PyDict>,
    time_limit: Option<f64>,
    refine: bool,
    icp: bool,
    threads: Option<Bound<'py, PyAny>>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = points3(py, &source, "source", "RegistrationError")?;
    let q = points3(py, &target, "target", "RegistrationError")?;
    let settings = RegisterSettings {
        voxel,
        noise_bound: Some(noise_bound),
        normal_neighbors,
        feature_neighbors,
        k,
        mutual,
        ratio,
        viewpoints,
        icp,
        solve: SolveArgs {
            noise_bound,
            min_distance,
            solver,
            settings,
            time_limit,
            refine,
        }
        .settings(py, threads.as_ref(), "FeatureError")?,
    };
    let progress = progress.filter(|p| !p.is_none());
    let monitor = Monitor::new();
    let r = run_watched(py, &monitor, progress.as_ref(), || {
        registration::register(&p, &q, &settings, &monitor)
    })?
    .map_err(|e| registration_error(py, e))?;
    crate::interrupt::settle(py)?;
    let out = PyDict::new(py);
    out.set_item("T", rigid_out(py, &r.transform))?;
    out.set_item("solve", solved_dict(py, &r.solved)?)?;
    out.set_item("downsampled", r.downsampled)?;
    out.set_item("source_points", points_out(py, r.source_points)?)?;
    out.set_item("target_points", points_out(py, r.target_points)?)?;
    out.set_item("target_normals", points_out(py, r.target_normals)?)?;
    let flat: Vec<i64> = r
        .correspondences
        .iter()
        .flat_map(|&(s, t)| [i64::from(s), i64::from(t)])
        .collect();
    out.set_item(
        "correspondences",
        matrix(py, r.correspondences.len(), 2, flat, "correspondences")?,
    )?;
    match &r.icp {
        None => out.set_item("icp", py.None())?,
        Some(i) => out.set_item("icp", icp_dict(py, i)?)?,
    }
    let t = &r.seconds;
    let seconds = PyDict::new(py);
    for (name, value) in [
        ("downsample", t.downsample),
        ("normals", t.normals),
        ("features", t.features),
        ("matching", t.matching),
        ("graph", t.graph),
        ("clique", t.clique),
        ("estimate", t.estimate),
        ("icp", t.icp),
    ] {
        seconds.set_item(name, value)?;
    }
    out.set_item("seconds", seconds)?;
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
    m.add_function(wrap_pyfunction!(consensus_refit, m)?)?;
    m.add_function(wrap_pyfunction!(register_clouds, m)?)
}
