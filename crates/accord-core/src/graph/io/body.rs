//! The body of a graph file (the lines after its header), read in large blocks.
//!
//! Each block of whole lines is split at newlines into pieces, parsed in parallel (rayon's
//! current pool; one piece when it has one thread or the block is small). A piece is parsed
//! by the format's *fast path*, which handles the usual lines (`u v`, `e u v`, comments,
//! blank lines) byte by byte and stops at the first line it does not recognise; that line
//! goes to the *slow path*, the format's complete rules as they were written for one line at
//! a time, which either accepts it or returns the error; then the fast path resumes. So the
//! fast path only decides lines whose meaning is plain, and every error comes from the slow
//! path with the same message as a line-by-line reader would give.
//!
//! Line numbers stay exact: pieces count their lines, and a piece that fails is parsed again
//! on its own, knowing its first line and (for MatrixMarket's entry count) how many entries
//! came before it, so the error reported is the first one in the file.

use super::lines::{is_space, LineReader};
use super::ReadError;
use crate::graph::build::EdgeBuffer;
use rayon::prelude::*;
use std::io::Read;

/// Bytes per block; the buffer of the [`LineReader`] grows to this when the body starts.
pub(super) const BLOCK: usize = 4 << 20;

/// Smallest piece worth a task of its own.
const MIN_PIECE: usize = 256 << 10;

/// What a piece of body text held (and, summed, what the whole body held).
#[derive(Default)]
pub(super) struct Piece {
    /// Edges, self-loops excluded.
    pub pairs: Vec<(u32, u32)>,
    /// Lines consumed.
    pub lines: usize,
    /// Edge lines (MatrixMarket entries), self-loops included.
    pub edges: u64,
    /// Self-loop lines (MatrixMarket diagonal entries).
    pub self_loops: u64,
    /// One more than the largest 0-based id seen (0 when none).
    pub top: u64,
    /// For edge lists: the first line whose larger id is `>=` the first line's first number,
    /// counted from the start of the piece (0-based) or, in the totals, as a 1-based line.
    pub beyond: Option<usize>,
}

impl Piece {
    /// Records one edge line (with 0-based ids).
    #[inline(always)]
    pub fn edge(&mut self, u: u32, v: u32) {
        self.edges += 1;
        let larger = u.max(v) as u64 + 1;
        if larger > self.top {
            self.top = larger;
        }
        if u == v {
            self.self_loops += 1;
        } else {
            self.pairs.push((u, v));
        }
    }
}

/// A format's body rules.
pub(super) trait Body: Sync {
    /// Parses the lines of `text` from its start until its end, or until a line the fast
    /// path does not handle, whose byte offset it returns. Records at most `budget` edges: a
    /// line that would be one more stops the fast path.
    fn fast(&self, text: &[u8], out: &mut Piece, budget: u64) -> Option<usize>;

    /// The complete rules for one line (without its `\n`), numbered `line` in the file.
    /// `budget` edges may still be recorded.
    fn slow(&self, line: usize, text: &[u8], out: &mut Piece, budget: u64)
        -> Result<(), ReadError>;
}

