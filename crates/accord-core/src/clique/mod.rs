//! Maximum-clique solvers: one solver per file, a common [`Clique`] result and verification.
//!
//! [`max_clique`] dispatches on a [`SolverConfig`] (the solver and its settings) and runs the
//! solver inside a rayon pool bounded by [`SolveOptions::threads`]. Every returned clique is
//! verified against the graph before it leaves this module.

pub mod belachew_gillis;
mod bnb;
pub mod bounds;
pub mod clipper;
pub mod clipperplus;
mod continuous;
mod control;
pub mod ding;
pub mod exact;
pub mod greedy;
mod listbnb;
mod local_search;
mod maxsat;
pub mod mcq;
pub mod parra_bustos;
pub mod pelillo;
pub mod relax;
mod settings;

/// The seedable generator of the continuous solvers, shared with `geometry::ransac`.
pub(crate) use continuous::SplitMix64;
pub use control::Control;

use crate::graph::Graph;
use crate::monitor::Monitor;
use std::str::FromStr;
use std::time::{Duration, Instant};
use thiserror::Error;

/// Errors of the clique solvers.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CliqueError {
    /// A solver name that is not one of [`Solver::ALL`].
    #[error("unknown solver {0:?}; choose one of {names}", names = Solver::names().join(", "))]
    UnknownSolver(String),
    /// A setting name the solver does not have.
    #[error("solver {solver} has no setting {name:?}; its settings are: {valid}")]
    UnknownSetting {
        /// Solver name.
        solver: &'static str,
        /// The name given.
        name: String,
        /// Comma-separated valid names (or "none").
        valid: String,
    },
    /// A setting outside its documented range.
    #[error("invalid setting {name} = {value}: {reason}")]
    InvalidSetting {
        /// Setting name (as in the settings struct and the Python keyword).
        name: &'static str,
        /// The offending value, formatted.
        value: String,
        /// What the range is.
        reason: &'static str,
    },
    /// The solver would need more memory than its settings allow.
    #[error("solver {solver} needs {bytes} bytes for n = {n} (limit {limit}); use `exact`, which decomposes the graph, or raise the limit")]
    TooLarge {
        /// Solver name.
        solver: &'static str,
        /// Vertices of the graph.
        n: usize,
        /// Bytes needed.
        bytes: usize,
        /// The configured limit.
        limit: usize,
    },
    /// The rayon pool for `threads` could not be built.
    #[error("could not start {threads} worker threads: {reason}")]
    ThreadPool {
        /// Requested thread count.
        threads: usize,
        /// The pool builder's message.
        reason: String,
    },
    /// A solver produced a set that is not a clique. This is a bug in accord, never the
    /// caller's fault; it is reported instead of returning a wrong answer.
    #[error("internal error: solver {solver} produced a non-clique (vertices {u} and {v} are not adjacent)")]
    NotAClique {
        /// Solver name.
        solver: &'static str,
        /// First non-adjacent vertex.
        u: u32,
        /// Second non-adjacent vertex.
        v: u32,
    },
    /// A solver listed a vertex twice in its clique. A bug in accord, reported instead of
    /// silently merging the copies.
    #[error("internal error: solver {solver} listed vertex {vertex} twice in its clique")]
    DuplicateVertex {
        /// Solver name.
        solver: &'static str,
        /// The repeated vertex.
        vertex: u32,
    },
    /// A solver's upper bound contradicts its own answer: below the size of the clique it
    /// found, or above it while claiming a proof of optimality. A bug in accord, never a
    /// certificate.
    #[error("internal error: solver {solver} reported upper bound {upper_bound} for a clique of {size} vertices{claim}", claim = if *optimal { " it claims optimal" } else { "" })]
    InconsistentBound {
        /// Solver name.
        solver: &'static str,
        /// The bound it reported.
        upper_bound: usize,
        /// The size of its clique.
        size: usize,
        /// Whether it claimed optimality.
        optimal: bool,
    },
}

