//! Seeded graph matching (Lyzinski et al., TPAMI 2015), the unseeded case: the Frank–Wolfe
//! method of FAQ (Vogelstein et al. 2015) on the Lawler objective.
//!
//! Maximise `xᵀKx` over doubly stochastic matrices from the barycentre `x = 1/n2`: each step
//! takes the assignment `q = argmax_q qᵀKx` (the Frank–Wolfe vertex, a linear assignment)
//! and the exact line search on [x, q] (the objective is quadratic along the segment: step
//! 1 when the curvature `D ≥ 0`, else `min(-C/D, 1)`). It stops when the step moves `x` by
//! less than `tol` in Frobenius norm per node (graspologic's `eps`) or after `max_iter`
//! steps, and the answer is the projection of the final `x` onto the permutations. This
//! differs from IPFP only in that last step (IPFP keeps the best vertex seen). Seeds (known
//! correspondences, the "S" of SGM) are not supported: with none, SGM is FAQ.
use super::affinity::dot;
use super::assignment::Lap;
use super::method::{check, check_count, impl_settings};
use super::{AffinityOp, SolverOutput};

/// Settings of [`run`].
#[derive(Clone, Debug, PartialEq)]
pub struct SgmSettings {
    /// Most Frank–Wolfe steps. Default 30 (Lyzinski et al., graspologic); at least 1.
    pub max_iter: usize,
    /// Stop when `‖Δx‖_F / √n1` falls below this. Default 0.03 (graspologic's `eps`); ≥ 0.
    pub tol: f64,
}

impl Default for SgmSettings {
    fn default() -> Self {
        SgmSettings {
            max_iter: 30,
            tol: 0.03,
        }
    }
}

impl_settings!(SgmSettings, "sgm", [
    max_iter: int, "most Frank-Wolfe steps";
    tol: float, "stop when |dx|_F / sqrt(n1) is below tol";
], |s| {
    check_count("max_iter", s.max_iter)?;
    check("tol", s.tol, 0.0, false, f64::MAX, "must be >= 0")
});

/// Unseeded SGM (FAQ) on `k`, written for `n1 ≤ n2` ([`crate::matching::solve`] pads).
///
/// # Panics
/// When `n1 > n2`.
///
/// # Complexity
/// `O(iterations · (cost(Kx) + n1² n2))`; four vectors of `n1n2`, no allocation per step.
pub fn run<A: AffinityOp + ?Sized>(k: &A, s: &SgmSettings) -> SolverOutput {
    let (n1, n2, n) = (k.n1(), k.n2(), k.dim());
    assert!(
        n1 <= n2,
        "sgm::run needs n1 <= n2 (got {n1} > {n2}); use solve()"
    );
    let mut x = vec![1.0 / n2.max(1) as f64; n];
    let mut y = vec![0.0; n]; // K x
    let mut q = vec![0.0; n];
    let mut kq = vec![0.0; n];
    let mut lap = Lap::new(n1, n2);
    k.matvec(&x, &mut y);
    let (mut iterations, mut converged) = (0, false);
    for _ in 0..s.max_iter {
        if super::stop::requested() {
            break;
        }
        iterations += 1;
        let cols = lap.solve(|i, a| -y[a * n1 + i]);
        q.fill(0.0);
        for (i, &a) in cols.iter().enumerate() {
            q[a * n1 + i] = 1.0;
        }
        k.matvec(&q, &mut kq);
        let (yq, yx, qq) = (dot(&y, &q), dot(&y, &x), dot(&q, &kq));
        let c = yq - yx;
        let d = qq - 2.0 * yq + yx;
        let r = if d >= 0.0 {
            1.0
        } else {
            (-c / d).clamp(0.0, 1.0)
        };
        let mut moved = 0.0;
        for p in 0..n {
            let step = r * (q[p] - x[p]);
            moved += step * step;
            x[p] += step;
            y[p] += r * (kq[p] - y[p]);
        }
        if moved.sqrt() / (n1.max(1) as f64).sqrt() < s.tol {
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
