//! The original CLIPPER relaxation (Lusk, Fathian & How, ICRA 2021), the "CLIPPER" baseline of
//! CLIPPER+ Table I.
//!
//! Same problem as [`relax`](super::relax) — maximise `uᵀM_d u` on `u ≥ 0, ‖u‖ = 1` with the
//! `d` homotopy and the same increase rule `Δd = min (M u)_i / (M̄ u)_i` — but without Armijo:
//! every gradient step starts from the fixed step `step` (default 1) and the step is only
//! shrunk by `beta` while the objective *decreases* (monotone backtracking, no sufficient-
//! increase test, no step carried between iterations), as in the authors' released code.
//! The start is a seeded uniform random vector in `[0, 1)ⁿ` (the original `randvec`), followed
//! by one power step. Extraction follows the original: the `round(F)` largest entries of `u`
//! (`F ≈ |C|` at a clique vector), rounded here greedily in decreasing `u` and completed to a
//! maximal clique, so a non-clique is never returned. `M_d` is applied implicitly (O(n + m)).

use super::continuous::{
    check_count, check_f64, kcore_bound, mbar_entry, md_from_au, norm2, round_to_clique,
    support_is_clique, unknown, AdjOp, SplitMix64,
};
use super::{
    setting_f64, setting_u64, setting_usize, CliqueError, Control, RawClique, SettingValue,
    SolveStats, SolverSettings,
};
use crate::graph::Graph;

/// Settings of the original CLIPPER solver.
#[derive(Clone, Debug, PartialEq)]
pub struct ClipperSettings {
    /// Most `d` increases. Default 1000; at least 1.
    pub max_outer: usize,
    /// Most gradient steps per `d`. Default 200; at least 1.
    pub max_inner: usize,
    /// Most step halvings per gradient step. Default 99; at least 1.
    pub max_line_search: usize,
    /// Initial step of every gradient step. Default 1; > 0.
    pub step: f64,
    /// Step reduction factor when the objective decreases. Default 0.25; in (0, 1).
    pub beta: f64,
    /// Inner loop stops when `‖Δu‖` falls below this. Default 1e-8; ≥ 0.
    pub tol_u: f64,
    /// Inner loop stops when `|ΔF|` falls below this. Default 1e-9; ≥ 0.
    pub tol_f: f64,
    /// Numerical zero for `u` and `M̄u`. Default 1e-9; in [0, 1).
    pub eps: f64,
    /// Seed of the random start vector. Default 0.
    pub seed: u64,
}

impl Default for ClipperSettings {
    fn default() -> Self {
        ClipperSettings {
            max_outer: 1000,
            max_inner: 200,
            max_line_search: 99,
            step: 1.0,
            beta: 0.25,
            tol_u: 1e-8,
            tol_f: 1e-9,
            eps: 1e-9,
            seed: 0,
        }
    }
}

impl SolverSettings for ClipperSettings {
    fn fields(&self) -> Vec<(&'static str, SettingValue, &'static str)> {
        use SettingValue::{Float, Int};
        vec![
            ("max_outer", Int(self.max_outer as i64), "most d increases"),
            (
                "max_inner",
                Int(self.max_inner as i64),
                "most gradient steps per d",
            ),
            (
                "max_line_search",
                Int(self.max_line_search as i64),
                "most step reductions",
            ),
            (
                "step",
                Float(self.step),
                "initial step of every gradient step",
            ),
            ("beta", Float(self.beta), "step reduction factor, in (0, 1)"),
            (
                "tol_u",
                Float(self.tol_u),
                "inner loop stops when |du| < tol_u",
            ),
            (
                "tol_f",
                Float(self.tol_f),
                "inner loop stops when |dF| < tol_f",
            ),
            ("eps", Float(self.eps), "numerical zero for u"),
            ("seed", Int(self.seed as i64), "seed of the random start"),
        ]
    }

    fn set(&mut self, name: &str, v: SettingValue) -> Result<(), CliqueError> {
        match name {
            "max_outer" => self.max_outer = setting_usize("max_outer", v)?,
            "max_inner" => self.max_inner = setting_usize("max_inner", v)?,
            "max_line_search" => self.max_line_search = setting_usize("max_line_search", v)?,
            "step" => self.step = setting_f64("step", v)?,
            "beta" => self.beta = setting_f64("beta", v)?,
            "tol_u" => self.tol_u = setting_f64("tol_u", v)?,
            "tol_f" => self.tol_f = setting_f64("tol_f", v)?,
            "eps" => self.eps = setting_f64("eps", v)?,
            "seed" => self.seed = setting_u64("seed", v)?,
            _ => return Err(unknown("clipper", name, &self.fields())),
        }
        Ok(())
    }

