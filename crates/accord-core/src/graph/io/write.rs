//! The one edge writer behind all three formats.

use crate::graph::Graph;
use std::io::{self, Write};

/// Flush threshold of the output block.
const BLOCK: usize = 1 << 20;

/// How the edge lines of a format look.
pub(super) struct Layout<'a> {
    /// Everything before the first edge line (comments and header), newline-terminated.
    pub head: &'a str,
    /// Written before each edge (`"e "` for DIMACS).
    pub prefix: &'a [u8],
    /// Added to every id (1 for the 1-based formats).
    pub base: u32,
    /// Write each edge `u < v` as `v u` (MatrixMarket's lower triangle).
    pub larger_first: bool,
}

/// Writes `layout.head`, then every edge once, assembling the output in large blocks.
pub(super) fn write_edges<W: Write>(w: &mut W, graph: &Graph, layout: &Layout) -> io::Result<()> {
    let mut out = Vec::with_capacity(BLOCK + 64);
    out.extend_from_slice(layout.head.as_bytes());
    for (u, v) in graph.edges() {
        let (a, b) = if layout.larger_first { (v, u) } else { (u, v) };
        out.extend_from_slice(layout.prefix);
        push_decimal(&mut out, a as u64 + layout.base as u64);
        out.push(b' ');
        push_decimal(&mut out, b as u64 + layout.base as u64);
        out.push(b'\n');
        if out.len() >= BLOCK {
            w.write_all(&out)?;
            out.clear();
        }
    }
    w.write_all(&out)?;
    w.flush()
}

/// Appends the decimal digits of `x` (what `write!` does, without its formatting machinery).
#[inline]
fn push_decimal(out: &mut Vec<u8>, mut x: u64) {
    let mut digits = [0u8; 20];
    let mut i = digits.len();
    loop {
        i -= 1;
        digits[i] = b'0' + (x % 10) as u8;
        x /= 10;
        if x == 0 {
            break;
        }
    }
    out.extend_from_slice(&digits[i..]);
}

#[cfg(test)]
mod tests {
    #[test]
    fn decimals() {
        for x in [0u64, 7, 10, 99, 4_294_967_295, u64::MAX] {
            let mut out = Vec::new();
            super::push_decimal(&mut out, x);
            assert_eq!(out, x.to_string().into_bytes());
        }
    }
}
