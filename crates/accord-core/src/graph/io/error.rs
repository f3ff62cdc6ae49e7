//! [`ReadError`] and [`WriteError`].

use crate::graph::{GraphError, MAX_VERTICES};
use std::io;
use thiserror::Error;

/// Why a graph file could not be read. Every variant names the file (the path as given, or
/// the name passed to [`read_graph_from_reader`](super::read_graph_from_reader)); all but [`ReadError::Io`] and
/// [`ReadError::Empty`] also give the 1-based line.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The file could not be opened.
    #[error("{file}: {source}")]
    Io {
        /// The path.
        file: String,
        /// The operating system's error.
        #[source]
        source: io::Error,
    },
    /// Reading failed part-way: an OS error, a corrupt or truncated gzip stream, or a "line"
    /// longer than 64 MiB.
    #[error("{file}:{line}: read failed: {source}")]
    Stream {
        /// The file.
        file: String,
        /// The line being read when it failed.
        line: usize,
        /// The underlying error.
        #[source]
        source: io::Error,
    },
    /// The file has no content besides blank lines and comments.
    #[error("{file}: empty file (no header and no edges)")]
    Empty {
        /// The file.
        file: String,
    },
    /// A line holds bytes no text graph file contains (invalid UTF-8 or control characters).
    #[error("{file}:{line}: binary data (invalid UTF-8 or control bytes), not a text graph file")]
    Binary {
        /// The file.
        file: String,
        /// The line.
        line: usize,
    },
    /// A required header is absent (DIMACS `p` line, MatrixMarket banner or size line).
    #[error("{file}:{line}: missing header: expected {expected}")]
    MissingHeader {
        /// The file.
        file: String,
        /// Where the header was expected (for DIMACS, the first edge line, or the last line
        /// of a file without edges).
        line: usize,
        /// What was expected.
        expected: &'static str,
    },
    /// A header is present but malformed or unsupported.
    #[error("{file}:{line}: bad header: {problem}")]
    BadHeader {
        /// The file.
        file: String,
        /// The header's line.
        line: usize,
        /// What is wrong with it.
        problem: String,
    },
    /// A token that should be a number is not.
    #[error("{file}:{line}: expected {expected}, found {token:?}")]
    NotNumber {
        /// The file.
        file: String,
        /// The line.
        line: usize,
        /// The token (lossily decoded, shortened if long).
        token: String,
        /// What was expected there.
        expected: &'static str,
    },
    /// A vertex id outside the valid range (negative, beyond the header's count, or beyond
    /// what `u32` ids can name).
    #[error("{file}:{line}: vertex {vertex} out of range {lo}..={hi}")]
    VertexOutOfRange {
        /// The file.
        file: String,
        /// The line.
        line: usize,
        /// The id as written.
        vertex: String,
        /// Smallest valid id (0 or 1 depending on the format).
        lo: u64,
        /// Largest valid id.
        hi: u64,
    },
    /// A header declares more vertices than [`MAX_VERTICES`].
    #[error("{file}:{line}: {count} vertices exceed the limit of {max} (vertex ids are u32)", max = MAX_VERTICES)]
    TooManyVertices {
        /// The file.
        file: String,
        /// The header's line.
        line: usize,
        /// The declared count, as written.
        count: String,
    },
    /// A header declares far more vertices than the file's edges can account for: more than
    /// two per edge line plus [`ISOLATED_ALLOWANCE`](super::ISOLATED_ALLOWANCE). Such a claim
    /// would cost memory out of all proportion to the file (8 bytes per vertex) without any
    /// data to back it.
    #[error("{file}:{line}: header declares {declared} vertices; the file holds {edges} edge(s) (accepted: at most 2 x edges + {allowance} = {limit} vertices)", allowance = super::ISOLATED_ALLOWANCE)]
    HeaderExceedsData {
        /// The file.
        file: String,
        /// The header's line.
        line: usize,
        /// The declared vertex count.
        declared: u64,
        /// Edge lines (entries) in the file.
        edges: u64,
        /// The largest count accepted for this file.
        limit: u64,
    },
    /// A headerless edge list names a vertex id far beyond what its edges can account for
    /// (the same bound as [`ReadError::HeaderExceedsData`]): ids must be numbered densely
    /// enough that the graph's `n` follows the data.
    #[error("{file}: vertex ids up to {largest} need {needed} vertices; the file holds {edges} edge(s) (accepted: at most 2 x edges + {allowance} = {limit} vertices; renumber the vertices)", allowance = super::ISOLATED_ALLOWANCE, largest = needed - 1)]
    IdsExceedData {
        /// The file.
        file: String,
        /// Vertices the ids need (largest id + 1).
        needed: u64,
        /// Edge lines in the file.
        edges: u64,
        /// The largest count accepted for this file.
        limit: u64,
    },
    /// The graph (or the edges read so far) does not fit in memory: an allocation failed.
    #[error("{file}: {source}")]
    OutOfMemory {
        /// The file.
        file: String,
        /// What could not be allocated.
        #[source]
        source: GraphError,
    },
    /// A line ends before all its fields (e.g. `e 5` or a lone id).
    #[error("{file}:{line}: incomplete line: expected {expected} fields, found {found}")]
    PartialLine {
        /// The file.
        file: String,
        /// The line.
        line: usize,
        /// Fields the line needs.
        expected: usize,
        /// Fields present.
        found: usize,
    },
    /// A line that is not valid in the format (unknown DIMACS line type, extra fields).
    #[error("{file}:{line}: {problem}")]
    BadLine {
        /// The file.
        file: String,
        /// The line.
        line: usize,
        /// What is wrong.
        problem: String,
    },
    /// A MatrixMarket file ends before the number of entries its size line declares.
    #[error("{file}:{line}: file ends after {found} of the {expected} entries declared in the size line")]
    Truncated {
        /// The file.
        file: String,
        /// The line where the next entry was expected.
        line: usize,
        /// Entries declared.
        expected: u64,
        /// Entries present.
        found: u64,
    },
    /// Reading was stopped through the [`Monitor`](crate::monitor::Monitor) passed to
    /// [`read_graph_monitored`](super::read_graph_monitored) (e.g. on Ctrl-C).
    #[error("{file}: reading stopped before the end of the file")]
    Stopped {
        /// The file.
        file: String,
    },
    /// A MatrixMarket file has more entries than its size line declares.
    #[error("{file}:{line}: more entries than the {expected} declared in the size line")]
    TooManyEntries {
        /// The file.
        file: String,
        /// The first surplus entry's line.
        line: usize,
        /// Entries declared.
        expected: u64,
    },
}

