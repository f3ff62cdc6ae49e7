//! Candidate associations: all-to-all, and gathering the endpoints of index pairs.
//!
//! Descriptor-based candidates (top-k nearest descriptors, mutual, ratio test) are
//! [`crate::features::match_descriptors`].

use super::ConsistencyError;

/// Every source point with every target point: `(s, t)` for `s` in `0..n_src`, `t` in
/// `0..n_dst`, source-major (Parra Bustos et al., footnote 2: without descriptors, the
/// candidate set is all `n_src · n_dst` pairs). Combine with [`super::Distinct`].
///
/// # Errors
/// [`ConsistencyError::TooMany`] if `n_src · n_dst` exceeds the `u32` vertex-id limit.
///
/// # Complexity
/// O(n_src · n_dst) time and memory.
///
/// # Example
/// ```
/// use accord_core::consistency::all_to_all;
/// assert_eq!(all_to_all(2, 2).unwrap(), vec![(0, 0), (0, 1), (1, 0), (1, 1)]);
/// ```
pub fn all_to_all(n_src: usize, n_dst: usize) -> Result<Vec<(u32, u32)>, ConsistencyError> {
    let max = crate::graph::MAX_VERTICES;
    let n = n_src
        .checked_mul(n_dst)
        .filter(|&n| n <= max)
        .ok_or(ConsistencyError::TooMany {
            n: n_src.saturating_mul(n_dst),
            max,
        })?;
    let mut out = Vec::with_capacity(n);
    for s in 0..n_src as u32 {
        out.extend((0..n_dst as u32).map(|t| (s, t)));
    }
    Ok(out)
}

/// The endpoints of index pairs: `(src[s], dst[t])` for each `(s, t)` of `pairs`, as the two
/// aligned point lists the invariants take.
///
/// # Errors
/// [`ConsistencyError::IndexOutOfRange`] for the first index outside its point list.
///
/// # Example
/// ```
/// use accord_core::consistency::gather;
/// let (p, q) = gather(&[[0.0; 3], [1.0; 3]], &[[2.0; 3]], &[(1, 0)]).unwrap();
/// assert_eq!((p, q), (vec![[1.0; 3]], vec![[2.0; 3]]));
/// ```
#[allow(clippy::type_complexity)]
pub fn gather(
    src: &[[f64; 3]],
    dst: &[[f64; 3]],
    pairs: &[(u32, u32)],
) -> Result<(Vec<[f64; 3]>, Vec<[f64; 3]>), ConsistencyError> {
    let mut p = Vec::with_capacity(pairs.len());
    let mut q = Vec::with_capacity(pairs.len());
    for &(s, t) in pairs {
        let (s, t) = (s as usize, t as usize);
        if s >= src.len() {
            return Err(ConsistencyError::IndexOutOfRange {
                what: "source index",
                index: s,
                len: src.len(),
            });
        }
        if t >= dst.len() {
            return Err(ConsistencyError::IndexOutOfRange {
                what: "target index",
                index: t,
                len: dst.len(),
            });
        }
        p.push(src[s]);
        q.push(dst[t]);
    }
    Ok((p, q))
}
