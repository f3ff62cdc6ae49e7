//! Maps accord-core's error enums to the exception classes of `accord.errors`.
//!
//! The classes are defined in Python (`python/accord/errors.py`) because several of them
//! inherit from both `accord.AccordError` and `ValueError`, which `create_exception!` cannot
//! express. Each mapping is done once here, one function per core error type.
use accord_core::clique::CliqueError;
use accord_core::graph::GraphError;
use pyo3::prelude::*;
use pyo3::types::PyType;

/// A `PyErr` of the class `accord.errors.<class>` with `message`.
///
/// If `accord.errors` cannot be imported (the package is broken), that import error is
/// returned instead, so a failure is never silent.
pub fn raise(py: Python<'_>, class: &str, message: String) -> PyErr {
    let ty = py
        .import("accord.errors")
        .and_then(|m| m.getattr(class))
        .and_then(|c| c.cast_into::<PyType>().map_err(PyErr::from));
    match ty {
        Ok(ty) => PyErr::from_type(ty, message),
        Err(e) => e,
    }
}

/// `InvalidGraphError` with `message`.
pub fn invalid_graph(py: Python<'_>, message: String) -> PyErr {
    raise(py, "InvalidGraphError", message)
}

/// `GraphError` -> `InvalidGraphError`, or `ProblemTooLargeError` when the graph does not
/// fit in memory.
pub fn graph_error(py: Python<'_>, e: GraphError) -> PyErr {
    match e {
        GraphError::TooLarge { .. } => raise(py, "ProblemTooLargeError", e.to_string()),
        _ => invalid_graph(py, e.to_string()),
    }
}

/// `CliqueError` -> `SolverSettingError` (the caller's fault) or `InternalError` (a bug or
/// an environment failure).
pub fn clique_error(py: Python<'_>, e: CliqueError) -> PyErr {
    let class = match e {
        CliqueError::UnknownSolver(_)
        | CliqueError::UnknownSetting { .. }
        | CliqueError::InvalidSetting { .. } => "SolverSettingError",
        CliqueError::TooLarge { .. } => "ProblemTooLargeError",
        CliqueError::ThreadPool { .. } | CliqueError::NotAClique { .. } => "InternalError",
    };
    raise(py, class, e.to_string())
}
