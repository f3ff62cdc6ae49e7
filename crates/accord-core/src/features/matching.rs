//! Nearest-neighbour matching of descriptors: top-k, mutual, Lowe's ratio test.

use super::{in_pool, invalid, FeatureError};
use crate::monitor::Monitor;
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use kiddo::SquaredEuclidean;
use rayon::prelude::*;
use std::num::NonZeroUsize;

/// How nearest descriptors are found. Both give the same neighbours (up to exact ties).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MatchMethod {
    /// The exhaustive search (measured faster than the k-d tree on FPFH: 33-D descriptors
    /// leave a tree little to prune). Default.
    Auto,
    /// kiddo's immutable k-d tree; only for width 33, else [`FeatureError::InvalidSetting`].
    KdTree,
    /// Exhaustive: every source against every target, O(N_s N_t D), exact and any width; one
    /// pass over the distance matrix serves both directions of the mutual test.
    BruteForce,
}

/// Settings of [`match_descriptors`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MatchSettings {
    /// Candidates per source descriptor, `>= 1`. Default 1.
    pub k: usize,
    /// Keep `(s, t)` only if `s` is also among the `k` nearest sources of `t`. Default `true`.
    pub mutual: bool,
    /// Lowe's ratio test: keep the r-th neighbour only if `d_r < ratio · d_{k+1}` (Euclidean
    /// distances; for `k = 1` the classic `d_1 < ratio · d_2`). `None` (default) is off;
    /// `Some(r)` needs `0 < r <= 1` and at least `k + 1` targets.
    pub ratio: Option<f64>,
    /// Search method. Default [`MatchMethod::Auto`].
    pub method: MatchMethod,
    /// Worker threads; `None` (default) uses rayon's global pool.
    pub threads: Option<usize>,
}

impl Default for MatchSettings {
    fn default() -> Self {
        MatchSettings {
            k: 1,
            mutual: true,
            ratio: None,
            method: MatchMethod::Auto,
            threads: None,
        }
    }
}

impl MatchSettings {
    /// Checks the ranges documented on the fields.
    ///
    /// # Errors
    /// [`FeatureError::InvalidSetting`] naming the first bad field.
    pub fn validate(&self) -> Result<(), FeatureError> {
        if self.k == 0 {
            return Err(invalid("k", 0.0, "must be >= 1"));
        }
        if let Some(r) = self.ratio {
            if !(r > 0.0 && r <= 1.0) {
                return Err(invalid("ratio", r, "must be in (0, 1]"));
            }
        }
        if let Some(t) = self.threads {
            if t == 0 || t > crate::consistency::MAX_THREADS {
                return Err(invalid("threads", t as f64, "must be in 1..=1024"));
            }
        }
        Ok(())
    }
}

/// Matched descriptor pairs.
#[derive(Clone, Debug, PartialEq)]
pub struct Matches {
    /// `(source, target)` index pairs, by source, then by rank (nearest first).
    pub pairs: Vec<(u32, u32)>,
    /// Euclidean descriptor distance of each pair.
    pub distances: Vec<f64>,
}

const KD_DIM: usize = 33;

/// Matches row-major descriptors `src` (`n_s × dim`) against `dst` (`n_t × dim`): for each
/// source its `k` nearest targets, filtered by the mutual and ratio tests.
///
/// Why a k-d tree only for 33-D: kiddo's trees take the width as a compile-time constant, and
/// FPFH is the descriptor the pipeline computes. In 33 dimensions a k-d tree prunes little:
/// on the bunny scans (a few thousand FPFH per side) the exhaustive kernel (AVX2 when the CPU
/// has it, four targets per query at a time, both directions in one pass) took less than half
/// the tree's CPU time on one thread, so it is the default; both paths are offered and tested
/// to agree.
///
/// # Errors
/// [`FeatureError::DimensionMismatch`] if `dim == 0` or a length is not a multiple of
/// `dim`; [`FeatureError::NonFinite`]; [`FeatureError::TooFew`] if a set is empty or the
/// ratio test has fewer than `k + 1` targets; an invalid setting.
///
/// # Complexity
/// Exhaustive O(n_s n_t dim) in parallel, O((n_s + n_t) k) memory; k-d tree
/// O((n_s + n_t) log n) expected on clustered data, degrading towards exhaustive as the
/// width grows.
///
/// # Example
/// ```
/// use accord_core::features::{match_descriptors, MatchSettings};
/// let src = [0.0, 0.0, 10.0, 10.0]; // two 2-D descriptors
/// let dst = [9.0, 9.0, 1.0, 0.0, 50.0, 50.0];
/// let m = match_descriptors(&src, &dst, 2, &MatchSettings::default()).unwrap();
/// assert_eq!(m.pairs, vec![(0, 1), (1, 0)]);
/// ```
pub fn match_descriptors(
    src: &[f64],
    dst: &[f64],
    dim: usize,
    settings: &MatchSettings,
) -> Result<Matches, FeatureError> {
    match_descriptors_monitored(src, dst, dim, settings, &Monitor::new())
}

