//! Whitespace edge lists with `#`/`%` comments and an optional `n m` header (SNAP format).

use super::body::{self, line_end, number, skip_line, skip_space, Body, Piece};
use super::lines::{is_space, parse_int, show, Int, LineReader, Tokens};
use super::write::{write_edges, Layout};
use super::{build, check_declared, not_number, unless_binary, vertex_count, vertex_id, ReadError};
use crate::graph::build::EdgeBuffer;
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
    peak: &mut usize,
) -> Result<Graph, ReadError> {
    // Ids beyond this would need more than MAX_VERTICES vertices.
    let hi = MAX_VERTICES as u64 - 1;
    // The first data line, one line at a time.
    let first = loop {
        let Some((ln, text)) = lines.next_line(file)? else {
            return Err(ReadError::Empty {
                file: file.to_owned(),
            });
        };
        let mut tokens = Tokens::new(text);
        let Some(a) = tokens.next() else { continue };
        if a[0] == b'#' || a[0] == b'%' {
            continue;
        }
        let (a, b) = two_ids(file, ln, text, a, tokens)?;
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
        break FirstLine {
            line: ln,
            a: a.to_vec(),
            b: b.to_vec(),
            x,
            y,
        };
    };
    let rules = EdgeListBody {
        file,
        bound: first.x,
    };
    let mut edges = EdgeBuffer::with_threshold(lines.tuning.compact_at);
    let mut body = body::read(lines, file, &rules, &mut edges, u64::MAX)?;
    let FirstLine {
        line: first_line,
        a,
        b,
        x,
        y,
    } = first;
    let following = body.edges;
    let beyond = body.beyond;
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
        check_declared(file, first_line, n, &body)?;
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
        edges.reserve(1).map_err(|e| body::oom(file, e))?;
        body.pairs = std::mem::take(&mut edges.recent);
        body.edge(u, v);
        edges.recent = std::mem::take(&mut body.pairs);
        let limit = super::vertex_limit(body.edges);
        if body.top > limit {
            return Err(ReadError::IdsExceedData {
                file: file.to_owned(),
                needed: body.top,
                edges: body.edges,
                limit,
            });
        }
        body.top as usize
    };
    *peak = edges.peak;
    build(file, n, edges, &body, true, warnings)
}

/// The two tokens of an edge line, or the error for a line with fewer or more.
fn two_ids<'a>(
    file: &str,
    ln: usize,
    text: &[u8],
    a: &'a [u8],
    mut tokens: Tokens<'a>,
) -> Result<(&'a [u8], &'a [u8]), ReadError> {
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
    Ok((a, b))
}

/// The lines after the first data line.
struct EdgeListBody<'a> {
    file: &'a str,
    /// The first line's first number: a line naming an id this large rules out the header.
    bound: u64,
}

/// Largest vertex id of an edge list.
const HI: u64 = MAX_VERTICES as u64 - 1;

impl EdgeListBody<'_> {
    #[inline(always)]
    fn record(&self, u: u32, v: u32, out: &mut Piece) {
        if out.beyond.is_none() && u.max(v) as u64 >= self.bound {
            out.beyond = Some(out.lines);
        }
        out.edge(u, v);
    }
}

impl Body for EdgeListBody<'_> {
    #[inline]
    fn fast(&self, t: &[u8], out: &mut Piece, _budget: u64) -> Option<usize> {
        // The counters live in locals (registers) for the loop and are stored once at the end.
        let (mut lines, mut edges, mut loops, mut top) = (0usize, 0u64, 0u64, out.top);
        let mut beyond = out.beyond;
        let bound = self.bound;
        let base = out.lines;
        let pairs = &mut out.pairs;
        let mut i = 0;
        let mut stop = None;
        while i < t.len() {
            let j = skip_space(t, i);
            if j == t.len() {
                lines += 1;
                break;
            }
            match t[j] {
                b'\n' => {
                    lines += 1;
                    i = j + 1;
                    continue;
                }
                b'#' | b'%' => {
                    lines += 1;
                    i = skip_line(t, j);
                    continue;
                }
                _ => {}
            }
            let parsed = number(t, j).and_then(|(u, k)| {
                if k == t.len() || !is_space(t[k]) {
                    return None;
                }
                let (v, k) = number(t, skip_space(t, k))?;
                let next = line_end(t, k)?;
                (u <= HI && v <= HI).then_some((u as u32, v as u32, next))
            });
            let Some((u, v, next)) = parsed else {
                stop = Some(i);
                break;
            };
            let larger = u.max(v) as u64;
            if beyond.is_none() && larger >= bound {
                beyond = Some(base + lines);
            }
            top = top.max(larger + 1);
            edges += 1;
            if u == v {
                loops += 1;
            } else {
                pairs.push((u, v));
            }
            lines += 1;
            i = next;
        }
        out.lines += lines;
        out.edges += edges;
        out.self_loops += loops;
        out.top = top;
        out.beyond = beyond;
        stop
    }

    fn slow(&self, ln: usize, text: &[u8], out: &mut Piece, _budget: u64) -> Result<(), ReadError> {
        let file = self.file;
        let mut tokens = Tokens::new(text);
        let Some(a) = tokens.next() else {
            return Ok(());
        };
        if a[0] == b'#' || a[0] == b'%' {
            return Ok(());
        }
        let (a, b) = two_ids(file, ln, text, a, tokens)?;
        let u = vertex_id(a, 0, HI, file, ln, text)?;
        let v = vertex_id(b, 0, HI, file, ln, text)?;
        self.record(u, v, out);
        Ok(())
    }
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
