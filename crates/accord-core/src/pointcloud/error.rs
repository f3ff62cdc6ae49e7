//! [`PointCloudError`] and [`Location`].

use std::fmt;
use std::io;
use thiserror::Error;

/// Where in a file a problem was found: a 1-based line of a text section, or a 0-based byte
/// offset of a binary section.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// A 1-based line number (text headers and ascii bodies).
    Line(usize),
    /// A 0-based byte offset from the start of the file (binary bodies).
    Byte(u64),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(line) => write!(f, "{line}"),
            Location::Byte(offset) => write!(f, "byte {offset}"),
        }
    }
}

/// Why a point-cloud file could not be read or written, or an in-memory cloud was rejected.
///
/// Every file variant names the file; the ones about content also give the [`Location`]
/// (`file:line:` for text, `file:byte N:` for binary data).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PointCloudError {
    /// The file could not be opened, read, created or written.
    #[error("{file}: {source}")]
    Io {
        /// The path.
        file: String,
        /// The operating system's error.
        #[source]
        source: io::Error,
    },
    /// The format cannot be told from the file name.
    #[error("{file}: unknown point-cloud format {extension:?} (expected .ply, .pcd, .xyz, .xyzn, .txt, .npy or .bin)")]
    UnknownFormat {
        /// The path.
        file: String,
        /// The extension found (empty if none).
        extension: String,
    },
    /// The content is malformed: a bad header, a bad token, a wrong count or a truncation.
    #[error("{file}:{at}: {problem}")]
    Malformed {
        /// The file.
        file: String,
        /// Where.
        at: Location,
        /// What is wrong.
        problem: String,
    },
    /// The file is well formed but uses a feature accord does not read (e.g. PCD
    /// `binary_compressed`).
    #[error("{file}:{at}: unsupported: {problem}")]
    Unsupported {
        /// The file.
        file: String,
        /// Where.
        at: Location,
        /// What is not supported.
        problem: String,
    },
    /// A coordinate or normal component is NaN or infinite (read with
    /// [`NonFinite::Error`](super::NonFinite::Error), the default).
    #[error("{file}:{at}: point {index} has a non-finite {what} {value:?} (to skip such points: drop_non_finite=True in Python, --drop-invalid for `accord register`)")]
    NonFinite {
        /// The file.
        file: String,
        /// Where the point is stored.
        at: Location,
        /// The 0-based index of the point in the file.
        index: usize,
        /// `"coordinate"` or `"normal"`.
        what: &'static str,
        /// The offending triple.
        value: [f64; 3],
    },
    /// The points of the file do not fit in memory: an allocation failed.
    #[error("{file}: not enough memory for {what} ({bytes} bytes)")]
    OutOfMemory {
        /// The file.
        file: String,
        /// What could not be allocated.
        what: &'static str,
        /// Bytes requested.
        bytes: u128,
    },
    /// Reading was stopped through the [`Monitor`](crate::monitor::Monitor) passed to
    /// [`read_point_cloud_monitored`](super::read_point_cloud_monitored) (e.g. on Ctrl-C).
    #[error("{file}: reading stopped before the end of the file")]
    Stopped {
        /// The file.
        file: String,
    },
    /// The cloud cannot be stored in the requested format (e.g. normals in `.xyz`).
    #[error("{file}: {problem}")]
    CannotStore {
        /// The file.
        file: String,
        /// What cannot be stored.
        problem: String,
    },
    /// An in-memory argument is invalid (a bad voxel size, a non-finite point, mismatched
    /// normals).
    #[error("{0}")]
    InvalidInput(String),
}

impl PointCloudError {
    /// The file the error refers to (`None` for [`PointCloudError::InvalidInput`]).
    pub fn file(&self) -> Option<&str> {
        match self {
            PointCloudError::Io { file, .. }
            | PointCloudError::UnknownFormat { file, .. }
            | PointCloudError::Malformed { file, .. }
            | PointCloudError::Unsupported { file, .. }
            | PointCloudError::NonFinite { file, .. }
            | PointCloudError::CannotStore { file, .. }
            | PointCloudError::OutOfMemory { file, .. }
            | PointCloudError::Stopped { file } => Some(file),
            PointCloudError::InvalidInput(_) => None,
        }
    }

    /// Where in the file the problem is, if the error refers to content.
    pub fn location(&self) -> Option<Location> {
        match self {
            PointCloudError::Malformed { at, .. }
            | PointCloudError::Unsupported { at, .. }
            | PointCloudError::NonFinite { at, .. } => Some(*at),
            _ => None,
        }
    }
}