/// The available solvers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Solver {
    /// Exact branch and bound with degeneracy decomposition (the default).
    Exact,
    /// MCQ (Tomita & Seki 2003), the baseline of Parra Bustos et al. 2019.
    Mcq,
    /// Alg. 3 of Parra Bustos et al., "A Practical Maximum Clique Algorithm for Matching with
    /// Pairwise Constraints" (2019): MCQ plus the extra pruning step.
    ParraBustos,
    /// Degeneracy-ordered greedy (CLIPPER+ Alg. 1).
    Greedy,
    /// Continuous relaxation with Armijo steps and d homotopy (CLIPPER+ Alg. 2).
    Relax,
    /// Greedy, core pruning and relaxation (CLIPPER+ Alg. 3).
    ClipperPlus,
    /// Replicator dynamics on the regularised Motzkin–Straus program (Pelillo; Bomze).
    Pelillo,
    /// Square-root multiplicative updates on Motzkin–Straus (Ding, Li & Jordan 2008).
    Ding,
    /// Symmetric rank-one nonnegative approximation (Belachew & Gillis 2017).
    BelachewGillis,
    /// The original CLIPPER relaxation (Lusk, Fathian & How 2021).
    Clipper,
}

impl Solver {
    /// Every solver, in the order they are listed to users.
    pub const ALL: &'static [Solver] = &[
        Solver::Exact,
        Solver::Mcq,
        Solver::ParraBustos,
        Solver::Greedy,
        Solver::Relax,
        Solver::ClipperPlus,
        Solver::Pelillo,
        Solver::Ding,
        Solver::BelachewGillis,
        Solver::Clipper,
    ];

    /// The name used by the Python API and the CLI.
    pub fn name(self) -> &'static str {
        match self {
            Solver::Exact => "exact",
            Solver::Mcq => "mcq",
            Solver::ParraBustos => "parra_bustos",
            Solver::Greedy => "greedy",
            Solver::Relax => "relax",
            Solver::ClipperPlus => "clipperplus",
            Solver::Pelillo => "pelillo",
            Solver::Ding => "ding",
            Solver::BelachewGillis => "belachew_gillis",
            Solver::Clipper => "clipper",
        }
    }

    /// All solver names.
    pub fn names() -> Vec<&'static str> {
        Solver::ALL.iter().map(|s| s.name()).collect()
    }

    /// Whether the solver proves optimality when it finishes within its time limit.
    pub fn is_exact(self) -> bool {
        match self {
            Solver::Exact | Solver::Mcq | Solver::ParraBustos => true,
            Solver::Greedy => false,
            Solver::Relax
            | Solver::ClipperPlus
            | Solver::Pelillo
            | Solver::Ding
            | Solver::BelachewGillis
            | Solver::Clipper => false,
        }
    }
}

impl FromStr for Solver {
    type Err = CliqueError;
    fn from_str(s: &str) -> Result<Solver, CliqueError> {
        Solver::ALL
            .iter()
            .copied()
            .find(|x| x.name() == s)
            .ok_or_else(|| CliqueError::UnknownSolver(s.to_string()))
    }
}

impl std::fmt::Display for Solver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A setting's value, as the Python API and the CLI pass it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SettingValue {
    /// An integer (counts, seeds).
    Int(i64),
    /// A real number (tolerances, step sizes).
    Float(f64),
    /// A switch.
    Bool(bool),
}

impl std::fmt::Display for SettingValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SettingValue::Int(v) => write!(f, "{v}"),
            SettingValue::Float(v) => write!(f, "{v}"),
            SettingValue::Bool(v) => write!(f, "{v}"),
        }
    }
}

/// Settings of one solver, settable by name so that the bindings keep no copy of the fields.
pub trait SolverSettings {
    /// `(name, current value, one-line doc)` for every field, in declaration order.
    fn fields(&self) -> Vec<(&'static str, SettingValue, &'static str)>;
    /// Sets the field `name`. Ints are accepted where floats are expected.
    ///
    /// # Errors
    /// [`CliqueError::UnknownSetting`] for a name not in [`SolverSettings::fields`],
    /// [`CliqueError::InvalidSetting`] for a value of the wrong kind.
    fn set(&mut self, name: &str, value: SettingValue) -> Result<(), CliqueError>;
    /// Checks every field against its documented range.
    fn validate(&self) -> Result<(), CliqueError>;
}

/// Reads a [`SettingValue`] as `f64` (ints are widened) for [`SolverSettings::set`].
pub fn setting_f64(name: &'static str, v: SettingValue) -> Result<f64, CliqueError> {
    match v {
        SettingValue::Float(x) => Ok(x),
        SettingValue::Int(x) => Ok(x as f64),
        SettingValue::Bool(_) => Err(CliqueError::InvalidSetting {
            name,
            value: v.to_string(),
            reason: "expected a number",
        }),
    }
}

