//! Probabilistic matching (Zass & Shashua, CVPR 2008), second-order case.
//!
//! Zass & Shashua read `K` as (unnormalised) probabilities of pairs of assignments and fit
//! `K ≈ x xᵀ` in relative entropy. Without the assignment constraints the fit is the
//! marginalisation `x ∝ K1`; with them the estimate is projected onto the doubly
//! stochastic matrices by Sinkhorn. This implements that start and then the
//! multiplicative fixed point of the same fit, `x ← Sinkhorn(x ∘ Kx)`, for up to `max_iter`
//! steps (the default `max_iter = 0` is the one-shot marginalisation), stopping when `Σ|Δx| < tol`.
//!
//! `projection = 1` projects as Zass & Shashua's own code does (`nearestDSmax_RE`, kept in
//! FGM's benchmark): Bregman steps in relative entropy for row sums ≤ 1, column sums ≤ 1
//! and total `n1` (for square problems the doubly stochastic set again), stopped at
//! precision 0.01 and the three iterates averaged. That early stop is what FGM's published
//! PM curve measures: CMU House, all pairs, gap 90: 0.489 (published 0.489) against 0.432
//! with the exact (Sinkhorn) projection.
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
    /// 0 (default): Sinkhorn; 1: the authors' Bregman projection at precision 0.01.
    pub projection: usize,
}

impl Default for PmSettings {
    fn default() -> Self {
        PmSettings {
            max_iter: 0,
            tol: 1e-6,
            sinkhorn_iter: 1000,
            sinkhorn_tol: 1e-6,
            projection: 0,
        }
    }
}

