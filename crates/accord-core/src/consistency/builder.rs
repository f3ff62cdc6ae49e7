//! The parallel consistency-graph builder.
//!
//! The pairs `i < j` are visited row by row. Rows are cut into chunks of about equal pair
//! count that rayon processes in parallel; inside a chunk, blocks of [`BuildSettings::row_block`]
//! rows sweep the columns in tiles of [`BuildSettings::col_tile`] associations, so a tile's
//! coordinates stay in L1/L2 while every row of the block reads them. Each chunk keeps its own
//! edge buffer (column ids per row, plus weights) and the chunks are concatenated in row
//! order, so the edges come out in lexicographic `(i, j)` order whatever the thread count.
//! Beyond the output edges, memory is O(N + chunks · row_block · col_tile): no N × N matrix
//! and no list of all N(N−1)/2 pairwise quantities (as TEASER++ and MAC keep).

use super::{ConsistencyError, Invariant};
use crate::graph::Graph;
use crate::monitor::Monitor;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Largest accepted thread count (a pool is created per call; more threads than this is a
/// mistake, and creating them would take minutes).
pub const MAX_THREADS: usize = 1024;

/// Settings of [`build_graph`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BuildSettings {
    /// Worker threads; `None` (default) uses rayon's global pool, `Some(t)` a pool of
    /// `1 <= t <= MAX_THREADS`.
    pub threads: Option<usize>,
    /// Keep the weights of the edges ([`ConsistencyGraph::weights`]). Default `false`.
    pub weighted: bool,
    /// Rows that share a column tile. Default 8; `>= 1`.
    pub row_block: usize,
    /// Columns per tile. Default 1024 (48 KiB of coordinates for two point sets); `>= 1`.
    pub col_tile: usize,
}

impl Default for BuildSettings {
    fn default() -> Self {
        BuildSettings {
            threads: None,
            weighted: false,
            row_block: 8,
            col_tile: 1024,
        }
    }
}

impl BuildSettings {
    /// Checks the ranges documented on the fields.
    ///
    /// # Errors
    /// [`ConsistencyError::InvalidSetting`] naming the first bad field.
    pub fn validate(&self) -> Result<(), ConsistencyError> {
        let bad = |name, value: usize, reason| {
            Err(ConsistencyError::InvalidSetting {
                name,
                value: value as f64,
                reason,
            })
        };
        if let Some(t) = self.threads {
            if t == 0 || t > MAX_THREADS {
                return bad("threads", t, "must be in 1..=1024 (or None for all cores)");
            }
        }
        if self.row_block == 0 {
            return bad("row_block", 0, "must be >= 1");
        }
        if self.col_tile == 0 {
            return bad("col_tile", 0, "must be >= 1");
        }
        Ok(())
    }
}

/// A consistency graph and, when asked for, the weight of each edge.
#[derive(Clone, Debug, PartialEq)]
pub struct ConsistencyGraph {
    /// One vertex per association, one edge per consistent pair.
    pub graph: Graph,
    /// `weights[k]` is the weight of the k-th edge of `graph.edges()` (lexicographic
    /// `(u, v)`, `u < v`); `None` unless [`BuildSettings::weighted`].
    pub weights: Option<Vec<f64>>,
    /// Seconds spent testing pairs (the parallel sweep).
    pub seconds_pairs: f64,
    /// Seconds spent assembling the CSR graph from the edge buffers.
    pub seconds_graph: f64,
}

/// The edges found in rows `first..first + counts.len()`.
struct Chunk {
    first: usize,
    counts: Vec<u32>,
    cols: Vec<u32>,
    weights: Vec<f64>,
}

impl Chunk {
    fn edges(&self) -> impl Iterator<Item = (u32, u32)> + Clone + '_ {
        let mut start = 0usize;
        self.counts.iter().enumerate().flat_map(move |(r, &c)| {
            let i = (self.first + r) as u32;
            let row = &self.cols[start..start + c as usize];
            start += c as usize;
            row.iter().map(move |&j| (i, j))
        })
    }
}

/// Builds the consistency graph of `inv`: an edge `{i, j}` for every pair with
/// `inv.score(i, j) > 0`.
///
/// # Errors
/// [`ConsistencyError::TooFew`] if `inv` has fewer than 2 associations,
/// [`ConsistencyError::TooMany`] past `u32` vertex ids, an invalid setting, or
/// [`ConsistencyError::ThreadPool`].
///
/// # Complexity
/// O(N²) score evaluations split over the threads. O(N + m) memory for m edges, at peak
/// about 16 bytes per edge (an 8-byte edge list while the 8-byte-per-edge CSR graph is
/// built; the sweep's 4-byte column buffers are freed before), plus 16 per edge when
/// weighted. N = 30,000 with m = 25.5 M edges peaks at about 0.5 GB.
///
/// # Example
/// ```
/// use accord_core::consistency::{build_graph, BuildSettings, DistanceSettings, PairwiseDistance};
/// let src = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [3.0, 0.0, 0.0]];
/// let dst = [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 2.0, 0.0]];
/// let inv = PairwiseDistance::new(&src, &dst, &DistanceSettings::gaussian(0.5, 0.5)).unwrap();
/// let settings = BuildSettings { weighted: true, threads: Some(2), ..Default::default() };
/// let cg = build_graph(&inv, &settings).unwrap();
/// assert_eq!(cg.graph.edges().collect::<Vec<_>>(), vec![(0, 1)]);
/// assert_eq!(cg.weights, Some(vec![1.0]));
/// ```
pub fn build_graph<I: Invariant + ?Sized>(
    inv: &I,
    settings: &BuildSettings,
) -> Result<ConsistencyGraph, ConsistencyError> {
    build_graph_monitored(inv, settings, None, &Monitor::new())
}