impl ReadError {
    /// The file name the error refers to.
    pub fn file(&self) -> &str {
        match self {
            ReadError::Io { file, .. }
            | ReadError::Stream { file, .. }
            | ReadError::Empty { file }
            | ReadError::Binary { file, .. }
            | ReadError::MissingHeader { file, .. }
            | ReadError::BadHeader { file, .. }
            | ReadError::NotNumber { file, .. }
            | ReadError::VertexOutOfRange { file, .. }
            | ReadError::TooManyVertices { file, .. }
            | ReadError::PartialLine { file, .. }
            | ReadError::BadLine { file, .. }
            | ReadError::Truncated { file, .. }
            | ReadError::TooManyEntries { file, .. }
            | ReadError::HeaderExceedsData { file, .. }
            | ReadError::IdsExceedData { file, .. }
            | ReadError::OutOfMemory { file, .. }
            | ReadError::Stopped { file } => file,
        }
    }

    /// The 1-based line the error refers to, if it refers to one.
    pub fn line(&self) -> Option<usize> {
        match self {
            ReadError::Io { .. }
            | ReadError::Empty { .. }
            | ReadError::OutOfMemory { .. }
            | ReadError::Stopped { .. }
            | ReadError::IdsExceedData { .. } => None,
            ReadError::Stream { line, .. }
            | ReadError::Binary { line, .. }
            | ReadError::MissingHeader { line, .. }
            | ReadError::BadHeader { line, .. }
            | ReadError::NotNumber { line, .. }
            | ReadError::VertexOutOfRange { line, .. }
            | ReadError::TooManyVertices { line, .. }
            | ReadError::PartialLine { line, .. }
            | ReadError::BadLine { line, .. }
            | ReadError::Truncated { line, .. }
            | ReadError::TooManyEntries { line, .. }
            | ReadError::HeaderExceedsData { line, .. } => Some(*line),
        }
    }
}

/// Why a graph file could not be written.
#[derive(Debug, Error)]
#[error("cannot write {file}: {source}")]
pub struct WriteError {
    /// The path.
    pub file: String,
    /// The operating system's error.
    #[source]
    pub source: io::Error,
}
