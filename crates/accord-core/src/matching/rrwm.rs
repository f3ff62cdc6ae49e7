//! Reweighted random walks for graph matching (Cho, Lee & Lee, ECCV 2010, Alg. 1), as in the
//! authors' released code that FGM runs.
//!
//! `P = K / d_max` (`d_max` the largest row sum of `K`). With `x` the walk's state and `y`
//! the reweighted jump, both of unit ℓ1 norm and starting uniform, each step is
//! `x ← P(αx + (1 - α)y)` (normalised to sum 1), then `y ← Sinkhorn(exp(β x / max x))`
//! (normalised to sum 1). It stops when `min(‖x - x₋₁‖², ‖x - x₋₂‖²) < tol` (the second
//! term catches two-cycles) or after `max_iter` steps; `x` is the continuous answer.
//! α weighs the walk and `1 - α` the jump, as in the paper and the authors' code
//! (`c = 0.2`); pygmtools' `rrwm` puts its `alpha` on the jump instead.
use super::method::{check, check_count, impl_settings};
use super::sinkhorn::sinkhorn_with;
use super::{AffinityOp, SolverOutput};

/// Settings of [`run`].
#[derive(Clone, Debug, PartialEq)]
pub struct RrwmSettings {
    /// Weight of the random walk against the reweighted jump. Default 0.2; in [0, 1].
    pub alpha: f64,
    /// Inflation `β` of the jump, `exp(β x / max x)`. Default 30; in (0, 700].
    pub beta: f64,
    /// Most walk steps. Default 300; at least 1.
    pub max_iter: usize,
    /// Stop when the squared ℓ2 change of `x` is below this. Default 1e-25; ≥ 0.
    pub tol: f64,
    /// Most Sinkhorn passes per step. Default 100. The authors' code runs Sinkhorn to its
    /// tolerance; 100 passes give the same CMU accuracies as 1000 (Hotel gap 80: 0.738, FGM
    /// 0.737) at a fraction of the time, while pygmtools' 20 fall short there (0.714).
    /// At least 1.
    pub sinkhorn_iter: usize,
    /// Sinkhorn stops when every row sum is within this of 1. Default 1e-3; > 0.
    pub sinkhorn_tol: f64,
}

impl Default for RrwmSettings {
    fn default() -> Self {
        RrwmSettings {
            alpha: 0.2,
            beta: 30.0,
            max_iter: 300,
            tol: 1e-25,
            sinkhorn_iter: 100,
            sinkhorn_tol: 1e-3,
        }
    }
}

impl_settings!(RrwmSettings, "rrwm", [
    alpha: float, "weight of the random walk against the reweighted jump, in [0, 1]";
    beta: float, "inflation of the jump exp(beta x / max x), in (0, 700]";
    max_iter: int, "most walk steps";
    tol: float, "stop when the squared l2 change of x is below tol";
    sinkhorn_iter: int, "most Sinkhorn passes per step";
    sinkhorn_tol: float, "Sinkhorn tolerance on the row sums";
], |s| {
    check("alpha", s.alpha, 0.0, false, 1.0, "must be in [0, 1]")?;
    check("beta", s.beta, 0.0, true, 700.0, "must be in (0, 700]")?;
    check_count("max_iter", s.max_iter)?;
    check("tol", s.tol, 0.0, false, f64::MAX, "must be >= 0")?;
    check_count("sinkhorn_iter", s.sinkhorn_iter)?;
    check("sinkhorn_tol", s.sinkhorn_tol, 0.0, true, f64::MAX, "must be > 0")
});

fn normalise_l1(v: &mut [f64]) {
    let s: f64 = v.iter().sum();
    if s > 0.0 {
        let inv = 1.0 / s;
        v.iter_mut().for_each(|e| *e *= inv);
    }
}

/// RRWM on `k` (non-negative `K`; [`crate::matching::solve`] pads to square).
///
/// # Complexity
/// `O(iterations · (cost(Kx) + sinkhorn passes · n1n2))`; five vectors of `n1n2`.
pub fn run<A: AffinityOp + ?Sized>(k: &A, s: &RrwmSettings) -> SolverOutput {
    let (n1, n2, n) = (k.n1(), k.n2(), k.dim());
    let uniform = 1.0 / n.max(1) as f64;
    let mut x = vec![uniform; n];
    let mut x1 = vec![uniform; n];
    let mut x2 = vec![uniform; n];
    let mut y = vec![uniform; n];
    let mut mix = vec![0.0; n];
    let mut rows = vec![0.0; n1];
    // d_max from K·1
    mix.fill(1.0);
    k.matvec(&mix, &mut x);
    let dmax = x.iter().cloned().fold(0.0f64, f64::max);
    if dmax <= 0.0 {
        x.fill(uniform);
        return SolverOutput {
            x,
            discrete: None,
            iterations: 0,
            converged: true,
        };
    }
    let inv_d = 1.0 / dmax;
    let (mut iterations, mut converged) = (0, false);
    for _ in 0..s.max_iter {
        if super::stop::requested() {
            break;
        }
        iterations += 1;
        for p in 0..n {
            mix[p] = s.alpha * x1[p] + (1.0 - s.alpha) * y[p];
        }
        k.matvec(&mix, &mut x);
        x.iter_mut().for_each(|v| *v *= inv_d);
        normalise_l1(&mut x);
        let xmax = x.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        if xmax > 0.0 {
            // exp(β x / max x), shifted by its maximum exp(β) (cancels in Sinkhorn)
            let amp = s.beta / xmax;
            for p in 0..n {
                y[p] = (amp * (x[p] - xmax)).exp();
            }
        } else {
            y.fill(1.0);
        }
        sinkhorn_with(&mut y, n1, n2, s.sinkhorn_iter, s.sinkhorn_tol, &mut rows);
        normalise_l1(&mut y);
        let (mut d1, mut d2) = (0.0, 0.0);
        for p in 0..n {
            d1 += (x[p] - x1[p]) * (x[p] - x1[p]);
            d2 += (x[p] - x2[p]) * (x[p] - x2[p]);
        }
        std::mem::swap(&mut x2, &mut x1); // x2 ← x₋₁
        x1.copy_from_slice(&x); // x1 ← x
        if d1.min(d2) < s.tol {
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