/// Reads a [`SettingValue`] as a non-negative integer for [`SolverSettings::set`].
pub fn setting_usize(name: &'static str, v: SettingValue) -> Result<usize, CliqueError> {
    match v {
        SettingValue::Int(x) if x >= 0 => Ok(x as usize),
        _ => Err(CliqueError::InvalidSetting {
            name,
            value: v.to_string(),
            reason: "expected a non-negative integer",
        }),
    }
}

/// Reads a [`SettingValue`] as `u64` (seeds) for [`SolverSettings::set`].
pub fn setting_u64(name: &'static str, v: SettingValue) -> Result<u64, CliqueError> {
    setting_usize(name, v).map(|x| x as u64)
}

/// Reads a [`SettingValue`] as `bool` for [`SolverSettings::set`].
pub fn setting_bool(name: &'static str, v: SettingValue) -> Result<bool, CliqueError> {
    match v {
        SettingValue::Bool(b) => Ok(b),
        _ => Err(CliqueError::InvalidSetting {
            name,
            value: v.to_string(),
            reason: "expected true or false",
        }),
    }
}

/// A solver together with its settings.
#[derive(Clone, Debug, PartialEq)]
pub enum SolverConfig {
    /// See [`exact`].
    Exact(exact::ExactSettings),
    /// See [`mcq`].
    Mcq(mcq::McqSettings),
    /// See [`parra_bustos`].
    ParraBustos(parra_bustos::ParraBustosSettings),
    /// See [`greedy`].
    Greedy(greedy::GreedySettings),
    /// See [`relax`].
    Relax(relax::RelaxSettings),
    /// See [`clipperplus`].
    ClipperPlus(clipperplus::ClipperPlusSettings),
    /// See [`pelillo`].
    Pelillo(pelillo::PelilloSettings),
    /// See [`ding`].
    Ding(ding::DingSettings),
    /// See [`belachew_gillis`].
    BelachewGillis(belachew_gillis::BelachewGillisSettings),
    /// See [`clipper`].
    Clipper(clipper::ClipperSettings),
}

impl SolverConfig {
    /// The solver with its default settings.
    pub fn default_for(solver: Solver) -> SolverConfig {
        match solver {
            Solver::Exact => SolverConfig::Exact(Default::default()),
            Solver::Mcq => SolverConfig::Mcq(Default::default()),
            Solver::ParraBustos => SolverConfig::ParraBustos(Default::default()),
            Solver::Greedy => SolverConfig::Greedy(Default::default()),
            Solver::Relax => SolverConfig::Relax(Default::default()),
            Solver::ClipperPlus => SolverConfig::ClipperPlus(Default::default()),
            Solver::Pelillo => SolverConfig::Pelillo(Default::default()),
            Solver::Ding => SolverConfig::Ding(Default::default()),
            Solver::BelachewGillis => SolverConfig::BelachewGillis(Default::default()),
            Solver::Clipper => SolverConfig::Clipper(Default::default()),
        }
    }

    /// Which solver this configures.
    pub fn solver(&self) -> Solver {
        match self {
            SolverConfig::Exact(_) => Solver::Exact,
            SolverConfig::Mcq(_) => Solver::Mcq,
            SolverConfig::ParraBustos(_) => Solver::ParraBustos,
            SolverConfig::Greedy(_) => Solver::Greedy,
            SolverConfig::Relax(_) => Solver::Relax,
            SolverConfig::ClipperPlus(_) => Solver::ClipperPlus,
            SolverConfig::Pelillo(_) => Solver::Pelillo,
            SolverConfig::Ding(_) => Solver::Ding,
            SolverConfig::BelachewGillis(_) => Solver::BelachewGillis,
            SolverConfig::Clipper(_) => Solver::Clipper,
        }
    }

    /// The settings, as a [`SolverSettings`] trait object.
    pub fn settings(&self) -> &dyn SolverSettings {
        match self {
            SolverConfig::Exact(s) => s,
            SolverConfig::Mcq(s) => s,
            SolverConfig::ParraBustos(s) => s,
            SolverConfig::Greedy(s) => s,
            SolverConfig::Relax(s) => s,
            SolverConfig::ClipperPlus(s) => s,
            SolverConfig::Pelillo(s) => s,
            SolverConfig::Ding(s) => s,
            SolverConfig::BelachewGillis(s) => s,
            SolverConfig::Clipper(s) => s,
        }
    }

