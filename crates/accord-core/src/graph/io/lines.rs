//! Byte-level line reading and token parsing shared by the readers.
//!
//! The readers never build `String`s for data lines: a [`LineReader`] hands out `&[u8]` slices
//! of its own buffer, [`Tokens`] splits them on ASCII whitespace, and [`parse_int`] turns a
//! token into an integer. This keeps parsing a small part of the time to read a 10 M edge file.

use super::ReadError;
use std::io::{self, Read};

/// Initial buffer size. Large reads amortise the cost of the gzip decoder and system calls.
const BUF_SIZE: usize = 1 << 20;

/// Longest line accepted. A longer "line" is almost surely binary data with no newlines; the
/// limit keeps such input from growing the buffer without bound.
pub(crate) const MAX_LINE: usize = 64 << 20;

/// The UTF-8 byte-order mark some editors put at the start of a text file; skipped.
const BOM: &[u8] = b"\xef\xbb\xbf";

/// Reads lines from a byte stream without copying them out of its buffer.
pub(crate) struct LineReader<R> {
    inner: R,
    buf: Vec<u8>,
    start: usize,
    end: usize,
    eof: bool,
    line: usize,
    /// A read error met while peeking, reported when the lines before it have been read.
    deferred: Option<io::Error>,
    /// How the body is read (tests compare the fast path with the line-by-line rules).
    pub(crate) tuning: super::Tuning,
}

impl<R: Read> LineReader<R> {
    pub(crate) fn new(inner: R) -> Self {
        LineReader {
            inner,
            buf: vec![0; BUF_SIZE],
            start: 0,
            end: 0,
            eof: false,
            line: 0,
            deferred: None,
            tuning: super::Tuning::default(),
        }
    }

    /// The buffered bytes that have not been returned as lines yet, after reading until at
    /// least `want` bytes are buffered or the input ends. Used for content sniffing. A read
    /// error is kept and reported by [`LineReader::next_line`] once the lines before it are
    /// read, so that it carries the right line number.
    pub(crate) fn peek(&mut self, want: usize) -> &[u8] {
        while self.end - self.start < want.min(MAX_LINE) && !self.eof && self.deferred.is_none() {
            if let Err(e) = self.read_more() {
                self.deferred = Some(e);
            }
        }
        &self.buf[self.start..self.end]
    }

    /// The next line (without its `\n`) and its 1-based number, or `None` at the end.
    ///
    /// # Errors
    /// [`ReadError::Stream`] when the underlying reader fails (an OS error, a corrupt or
    /// truncated gzip stream) or a line is longer than [`MAX_LINE`].
    pub(crate) fn next_line(&mut self, file: &str) -> Result<Option<(usize, &[u8])>, ReadError> {
        let mut searched = 0;
        loop {
            let pending = &self.buf[self.start + searched..self.end];
            if let Some(p) = pending.iter().position(|&b| b == b'\n') {
                let mut s = self.start;
                let e = s + searched + p;
                self.start = e + 1;
                self.line += 1;
                if self.line == 1 && self.buf[s..e].starts_with(BOM) {
                    s += BOM.len();
                }
                return Ok(Some((self.line, &self.buf[s..e])));
            }
            searched = self.end - self.start;
            if self.eof {
                if self.start == self.end {
                    return Ok(None);
                }
                let mut s = self.start;
                self.start = self.end;
                self.line += 1;
                if self.line == 1 && self.buf[s..self.end].starts_with(BOM) {
                    s += BOM.len();
                }
                return Ok(Some((self.line, &self.buf[s..self.end])));
            }
            if searched >= MAX_LINE {
                return Err(ReadError::Stream {
                    file: file.to_owned(),
                    line: self.line + 1,
                    source: io::Error::new(
                        io::ErrorKind::InvalidData,
                        format!("line longer than {} MiB (binary data?)", MAX_LINE >> 20),
                    ),
                });
            }
            self.fill(file)?;
        }
    }

    /// Grows the buffer to at least `size` bytes: the body readers parse large blocks.
    pub(crate) fn set_block_size(&mut self, size: usize) {
        if self.buf.len() < size {
            self.buf.resize(size, 0);
        }
    }

