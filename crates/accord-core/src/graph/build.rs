//! CSR construction: a counting sort of edge endpoints, fallible allocation, and the edge
//! buffer the file readers stream into (which merges duplicates as it goes).
//!
//! The counting sort places the neighbours of each vertex in input order, so when the edges
//! arrive sorted by `(u, v)` with `u < v` (the SNAP files, and every file accord writes)
//! every row comes out sorted and nothing is sorted at all; a row that is not strictly
//! increasing is sorted and deduplicated on its own. Correct for any input, cheap for
//! sorted input.

use super::{Graph, GraphError};
use rayon::prelude::*;

/// Types whose all-zero bit pattern is a valid value (so a zeroed allocation is a vector
/// of them).
pub(crate) trait Zeroable: Copy {}
impl Zeroable for u32 {}
impl Zeroable for usize {}
impl Zeroable for (u32, u32) {}

/// A zero-filled vector of `len` elements, or [`GraphError::TooLarge`] naming `what` when
/// the allocator refuses (instead of aborting the process). The memory comes zeroed from
/// the allocator (fresh pages from the kernel for large sizes), so it is not written twice.
pub(crate) fn try_zeroed<T: Zeroable>(
    len: usize,
    what: &'static str,
) -> Result<Vec<T>, GraphError> {
    let too_large = || GraphError::TooLarge {
        what,
        bytes: len as u128 * std::mem::size_of::<T>() as u128,
    };
    if len == 0 || std::mem::size_of::<T>() == 0 {
        return Ok(Vec::new());
    }
    let layout = std::alloc::Layout::array::<T>(len).map_err(|_| too_large())?;
    // SAFETY: the layout has a non-zero size (len > 0, T not zero-sized). A null pointer is
    // the allocator's refusal; otherwise the block holds `len` zeroed `T`, a valid value of
    // each (`Zeroable`), allocated by the global allocator with `T`'s alignment, which is
    // what `Vec::from_raw_parts` requires.
    unsafe {
        let ptr = std::alloc::alloc_zeroed(layout) as *mut T;
        if ptr.is_null() {
            return Err(too_large());
        }
        Ok(Vec::from_raw_parts(ptr, len, len))
    }
}

/// Reserves room for `additional` more elements, or [`GraphError::TooLarge`].
pub(crate) fn try_grow<T>(
    v: &mut Vec<T>,
    additional: usize,
    what: &'static str,
) -> Result<(), GraphError> {
    v.try_reserve(additional).map_err(|_| GraphError::TooLarge {
        what,
        bytes: (v.len() as u128 + additional as u128) * std::mem::size_of::<T>() as u128,
    })
}

/// Something that can list its edges (more than once): the two passes of the counting sort
/// call [`EdgeSource::visit`] twice.
pub(crate) trait EdgeSource {
    /// Calls `f(u, v)` for every edge, in a fixed order.
    fn visit<F: FnMut(u32, u32)>(&self, f: F);
}

impl EdgeSource for [(u32, u32)] {
    #[inline]
    fn visit<F: FnMut(u32, u32)>(&self, mut f: F) {
        for &(u, v) in self {
            f(u, v);
        }
    }
}

/// Two slices, one after the other.
pub(crate) struct Chain<'a>(pub &'a [(u32, u32)], pub &'a [(u32, u32)]);

impl EdgeSource for Chain<'_> {
    #[inline]
    fn visit<F: FnMut(u32, u32)>(&self, mut f: F) {
        self.0.visit(&mut f);
        self.1.visit(&mut f);
    }
}

/// A cloneable iterator, walked once per pass.
pub(crate) struct IterSource<I>(pub I);

impl<I: Iterator<Item = (u32, u32)> + Clone> EdgeSource for IterSource<I> {
    #[inline]
    fn visit<F: FnMut(u32, u32)>(&self, mut f: F) {
        for (u, v) in self.0.clone() {
            f(u, v);
        }
    }
}

/// Builds the CSR graph on `n` vertices from edges whose endpoints are all `< n` (checked by
/// the caller). Self-loops are dropped, duplicates merged, either direction accepted.
///
/// # Errors
/// [`GraphError::TooLarge`] when an array cannot be allocated.
pub(crate) fn csr<S: EdgeSource + ?Sized>(n: usize, edges: &S) -> Result<Graph, GraphError> {
    // count[x + 2] = degree of x; after the prefix sum count[x + 1] is where row x starts,
    // and after the scatter (which advances it) where it ends, i.e. where row x + 1 starts.
    let mut count: Vec<usize> = try_zeroed(n + 2, "the vertex offsets")?;
    let mut total = 0usize;
    edges.visit(|u, v| {
        if u != v {
            count[u as usize + 2] += 1;
            count[v as usize + 2] += 1;
            total += 2;
        }
    });
    for i in 2..n + 2 {
        count[i] += count[i - 1];
    }
    let mut adj: Vec<u32> = try_zeroed(total, "the adjacency lists")?;
    if total <= DIRECT {
        edges.visit(|u, v| {
            if u != v {
                let (a, b) = (u as usize + 1, v as usize + 1);
                adj[count[a]] = v;
                count[a] += 1;
                adj[count[b]] = u;
                count[b] += 1;
            }
        });
    } else {
        scatter_in_buckets(n, edges, &mut count, &mut adj, total)?;
    }
    count.truncate(n + 1);
    Ok(finish_rows(count, adj))
}

