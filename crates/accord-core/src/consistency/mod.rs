//! Invariants and consistency-graph builders.
//!
//! Association `i` pairs a source item with a target item (a point `p_i ↔ q_i`, possibly with
//! normals). Two associations are *consistent* when an invariant quantity (the distance
//! between the two endpoints, the angles between normals, ...) agrees in both sets up to a
//! threshold (CLIPPER+ Sec. III; Parra Bustos et al. Sec. 2). The consistency graph has one
//! vertex per association and an edge per consistent pair; its maximum clique is the largest
//! mutually consistent set of associations.
//!
//! - [`Invariant`]: the generic pairwise test, with a batched row form the builder calls;
//! - [`PairwiseDistance`]: `| ‖p_i − p_j‖ − ‖q_i − q_j‖ | ≤ ε`, binary or with CLIPPER's
//!   Gaussian weight `exp(−c²/2σ²)`, and an optional minimum pair distance;
//! - [`PointNormal`]: distance plus the three angles of the point-pair feature;
//! - [`Distinct`]: wraps any invariant and forbids associations that share an endpoint;
//! - [`build_graph`]: the parallel, tiled, deterministic builder;
//! - [`all_to_all`] and [`crate::features::match_descriptors`]: candidate associations.
//!
//! # Example
//! ```
//! use accord_core::consistency::{build_graph, BuildSettings, DistanceSettings, PairwiseDistance};
//! // three associations under a pure translation, and one outlier
//! let src = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [5.0, 5.0, 5.0]];
//! let dst = [[1.0, 1.0, 1.0], [2.0, 1.0, 1.0], [1.0, 3.0, 1.0], [0.0, 0.0, 0.0]];
//! let inv = PairwiseDistance::new(&src, &dst, &DistanceSettings::binary(0.1)).unwrap();
//! let cg = build_graph(&inv, &BuildSettings::default()).unwrap();
//! assert_eq!(cg.graph.m(), 3);
//! assert!(cg.graph.has_edge(0, 1) && cg.graph.has_edge(0, 2) && cg.graph.has_edge(1, 2));
//! ```

mod builder;
mod candidates;
mod distance;
mod distinct;
mod normal;

pub use builder::{
    build_graph, build_graph_monitored, reference_graph, BuildSettings, ConsistencyGraph,
    MAX_THREADS,
};
pub use candidates::{all_to_all, gather};
pub use distance::{DistanceSettings, PairwiseDistance, Weighting};
pub use distinct::Distinct;
pub use normal::{PointNormal, PointNormalSettings};

use thiserror::Error;

/// Errors of the consistency module (all caused by the input or the settings).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ConsistencyError {
    /// Two arrays that must have one row per association differ in length.
    #[error("{what}: {left} rows vs {right} rows (one row per association is required)")]
    LengthMismatch {
        /// Which arrays.
        what: &'static str,
        /// Length of the first.
        left: usize,
        /// Length of the second.
        right: usize,
    },
    /// An endpoint index is outside the point list it indexes.
    #[error("{what} {index} is out of range for {len} points")]
    IndexOutOfRange {
        /// Which index.
        what: &'static str,
        /// The index.
        index: usize,
        /// Length of the point list.
        len: usize,
    },
    /// Fewer than two associations: there is no pair to test.
    #[error("at least 2 associations are needed, got {n}")]
    TooFew {
        /// Number of associations given.
        n: usize,
    },
    /// A coordinate or normal is NaN or infinite.
    #[error("{what} row {index} is not finite")]
    NonFinite {
        /// Which array.
        what: &'static str,
        /// The first bad row.
        index: usize,
    },
    /// A normal is the zero vector (it has no direction).
    #[error("{what} row {index} is zero (a normal needs a direction)")]
    ZeroNormal {
        /// Which array.
        what: &'static str,
        /// The first zero row.
        index: usize,
    },
    /// More associations than `u32` vertex ids can name.
    #[error("{n} associations exceed the limit of {max} (vertex ids are u32)")]
    TooMany {
        /// Number requested.
        n: usize,
        /// Largest supported number.
        max: usize,
    },
    /// A setting outside its range.
    #[error("invalid setting {name} = {value}: {reason}")]
    InvalidSetting {
        /// Setting name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range.
        reason: &'static str,
    },
    /// The time limit passed before every pair was tested (no partial graph is returned:
    /// a graph missing edges would give a wrong maximum clique).
    #[error(
        "the consistency graph was not finished within the time limit of {} s \
         ({:.1} % of the {pairs} pairs tested)",
        crate::fmt::Sig(*limit),
        100.0 * fraction
    )]
    TimeLimit {
        /// The limit, in seconds.
        limit: f64,
        /// Fraction of the pairs tested when it passed.
        fraction: f64,
        /// Number of pairs, `N (N − 1) / 2`.
        pairs: u64,
    },
    /// The caller's [`crate::monitor::Monitor`] asked the build to stop.
    #[error("the consistency graph build was stopped on request")]
    Stopped,
    /// The rayon thread pool could not be created.
    #[error("could not create a pool of {threads} threads: {reason}")]
    ThreadPool {
        /// Threads requested.
        threads: usize,
        /// The reason given by rayon.
        reason: String,
    },
}