/// [`match_descriptors`] that gives up with [`FeatureError::Stopped`] when `monitor` is
/// stopped (polled for every query descriptor with the k-d tree, for every block of rows
/// exhaustively; building the tree is not interrupted).
///
/// # Errors
/// As [`match_descriptors`], and [`FeatureError::Stopped`].
pub fn match_descriptors_monitored(
    src: &[f64],
    dst: &[f64],
    dim: usize,
    settings: &MatchSettings,
    monitor: &Monitor,
) -> Result<Matches, FeatureError> {
    settings.validate()?;
    if dim == 0 || src.len() % dim != 0 || dst.len() % dim != 0 {
        return Err(FeatureError::DimensionMismatch {
            src: if dim == 0 { 0 } else { src.len() % dim },
            dst: if dim == 0 { 0 } else { dst.len() % dim },
        });
    }
    let (ns, nt) = (src.len() / dim, dst.len() / dim);
    for (what, v, n) in [
        ("source descriptors", src, ns),
        ("target descriptors", dst, nt),
    ] {
        if n == 0 {
            return Err(FeatureError::TooFew {
                what,
                need: 1,
                got: 0,
            });
        }
        if n > u32::MAX as usize {
            return Err(FeatureError::TooMany {
                n,
                max: u32::MAX as usize,
            });
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(FeatureError::NonFinite {
                what,
                index: i / dim,
            });
        }
    }
    let k = settings.k;
    let want = k + usize::from(settings.ratio.is_some());
    if settings.ratio.is_some() && nt < want {
        return Err(FeatureError::TooFew {
            what: "the ratio test (k + 1 targets)",
            need: want,
            got: nt,
        });
    }
    let use_tree = match settings.method {
        MatchMethod::Auto => false,
        MatchMethod::KdTree if dim == KD_DIM => true,
        MatchMethod::KdTree => {
            return Err(invalid(
                "method",
                dim as f64,
                "the k-d tree supports 33-wide descriptors only",
            ))
        }
        MatchMethod::BruteForce => false,
    };
    let matches = in_pool(settings.threads, || {
        let k_bwd = if settings.mutual { k.min(ns) } else { 0 };
        let (forward, backward) = if use_tree {
            let f = knn_tree(src, dst, want.min(nt), monitor);
            (
                f,
                settings.mutual.then(|| knn_tree(dst, src, k_bwd, monitor)),
            )
        } else {
            knn_exhaustive(src, dst, dim, want.min(nt), k_bwd, monitor)
        };
        if monitor.is_stopped() {
            return None; // the lists are incomplete
        }
        let mut pairs = Vec::new();
        let mut distances = Vec::new();
        for (s, nb) in forward.iter().enumerate() {
            let limit = settings.ratio.map(|r| r * r * nb[k].1);
            for &(t, d2) in nb.iter().take(k) {
                if limit.is_some_and(|l| d2 >= l) {
                    continue;
                }
                if let Some(back) = &backward {
                    if !back[t as usize].iter().any(|&(b, _)| b as usize == s) {
                        continue;
                    }
                }
                pairs.push((s as u32, t));
                distances.push(d2.sqrt());
            }
        }
        Some(Matches { pairs, distances })
    })?;
    matches.ok_or(FeatureError::Stopped)
}

/// The `k` nearest rows of `to` for every row of `from` with a k-d tree, as
/// `(index, squared distance)`, nearest first, ties by index.
fn knn_tree(from: &[f64], to: &[f64], k: usize, monitor: &Monitor) -> Vec<Vec<(u32, f64)>> {
    let rows: Vec<[f64; KD_DIM]> = to
        .chunks_exact(KD_DIM)
        .map(|c| c.try_into().expect("chunks of 33"))
        .collect();
    let t: ImmutableKdTree<f64, u32, KD_DIM, 32> = ImmutableKdTree::new_from_slice(&rows);
    let k = NonZeroUsize::new(k).expect("k >= 1");
    from.par_chunks_exact(KD_DIM)
        .map(|q| {
            if monitor.is_stopped() {
                return Vec::new(); // discarded by the caller
            }
            let q: &[f64; KD_DIM] = q.try_into().expect("chunks of 33");
            let mut v: Vec<(u32, f64)> = t
                .nearest_n::<SquaredEuclidean>(q, k)
                .into_iter()
                .map(|nn| (nn.item, nn.distance))
                .collect();
            v.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
            v
        })
        .collect()
}

