//! Binding of `accord_core::features`: normals, FPFH, descriptor matching.
use crate::args::points3;
use crate::errors::raise;
use crate::interrupt::run_interruptible;
use accord_core::features::{
    self, FeatureError, FpfhSettings, FpfhWeight, MatchMethod, MatchSettings, Neighborhood,
    NormalSettings, Orientation, FPFH_BINS,
};
use accord_core::monitor::Monitor;
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// `FeatureError` -> `accord.FeatureError`, or `InternalError` for a thread failure (or a
/// stop nobody requested: the binding raises the `KeyboardInterrupt` that asked for it).
pub fn feature_error(py: Python<'_>, e: FeatureError) -> PyErr {
    let class = match e {
        FeatureError::ThreadPool { .. } | FeatureError::Stopped => "InternalError",
        _ => "FeatureError",
    };
    raise(py, class, e.to_string())
}

fn to_array<'py, const W: usize>(
    py: Python<'py>,
    rows: &[[f64; W]],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    let arr = Array2::from_shape_vec((rows.len(), W), flat)
        .map_err(|e| raise(py, "InternalError", format!("array: {e}")))?;
    Ok(PyArray2::from_owned_array(py, arr))
}

/// Unit normals `(n, 3)`; `radius` selects a radius search capped at `k` neighbours.
#[pyfunction]
#[pyo3(signature = (points, k, radius, viewpoint, threads))]
pub fn estimate_normals<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    k: Option<usize>,
    radius: Option<f64>,
    viewpoint: Option<[f64; 3]>,
    threads: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let threads = crate::args::threads(py, threads.as_ref(), "FeatureError")?;
    let p = points3(py, &points, "points", "FeatureError")?;
    let neighborhood = match (radius, k) {
        (Some(radius), max_neighbors) => Neighborhood::Radius {
            radius,
            max_neighbors,
        },
        (None, Some(k)) => Neighborhood::Knn(k),
        (None, None) => {
            return Err(raise(
                py,
                "FeatureError",
                "give k, radius, or both".to_string(),
            ))
        }
    };
    let settings = NormalSettings {
        neighborhood,
        orientation: viewpoint.map_or(Orientation::Unoriented, Orientation::TowardsViewpoint),
        threads,
    };
    let monitor = Monitor::new();
    let n = run_interruptible(py, &monitor, || {
        features::estimate_normals_monitored(&p, &settings, &monitor)
    })?
    .map_err(|e| feature_error(py, e))?;
    to_array(py, &n)
}

/// FPFH descriptors `(n, 33)`.
#[pyfunction]
#[pyo3(signature = (points, normals, radius, max_neighbors, squared_weights, threads))]
pub fn fpfh<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    normals: PyReadonlyArray2<'py, f64>,
    radius: f64,
    max_neighbors: Option<usize>,
    squared_weights: bool,
    threads: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let threads = crate::args::threads(py, threads.as_ref(), "FeatureError")?;
    let p = points3(py, &points, "points", "FeatureError")?;
    let n = points3(py, &normals, "normals", "FeatureError")?;
    let settings = FpfhSettings {
        radius,
        max_neighbors,
        weight: if squared_weights {
            FpfhWeight::InverseSquaredDistance
        } else {
            FpfhWeight::InverseDistance
        },
        threads,
    };
    let monitor = Monitor::new();
    let f = run_interruptible(py, &monitor, || {
        features::fpfh_monitored(&p, &n, &settings, &monitor)
    })?
    .map_err(|e| feature_error(py, e))?;
    to_array::<FPFH_BINS>(py, &f)
}

type RawMatches<'py> = (Bound<'py, PyArray2<i64>>, Bound<'py, PyArray1<f64>>);

/// `(pairs (m, 2), distances (m,))` of descriptor matching (GIL released; Ctrl-C stops it).
#[pyfunction]
#[pyo3(signature = (src, dst, k, mutual, ratio, method, threads))]
#[allow(clippy::too_many_arguments)]
pub fn match_features<'py>(
    py: Python<'py>,
    src: PyReadonlyArray2<'py, f64>,
    dst: PyReadonlyArray2<'py, f64>,
    k: usize,
    mutual: bool,
    ratio: Option<f64>,
    method: &str,
    threads: Option<Bound<'py, PyAny>>,
) -> PyResult<RawMatches<'py>> {
    let threads = crate::args::threads(py, threads.as_ref(), "FeatureError")?;
    let (ds, dt) = (src.shape()[1], dst.shape()[1]);
    if ds != dt || ds == 0 {
        return Err(feature_error(
            py,
            FeatureError::DimensionMismatch { src: ds, dst: dt },
        ));
    }
    let method = match method {
        "auto" => MatchMethod::Auto,
        "kdtree" => MatchMethod::KdTree,
        "brute" => MatchMethod::BruteForce,
        other => {
            return Err(raise(
                py,
                "FeatureError",
                format!("unknown method {other:?} (expected 'auto', 'kdtree' or 'brute')"),
            ))
        }
    };
    let a: Vec<f64> = src.as_array().iter().copied().collect();
    let b: Vec<f64> = dst.as_array().iter().copied().collect();
    let settings = MatchSettings {
        k,
        mutual,
        ratio,
        method,
        threads,
    };
    let monitor = Monitor::new();
    let worker = monitor.clone();
    let m = run_interruptible(py, &monitor, || {
        features::match_descriptors_monitored(&a, &b, ds, &settings, &worker)
    })?
    .map_err(|e| feature_error(py, e))?;
    let flat: Vec<i64> = m
        .pairs
        .iter()
        .flat_map(|&(s, t)| [s as i64, t as i64])
        .collect();
    let arr = Array2::from_shape_vec((m.pairs.len(), 2), flat)
        .map_err(|e| raise(py, "InternalError", format!("pair array: {e}")))?;
    Ok((
        PyArray2::from_owned_array(py, arr),
        PyArray1::from_vec(py, m.distances),
    ))
}

/// Adds this module's functions to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(estimate_normals, m)?)?;
    m.add_function(wrap_pyfunction!(fpfh, m)?)?;
    m.add_function(wrap_pyfunction!(match_features, m)?)
}