    /// The settings, mutably.
    pub fn settings_mut(&mut self) -> &mut dyn SolverSettings {
        match self {
            SolverConfig::Exact(s) => s,
            SolverConfig::Mcq(s) => s,
            SolverConfig::ParraBustos(s) => s,
            SolverConfig::Greedy(s) => s,
            SolverConfig::Relax(s) => s,
            SolverConfig::ClipperPlus(s) => s,
            SolverConfig::Pelillo(s) => s,
            SolverConfig::Ding(s) => s,
            SolverConfig::BelachewGillis(s) => s,
            SolverConfig::Clipper(s) => s,
        }
    }

    /// Checks every setting against its documented range.
    pub fn validate(&self) -> Result<(), CliqueError> {
        self.settings().validate()
    }
}

/// Options common to every solver.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolveOptions {
    /// Wall-clock limit. `None`: no limit. On expiry a solver returns its best clique with
    /// `optimal = false`.
    pub time_limit: Option<Duration>,
    /// Worker threads. `None`: all cores (rayon's default). Results do not depend on it.
    pub threads: Option<usize>,
}

/// Counters a solver reports.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolveStats {
    /// Branch-and-bound nodes (exact solvers) or iterations (continuous solvers).
    pub nodes: u64,
    /// Whether the time limit stopped the solver.
    pub timed_out: bool,
}

/// A clique found by a solver.
#[derive(Clone, Debug, PartialEq)]
pub struct Clique {
    /// The vertices, sorted increasingly.
    pub vertices: Vec<u32>,
    /// Whether `vertices` is proven to be a maximum clique.
    pub optimal: bool,
    /// A proven upper bound on ω (equals `vertices.len()` when `optimal`).
    pub upper_bound: usize,
    /// The solver that produced it.
    pub solver: Solver,
    /// Wall-clock seconds spent in the solver.
    pub seconds: f64,
    /// Counters.
    pub stats: SolveStats,
}

impl Clique {
    /// Number of vertices.
    pub fn size(&self) -> usize {
        self.vertices.len()
    }
}

/// What a solver hands back to the dispatcher before verification and timing.
#[derive(Clone, Debug, Default)]
pub(crate) struct RawClique {
    pub vertices: Vec<u32>,
    pub optimal: bool,
    pub upper_bound: usize,
    pub stats: SolveStats,
}

/// Finds a (maximum, for exact solvers) clique of `g` with the configured solver.
///
/// # Errors
/// [`CliqueError::InvalidSetting`] for a setting out of range, [`CliqueError::ThreadPool`]
/// if `threads` workers cannot be started; [`CliqueError::NotAClique`],
/// [`CliqueError::DuplicateVertex`] or [`CliqueError::InconsistentBound`] if the final
/// verification catches a solver bug.
///
/// # Example
/// ```
/// use accord_core::graph::Graph;
/// use accord_core::clique::{max_clique, Solver, SolverConfig, SolveOptions};
/// let g = Graph::from_edges(5, [(0, 1), (0, 2), (1, 2), (2, 3), (3, 4)]).unwrap();
/// let r = max_clique(&g, &SolverConfig::default_for(Solver::Greedy), &SolveOptions::default()).unwrap();
/// assert_eq!(r.vertices, vec![0, 1, 2]);
/// ```
pub fn max_clique(
    g: &Graph,
    config: &SolverConfig,
    options: &SolveOptions,
) -> Result<Clique, CliqueError> {
    max_clique_monitored(g, config, options, &Monitor::new())
}

