//! MatrixMarket coordinate format, read as the graph of the matrix's nonzero pattern.

use super::lines::{is_binary, is_real, parse_int, show, Int, LineReader, Tokens};
use super::write::{write_edges, Layout};
use super::{
    build, edge_count, not_number, reserve_hint, unless_binary, vertex_count, vertex_id, ReadError,
};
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
pub(super) fn read<R: Read>(lines: &mut LineReader<R>, file: &str) -> Result<Graph, ReadError> {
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
    let width = if field == Field::Pattern { 2 } else { 3 };
    let mut edges: Vec<(u32, u32)> = Vec::with_capacity(reserve_hint(nnz));
    let mut self_loops = 0usize;
    let mut found = 0u64;
    while let Some((ln, text)) = lines.next_line(file)? {
        let mut tokens = Tokens::new(text);
        let Some(a) = tokens.next() else { continue };
        if a[0] == b'%' {
            continue;
        }
        if found == nnz {
            return Err(ReadError::TooManyEntries {
                file: file.to_owned(),
                line: ln,
                expected: nnz,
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
        let u = vertex_id(a, 1, n as u64, file, ln, text)?;
        let v = vertex_id(b, 1, n as u64, file, ln, text)?;
        if let Some(value) = value {
            check_value(value, field, file, ln, text)?;
        }
        found += 1;
        // The diagonal is dropped silently: a matrix's diagonal is not a graph's self-loop.
        self_loops += (u == v) as usize;
        edges.push((u, v));
    }
    if found < nnz {
        return Err(ReadError::Truncated {
            file: file.to_owned(),
            line: lines.line_number() + 1,
            expected: nnz,
            found,
        });
    }
    Ok(build(file, n, edges, self_loops, false, &mut Vec::new()))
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