/// Reads the body of `lines` into `edges`, returning the totals (`pairs` empty, `beyond` a
/// 1-based line). At most `budget` edge lines are accepted.
pub(super) fn read<R: Read, B: Body>(
    lines: &mut LineReader<R>,
    file: &str,
    body: &B,
    edges: &mut EdgeBuffer,
    budget: u64,
) -> Result<Piece, ReadError> {
    lines.set_block_size(BLOCK);
    let mut total = Piece::default();
    let threads = rayon::current_num_threads();
    let line_by_line = lines.tuning.line_by_line;
    loop {
        let first_line = lines.line_number() + 1;
        let Some(block) = lines.next_block(file)? else {
            break;
        };
        let left = budget - total.edges;
        // Every edge line takes 4 bytes or more ("0 1\n"), so this reservation is an upper
        // bound and the parsers never reallocate.
        let reserve = block.len() / 4 + 1;
        let pieces = split(block, if line_by_line { 1 } else { threads });
        let block_lines = if pieces.len() == 1 {
            edges.reserve(reserve).map_err(|e| oom(file, e))?;
            let mut piece = Piece {
                pairs: std::mem::take(&mut edges.recent),
                ..Piece::default()
            };
            let run = if line_by_line {
                parse_lines(body, block, first_line, &mut piece, left)
            } else {
                parse(body, block, first_line, &mut piece, left)
            };
            edges.recent = std::mem::take(&mut piece.pairs);
            run?;
            add(&mut total, &piece, first_line);
            piece.lines
        } else {
            let parsed: Vec<Result<Piece, ReadError>> = pieces
                .par_iter()
                .map(|text| {
                    let mut piece = Piece::default();
                    piece.pairs.try_reserve(text.len() / 4 + 1).map_err(|_| {
                        oom(
                            file,
                            crate::graph::GraphError::TooLarge {
                                what: "the edges read so far",
                                bytes: (text.len() as u128 / 4 + 1) * 8,
                            },
                        )
                    })?;
                    // Line numbers are unknown here; a piece that fails is parsed again below.
                    parse(body, text, 0, &mut piece, left).map(|()| piece)
                })
                .collect();
            let mut line = first_line;
            for (text, result) in pieces.iter().zip(parsed) {
                let left = budget - total.edges;
                let piece = match result {
                    Ok(p) if p.edges <= left => p,
                    _ => {
                        // Again, alone, with the true line numbers and budget: the first error
                        // of the file is in here.
                        let mut p = Piece::default();
                        parse(body, text, line, &mut p, left)?;
                        p
                    }
                };
                edges.extend(&piece.pairs).map_err(|e| oom(file, e))?;
                add(&mut total, &piece, line);
                line += piece.lines;
            }
            line - first_line
        };
        lines.add_lines(block_lines);
        edges.maybe_compact().map_err(|e| oom(file, e))?;
    }
    Ok(total)
}

/// Adds the counts of `piece` (whose first line is `first_line`) to `total`.
fn add(total: &mut Piece, piece: &Piece, first_line: usize) {
    total.lines += piece.lines;
    total.edges += piece.edges;
    total.self_loops += piece.self_loops;
    total.top = total.top.max(piece.top);
    if total.beyond.is_none() {
        total.beyond = piece.beyond.map(|rel| first_line + rel);
    }
}

/// A [`ReadError::OutOfMemory`] for this file.
pub(super) fn oom(file: &str, source: crate::graph::GraphError) -> ReadError {
    ReadError::OutOfMemory {
        file: file.to_owned(),
        source,
    }
}

/// Splits `block` (whole lines) into pieces of whole lines for `threads` threads.
fn split(block: &[u8], threads: usize) -> Vec<&[u8]> {
    if threads <= 1 || block.len() < 2 * MIN_PIECE {
        return vec![block];
    }
    let target = (block.len() / (4 * threads)).max(MIN_PIECE);
    let mut pieces = Vec::new();
    let mut rest = block;
    while rest.len() > target + target / 2 {
        let cut = match rest[target..].iter().position(|&b| b == b'\n') {
            Some(p) => target + p + 1,
            None => rest.len(),
        };
        let (a, b) = rest.split_at(cut);
        pieces.push(a);
        rest = b;
    }
    if !rest.is_empty() {
        pieces.push(rest);
    }
    pieces
}

