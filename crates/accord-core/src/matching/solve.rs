//! The dispatcher [`solve`]: dummy-node padding, the method, discretisation, the score.
use super::assignment::Lap;
use super::fgm::Variant;
use super::ipfp::Start;
use super::{fgm, ga, ipfp, pm, rrwm, sgm, sm, smac};
use super::{Affinity, AffinityOp, MatchingError, Method, MethodConfig};
use crate::monitor::Monitor;
use std::time::Instant;

/// What a solver's `run` returns.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverOutput {
    /// The continuous solution, `vec(X)` (column-major `n1 × n2`).
    pub x: Vec<f64>,
    /// The discrete answer when the method makes one itself (IPFP: the best `b`), as the
    /// G₂ node of each G₁ node; `None` to discretise `x` by linear assignment.
    pub discrete: Option<Vec<usize>>,
    /// Iterations of the method's main loop.
    pub iterations: usize,
    /// Whether its stopping test was met before the iteration limit.
    pub converged: bool,
}

/// A matching found by [`solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct MatchResult {
    /// For each node of G₁, its node of G₂, or `None` when it is matched to a dummy
    /// (only possible when `n1 > n2`).
    pub assignment: Vec<Option<usize>>,
    /// The continuous solution before discretisation, `vec(X)` of `n1 × n2` (column-major;
    /// dummy rows and columns removed). Its scale is the method's own.
    pub x: Vec<f64>,
    /// `vec(X)ᵀ K vec(X)` of the discrete assignment.
    pub objective: f64,
    /// Iterations of the method's main loop.
    pub iterations: usize,
    /// Whether the method met its stopping test.
    pub converged: bool,
    /// Wall-clock seconds, padding and discretisation included.
    pub seconds: f64,
    /// The method.
    pub method: Method,
}

/// Maximises `bᵀx` over partial permutations (`n1 ≤ n2` after padding).
pub(crate) fn discretise(x: &[f64], n1: usize, n2: usize) -> Vec<usize> {
    let mut lap = Lap::new(n1, n2);
    lap.solve(|i, a| -x[a * n1 + i]).to_vec()
}

/// Matches the two graphs of `k` with the method of `config`.
///
/// When `n1 ≠ n2` the smaller graph is padded with dummy nodes (zero affinity), the method
/// runs on the square problem, and G₁ nodes matched to dummies get `None`. Continuous
/// solutions are discretised by exact linear assignment (the Hungarian step of FGM).
///
/// # Errors
/// [`MatchingError::InvalidSetting`] from the settings' `validate()`;
/// [`MatchingError::TooLarge`] when padding overflows; [`MatchingError::Unsupported`] for
/// FGM on an affinity that is not [`Affinity::Factorized`] (or FGM-U on directed graphs).
///
/// # Example
/// ```
/// use accord_core::matching::{delaunay_affinity, solve, Affinity, Method, MethodConfig};
/// let p = [[0.0, 0.0], [100.0, 0.0], [0.0, 80.0], [130.0, 120.0]];
/// let q = [p[2], p[0], p[3], p[1]]; // G₂ node a is G₁ node perm[a]
/// let k = Affinity::Sparse(delaunay_affinity(&p, &q, 2500.0).unwrap());
/// let r = solve(&k, &MethodConfig::default_for(Method::Rrwm)).unwrap();
/// assert_eq!(r.assignment, vec![Some(1), Some(3), Some(0), Some(2)]);
/// ```
pub fn solve(k: &Affinity, config: &MethodConfig) -> Result<MatchResult, MatchingError> {
    solve_monitored(k, config, &Monitor::new())
}

/// [`solve`] that gives up with [`MatchingError::Stopped`] when `monitor` is stopped (every
/// method polls it once per iteration).
///
/// # Errors
/// As [`solve`], and [`MatchingError::Stopped`].
pub fn solve_monitored(
    k: &Affinity,
    config: &MethodConfig,
    monitor: &Monitor,
) -> Result<MatchResult, MatchingError> {
    let result = super::stop::with(monitor, || solve_inner(k, config));
    if monitor.is_stopped() {
        // an early exit may leave no valid matching: the result is the stop, whatever it was
        return Err(MatchingError::Stopped);
    }
    result
}

