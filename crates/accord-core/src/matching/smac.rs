//! Spectral matching with affine constraints (Cour, Srinivasan & Shi, NIPS 2006).
//!
//! The one-to-one constraints `X1 = 1` (and `Xᵀ1 = 1` when `n1 = n2`) are written, as in
//! Cour et al. §3, as the homogeneous constraint that all row (and column) sums are equal;
//! SMAC maximises `xᵀKx / xᵀx` on that subspace, i.e. takes the leading eigenvector of
//! `P K P` with `P` the orthogonal projector onto it, then discretises it. For square `X`,
//! `P(X) = H X H + mean(X)·11ᵀ` with `H = I - 11ᵀ/n`; for `n1 < n2` only the rows are
//! constrained (`P(X) = X - (r - r̄1)1ᵀ/n2`, `r = X1`), and symmetrically for `n1 > n2`.
//! Cour et al.'s optional normalisation of `K` is not applied (FGM's wrapper does not expose
//! it either).
use super::lanczos::{leading_eigenvector, Eigen};
use super::method::{check, check_count, impl_settings};
use super::{AffinityOp, SolverOutput};

/// Settings of [`run`].
#[derive(Clone, Debug, PartialEq)]
pub struct SmacSettings {
    /// Most products `K x` of the Lanczos eigensolver. Default 1000; at least 1.
    pub max_iter: usize,
    /// Stop when the eigenvector estimate `x` (unit norm, Rayleigh quotient `θ`) has
    /// `‖K x − θ x‖ ≤ tol · |θ|`. Default 1e-6; in [0, 1].
    pub tol: f64,
}

impl Default for SmacSettings {
    fn default() -> Self {
        SmacSettings {
            max_iter: 1000,
            tol: 1e-6,
        }
    }
}

impl_settings!(SmacSettings, "smac", [
    max_iter: int, "most products K x of the Lanczos eigensolver";
    tol: float, "stop when the eigenvector's residual |Kx - theta x| is below tol |theta|";
], |s| {
    check_count("max_iter", s.max_iter)?;
    check("tol", s.tol, 0.0, false, 1.0, "must be in [0, 1]")
});

/// Projects the column-major `n1 × n2` matrix `x` in place onto the constraint subspace.
fn project(x: &mut [f64], n1: usize, n2: usize, rows: &mut [f64], cols: &mut [f64]) {
    rows.fill(0.0);
    for (a, col) in x.chunks_exact(n1).enumerate() {
        cols[a] = col.iter().sum();
        for (r, &v) in rows.iter_mut().zip(col) {
            *r += v;
        }
    }
    let total: f64 = cols.iter().sum();
    if n1 == n2 {
        // H X H + mean(X) J: subtract row and column means, add back the grand mean twice
        let (inv, mean) = (1.0 / n1 as f64, total / (n1 * n2) as f64);
        for (a, col) in x.chunks_exact_mut(n1).enumerate() {
            for (i, v) in col.iter_mut().enumerate() {
                *v += -rows[i] * inv - cols[a] * inv + 2.0 * mean;
            }
        }
    } else if n1 < n2 {
        let rbar = total / n1 as f64;
        for col in x.chunks_exact_mut(n1) {
            for (i, v) in col.iter_mut().enumerate() {
                *v -= (rows[i] - rbar) / n2 as f64;
            }
        }
    } else {
        let cbar = total / n2 as f64;
        for (a, col) in x.chunks_exact_mut(n1).enumerate() {
            let d = (cols[a] - cbar) / n1 as f64;
            col.iter_mut().for_each(|v| *v -= d);
        }
    }
}

/// The leading eigenvector of `P K P` as the continuous solution.
///
/// # Complexity
/// `O(iterations · (cost(Kx) + 20 n1n2))`; 23 vectors of `n1n2` (the Lanczos basis of at
/// most 20, the estimate and two scratch vectors).
pub fn run<A: AffinityOp + ?Sized>(k: &A, s: &SmacSettings) -> SolverOutput {
    let (n1, n2, n) = (k.n1(), k.n2(), k.dim());
    let (mut x, mut tmp, mut px) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut rows, mut cols) = (vec![0.0; n1], vec![0.0; n2]);
    let (iterations, converged) = leading_eigenvector(
        |v, out| {
            px.copy_from_slice(v);
            project(&mut px, n1, n2, &mut rows, &mut cols);
            k.matvec(&px, out);
            project(out, n1, n2, &mut rows, &mut cols);
        },
        &mut x,
        &mut tmp,
        &Eigen {
            max_iter: s.max_iter,
            tol: s.tol,
        },
    );
    SolverOutput {
        x,
        discrete: None,
        iterations,
        converged,
    }
}
