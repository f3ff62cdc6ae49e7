//! Continuous-relaxation maximal clique (CLIPPER+ Alg. 2, "Optim" in Table I).
//!
//! Maximises `F(u) = uᵀ M_d u` over `u ≥ 0, ‖u‖ = 1` (CLIPPER+ eq. (6)) by projected gradient
//! ascent with Armijo backtracking, inside a homotopy that raises the penalty `d` on
//! non-edges until the support of `u` is a clique. `M_d` is never formed; see
//! [`continuous`](super::continuous) for the identity
//! `M_d u = (1 + d)(A u + u) - d (1ᵀu) 1`, and the solver holds O(n) vectors besides the graph.
//!
//! Cost: one product `A p` per gradient step, for the step direction `p` (a scatter over
//! `supp p` once the iterate is sparse, O(n + Σ_{j ∈ supp p} deg j), else a full O(n + m)
//! gather). Line-search trials reuse it by linearity and cost O(|supp p|) plus a scatter over
//! the entries they clip; see the comments in [`relax_from`]. `A u` is carried along and
//! recomputed exactly once per `d`.
//!
//! Details the paper leaves open, and how they are settled here (following the authors'
//! released C++ implementation where it exists):
//! - Retraction (Alg. 2 line 17): clip to the orthant *then* normalise, so the iterate stays on
//!   the unit sphere (the paper's order, normalise then clip, leaves it off the sphere).
//! - The projected gradient is `(I - uuᵀ) M_d u`, i.e. the paper's `∇F_⊥` without the factor 2,
//!   which is absorbed in the step `α`. `α` starts at 1, is carried between iterations and
//!   outer loops, multiplied by `β` on an Armijo failure and divided by `√β` on success
//!   (lines 23–24), and clamped to `[alpha_min, alpha_max]` after each line search.
//! - A line search that fails `max_line_search` times ends the inner loop without moving (the
//!   iterate is stationary to the line search's resolution at this `d`), and the next `d`
//!   starts again from `α = 1` (clamped).
//! - Start (line 6): `max(ū, 0)` is perturbed multiplicatively by `1 + perturbation · r_i`,
//!   `r_i` uniform in `[-1, 1)` drawn from `seed`, then normalised, then one power step
//!   `u ← M u / ‖M u‖` as in the reference code. The perturbation breaks the symmetry of
//!   vertex-transitive graphs (keller, hamming), where the uniform vector has zero projected
//!   gradient; an all-zero or non-finite `ū` is replaced by the all-ones vector.
//! - `d_0` and the increase Δd (line 26) follow the reference rule:
//!   `Δd = min { (M u)_i / (M̄ u)_i : u_i > eps, (M̄ u)_i > eps }`, the smallest `d` at which a
//!   constraint-violating entry stops gaining from the objective. The loop ends when the
//!   support `{i : u_i > eps}` has no internal non-edge (exact integer check), or after
//!   `max_outer` increases.
//! - Extraction (line 27): the support is thresholded at `eps` (an absolute threshold on the
//!   unit-norm `u`; clique entries are `1/√k ≥ 1/√n`, far above it). It is then rounded:
//!   vertices in decreasing `u` are kept when adjacent to all kept so far, and the result is
//!   completed with [`extend_to_maximal`](super::extend_to_maximal) in decreasing `u`. A clean
//!   support is thus returned as is; a support that is not a clique (iteration limits, time
//!   limit) is repaired and never returned as a clique.

use super::continuous::{
    kcore_bound, mbar_entry, md_from_au, norm2, perturb, round_to_clique, support,
    support_is_clique, AdjOp, Scratch,
};
use super::settings::{
    check_count, check_f64, fraction, impl_solver_settings, nonneg, open_unit, positive,
};
use super::{Control, RawClique, SolveStats};
use crate::graph::Graph;

