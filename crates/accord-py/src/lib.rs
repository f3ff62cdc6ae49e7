//! Python bindings of accord-core: conversion, GIL release and error mapping only.
use pyo3::prelude::*;

/// The compiled core of the `accord` Python package.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
