//! Readers and writers for graph files: DIMACS `.clq`, MatrixMarket `.mtx` and whitespace
//! edge lists, each optionally gzip-compressed.
//!
//! [`read_graph`] picks the format from the file extension (after removing `.gz`), or from
//! the content when the extension says nothing, and decompresses when the file starts with
//! the gzip magic bytes `1f 8b`, whatever its name. [`write_graph`] writes the same formats.
//!
//! # Formats
//! - **DIMACS** (`.clq`, `.dimacs`, `.col`): `c` comment lines, one header `p edge N M` or
//!   `p col N M`, then `e u v` lines with 1-based ids in `1..=N`. The header must come before
//!   the first edge.
//! - **MatrixMarket** (`.mtx`): banner `%%MatrixMarket matrix coordinate F S` with field `F`
//!   one of `pattern`, `real`, `integer` and symmetry `S` one of `symmetric`, `general`,
//!   `skew-symmetric`; `%` comment lines; a size line `rows cols nnz` with `rows == cols`;
//!   then exactly `nnz` entries `i j [value]`, 1-based. Every stored entry is an edge, in
//!   either triangle (unlike PMC, which stops at the first upper-triangle entry of a
//!   symmetric file); `general` matrices are symmetrised; values must be numeric (integers
//!   for `integer`) and are otherwise ignored; diagonal entries are dropped.
//! - **Edge list** (`.txt`, `.edges`, `.el`, `.tsv`, `.edgelist`): lines of two 0-based ids
//!   `u v` separated by spaces or tabs; lines starting with `#` or `%` are comments. The
//!   first non-comment line may be a header `n m` (the SNAP format of `shared/data/sparse`).
//!   It is taken as the header when its first number exceeds every vertex id on the
//!   following lines (so that it is a valid vertex count for them) and either some line
//!   follows or it reads `n 0`; otherwise it is an edge, and `n` is the largest id plus one.
//!   A headerless list whose first edge `u v` has `u` larger than every later id is read as
//!   having a header; the edge-count warning then says so. Comma-separated files (`.csv`) are
//!   not accepted: a CSV header row and quoting rules make them a different format.
//!
//! # Errors and warnings
//! Malformed input gives a [`ReadError`] naming the file, the 1-based line and the problem,
//! e.g. `graph.clq:17: vertex 301 out of range 1..=300`. Things that do not make the graph
//! ambiguous are [`ReadGraph::warnings`] instead: an edge count that disagrees with the
//! DIMACS or edge-list header, and (as one warning per file) self-loops dropped and duplicate
//! edges merged in those two formats. In MatrixMarket files diagonal entries and entries
//! stored in both triangles are normal and dropped or merged silently; the entry count there
//! is exact by definition of the format, so a short file is an error
//! ([`ReadError::Truncated`]).
//!
//! # Sizes follow the data
//! A header's counts never size an allocation on their own. The vertex count `n` of the graph
//! (declared by a header, or the largest id plus one) must satisfy `n <= 2 * E + 4194304`
//! ([`ISOLATED_ALLOWANCE`]), where `E` is the number of edge lines (entries) in the file: a
//! graph cannot have more non-isolated vertices than twice its edges, and the allowance
//! keeps room for 4 M isolated vertices (32 MB of offsets). A larger claim is
//! [`ReadError::HeaderExceedsData`] (e.g. `p edge 100000000 1` on a one-edge file) or, for an
//! edge list whose ids are that sparse, [`ReadError::IdsExceedData`] (renumber the vertices).
//! Duplicate edges are merged while the file is streamed (once the buffer holds 16 M
//! pairs), so memory follows the distinct edges, not the lines (a gzip file repeating one
//! edge a billion times costs what one edge does). Every large allocation is fallible: when
//! the graph does not fit in memory the error is [`ReadError::OutOfMemory`], not an abort.
//!
//! # Speed
//! The body of a file (after its header) is read in 4 MiB blocks of whole lines, each split
//! at newlines into pieces parsed in parallel on rayon's current pool (one piece when it has
//! one thread). A byte-level fast path (SWAR digit parsing) handles the usual lines and
//! hands any other line to the format's complete per-line rules, which give the error, so
//! messages and line numbers are those of a line-by-line reader. The CSR is built by a
//! counting sort of the endpoints that sorts nothing when the edges come sorted (`u < v`
//! in increasing order, as in the SNAP files and every file accord writes). Measure with
//! `examples/read_bench.rs` (`--file PATH` for a given file, `--threads T`).