    /// The next run of whole lines: everything buffered up to and including the last `\n`
    /// (or the rest of the input at its end), after filling the buffer. `None` at the end.
    /// The line counter is not advanced: the caller counts the lines of the block and reports
    /// them with [`LineReader::add_lines`] before asking for the next one.
    ///
    /// # Errors
    /// As [`LineReader::next_line`]; a read error is reported after the whole lines read
    /// before it have been handed out, so that it carries the right line number.
    pub(crate) fn next_block(&mut self, file: &str) -> Result<Option<&[u8]>, ReadError> {
        loop {
            if self.start > 0 {
                self.buf.copy_within(self.start..self.end, 0);
                self.end -= self.start;
                self.start = 0;
            }
            while !self.eof && self.deferred.is_none() && self.end < self.buf.len() {
                match self.inner.read(&mut self.buf[self.end..]) {
                    Ok(0) => self.eof = true,
                    Ok(k) => self.end += k,
                    Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                    Err(e) => self.deferred = Some(e),
                }
            }
            let s = self.start;
            let pending = &self.buf[s..self.end];
            if let Some(p) = pending.iter().rposition(|&b| b == b'\n') {
                self.start = s + p + 1;
                return Ok(Some(&self.buf[s..s + p + 1]));
            }
            if self.eof {
                if s == self.end {
                    return Ok(None);
                }
                self.start = self.end;
                return Ok(Some(&self.buf[s..self.end]));
            }
            if self.deferred.is_some() {
                return self.fill(file).map(|()| None);
            }
            if pending.len() >= MAX_LINE {
                return Err(ReadError::Stream {
                    file: file.to_owned(),
                    line: self.line + 1,
                    source: io::Error::new(
                        io::ErrorKind::InvalidData,
                        format!("line longer than {} MiB (binary data?)", MAX_LINE >> 20),
                    ),
                });
            }
            let len = self.buf.len();
            self.buf.resize(len * 2, 0);
        }
    }

    /// Counts `k` more lines as read (the lines of a block from [`LineReader::next_block`]).
    pub(crate) fn add_lines(&mut self, k: usize) {
        self.line += k;
    }

    /// Number of the last line returned (0 before the first).
    pub(crate) fn line_number(&self) -> usize {
        self.line
    }

    /// Reads more input, or reports the deferred error, as a [`ReadError::Stream`].
    fn fill(&mut self, file: &str) -> Result<(), ReadError> {
        match self.deferred.take().map_or_else(|| self.read_more(), Err) {
            Ok(()) => Ok(()),
            Err(source) => Err(ReadError::Stream {
                file: file.to_owned(),
                line: self.line + 1,
                source,
            }),
        }
    }

    /// Moves the unread tail to the front, grows the buffer if it is full, reads once.
    fn read_more(&mut self) -> io::Result<()> {
        if self.start > 0 {
            self.buf.copy_within(self.start..self.end, 0);
            self.end -= self.start;
            self.start = 0;
        }
        if self.end == self.buf.len() {
            let len = self.buf.len();
            self.buf.resize(len * 2, 0);
        }
        loop {
            match self.inner.read(&mut self.buf[self.end..]) {
                Ok(0) => {
                    self.eof = true;
                    return Ok(());
                }
                Ok(k) => {
                    self.end += k;
                    return Ok(());
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            }
        }
    }
}

/// Splits a line into tokens separated by ASCII whitespace (space, tab, CR, VT, FF).
pub(crate) struct Tokens<'a> {
    line: &'a [u8],
    pos: usize,
}

impl<'a> Tokens<'a> {
    pub(crate) fn new(line: &'a [u8]) -> Self {
        Tokens { line, pos: 0 }
    }
}

#[inline]
pub(crate) fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | 0x0b | 0x0c)
}

impl<'a> Iterator for Tokens<'a> {
    type Item = &'a [u8];

    #[inline]
    fn next(&mut self) -> Option<&'a [u8]> {
        let line = self.line;
        let mut i = self.pos;
        while i < line.len() && is_space(line[i]) {
            i += 1;
        }
        if i == line.len() {
            self.pos = i;
            return None;
        }
        let s = i;
        while i < line.len() && !is_space(line[i]) {
            i += 1;
        }
        self.pos = i;
        Some(&line[s..i])
    }
}