/// Per-query neighbour lists `(index, squared distance)`, nearest first.
type Lists = Vec<Vec<(u32, f64)>>;

/// Lanes of the exhaustive kernel: rows are zero-padded to a multiple of this width.
const LANES: usize = 4;
/// Source rows per parallel task of the exhaustive search.
const ROW_BLOCK: usize = 16;
/// Target rows per cache tile of the exhaustive search.
const COL_BLOCK: usize = 256;

/// A bounded list of the `k` best `(index, squared distance)` by `(distance, index)`.
#[derive(Clone)]
struct TopK {
    k: usize,
    best: Vec<(u32, f64)>,
}

impl TopK {
    fn new(k: usize) -> TopK {
        TopK {
            k,
            best: Vec::with_capacity(k + 1),
        }
    }

    #[inline]
    fn push(&mut self, j: u32, d2: f64) {
        if self.best.len() == self.k {
            let (li, ld) = self.best[self.k - 1];
            if !(d2 < ld || (d2 == ld && j < li)) {
                return;
            }
        }
        let pos = self
            .best
            .partition_point(|&(i, d)| d < d2 || (d == d2 && i < j));
        self.best.insert(pos, (j, d2));
        self.best.truncate(self.k);
    }
}

/// Zero-pads rows of width `dim` to a multiple of [`LANES`].
fn padded(v: &[f64], dim: usize) -> (Vec<f64>, usize) {
    let width = dim.div_ceil(LANES) * LANES;
    let mut out = vec![0.0; v.len() / dim * width];
    for (o, r) in out.chunks_exact_mut(width).zip(v.chunks_exact(dim)) {
        o[..dim].copy_from_slice(r);
    }
    (out, width)
}

/// Squared distances of the padded row `q` to four padded rows `t`: [`LANES`] partial sums
/// per row, each `acc[l] += (q - t)²` over the row's `l`-th lanes, reduced as
/// `(acc0 + acc1) + (acc2 + acc3)`. The AVX2 kernel performs exactly these operations (no
/// fused multiply-add), so both give bit-identical distances.
#[inline(always)]
fn dist2_x4(q: &[f64], t: [&[f64]; 4]) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (o, row) in out.iter_mut().zip(t) {
        let mut acc = [0.0f64; LANES];
        for (x, y) in q.chunks_exact(LANES).zip(row.chunks_exact(LANES)) {
            for l in 0..LANES {
                let d = x[l] - y[l];
                acc[l] += d * d;
            }
        }
        *o = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    }
    out
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn dist2_x4_avx2(q: &[f64], t: [&[f64]; 4]) -> [f64; 4] {
    use std::arch::x86_64::*;
    let n = q.len();
    debug_assert!(n % LANES == 0 && t.iter().all(|r| r.len() == n));
    let mut acc = [_mm256_setzero_pd(); 4];
    let mut i = 0;
    while i < n {
        // SAFETY: i + 4 <= n = q.len() = t[r].len(); unaligned loads.
        let x = _mm256_loadu_pd(q.as_ptr().add(i));
        for r in 0..4 {
            let d = _mm256_sub_pd(x, _mm256_loadu_pd(t[r].as_ptr().add(i)));
            acc[r] = _mm256_add_pd(acc[r], _mm256_mul_pd(d, d));
        }
        i += LANES;
    }
    let mut out = [0.0; 4];
    for r in 0..4 {
        let mut lanes = [0.0f64; LANES];
        _mm256_storeu_pd(lanes.as_mut_ptr(), acc[r]);
        out[r] = (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
    }
    out
}

/// One block of source rows against all targets: the rows' top lists and the block's
/// per-target top lists (`cols`, when the backward direction is wanted).
#[inline(always)]
fn scan_block<D: Fn(&[f64], [&[f64]; 4]) -> [f64; 4]>(
    dist: D,
    rows: &[f64],
    first: usize,
    to: &[f64],
    width: usize,
    k: usize,
    cols: &mut Option<Vec<TopK>>,
) -> Vec<TopK> {
    let mut out: Vec<TopK> = (0..rows.len() / width).map(|_| TopK::new(k)).collect();
    let nt = to.len() / width;
    let zero = vec![0.0; width];
    let row = |j: usize| {
        if j < nt {
            &to[j * width..(j + 1) * width]
        } else {
            &zero[..]
        }
    };
    for tile in (0..nt).step_by(COL_BLOCK) {
        let end = (tile + COL_BLOCK).min(nt);
        for (r, q) in rows.chunks_exact(width).enumerate() {
            let s = (first + r) as u32;
            for j0 in (tile..end).step_by(4) {
                let d = dist(q, [row(j0), row(j0 + 1), row(j0 + 2), row(j0 + 3)]);
                for (o, &d2) in d.iter().enumerate().take(end - j0) {
                    let j = j0 + o;
                    out[r].push(j as u32, d2);
                    if let Some(cols) = cols.as_mut() {
                        cols[j].push(s, d2);
                    }
                }
            }
        }
    }
    out
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn scan_block_avx2(
    rows: &[f64],
    first: usize,
    to: &[f64],
    width: usize,
    k: usize,
    cols: &mut Option<Vec<TopK>>,
) -> Vec<TopK> {
    // SAFETY (of the kernel calls): this function only runs on CPUs with AVX2.
    scan_block(
        |q, t| unsafe { dist2_x4_avx2(q, t) },
        rows,
        first,
        to,
        width,
        k,
        cols,
    )
}

fn scan_block_dispatch(
    rows: &[f64],
    first: usize,
    to: &[f64],
    width: usize,
    k: usize,
    cols: &mut Option<Vec<TopK>>,
) -> Vec<TopK> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { scan_block_avx2(rows, first, to, width, k, cols) };
    }
    scan_block(dist2_x4, rows, first, to, width, k, cols)
}

