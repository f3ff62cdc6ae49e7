//! DIMACS clique format: `c` comments, `p edge N M` (or `p col N M`), `e u v` with 1-based ids.

use super::body::{self, line_end, number, skip_line, skip_space, Body, Piece};
use super::lines::{is_binary, is_space, show, LineReader, Tokens};
use super::write::{write_edges, Layout};
use super::{build, check_declared, edge_count, unless_binary, vertex_count, vertex_id, ReadError};
use crate::graph::build::EdgeBuffer;
use crate::graph::Graph;
use std::io::{self, Read, Write};

const EXPECTED_HEADER: &str = "a 'p edge N M' line before the first edge";

/// Reads a DIMACS file; see the [module docs](super) for the rules.
pub(super) fn read<R: Read>(
    lines: &mut LineReader<R>,
    file: &str,
    warnings: &mut Vec<String>,
    peak: &mut usize,
) -> Result<Graph, ReadError> {
    // The lines before the header, one at a time.
    let mut content = false;
    let (n, m, header_line) = loop {
        let Some((ln, text)) = lines.next_line(file)? else {
            if !content {
                return Err(ReadError::Empty {
                    file: file.to_owned(),
                });
            }
            return Err(ReadError::MissingHeader {
                file: file.to_owned(),
                line: lines.line_number(),
                expected: EXPECTED_HEADER,
            });
        };
        let mut tokens = Tokens::new(text);
        let Some(kind) = tokens.next() else { continue };
        content = true;
        match kind {
            b"e" => {
                return Err(ReadError::MissingHeader {
                    file: file.to_owned(),
                    line: ln,
                    expected: EXPECTED_HEADER,
                })
            }
            [b'c', ..] => continue,
            b"p" => break header(tokens, file, ln)?,
            _ => return Err(unknown_line(file, ln, text, kind)),
        }
    };
    let rules = DimacsBody {
        file,
        n: n as u64,
        header_line,
    };
    let mut edges = EdgeBuffer::with_threshold(lines.tuning.compact_at);
    let body = body::read(lines, file, &rules, &mut edges, u64::MAX)?;
    if m != body.edges {
        warnings.push(format!(
            "{file}: the header on line {header_line} declares {m} edges but {} 'e' lines were read",
            body.edges
        ));
    }
    check_declared(file, header_line, n, &body)?;
    *peak = edges.peak;
    build(file, n, edges, &body, true, warnings)
}

/// Parses the rest of a `p edge N M` line: `(N, M, line)`.
fn header(tokens: Tokens<'_>, file: &str, ln: usize) -> Result<(usize, u64, usize), ReadError> {
    let fields: Vec<&[u8]> = tokens.collect();
    let [problem, n, m] = fields[..] else {
        return Err(ReadError::BadHeader {
            file: file.to_owned(),
            line: ln,
            problem: format!("expected 'p edge N M', found {} field(s)", fields.len() + 1),
        });
    };
    if !problem.eq_ignore_ascii_case(b"edge") && !problem.eq_ignore_ascii_case(b"col") {
        return Err(ReadError::BadHeader {
            file: file.to_owned(),
            line: ln,
            problem: format!("problem type {:?} is not 'edge' or 'col'", show(problem)),
        });
    }
    let n = vertex_count(n, file, ln, "vertex count")?;
    let m = edge_count(m, file, ln, "edge count")?;
    Ok((n, m, ln))
}

#[cold]
fn unknown_line(file: &str, ln: usize, text: &[u8], kind: &[u8]) -> ReadError {
    if is_binary(text) {
        return ReadError::Binary {
            file: file.to_owned(),
            line: ln,
        };
    }
    ReadError::BadLine {
        file: file.to_owned(),
        line: ln,
        problem: format!(
            "unknown line type {:?} (expected 'c', 'p' or 'e')",
            show(kind)
        ),
    }
}

/// The lines after the header.
struct DimacsBody<'a> {
    file: &'a str,
    n: u64,
    header_line: usize,
}

impl Body for DimacsBody<'_> {
    #[inline]
    fn fast(&self, t: &[u8], out: &mut Piece, _budget: u64) -> Option<usize> {
        let mut i = 0;
        while i < t.len() {
            let j = skip_space(t, i);
            if j == t.len() {
                out.lines += 1;
                return None;
            }
            match t[j] {
                b'\n' => {
                    out.lines += 1;
                    i = j + 1;
                    continue;
                }
                b'c' => {
                    out.lines += 1;
                    i = skip_line(t, j);
                    continue;
                }
                b'e' if j + 1 < t.len() && is_space(t[j + 1]) => {}
                _ => return Some(i),
            }
            let Some((u, k)) = number(t, skip_space(t, j + 1)) else {
                return Some(i);
            };
            if k == t.len() || !is_space(t[k]) {
                return Some(i);
            }
            let Some((v, k)) = number(t, skip_space(t, k)) else {
                return Some(i);
            };
            let Some(next) = line_end(t, k) else {
                return Some(i);
            };
            if u == 0 || v == 0 || u > self.n || v > self.n {
                return Some(i);
            }
            out.edge((u - 1) as u32, (v - 1) as u32);
            out.lines += 1;
            i = next;
        }
        None
    }

    fn slow(&self, ln: usize, text: &[u8], out: &mut Piece, _budget: u64) -> Result<(), ReadError> {
        let file = self.file;
        let mut tokens = Tokens::new(text);
        let Some(kind) = tokens.next() else {
            return Ok(());
        };
        match kind {
            b"e" => {
                let (Some(a), Some(b)) = (tokens.next(), tokens.next()) else {
                    return Err(unless_binary(
                        text,
                        ReadError::PartialLine {
                            file: file.to_owned(),
                            line: ln,
                            expected: 3,
                            found: Tokens::new(text).count(),
                        },
                    ));
                };
                if tokens.next().is_some() {
                    return Err(unless_binary(text, extra_fields(file, ln, text)));
                }
                let u = vertex_id(a, 1, self.n, file, ln, text)?;
                let v = vertex_id(b, 1, self.n, file, ln, text)?;
                out.edge(u, v);
                Ok(())
            }
            [b'c', ..] => Ok(()),
            b"p" => Err(ReadError::BadHeader {
                file: file.to_owned(),
                line: ln,
                problem: format!(
                    "second 'p' line (the first is on line {})",
                    self.header_line
                ),
            }),
            _ => Err(unknown_line(file, ln, text, kind)),
        }
    }
}

#[cold]
fn extra_fields(file: &str, line: usize, text: &[u8]) -> ReadError {
    ReadError::BadLine {
        file: file.to_owned(),
        line,
        problem: format!(
            "expected 'e u v', found {} fields",
            Tokens::new(text).count()
        ),
    }
}

/// Writes `p edge n m` and one `e u v` line per edge (1-based, `u < v`).
pub(super) fn write<W: Write>(w: &mut W, graph: &Graph) -> io::Result<()> {
    let head = format!("c written by accord\np edge {} {}\n", graph.n(), graph.m());
    let layout = Layout {
        head: &head,
        prefix: b"e ",
        base: 1,
        larger_first: false,
    };
    write_edges(w, graph, &layout)
}