/// [`build_graph`] under a time limit and a caller's [`Monitor`]: the sweep checks both
/// after each block of rows, and reports the pairs it has tested to `monitor` (its
/// [`Monitor::fraction`] is the fraction of the `N (N − 1) / 2` pairs done).
///
/// # Errors
/// As [`build_graph`], and [`ConsistencyError::TimeLimit`] when `time_limit` passes before
/// the graph is built, [`ConsistencyError::Stopped`] when `monitor` is stopped.
///
/// # Example
/// ```
/// use accord_core::consistency::{build_graph_monitored, BuildSettings, DistanceSettings, PairwiseDistance};
/// use accord_core::monitor::Monitor;
/// let src = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [3.0, 0.0, 0.0]];
/// let inv = PairwiseDistance::new(&src, &src, &DistanceSettings::binary(0.1)).unwrap();
/// let m = Monitor::new();
/// let cg = build_graph_monitored(&inv, &BuildSettings::default(), None, &m).unwrap();
/// assert_eq!((cg.graph.m(), m.fraction()), (3, Some(1.0)));
/// ```
pub fn build_graph_monitored<I: Invariant + ?Sized>(
    inv: &I,
    settings: &BuildSettings,
    time_limit: Option<Duration>,
    monitor: &Monitor,
) -> Result<ConsistencyGraph, ConsistencyError> {
    settings.validate()?;
    let n = inv.len();
    if n < 2 {
        return Err(ConsistencyError::TooFew { n });
    }
    if n > crate::graph::MAX_VERTICES {
        return Err(ConsistencyError::TooMany {
            n,
            max: crate::graph::MAX_VERTICES,
        });
    }
    let limits = Limits {
        deadline: time_limit.map(|d| Instant::now() + d),
        monitor,
    };
    let pairs = (n as u64) * (n as u64 - 1) / 2;
    monitor.set_total(pairs);
    let run = || build_in_pool(inv, settings, &limits);
    let built = crate::parallel::with_threads(settings.threads, run).map_err(|e| {
        ConsistencyError::ThreadPool {
            threads: settings.threads.unwrap_or(0),
            reason: e.to_string(),
        }
    })?;
    built.ok_or_else(|| {
        if monitor.is_stopped() {
            ConsistencyError::Stopped
        } else {
            ConsistencyError::TimeLimit {
                limit: time_limit.map_or(0.0, |d| d.as_secs_f64()),
                fraction: monitor.fraction().unwrap_or(0.0),
                pairs,
            }
        }
    })
}

/// When a build must give up: a deadline and the caller's stop request.
struct Limits<'a> {
    deadline: Option<Instant>,
    monitor: &'a Monitor,
}

impl Limits<'_> {
    fn expired(&self) -> bool {
        self.monitor.is_stopped() || self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}

/// The graph, or `None` if `limits` expired first.
fn build_in_pool<I: Invariant + ?Sized>(
    inv: &I,
    settings: &BuildSettings,
    limits: &Limits<'_>,
) -> Option<ConsistencyGraph> {
    let n = inv.len();
    let t0 = Instant::now();
    let chunks: Vec<Chunk> = row_chunks(n, 256)
        .into_par_iter()
        .map(|(lo, hi)| sweep(inv, lo, hi, settings, limits))
        .collect::<Option<Vec<Chunk>>>()?;
    // Assembling the CSR graph is O(N + m) and not interruptible: start it only in time.
    if limits.expired() {
        return None;
    }
    let seconds_pairs = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    // Flatten the chunks into one edge array in parallel: `Graph::from_edges` walks its input
    // twice, and a slice iterator is several times faster to walk than nested row iterators.
    let m: usize = chunks.iter().map(|c| c.cols.len()).sum();
    let mut edges = vec![(0u32, 0u32); m];
    let mut parts = Vec::with_capacity(chunks.len());
    let mut rest = edges.as_mut_slice();
    for c in &chunks {
        let (head, tail) = rest.split_at_mut(c.cols.len());
        parts.push((c, head));
        rest = tail;
    }
    parts.into_par_iter().for_each(|(c, out)| {
        for (slot, e) in out.iter_mut().zip(c.edges()) {
            *slot = e;
        }
    });
    let weights = settings.weighted.then(|| {
        let mut w = Vec::with_capacity(m);
        for c in &chunks {
            w.extend_from_slice(&c.weights);
        }
        w
    });
    // the chunk buffers are no longer needed: free them before the CSR graph is allocated
    drop(chunks);
    let graph =
        Graph::from_edges(n, edges.iter().copied()).expect("edge ids are < n <= MAX_VERTICES");
    drop(edges);
    Some(ConsistencyGraph {
        graph,
        weights,
        seconds_pairs,
        seconds_graph: t1.elapsed().as_secs_f64(),
    })
}