/// Exhaustive search in one pass over the distance matrix: the `k_fwd` nearest targets of
/// every source and, when `k_bwd > 0`, the `k_bwd` nearest sources of every target. Each
/// list is ordered by `(squared distance, index)`, so the result does not depend on the
/// thread count.
fn knn_exhaustive(
    src: &[f64],
    dst: &[f64],
    dim: usize,
    k_fwd: usize,
    k_bwd: usize,
    monitor: &Monitor,
) -> (Lists, Option<Lists>) {
    let (a, width) = padded(src, dim);
    let (b, _) = padded(dst, dim);
    let nt = b.len() / width;
    let blocks: Vec<(usize, &[f64])> = a.chunks(ROW_BLOCK * width).enumerate().collect();
    let (rows, cols) = blocks
        .into_par_iter()
        .fold(
            || (Vec::new(), (k_bwd > 0).then(|| vec![TopK::new(k_bwd); nt])),
            |(mut rows, mut cols), (i, block)| {
                if monitor.is_stopped() {
                    return (rows, cols); // discarded by the caller
                }
                let r = scan_block_dispatch(block, i * ROW_BLOCK, &b, width, k_fwd, &mut cols);
                rows.push((i, r));
                (rows, cols)
            },
        )
        .reduce(
            || (Vec::new(), (k_bwd > 0).then(|| vec![TopK::new(k_bwd); nt])),
            |(mut r1, c1), (r2, c2)| {
                r1.extend(r2);
                let c = match (c1, c2) {
                    (Some(mut c1), Some(c2)) => {
                        for (x, y) in c1.iter_mut().zip(c2) {
                            for (j, d) in y.best {
                                x.push(j, d);
                            }
                        }
                        Some(c1)
                    }
                    _ => None,
                };
                (r1, c)
            },
        );
    let mut rows = rows;
    rows.sort_unstable_by_key(|r| r.0);
    let forward = rows
        .into_iter()
        .flat_map(|(_, r)| r.into_iter().map(|t| t.best))
        .collect();
    (
        forward,
        cols.map(|c| c.into_iter().map(|t| t.best).collect()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernels_agree_bit_for_bit() {
        // a deterministic pseudo-random sequence (no rand in the library's unit tests)
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 200.0
        };
        let (q, _) = padded(&(0..33).map(|_| next()).collect::<Vec<_>>(), 33);
        let t: Vec<Vec<f64>> = (0..4)
            .map(|_| padded(&(0..33).map(|_| next()).collect::<Vec<_>>(), 33).0)
            .collect();
        let rows = [&t[0][..], &t[1][..], &t[2][..], &t[3][..]];
        let scalar = dist2_x4(&q, rows);
        for (r, &d) in scalar.iter().enumerate() {
            let naive: f64 = q.iter().zip(&t[r]).map(|(a, b)| (a - b) * (a - b)).sum();
            assert!((d - naive).abs() <= 1e-9 * naive);
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: AVX2 is present.
            let simd = unsafe { dist2_x4_avx2(&q, rows) };
            assert_eq!(scalar.map(f64::to_bits), simd.map(f64::to_bits));
        }
    }
}
