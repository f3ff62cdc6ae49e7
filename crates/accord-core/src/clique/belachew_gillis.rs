//! Symmetric rank-one nonnegative approximation (Belachew & Gillis 2017, "Solving the maximum
//! clique problem with symmetric rank-one non-negative matrix approximation"), the "Belachew"
//! baseline of CLIPPER+ Table I.
//!
//! Minimises `‖M_d - x xᵀ‖_F²` over `x ≥ 0` with `M_d = A + I - d (11ᵀ - A - I)`; for `d`
//! large enough its local minima are (scaled) characteristic vectors of maximal cliques.
//!
//! Minimisation is exact cyclic coordinate descent: with the other entries fixed, the
//! objective in `t = x_i` is, up to a constant and a factor 4, `¼t⁴ + ½p t² - q t` with
//! `p = Σ_{j≠i} x_j² - 1` and `q = Σ_{j≠i} M_d(i, j) x_j = (1 + d)(A x)_i + d x_i - d 1ᵀx`;
//! its minimiser over `t ≥ 0` is 0 or a non-negative real root of `t³ + p t - q = 0` (solved
//! in closed form). `A x`, `1ᵀx` and `‖x‖²` are updated in O(deg i) per coordinate, so a full
//! sweep costs O(n + m) and `M_d` is never formed.
//!
//! Schedule (our choice; the paper leaves the increase of `d` to the implementation): a first
//! stage fits `A + I` (`d = 0`) from `x_i ∝ √(deg_i + 1)`, then `d ← d_first` and
//! `d ← d · d_growth` after each stage. A stage runs sweeps until the relative change of `x`
//! falls below `tol` or `max_sweeps`. Stop when the support `{x_i > eps · max x}` is a
//! clique, when `d > n` (the theory's threshold, after which the support is a clique at any
//! stationary point), or after `max_stages`. Entries below `eps · max x` are set to zero at
//! the end of each stage. Extraction: greedy rounding of the support in decreasing `x` and
//! completion to a maximal clique, so a non-clique is never returned. Seeded perturbation of
//! the start as in the other solvers (the degree start is constant on regular graphs).

use super::continuous::{kcore_bound, perturb, round_to_clique, support, support_is_clique};
use super::settings::{check_count, check_f64, fraction, impl_solver_settings, nonneg, positive};
use super::{Control, RawClique, SolveStats};
use crate::graph::Graph;

/// Settings of the Belachew–Gillis baseline.
#[derive(Clone, Debug, PartialEq)]
pub struct BelachewGillisSettings {
    /// Most values of `d` (stages). Default 200; at least 1.
    pub max_stages: usize,
    /// Most coordinate-descent sweeps per stage. Default 100; at least 1.
    pub max_sweeps: usize,
    /// A stage ends when `‖Δx‖ / ‖x‖` over one sweep falls below this. Default 1e-6; ≥ 0.
    pub tol: f64,
    /// Penalty of the first penalised stage. Default 0.01; > 0.
    pub d_first: f64,
    /// Factor by which `d` grows between stages. Default 1.5; > 1.
    pub d_growth: f64,
    /// Support threshold relative to `max x`. Default 1e-6; in [0, 1).
    pub eps: f64,
    /// Relative size of the seeded start perturbation. Default 1e-3; in [0, 1).
    pub perturbation: f64,
    /// Seed of the start perturbation. Default 0.
    pub seed: u64,
}

impl Default for BelachewGillisSettings {
    fn default() -> Self {
        BelachewGillisSettings {
            max_stages: 200,
            max_sweeps: 100,
            tol: 1e-6,
            d_first: 0.01,
            d_growth: 1.5,
            eps: 1e-6,
            perturbation: 1e-3,
            seed: 0,
        }
    }
}

impl_solver_settings!(BelachewGillisSettings, "belachew_gillis", [
    max_stages, "most values of d";
    max_sweeps, "most sweeps per value of d";
    tol, "stage ends when the relative change is below tol";
    d_first, "first positive penalty d";
    d_growth, "growth factor of d, > 1";
    eps, "support threshold relative to max x";
    perturbation, "relative start perturbation";
    seed, "seed of the start perturbation";
], |s| {
    check_count("max_stages", s.max_stages)?;
    check_count("max_sweeps", s.max_sweeps)?;
    nonneg("tol", s.tol)?;
    positive("d_first", s.d_first)?;
    check_f64("d_growth", s.d_growth, 1.0, true, f64::MAX, false, "must be > 1")?;
    fraction("eps", s.eps)?;
    fraction("perturbation", s.perturbation)
});