/// [`max_clique`] that also stops when `monitor` is stopped (from another thread), as it
/// does at its time limit: the best clique found so far, `stats.timed_out = true` when the
/// stop cut the search short, and `optimal` only if a bound proved it.
///
/// # Errors
/// As [`max_clique`].
///
/// # Example
/// ```
/// use accord_core::graph::Graph;
/// use accord_core::clique::{max_clique_monitored, Solver, SolverConfig, SolveOptions};
/// use accord_core::monitor::Monitor;
/// let g = Graph::from_edges(3, [(0, 1), (1, 2)]).unwrap();
/// let m = Monitor::new();
/// m.stop(); // e.g. from a Ctrl-C handler on another thread
/// let r = max_clique_monitored(&g, &SolverConfig::default_for(Solver::Exact), &SolveOptions::default(), &m)
///     .unwrap();
/// // stopped before it started: still a clique, and optimal only where a bound proved it
/// assert!(accord_core::clique::is_clique(&g, &r.vertices));
/// assert!(r.stats.timed_out || r.optimal);
/// ```
pub fn max_clique_monitored(
    g: &Graph,
    config: &SolverConfig,
    options: &SolveOptions,
    monitor: &Monitor,
) -> Result<Clique, CliqueError> {
    config.validate()?;
    if options.threads == Some(0) {
        return Err(CliqueError::InvalidSetting {
            name: "threads",
            value: "0".into(),
            reason: "must be at least 1",
        });
    }
    let start = Instant::now();
    let control = Control::with_monitor(options.time_limit, monitor.clone());
    let run = || -> Result<RawClique, CliqueError> {
        Ok(match config {
            SolverConfig::Exact(s) => exact::solve(g, s, &control),
            SolverConfig::Mcq(s) => return mcq::solve(g, s, &control),
            SolverConfig::ParraBustos(s) => return parra_bustos::solve(g, s, &control),
            SolverConfig::Greedy(s) => greedy::solve(g, s, &control),
            SolverConfig::Relax(s) => relax::solve(g, s, &control),
            SolverConfig::ClipperPlus(s) => clipperplus::solve(g, s, &control),
            SolverConfig::Pelillo(s) => pelillo::solve(g, s, &control),
            SolverConfig::Ding(s) => ding::solve(g, s, &control),
            SolverConfig::BelachewGillis(s) => belachew_gillis::solve(g, s, &control),
            SolverConfig::Clipper(s) => clipper::solve(g, s, &control),
        })
    };
    let raw = crate::parallel::with_threads(options.threads, run).map_err(|e| match e {
        crate::parallel::ThreadsError::Zero => CliqueError::InvalidSetting {
            name: "threads",
            value: "0".into(),
            reason: "must be at least 1",
        },
        crate::parallel::ThreadsError::Spawn { threads, reason } => {
            CliqueError::ThreadPool { threads, reason }
        }
    })??;
    finish(g, config.solver(), raw, start)
}

/// Verifies, sorts and times a solver's answer.
fn finish(
    g: &Graph,
    solver: Solver,
    raw: RawClique,
    start: Instant,
) -> Result<Clique, CliqueError> {
    let mut vertices = raw.vertices;
    vertices.sort_unstable();
    if let Some(w) = vertices.windows(2).find(|w| w[0] == w[1]) {
        return Err(CliqueError::DuplicateVertex {
            solver: solver.name(),
            vertex: w[0],
        });
    }
    if let Some((u, v)) = find_non_edge(g, &vertices) {
        return Err(CliqueError::NotAClique {
            solver: solver.name(),
            u,
            v,
        });
    }
    // A bound is a proof only if it is consistent with the answer: never raised to the
    // clique's size, and a claim of optimality needs the bound to meet the size.
    let size = vertices.len();
    if raw.upper_bound < size || (raw.optimal && raw.upper_bound != size) {
        return Err(CliqueError::InconsistentBound {
            solver: solver.name(),
            upper_bound: raw.upper_bound,
            size,
            optimal: raw.optimal,
        });
    }
    let upper_bound = raw.upper_bound;
    Ok(Clique {
        optimal: upper_bound == size,
        upper_bound,
        vertices,
        solver,
        seconds: start.elapsed().as_secs_f64(),
        stats: raw.stats,
    })
}

/// The first pair of `vertices` that is not an edge of `g` (`None` if they form a clique).
/// Vertices out of range are reported as paired with themselves.
pub fn find_non_edge(g: &Graph, vertices: &[u32]) -> Option<(u32, u32)> {
    for (i, &u) in vertices.iter().enumerate() {
        if u as usize >= g.n() {
            return Some((u, u));
        }
        for &v in &vertices[i + 1..] {
            if u == v || !g.has_edge(u, v) {
                return Some((u, v));
            }
        }
    }
    None
}

/// Whether `vertices` form a clique of `g`.
pub fn is_clique(g: &Graph, vertices: &[u32]) -> bool {
    find_non_edge(g, vertices).is_none()
}

/// Whether the clique `vertices` cannot be extended by any vertex of `g`.
pub fn is_maximal(g: &Graph, vertices: &[u32]) -> bool {
    if vertices.is_empty() {
        return g.n() == 0;
    }
    let first = vertices[0];
    g.neighbors(first)
        .iter()
        .all(|&w| vertices.contains(&w) || vertices.iter().any(|&c| c != w && !g.has_edge(c, w)))
}