/// Adjacency entries up to which the rows are filled straight from the edges: the array is
/// then small enough (1 MiB) for its random writes to stay in cache.
const DIRECT: usize = 1 << 18;

/// Fills the rows of a large graph in two cache-friendly passes instead of one pass of
/// random writes over the whole adjacency array: the entries `(x, y)` are first grouped by
/// ranges of `x` (some hundred groups, each written sequentially), then each group is placed
/// into its rows, which lie together in a region that fits in cache. Order within a row is
/// the input order, as with the direct fill.
fn scatter_in_buckets<S: EdgeSource + ?Sized>(
    n: usize,
    edges: &S,
    count: &mut [usize],
    adj: &mut [u32],
    total: usize,
) -> Result<(), GraphError> {
    // About 128 groups of consecutive vertices.
    let shift = (usize::BITS - (n / 128).leading_zeros()) as usize;
    let groups = (n >> shift) + 1;
    let mut cursor = vec![0usize; groups + 1];
    for (x, window) in count[1..n + 2].windows(2).enumerate() {
        cursor[(x >> shift) + 1] += window[1] - window[0];
    }
    for g in 1..=groups {
        cursor[g] += cursor[g - 1];
    }
    let bounds = cursor.clone();
    let mut grouped: Vec<(u32, u32)> = try_zeroed(total, "the adjacency lists (grouping)")?;
    edges.visit(|u, v| {
        if u != v {
            let (a, b) = ((u as usize) >> shift, (v as usize) >> shift);
            grouped[cursor[a]] = (u, v);
            cursor[a] += 1;
            grouped[cursor[b]] = (v, u);
            cursor[b] += 1;
        }
    });
    for g in 0..groups {
        for &(x, y) in &grouped[bounds[g]..bounds[g + 1]] {
            let slot = &mut count[x as usize + 1];
            adj[*slot] = y;
            *slot += 1;
        }
    }
    Ok(())
}

/// Whether `pairs` is strictly increasing with `u < v` in every pair: a simple graph's edges
/// listed once each in order (the SNAP files; every file accord writes).
fn is_sorted_upper(pairs: &[(u32, u32)]) -> bool {
    pairs.iter().all(|&(u, v)| u < v) && pairs.windows(2).all(|w| w[0] < w[1])
}

/// [`csr`] for edges that [`is_sorted_upper`]: row `x` is its smaller neighbours (from the
/// pairs `(u, x)`, in increasing `u`), then its larger ones (the run of pairs `(x, v)`, copied
/// as they are). Only the smaller neighbours need moving across the array, and they are
/// grouped first as in [`scatter_in_buckets`]; no row needs sorting or deduplication.
fn csr_sorted(n: usize, pairs: &[(u32, u32)]) -> Result<Graph, GraphError> {
    // count[x + 2] = degree of x, lower[x] = its smaller neighbours
    let mut count: Vec<usize> = try_zeroed(n + 2, "the vertex offsets")?;
    let mut lower: Vec<u32> = try_zeroed(n, "the vertex offsets")?;
    for &(u, v) in pairs {
        // `u` only grows along the pairs, so only `lower` takes scattered increments
        count[u as usize + 2] += 1;
        lower[v as usize] += 1;
    }
    for (c, &l) in count[2..].iter_mut().zip(&lower) {
        *c += l as usize;
    }
    for i in 2..n + 2 {
        count[i] += count[i - 1];
    }
    // offsets[x] = where row x starts, offsets[n] = the end
    let mut offsets = count;
    offsets.remove(0);
    offsets.truncate(n + 1);
    let total = 2 * pairs.len();
    let mut adj: Vec<u32> = try_zeroed(total, "the adjacency lists")?;
    // Larger neighbours: each run of pairs (x, *) lands after the smaller neighbours of x.
    let mut k = 0;
    while k < pairs.len() {
        let x = pairs[k].0 as usize;
        let mut end = k + 1;
        while end < pairs.len() && pairs[end].0 as usize == x {
            end += 1;
        }
        let at = offsets[x] + lower[x] as usize;
        for (slot, p) in adj[at..at + (end - k)].iter_mut().zip(&pairs[k..end]) {
            *slot = p.1;
        }
        k = end;
    }
    // Smaller neighbours: grouped by ranges of x, then placed (offsets[x] is the cursor).
    let shift = (usize::BITS - (n / 128).leading_zeros()) as usize;
    let groups = (n >> shift) + 1;
    let mut cursor = vec![0usize; groups + 1];
    for &(_, v) in pairs {
        cursor[(v as usize >> shift) + 1] += 1;
    }
    for g in 1..=groups {
        cursor[g] += cursor[g - 1];
    }
    let bounds = cursor.clone();
    let mut grouped: Vec<(u32, u32)> = try_zeroed(pairs.len(), "the adjacency lists (grouping)")?;
    for &(u, v) in pairs {
        let g = v as usize >> shift;
        grouped[cursor[g]] = (v, u);
        cursor[g] += 1;
    }
    for g in 0..groups {
        for &(x, y) in &grouped[bounds[g]..bounds[g + 1]] {
            let slot = &mut offsets[x as usize];
            adj[*slot] = y;
            *slot += 1;
        }
    }
    drop(grouped);
    for (o, &l) in offsets.iter_mut().zip(&lower) {
        *o -= l as usize;
    }
    Ok(Graph { offsets, adj })
}

