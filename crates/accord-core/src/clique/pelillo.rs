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

use super::continuous::{
    check_count, check_f64, kcore_bound, round_to_clique, simplex_dynamics, support, unknown,
};
use super::{
    setting_f64, setting_u64, setting_usize, CliqueError, Control, RawClique, SettingValue,
    SolveStats, SolverSettings,
};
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

impl SolverSettings for PelilloSettings {
    fn fields(&self) -> Vec<(&'static str, SettingValue, &'static str)> {
        use SettingValue::{Float, Int};
        vec![
            (
                "max_iter",
                Int(self.max_iter as i64),
                "most replicator steps",
            ),
            (
                "tol",
                Float(self.tol),
                "stop when the l1 change of x is below tol",
            ),
            (
                "regularization",
                Float(self.regularization),
                "c in A + cI, in [0, 1)",
            ),
            ("eps", Float(self.eps), "support threshold relative to 1/n"),
            (
                "perturbation",
                Float(self.perturbation),
                "relative start perturbation",
            ),
            (
                "seed",
                Int(self.seed as i64),
                "seed of the start perturbation",
            ),
        ]
    }

    fn set(&mut self, name: &str, v: SettingValue) -> Result<(), CliqueError> {
        match name {
            "max_iter" => self.max_iter = setting_usize("max_iter", v)?,
            "tol" => self.tol = setting_f64("tol", v)?,
            "regularization" => self.regularization = setting_f64("regularization", v)?,
            "eps" => self.eps = setting_f64("eps", v)?,
            "perturbation" => self.perturbation = setting_f64("perturbation", v)?,
            "seed" => self.seed = setting_u64("seed", v)?,
            _ => return Err(unknown("pelillo", name, &self.fields())),
        }
        Ok(())
    }

    fn validate(&self) -> Result<(), CliqueError> {
        check_count("max_iter", self.max_iter)?;
        check_f64("tol", self.tol, 0.0, false, f64::MAX, false, "must be >= 0")?;
        check_f64(
            "regularization",
            self.regularization,
            0.0,
            false,
            1.0,
            true,
            "must be in [0, 1)",
        )?;
        check_f64("eps", self.eps, 0.0, false, 1.0, true, "must be in [0, 1)")?;
        check_f64(
            "perturbation",
            self.perturbation,
            0.0,
            false,
            1.0,
            true,
            "must be in [0, 1)",
        )
    }
}

/// The `pelillo` solver.
pub(crate) fn solve(g: &Graph, s: &PelilloSettings, control: &Control) -> RawClique {
    let n = g.n();
    if n == 0 {
        return RawClique::default();
    }
    let (x, iters, timed_out) = simplex_dynamics(
        g,
        s.regularization,
        1.0,
        s.max_iter,
        s.tol,
        s.perturbation,
        s.seed,
        control,
    );
    let (vertices, _) = round_to_clique(g, &x, &support(&x, s.eps / n as f64));
    RawClique {
        vertices,
        optimal: false,
        upper_bound: kcore_bound(g),
        stats: SolveStats {
            nodes: iters,
            timed_out,
        },
    }
}
