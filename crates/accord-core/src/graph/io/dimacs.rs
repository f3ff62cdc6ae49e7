//! DIMACS clique format: `c` comments, `p edge N M` (or `p col N M`), `e u v` with 1-based ids.

use super::lines::{is_binary, show, LineReader, Tokens};
use super::write::{write_edges, Layout};
use super::{build, edge_count, reserve_hint, unless_binary, vertex_count, vertex_id, ReadError};
use crate::graph::Graph;
use std::io::{self, Read, Write};

const EXPECTED_HEADER: &str = "a 'p edge N M' line before the first edge";

/// Reads a DIMACS file; see the [module docs](super) for the rules.
pub(super) fn read<R: Read>(
    lines: &mut LineReader<R>,
    file: &str,
    warnings: &mut Vec<String>,
) -> Result<Graph, ReadError> {
    // (n, declared m, header line)
    let mut header: Option<(usize, u64, usize)> = None;
    let mut edges: Vec<(u32, u32)> = Vec::new();
    let mut self_loops = 0usize;
    let mut content = false;
    while let Some((ln, text)) = lines.next_line(file)? {
        let mut tokens = Tokens::new(text);
        let Some(kind) = tokens.next() else { continue };
        content = true;
        match kind {
            b"e" => {
                let Some((n, _, _)) = header else {
                    return Err(ReadError::MissingHeader {
                        file: file.to_owned(),
                        line: ln,
                        expected: EXPECTED_HEADER,
                    });
                };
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
                let u = vertex_id(a, 1, n as u64, file, ln, text)?;
                let v = vertex_id(b, 1, n as u64, file, ln, text)?;
                self_loops += (u == v) as usize;
                edges.push((u, v));
            }
            [b'c', ..] => continue,
            b"p" => {
                if let Some((_, _, first)) = header {
                    return Err(ReadError::BadHeader {
                        file: file.to_owned(),
                        line: ln,
                        problem: format!("second 'p' line (the first is on line {first})"),
                    });
                }
                let fields: Vec<&[u8]> = tokens.collect();
                let [problem, n, m] = fields[..] else {
                    return Err(ReadError::BadHeader {
                        file: file.to_owned(),
                        line: ln,
                        problem: format!(
                            "expected 'p edge N M', found {} field(s)",
                            fields.len() + 1
                        ),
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
                edges.reserve(reserve_hint(m));
                header = Some((n, m, ln));
            }
            _ => {
                if is_binary(text) {
                    return Err(ReadError::Binary {
                        file: file.to_owned(),
                        line: ln,
                    });
                }
                return Err(unless_binary(
                    text,
                    ReadError::BadLine {
                        file: file.to_owned(),
                        line: ln,
                        problem: format!(
                            "unknown line type {:?} (expected 'c', 'p' or 'e')",
                            show(kind)
                        ),
                    },
                ));
            }
        }
    }
    let Some((n, m, header_line)) = header else {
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
    if m != edges.len() as u64 {
        warnings.push(format!(
            "{file}: the header on line {header_line} declares {m} edges but {} 'e' lines were read",
            edges.len()
        ));
    }
    Ok(build(file, n, edges, self_loops, true, warnings))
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
