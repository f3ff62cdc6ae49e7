//! Shape-checked conversions of numpy arguments shared by the bindings.
//!
//! Each check names the argument (`what`) and raises the exception class of the calling
//! module (`class`, a name in `accord.errors`), so the messages seen from Python are the
//! same whichever binding converts the array.
use crate::errors::raise;
use numpy::ndarray::Array2;
use numpy::{Element, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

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