impl_settings!(PmSettings, "pm", [
    max_iter: int, "most multiplicative steps after the marginalisation (0: one-shot)";
    tol: float, "stop when sum |dx| is below tol";
    sinkhorn_iter: int, "most Sinkhorn passes per projection";
    sinkhorn_tol: float, "Sinkhorn tolerance on the row sums";
    projection: int, "0: Sinkhorn; 1: Zass & Shashua's Bregman projection at precision 0.01";
], |s| {
    check("tol", s.tol, 0.0, false, f64::MAX, "must be >= 0")?;
    super::method::check_count("sinkhorn_iter", s.sinkhorn_iter)?;
    check("sinkhorn_tol", s.sinkhorn_tol, 0.0, true, f64::MAX, "must be > 0")?;
    check("projection", s.projection as f64, 0.0, false, 1.0, "must be 0 or 1")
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
    let mut project = |v: &mut Vec<f64>| {
        if s.projection == 1 {
            *v = zass_projection(v, n1, n2, n1 as f64, ZASS_PRECISION, ZASS_LOOPS);
        } else {
            sinkhorn_with(v, n1, n2, s.sinkhorn_iter, s.sinkhorn_tol, &mut rows);
        }
    };
    k.matvec(&y, &mut x);
    x.iter_mut().for_each(|v| *v = v.max(0.0));
    project(&mut x);
    let (mut iterations, mut converged) = (0, s.max_iter == 0);
    for _ in 0..s.max_iter {
        if super::stop::requested() {
            break;
        }
        iterations += 1;
        k.matvec(&x, &mut y);
        for (v, &xv) in y.iter_mut().zip(&x) {
            *v = (*v).max(0.0) * xv;
        }
        project(&mut y);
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

/// Precision and iteration cap of Zass & Shashua's projection (their code's defaults).
const ZASS_PRECISION: f64 = 0.01;
const ZASS_LOOPS: usize = 1000;

/// Zass & Shashua's `nearestDSmax_RE`: the matrix nearest to `y` (`n1 × n2`, column-major)
/// in relative entropy with row and column sums at most 1 and all entries summing to
/// `total`, by cyclic Bregman projections with one multiplier matrix per constraint set,
/// stopped when the three iterates agree to `precision`; returns their mean. A transcription
/// of the authors' steps, their IEEE edge cases included (a ratio under machine epsilon is
/// raised to it, NaN entries are zeroed after every step).
fn zass_projection(
    y: &[f64],
    n1: usize,
    n2: usize,
    total: f64,
    precision: f64,
    max_loops: usize,
) -> Vec<f64> {
    let n = y.len();
    let sum: f64 = y.iter().sum();
    if sum.is_nan() || sum <= 0.0 {
        return vec![0.0; n]; // nothing to scale: every assignment scores alike
    }
    let rows: Vec<Vec<usize>> = (0..n1)
        .map(|i| (0..n2).map(|a| a * n1 + i).collect())
        .collect();
    let cols: Vec<Vec<usize>> = (0..n2).map(|a| (a * n1..(a + 1) * n1).collect()).collect();
    let all: Vec<usize> = (0..n).collect();
    let start: Vec<f64> = y.iter().map(|v| total * v / sum).collect();
    let (mut f1, mut f2, mut f3) = (start.clone(), start.clone(), start);
    let (mut l1, mut l2, mut l3) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut h = vec![0.0; n];
    let ratio = |t: usize, f: &[f64]| y[t] / (f[t] + f64::EPSILON);
    for _ in 0..max_loops {
        // row sums at most 1
        for t in 0..n {
            h[t] = ratio(t, &f3) - l1[t];
        }
        capped(y, &h, &rows, 1.0, precision, &mut f1);
        for t in 0..n {
            l1[t] += ratio(t, &f1) - ratio(t, &f3);
        }
        // column sums at most 1
        for t in 0..n {
            h[t] = ratio(t, &f1) - l2[t];
        }
        capped(y, &h, &cols, 1.0, precision, &mut f2);
        for t in 0..n {
            l2[t] += ratio(t, &f2) - ratio(t, &f1);
        }
        // the total
        for t in 0..n {
            h[t] = ratio(t, &f2) - l3[t];
        }
        exact_total(y, &h, &all, total, precision, &mut f3);
        f3.iter_mut().filter(|v| v.is_nan()).for_each(|v| *v = 0.0);
        for t in 0..n {
            l3[t] += ratio(t, &f3) - ratio(t, &f2);
        }
        let gap = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(u, v)| (u - v).abs())
                .fold(0.0, f64::max)
        };
        if gap(&f1, &f2) < precision && gap(&f1, &f3) < precision {
            break;
        }
    }
    (0..n).map(|t| (f1[t] + f2[t] + f3[t]) / 3.0).collect()
}

/// `out = y / h` (at least machine epsilon), then each group whose sum exceeds `cap` is
/// replaced by [`exact_total`] with that cap; NaN entries are zeroed.
fn capped(y: &[f64], h: &[f64], groups: &[Vec<usize>], cap: f64, precision: f64, out: &mut [f64]) {
    for t in 0..y.len() {
        let v = y[t] / h[t];
        out[t] = if v < f64::EPSILON { f64::EPSILON } else { v };
    }
    for g in groups {
        let s: f64 = g.iter().map(|&t| out[t]).sum();
        if s > cap {
            exact_total(y, h, g, cap, precision, out);
        }
    }
    out.iter_mut().filter(|v| v.is_nan()).for_each(|v| *v = 0.0);
}

/// On the entries `g`: `out = y / (h + α)` for an `α` found by a step search (at most 50
/// steps) that brings their sum into `[total - precision, total]`.
fn exact_total(y: &[f64], h: &[f64], g: &[usize], total: f64, precision: f64, out: &mut [f64]) {
    let eps = f64::EPSILON;
    let low = total - precision;
    let hmin = g.iter().map(|&t| h[t]).fold(f64::INFINITY, f64::min);
    let mut cur = -hmin + eps;
    let mut step = (cur / 10.0).abs().max(10.0);
    for _ in 0..50 {
        let alpha = cur + step;
        let mut s = 0.0;
        for &t in g {
            out[t] = y[t] / (h[t] + alpha + eps);
            s += out[t];
        }
        if s > total {
            cur = alpha;
        } else if s < low {
            step /= 2.0;
        } else {
            return;
        }
    }
}
