//! Probabilistic matching (Zass & Shashua, CVPR 2008), second-order case.
//!
//! Zass & Shashua read `K` as (unnormalised) probabilities of pairs of assignments and fit
//! `K ≈ x xᵀ` in relative entropy. Without the assignment constraints the fit is the
//! marginalisation `x ∝ K1`; with them the estimate is projected onto the doubly
//! stochastic matrices by Sinkhorn. This implements that start and then the
//! multiplicative fixed point of the same fit, `x ← Sinkhorn(x ∘ Kx)`, for up to `max_iter`
//! steps (the default `max_iter = 0` is the one-shot marginalisation), stopping when `Σ|Δx| < tol`.
use super::method::{check, impl_settings};
use super::sinkhorn::sinkhorn_with;
use super::{AffinityOp, SolverOutput};

/// Settings of [`run`].
#[derive(Clone, Debug, PartialEq)]
pub struct PmSettings {
    /// Most multiplicative steps after the marginalisation. Default 0: Zass & Shashua's
    /// one-shot estimate (on CMU House its accuracy, 0.43 at gap 90, is close to FGM's PM,
    /// 0.49; a few steps raise it a lot, 0.89 after 5). ≥ 0.
    pub max_iter: usize,
    /// Stop when `Σ|Δx|` is below this. Default 1e-6; ≥ 0.
    pub tol: f64,
    /// Most Sinkhorn passes per projection. Default 1000; at least 1.
    pub sinkhorn_iter: usize,
    /// Sinkhorn stops when every row sum is within this of 1. Default 1e-6; > 0.
    pub sinkhorn_tol: f64,
}

impl Default for PmSettings {
    fn default() -> Self {
        PmSettings {
            max_iter: 0,
            tol: 1e-6,
            sinkhorn_iter: 1000,
            sinkhorn_tol: 1e-6,
        }
    }
}

impl_settings!(PmSettings, "pm", [
    max_iter: int, "most multiplicative steps after the marginalisation (0: one-shot)";
    tol: float, "stop when sum |dx| is below tol";
    sinkhorn_iter: int, "most Sinkhorn passes per projection";
    sinkhorn_tol: float, "Sinkhorn tolerance on the row sums";
], |s| {
    check("tol", s.tol, 0.0, false, f64::MAX, "must be >= 0")?;
    super::method::check_count("sinkhorn_iter", s.sinkhorn_iter)?;
    check("sinkhorn_tol", s.sinkhorn_tol, 0.0, true, f64::MAX, "must be > 0")
});

/// Probabilistic matching on `k` (non-negative `K`; negative entries of `Kx` are clipped).
///
/// # Complexity
/// `O((max_iter + 1) · (cost(Kx) + sinkhorn passes · n1n2))`; three vectors of `n1n2`.
pub fn run<A: AffinityOp + ?Sized>(k: &A, s: &PmSettings) -> SolverOutput {
    let (n1, n2, n) = (k.n1(), k.n2(), k.dim());
    let mut x = vec![0.0; n];
    let mut y = vec![1.0; n];
    let mut rows = vec![0.0; n1];
    k.matvec(&y, &mut x);
    x.iter_mut().for_each(|v| *v = v.max(0.0));
    sinkhorn_with(&mut x, n1, n2, s.sinkhorn_iter, s.sinkhorn_tol, &mut rows);
    let (mut iterations, mut converged) = (0, s.max_iter == 0);
    for _ in 0..s.max_iter {
        iterations += 1;
        k.matvec(&x, &mut y);
        for (v, &xv) in y.iter_mut().zip(&x) {
            *v = (*v).max(0.0) * xv;
        }
        sinkhorn_with(&mut y, n1, n2, s.sinkhorn_iter, s.sinkhorn_tol, &mut rows);
        let change: f64 = y.iter().zip(&x).map(|(a, b)| (a - b).abs()).sum();
        std::mem::swap(&mut x, &mut y);
        if change < s.tol {
            converged = true;
            break;
        }
    }
    SolverOutput {
        x,
        discrete: None,
        iterations,
        converged,
    }
}
