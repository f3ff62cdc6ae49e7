//! Binding of the graph readers and writers (`accord_core::graph::{read_graph, write_graph}`).
use crate::errors::raise;
use crate::graph::PyGraph;
use crate::interrupt::run_interruptible;
use accord_core::graph::{self, GraphFormat, ReadError, WriteError};
use accord_core::monitor::Monitor;
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use std::path::PathBuf;

fn parse_format(py: Python<'_>, format: Option<&str>) -> PyResult<Option<GraphFormat>> {
    format
        .map(|f| {
            f.parse::<GraphFormat>()
                .map_err(|e| raise(py, "GraphFormatError", e.to_string()))
        })
        .transpose()
}

/// An OS error as Python's `OSError(errno, strerror, filename)`, which picks the subclass
/// (`FileNotFoundError`, `PermissionError`, ...) from the errno.
pub(crate) fn os_error(file: &str, source: &std::io::Error) -> PyErr {
    match source.raw_os_error() {
        Some(errno) => PyOSError::new_err((errno, source.to_string(), file.to_string())),
        None => PyOSError::new_err(format!("{file}: {source}")),
    }
}

fn read_error(py: Python<'_>, e: ReadError) -> PyErr {
    match &e {
        ReadError::Io { file, source } => os_error(file, source),
        ReadError::OutOfMemory { .. }
        | ReadError::HeaderExceedsData { .. }
        | ReadError::IdsExceedData { .. } => raise(py, "ProblemTooLargeError", e.to_string()),
        _ => raise(py, "GraphFormatError", e.to_string()),
    }
}

fn write_error(e: WriteError) -> PyErr {
    os_error(&e.file, &e.source)
}

/// `(graph, warnings, format name)` read from `path` (GIL released; Ctrl-C stops it).
#[pyfunction]
#[pyo3(signature = (path, format))]
pub fn read_graph(
    py: Python<'_>,
    path: PathBuf,
    format: Option<&str>,
) -> PyResult<(PyGraph, Vec<String>, &'static str)> {
    let format = parse_format(py, format)?;
    let monitor = Monitor::new();
    let worker = monitor.clone();
    let read = run_interruptible(py, &monitor, move || {
        graph::read_graph_monitored(&path, format, &worker)
    })?
    .map_err(|e| read_error(py, e))?;
    Ok((PyGraph::new(read.graph), read.warnings, read.format.name()))
}

/// Writes `g` to `path` in `format` (default: from the file name); returns the format name.
#[pyfunction]
#[pyo3(signature = (g, path, format))]
pub fn write_graph(
    py: Python<'_>,
    g: &Bound<'_, PyGraph>,
    path: PathBuf,
    format: Option<&str>,
) -> PyResult<&'static str> {
    let format = match parse_format(py, format)? {
        Some(f) => f,
        None => GraphFormat::from_path(&path).ok_or_else(|| {
            raise(
                py,
                "GraphFormatError",
                format!(
                    "{}: cannot tell the format from the file name; pass format= (dimacs, mtx or edgelist)",
                    path.display()
                ),
            )
        })?,
    };
    let graph = &g.get().inner;
    py.detach(|| graph::write_graph(&path, graph, format))
        .map_err(write_error)?;
    Ok(format.name())
}