/// Grows `clique` (a clique of `g`) to a maximal one, trying candidates in the order given by
/// `priority` (larger first; ties by vertex id). Used to repair or complete heuristic output.
pub fn extend_to_maximal(g: &Graph, clique: &mut Vec<u32>, priority: &dyn Fn(u32) -> f64) {
    let mut candidates: Vec<u32> = if let Some(&c0) = clique.first() {
        g.neighbors(c0)
            .iter()
            .copied()
            .filter(|&w| clique.iter().all(|&c| c != w && g.has_edge(c, w)))
            .collect()
    } else {
        (0..g.n() as u32).collect()
    };
    candidates.sort_by(|&a, &b| priority(b).total_cmp(&priority(a)).then(a.cmp(&b)));
    for w in candidates {
        if clique.iter().all(|&c| g.has_edge(c, w)) {
            clique.push(w);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for &s in Solver::ALL {
            assert_eq!(s.name().parse::<Solver>().unwrap(), s);
        }
        assert!(matches!(
            "nope".parse::<Solver>(),
            Err(CliqueError::UnknownSolver(_))
        ));
    }

    #[test]
    fn verification_helpers() {
        let g = Graph::from_edges(4, [(0, 1), (1, 2), (0, 2), (2, 3)]).unwrap();
        assert!(is_clique(&g, &[0, 1, 2]));
        assert_eq!(find_non_edge(&g, &[0, 1, 3]), Some((0, 3)));
        assert!(is_maximal(&g, &[0, 1, 2]) && !is_maximal(&g, &[0, 1]));
        let mut c = vec![3];
        extend_to_maximal(&g, &mut c, &|_| 0.0);
        assert_eq!(c, vec![3, 2]);
    }

    fn raw(vertices: Vec<u32>, upper_bound: usize, optimal: bool) -> RawClique {
        RawClique {
            vertices,
            optimal,
            upper_bound,
            stats: SolveStats::default(),
        }
    }

    #[test]
    fn an_inconsistent_bound_is_an_internal_error_not_a_proof() {
        let g = Graph::from_edges(4, [(0, 1), (1, 2), (0, 2), (2, 3)]).unwrap();
        let t = Instant::now();
        // a bound below the clique found (what a wrong bound source would produce)
        let e = finish(&g, Solver::Exact, raw(vec![0, 1, 2], 2, false), t).unwrap_err();
        assert!(
            matches!(
                e,
                CliqueError::InconsistentBound {
                    upper_bound: 2,
                    size: 3,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().starts_with("internal error"));
        // optimality claimed with a bound above the size
        let e = finish(&g, Solver::Exact, raw(vec![2, 3], 3, true), t).unwrap_err();
        assert!(
            matches!(e, CliqueError::InconsistentBound { optimal: true, .. }),
            "{e}"
        );
        // a duplicated vertex is not hidden
        let e = finish(&g, Solver::Exact, raw(vec![0, 1, 1], 3, false), t).unwrap_err();
        assert!(
            matches!(e, CliqueError::DuplicateVertex { vertex: 1, .. }),
            "{e}"
        );
        // consistent answers pass, and optimality follows the bound
        let ok = finish(&g, Solver::Exact, raw(vec![2, 0, 1], 3, true), t).unwrap();
        assert!(ok.optimal && ok.vertices == vec![0, 1, 2]);
        let ok = finish(&g, Solver::Greedy, raw(vec![2, 3], 3, false), t).unwrap();
        assert!(!ok.optimal && ok.upper_bound == 3);
    }

    #[test]
    fn every_solver_reports_a_consistent_bound() {
        // finish() rejects inconsistent bounds, so every solver on every small graph must
        // pass it (a solver that under-reports its bound now fails loudly here)
        let mut state = 5u64;
        for trial in 0..40 {
            let n = 1 + trial % 12;
            let mut edges = vec![];
            for u in 0..n as u32 {
                for v in u + 1..n as u32 {
                    state = state
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    if (state >> 33) % 10 < 6 {
                        edges.push((u, v));
                    }
                }
            }
            let g = Graph::from_edges(n, edges).unwrap();
            for &s in Solver::ALL {
                let r = max_clique(&g, &SolverConfig::default_for(s), &SolveOptions::default());
                let r = r.unwrap_or_else(|e| panic!("{s} trial {trial}: {e}"));
                assert!(r.upper_bound >= r.size());
            }
        }
    }

    #[test]
    fn zero_threads_is_rejected() {
        let g = Graph::empty(3).unwrap();
        let opts = SolveOptions {
            threads: Some(0),
            ..Default::default()
        };
        assert!(max_clique(&g, &SolverConfig::default_for(Solver::Greedy), &opts).is_err());
    }
}
