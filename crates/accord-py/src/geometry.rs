//! Binding of `accord_core::geometry`: rigid estimation, GNC-TLS and ICP refinement,
//! evaluation against ground truth.
use crate::args::{matrix, points3};
use crate::errors::raise;
use crate::interrupt::run_interruptible;
use accord_core::geometry::{
    self, GeometryError, GncSettings, IcpMethod, IcpResult, IcpSettings, RansacSettings, Rigid,
    SuccessCriteria,
};
use accord_core::monitor::Monitor;
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `GeometryError` -> `GeometryError` (bad input or setting) or `InternalError` (threads).
pub fn geometry_error(py: Python<'_>, e: GeometryError) -> PyErr {
    let class = match e {
        GeometryError::ThreadPool { .. } | GeometryError::Stopped => "InternalError",
        _ => "GeometryError",
    };
    raise(py, class, e.to_string())
}

/// An `(n, 3)` float64 array as points (`GeometryError` for a wrong shape).
pub fn points_in(
    py: Python<'_>,
    a: &PyReadonlyArray2<'_, f64>,
    what: &str,
) -> PyResult<Vec<[f64; 3]>> {
    points3(py, a, what, "GeometryError")
}

/// Points as an `(n, 3)` float64 array.
pub fn points_out(py: Python<'_>, points: Vec<[f64; 3]>) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let n = points.len();
    matrix(
        py,
        n,
        3,
        points.into_iter().flatten().collect(),
        "point array",
    )
}

pub fn rigid_in(py: Python<'_>, a: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Rigid> {
    let shape = a.shape();
    if shape != [4, 4] {
        return Err(raise(
            py,
            "GeometryError",
            format!("{what} must be a (4, 4) matrix, got {shape:?}"),
        ));
    }
    let v = a.as_array();
    let m = [0, 1, 2, 3].map(|i| [0, 1, 2, 3].map(|j| v[(i, j)]));
    Rigid::from_matrix(&m).map_err(|e| raise(py, "GeometryError", format!("{what}: {e}")))
}

pub fn rigid_out<'py>(py: Python<'py>, t: &Rigid) -> Bound<'py, PyArray2<f64>> {
    let m = t.to_matrix();
    let a = Array2::from_shape_fn((4, 4), |(i, j)| m[i][j]);
    PyArray2::from_owned_array(py, a)
}

/// `T_target_source` (4x4) minimising the weighted squared distances (GIL released; Ctrl-C stops it).
#[pyfunction]
#[pyo3(signature = (src, dst, weights))]
pub fn estimate_rigid<'py>(
    py: Python<'py>,
    src: PyReadonlyArray2<'py, f64>,
    dst: PyReadonlyArray2<'py, f64>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (s, d) = (points_in(py, &src, "src")?, points_in(py, &dst, "dst")?);
    let w = weights.as_ref().map(|w| w.as_array().to_vec());
    let t = py
        .detach(|| geometry::estimate_rigid(&s, &d, w.as_deref()))
        .map_err(|e| geometry_error(py, e))?;
    Ok(rigid_out(py, &t))
}

/// `(name, default)` of each GNC setting (the Python defaults are checked against these).
#[pyfunction]
pub fn gnc_defaults() -> Vec<(&'static str, f64)> {
    let s = GncSettings::new(1.0);
    vec![
        ("gnc_factor", s.gnc_factor),
        ("max_iterations", s.max_iterations as f64),
        ("cost_threshold", s.cost_threshold),
        ("warm_start_bound", s.warm_start_bound),
    ]
}

/// `(name, default)` of each ICP setting.
#[pyfunction]
pub fn icp_defaults() -> Vec<(&'static str, f64)> {
    let s = IcpSettings::new(1.0);
    vec![
        ("max_iterations", s.max_iterations as f64),
        ("rotation_tolerance", s.rotation_tolerance),
        ("translation_tolerance", s.translation_tolerance),
    ]
}