mod body;
mod dimacs;
mod edgelist;
mod error;
mod format;
mod lines;
mod mtx;
mod write;

pub use error::{ReadError, WriteError};
pub use format::{GraphFormat, UnknownFormat};

use super::build::EdgeBuffer;
use super::{Graph, MAX_VERTICES};
use crate::monitor::Monitor;
use flate2::read::MultiGzDecoder;
use lines::LineReader;
use std::fs::File;
use std::io::{self, Read, Write};
use std::path::Path;

/// How many bytes of the (decompressed) input the content sniffer looks at.
const SNIFF_BYTES: usize = 64 << 10;

/// A graph read from a file, with what the reader noticed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReadGraph {
    /// The graph (0-based vertex ids).
    pub graph: Graph,
    /// Human-readable warnings, each naming the file: header counts that disagree with the
    /// content, dropped self-loops and merged duplicate edges. Empty for a clean file.
    pub warnings: Vec<String>,
    /// The format the file was read as (given, or detected).
    pub format: GraphFormat,
}

/// Reads a graph file.
///
/// # Arguments
/// - `path`: the file; gzip-compressed content is detected by its magic bytes.
/// - `format`: the format, or `None` to choose by extension ([`GraphFormat::from_path`]) and,
///   failing that, by content ([`GraphFormat::sniff`]).
///
/// # Returns
/// The graph with 0-based ids, the warnings, and the format used.
///
/// # Errors
/// [`ReadError::Io`] if the file cannot be opened; otherwise the variant describing the first
/// problem in the file, with its line (see the [module docs](self)).
///
/// # Complexity
/// O(file size + n + m log d) time, O(n + m) memory.
///
/// # Example
/// ```
/// use accord_core::graph::{read_graph, write_graph, Graph, GraphFormat};
/// let dir = std::env::temp_dir().join(format!("accord-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("triangle.mtx.gz");
/// let g = Graph::from_edges(4, [(0, 1), (1, 2), (2, 0)]).unwrap();
/// write_graph(&path, &g, GraphFormat::MatrixMarket).unwrap();
/// let read = read_graph(&path, None).unwrap();
/// assert_eq!(read.graph, g);
/// assert_eq!(read.format, GraphFormat::MatrixMarket);
/// assert!(read.warnings.is_empty());
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn read_graph(
    path: impl AsRef<Path>,
    format: Option<GraphFormat>,
) -> Result<ReadGraph, ReadError> {
    read_graph_monitored(path, format, &Monitor::new())
}

/// [`read_graph`] that gives up with [`ReadError::Stopped`] when `monitor` is stopped: checked
/// before every block read from the file (at most 1 MiB of decompressed text apart), so a
/// stop takes effect within milliseconds however large the file or its gzip expansion.
///
/// # Errors
/// As [`read_graph`], and [`ReadError::Stopped`].
pub fn read_graph_monitored(
    path: impl AsRef<Path>,
    format: Option<GraphFormat>,
    monitor: &Monitor,
) -> Result<ReadGraph, ReadError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let handle = File::open(path).map_err(|source| ReadError::Io {
        file: file.clone(),
        source,
    })?;
    let watched = Watched {
        inner: handle,
        monitor,
    };
    let read = read_any(
        watched,
        format.or_else(|| GraphFormat::from_path(path)),
        &file,
    );
    if monitor.is_stopped() {
        return Err(ReadError::Stopped { file });
    }
    read
}