/// Settings of the continuous relaxation (CLIPPER+ Alg. 2).
///
/// Defaults are those of the paper (σ, β) and of the authors' reference implementation
/// (iteration limits, tolerances, step clamps).
#[derive(Clone, Debug, PartialEq)]
pub struct RelaxSettings {
    /// Most `d` increases (outer loop, Alg. 2 line 7). Default 1000; at least 1.
    pub max_outer: usize,
    /// Most gradient steps per value of `d` (inner loop, line 13). Default 200; at least 1.
    pub max_inner: usize,
    /// Most backtracking steps per gradient step (line 15). Default 20; at least 1.
    pub max_line_search: usize,
    /// Armijo sufficient-increase constant σ (line 21). Default 0.01; in (0, 1).
    pub sigma: f64,
    /// Step reduction factor β (line 23). Default 0.5; in (0, 1).
    pub beta: f64,
    /// Smallest step α after a line search. Default 1e-9; in (0, `alpha_max`].
    pub alpha_min: f64,
    /// Largest step α after a line search. Default 2; finite, ≥ `alpha_min`.
    pub alpha_max: f64,
    /// Inner loop stops when `‖Δu‖` falls below this. Default 1e-8; ≥ 0.
    pub tol_u: f64,
    /// Inner loop stops when `|ΔF|` falls below this. Default 1e-9; ≥ 0.
    pub tol_f: f64,
    /// Entries of the unit-norm `u` above this are the support. Default 1e-9; in [0, 1).
    pub eps: f64,
    /// Relative size of the seeded perturbation of the start vector. Default 1e-3; in [0, 1).
    pub perturbation: f64,
    /// Seed of the perturbation. Default 0.
    pub seed: u64,
}

impl Default for RelaxSettings {
    fn default() -> Self {
        RelaxSettings {
            max_outer: 1000,
            max_inner: 200,
            max_line_search: 20,
            sigma: 0.01,
            beta: 0.5,
            alpha_min: 1e-9,
            alpha_max: 2.0,
            tol_u: 1e-8,
            tol_f: 1e-9,
            eps: 1e-9,
            perturbation: 1e-3,
            seed: 0,
        }
    }
}

impl_solver_settings!(RelaxSettings, "relax", [
    max_outer, "most d increases (outer loop)";
    max_inner, "most gradient steps per d";
    max_line_search, "most backtracking steps";
    sigma, "Armijo constant, in (0, 1)";
    beta, "step reduction factor, in (0, 1)";
    alpha_min, "smallest step after a line search";
    alpha_max, "largest step after a line search";
    tol_u, "inner loop stops when |du| < tol_u";
    tol_f, "inner loop stops when |dF| < tol_f";
    eps, "support threshold on the unit-norm u";
    perturbation, "relative start perturbation";
    seed, "seed of the start perturbation";
], |s| {
    check_count("max_outer", s.max_outer)?;
    check_count("max_inner", s.max_inner)?;
    check_count("max_line_search", s.max_line_search)?;
    open_unit("sigma", s.sigma)?;
    open_unit("beta", s.beta)?;
    positive("alpha_min", s.alpha_min)?;
    let why = "must be finite and >= alpha_min";
    check_f64("alpha_max", s.alpha_max, s.alpha_min, false, f64::MAX, false, why)?;
    nonneg("tol_u", s.tol_u)?;
    nonneg("tol_f", s.tol_f)?;
    fraction("eps", s.eps)?;
    fraction("perturbation", s.perturbation)
});

/// What one run of the relaxation did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RelaxStats {
    /// `d` increases performed (outer iterations).
    pub outer_iterations: u64,
    /// Accepted gradient steps, over all outer iterations.
    pub inner_iterations: u64,
    /// Objective evaluations in line searches (each O(|supp p|) given the step's product).
    pub evaluations: u64,
    /// Products `A x` computed, full or over a sparse support.
    pub products: u64,
    /// The final penalty `d`.
    pub final_d: f64,
    /// Size of the thresholded support of the final `u`.
    pub support_size: usize,
    /// Whether that support was a clique (if not, it was repaired by rounding).
    pub support_was_clique: bool,
    /// Whether the time limit stopped the iteration.
    pub timed_out: bool,
}