/// GNC-TLS: a dict of the fields of `accord.GncResult` (GIL released; Ctrl-C stops it).
#[pyfunction]
#[pyo3(signature = (src, dst, t0, noise_bound, gnc_factor, max_iterations, cost_threshold, warm_start_bound))]
#[allow(clippy::too_many_arguments)]
pub fn refine_gnc<'py>(
    py: Python<'py>,
    src: PyReadonlyArray2<'py, f64>,
    dst: PyReadonlyArray2<'py, f64>,
    t0: Option<PyReadonlyArray2<'py, f64>>,
    noise_bound: f64,
    gnc_factor: f64,
    max_iterations: usize,
    cost_threshold: f64,
    warm_start_bound: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (s, d) = (points_in(py, &src, "src")?, points_in(py, &dst, "dst")?);
    let t0 = t0.as_ref().map(|t| rigid_in(py, t, "T0")).transpose()?;
    let settings = GncSettings {
        noise_bound,
        gnc_factor,
        max_iterations,
        cost_threshold,
        warm_start_bound,
    };
    let monitor = Monitor::new();
    let worker = monitor.clone();
    let r = run_interruptible(py, &monitor, || {
        geometry::refine_gnc_monitored(&s, &d, t0.as_ref(), &settings, &worker)
    })?
    .map_err(|e| geometry_error(py, e))?;
    let inliers: Vec<i64> = r.inliers.iter().map(|&i| i as i64).collect();
    let out = PyDict::new(py);
    out.set_item("T_target_source", rigid_out(py, &r.transform))?;
    out.set_item("inliers", PyArray1::from_vec(py, inliers))?;
    out.set_item("weights", PyArray1::from_vec(py, r.weights))?;
    out.set_item("iterations", r.iterations)?;
    out.set_item("converged", r.converged)?;
    out.set_item("cost", r.cost)?;
    out.set_item("seconds", r.seconds)?;
    Ok(out)
}

/// ICP: a dict of the fields of `accord.IcpResult`
/// (GIL released; Ctrl-C stops it).
#[pyfunction]
#[pyo3(signature = (source, target, t0, target_normals, max_distance, max_iterations, rotation_tolerance, translation_tolerance, threads))]
#[allow(clippy::too_many_arguments)]
pub fn refine_icp<'py>(
    py: Python<'py>,
    source: PyReadonlyArray2<'py, f64>,
    target: PyReadonlyArray2<'py, f64>,
    t0: PyReadonlyArray2<'py, f64>,
    target_normals: Option<PyReadonlyArray2<'py, f64>>,
    max_distance: f64,
    max_iterations: usize,
    rotation_tolerance: f64,
    translation_tolerance: f64,
    threads: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let threads = crate::args::threads(py, threads.as_ref(), "GeometryError")?;
    let s = points_in(py, &source, "source")?;
    let t = points_in(py, &target, "target")?;
    let n = target_normals
        .as_ref()
        .map(|n| points_in(py, n, "target_normals"))
        .transpose()?;
    let t0 = rigid_in(py, &t0, "T0")?;
    let settings = IcpSettings {
        max_correspondence_distance: max_distance,
        max_iterations,
        rotation_tolerance,
        translation_tolerance,
        threads,
    };
    let monitor = Monitor::new();
    let worker = monitor.clone();
    let r = run_interruptible(py, &monitor, || {
        geometry::refine_icp_monitored(&s, &t, n.as_deref(), &t0, &settings, &worker)
    })?
    .map_err(|e| geometry_error(py, e))?;
    icp_dict(py, &r)
}

/// An ICP result as the dict of `accord.IcpResult`'s fields.
pub fn icp_dict<'py>(py: Python<'py>, r: &IcpResult) -> PyResult<Bound<'py, PyDict>> {
    let method = match r.method {
        IcpMethod::PointToPlane => "point_to_plane",
        IcpMethod::PointToPoint => "point_to_point",
    };
    let out = PyDict::new(py);
    out.set_item("T_target_source", rigid_out(py, &r.transform))?;
    out.set_item("method", method)?;
    out.set_item("iterations", r.iterations)?;
    out.set_item("converged", r.converged)?;
    out.set_item("correspondences", r.correspondences)?;
    out.set_item("fitness", r.fitness)?;
    out.set_item("rmse", r.rmse)?;
    out.set_item("seconds", r.seconds)?;
    Ok(out)
}

