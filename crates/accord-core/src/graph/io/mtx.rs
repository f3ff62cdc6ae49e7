//! MatrixMarket coordinate format, read as the graph of the matrix's nonzero pattern.

use super::body::{self, line_end, number, skip_line, skip_space, Body, Piece};
use super::lines::{is_binary, is_real, is_space, parse_int, show, Int, LineReader, Tokens};
use super::write::{write_edges, Layout};
use super::{
    build, check_declared, edge_count, not_number, unless_binary, vertex_count, vertex_id,
    ReadError,
};
use crate::graph::build::EdgeBuffer;
use crate::graph::Graph;
use std::io::{self, Read, Write};

/// What an entry line carries after `i j`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Field {
    Pattern,
    Real,
    Integer,
}

/// Reads a MatrixMarket file; see the [module docs](super) for the rules.
pub(super) fn read<R: Read>(
    lines: &mut LineReader<R>,
    file: &str,
    peak: &mut usize,
) -> Result<Graph, ReadError> {
    let field = banner(lines, file)?;
    // The size line: first line after the banner that is neither blank nor a comment.
    let (n, nnz) = loop {
        let Some((ln, text)) = lines.next_line(file)? else {
            return Err(ReadError::MissingHeader {
                file: file.to_owned(),
                line: lines.line_number() + 1,
                expected: "a size line 'rows cols nnz'",
            });
        };
        let fields: Vec<&[u8]> = Tokens::new(text).collect();
        match fields[..] {
            [] => continue,
            [first, ..] if first[0] == b'%' => continue,
            [rows, cols, nnz] => {
                let rows = vertex_count(rows, file, ln, "row count")?;
                let cols = vertex_count(cols, file, ln, "column count")?;
                if rows != cols {
                    return Err(ReadError::BadHeader {
                        file: file.to_owned(),
                        line: ln,
                        problem: format!(
                            "the matrix is {rows} x {cols}; an adjacency matrix must be square"
                        ),
                    });
                }
                break (rows, edge_count(nnz, file, ln, "entry count")?);
            }
            _ => {
                if is_binary(text) {
                    return Err(ReadError::Binary {
                        file: file.to_owned(),
                        line: ln,
                    });
                }
                return Err(ReadError::BadHeader {
                    file: file.to_owned(),
                    line: ln,
                    problem: format!(
                        "expected a size line 'rows cols nnz', found {} field(s)",
                        fields.len()
                    ),
                });
            }
        }
    };
    let size_line = lines.line_number();
    let rules = MtxBody {
        file,
        n: n as u64,
        nnz,
        field,
    };
    let mut edges = EdgeBuffer::with_threshold(lines.tuning.compact_at);
    let body = body::read(lines, file, &rules, &mut edges, nnz)?;
    if body.edges < nnz {
        return Err(ReadError::Truncated {
            file: file.to_owned(),
            line: lines.line_number() + 1,
            expected: nnz,
            found: body.edges,
        });
    }
    check_declared(file, size_line, n, &body)?;
    // The diagonal is dropped silently: a matrix's diagonal is not a graph's self-loop.
    *peak = edges.peak;
    build(file, n, edges, &body, false, &mut Vec::new())
}

/// The entry lines after the size line.
struct MtxBody<'a> {
    file: &'a str,
    n: u64,
    nnz: u64,
    field: Field,
}

/// Whether `tok` is a number in the plainest decimal notation (`-12`, `3.25`, `1.5e-3`),
/// which [`is_real`] certainly accepts; other spellings go to the slow path.
#[inline]
fn plain_real(tok: &[u8]) -> bool {
    let mut i = usize::from(matches!(tok.first(), Some(b'+' | b'-')));
    let digits = |i: &mut usize| {
        let s = *i;
        while *i < tok.len() && tok[*i].is_ascii_digit() {
            *i += 1;
        }
        *i > s
    };
    if !digits(&mut i) {
        return false;
    }
    if i < tok.len() && tok[i] == b'.' {
        i += 1;
        if !digits(&mut i) {
            return false;
        }
    }
    if i < tok.len() && matches!(tok[i], b'e' | b'E') {
        i += 1;
        if i < tok.len() && matches!(tok[i], b'+' | b'-') {
            i += 1;
        }
        if !digits(&mut i) {
            return false;
        }
    }
    i == tok.len()
}