fn solve_inner(k: &Affinity, config: &MethodConfig) -> Result<MatchResult, MatchingError> {
    config.settings().validate()?;
    let start = Instant::now();
    let (n1, n2) = (k.n1(), k.n2());
    let n = n1.max(n2);
    let padded;
    let kp: &Affinity = if n1 == n2 {
        k
    } else {
        padded = k.padded(n, n)?;
        &padded
    };
    let out = match config {
        MethodConfig::Sm(s) => sm::run(kp, s),
        MethodConfig::Smac(s) => smac::run(kp, s),
        MethodConfig::Ipfp(s) => ipfp::run(kp, s, Start::Uniform),
        MethodConfig::IpfpS(s) => ipfp::run(kp, s, Start::Spectral),
        MethodConfig::Rrwm(s) => rrwm::run(kp, s),
        MethodConfig::Ga(s) => ga::run(kp, s),
        MethodConfig::Pm(s) => pm::run(kp, s),
        MethodConfig::Sgm(s) => sgm::run(kp, s),
        MethodConfig::FgmU(s) => fgm::run(kp, s, Variant::Undirected)?,
        MethodConfig::FgmD(s) => fgm::run(kp, s, Variant::Directed)?,
    };
    let cols = match out.discrete {
        Some(d) => d,
        None => discretise(&out.x, n, n),
    };
    let assignment: Vec<Option<usize>> =
        cols[..n1].iter().map(|&a| (a < n2).then_some(a)).collect();
    let mut x = vec![0.0; n1 * n2];
    for a in 0..n2 {
        x[a * n1..(a + 1) * n1].copy_from_slice(&out.x[a * n..a * n + n1]);
    }
    let objective = objective(k, &assignment)?;
    Ok(MatchResult {
        assignment,
        x,
        objective,
        iterations: out.iterations,
        converged: out.converged,
        seconds: start.elapsed().as_secs_f64(),
        method: config.method(),
    })
}

/// `vec(X)ᵀ K vec(X)` for the partial assignment (G₁ node `i` to `assignment[i]`).
///
/// # Errors
/// [`MatchingError::BadAssignment`] for a wrong length, a node of G₂ out of range or used twice.
pub fn objective<A: AffinityOp + ?Sized>(
    k: &A,
    assignment: &[Option<usize>],
) -> Result<f64, MatchingError> {
    Ok(k.quadratic(&indicator(k, assignment)?))
}

/// `vec(X)` of a partial assignment, checked: `n1` entries, distinct nodes of G₂ below `n2`.
pub(crate) fn indicator<A: AffinityOp + ?Sized>(
    k: &A,
    assignment: &[Option<usize>],
) -> Result<Vec<f64>, MatchingError> {
    let (n1, n2) = (k.n1(), k.n2());
    let bad = |why: String| Err(MatchingError::BadAssignment(why));
    if assignment.len() != n1 {
        return bad(format!(
            "{} entries, expected {n1} (one per node of G1)",
            assignment.len()
        ));
    }
    let mut x = vec![0.0; k.dim()];
    // where each node of G₂ is used first, to name both positions of a repeat
    let mut used = vec![usize::MAX; n2];
    for (i, a) in assignment.iter().enumerate() {
        if let Some(a) = *a {
            if a >= n2 {
                return bad(format!(
                    "entry {i} is node {a}, but G2 has {n2} nodes (0..{n2}; -1 for unmatched)"
                ));
            }
            if used[a] != usize::MAX {
                return bad(format!(
                    "node {a} of G2 is assigned twice, at entries {} and {i} (a matching is \
                     one-to-one)",
                    used[a]
                ));
            }
            used[a] = i;
            x[a * n1 + i] = 1.0;
        }
    }
    Ok(x)
}

/// Matching accuracy `tr(XᵀX_gt) / tr(1ᵀX_gt)`: the fraction of ground-truth matches
/// (entries of `truth` that are `Some`) that `assignment` reproduces; 1 when `truth` has none.
///
/// # Example
/// ```
/// use accord_core::matching::accuracy;
/// assert_eq!(accuracy(&[Some(1), Some(0), None], &[Some(1), Some(2), None]), 0.5);
/// ```
pub fn accuracy(assignment: &[Option<usize>], truth: &[Option<usize>]) -> f64 {
    let total = truth.iter().filter(|t| t.is_some()).count();
    if total == 0 {
        return 1.0;
    }
    let hits = truth
        .iter()
        .zip(assignment)
        .filter(|(t, a)| t.is_some() && t == a)
        .count();
    hits as f64 / total as f64
}