/// A byte stream that fails once its monitor is stopped (the readers then unwind with a
/// stream error, which [`read_graph_monitored`] reports as [`ReadError::Stopped`]).
struct Watched<'a, R> {
    inner: R,
    monitor: &'a Monitor,
}

impl<R: Read> Read for Watched<'_, R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if self.monitor.is_stopped() {
            return Err(io::Error::other("stopped"));
        }
        self.inner.read(buf)
    }
}

/// Reads a graph from any byte stream (plain or gzip-compressed).
///
/// # Arguments
/// - `reader`: the bytes; it is read in large blocks, so it need not be buffered.
/// - `format`: the format, or `None` to sniff it from the content ([`GraphFormat::sniff`]).
/// - `name`: how error messages and warnings name the input.
///
/// # Errors
/// As [`read_graph`], except that there is no file to open.
///
/// # Example
/// ```
/// use accord_core::graph::{read_graph_from_reader, GraphFormat, ReadError};
/// let text = "c a path\np edge 3 2\ne 1 2\ne 3 2\n";
/// let read = read_graph_from_reader(text.as_bytes(), None, "path.clq").unwrap();
/// assert_eq!((read.graph.n(), read.graph.m(), read.format), (3, 2, GraphFormat::Dimacs));
///
/// let err = read_graph_from_reader(&b"p edge 3 1\ne 1 4\n"[..], None, "bad.clq").unwrap_err();
/// assert!(matches!(err, ReadError::VertexOutOfRange { line: 2, .. }));
/// assert_eq!(err.to_string(), "bad.clq:2: vertex 4 out of range 1..=3");
/// ```
pub fn read_graph_from_reader<R: Read>(
    reader: R,
    format: Option<GraphFormat>,
    name: &str,
) -> Result<ReadGraph, ReadError> {
    read_any(reader, format, name)
}

/// Detects gzip by its magic bytes, then parses.
fn read_any<R: Read>(
    reader: R,
    format: Option<GraphFormat>,
    file: &str,
) -> Result<ReadGraph, ReadError> {
    read_tuned(reader, format, file, Tuning::default()).map(|(g, _)| g)
}

/// How a reader reads (for tests: a fast path checked against the per-line rules, and the
/// compaction of duplicate edges observed at a small threshold).
#[doc(hidden)]
#[derive(Clone, Copy, Debug)]
pub struct Tuning {
    /// Every body line through the complete per-line rules, none through the fast path.
    pub line_by_line: bool,
    /// Buffered edge pairs at which duplicates are merged.
    pub compact_at: usize,
}

impl Default for Tuning {
    fn default() -> Tuning {
        Tuning {
            line_by_line: false,
            compact_at: super::build::COMPACT_AT,
        }
    }
}

/// [`read_graph_from_reader`] with a [`Tuning`]; also returns the most edge pairs the reader
/// held at once (between blocks). For tests.
#[doc(hidden)]
pub fn read_tuned<R: Read>(
    mut reader: R,
    format: Option<GraphFormat>,
    file: &str,
    tuning: Tuning,
) -> Result<(ReadGraph, usize), ReadError> {
    let mut magic = [0u8; 2];
    let mut got = 0;
    while got < 2 {
        match reader.read(&mut magic[got..]) {
            Ok(0) => break,
            Ok(k) => got += k,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(source) => {
                return Err(ReadError::Stream {
                    file: file.to_owned(),
                    line: 1,
                    source,
                })
            }
        }
    }
    let whole = io::Cursor::new(magic).take(got as u64).chain(reader);
    if magic[..got] == [0x1f, 0x8b] {
        let mut lines = LineReader::new(MultiGzDecoder::new(whole));
        lines.tuning = tuning;
        parse(lines, format, file)
    } else {
        let mut lines = LineReader::new(whole);
        lines.tuning = tuning;
        parse(lines, format, file)
    }
}