/// A pairwise consistency test between associations `0..len()`.
///
/// `score(i, j)` (called with `i < j` only) returns `0.0` when associations `i` and `j` are
/// inconsistent and a weight in `(0, 1]` when they are consistent (`1.0` for binary tests).
/// Implementations must be pure: the same pair always gives the same score, whichever thread
/// asks, so the built graph does not depend on the thread count.
///
/// [`build_graph`] calls the batched [`Invariant::score_row`], whose default loops over
/// `score`; implementations override it with a loop the compiler can vectorise (structure of
/// arrays, no early exits).
///
/// # Example
/// A custom invariant: associations of scalars are consistent when their differences agree.
/// ```
/// use accord_core::consistency::{build_graph, BuildSettings, Invariant};
/// struct Offsets(Vec<(f64, f64)>);
/// impl Invariant for Offsets {
///     fn len(&self) -> usize { self.0.len() }
///     fn score(&self, i: usize, j: usize) -> f64 {
///         let (a, b) = (self.0[i], self.0[j]);
///         if ((a.0 - b.0) - (a.1 - b.1)).abs() <= 0.5 { 1.0 } else { 0.0 }
///     }
/// }
/// let inv = Offsets(vec![(0.0, 10.0), (1.0, 11.0), (2.0, 5.0)]);
/// let g = build_graph(&inv, &BuildSettings::default()).unwrap().graph;
/// assert_eq!(g.edges().collect::<Vec<_>>(), vec![(0, 1)]);
/// ```
pub trait Invariant: Sync {
    /// Number of associations.
    fn len(&self) -> usize;

    /// Whether there are no associations.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Score of the pair `(i, j)`, `i < j`: `0.0` if inconsistent, else a weight in `(0, 1]`.
    fn score(&self, i: usize, j: usize) -> f64;

    /// Scores of the pairs `(i, j0 + k)` for `k` in `0..out.len()`, written to `out[k]`;
    /// every `j0 + k` is `> i` and `< len()`.
    fn score_row(&self, i: usize, j0: usize, out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.score(i, j0 + k);
        }
    }
}

/// Checks that every row of `points` is finite.
pub(crate) fn check_finite(
    what: &'static str,
    points: &[[f64; 3]],
) -> Result<(), ConsistencyError> {
    match points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        Some(index) => Err(ConsistencyError::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// Checks the shared preconditions of a point-association invariant.
pub(crate) fn check_associations(
    src: &[[f64; 3]],
    dst: &[[f64; 3]],
) -> Result<(), ConsistencyError> {
    if src.len() != dst.len() {
        return Err(ConsistencyError::LengthMismatch {
            what: "source and target points",
            left: src.len(),
            right: dst.len(),
        });
    }
    if src.len() < 2 {
        return Err(ConsistencyError::TooFew { n: src.len() });
    }
    if src.len() > crate::graph::MAX_VERTICES {
        return Err(ConsistencyError::TooMany {
            n: src.len(),
            max: crate::graph::MAX_VERTICES,
        });
    }
    check_finite("source points", src)?;
    check_finite("target points", dst)
}

/// `value` must be finite and `>= 0` (or `> 0` when `positive`).
pub(crate) fn check_nonneg(
    name: &'static str,
    value: f64,
    positive: bool,
) -> Result<(), ConsistencyError> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(())
    } else {
        Err(ConsistencyError::InvalidSetting {
            name,
            value,
            reason: if positive {
                "must be finite and > 0"
            } else {
                "must be finite and >= 0"
            },
        })
    }
}

/// Structure-of-arrays copy of a point list, for vectorisable row loops.
#[derive(Clone, Debug)]
pub(crate) struct Soa {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
}

impl Soa {
    pub fn new(points: &[[f64; 3]]) -> Soa {
        Soa {
            x: points.iter().map(|p| p[0]).collect(),
            y: points.iter().map(|p| p[1]).collect(),
            z: points.iter().map(|p| p[2]).collect(),
        }
    }
}
