//! Binding of `accord_core::pointcloud`: read/write point-cloud files, voxel down-sampling.
use crate::errors::raise;
use crate::geometry::{points_in, points_out};
use crate::io::os_error;
use accord_core::monitor::Monitor;
use accord_core::pointcloud::{
    self, NonFinite, PointCloud, PointCloudError, PointCloudFormat, ReadOptions,
};
use numpy::{PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use std::path::PathBuf;

/// `PointCloudError` -> `OSError` (file access), `GeometryError` (in-memory input) or
/// `PointCloudFormatError` (content, format names).
pub fn pointcloud_error(py: Python<'_>, e: PointCloudError) -> PyErr {
    match &e {
        PointCloudError::Io { file, source } => os_error(file, source),
        PointCloudError::InvalidInput(_) => raise(py, "GeometryError", e.to_string()),
        PointCloudError::OutOfMemory { .. } => raise(py, "ProblemTooLargeError", e.to_string()),
        _ => raise(py, "PointCloudFormatError", e.to_string()),
    }
}

fn parse_format(py: Python<'_>, format: Option<&str>) -> PyResult<Option<PointCloudFormat>> {
    format
        .map(|f| {
            f.parse::<PointCloudFormat>()
                .map_err(|e| raise(py, "PointCloudFormatError", e))
        })
        .transpose()
}

fn cloud_in(
    py: Python<'_>,
    points: &PyReadonlyArray2<'_, f64>,
    normals: Option<&PyReadonlyArray2<'_, f64>>,
) -> PyResult<PointCloud> {
    let points = points_in(py, points, "points")?;
    match normals {
        None => Ok(PointCloud::new(points)),
        Some(n) => PointCloud::with_normals(points, points_in(py, n, "normals")?)
            .map_err(|e| pointcloud_error(py, e)),
    }
}

type CloudArrays<'py> = (Bound<'py, PyArray2<f64>>, Option<Bound<'py, PyArray2<f64>>>);

fn cloud_out(py: Python<'_>, cloud: PointCloud) -> PyResult<CloudArrays<'_>> {
    let normals = cloud.normals.map(|n| points_out(py, n)).transpose()?;
    Ok((points_out(py, cloud.points)?, normals))
}

/// Names of the point-cloud formats `format=` accepts.
#[pyfunction]
pub fn point_cloud_formats() -> Vec<&'static str> {
    PointCloudFormat::ALL.iter().map(|f| f.name()).collect()
}

/// `(points, normals or None, format name, dropped)`.
type ReadRaw<'py> = (
    Bound<'py, PyArray2<f64>>,
    Option<Bound<'py, PyArray2<f64>>>,
    &'static str,
    usize,
);

/// `(points, normals or None, format name, dropped)` read from `path` (GIL released; Ctrl-C
/// stops it).
#[pyfunction]
#[pyo3(signature = (path, format, drop_non_finite))]
pub fn read_point_cloud<'py>(
    py: Python<'py>,
    path: PathBuf,
    format: Option<&str>,
    drop_non_finite: bool,
) -> PyResult<ReadRaw<'py>> {
    let options = ReadOptions {
        format: parse_format(py, format)?,
        non_finite: if drop_non_finite {
            NonFinite::Drop
        } else {
            NonFinite::Error
        },
    };
    let monitor = Monitor::new();
    let worker = monitor.clone();
    let read = crate::interrupt::run_interruptible(py, &monitor, move || {
        pointcloud::read_point_cloud_monitored(&path, &options, &worker)
    })?
    .map_err(|e| pointcloud_error(py, e))?;
    crate::interrupt::settle(py)?;
    let (points, normals) = cloud_out(py, read.cloud)?;
    Ok((points, normals, read.format.name(), read.dropped))
}

/// Writes `points` (and `normals`) to `path` in `format` (default: from the extension);
/// returns the format name.
#[pyfunction]
#[pyo3(signature = (path, points, normals, format))]
pub fn write_point_cloud(
    py: Python<'_>,
    path: PathBuf,
    points: PyReadonlyArray2<'_, f64>,
    normals: Option<PyReadonlyArray2<'_, f64>>,
    format: Option<&str>,
) -> PyResult<&'static str> {
    let format = match parse_format(py, format)? {
        Some(f) => f,
        None => PointCloudFormat::from_path(&path).ok_or_else(|| {
            raise(
                py,
                "PointCloudFormatError",
                format!(
                    "{}: cannot tell the point-cloud format from the file name; pass format= (one of {})",
                    path.display(),
                    point_cloud_formats().join(", ")
                ),
            )
        })?,
    };
    let cloud = cloud_in(py, &points, normals.as_ref())?;
    py.detach(|| pointcloud::write_point_cloud(&path, &cloud, Some(format)))
        .map_err(|e| pointcloud_error(py, e))?;
    Ok(format.name())
}

/// `(points, normals or None)`: the centroid of each occupied voxel (GIL released).
#[pyfunction]
#[pyo3(signature = (points, normals, voxel))]
pub fn voxel_downsample<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    normals: Option<PyReadonlyArray2<'py, f64>>,
    voxel: f64,
) -> PyResult<CloudArrays<'py>> {
    let cloud = cloud_in(py, &points, normals.as_ref())?;
    let down = py
        .detach(|| pointcloud::voxel_downsample(&cloud, voxel))
        .map_err(|e| pointcloud_error(py, e))?;
    cloud_out(py, down)
}

/// Adds this module's functions to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(point_cloud_formats, m)?)?;
    m.add_function(wrap_pyfunction!(read_point_cloud, m)?)?;
    m.add_function(wrap_pyfunction!(write_point_cloud, m)?)?;
    m.add_function(wrap_pyfunction!(voxel_downsample, m)?)?;
    Ok(())
}