fn parse<R: Read>(
    mut lines: LineReader<R>,
    format: Option<GraphFormat>,
    file: &str,
) -> Result<(ReadGraph, usize), ReadError> {
    let format = match format {
        Some(f) => f,
        None => GraphFormat::sniff(lines.peek(SNIFF_BYTES)),
    };
    let mut warnings = Vec::new();
    let mut peak = 0;
    let graph = match format {
        GraphFormat::Dimacs => dimacs::read(&mut lines, file, &mut warnings, &mut peak)?,
        GraphFormat::MatrixMarket => mtx::read(&mut lines, file, &mut peak)?,
        GraphFormat::EdgeList => edgelist::read(&mut lines, file, &mut warnings, &mut peak)?,
    };
    Ok((
        ReadGraph {
            graph,
            warnings,
            format,
        },
        peak,
    ))
}

/// Writes a graph file; gzip-compressed when the path ends in `.gz` (at the fastest level:
/// the default level is several times slower and shrinks edge lists only slightly more).
///
/// Edges are written once each with `u < v` in increasing order: DIMACS as `p edge n m` and
/// `e u+1 v+1`; MatrixMarket as `pattern symmetric` with entries in the lower triangle;
/// edge lists as a `#` comment, the header `n m` and `u v` lines. Every format keeps the
/// vertex count, so [`read_graph`] gives back the same graph.
///
/// # Errors
/// [`WriteError`] naming the path if the file cannot be created or written.
pub fn write_graph(
    path: impl AsRef<Path>,
    graph: &Graph,
    format: GraphFormat,
) -> Result<(), WriteError> {
    let path = path.as_ref();
    let wrap = |source| WriteError {
        file: path.display().to_string(),
        source,
    };
    let handle = File::create(path).map_err(wrap)?;
    let gz = path
        .to_str()
        .is_some_and(|s| s.to_ascii_lowercase().ends_with(".gz"));
    if gz {
        let mut enc = flate2::write::GzEncoder::new(handle, flate2::Compression::fast());
        write_graph_to_writer(&mut enc, graph, format).map_err(wrap)?;
        enc.finish().map_err(wrap)?.sync_all().map_err(wrap)
    } else {
        let mut handle = handle;
        write_graph_to_writer(&mut handle, graph, format).map_err(wrap)?;
        handle.sync_all().map_err(wrap)
    }
}

/// Writes a graph to any byte sink, uncompressed, in the layout [`write_graph`] describes.
/// The sink need not be buffered (output is assembled in 1 MiB blocks).
///
/// # Errors
/// The sink's I/O errors.
pub fn write_graph_to_writer<W: Write>(
    writer: &mut W,
    graph: &Graph,
    format: GraphFormat,
) -> io::Result<()> {
    match format {
        GraphFormat::Dimacs => dimacs::write(writer, graph),
        GraphFormat::MatrixMarket => mtx::write(writer, graph),
        GraphFormat::EdgeList => edgelist::write(writer, graph),
    }
}

/// Parses a vertex id token that must lie in `lo..=hi` and returns it minus `lo`.
#[inline]
fn vertex_id(
    tok: &[u8],
    lo: u64,
    hi: u64,
    file: &str,
    line: usize,
    text: &[u8],
) -> Result<u32, ReadError> {
    match lines::parse_int(tok) {
        Int::Value(v) if v >= lo && v <= hi => Ok((v - lo) as u32),
        _ => Err(bad_vertex(tok, lo, hi, file, line, text)),
    }
}

/// The error path of [`vertex_id`], kept out of line so the hot path stays small.
#[cold]
#[inline(never)]
fn bad_vertex(tok: &[u8], lo: u64, hi: u64, file: &str, line: usize, text: &[u8]) -> ReadError {
    match lines::parse_int(tok) {
        Int::NotNumber => not_number(file, line, text, tok, "a vertex id"),
        _ => ReadError::VertexOutOfRange {
            file: file.to_owned(),
            line,
            vertex: lines::show(tok),
            lo,
            hi,
        },
    }
}