/// Splits rows `0..n` into about `target` ranges of about equal pair count (row `i` has
/// `n − 1 − i` pairs). The cut does not affect the output order, only the load balance.
fn row_chunks(n: usize, target: usize) -> Vec<(usize, usize)> {
    let total = n * (n - 1) / 2;
    let per = total.div_ceil(target).max(1);
    let mut out = Vec::with_capacity(target + 1);
    let (mut lo, mut acc) = (0usize, 0usize);
    for i in 0..n {
        acc += n - 1 - i;
        if acc >= per {
            out.push((lo, i + 1));
            lo = i + 1;
            acc = 0;
        }
    }
    if lo < n {
        out.push((lo, n));
    }
    out
}

/// Tests the pairs of rows `lo..hi` (tiled), returning their edges in `(i, j)` order, or
/// `None` if `limits` expire first (checked after each block of rows: a block is at most
/// `row_block · N` pairs, milliseconds even at N = 10⁶).
fn sweep<I: Invariant + ?Sized>(
    inv: &I,
    lo: usize,
    hi: usize,
    st: &BuildSettings,
    limits: &Limits<'_>,
) -> Option<Chunk> {
    let n = inv.len();
    let (rb, ct) = (st.row_block, st.col_tile);
    let mut chunk = Chunk {
        first: lo,
        counts: Vec::with_capacity(hi - lo),
        cols: Vec::new(),
        weights: Vec::new(),
    };
    let mut buf = vec![0.0f64; ct];
    let mut idx = vec![0u32; ct];
    let mut wbuf = vec![0.0f64; ct];
    let mut rows: Vec<(Vec<u32>, Vec<f64>)> = vec![(Vec::new(), Vec::new()); rb];
    let mut b0 = lo;
    while b0 < hi {
        if limits.expired() {
            return None;
        }
        let b1 = (b0 + rb).min(hi);
        let mut t0 = b0 + 1;
        while t0 < n {
            let t1 = (t0 + ct).min(n);
            for i in b0..b1 {
                let j0 = t0.max(i + 1);
                if j0 >= t1 {
                    continue;
                }
                let out = &mut buf[..t1 - j0];
                inv.score_row(i, j0, out);
                // Branch-free compaction of the consistent columns (densities of 5-50 % make
                // a branch per pair mispredict often).
                let mut cnt = 0usize;
                for (k, &s) in out.iter().enumerate() {
                    idx[cnt] = (j0 + k) as u32;
                    wbuf[cnt] = s;
                    cnt += usize::from(s > 0.0);
                }
                let (cols, ws) = &mut rows[i - b0];
                cols.extend_from_slice(&idx[..cnt]);
                if st.weighted {
                    ws.extend_from_slice(&wbuf[..cnt]);
                }
            }
            t0 = t1;
        }
        for (cols, ws) in rows.iter_mut().take(b1 - b0) {
            chunk.counts.push(cols.len() as u32);
            chunk.cols.append(cols);
            chunk.weights.append(ws);
        }
        // Row i has n − 1 − i pairs: rows b0..b1 have (b1 − b0)(2n − 1 − b0 − b1) / 2.
        let block = (b1 - b0) as u64 * (2 * n as u64 - 1 - b0 as u64 - b1 as u64) / 2;
        limits.monitor.advance(block);
        b0 = b1;
    }
    Some(chunk)
}

/// The naive reference: every pair `i < j` in order on one thread, `inv.score` directly.
/// For tests and for checking a custom [`Invariant::score_row`].
///
/// # Errors
/// [`ConsistencyError::TooFew`] or [`ConsistencyError::TooMany`], as [`build_graph`].
///
/// # Complexity
/// O(N²) time on one thread.
pub fn reference_graph<I: Invariant + ?Sized>(
    inv: &I,
) -> Result<(Graph, Vec<f64>), ConsistencyError> {
    let n = inv.len();
    if n < 2 {
        return Err(ConsistencyError::TooFew { n });
    }
    if n > crate::graph::MAX_VERTICES {
        return Err(ConsistencyError::TooMany {
            n,
            max: crate::graph::MAX_VERTICES,
        });
    }
    let mut edges = Vec::new();
    let mut weights = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let s = inv.score(i, j);
            if s > 0.0 {
                edges.push((i as u32, j as u32));
                weights.push(s);
            }
        }
    }
    let g = Graph::from_edges(n, edges).expect("ids < n");
    Ok((g, weights))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_cover_all_rows() {
        for n in [2, 3, 10, 1000] {
            let c = row_chunks(n, 7);
            assert_eq!(c[0].0, 0);
            assert_eq!(c.last().unwrap().1, n);
            assert!(c.windows(2).all(|w| w[0].1 == w[1].0 && w[0].0 < w[0].1));
        }
    }
}
