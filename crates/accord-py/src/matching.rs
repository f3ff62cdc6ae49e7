//! Binding of `accord_core::matching`: the `Affinity` class, `match_solve` and helpers.
use crate::args;
use crate::errors::raise;
use accord_core::matching::{
    self, sinkhorn::sinkhorn, two_opt, two_opt::TwoOptSettings, Affinity, AffinityOp,
    DenseAffinity, FactorizedAffinity, KoopmansBeckmann, MatchingError, Method, MethodConfig,
    SparseAffinity,
};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `MatchingError` -> `SolverSettingError` (unknown method/setting, bad value),
/// `ProblemTooLargeError`, or `MatchingInputError` (bad arrays).
pub fn matching_error(py: Python<'_>, e: MatchingError) -> PyErr {
    let class = match e {
        MatchingError::UnknownMethod(_)
        | MatchingError::UnknownSetting { .. }
        | MatchingError::InvalidSetting { .. } => "SolverSettingError",
        MatchingError::TooLarge { .. } => "ProblemTooLargeError",
        MatchingError::DuplicatePoint { .. } => "DuplicatePointError",
        MatchingError::Shape { .. }
        | MatchingError::NotFinite { .. }
        | MatchingError::NotSymmetric { .. }
        | MatchingError::BadEdge { .. }
        | MatchingError::BadSparse(_)
        | MatchingError::BadAssignment(_)
        | MatchingError::Unsupported { .. } => "MatchingInputError",
    };
    raise(py, class, e.to_string())
}

fn input_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, "MatchingInputError", message)
}

fn flat(a: &PyReadonlyArray2<'_, f64>) -> Vec<f64> {
    a.as_array().iter().copied().collect()
}

fn count(py: Python<'_>, n: i64, what: &str) -> PyResult<usize> {
    usize::try_from(n).map_err(|_| input_error(py, format!("{what} must be >= 0, got {n}")))
}

/// Each entry of an int64 array as a `T`; `bad(v)` is the message for the first that is not.
fn ints<T: TryFrom<i64>>(
    py: Python<'_>,
    a: &PyReadonlyArray1<'_, i64>,
    bad: impl Fn(i64) -> String,
) -> PyResult<Vec<T>> {
    a.as_array()
        .iter()
        .map(|&v| T::try_from(v).map_err(|_| input_error(py, bad(v))))
        .collect()
}

fn edge_pairs(e: &PyReadonlyArray2<'_, i64>) -> Vec<[i64; 2]> {
    e.as_array().outer_iter().map(|r| [r[0], r[1]]).collect()
}

/// The converted arguments of a Lawler matrix from two edge lists (`from_edges`,
/// `factorized`).
struct EdgeArgs {
    n1: usize,
    n2: usize,
    e1: Vec<[i64; 2]>,
    e2: Vec<[i64; 2]>,
    /// The `(n1, n2)` node affinity, row-major.
    node: Option<Vec<f64>>,
    /// The `(m1, m2)` edge affinity, row-major.
    edge: Option<Vec<f64>>,
}

impl EdgeArgs {
    /// Checks the counts and the shape of `edge_aff` (`MatchingInputError`).
    fn new(
        py: Python<'_>,
        n1: i64,
        edges1: &PyReadonlyArray2<'_, i64>,
        n2: i64,
        edges2: &PyReadonlyArray2<'_, i64>,
        node_aff: Option<PyReadonlyArray2<'_, f64>>,
        edge_aff: Option<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<Self> {
        let (n1, n2) = (count(py, n1, "n1")?, count(py, n2, "n2")?);
        let (e1, e2) = (edge_pairs(edges1), edge_pairs(edges2));
        let (m1, m2) = (e1.len(), e2.len());
        let edge = match &edge_aff {
            Some(a) if a.shape() != [m1, m2] => {
                let shape = a.shape();
                return Err(input_error(
                    py,
                    format!(
                        "edge_aff must have shape (m1, m2) = ({m1}, {m2}), got ({}, {})",
                        shape[0], shape[1]
                    ),
                ));
            }
            a => a.as_ref().map(flat),
        };
        Ok(EdgeArgs {
            n1,
            n2,
            e1,
            e2,
            node: node_aff.as_ref().map(flat),
            edge,
        })
    }

    /// The affinity of edge `e` of G1 and edge `f` of G2 (1 without `edge_aff`).
    fn edge_affinity(&self, e: usize, f: usize) -> f64 {
        self.edge.as_ref().map_or(1.0, |w| w[e * self.e2.len() + f])
    }
}

fn points(p: &PyReadonlyArray2<'_, f64>) -> Vec<[f64; 2]> {
    p.as_array().outer_iter().map(|r| [r[0], r[1]]).collect()
}

fn matrix<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    v: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    args::matrix(py, rows, cols, v, "array shape")
}

