//! Multiplicative updates for the Motzkin–Straus program after Ding, Li & Jordan (2008),
//! "Nonnegative matrix factorization for combinatorial optimization: spectral clustering,
//! graph matching, and clique finding" (the "Ding" baseline of CLIPPER+ Table I).
//!
//! Ding et al. derive NMF-style, provably monotone multiplicative rules for quadratic
//! programs with non-negative data. For clique finding on the Motzkin–Straus program
//! `max xᵀAx, 1ᵀx = 1, x ≥ 0` we use the square-root rule
//! `x_i ← x_i ((A x)_i / xᵀAx)^{1/2}` followed by renormalisation to `1ᵀx = 1`; its fixed points
//! satisfy `(A x)_i = xᵀAx` on the support, the KKT conditions of the program. The exponent ½
//! is our reading of their rule (we could not check the paper's text here); it is a setting.
//! As in their formulation, `A` is *not* regularised, so spurious (non-clique) maximisers can
//! occur — the support is therefore always verified and repaired. Other choices as in
//! [`pelillo`](super::pelillo): barycentre start with a seeded perturbation, ℓ1 stopping test,
//! extraction by greedy rounding in decreasing `x` and completion to a maximal clique.

use super::continuous::{simplex_clique, SimplexRun};
use super::settings::{check_count, check_f64, fraction, impl_solver_settings, nonneg};
use super::{Control, RawClique};
use crate::graph::Graph;

/// Settings of the Ding–Li–Jordan baseline.
#[derive(Clone, Debug, PartialEq)]
pub struct DingSettings {
    /// Most multiplicative steps. Default 20000; at least 1.
    pub max_iter: usize,
    /// Stop when the ℓ1 change of `x` in one step falls below this. Default 1e-10; ≥ 0.
    pub tol: f64,
    /// Exponent of the update ratio. Default 0.5; in (0, 1].
    pub exponent: f64,
    /// Support threshold, relative to the barycentre value `1/n`. Default 1e-3; in [0, 1).
    pub eps: f64,
    /// Relative size of the seeded start perturbation. Default 1e-3; in [0, 1).
    pub perturbation: f64,
    /// Seed of the start perturbation. Default 0.
    pub seed: u64,
}

impl Default for DingSettings {
    fn default() -> Self {
        DingSettings {
            max_iter: 20000,
            tol: 1e-10,
            exponent: 0.5,
            eps: 1e-3,
            perturbation: 1e-3,
            seed: 0,
        }
    }
}

impl_solver_settings!(DingSettings, "ding", [
    max_iter, "most multiplicative steps";
    tol, "stop when the l1 change of x is below tol";
    exponent, "exponent of the update ratio, in (0, 1]";
    eps, "support threshold relative to 1/n";
    perturbation, "relative start perturbation";
    seed, "seed of the start perturbation";
], |s| {
    check_count("max_iter", s.max_iter)?;
    nonneg("tol", s.tol)?;
    check_f64("exponent", s.exponent, 0.0, true, 1.0, false, "must be in (0, 1]")?;
    fraction("eps", s.eps)?;
    fraction("perturbation", s.perturbation)
});

/// The `ding` solver.
pub(crate) fn solve(g: &Graph, s: &DingSettings, control: &Control) -> RawClique {
    let run = SimplexRun {
        c: 0.0,
        p: s.exponent,
        max_iter: s.max_iter,
        tol: s.tol,
        perturbation: s.perturbation,
        seed: s.seed,
        eps: s.eps,
    };
    simplex_clique(g, &run, control)
}
