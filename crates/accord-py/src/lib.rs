//! Python bindings of accord-core: argument conversion, GIL release and error mapping only.
//!
//! Every function here converts its arguments, calls one accord-core function (with the GIL
//! released when the call can be long) and converts the result back. The public, documented
//! Python API is in `python/accord/`, which wraps this private `accord._core` module.
use pyo3::prelude::*;

mod args;
mod clique;
mod consistency;
mod convert;
mod cores;
mod errors;
mod features;
mod geometry;
mod graph;
mod interrupt;
mod io;
mod matching;
mod pointcloud;
mod registration;

/// The compiled core of the `accord` Python package (private; use `accord`).
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<graph::PyGraph>()?;
    m.add_function(wrap_pyfunction!(args::check_threads, m)?)?;
    m.add_function(wrap_pyfunction!(cores::core_decomposition, m)?)?;
    m.add_function(wrap_pyfunction!(cores::core_summary, m)?)?;
    m.add_function(wrap_pyfunction!(clique::solvers, m)?)?;
    m.add_function(wrap_pyfunction!(clique::solver_is_exact, m)?)?;
    m.add_function(wrap_pyfunction!(clique::solver_settings, m)?)?;
    m.add_function(wrap_pyfunction!(clique::max_clique, m)?)?;
    m.add_function(wrap_pyfunction!(clique::is_clique, m)?)?;
    m.add_function(wrap_pyfunction!(io::read_graph, m)?)?;
    m.add_function(wrap_pyfunction!(io::write_graph, m)?)?;
    geometry::register(m)?;
    pointcloud::register(m)?;
    consistency::register(m)?;
    features::register(m)?;
    matching::register(m)?;
    registration::register(m)?;
    Ok(())
}
