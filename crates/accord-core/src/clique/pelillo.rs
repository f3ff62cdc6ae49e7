//! Replicator dynamics on the regularised Motzkin–Straus program (Pelillo's baseline in
//! CLIPPER+ Table I).
//!
//! Motzkin–Straus: the maxima of `xᵀAx` over the standard simplex have value `1 - 1/ω`.
//! Unregularised, a local maximiser need not be the characteristic vector of a clique
//! (spurious solutions). Following Bomze (1997) we maximise `xᵀ(A + ½I)x` instead, whose
//! strict local maximisers are exactly the characteristic vectors `1_C/|C|` of maximal
//! cliques. The discrete replicator update `x_i ← x_i (B x)_i / xᵀBx` with `B = A + ½I`
//! increases the objective monotonically (Baum–Eagon). Choices left open:
//! - start: the barycentre `1/n`, perturbed multiplicatively by `1 + perturbation · r_i`
//!   (seeded, `r_i` uniform in `[-1, 1)`) so vertex-transitive graphs do not stay put;
//! - stop: `‖Δx‖₁ < tol`, `max_iter` steps, or the time limit;
//! - extraction: entries above `eps / n` in decreasing `x`, kept when adjacent to all kept so
//!   far, then completed to a maximal clique in decreasing `x` (a converged clique vector is
//!   returned as is; an unconverged one is repaired).

use super::continuous::{simplex_clique, SimplexRun};
use super::settings::{check_count, fraction, impl_solver_settings, nonneg};
use super::{Control, RawClique};
use crate::graph::Graph;

/// Settings of the replicator-dynamics baseline.
#[derive(Clone, Debug, PartialEq)]
pub struct PelilloSettings {
    /// Most replicator steps. Default 20000; at least 1.
    pub max_iter: usize,
    /// Stop when the ℓ1 change of `x` in one step falls below this. Default 1e-10; ≥ 0.
    pub tol: f64,
    /// Diagonal regularisation `c` in `A + cI`. Default 0.5 (Bomze); in [0, 1).
    pub regularization: f64,
    /// Support threshold, relative to the barycentre value `1/n`. Default 1e-3; in [0, 1).
    pub eps: f64,
    /// Relative size of the seeded start perturbation. Default 1e-3; in [0, 1).
    pub perturbation: f64,
    /// Seed of the start perturbation. Default 0.
    pub seed: u64,
}

impl Default for PelilloSettings {
    fn default() -> Self {
        PelilloSettings {
            max_iter: 20000,
            tol: 1e-10,
            regularization: 0.5,
            eps: 1e-3,
            perturbation: 1e-3,
            seed: 0,
        }
    }
}

impl_solver_settings!(PelilloSettings, "pelillo", [
    max_iter, "most replicator steps";
    tol, "stop when the l1 change of x is below tol";
    regularization, "c in A + cI, in [0, 1)";
    eps, "support threshold relative to 1/n";
    perturbation, "relative start perturbation";
    seed, "seed of the start perturbation";
], |s| {
    check_count("max_iter", s.max_iter)?;
    nonneg("tol", s.tol)?;
    fraction("regularization", s.regularization)?;
    fraction("eps", s.eps)?;
    fraction("perturbation", s.perturbation)
});

/// The `pelillo` solver.
pub(crate) fn solve(g: &Graph, s: &PelilloSettings, control: &Control) -> RawClique {
    let run = SimplexRun {
        c: s.regularization,
        p: 1.0,
        max_iter: s.max_iter,
        tol: s.tol,
        perturbation: s.perturbation,
        seed: s.seed,
        eps: s.eps,
    };
    simplex_clique(g, &run, control)
}