/// An integer token, classified.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Int {
    /// A non-negative value that fits `u64`.
    Value(u64),
    /// A well-formed negative integer (other than `-0`).
    Negative,
    /// Digits only, but more than `u64` holds.
    Overflow,
    /// Not an integer at all.
    NotNumber,
}

/// Parses an optionally signed decimal integer token.
#[inline]
pub(crate) fn parse_int(tok: &[u8]) -> Int {
    let (negative, digits) = match tok.first() {
        Some(b'-') => (true, &tok[1..]),
        Some(b'+') => (false, &tok[1..]),
        _ => (false, tok),
    };
    if digits.is_empty() {
        return Int::NotNumber;
    }
    let mut value: u64 = 0;
    let mut overflow = false;
    for &b in digits {
        let d = b.wrapping_sub(b'0');
        if d > 9 {
            return Int::NotNumber;
        }
        match value.checked_mul(10).and_then(|x| x.checked_add(d as u64)) {
            Some(x) => value = x,
            None => overflow = true,
        }
    }
    match (negative, overflow) {
        (true, _) if overflow || value != 0 => Int::Negative,
        (_, true) => Int::Overflow,
        _ => Int::Value(value),
    }
}

/// Whether a token is a decimal number (integer, decimal or scientific notation, `inf`/`nan`
/// excluded): what MatrixMarket `real` values must be.
pub(crate) fn is_real(tok: &[u8]) -> bool {
    let finite_chars = tok
        .iter()
        .all(|&b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'));
    finite_chars
        && std::str::from_utf8(tok)
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
            .is_some()
}

/// A token as text for an error message (lossy for invalid UTF-8, shortened if very long).
pub(crate) fn show(tok: &[u8]) -> String {
    const LIMIT: usize = 40;
    let s = String::from_utf8_lossy(&tok[..tok.len().min(LIMIT)]).into_owned();
    if tok.len() > LIMIT {
        format!("{s}...")
    } else {
        s
    }
}

/// Whether a line looks like binary data rather than text: invalid UTF-8, or control bytes
/// other than whitespace. Only called on the error path.
pub(crate) fn is_binary(line: &[u8]) -> bool {
    std::str::from_utf8(line).is_err()
        || line
            .iter()
            .any(|&b| (b < 0x20 && !is_space(b)) || b == 0x7f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers() {
        assert_eq!(parse_int(b"0"), Int::Value(0));
        assert_eq!(parse_int(b"+17"), Int::Value(17));
        assert_eq!(parse_int(b"-0"), Int::Value(0));
        assert_eq!(parse_int(b"-3"), Int::Negative);
        assert_eq!(parse_int(b"18446744073709551615"), Int::Value(u64::MAX));
        assert_eq!(parse_int(b"18446744073709551616"), Int::Overflow);
        assert_eq!(parse_int(b"-18446744073709551616"), Int::Negative);
        for bad in [&b""[..], b"-", b"1x", b"x1", b"1.0", b"1e3"] {
            assert_eq!(parse_int(bad), Int::NotNumber, "{bad:?}");
        }
        assert!(is_real(b"-1.5e-3") && is_real(b"2") && !is_real(b"nan") && !is_real(b"1,5"));
    }

    #[test]
    fn lines_across_buffer_refills() {
        // a reader that returns one byte at a time exercises every refill path
        struct Slow<'a>(&'a [u8]);
        impl Read for Slow<'_> {
            fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
                if self.0.is_empty() || out.is_empty() {
                    return Ok(0);
                }
                out[0] = self.0[0];
                self.0 = &self.0[1..];
                Ok(1)
            }
        }
        let mut r = LineReader::new(Slow(b"a b\r\n\n  c\td  \nlast"));
        let mut got = Vec::new();
        while let Some((n, line)) = r.next_line("x").unwrap() {
            got.push((n, Tokens::new(line).map(|t| t.to_vec()).collect::<Vec<_>>()));
        }
        let want: Vec<(usize, Vec<Vec<u8>>)> = vec![
            (1, vec![b"a".to_vec(), b"b".to_vec()]),
            (2, vec![]),
            (3, vec![b"c".to_vec(), b"d".to_vec()]),
            (4, vec![b"last".to_vec()]),
        ];
        assert_eq!(got, want);
        assert_eq!(r.line_number(), 4);
    }
}
