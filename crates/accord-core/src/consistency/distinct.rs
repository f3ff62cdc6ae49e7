//! The distinctness constraint: a one-to-one matching never uses an endpoint twice.

use super::{ConsistencyError, Invariant};

/// Wraps an invariant so that associations sharing a source or a target endpoint are
/// inconsistent (score 0), whatever `inner` says; other pairs keep `inner`'s score.
///
/// Needed with many-to-many candidates ([`super::all_to_all`], top-k descriptor matches):
/// `p_a ↔ q_b` and `p_a ↔ q_c` agree trivially on distances when `q_b` and `q_c` are close,
/// and would otherwise inflate the clique.
///
/// # Example
/// ```
/// use accord_core::consistency::{Distinct, DistanceSettings, Invariant, PairwiseDistance};
/// let src = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
/// let dst = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
/// let inv = PairwiseDistance::new(&src, &dst, &DistanceSettings::binary(0.1)).unwrap();
/// // associations 0 and 1 both start at source point 7
/// let d = Distinct::new(inv, vec![7, 7, 8], vec![0, 1, 2]).unwrap();
/// assert_eq!((d.score(0, 1), d.score(0, 2)), (0.0, 1.0));
/// ```
#[derive(Clone, Debug)]
pub struct Distinct<I> {
    inner: I,
    src: Vec<u32>,
    dst: Vec<u32>,
}

impl<I: Invariant> Distinct<I> {
    /// `inner` restricted by the endpoint indices `src[i]`, `dst[i]` of association `i`.
    ///
    /// # Errors
    /// [`ConsistencyError::LengthMismatch`] if an index list does not have `inner.len()` rows.
    pub fn new(inner: I, src: Vec<u32>, dst: Vec<u32>) -> Result<Distinct<I>, ConsistencyError> {
        for (what, v) in [
            ("source endpoint indices", &src),
            ("target endpoint indices", &dst),
        ] {
            if v.len() != inner.len() {
                return Err(ConsistencyError::LengthMismatch {
                    what,
                    left: v.len(),
                    right: inner.len(),
                });
            }
        }
        Ok(Distinct { inner, src, dst })
    }

    /// The wrapped invariant.
    pub fn inner(&self) -> &I {
        &self.inner
    }
}

impl<I: Invariant> Invariant for Distinct<I> {
    fn len(&self) -> usize {
        self.inner.len()
    }

    fn score(&self, i: usize, j: usize) -> f64 {
        if self.src[i] == self.src[j] || self.dst[i] == self.dst[j] {
            0.0
        } else {
            self.inner.score(i, j)
        }
    }

    fn score_row(&self, i: usize, j0: usize, out: &mut [f64]) {
        self.inner.score_row(i, j0, out);
        let (si, di) = (self.src[i], self.dst[i]);
        let n = out.len();
        let (s, d) = (&self.src[j0..j0 + n], &self.dst[j0..j0 + n]);
        for k in 0..n {
            if (s[k] == si) | (d[k] == di) {
                out[k] = 0.0;
            }
        }
    }
}
