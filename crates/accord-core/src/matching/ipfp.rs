//! Integer projected fixed point (Leordeanu, Hebert & Sukthankar, NIPS 2009, Alg. 1).
//!
//! From a start `x` (IPFP-U: uniform `1/n2`; IPFP-S: the SM eigenvector made doubly
//! stochastic by Sinkhorn), each step takes the best discrete direction
//! `b = argmax_b bᵀKx` (a linear assignment), then the exact line search of `xᵀKx` on the
//! segment [x, b]: with `C = xᵀK(b - x)` and `D = (b - x)ᵀK(b - x)`, the step is 1 if
//! `D ≥ 0` and `min(-C/D, 1)` otherwise. The best `b` seen (by `bᵀKb`) is the answer.
//! One product `Kb` per step: `Kx` is updated by the same convex combination.
use super::affinity::dot;
use super::assignment::Lap;
use super::method::{check, check_count, impl_settings};
use super::sinkhorn::sinkhorn_with;
use super::sm::{self, SmSettings};
use super::{AffinityOp, SolverOutput};

/// Settings of [`run`].
#[derive(Clone, Debug, PartialEq)]
pub struct IpfpSettings {
    /// Most steps. Default 100; at least 1.
    pub max_iter: usize,
    /// Stop when no entry of `x` moves by more than this in a step. Default 1e-9; ≥ 0.
    pub tol: f64,
}

impl Default for IpfpSettings {
    fn default() -> Self {
        IpfpSettings {
            max_iter: 100,
            tol: 1e-9,
        }
    }
}

impl_settings!(IpfpSettings, "ipfp", [
    max_iter: int, "most steps";
    tol: float, "stop when no entry of x moves by more than tol";
], |s| {
    check_count("max_iter", s.max_iter)?;
    check("tol", s.tol, 0.0, false, f64::MAX, "must be >= 0")
});

/// Where IPFP starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// `x = 1/n2` everywhere (IPFP-U).
    Uniform,
    /// The SM eigenvector, clipped at 0 and Sinkhorn-normalised (IPFP-S).
    Spectral,
}

/// IPFP on `k`, written for `n1 ≤ n2` ([`crate::matching::solve`] pads to square).
///
/// # Panics
/// When `n1 > n2` (the linear assignment step needs a column for every row).
///
/// # Complexity
/// `O(iterations · (cost(Kx) + n1² n2))`; five vectors of `n1n2`, no allocation per step.
pub fn run<A: AffinityOp + ?Sized>(k: &A, s: &IpfpSettings, start: Start) -> SolverOutput {
    let (n1, n2, n) = (k.n1(), k.n2(), k.dim());
    assert!(
        n1 <= n2,
        "ipfp::run needs n1 <= n2 (got {n1} > {n2}); use solve()"
    );
    let mut x = match start {
        Start::Uniform => vec![1.0 / n2.max(1) as f64; n],
        Start::Spectral => {
            let mut v = sm::run(k, &SmSettings::default()).x;
            v.iter_mut().for_each(|e| *e = e.max(0.0));
            let mut rows = vec![0.0; n1];
            sinkhorn_with(&mut v, n1, n2, 1000, 1e-9, &mut rows);
            v
        }
    };
    let mut y = vec![0.0; n]; // K x
    let mut b = vec![0.0; n];
    let mut kb = vec![0.0; n];
    let mut best = vec![0usize; n1];
    let mut best_score = f64::NEG_INFINITY;
    let mut lap = Lap::new(n1, n2);
    k.matvec(&x, &mut y);
    let (mut iterations, mut converged) = (0, false);
    for _ in 0..s.max_iter {
        if super::stop::requested() {
            break;
        }
        iterations += 1;
        let cols = lap.solve(|i, a| -y[a * n1 + i]);
        b.fill(0.0);
        for (i, &a) in cols.iter().enumerate() {
            b[a * n1 + i] = 1.0;
        }
        k.matvec(&b, &mut kb);
        let score = dot(&b, &kb);
        if score > best_score {
            best_score = score;
            best.copy_from_slice(cols);
        }
        // C = xᵀK(b - x) = yᵀ(b - x); D = bᵀKb - 2 bᵀKx + xᵀKx (K symmetric)
        let (yb, yx) = (dot(&y, &b), dot(&y, &x));
        let c = yb - yx;
        let d = score - 2.0 * yb + yx;
        let r = if d >= 0.0 {
            1.0
        } else {
            (-c / d).clamp(0.0, 1.0)
        };
        let mut moved: f64 = 0.0;
        for p in 0..n {
            let step = r * (b[p] - x[p]);
            moved = moved.max(step.abs());
            x[p] += step;
            y[p] += r * (kb[p] - y[p]);
        }
        if moved <= s.tol {
            converged = true;
            break;
        }
    }
    SolverOutput {
        x,
        discrete: Some(best),
        iterations,
        converged,
    }
}