/// Sorts the rows that are not strictly increasing and, if any had duplicates, compacts.
fn finish_rows(mut offsets: Vec<usize>, mut adj: Vec<u32>) -> Graph {
    let n = offsets.len() - 1;
    let mut duplicates = false;
    for v in 0..n {
        let row = &mut adj[offsets[v]..offsets[v + 1]];
        if !row.windows(2).all(|w| w[0] < w[1]) {
            row.sort_unstable();
            duplicates |= row.windows(2).any(|w| w[0] == w[1]);
        }
    }
    if duplicates {
        let mut write = 0usize;
        let mut lo = 0usize;
        for v in 0..n {
            let hi = offsets[v + 1];
            let mut last = u32::MAX;
            for k in lo..hi {
                let w = adj[k];
                if w != last {
                    adj[write] = w;
                    write += 1;
                    last = w;
                }
            }
            offsets[v + 1] = write;
            lo = hi;
        }
        adj.truncate(write);
        adj.shrink_to_fit();
    }
    Graph { offsets, adj }
}

/// Where a reader puts edges as it parses them. Self-loops are never stored (the reader
/// counts them). When the buffer has grown past a threshold it is compacted: pairs are put
/// in `(min, max)` order, sorted and merged into the sorted distinct set kept so far, so that
/// memory follows the number of distinct edges, not the number of lines (a file repeating
/// one edge a billion times costs what one edge costs, plus the threshold).
pub(crate) struct EdgeBuffer {
    /// Sorted, distinct, `u < v`.
    distinct: Vec<(u32, u32)>,
    /// As read (either direction, maybe repeated), since the last compaction.
    pub(crate) recent: Vec<(u32, u32)>,
    compact_at: usize,
    /// The most pairs held at once, as seen between blocks (for tests).
    pub(crate) peak: usize,
}

/// Pairs held before the first compaction (128 MiB): files with fewer edge lines are never
/// compacted, so the common case pays nothing for it.
pub(crate) const COMPACT_AT: usize = 1 << 24;

impl EdgeBuffer {
    /// A buffer compacting at `threshold` pairs (small in tests, to exercise compaction).
    pub(crate) fn with_threshold(threshold: usize) -> EdgeBuffer {
        EdgeBuffer {
            distinct: Vec::new(),
            recent: Vec::new(),
            compact_at: threshold.max(1),
            peak: 0,
        }
    }

    /// Makes room for `additional` more pairs in [`EdgeBuffer::recent`].
    pub(crate) fn reserve(&mut self, additional: usize) -> Result<(), GraphError> {
        try_grow(&mut self.recent, additional, "the edges read so far")
    }

    /// Appends pairs parsed elsewhere.
    pub(crate) fn extend(&mut self, pairs: &[(u32, u32)]) -> Result<(), GraphError> {
        self.reserve(pairs.len())?;
        self.recent.extend_from_slice(pairs);
        Ok(())
    }