use lines::Int;

/// The error for a token that is not a number: [`ReadError::Binary`] if the line is binary.
#[cold]
fn not_number(
    file: &str,
    line: usize,
    text: &[u8],
    tok: &[u8],
    expected: &'static str,
) -> ReadError {
    if lines::is_binary(text) {
        ReadError::Binary {
            file: file.to_owned(),
            line,
        }
    } else {
        ReadError::NotNumber {
            file: file.to_owned(),
            line,
            token: lines::show(tok),
            expected,
        }
    }
}

/// Parses a vertex-count token of a header (`p edge N M`, `rows cols nnz`, `n m`).
fn vertex_count(tok: &[u8], file: &str, line: usize, what: &str) -> Result<usize, ReadError> {
    match lines::parse_int(tok) {
        Int::Value(v) if v <= MAX_VERTICES as u64 => Ok(v as usize),
        Int::Value(_) | Int::Overflow => Err(ReadError::TooManyVertices {
            file: file.to_owned(),
            line,
            count: lines::show(tok),
        }),
        Int::Negative | Int::NotNumber => Err(ReadError::BadHeader {
            file: file.to_owned(),
            line,
            problem: format!(
                "{what} {:?} is not a non-negative integer",
                lines::show(tok)
            ),
        }),
    }
}

/// Parses an edge/entry-count token of a header.
fn edge_count(tok: &[u8], file: &str, line: usize, what: &str) -> Result<u64, ReadError> {
    match lines::parse_int(tok) {
        Int::Value(v) => Ok(v),
        _ => Err(ReadError::BadHeader {
            file: file.to_owned(),
            line,
            problem: format!(
                "{what} {:?} is not a non-negative integer",
                lines::show(tok)
            ),
        }),
    }
}

/// Vertices a graph file may have beyond two per edge line (see the [module docs](self)).
pub const ISOLATED_ALLOWANCE: u64 = 1 << 22;

/// The most vertices a file with `edges` edge lines may have.
fn vertex_limit(edges: u64) -> u64 {
    edges.saturating_mul(2).saturating_add(ISOLATED_ALLOWANCE)
}

/// Checks a header's vertex count against the data (the rule of the [module docs](self)).
fn check_declared(file: &str, line: usize, n: usize, body: &body::Piece) -> Result<(), ReadError> {
    let limit = vertex_limit(body.edges);
    if n as u64 > limit {
        return Err(ReadError::HeaderExceedsData {
            file: file.to_owned(),
            line,
            declared: n as u64,
            edges: body.edges,
            limit,
        });
    }
    Ok(())
}

/// Builds the graph from range-checked edges and, when `report` is set, adds one warning
/// for the self-loops dropped and duplicates merged.
fn build(
    file: &str,
    n: usize,
    edges: EdgeBuffer,
    body: &body::Piece,
    report: bool,
    warnings: &mut Vec<String>,
) -> Result<Graph, ReadError> {
    let graph = edges.finish(n).map_err(|e| body::oom(file, e))?;
    let self_loops = body.self_loops;
    let duplicates = body.edges - self_loops - graph.m() as u64;
    if report && (self_loops > 0 || duplicates > 0) {
        warnings.push(format!(
            "{file}: dropped {self_loops} self-loop(s) and merged {duplicates} duplicate edge(s)"
        ));
    }
    Ok(graph)
}

/// `err`, or [`ReadError::Binary`] when the line it is about is binary data rather than text.
#[cold]
fn unless_binary(text: &[u8], err: ReadError) -> ReadError {
    match (lines::is_binary(text), err.line()) {
        (true, Some(line)) => ReadError::Binary {
            file: err.file().to_owned(),
            line,
        },
        _ => err,
    }
}