/// `inner` as an `Affinity`, or its error as the Python exception.
fn wrap(py: Python<'_>, inner: Result<Affinity, MatchingError>) -> PyResult<PyAffinity> {
    inner
        .map(|inner| PyAffinity { inner })
        .map_err(|e| matching_error(py, e))
}

/// A Lawler affinity matrix held in Rust (dense, CSR or Koopmans–Beckmann factors).
#[pyclass(name = "Affinity", module = "accord._core", frozen)]
pub struct PyAffinity {
    pub inner: Affinity,
}

#[pymethods]
impl PyAffinity {
    /// From a dense symmetric `(n1 n2, n1 n2)` float64 matrix.
    #[staticmethod]
    fn from_dense(
        py: Python<'_>,
        k: PyReadonlyArray2<'_, f64>,
        n1: i64,
        n2: i64,
    ) -> PyResult<Self> {
        let (n1, n2) = (count(py, n1, "n1")?, count(py, n2, "n2")?);
        let shape = k.shape();
        if shape[0] != shape[1] {
            return Err(input_error(
                py,
                format!("K must be square, got shape ({}, {})", shape[0], shape[1]),
            ));
        }
        let values = flat(&k);
        let d = py.detach(|| DenseAffinity::new(n1, n2, values));
        wrap(py, d.map(Affinity::Dense))
    }