impl Body for MtxBody<'_> {
    #[inline]
    fn fast(&self, t: &[u8], out: &mut Piece, budget: u64) -> Option<usize> {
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
                b'%' => {
                    out.lines += 1;
                    i = skip_line(t, j);
                    continue;
                }
                _ => {}
            }
            if out.edges >= budget {
                return Some(i);
            }
            let Some((u, k)) = number(t, j) else {
                return Some(i);
            };
            if k == t.len() || !is_space(t[k]) {
                return Some(i);
            }
            let Some((v, mut k)) = number(t, skip_space(t, k)) else {
                return Some(i);
            };
            if self.field != Field::Pattern {
                if k == t.len() || !is_space(t[k]) {
                    return Some(i);
                }
                let s = skip_space(t, k);
                let mut e = s;
                while e < t.len() && !is_space(t[e]) && t[e] != b'\n' {
                    e += 1;
                }
                let tok = &t[s..e];
                let ok = match self.field {
                    Field::Integer => parse_int(tok) != Int::NotNumber,
                    _ => plain_real(tok),
                };
                if !ok {
                    return Some(i);
                }
                k = e;
            }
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

    fn slow(&self, ln: usize, text: &[u8], out: &mut Piece, budget: u64) -> Result<(), ReadError> {
        let (file, field) = (self.file, self.field);
        let width = if field == Field::Pattern { 2 } else { 3 };
        let mut tokens = Tokens::new(text);
        let Some(a) = tokens.next() else {
            return Ok(());
        };
        if a[0] == b'%' {
            return Ok(());
        }
        if budget == 0 {
            return Err(ReadError::TooManyEntries {
                file: file.to_owned(),
                line: ln,
                expected: self.nnz,
            });
        }
        let b = tokens.next();
        let value = if width == 3 { tokens.next() } else { None };
        let (Some(b), true) = (b, width == 2 || value.is_some()) else {
            return Err(unless_binary(
                text,
                ReadError::PartialLine {
                    file: file.to_owned(),
                    line: ln,
                    expected: width,
                    found: Tokens::new(text).count(),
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
                        "expected {width} fields in an entry, found {}",
                        Tokens::new(text).count()
                    ),
                },
            ));
        }
        let u = vertex_id(a, 1, self.n, file, ln, text)?;
        let v = vertex_id(b, 1, self.n, file, ln, text)?;
        if let Some(value) = value {
            check_value(value, field, file, ln, text)?;
        }
        out.edge(u, v);
        Ok(())
    }
}

/// Parses the banner line `%%MatrixMarket matrix coordinate <field> <symmetry>`.
fn banner<R: Read>(lines: &mut LineReader<R>, file: &str) -> Result<Field, ReadError> {
    // Blank lines before the banner are tolerated; a file of nothing else is empty.
    let (ln, text) = loop {
        match lines.next_line(file)? {
            None => {
                return Err(ReadError::Empty {
                    file: file.to_owned(),
                })
            }
            Some((_, text)) if Tokens::new(text).next().is_none() => continue,
            Some((ln, text)) => break (ln, text.to_vec()),
        }
    };
    let text = &text[..];
    let fields: Vec<String> = Tokens::new(text)
        .map(|t| show(t).to_ascii_lowercase())
        .collect();
    if fields.first().map(String::as_str) != Some("%%matrixmarket") {
        if is_binary(text) {
            return Err(ReadError::Binary {
                file: file.to_owned(),
                line: ln,
            });
        }
        return Err(ReadError::MissingHeader {
            file: file.to_owned(),
            line: ln,
            expected: "the banner '%%MatrixMarket matrix coordinate <field> <symmetry>'",
        });
    }
    let bad = |problem: String| ReadError::BadHeader {
        file: file.to_owned(),
        line: ln,
        problem,
    };
    let [_, object, format, field, symmetry] = &fields[..] else {
        return Err(bad(format!(
            "the banner has {} fields, expected 5",
            fields.len()
        )));
    };
    if object != "matrix" {
        return Err(bad(format!("object {object:?} is not 'matrix'")));
    }
    if format != "coordinate" {
        return Err(bad(format!(
            "format {format:?} is not supported (only 'coordinate')"
        )));
    }
    let field = match field.as_str() {
        "pattern" => Field::Pattern,
        "real" => Field::Real,
        "integer" => Field::Integer,
        _ => {
            return Err(bad(format!(
                "field {field:?} is not supported (pattern, real or integer)"
            )))
        }
    };
    match symmetry.as_str() {
        "symmetric" | "general" | "skew-symmetric" => Ok(field),
        _ => Err(bad(format!(
            "symmetry {symmetry:?} is not supported (symmetric, general or skew-symmetric)"
        ))),
    }
}

/// A value must be numeric (an integer for `integer` matrices); it is otherwise ignored.
fn check_value(
    tok: &[u8],
    field: Field,
    file: &str,
    line: usize,
    text: &[u8],
) -> Result<(), ReadError> {
    let ok = match field {
        Field::Integer => parse_int(tok) != Int::NotNumber,
        _ => is_real(tok),
    };
    if ok {
        Ok(())
    } else if field == Field::Integer {
        Err(not_number(file, line, text, tok, "an integer value"))
    } else {
        Err(not_number(file, line, text, tok, "a real value"))
    }
}

/// Writes a `pattern symmetric` matrix with one lower-triangle entry per edge.
pub(super) fn write<W: Write>(w: &mut W, graph: &Graph) -> io::Result<()> {
    let head = format!(
        "%%MatrixMarket matrix coordinate pattern symmetric\n% written by accord\n{n} {n} {m}\n",
        n = graph.n(),
        m = graph.m()
    );
    let layout = Layout {
        head: &head,
        prefix: b"",
        base: 1,
        larger_first: true,
    };
    write_edges(w, graph, &layout)
}
