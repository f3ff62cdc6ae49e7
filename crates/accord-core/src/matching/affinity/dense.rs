//! The dense form of `K`.
use super::{check_dense, checked_dim, dot_rows, AffinityOp, SparseAffinity, PAR_ROWS};
use crate::matching::error::{check_finite, check_len};
use crate::matching::MatchingError;
use rayon::prelude::*;

/// A dense symmetric affinity matrix, row-major `dim × dim` with `dim = n1·n2`.
#[derive(Clone, Debug, PartialEq)]
pub struct DenseAffinity {
    n1: usize,
    n2: usize,
    values: Vec<f64>,
}

impl DenseAffinity {
    /// Wraps a row-major `(n1n2) × (n1n2)` matrix.
    ///
    /// # Errors
    /// [`MatchingError::Shape`] for a wrong length, [`MatchingError::NotFinite`] for NaN or
    /// infinities, [`MatchingError::NotSymmetric`] when `K[r,c] ≠ K[c,r]` beyond a relative
    /// 1e-9, [`MatchingError::TooLarge`] past [`super::MAX_DENSE`] entries.
    ///
    /// # Example
    /// ```
    /// use accord_core::matching::{AffinityOp, DenseAffinity};
    /// let k = DenseAffinity::new(1, 2, vec![1.0, 0.5, 0.5, 2.0]).unwrap();
    /// let mut y = [0.0; 2];
    /// k.matvec(&[1.0, 1.0], &mut y);
    /// assert_eq!(y, [1.5, 2.5]);
    /// ```
    pub fn new(n1: usize, n2: usize, values: Vec<f64>) -> Result<Self, MatchingError> {
        let dim = checked_dim(n1, n2)?;
        let size = check_dense(dim)?;
        check_len("K", values.len(), size, || format!("({dim}, {dim})"))?;
        check_finite("K", &values)?;
        for r in 0..dim {
            for c in r + 1..dim {
                let (a, b) = (values[r * dim + c], values[c * dim + r]);
                if (a - b).abs() > 1e-9 * a.abs().max(b.abs()).max(1e-300) {
                    return Err(MatchingError::NotSymmetric {
                        row: r,
                        col: c,
                        a,
                        b,
                    });
                }
            }
        }
        Ok(DenseAffinity { n1, n2, values })
    }

    /// The row-major entries.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The non-zeros in CSR form.
    pub fn to_sparse(&self) -> SparseAffinity {
        let dim = self.dim();
        let mut indptr = Vec::with_capacity(dim + 1);
        let (mut indices, mut vals) = (Vec::new(), Vec::new());
        indptr.push(0);
        for r in 0..dim {
            for (c, &v) in self.values[r * dim..(r + 1) * dim].iter().enumerate() {
                if v != 0.0 {
                    indices.push(c as u32);
                    vals.push(v);
                }
            }
            indptr.push(indices.len());
        }
        SparseAffinity::from_parts_unchecked(self.n1, self.n2, indptr, indices, vals)
    }

    pub(crate) fn padded(&self, p1: usize, p2: usize) -> Result<Self, MatchingError> {
        let dim = checked_dim(p1, p2)?;
        let mut values = vec![0.0; check_dense(dim)?];
        let old = self.dim();
        let map = |r: usize| (r / self.n1) * p1 + r % self.n1;
        for r in 0..old {
            let pr = map(r);
            for c in 0..old {
                values[pr * dim + map(c)] = self.values[r * old + c];
            }
        }
        Ok(DenseAffinity {
            n1: p1,
            n2: p2,
            values,
        })
    }
}

impl AffinityOp for DenseAffinity {
    fn n1(&self) -> usize {
        self.n1
    }
    fn n2(&self) -> usize {
        self.n2
    }
    fn matvec(&self, x: &[f64], y: &mut [f64]) {
        let dim = self.dim();
        let x = &x[..dim];
        // Blocks of ROWS rows share each load of x; within a row, LANES partial sums fill
        // the vector registers (`kernels`). The summation order is fixed by the row alone,
        // so the product does not depend on the thread count. (Reading only the upper
        // triangle, a fused dot and axpy per row, halves the memory read but measured
        // slower than these plain row dots.)
        let block = |(b, out): (usize, &mut [f64])| {
            let r0 = b * ROWS;
            if out.len() == ROWS {
                let rows: [&[f64]; ROWS] =
                    std::array::from_fn(|k| &self.values[(r0 + k) * dim..(r0 + k + 1) * dim]);
                out.copy_from_slice(&dot_rows(rows, x));
            } else {
                for (k, o) in out.iter_mut().enumerate() {
                    *o = dot_rows([&self.values[(r0 + k) * dim..(r0 + k + 1) * dim]], x)[0];
                }
            }
        };
        if dim >= PAR_ROWS {
            y[..dim].par_chunks_mut(ROWS).enumerate().for_each(block);
        } else {
            y[..dim].chunks_mut(ROWS).enumerate().for_each(block);
        }
    }
    fn entry(&self, r: usize, c: usize) -> f64 {
        self.values[r * self.dim() + c]
    }
}

/// Rows per block of the dense product.
const ROWS: usize = 4;

#[cfg(test)]
mod tests {
    use super::*;

    /// The blocked product equals the plain one on every row-count remainder and row length
    /// (up to rounding: the partial sums are added in another order).
    #[test]
    fn blocked_product_matches_the_plain_one() {
        for (n1, n2) in [(1, 1), (1, 3), (2, 3), (3, 3), (3, 5), (7, 6)] {
            let dim = n1 * n2;
            let mut v = vec![0.0; dim * dim];
            for r in 0..dim {
                for c in r..dim {
                    let e = ((r * 31 + c * 17) % 13) as f64 - 6.0;
                    v[r * dim + c] = e;
                    v[c * dim + r] = e;
                }
            }
            let k = DenseAffinity::new(n1, n2, v.clone()).unwrap();
            let x: Vec<f64> = (0..dim).map(|i| (i as f64 * 0.37).sin()).collect();
            let mut y = vec![f64::NAN; dim];
            k.matvec(&x, &mut y);
            for r in 0..dim {
                let want: f64 = (0..dim).map(|c| v[r * dim + c] * x[c]).sum();
                assert!(
                    (y[r] - want).abs() <= 1e-12 * (1.0 + want.abs()),
                    "{n1}x{n2} row {r}"
                );
            }
        }
    }
}