    fn validate(&self) -> Result<(), CliqueError> {
        check_count("max_outer", self.max_outer)?;
        check_count("max_inner", self.max_inner)?;
        check_count("max_line_search", self.max_line_search)?;
        check_f64("step", self.step, 0.0, true, f64::MAX, false, "must be > 0")?;
        check_f64("beta", self.beta, 0.0, true, 1.0, true, "must be in (0, 1)")?;
        check_f64(
            "tol_u",
            self.tol_u,
            0.0,
            false,
            f64::MAX,
            false,
            "must be >= 0",
        )?;
        check_f64(
            "tol_f",
            self.tol_f,
            0.0,
            false,
            f64::MAX,
            false,
            "must be >= 0",
        )?;
        check_f64("eps", self.eps, 0.0, false, 1.0, true, "must be in [0, 1)")
    }
}

/// The `clipper` solver.
pub(crate) fn solve(g: &Graph, st: &ClipperSettings, control: &Control) -> RawClique {
    let n = g.n();
    if n == 0 {
        return RawClique::default();
    }
    let mut rng = SplitMix64::new(st.seed);
    let u0: Vec<f64> = (0..n).map(|_| rng.next_f64()).collect();
    // one power step, u = M u0 / ‖M u0‖
    let mut u = vec![0.0; n];
    g.adj_mul(&u0, &mut u);
    u.iter_mut().zip(&u0).for_each(|(x, &y)| *x += y);
    let nrm = norm2(&u);
    if nrm == 0.0 {
        u.iter_mut().for_each(|x| *x = 1.0 / (n as f64).sqrt());
    } else {
        u.iter_mut().for_each(|x| *x /= nrm);
    }
    let op = AdjOp::new(g);
    let mut au = vec![0.0; n];
    op.mul(&u, &mut au);
    let mut s: f64 = u.iter().sum();
    let mut count = vec![0u32; n];
    let mut d = delta_d(&u, &au, s, st.eps).unwrap_or(0.0);
    let (mut mdu, mut mdunew) = (vec![0.0; n], vec![0.0; n]);
    let (mut unew, mut aunew) = (vec![0.0; n], vec![0.0; n]);
    let mut iters = 0u64;
    let mut timed_out = false;
    let mut f = 0.0;
    'outer: for _ in 0..st.max_outer {
        md_from_au(d, &u, &au, s, &mut mdu);
        f = dot(&u, &mdu);
        for _ in 0..st.max_inner {
            if control.should_stop() {
                timed_out = true;
                break 'outer;
            }
            // the original steps along the full gradient M_d u; the retraction removes the
            // radial part
            let mut alpha = st.step;
            let (mut fnew, mut snew, mut ok) = (f, s, false);
            for _ in 0..st.max_line_search {
                for i in 0..n {
                    unew[i] = (u[i] + alpha * mdu[i]).max(0.0);
                }
                let nr = norm2(&unew);
                if nr == 0.0 || !nr.is_finite() {
                    alpha *= st.beta;
                    continue;
                }
                unew.iter_mut().for_each(|x| *x /= nr);
                op.mul(&unew, &mut aunew);
                snew = unew.iter().sum();
                md_from_au(d, &unew, &aunew, snew, &mut mdunew);
                fnew = dot(&unew, &mdunew);
                if fnew - f < -st.eps {
                    alpha *= st.beta;
                } else {
                    ok = true;
                    break;
                }
            }
            if !ok {
                break; // no non-decreasing step found
            }
            iters += 1;
            let du = unew
                .iter()
                .zip(&u)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            let df = fnew - f;
            std::mem::swap(&mut u, &mut unew);
            std::mem::swap(&mut au, &mut aunew);
            std::mem::swap(&mut mdu, &mut mdunew);
            s = snew;
            f = fnew;
            if du < st.tol_u || df.abs() < st.tol_f {
                break;
            }
        }
        if support_is_clique(g, &u, st.eps, &mut count) {
            break;
        }
        match delta_d(&u, &au, s, st.eps) {
            Some(dd) => d += dd,
            None => break,
        }
    }
    // the round(F) largest entries (original extraction), then verified rounding
    let k = (f.round().max(1.0) as usize).min(n);
    let mut order: Vec<u32> = (0..n as u32).filter(|&v| u[v as usize] > st.eps).collect();
    order.sort_by(|&a, &b| u[b as usize].total_cmp(&u[a as usize]).then(a.cmp(&b)));
    order.truncate(k);
    let (vertices, _) = round_to_clique(g, &u, &order);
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

fn delta_d(u: &[f64], au: &[f64], s: f64, eps: f64) -> Option<f64> {
    (0..u.len())
        .filter_map(|i| {
            let mb = mbar_entry(s, u[i], au[i]);
            (u[i] > eps && mb > eps).then(|| ((au[i] + u[i]) / mb).abs())
        })
        .min_by(f64::total_cmp)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
