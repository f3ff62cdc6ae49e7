//! Graduated assignment (Gold & Rangarajan, TPAMI 1996, Fig. 1, without the slack row and
//! column: [`crate::matching::solve`] pads to square instead).
//!
//! Deterministic annealing of `-½ xᵀKx` over doubly stochastic matrices: for `β` from
//! `beta0` up to `beta_max`, multiplying by `beta_rate`, repeat up to `inner_iter` times:
//! `Q = Kx`, `x = exp(β(Q - max Q))`, Sinkhorn; leave the inner loop early when
//! `Σ|Δx| < inner_tol`. The parameters default to the paper's (β₀ = 0.5, β_f = 10,
//! β_r = 1.075, I₀ = 4, I₁ = 30, ε₀ = 0.5, ε₁ = 0.05). `K` is used as given, so the
//! schedule depends on its scale.
//!
//! `normalize = 1` first scales `K` so that its entries sum to `n1·n2`, as the GA of FGM's
//! benchmark code does (Cour's implementation, `gmPosCGrad`); with it the CMU House curve
//! of FGM's paper is reproduced (m-acc 0.537 at gap 90 over all pairs, against 1.0 with `K`
//! as given, where the same β schedule runs at a lower effective temperature).
use super::method::{check, check_count, impl_settings};
use super::sinkhorn::sinkhorn_with;
use super::{AffinityOp, SolverOutput};

/// Settings of [`run`].
#[derive(Clone, Debug, PartialEq)]
pub struct GaSettings {
    /// Initial inverse temperature. Default 0.5; > 0.
    pub beta0: f64,
    /// Final inverse temperature. Default 10; ≥ `beta0`.
    pub beta_max: f64,
    /// Factor of `β` per outer step. Default 1.075; > 1.
    pub beta_rate: f64,
    /// Most inner steps per temperature. Default 4; at least 1.
    pub inner_iter: usize,
    /// Inner loop stops when `Σ|Δx|` is below this. Default 0.5; ≥ 0.
    pub inner_tol: f64,
    /// Most Sinkhorn passes. Default 30; at least 1.
    pub sinkhorn_iter: usize,
    /// Sinkhorn stops when every row sum is within this of 1. Default 0.05; > 0.
    pub sinkhorn_tol: f64,
    /// 1: scale `K` so its entries sum to `n1·n2` (FGM's benchmark GA; no scaling when the
    /// sum is not positive); 0 (default): `K` as given.
    pub normalize: usize,
}

impl Default for GaSettings {
    fn default() -> Self {
        GaSettings {
            beta0: 0.5,
            beta_max: 10.0,
            beta_rate: 1.075,
            inner_iter: 4,
            inner_tol: 0.5,
            sinkhorn_iter: 30,
            sinkhorn_tol: 0.05,
            normalize: 0,
        }
    }
}

impl_settings!(GaSettings, "ga", [
    beta0: float, "initial inverse temperature, > 0";
    beta_max: float, "final inverse temperature, >= beta0";
    beta_rate: float, "factor of beta per outer step, > 1";
    inner_iter: int, "most inner steps per temperature";
    inner_tol: float, "inner loop stops when sum |dx| is below inner_tol";
    sinkhorn_iter: int, "most Sinkhorn passes";
    sinkhorn_tol: float, "Sinkhorn tolerance on the row sums";
    normalize: int, "1: scale K to entries summing to n1*n2 first (FGM's benchmark GA)";
], |s| {
    check("beta0", s.beta0, 0.0, true, 1e6, "must be in (0, 1e6]")?;
    check("beta_max", s.beta_max, s.beta0, false, 1e6, "must be in [beta0, 1e6]")?;
    check("beta_rate", s.beta_rate, 1.0, true, 1e3, "must be in (1, 1e3]")?;
    check_count("inner_iter", s.inner_iter)?;
    check("inner_tol", s.inner_tol, 0.0, false, f64::MAX, "must be >= 0")?;
    check_count("sinkhorn_iter", s.sinkhorn_iter)?;
    check("sinkhorn_tol", s.sinkhorn_tol, 0.0, true, f64::MAX, "must be > 0")?;
    check("normalize", s.normalize as f64, 0.0, false, 1.0, "must be 0 or 1")
});

/// Graduated assignment on `k`.
///
/// # Complexity
/// `O(T · inner_iter · (cost(Kx) + sinkhorn_iter · n1n2))` with
/// `T = ⌈log(beta_max/beta0) / log(beta_rate)⌉` (42 by default); three vectors of `n1n2`.
pub fn run<A: AffinityOp + ?Sized>(k: &A, s: &GaSettings) -> SolverOutput {
    let (n1, n2, n) = (k.n1(), k.n2(), k.dim());
    let mut x = vec![1.0 / n2.max(1) as f64; n];
    let mut q = vec![0.0; n];
    let mut rows = vec![0.0; n1];
    let mut beta = s.beta0;
    let (mut iterations, mut converged) = (0, false);
    // K · scale has entries summing to n1·n2 (1ᵀK1 by one product)
    let scale = if s.normalize == 1 {
        let ones = vec![1.0; n];
        k.matvec(&ones, &mut q);
        let total: f64 = q.iter().sum();
        if total > 0.0 {
            n as f64 / total
        } else {
            1.0
        }
    } else {
        1.0
    };
    while beta <= s.beta_max * (1.0 + 1e-12) {
        for _ in 0..s.inner_iter {
            if super::stop::requested() {
                break;
            }
            iterations += 1;
            k.matvec(&x, &mut q);
            let qmax = q.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            for v in q.iter_mut() {
                *v = (beta * scale * (*v - qmax)).exp();
            }
            sinkhorn_with(&mut q, n1, n2, s.sinkhorn_iter, s.sinkhorn_tol, &mut rows);
            let change: f64 = q.iter().zip(&x).map(|(a, b)| (a - b).abs()).sum();
            std::mem::swap(&mut x, &mut q);
            converged = change < s.inner_tol;
            if converged {
                break;
            }
        }
        beta *= s.beta_rate;
    }
    SolverOutput {
        x,
        discrete: None,
        iterations,
        converged,
    }
}
