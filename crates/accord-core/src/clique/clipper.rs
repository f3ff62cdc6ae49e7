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
    kcore_bound, mbar_entry, md_from_au, norm2, round_to_clique, support_is_clique, AdjOp,
    SplitMix64,
};
use super::settings::{check_count, fraction, impl_solver_settings, nonneg, open_unit, positive};
use super::{Control, RawClique, SolveStats};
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

impl_solver_settings!(ClipperSettings, "clipper", [
    max_outer, "most d increases";
    max_inner, "most gradient steps per d";
    max_line_search, "most step reductions";
    step, "initial step of every gradient step";
    beta, "step reduction factor, in (0, 1)";
    tol_u, "inner loop stops when |du| < tol_u";
    tol_f, "inner loop stops when |dF| < tol_f";
    eps, "numerical zero for u";
    seed, "seed of the random start";
], |s| {
    check_count("max_outer", s.max_outer)?;
    check_count("max_inner", s.max_inner)?;
    check_count("max_line_search", s.max_line_search)?;
    positive("step", s.step)?;
    open_unit("beta", s.beta)?;
    nonneg("tol_u", s.tol_u)?;
    nonneg("tol_f", s.tol_f)?;
    fraction("eps", s.eps)
});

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
                // a trial costs a full product: the limit is checked per trial
                if control.should_stop() {
                    timed_out = true;
                    break 'outer;
                }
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
    let heavier = |a: &u32, b: &u32| u[*b as usize].total_cmp(&u[*a as usize]).then(a.cmp(b));
    if order.len() > k {
        order.select_nth_unstable_by(k, heavier);
        order.truncate(k);
    }
    order.sort_by(heavier);
    let (vertices, _) = round_to_clique(g, &u, &order, control);
    RawClique {
        vertices,
        optimal: false,
        upper_bound: kcore_bound(g, control),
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