    /// From CSR arrays (sorted, distinct column indices) of a symmetric matrix.
    #[staticmethod]
    fn from_csr(
        py: Python<'_>,
        n1: i64,
        n2: i64,
        indptr: PyReadonlyArray1<'_, i64>,
        indices: PyReadonlyArray1<'_, i64>,
        data: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<Self> {
        let (n1, n2) = (count(py, n1, "n1")?, count(py, n2, "n2")?);
        let ip: Vec<usize> = ints(py, &indptr, |v| format!("negative indptr entry {v}"))?;
        let ix: Vec<u32> = ints(py, &indices, |v| {
            format!("column index {v} is out of range")
        })?;
        let vals: Vec<f64> = data.as_array().to_vec();
        let s = py.detach(|| SparseAffinity::from_csr(n1, n2, ip, ix, vals));
        wrap(py, s.map(Affinity::Sparse))
    }

    /// The Lawler matrix of two graphs from node `(n1, n2)` and edge `(m1, m2)` affinities.
    #[staticmethod]
    #[pyo3(signature = (n1, edges1, n2, edges2, node_aff, edge_aff, directed, sparse))]
    #[allow(clippy::too_many_arguments)]
    fn from_edges(
        py: Python<'_>,
        n1: i64,
        edges1: PyReadonlyArray2<'_, i64>,
        n2: i64,
        edges2: PyReadonlyArray2<'_, i64>,
        node_aff: Option<PyReadonlyArray2<'_, f64>>,
        edge_aff: Option<PyReadonlyArray2<'_, f64>>,
        directed: bool,
        sparse: bool,
    ) -> PyResult<Self> {
        let a = EdgeArgs::new(py, n1, &edges1, n2, &edges2, node_aff, edge_aff)?;
        let (n1, n2, node) = (a.n1, a.n2, a.node.as_deref());
        let w = |e: usize, f: usize| a.edge_affinity(e, f);
        let inner = py.detach(|| -> Result<Affinity, MatchingError> {
            let k = SparseAffinity::from_edges(n1, &a.e1, n2, &a.e2, node, w, directed)?;
            Ok(if sparse {
                Affinity::Sparse(k)
            } else {
                Affinity::Dense(DenseAffinity::new(n1, n2, k.to_dense()?)?)
            })
        });
        wrap(py, inner)
    }

    /// FGM's factorised form of the same `K` as `from_edges` (graphs, `Kp`, dense `Kq`).
    #[staticmethod]
    #[pyo3(signature = (n1, edges1, n2, edges2, node_aff, edge_aff, directed))]
    #[allow(clippy::too_many_arguments)]
    fn factorized(
        py: Python<'_>,
        n1: i64,
        edges1: PyReadonlyArray2<'_, i64>,
        n2: i64,
        edges2: PyReadonlyArray2<'_, i64>,
        node_aff: Option<PyReadonlyArray2<'_, f64>>,
        edge_aff: Option<PyReadonlyArray2<'_, f64>>,
        directed: bool,
    ) -> PyResult<Self> {
        let a = EdgeArgs::new(py, n1, &edges1, n2, &edges2, node_aff, edge_aff)?;
        let (n1, n2, node) = (a.n1, a.n2, a.node.as_deref());
        let w = |e: usize, f: usize| a.edge_affinity(e, f);
        let f =
            py.detach(|| FactorizedAffinity::from_edges(n1, &a.e1, n2, &a.e2, node, w, directed));
        wrap(py, f.map(Affinity::Factorized))
    }

    /// The CMU setting in FGM's factorised form (the Delaunay graphs and `Kq`).
    #[staticmethod]
    fn delaunay_factorized(
        py: Python<'_>,
        p1: PyReadonlyArray2<'_, f64>,
        p2: PyReadonlyArray2<'_, f64>,
        scale: f64,
    ) -> PyResult<Self> {
        let (a, b) = (points(&p1), points(&p2));
        let f = py.detach(|| matching::delaunay_factorized(&a, &b, scale));
        wrap(py, f.map(Affinity::Factorized))
    }

    /// The CMU setting: Delaunay graphs of `(n, 2)` point sets, `exp(-(d1 - d2)^2 / scale)`.
    #[staticmethod]
    fn delaunay(
        py: Python<'_>,
        p1: PyReadonlyArray2<'_, f64>,
        p2: PyReadonlyArray2<'_, f64>,
        scale: f64,
    ) -> PyResult<Self> {
        let (a, b) = (points(&p1), points(&p2));
        let k = py.detach(|| matching::delaunay_affinity(&a, &b, scale));
        wrap(py, k.map(Affinity::Sparse))
    }

    /// `K = A2 ⊗ A1 + diag(vec N)` from symmetric adjacency matrices.
    #[staticmethod]
    #[pyo3(signature = (a1, a2, node_aff))]
    fn koopmans_beckmann(
        py: Python<'_>,
        a1: PyReadonlyArray2<'_, f64>,
        a2: PyReadonlyArray2<'_, f64>,
        node_aff: Option<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<Self> {
        let (s1, s2) = (a1.shape(), a2.shape());
        if s1[0] != s1[1] || s2[0] != s2[1] {
            return Err(input_error(
                py,
                format!(
                    "A1 and A2 must be square, got shapes ({}, {}) and ({}, {})",
                    s1[0], s1[1], s2[0], s2[1]
                ),
            ));
        }
        let (n1, n2) = (s1[0], s2[0]);
        let (v1, v2) = (flat(&a1), flat(&a2));
        let node = node_aff.as_ref().map(flat);
        let k = py.detach(|| KoopmansBeckmann::new(n1, v1, n2, v2, node.as_deref()));
        wrap(py, k.map(Affinity::KoopmansBeckmann))
    }

    /// Nodes of G1.
    #[getter]
    fn n1(&self) -> usize {
        self.inner.n1()
    }

    /// Nodes of G2.
    #[getter]
    fn n2(&self) -> usize {
        self.inner.n2()
    }

    /// `"dense"`, `"sparse"` or `"koopmans-beckmann"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind()
    }

    /// Stored non-zeros.
    fn nnz(&self, py: Python<'_>) -> usize {
        py.detach(|| self.inner.nnz())
    }

    /// `K` as a dense `(n1 n2, n1 n2)` array.
    fn to_dense<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let d = self.inner.dim();
        let v = py
            .detach(|| self.inner.to_dense())
            .map_err(|e| matching_error(py, e))?;
        matrix(py, d, d, v)
    }

