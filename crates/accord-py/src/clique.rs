//! Binding of `accord_core::clique`: solver listing, settings by name, `max_clique`.
use crate::convert::vertex_list;
use crate::errors::{clique_error, raise};
use crate::graph::PyGraph;
use crate::interrupt::run_interruptible;
use accord_core::clique::{self, SettingValue, SolveOptions, Solver, SolverConfig};
use accord_core::monitor::Monitor;
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt};

/// A clique as the dict of `accord.CliqueResult`'s fields, the vertices as a list, not an
/// array, so that the command line never needs numpy (a clique is small).
pub fn clique_dict<'py>(py: Python<'py>, c: &clique::Clique) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("solver", c.solver.name())?;
    out.set_item("size", c.vertices.len())?;
    let vertices: Vec<i64> = c.vertices.iter().map(|&v| i64::from(v)).collect();
    out.set_item("vertices", vertices)?;
    out.set_item("optimal", c.optimal)?;
    out.set_item("upper_bound", c.upper_bound)?;
    out.set_item("seconds", c.seconds)?;
    out.set_item("nodes", c.stats.nodes)?;
    out.set_item("timed_out", c.stats.timed_out)?;
    Ok(out)
}

fn parse_solver(py: Python<'_>, name: &str) -> PyResult<Solver> {
    name.parse::<Solver>().map_err(|e| clique_error(py, e))
}

fn setting_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, "SolverSettingError", message)
}

/// A Python bool/int/float as a `SettingValue` (bool is tested first: it subclasses int).
fn setting_value(py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<SettingValue> {
    if let Ok(b) = value.cast::<PyBool>() {
        Ok(SettingValue::Bool(b.is_true()))
    } else if value.is_instance_of::<PyInt>() {
        value.extract::<i64>().map(SettingValue::Int).map_err(|_| {
            setting_error(
                py,
                format!("setting {name} = {value} does not fit in a 64-bit integer"),
            )
        })
    } else if value.is_instance_of::<PyFloat>() {
        Ok(SettingValue::Float(value.extract::<f64>()?))
    } else {
        let ty = value.get_type().name()?;
        Err(setting_error(
            py,
            format!("setting {name} must be a bool, int or float, got {ty}"),
        ))
    }
}

fn setting_to_py(py: Python<'_>, v: SettingValue) -> PyResult<Py<PyAny>> {
    Ok(match v {
        SettingValue::Int(x) => x.into_pyobject(py)?.into_any().unbind(),
        SettingValue::Float(x) => x.into_pyobject(py)?.into_any().unbind(),
        SettingValue::Bool(x) => PyBool::new(py, x).to_owned().into_any().unbind(),
    })
}

/// Names of the available solvers, in listing order.
#[pyfunction]
pub fn solvers() -> Vec<&'static str> {
    Solver::names()
}

/// Whether solver `name` proves optimality when it finishes within its time limit.
#[pyfunction]
pub fn solver_is_exact(py: Python<'_>, name: &str) -> PyResult<bool> {
    Ok(parse_solver(py, name)?.is_exact())
}

/// `(name, default, doc)` for each setting of solver `name`, in declaration order.
#[pyfunction]
pub fn solver_settings(
    py: Python<'_>,
    name: &str,
) -> PyResult<Vec<(&'static str, Py<PyAny>, &'static str)>> {
    let config = SolverConfig::default_for(parse_solver(py, name)?);
    config
        .settings()
        .fields()
        .into_iter()
        .map(|(n, v, doc)| Ok((n, setting_to_py(py, v)?, doc)))
        .collect()
}

/// Solver `solver` with the settings of the dict `settings` (`SolverSettingError` for an
/// unknown solver, setting or value).
pub fn solver_config(
    py: Python<'_>,
    solver: &str,
    settings: &Bound<'_, PyDict>,
) -> PyResult<SolverConfig> {
    let mut config = SolverConfig::default_for(parse_solver(py, solver)?);
    for (key, value) in settings.iter() {
        let name: String = key.extract()?;
        let value = setting_value(py, &name, &value)?;
        config
            .settings_mut()
            .set(&name, value)
            .map_err(|e| clique_error(py, e))?;
    }
    Ok(config)
}

/// Runs solver `solver` on `g` with the GIL released; Ctrl-C stops it (`KeyboardInterrupt`).
#[pyfunction]
#[pyo3(signature = (g, solver, time_limit, threads, settings))]
pub fn max_clique<'py>(
    py: Python<'py>,
    g: &Bound<'py, PyGraph>,
    solver: &str,
    time_limit: Option<f64>,
    threads: Option<Bound<'py, PyAny>>,
    settings: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let config = solver_config(py, solver, settings)?;
    let time_limit = crate::args::time_limit(py, time_limit, "SolverSettingError")?;
    let threads = crate::args::threads(py, threads.as_ref(), "SolverSettingError")?;
    let options = SolveOptions {
        time_limit,
        threads,
    };
    let graph = &g.get().inner;
    let monitor = Monitor::new();
    let r = run_interruptible(py, &monitor, || {
        clique::max_clique_monitored(graph, &config, &options, &monitor)
    })?
    .map_err(|e| clique_error(py, e))?;
    clique_dict(py, &r)
}

/// Whether the distinct in-range `vertices` form a clique of `g`.
#[pyfunction]
pub fn is_clique(
    py: Python<'_>,
    g: &Bound<'_, PyGraph>,
    vertices: PyReadonlyArray1<'_, i64>,
) -> PyResult<bool> {
    let graph = &g.get().inner;
    let list = vertex_list(py, graph, &vertices)?;
    Ok(py.detach(|| clique::is_clique(graph, &list)))
}