/// Parses one piece: fast path, with the slow path for the lines it stops at.
fn parse<B: Body>(
    body: &B,
    text: &[u8],
    first_line: usize,
    out: &mut Piece,
    budget: u64,
) -> Result<(), ReadError> {
    let mut pos = 0;
    while pos < text.len() {
        let Some(stop) = body.fast(&text[pos..], out, budget - out.edges) else {
            return Ok(());
        };
        let start = pos + stop;
        let end = text[start..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(text.len(), |p| start + p);
        body.slow(
            first_line + out.lines,
            &text[start..end],
            out,
            budget - out.edges,
        )?;
        out.lines += 1;
        pos = (end + 1).min(text.len());
    }
    Ok(())
}

/// Parses one piece with the per-line rules only (the reference the fast path must match).
fn parse_lines<B: Body>(
    body: &B,
    text: &[u8],
    first_line: usize,
    out: &mut Piece,
    budget: u64,
) -> Result<(), ReadError> {
    let mut pos = 0;
    while pos < text.len() {
        let end = text[pos..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(text.len(), |p| pos + p);
        body.slow(
            first_line + out.lines,
            &text[pos..end],
            out,
            budget - out.edges,
        )?;
        out.lines += 1;
        pos = end + 1;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Fast-path helpers

/// The first index at or after `i` that is not blank (space, tab, CR, VT, FF).
#[inline(always)]
pub(super) fn skip_space(t: &[u8], mut i: usize) -> usize {
    while i < t.len() && is_space(t[i]) {
        i += 1;
    }
    i
}

/// A decimal number of 1 to 19 digits at `i`: `(value, end)`, or `None` (no digit, or so
/// many that the slow path must judge it).
#[inline(always)]
pub(super) fn number(t: &[u8], i: usize) -> Option<(u64, usize)> {
    // Up to 7 digits followed by a non-digit, eight bytes at a time (SWAR): the usual case.
    if let Some(bytes) = t.get(i..i + 8) {
        let word = u64::from_le_bytes(bytes.try_into().unwrap());
        let sub = word.wrapping_sub(0x3030_3030_3030_3030);
        // A byte's high bit is set where it is not a digit. Borrows of the subtraction only
        // travel from a non-digit byte to later bytes, past the digit run that matters.
        let non_digit = (sub.wrapping_add(0x7676_7676_7676_7676) | sub) & 0x8080_8080_8080_8080;
        let len = (non_digit.trailing_zeros() / 8) as usize;
        if (1..8).contains(&len) {
            // The digits to the top bytes (the bytes below become leading zeros), then
            // combined pairwise: 2 digits, 4 digits, 8 digits.
            let mut v = sub << (8 * (8 - len));
            v = (v & 0x0f0f_0f0f_0f0f_0f0f).wrapping_mul(2561) >> 8;
            v = (v & 0x00ff_00ff_00ff_00ff).wrapping_mul(6_553_601) >> 16;
            v = (v & 0x0000_ffff_0000_ffff).wrapping_mul(42_949_672_960_001) >> 32;
            return Some((v, i + len));
        }
        if len == 0 {
            return None;
        }
    }
    let mut v = 0u64;
    let mut j = i;
    while j < t.len() {
        let d = t[j].wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        if j - i == 19 {
            return None;
        }
        v = v * 10 + d as u64;
        j += 1;
    }
    (j > i).then_some((v, j))
}

/// Where the line ends if only blanks follow `i`: the index after its `\n` (or the end).
#[inline(always)]
pub(super) fn line_end(t: &[u8], i: usize) -> Option<usize> {
    let j = skip_space(t, i);
    if j == t.len() {
        Some(j)
    } else if t[j] == b'\n' {
        Some(j + 1)
    } else {
        None
    }
}

/// The index after the `\n` that ends the line containing `i` (or the end).
#[inline]
pub(super) fn skip_line(t: &[u8], i: usize) -> usize {
    t[i..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(t.len(), |p| i + p + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_are_whole_lines_covering_the_block() {
        let mut block = Vec::new();
        let mut k = 0u64;
        while block.len() < 3 * MIN_PIECE {
            block.extend_from_slice(format!("{k} {}\n", k * 7).as_bytes());
            k += 1;
        }
        for threads in [1, 2, 3, 8] {
            let pieces = split(&block, threads);
            assert_eq!(pieces.concat(), block);
            assert!(pieces.iter().all(|p| p.ends_with(b"\n")));
            assert_eq!(pieces.len() == 1, threads == 1);
        }
        assert_eq!(number(b"0012 ", 0), Some((12, 4)));
        // every length on both paths (SWAR needs 8 readable bytes), every terminator
        for len in 1..=19usize {
            let digits: String = (0..len).map(|k| char::from(b'1' + (k % 9) as u8)).collect();
            let want: u64 = digits.parse().unwrap();
            for end in [" ", "\n", "\t", "x", "/", ":", "\u{ff}", ""] {
                for pad in ["", "        "] {
                    let text = format!("{digits}{end}{pad}");
                    assert_eq!(number(text.as_bytes(), 0), Some((want, len)), "{text:?}");
                }
            }
        }
        assert_eq!(number(b"/1234567", 0), None);
        assert_eq!(number(b"12345678", 0), Some((12345678, 8)));
        assert_eq!(number(b"x", 0), None);
        assert_eq!(number(b"12345678901234567890", 0), None);
        assert_eq!(line_end(b"  \r\nx", 0), Some(4));
        assert_eq!(line_end(b"  x", 0), None);
    }
}