    /// `(indptr, indices, data)` of `K` in CSR form.
    #[allow(clippy::type_complexity)]
    fn to_csr<'py>(
        &self,
        py: Python<'py>,
    ) -> (
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<f64>>,
    ) {
        let (ip, ix, v) = py.detach(|| {
            let s = self.inner.to_sparse();
            let (ip, ix, v) = s.csr();
            (
                ip.iter().map(|&x| x as i64).collect::<Vec<_>>(),
                ix.iter().map(|&x| x as i64).collect::<Vec<_>>(),
                v.to_vec(),
            )
        });
        (
            PyArray1::from_vec(py, ip),
            PyArray1::from_vec(py, ix),
            PyArray1::from_vec(py, v),
        )
    }

    /// `K x` for a vector of length `n1 n2`.
    fn matvec<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let d = self.inner.dim();
        if x.len() != d {
            return Err(input_error(
                py,
                format!("x must have length n1 n2 = {d}, got {}", x.len()),
            ));
        }
        let xv = x.as_array().to_vec();
        let mut y = vec![0.0; d];
        py.detach(|| self.inner.matvec(&xv, &mut y));
        Ok(PyArray1::from_vec(py, y))
    }

    /// `vec(X)ᵀ K vec(X)` of an assignment (`-1` = unmatched).
    fn objective(&self, py: Python<'_>, assignment: PyReadonlyArray1<'_, i64>) -> PyResult<f64> {
        let a = assignment_vec(&assignment);
        py.detach(|| matching::objective(&self.inner, &a))
            .map_err(|e| matching_error(py, e))
    }

    /// The same matrix with dummy nodes up to `(p1, p2)`.
    fn padded(&self, py: Python<'_>, p1: i64, p2: i64) -> PyResult<PyAffinity> {
        let (p1, p2) = (count(py, p1, "p1")?, count(py, p2, "p2")?);
        wrap(py, py.detach(|| self.inner.padded(p1, p2)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Affinity(n1={}, n2={}, kind={:?})",
            self.inner.n1(),
            self.inner.n2(),
            self.inner.kind()
        )
    }
}

fn assignment_vec(a: &PyReadonlyArray1<'_, i64>) -> Vec<Option<usize>> {
    a.as_array()
        .iter()
        .map(|&v| if v < 0 { None } else { Some(v as usize) })
        .collect()
}

/// The inverse of [`assignment_vec`]: `-1` for unmatched.
fn assignment_i64(a: &[Option<usize>]) -> Vec<i64> {
    a.iter().map(|v| v.map_or(-1, |v| v as i64)).collect()
}

fn parse_method(py: Python<'_>, name: &str) -> PyResult<Method> {
    name.parse::<Method>().map_err(|e| matching_error(py, e))
}

/// Names of the matching methods, in listing order.
#[pyfunction]
pub fn match_methods() -> Vec<&'static str> {
    Method::names()
}

/// `(name, default, is_integer, doc)` of each setting of method `name`.
#[pyfunction]
pub fn match_settings(
    py: Python<'_>,
    name: &str,
) -> PyResult<Vec<(&'static str, f64, bool, &'static str)>> {
    Ok(MethodConfig::default_for(parse_method(py, name)?)
        .settings()
        .fields())
}

/// What `match_solve` returns: `(assignment, X, objective, iterations, converged, seconds, method)`.
type RawMatch<'py> = (
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray2<f64>>,
    f64,
    usize,
    bool,
    f64,
    &'static str,
);

/// Runs matching method `method` on `k` with the GIL released.
#[pyfunction]
pub fn match_solve<'py>(
    py: Python<'py>,
    k: &Bound<'py, PyAffinity>,
    method: &str,
    settings: &Bound<'py, PyDict>,
) -> PyResult<RawMatch<'py>> {
    let mut config = MethodConfig::default_for(parse_method(py, method)?);
    for (key, value) in settings.iter() {
        let name: String = key.extract()?;
        let v: f64 = value.extract()?;
        config
            .settings_mut()
            .set(&name, v)
            .map_err(|e| matching_error(py, e))?;
    }
    let inner = &k.get().inner;
    let r = py
        .detach(|| matching::solve(inner, &config))
        .map_err(|e| matching_error(py, e))?;
    let (n1, n2) = (inner.n1(), inner.n2());
    let assignment = assignment_i64(&r.assignment);
    let mut x = vec![0.0; n1 * n2];
    for i in 0..n1 {
        for a in 0..n2 {
            x[i * n2 + a] = r.x[a * n1 + i];
        }
    }
    Ok((
        PyArray1::from_vec(py, assignment),
        matrix(py, n1, n2, x)?,
        r.objective,
        r.iterations,
        r.converged,
        r.seconds,
        r.method.name(),
    ))
}

