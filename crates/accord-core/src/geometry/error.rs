//! [`GeometryError`].

use thiserror::Error;

/// Why a geometric estimate could not be computed. No function of [`geometry`](super)
/// returns a transform it could not determine (e.g. identity on failure): it returns one of
/// these.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum GeometryError {
    /// Fewer points or correspondences than the problem needs.
    #[error("{what}: need at least {needed}, got {found}")]
    TooFew {
        /// What was counted.
        what: &'static str,
        /// How many are needed.
        needed: usize,
        /// How many there are.
        found: usize,
    },
    /// Two inputs that must have the same length do not.
    #[error("{what}: lengths differ ({left} vs {right})")]
    LengthMismatch {
        /// Which inputs.
        what: &'static str,
        /// The first length.
        left: usize,
        /// The second length.
        right: usize,
    },
    /// An input value is NaN or infinite.
    #[error("{what} {index} is not finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// The index of the offending entry.
        index: usize,
    },
    /// A weight is zero, negative or NaN.
    #[error("weight {index} is {value}; weights must be positive")]
    NonPositiveWeight {
        /// The index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The points do not determine a rotation (all coincident, or collinear).
    #[error("degenerate configuration: {0}")]
    Degenerate(String),
    /// A 4x4 matrix is not a rigid transform (rotation block not orthonormal with det +1,
    /// or last row not `0 0 0 1`).
    #[error("not a rigid transform: {0}")]
    NotRigid(String),
    /// A setting outside its documented range.
    #[error("setting {name} = {value} is invalid: {expected}")]
    InvalidSetting {
        /// The setting.
        name: &'static str,
        /// Its value, as text.
        value: String,
        /// The valid range.
        expected: &'static str,
    },
    /// The computation was stopped through the [`Monitor`](crate::monitor::Monitor) passed
    /// to a `*_monitored` function (e.g. on Ctrl-C) before it had an answer.
    #[error("stopped before the end")]
    Stopped,
    /// A rayon pool with the requested number of threads could not be built.
    #[error("cannot start {threads} threads: {reason}")]
    ThreadPool {
        /// Threads requested.
        threads: usize,
        /// The error.
        reason: String,
    },
}
