//! The Lawler affinity matrix `K` and the matrix–vector product every solver is built on.
//!
//! Index convention (column-major `vec(X)`, as FGM and pygmtools): the pair (i ∈ G₁, a ∈ G₂)
//! is entry `a·n1 + i` of a vector of length `n1·n2`. Three storage forms implement
//! [`AffinityOp`]:
//! - [`DenseAffinity`]: the full `n1n2 × n1n2` matrix (small problems, user matrices);
//! - [`SparseAffinity`]: CSR, built from node and edge affinities, where only pairs of edges
//!   contribute off the diagonal ([`SparseAffinity::from_edges`]);
//! - [`KoopmansBeckmann`]: `K = A₂ ⊗ A₁ + diag(vec N)`, applied without forming `K`;
//! - [`FactorizedAffinity`]: the graphs, `Kp` and `Kq` of FGM's factorisation
//!   `K = diag(vec Kp) + (G₂ ⊗ G₁) diag(vec Kq) (H₂ ⊗ H₁)ᵀ`, applied without forming `K`
//!   (the form FGM needs).
//!
//! [`Affinity`] is the enum of the four that the dispatcher [`crate::matching::solve`] and
//! the Python binding hold.

mod dense;
mod factorized;
mod kb;
mod kernels;
mod sparse;

pub use dense::DenseAffinity;
pub use factorized::FactorizedAffinity;
pub use kb::KoopmansBeckmann;
pub use sparse::SparseAffinity;

pub(crate) use kernels::dot_rows;

use super::MatchingError;

/// Rows per parallel task in the products (large problems only; results do not depend on
/// the thread count, since each output entry is summed by one thread in a fixed order).
pub(crate) const PAR_ROWS: usize = 4096;

/// A symmetric affinity matrix `K` seen through its product with a vector.
///
/// Implementations must be symmetric (`Kᵀ = K`): the solvers use `Kx` as the gradient of
/// `½ xᵀKx`.
pub trait AffinityOp: Sync {
    /// Nodes of the first graph.
    fn n1(&self) -> usize;
    /// Nodes of the second graph.
    fn n2(&self) -> usize;
    /// `n1 · n2`, the side of `K`.
    fn dim(&self) -> usize {
        self.n1() * self.n2()
    }
    /// `y = K x`. Both slices have length [`AffinityOp::dim`]; `y` is overwritten.
    fn matvec(&self, x: &[f64], y: &mut [f64]);
    /// The entry `K[r, c]` (both below [`AffinityOp::dim`]), for local searches that
    /// look at a few entries per move ([`crate::matching::two_opt`]).
    fn entry(&self, r: usize, c: usize) -> f64;
    /// `xᵀ K x` (allocates one vector; not for hot loops).
    fn quadratic(&self, x: &[f64]) -> f64 {
        let mut y = vec![0.0; self.dim()];
        self.matvec(x, &mut y);
        dot(x, &y)
    }
}

/// A Lawler affinity matrix in one of the four storage forms.
#[derive(Clone, Debug)]
pub enum Affinity {
    /// Full matrix.
    Dense(DenseAffinity),
    /// Compressed sparse rows.
    Sparse(SparseAffinity),
    /// Koopmans–Beckmann factors.
    KoopmansBeckmann(KoopmansBeckmann),
    /// FGM's factors: the graphs, node and edge affinities.
    Factorized(FactorizedAffinity),
}