/// Minimiser over `t ≥ 0` of `¼t⁴ + ½p t² - q t`.
fn coordinate_min(p: f64, q: f64) -> f64 {
    let h = |t: f64| 0.25 * t.powi(4) + 0.5 * p * t * t - q * t;
    let mut best = 0.0;
    let mut hbest = 0.0;
    let mut consider = |t: f64| {
        if t > 0.0 && t.is_finite() && h(t) < hbest {
            hbest = h(t);
            best = t;
        }
    };
    // roots of t³ + p t - q = 0
    let disc = (q / 2.0).powi(2) + (p / 3.0).powi(3);
    if disc >= 0.0 {
        let r = disc.sqrt();
        consider((q / 2.0 + r).cbrt() + (q / 2.0 - r).cbrt());
    } else {
        // three real roots (p < 0): trigonometric form
        let m = 2.0 * (-p / 3.0).sqrt();
        let arg = (-(3.0 * q) / (p * m)).clamp(-1.0, 1.0);
        let theta = arg.acos() / 3.0;
        for k in 0..3 {
            consider(m * (theta - 2.0 * std::f64::consts::PI * k as f64 / 3.0).cos());
        }
    }
    best
}

/// The `belachew_gillis` solver.
pub(crate) fn solve(g: &Graph, st: &BelachewGillisSettings, control: &Control) -> RawClique {
    let n = g.n();
    if n == 0 {
        return RawClique::default();
    }
    let mut x: Vec<f64> = (0..n as u32)
        .map(|v| (g.degree(v) as f64 + 1.0).sqrt())
        .collect();
    perturb(&mut x, st.perturbation, st.seed);
    let scale = 1.0 / (n as f64).sqrt();
    x.iter_mut().for_each(|v| *v *= scale);
    let mut ax = vec![0.0; n];
    let mut count = vec![0u32; n];
    let mut d = 0.0;
    let mut sweeps = 0u64;
    let mut timed_out = false;
    'stages: for _ in 0..st.max_stages {
        g.adj_mul(&x, &mut ax); // refresh against drift
        let mut s: f64 = x.iter().sum();
        let mut nrm2: f64 = x.iter().map(|v| v * v).sum();
        for _ in 0..st.max_sweeps {
            if control.should_stop() {
                timed_out = true;
                break 'stages;
            }
            let mut change2 = 0.0;
            for i in 0..n {
                // a sweep over millions of vertices is long: the limit is checked inside it
                // (each coordinate step leaves x and A x consistent)
                if i % 8192 == 8191 && control.should_stop() {
                    timed_out = true;
                    break 'stages;
                }
                let xi = x[i];
                let p = nrm2 - xi * xi - 1.0;
                let q = (1.0 + d) * ax[i] + d * xi - d * s;
                let t = coordinate_min(p, q);
                let delta = t - xi;
                if delta != 0.0 {
                    for &j in g.neighbors(i as u32) {
                        ax[j as usize] += delta;
                    }
                    s += delta;
                    nrm2 += t * t - xi * xi;
                    x[i] = t;
                    change2 += delta * delta;
                }
            }
            sweeps += 1;
            if change2.sqrt() <= st.tol * nrm2.max(f64::MIN_POSITIVE).sqrt() {
                break;
            }
        }
        let xmax = x.iter().cloned().fold(0.0, f64::max);
        let thr = st.eps * xmax;
        x.iter_mut().for_each(|v| {
            if *v <= thr {
                *v = 0.0
            }
        });
        if xmax == 0.0 || support_is_clique(g, &x, 0.0, &mut count) || d > n as f64 {
            break;
        }
        d = if d == 0.0 {
            st.d_first
        } else {
            d * st.d_growth
        };
    }
    let (vertices, _) = round_to_clique(g, &x, &support(&x, 0.0), control);
    RawClique {
        vertices,
        optimal: false,
        upper_bound: kcore_bound(g, control),
        stats: SolveStats {
            nodes: sweeps,
            timed_out,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::coordinate_min;

    #[test]
    fn coordinate_minimiser_is_a_minimum() {
        for &(p, q) in &[
            (-3.0, 0.5),
            (-3.0, -0.5),
            (2.0, 1.0),
            (0.0, 8.0),
            (1.0, -1.0),
        ] {
            let t = coordinate_min(p, q);
            let h = |t: f64| 0.25 * t.powi(4) + 0.5 * p * t * t - q * t;
            for k in 0..2000 {
                let s = k as f64 * 0.005;
                assert!(h(t) <= h(s) + 1e-9, "p={p} q={q} t={t} s={s}");
            }
        }
    }
}