/// The 2-opt local search from `assignment` (`-1` = unmatched), with the GIL released:
/// `(assignment, objective, swaps, converged)`.
#[pyfunction]
#[pyo3(signature = (k, assignment, max_swaps=None))]
pub fn match_two_opt<'py>(
    py: Python<'py>,
    k: &Bound<'py, PyAffinity>,
    assignment: PyReadonlyArray1<'py, i64>,
    max_swaps: Option<i64>,
) -> PyResult<(Bound<'py, PyArray1<i64>>, f64, usize, bool)> {
    let start = assignment_vec(&assignment);
    let settings = TwoOptSettings {
        max_swaps: max_swaps.map(|m| count(py, m, "max_swaps")).transpose()?,
    };
    let inner = &k.get().inner;
    let out = py
        .detach(|| two_opt::run(inner, &start, &settings))
        .map_err(|e| matching_error(py, e))?;
    Ok((
        PyArray1::from_vec(py, assignment_i64(&out.assignment)),
        out.objective,
        out.swaps,
        out.converged,
    ))
}

/// Exact linear assignment of a `(nr, nc)` cost matrix: `(column of each row or -1, total)`.
#[pyfunction]
pub fn linear_assignment<'py>(
    py: Python<'py>,
    cost: PyReadonlyArray2<'_, f64>,
    maximize: bool,
) -> PyResult<(Bound<'py, PyArray1<i64>>, f64)> {
    let shape = cost.shape();
    let (nr, nc) = (shape[0], shape[1]);
    let c = flat(&cost);
    let a = py
        .detach(|| matching::linear_assignment(nr, nc, &c, maximize))
        .map_err(|e| matching_error(py, e))?;
    Ok((
        PyArray1::from_vec(py, assignment_i64(&a.col_of_row)),
        a.total,
    ))
}

/// Sinkhorn normalisation of a non-negative `(n1, n2)` matrix (a new array).
#[pyfunction]
pub fn sinkhorn_normalize<'py>(
    py: Python<'py>,
    x: PyReadonlyArray2<'_, f64>,
    max_iter: usize,
    tol: f64,
) -> PyResult<(Bound<'py, PyArray2<f64>>, usize)> {
    let shape = x.shape();
    let (n1, n2) = (shape[0], shape[1]);
    let a = x.as_array();
    let mut cm = vec![0.0; n1 * n2];
    for i in 0..n1 {
        for j in 0..n2 {
            let v = a[[i, j]];
            if !(v.is_finite() && v >= 0.0) {
                return Err(input_error(
                    py,
                    format!("X must be finite and non-negative, got {v} at ({i}, {j})"),
                ));
            }
            cm[j * n1 + i] = v;
        }
    }
    let passes = py.detach(|| sinkhorn(&mut cm, n1, n2, max_iter, tol));
    let mut out = vec![0.0; n1 * n2];
    for i in 0..n1 {
        for j in 0..n2 {
            out[i * n2 + j] = cm[j * n1 + i];
        }
    }
    Ok((matrix(py, n1, n2, out)?, passes))
}

/// Delaunay edges of `(n, 2)` points as an `(m, 2)` int64 array, `u < v`, sorted.
#[pyfunction]
pub fn delaunay_edges<'py>(
    py: Python<'py>,
    points_: PyReadonlyArray2<'_, f64>,
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let p = points(&points_);
    let e = py
        .detach(|| matching::delaunay_edges(&p))
        .map_err(|e| matching_error(py, e))?;
    let m = e.len();
    args::matrix(py, m, 2, e.into_iter().flatten().collect(), "edge array")
}

/// Adds the matching class and functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyAffinity>()?;
    m.add_function(wrap_pyfunction!(match_methods, m)?)?;
    m.add_function(wrap_pyfunction!(match_settings, m)?)?;
    m.add_function(wrap_pyfunction!(match_solve, m)?)?;
    m.add_function(wrap_pyfunction!(match_two_opt, m)?)?;
    m.add_function(wrap_pyfunction!(linear_assignment, m)?)?;
    m.add_function(wrap_pyfunction!(sinkhorn_normalize, m)?)?;
    m.add_function(wrap_pyfunction!(delaunay_edges, m)?)?;
    Ok(())
}
