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

use super::continuous::{
    check_count, check_f64, kcore_bound, round_to_clique, simplex_dynamics, support, unknown,
};
use super::{
    setting_f64, setting_u64, setting_usize, CliqueError, Control, RawClique, SettingValue,
    SolveStats, SolverSettings,
};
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

impl SolverSettings for DingSettings {
    fn fields(&self) -> Vec<(&'static str, SettingValue, &'static str)> {
        use SettingValue::{Float, Int};
        vec![
            (
                "max_iter",
                Int(self.max_iter as i64),
                "most multiplicative steps",
            ),
            (
                "tol",
                Float(self.tol),
                "stop when the l1 change of x is below tol",
            ),
            (
                "exponent",
                Float(self.exponent),
                "exponent of the update ratio, in (0, 1]",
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
            "exponent" => self.exponent = setting_f64("exponent", v)?,
            "eps" => self.eps = setting_f64("eps", v)?,
            "perturbation" => self.perturbation = setting_f64("perturbation", v)?,
            "seed" => self.seed = setting_u64("seed", v)?,
            _ => return Err(unknown("ding", name, &self.fields())),
        }
        Ok(())
    }

    fn validate(&self) -> Result<(), CliqueError> {
        check_count("max_iter", self.max_iter)?;
        check_f64("tol", self.tol, 0.0, false, f64::MAX, false, "must be >= 0")?;
        check_f64(
            "exponent",
            self.exponent,
            0.0,
            true,
            1.0,
            false,
            "must be in (0, 1]",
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

/// The `ding` solver.
pub(crate) fn solve(g: &Graph, s: &DingSettings, control: &Control) -> RawClique {
    let n = g.n();
    if n == 0 {
        return RawClique::default();
    }
    let (x, iters, timed_out) = simplex_dynamics(
        g,
        0.0,
        s.exponent,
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
