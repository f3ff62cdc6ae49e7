//! Shape-checked conversions of numpy arguments shared by the bindings.
//!
//! Each check names the argument (`what`) and raises the exception class of the calling
//! module (`class`, a name in `accord.errors`), so the messages seen from Python are the
//! same whichever binding converts the array.
use crate::errors::raise;
use numpy::ndarray::Array2;
use numpy::{Element, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyBool;

/// `Ok` if the 2-d array of shape `shape` has `cols` columns, else `class` naming `what`.
fn columns(py: Python<'_>, shape: &[usize], cols: usize, what: &str, class: &str) -> PyResult<()> {
    if shape[1] == cols {
        return Ok(());
    }
    Err(raise(
        py,
        class,
        format!(
            "{what} must have shape (n, {cols}), got ({}, {})",
            shape[0], shape[1]
        ),
    ))
}

/// An `(n, 3)` float64 array as rows; `class` names the exception for a wrong shape.
pub fn points3(
    py: Python<'_>,
    a: &PyReadonlyArray2<'_, f64>,
    what: &str,
    class: &str,
) -> PyResult<Vec<[f64; 3]>> {
    columns(py, a.shape(), 3, what, class)?;
    Ok(a.as_array()
        .outer_iter()
        .map(|r| [r[0], r[1], r[2]])
        .collect())
}

/// An `(m, 2)` int64 array as `u32` pairs (non-negative, `< 2^32 - 1`); `class` names the
/// exception for a wrong shape or a bad index.
pub fn index_pairs(
    py: Python<'_>,
    a: &PyReadonlyArray2<'_, i64>,
    what: &str,
    class: &str,
) -> PyResult<Vec<(u32, u32)>> {
    columns(py, a.shape(), 2, what, class)?;
    let ok = |x: i64| (0..u32::MAX as i64).contains(&x);
    a.as_array()
        .outer_iter()
        .enumerate()
        .map(|(row, r)| {
            if ok(r[0]) && ok(r[1]) {
                Ok((r[0] as u32, r[1] as u32))
            } else {
                Err(raise(
                    py,
                    class,
                    format!(
                        "{what} row {row} ({}, {}) is not a pair of valid indices",
                        r[0], r[1]
                    ),
                ))
            }
        })
        .collect()
}

/// A row-major `(rows, cols)` array of `v`; a length mismatch (a bug) is an `InternalError`
/// whose message starts with `what`.
pub fn matrix<'py, T: Element>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    v: Vec<T>,
    what: &str,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let a = Array2::from_shape_vec((rows, cols), v)
        .map_err(|e| raise(py, "InternalError", format!("{what}: {e}")))?;
    Ok(PyArray2::from_owned_array(py, a))
}

/// The `threads` argument of every binding: `None` (all cores) or an integer in
/// `1..=max_threads()` (see [`accord_core::parallel::max_threads`]); anything else is
/// `class` (the calling module's bad-argument exception), raised before any work starts.
pub fn threads(
    py: Python<'_>,
    value: Option<&Bound<'_, PyAny>>,
    class: &str,
) -> PyResult<Option<usize>> {
    let Some(value) = value.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    let max = accord_core::parallel::max_threads();
    let bad = || {
        let shown = value
            .repr()
            .map_or_else(|_| "?".to_string(), |r| r.to_string());
        raise(
            py,
            class,
            format!("threads must be None (all cores) or an integer from 1 to {max}, got {shown}"),
        )
    };
    if value.is_instance_of::<PyBool>() {
        return Err(bad());
    }
    match value.extract::<i64>() {
        Ok(t) if t >= 1 && t as u64 <= max as u64 => Ok(Some(t as usize)),
        _ => Err(bad()),
    }
}

/// A `time_limit` argument: `None` (no limit) or a positive finite number of seconds;
/// anything else is `class`.
pub fn time_limit(
    py: Python<'_>,
    seconds: Option<f64>,
    class: &str,
) -> PyResult<Option<std::time::Duration>> {
    match seconds {
        None => Ok(None),
        Some(t) if t > 0.0 => std::time::Duration::try_from_secs_f64(t)
            .map(Some)
            .map_err(|_| bad_time_limit(py, t, class)),
        Some(t) => Err(bad_time_limit(py, t, class)),
    }
}

fn bad_time_limit(py: Python<'_>, t: f64, class: &str) -> PyErr {
    raise(
        py,
        class,
        format!("time_limit must be a positive finite number of seconds, got {t}"),
    )
}

/// `threads` checked as every binding checks it (`None` or `1..=max_threads()`), for front
/// ends that want to reject a bad value before doing any work (the CLI's `--threads`).
///
/// # Errors
/// `SolverSettingError` naming the allowed range.
#[pyfunction]
#[pyo3(signature = (threads))]
pub fn check_threads(py: Python<'_>, threads: Option<Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    self::threads(py, threads.as_ref(), "SolverSettingError")
}