    /// Compacts if the buffer has passed its threshold; call between blocks.
    pub(crate) fn maybe_compact(&mut self) -> Result<(), GraphError> {
        self.peak = self.peak.max(self.distinct.len() + self.recent.len());
        if self.recent.len() < self.compact_at {
            return Ok(());
        }
        let mut recent = std::mem::take(&mut self.recent);
        for p in recent.iter_mut() {
            if p.0 > p.1 {
                *p = (p.1, p.0);
            }
        }
        recent.par_sort_unstable();
        recent.dedup();
        let mut merged = Vec::new();
        try_grow(
            &mut merged,
            self.distinct.len() + recent.len(),
            "the distinct edges",
        )?;
        let (a, b) = (&self.distinct, &recent);
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            let next = if a[i] <= b[j] {
                i += 1;
                a[i - 1]
            } else {
                j += 1;
                b[j - 1]
            };
            if merged.last() != Some(&next) {
                merged.push(next);
            }
        }
        for &p in a[i..].iter().chain(&b[j..]) {
            if merged.last() != Some(&p) {
                merged.push(p);
            }
        }
        self.distinct = merged;
        self.compact_at = self.compact_at.max(2 * self.distinct.len());
        // keep the buffer's capacity for the next blocks
        recent.clear();
        self.recent = recent;
        Ok(())
    }

    /// The graph on `n` vertices (every stored id is `< n`).
    pub(crate) fn finish(self, n: usize) -> Result<Graph, GraphError> {
        let EdgeBuffer {
            distinct, recent, ..
        } = self;
        if distinct.is_empty() {
            if is_sorted_upper(&recent) {
                csr_sorted(n, &recent)
            } else {
                csr(n, &recent[..])
            }
        } else {
            csr(n, &Chain(&distinct, &recent))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compaction_merges_repeats_and_keeps_the_graph() {
        let mut edges = Vec::new();
        for k in 0..500u32 {
            edges.push((k % 7, (k * 3) % 11));
            edges.push((1, 2));
        }
        let want = Graph::from_edges(11, edges.iter().copied()).unwrap();
        let mut buf = EdgeBuffer::with_threshold(16);
        for chunk in edges.chunks(10) {
            buf.extend(
                &chunk
                    .iter()
                    .copied()
                    .filter(|p| p.0 != p.1)
                    .collect::<Vec<_>>(),
            )
            .unwrap();
            buf.maybe_compact().unwrap();
            assert!(buf.recent.len() + buf.distinct.len() <= 2 * 77 + 32);
        }
        assert_eq!(buf.finish(11).unwrap(), want);
    }

    #[test]
    fn grouped_fill_equals_direct_fill() {
        // large enough for the grouped path, with repeats, loops, both directions, and a
        // prefix sorted like a SNAP file
        let n = 70_000u32;
        let mut edges: Vec<(u32, u32)> = (0..n - 1).map(|v| (v, v + 1)).collect();
        let mut x = 12345u64;
        for _ in 0..300_000 {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let (u, v) = ((x >> 33) as u32 % n, (x >> 13) as u32 % n);
            edges.push((u, v));
        }
        let g = csr(n as usize, &edges[..]).unwrap();
        let mut want: Vec<(u32, u32)> = edges
            .iter()
            .filter(|e| e.0 != e.1)
            .map(|&(u, v)| (u.min(v), u.max(v)))
            .collect();
        want.sort_unstable();
        want.dedup();
        assert!(2 * edges.len() > DIRECT);
        assert_eq!(g.edges().collect::<Vec<_>>(), want);
        for v in 0..n {
            assert!(g.neighbors(v).windows(2).all(|w| w[0] < w[1]));
        }
    }

    #[test]
    fn sorted_input_takes_the_copying_path_and_gives_the_same_graph() {
        for (n, draws) in [(1usize, 0usize), (2, 1), (50, 300), (20_000, 120_000)] {
            let mut x = n as u64;
            let mut edges: Vec<(u32, u32)> = (0..draws)
                .map(|_| {
                    x = x
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    ((x >> 33) as u32 % n as u32, (x >> 13) as u32 % n as u32)
                })
                .filter(|e| e.0 != e.1)
                .map(|(u, v)| (u.min(v), u.max(v)))
                .collect();
            edges.sort_unstable();
            edges.dedup();
            assert!(is_sorted_upper(&edges));
            let fast = csr_sorted(n, &edges).unwrap();
            let general = csr(n, &edges[..]).unwrap();
            assert_eq!(fast, general);
            assert_eq!(fast.edges().collect::<Vec<_>>(), edges);
        }
        assert!(!is_sorted_upper(&[(0, 1), (0, 1)]));
        assert!(!is_sorted_upper(&[(1, 0)]));
        assert!(!is_sorted_upper(&[(0, 2), (0, 1)]));
    }

    #[test]
    fn allocation_failure_is_an_error() {
        let err = try_zeroed::<usize>(usize::MAX / 4, "x").unwrap_err();
        assert!(
            matches!(err, GraphError::TooLarge { what: "x", .. }),
            "{err}"
        );
    }
}
