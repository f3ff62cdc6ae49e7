//! Whitespace edge lists with `#`/`%` comments and an optional `n m` header (SNAP format).

use super::lines::{parse_int, show, Int, LineReader, Tokens};
use super::write::{write_edges, Layout};
use super::{build, not_number, unless_binary, vertex_count, vertex_id, ReadError};
use crate::graph::{Graph, MAX_VERTICES};
use std::io::{self, Read, Write};

/// The first data line, kept aside until the rest of the file says whether it is the header.
struct FirstLine {
    line: usize,
    /// Its two tokens as written.
    a: Vec<u8>,
    b: Vec<u8>,
    /// The same as numbers (`u64::MAX` for a token too large for `u64`).
    x: u64,
    y: u64,
}

/// Reads an edge list; see the [module docs](super) for the header rule.
pub(super) fn read<R: Read>(
    lines: &mut LineReader<R>,
    file: &str,
    warnings: &mut Vec<String>,
) -> Result<Graph, ReadError> {
    // Ids beyond this would need more than MAX_VERTICES vertices.
    let hi = MAX_VERTICES as u64 - 1;
    let mut first: Option<FirstLine> = None;
    let mut edges: Vec<(u32, u32)> = Vec::new();
    let mut max_id: Option<u32> = None;
    let mut self_loops = 0usize;
    // The first line with an id >= the first line's first number, which rules out the header.
    let mut beyond: Option<usize> = None;
    while let Some((ln, text)) = lines.next_line(file)? {
        let mut tokens = Tokens::new(text);
        let Some(a) = tokens.next() else { continue };
        if a[0] == b'#' || a[0] == b'%' {
            continue;
        }
        let Some(b) = tokens.next() else {
            return Err(unless_binary(
                text,
                ReadError::PartialLine {
                    file: file.to_owned(),
                    line: ln,
                    expected: 2,
                    found: 1,
                },
            ));
        };
        if tokens.next().is_some() {
            return Err(unless_binary(
                text,
                ReadError::BadLine {
                    file: file.to_owned(),
                    line: ln,
                    problem: format!(
                        "expected 2 vertex ids, found {} fields",
                        Tokens::new(text).count()
                    ),
                },
            ));
        }
        let Some(FirstLine { x: bound, .. }) = first else {
            let number = |tok: &[u8]| match parse_int(tok) {
                Int::Value(x) => Ok(x),
                Int::Overflow => Ok(u64::MAX),
                Int::NotNumber => Err(not_number(file, ln, text, tok, "a vertex id")),
                Int::Negative => Err(ReadError::VertexOutOfRange {
                    file: file.to_owned(),
                    line: ln,
                    vertex: show(tok),
                    lo: 0,
                    hi,
                }),
            };
            let (x, y) = (number(a)?, number(b)?);
            first = Some(FirstLine {
                line: ln,
                a: a.to_vec(),
                b: b.to_vec(),
                x,
                y,
            });
            edges.reserve(super::reserve_hint(y));
            continue;
        };
        let u = vertex_id(a, 0, hi, file, ln, text)?;
        let v = vertex_id(b, 0, hi, file, ln, text)?;
        let larger = u.max(v);
        if max_id.is_none_or(|m| larger > m) {
            max_id = Some(larger);
        }
        if larger as u64 >= bound && beyond.is_none() {
            beyond = Some(ln);
        }
        self_loops += (u == v) as usize;
        edges.push((u, v));
    }
    let Some(FirstLine {
        line: first_line,
        a,
        b,
        x,
        y,
    }) = first
    else {
        return Err(ReadError::Empty {
            file: file.to_owned(),
        });
    };
    let following = edges.len() as u64;
    let is_header = beyond.is_none() && (following > 0 || y == 0);
    let n = if is_header {
        let n = vertex_count(&a, file, first_line, "vertex count")?;
        if y != following {
            warnings.push(format!(
                "{file}: the header 'n m' on line {first_line} declares {y} edges but {following} \
                 edge lines follow (if line {first_line} is an edge, the file has no header and \
                 this reading is wrong)"
            ));
        }
        n
    } else {
        let u = vertex_id(&a, 0, hi, file, first_line, &a)?;
        let v = vertex_id(&b, 0, hi, file, first_line, &b)?;
        if y == following && x > 0 {
            warnings.push(format!(
                "{file}: line {first_line} looks like an 'n m' header ({y} edge lines follow) \
                 but line {} names vertex >= {x}; it was read as an edge",
                beyond.unwrap_or(first_line)
            ));
        }
        let larger = u.max(v);
        if max_id.is_none_or(|m| larger > m) {
            max_id = Some(larger);
        }
        self_loops += (u == v) as usize;
        edges.push((u, v));
        max_id.map_or(0, |m| m as usize + 1)
    };
    Ok(build(file, n, edges, self_loops, true, warnings))
}

/// Writes a `#` comment, the header `n m` and one `u v` line per edge (0-based, `u < v`).
pub(super) fn write<W: Write>(w: &mut W, graph: &Graph) -> io::Result<()> {
    let head = format!(
        "# written by accord: undirected, 0-based ids, each edge once (u < v)\n{} {}\n",
        graph.n(),
        graph.m()
    );
    let layout = Layout {
        head: &head,
        prefix: b"",
        base: 0,
        larger_first: false,
    };
    write_edges(w, graph, &layout)
}