/// Runs CLIPPER+ Alg. 2 on `g` from the initial guess `initial` (length `n`, entries ≥ 0;
/// see the module docs for how it is perturbed and normalised) and returns a maximal clique
/// of `g` (vertex ids of `g`, in decreasing `u`) with the run's statistics.
///
/// The settings are assumed valid ([`RelaxSettings::validate`]). The result is always a
/// clique: the support is verified and repaired when needed.
///
/// # Panics
/// If `initial.len() != g.n()` (a programming error).
///
/// # Complexity
/// O(n + m) per gradient step (O(n + Σ_{j ∈ supp p} deg j) once `u` is sparse), O(|supp p|)
/// plus a scatter over clipped entries per line-search trial; O(n + m) memory.
///
/// # Example
/// ```
/// use accord_core::graph::Graph;
/// use accord_core::clique::{relax::{relax_from, RelaxSettings}, Control, is_clique};
/// let g = Graph::from_edges(5, [(0, 1), (0, 2), (1, 2), (2, 3), (3, 4)]).unwrap();
/// let (c, stats) = relax_from(&g, &[1.0; 5], &RelaxSettings::default(), &Control::unlimited());
/// assert!(is_clique(&g, &c) && stats.support_was_clique);
/// ```
pub fn relax_from(
    g: &Graph,
    initial: &[f64],
    settings: &RelaxSettings,
    control: &Control,
) -> (Vec<u32>, RelaxStats) {
    let n = g.n();
    assert_eq!(
        initial.len(),
        n,
        "initial guess must have one entry per vertex"
    );
    let mut stats = RelaxStats::default();
    if n == 0 {
        stats.support_was_clique = true;
        return (vec![], stats);
    }
    let st = settings;
    // Alg. 2 line 6: u <- max(ū, 0) / ‖·‖, perturbed (module docs), then one power step.
    let mut u0: Vec<f64> = initial
        .iter()
        .map(|&x| if x.is_finite() { x.max(0.0) } else { 0.0 })
        .collect();
    if u0.iter().all(|&x| x == 0.0) {
        u0.iter_mut().for_each(|x| *x = 1.0);
    }
    perturb(&mut u0, st.perturbation, st.seed);
    let op = AdjOp::new_dense(g);
    let mut u = vec![0.0; n];
    op.mul(&u0, &mut u);
    u.iter_mut().zip(&u0).for_each(|(x, &y)| *x += y); // M u0 = A u0 + u0
    let nrm = norm2(&u);
    u.iter_mut().for_each(|x| *x /= nrm);

    let mut idx: Vec<u32> = Vec::with_capacity(n); // support scratch of the sparse products
    let mut au = vec![0.0; n];
    op.mul(&u, &mut au);
    stats.products += 1;
    let mut s: f64 = u.iter().sum();
    let mut count = vec![0u32; n];
    let mut d = if support_is_clique(g, &u, st.eps, &mut count) {
        0.0
    } else {
        delta_d(&u, &au, s, st.eps).unwrap_or(0.0)
    };

    let mut mdu = vec![0.0; n];
    let mut grad = vec![0.0; n];
    let mut p = vec![0.0; n];
    let mut ap = vec![0.0; n];
    // the line search works on compact copies over the step's support S = supp p ⊇ supp u
    let (mut cu, mut cp, mut cau, mut cap, mut cg) = (vec![], vec![], vec![], vec![], vec![]);
    let (mut cun, mut caun) = (vec![], vec![]);
    let (mut clipped, mut clip_val): (Vec<u32>, Vec<f64>) = (vec![], vec![]);
    let mut sc = Scratch::new(n);
    let mut alpha = 1.0f64;
    'outer: for _ in 0..st.max_outer {
        stats.outer_iterations += 1;
        // lines 8-11: objective and projected gradient at the current d
        md_from_au(d, &u, &au, s, &mut mdu);
        let mut f = dot(&u, &mdu);
        for i in 0..n {
            grad[i] = mdu[i] - f * u[i];
        }
        for _ in 0..st.max_inner {
            if control.should_stop() {
                stats.timed_out = true;
                break 'outer;
            }
            // Every trial point of the line search is max(u + α p, 0) / ‖·‖ with the step
            // direction p = ∇F_⊥ less the entries that clip for every α > 0 (u_i = 0 and
            // grad_i ≤ 0: they give 0 either way). By linearity
            //   A max(u + α p, 0) = A u + α A p - A min(u + α p, 0),
            // so one product A p per gradient step serves every trial, and a trial only adds
            // a scatter over the few support entries that α drives negative. A p is itself a
            // scatter over S once u is sparse, and F(u+) and the Armijo bound only involve
            // entries in S, so a trial costs O(|S| + Σ_{clipped} deg), not O(n + m).
            // Against full-length trial loops this cut CLIPPER+'s time several-fold on the
            // DIMACS graphs and on planted G(8000, 0.02); `heuristics_bench -- cplus`
            // measures it.
            idx.clear();
            for i in 0..n {
                p[i] = if u[i] > 0.0 || grad[i] > 0.0 {
                    idx.push(i as u32);
                    grad[i]
                } else {
                    0.0
                };
            }
            op.mul_on_support(&idx, &p, &mut ap);
            stats.products += 1;
            let gather = |dst: &mut Vec<f64>, src: &[f64]| {
                dst.clear();
                dst.extend(idx.iter().map(|&i| src[i as usize]));
            };
            gather(&mut cu, &u);
            gather(&mut cp, &p);
            gather(&mut cau, &au);
            gather(&mut cap, &ap);
            gather(&mut cg, &grad);
            cun.resize(idx.len(), 0.0);
            caun.resize(idx.len(), 0.0);
            let mut accepted = false;
            let (mut fnew, mut snew, mut nrm) = (f, 0.0, 1.0);
            for _ in 0..st.max_line_search {
                if control.should_stop() {
                    stats.timed_out = true;
                    break 'outer;
                }
                // lines 16-18: step, retract (clip, then normalise), evaluate
                clipped.clear();
                clip_val.clear();
                for k in 0..idx.len() {
                    let v = cu[k] + alpha * cp[k];
                    if v < 0.0 {
                        cun[k] = 0.0;
                        clipped.push(idx[k]);
                        clip_val.push(v);
                    } else {
                        cun[k] = v;
                    }
                    caun[k] = cau[k] + alpha * cap[k];
                }
                if !clipped.is_empty() {
                    op.scatter_into(&clipped, &clip_val, &mut sc);
                    for k in 0..idx.len() {
                        caun[k] -= op.entry(&sc, idx[k] as usize);
                    }
                }
                nrm = norm2(&cun);
                if nrm == 0.0 || !nrm.is_finite() {
                    op.clear(&clipped, &mut sc);
                    alpha *= st.beta;
                    continue;
                }
                cun.iter_mut().for_each(|x| *x /= nrm);
                caun.iter_mut().for_each(|x| *x /= nrm);
                snew = cun.iter().sum();
                // F(u+) = u+ᵀ M_d u+ from A u+ (module docs of `continuous`); u+ = 0 off S
                fnew = cun
                    .iter()
                    .zip(&caun)
                    .map(|(&x, &ax)| x * ((1.0 + d) * (ax + x) - d * snew))
                    .sum();
                stats.evaluations += 1;
                // line 21: Armijo sufficient increase along the projected gradient
                let decrease_bound: f64 = cg
                    .iter()
                    .zip(cun.iter().zip(&cu))
                    .map(|(gi, (a, b))| gi * (a - b))
                    .sum();
                if fnew - f >= st.sigma * decrease_bound {
                    accepted = true;
                    break;
                }
                op.clear(&clipped, &mut sc);
                alpha *= st.beta; // line 23
            }
            if !accepted {
                // A failed search says u is stationary at this d, not that α suits the next
                // d: start that one from α = 1, the value of Alg. 2 line 6. (Leaving α at
                // β^20 · α, clamped to alpha_min, let rounding fail every later search:
                // p_hat300-2 ran all 1000 d increases, 20 evaluations each; keeping α from
                // before the failed search fixed that, and α = 1 also took fewer d increases,
                // e.g. C250.9 54 -> 25, gen200_p0.9_44 57 -> 21, keller4 68 -> 44.)
                alpha = 1.0f64.clamp(st.alpha_min, st.alpha_max);
                break;
            }
            stats.inner_iterations += 1;
            // line 25: accept; A u+ off S from the same linear update
            for i in 0..n {
                au[i] = (au[i] + alpha * ap[i]) / nrm;
            }
            if !clipped.is_empty() {
                for i in 0..n {
                    au[i] -= op.entry(&sc, i) / nrm;
                }
                op.clear(&clipped, &mut sc);
            }
            for (k, &i) in idx.iter().enumerate() {
                u[i as usize] = cun[k];
                au[i as usize] = caun[k];
            }
            alpha /= st.beta.sqrt(); // line 24
            alpha = alpha.clamp(st.alpha_min, st.alpha_max);
            let du = cun
                .iter()
                .zip(&cu)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            let df = fnew - f;
            s = snew;
            f = fnew;
            md_from_au(d, &u, &au, s, &mut mdu);
            for i in 0..n {
                grad[i] = mdu[i] - f * u[i];
            }
            if du < st.tol_u || df.abs() < st.tol_f {
                break;
            }
        }
        // A u was carried through the linear updates above; recompute it exactly (a scatter
        // over the now small support) so rounding cannot build up across outer iterations.
        op.mul_auto(&u, &mut au, &mut idx);
        stats.products += 1;
        // line 7: stop once the support is a clique ("binary state")
        if support_is_clique(g, &u, st.eps, &mut count) {
            break;
        }
        // line 26 with the reference increment rule
        match delta_d(&u, &au, s, st.eps) {
            Some(dd) => d += dd,
            None => break,
        }
    }
    stats.final_d = d;
    // line 27 with verification and repair
    let cand = support(&u, st.eps);
    stats.support_size = cand.len();
    let (clique, was) = round_to_clique(g, &u, &cand, control);
    stats.support_was_clique = was;
    (clique, stats)
}

