//! Local geometric features: normals, FPFH descriptors, descriptor matching.
//!
//! - [`estimate_normals`]: PCA over the k nearest neighbours or a radius, oriented towards a
//!   viewpoint;
//! - [`fpfh`]: Fast Point Feature Histograms (Rusu, Blodow & Beetz, ICRA 2009), 33 bins, with
//!   Open3D's conventions;
//! - [`match_descriptors`]: top-k / mutual / ratio-test nearest neighbours in descriptor
//!   space, the candidate associations of a registration.
//!
//! Neighbour searches in 3-D use `kiddo`'s immutable k-d tree (it accepts the many equal
//! coordinates of voxelised clouds). Everything runs in parallel with rayon, one point per
//! task, so results do not depend on the thread count.

mod fpfh;
mod kdtree;
mod matching;
mod normals;

pub use fpfh::{fpfh, fpfh_monitored, pair_features, FpfhSettings, FpfhWeight, FPFH_BINS};
pub use matching::{
    match_descriptors, match_descriptors_monitored, MatchMethod, MatchSettings, Matches,
};
pub use normals::{
    estimate_normals, estimate_normals_monitored, Neighborhood, NormalSettings, Orientation,
};

use thiserror::Error;

/// Errors of the features module (all caused by the input or the settings, except
/// [`FeatureError::ThreadPool`]).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FeatureError {
    /// A coordinate, normal or descriptor value is NaN or infinite.
    #[error("{what} row {index} is not finite")]
    NonFinite {
        /// Which array.
        what: &'static str,
        /// The first bad row.
        index: usize,
    },
    /// Two arrays that must have one row per point differ in length.
    #[error("{what}: {left} rows vs {right} rows")]
    LengthMismatch {
        /// Which arrays.
        what: &'static str,
        /// Length of the first.
        left: usize,
        /// Length of the second.
        right: usize,
    },
    /// Descriptor arrays of different widths, or of width 0.
    #[error("descriptor dimensions differ or are zero: {src} vs {dst}")]
    DimensionMismatch {
        /// Width of the source descriptors.
        src: usize,
        /// Width of the target descriptors.
        dst: usize,
    },
    /// Too few points for the request (e.g. a normal needs 3 points).
    #[error("{what}: need at least {need} points, got {got}")]
    TooFew {
        /// What was asked.
        what: &'static str,
        /// Points needed.
        need: usize,
        /// Points given.
        got: usize,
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
    /// More points than `u32` ids can name.
    #[error("{n} points exceed the limit of {max} (ids are u32)")]
    TooMany {
        /// Number given.
        n: usize,
        /// Largest supported number.
        max: usize,
    },
    /// The caller's [`crate::monitor::Monitor`] asked the computation to stop.
    #[error("stopped on request")]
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

pub(crate) fn check_points(what: &'static str, points: &[[f64; 3]]) -> Result<(), FeatureError> {
    if points.len() > u32::MAX as usize {
        return Err(FeatureError::TooMany {
            n: points.len(),
            max: u32::MAX as usize,
        });
    }
    match points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        Some(index) => Err(FeatureError::NonFinite { what, index }),
        None => Ok(()),
    }
}

pub(crate) fn invalid(name: &'static str, value: f64, reason: &'static str) -> FeatureError {
    FeatureError::InvalidSetting {
        name,
        value,
        reason,
    }
}

/// Runs `f` in a pool of `threads` (or rayon's global pool for `None`).
pub(crate) fn in_pool<R: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> R + Send,
) -> Result<R, FeatureError> {
    match threads {
        None => Ok(f()),
        Some(0) => Err(invalid(
            "threads",
            0.0,
            "must be >= 1 (or None for all cores)",
        )),
        Some(t) => {
            crate::parallel::with_threads(Some(t), f).map_err(|e| FeatureError::ThreadPool {
                threads: t,
                reason: e.to_string(),
            })
        }
    }
}