impl Affinity {
    /// The form's name: `"dense"`, `"sparse"`, `"koopmans-beckmann"` or `"factorized"`.
    pub fn kind(&self) -> &'static str {
        match self {
            Affinity::Dense(_) => "dense",
            Affinity::Sparse(_) => "sparse",
            Affinity::KoopmansBeckmann(_) => "koopmans-beckmann",
            Affinity::Factorized(_) => "factorized",
        }
    }

    /// Non-zeros of `K` (for the Koopmans–Beckmann and factorised forms: those of `K` if
    /// formed).
    pub fn nnz(&self) -> usize {
        match self {
            Affinity::Dense(d) => d.values().iter().filter(|v| **v != 0.0).count(),
            Affinity::Sparse(s) => s.nnz(),
            Affinity::KoopmansBeckmann(k) => k.to_sparse().nnz(),
            Affinity::Factorized(f) => f.to_sparse().nnz(),
        }
    }

    /// The same matrix with `p1 - n1` dummy nodes added to G₁ and `p2 - n2` to G₂: every
    /// affinity involving a dummy is 0, so a solver may match a real node to a dummy at no
    /// gain (that is how [`crate::matching::solve`] handles `n1 ≠ n2`).
    ///
    /// # Errors
    /// [`MatchingError::Shape`] when `p1 < n1` or `p2 < n2`; [`MatchingError::TooLarge`] when
    /// `p1·p2` does not fit the representation.
    pub fn padded(&self, p1: usize, p2: usize) -> Result<Affinity, MatchingError> {
        if p1 < self.n1() || p2 < self.n2() {
            return Err(MatchingError::Shape {
                what: "padded size",
                expected: format!("at least ({}, {})", self.n1(), self.n2()),
                got: format!("({p1}, {p2})"),
            });
        }
        Ok(match self {
            Affinity::Dense(d) => Affinity::Dense(d.padded(p1, p2)?),
            Affinity::Sparse(s) => Affinity::Sparse(s.padded(p1, p2)?),
            Affinity::KoopmansBeckmann(k) => Affinity::KoopmansBeckmann(k.padded(p1, p2)),
            Affinity::Factorized(f) => Affinity::Factorized(f.padded(p1, p2)?),
        })
    }

    /// `K` as a dense row-major `dim × dim` array.
    ///
    /// # Errors
    /// [`MatchingError::TooLarge`] past [`MAX_DENSE`] entries.
    pub fn to_dense(&self) -> Result<Vec<f64>, MatchingError> {
        match self {
            Affinity::Dense(d) => Ok(d.values().to_vec()),
            Affinity::Sparse(s) => s.to_dense(),
            Affinity::KoopmansBeckmann(k) => k.to_sparse().to_dense(),
            Affinity::Factorized(f) => f.to_dense(),
        }
    }

    /// `K` in CSR form (a copy for the sparse form).
    pub fn to_sparse(&self) -> SparseAffinity {
        match self {
            Affinity::Dense(d) => d.to_sparse(),
            Affinity::Sparse(s) => s.clone(),
            Affinity::KoopmansBeckmann(k) => k.to_sparse(),
            Affinity::Factorized(f) => f.to_sparse(),
        }
    }
}

impl AffinityOp for Affinity {
    fn n1(&self) -> usize {
        match self {
            Affinity::Dense(d) => d.n1(),
            Affinity::Sparse(s) => s.n1(),
            Affinity::KoopmansBeckmann(k) => k.n1(),
            Affinity::Factorized(f) => f.n1(),
        }
    }
    fn n2(&self) -> usize {
        match self {
            Affinity::Dense(d) => d.n2(),
            Affinity::Sparse(s) => s.n2(),
            Affinity::KoopmansBeckmann(k) => k.n2(),
            Affinity::Factorized(f) => f.n2(),
        }
    }
    fn matvec(&self, x: &[f64], y: &mut [f64]) {
        match self {
            Affinity::Dense(d) => d.matvec(x, y),
            Affinity::Sparse(s) => s.matvec(x, y),
            Affinity::KoopmansBeckmann(k) => k.matvec(x, y),
            Affinity::Factorized(f) => f.matvec(x, y),
        }
    }
    fn entry(&self, r: usize, c: usize) -> f64 {
        match self {
            Affinity::Dense(d) => d.entry(r, c),
            Affinity::Sparse(s) => s.entry(r, c),
            Affinity::KoopmansBeckmann(k) => k.entry(r, c),
            Affinity::Factorized(f) => f.entry(r, c),
        }
    }
}

/// Most entries a dense `K` may have (2²⁸, i.e. 2 GiB of `f64`; `n1 = n2 = 128`).
pub const MAX_DENSE: usize = 1 << 28;

/// Checks that a dense `dim × dim` matrix stays within [`MAX_DENSE`].
pub(crate) fn check_dense(dim: usize) -> Result<usize, MatchingError> {
    let size = dim as u128 * dim as u128;
    if size > MAX_DENSE as u128 {
        return Err(MatchingError::TooLarge {
            what: "dense K entries (n1 n2)^2",
            size,
            limit: MAX_DENSE as u128,
        });
    }
    Ok(size as usize)
}

/// `Σ aᵢbᵢ`.
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `n1 · n2`, or [`MatchingError::TooLarge`] when the index does not fit `u32` (the CSR
/// column type).
pub(crate) fn checked_dim(n1: usize, n2: usize) -> Result<usize, MatchingError> {
    let size = n1 as u128 * n2 as u128;
    if size > u32::MAX as u128 {
        return Err(MatchingError::TooLarge {
            what: "n1 * n2",
            size,
            limit: u32::MAX as u128,
        });
    }
    Ok(size as usize)
}