/// `min { (M u)_i / (M̄ u)_i : u_i > eps, (M̄ u)_i > eps }` (`None` if the set is empty).
fn delta_d(u: &[f64], au: &[f64], s: f64, eps: f64) -> Option<f64> {
    let mut best: Option<f64> = None;
    for i in 0..u.len() {
        let mb = mbar_entry(s, u[i], au[i]);
        if u[i] > eps && mb > eps {
            let r = ((au[i] + u[i]) / mb).abs();
            best = Some(best.map_or(r, |b: f64| b.min(r)));
        }
    }
    best
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The `relax` solver: Alg. 2 on the whole graph from the all-ones start; reports the k-core
/// bound.
pub(crate) fn solve(g: &Graph, settings: &RelaxSettings, control: &Control) -> RawClique {
    let (vertices, st) = relax_from(g, &vec![1.0; g.n()], settings, control);
    RawClique {
        vertices,
        optimal: false,
        upper_bound: kcore_bound(g, control),
        stats: SolveStats {
            nodes: st.inner_iterations,
            timed_out: st.timed_out,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clique::{is_clique, is_maximal};

    #[test]
    fn finds_the_larger_of_two_cliques() {
        // K4 on 0..4 and a triangle on 4..7 joined by one edge
        let mut e = vec![(3, 4)];
        for a in 0..4u32 {
            for b in a + 1..4 {
                e.push((a, b));
            }
        }
        e.extend([(4, 5), (5, 6), (4, 6)]);
        let g = Graph::from_edges(7, e).unwrap();
        let (c, st) = relax_from(
            &g,
            &[1.0; 7],
            &RelaxSettings::default(),
            &Control::unlimited(),
        );
        let mut c2 = c.clone();
        c2.sort();
        assert_eq!(c2, vec![0, 1, 2, 3]);
        assert!(is_clique(&g, &c) && is_maximal(&g, &c) && st.support_was_clique);
    }
}
