//! Nearest-neighbour matching of descriptors: top-k, mutual, Lowe's ratio test.

use super::{in_pool, invalid, FeatureError};
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use kiddo::SquaredEuclidean;
use rayon::prelude::*;
use std::num::NonZeroUsize;

/// How nearest descriptors are found. Both give the same neighbours (up to exact ties).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MatchMethod {
    /// k-d tree (kiddo) when the width is 33 (FPFH), brute force otherwise. Default.
    Auto,
    /// kiddo's immutable k-d tree; only for width 33, else [`FeatureError::InvalidSetting`].
    KdTree,
    /// Exhaustive: every source against every target, O(N_s N_t D), exact and any width.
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
/// FPFH is the descriptor the pipeline computes. In 33 dimensions a k-d tree prunes little on
/// spread-out data, so both paths are offered and tested to agree.
///
/// # Errors
/// [`FeatureError::DimensionMismatch`] if `dim == 0` or a length is not a multiple of
/// `dim`; [`FeatureError::NonFinite`]; [`FeatureError::TooFew`] if a set is empty or the
/// ratio test has fewer than `k + 1` targets; an invalid setting.
///
/// # Complexity
/// Brute force O(n_s n_t dim) in parallel; k-d tree O((n_s + n_t) log n) expected on
/// clustered data, degrading towards brute force as the width grows.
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
        MatchMethod::Auto => dim == KD_DIM,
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
    in_pool(settings.threads, || {
        let forward = knn_all(src, dst, dim, want.min(nt), use_tree);
        let backward = settings
            .mutual
            .then(|| knn_all(dst, src, dim, k.min(ns), use_tree));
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
        Matches { pairs, distances }
    })
}

/// The `k` nearest rows of `to` for every row of `from`, as `(index, squared distance)`,
/// nearest first, ties by index.
fn knn_all(from: &[f64], to: &[f64], dim: usize, k: usize, tree: bool) -> Vec<Vec<(u32, f64)>> {
    if tree {
        let rows: Vec<[f64; KD_DIM]> = to
            .chunks_exact(KD_DIM)
            .map(|c| c.try_into().expect("chunks of 33"))
            .collect();
        let t: ImmutableKdTree<f64, u32, KD_DIM, 32> = ImmutableKdTree::new_from_slice(&rows);
        let k = NonZeroUsize::new(k).expect("k >= 1");
        from.par_chunks_exact(KD_DIM)
            .map(|q| {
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
    } else {
        from.par_chunks_exact(dim)
            .map(|q| {
                // insertion into a sorted list of the best k
                let mut best: Vec<(u32, f64)> = Vec::with_capacity(k + 1);
                for (j, row) in to.chunks_exact(dim).enumerate() {
                    let d2: f64 = q.iter().zip(row).map(|(a, b)| (a - b) * (a - b)).sum();
                    if best.len() == k && d2 >= best[k - 1].1 {
                        continue;
                    }
                    let pos = best.partition_point(|&(_, d)| d <= d2);
                    best.insert(pos, (j as u32, d2));
                    best.truncate(k);
                }
                best
            })
            .collect()
    }
}
