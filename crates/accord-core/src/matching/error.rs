//! The error type of [`crate::matching`].
use thiserror::Error;

/// Errors of the graph-matching module.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum MatchingError {
    /// An array has the wrong length or shape.
    #[error("{what} has the wrong shape: expected {expected}, got {got}")]
    Shape {
        /// Which argument.
        what: &'static str,
        /// The shape it must have.
        expected: String,
        /// The shape it has.
        got: String,
    },
    /// An array holds NaN or an infinity.
    #[error("{what} has a non-finite value ({value}) at flat index {index}")]
    NotFinite {
        /// Which argument.
        what: &'static str,
        /// Flat (row-major) index of the first bad entry.
        index: usize,
        /// The entry.
        value: f64,
    },
    /// The affinity matrix is not symmetric (the solvers maximise `xᵀKx`, which only sees
    /// the symmetric part; pass `(K + Kᵀ)/2`).
    #[error(
        "the affinity matrix is not symmetric: K[{row}, {col}] = {a} but K[{col}, {row}] = {b}"
    )]
    NotSymmetric {
        /// Row of the first asymmetric entry.
        row: usize,
        /// Column of the first asymmetric entry.
        col: usize,
        /// `K[row, col]`.
        a: f64,
        /// `K[col, row]`.
        b: f64,
    },
    /// An edge with an endpoint out of range, a self-loop, or a repeated edge.
    #[error("graph {graph}: edge {index} = ({u}, {v}) is invalid for {n} nodes: {reason}")]
    BadEdge {
        /// 1 or 2.
        graph: u8,
        /// Position of the edge in the list.
        index: usize,
        /// First endpoint.
        u: i64,
        /// Second endpoint.
        v: i64,
        /// Node count of the graph.
        n: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// Two points of a set have the same coordinates (a Delaunay graph would leave one of
    /// them isolated).
    #[error(
        "{what}: point {second} repeats point {first} ({x}, {y}){more}; the Delaunay graph needs \
         distinct points (remove or merge the repeats)",
        more = if *repeats + 1 == *n {
            format!(" and all {n} points are identical")
        } else if *repeats > 1 {
            format!(", and {} more points repeat others", repeats - 1)
        } else {
            String::new()
        }
    )]
    DuplicatePoint {
        /// Which argument (`"P1"`, `"P2"` or `"points"`).
        what: &'static str,
        /// The first point of the pair.
        first: usize,
        /// The smallest index of a point that repeats an earlier one.
        second: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
        /// How many points repeat an earlier one in all.
        repeats: usize,
        /// Points in the set.
        n: usize,
    },
    /// A CSR matrix whose index arrays are inconsistent.
    #[error("invalid sparse affinity matrix: {0}")]
    BadSparse(String),
    /// An assignment (node of G₂ per node of G₁) of the wrong length, with a node out of
    /// range, or with a node used twice.
    #[error("invalid assignment: {0}")]
    BadAssignment(String),
    /// `n1·n2` (or the number of non-zeros) is too large for this representation.
    #[error("the problem is too large: {what} = {size} exceeds {limit}")]
    TooLarge {
        /// What overflowed.
        what: &'static str,
        /// Its size.
        size: u128,
        /// The limit.
        limit: u128,
    },
    /// A method name that is not one of [`crate::matching::Method::ALL`].
    #[error("unknown matching method {0:?}; choose one of {names}", names = crate::matching::Method::names().join(", "))]
    UnknownMethod(String),
    /// A setting name the method does not have.
    #[error("method {method} has no setting {name:?}; its settings are: {valid}")]
    UnknownSetting {
        /// Method name.
        method: &'static str,
        /// The name given.
        name: String,
        /// Comma-separated valid names (or "none").
        valid: String,
    },
    /// The method cannot run on this input (FGM without the graphs' factors, FGM-U on
    /// directed graphs, a failed SVD).
    #[error("method {method} cannot run on this input: {reason}")]
    Unsupported {
        /// Method name.
        method: &'static str,
        /// Why, and what to do instead.
        reason: String,
    },
    /// A setting outside its documented range.
    #[error("invalid setting {name} = {value}: {reason}")]
    InvalidSetting {
        /// Setting name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
}

/// Checks that every entry of `values` is finite.
pub(crate) fn check_finite(what: &'static str, values: &[f64]) -> Result<(), MatchingError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(MatchingError::NotFinite {
            what,
            index,
            value: values[index],
        }),
    }
}

/// Checks `values.len() == expected`.
pub(crate) fn check_len(
    what: &'static str,
    values: usize,
    expected: usize,
    shape: impl FnOnce() -> String,
) -> Result<(), MatchingError> {
    if values == expected {
        Ok(())
    } else {
        Err(MatchingError::Shape {
            what,
            expected: shape(),
            got: format!("{values} values"),
        })
    }
}