/// `(name, default)` of each RANSAC setting (the Python defaults are checked against these).
#[pyfunction]
pub fn ransac_defaults() -> Vec<(&'static str, f64)> {
    let s = RansacSettings::new(1.0);
    vec![
        ("confidence", s.confidence),
        ("max_iterations", s.max_iterations as f64),
        ("seed", s.seed as f64),
        ("precheck", f64::from(u8::from(s.precheck))),
    ]
}

/// RANSAC: a dict of the fields of `accord.RansacResult` (GIL released; Ctrl-C stops it).
#[pyfunction]
#[pyo3(signature = (src, dst, inlier_threshold, confidence, max_iterations, seed, precheck))]
#[allow(clippy::too_many_arguments)]
pub fn ransac<'py>(
    py: Python<'py>,
    src: PyReadonlyArray2<'py, f64>,
    dst: PyReadonlyArray2<'py, f64>,
    inlier_threshold: f64,
    confidence: f64,
    max_iterations: usize,
    seed: u64,
    precheck: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (s, d) = (points_in(py, &src, "src")?, points_in(py, &dst, "dst")?);
    let settings = RansacSettings {
        inlier_threshold,
        confidence,
        max_iterations,
        seed,
        precheck,
    };
    let monitor = Monitor::new();
    let worker = monitor.clone();
    let r = run_interruptible(py, &monitor, || {
        geometry::ransac_monitored(&s, &d, &settings, &worker)
    })?
    .map_err(|e| geometry_error(py, e))?;
    let inliers: Vec<i64> = r.inliers.iter().map(|&i| i as i64).collect();
    let out = PyDict::new(py);
    out.set_item("T_target_source", rigid_out(py, &r.transform))?;
    out.set_item("inliers", PyArray1::from_vec(py, inliers))?;
    out.set_item("iterations", r.iterations)?;
    out.set_item("models", r.models)?;
    out.set_item("converged", r.converged)?;
    out.set_item("seconds", r.seconds)?;
    Ok(out)
}

/// `(rotation error in degrees, translation error)` of `t_est` against `t_gt` (4x4 each).
#[pyfunction]
pub fn transform_errors(
    py: Python<'_>,
    t_est: PyReadonlyArray2<'_, f64>,
    t_gt: PyReadonlyArray2<'_, f64>,
) -> PyResult<(f64, f64)> {
    let est = rigid_in(py, &t_est, "T_est")?;
    let gt = rigid_in(py, &t_gt, "T_gt")?;
    Ok((
        geometry::rotation_error_deg(&est, &gt),
        geometry::translation_error(&est, &gt),
    ))
}

/// Whether `t_est` is within `max_rotation_deg` and `max_translation` of `t_gt`.
#[pyfunction]
pub fn registration_success(
    py: Python<'_>,
    t_est: PyReadonlyArray2<'_, f64>,
    t_gt: PyReadonlyArray2<'_, f64>,
    max_rotation_deg: f64,
    max_translation: f64,
) -> PyResult<bool> {
    let est = rigid_in(py, &t_est, "T_est")?;
    let gt = rigid_in(py, &t_gt, "T_gt")?;
    let criteria = SuccessCriteria {
        max_rotation_deg,
        max_translation,
    };
    Ok(criteria.success(&est, &gt))
}

/// `(name, max_rotation_deg, max_translation)` of each success preset.
#[pyfunction]
pub fn success_presets() -> Vec<(&'static str, f64, f64)> {
    [
        ("3dmatch", SuccessCriteria::THREEDMATCH),
        ("lidar", SuccessCriteria::LIDAR),
        ("bunny", SuccessCriteria::BUNNY),
    ]
    .into_iter()
    .map(|(n, c)| (n, c.max_rotation_deg, c.max_translation))
    .collect()
}

/// Adds this module's functions to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(estimate_rigid, m)?)?;
    m.add_function(wrap_pyfunction!(gnc_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(icp_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(refine_gnc, m)?)?;
    m.add_function(wrap_pyfunction!(refine_icp, m)?)?;
    m.add_function(wrap_pyfunction!(transform_errors, m)?)?;
    m.add_function(wrap_pyfunction!(ransac_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(ransac, m)?)?;
    m.add_function(wrap_pyfunction!(registration_success, m)?)?;
    m.add_function(wrap_pyfunction!(success_presets, m)?)?;
    Ok(())
}
