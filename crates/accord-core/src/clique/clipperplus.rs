//! CLIPPER+ (Alg. 3): degeneracy-ordered greedy, core-number pruning, and the continuous
//! relaxation on what remains, started from the complement of the greedy clique.
//!
//! Steps (line numbers of CLIPPER+ Alg. 3):
//! 1. core numbers K and the greedy clique C (lines 3–4, [`greedy_clique`]);
//! 2. prune to `I = {v : K(v) ≥ |C|}` (lines 5–6): any clique larger than C lies in I;
//! 3. early exit with a certificate (line 7, strengthened): ω ≤ max(|C|, χ_greedy(G[I])) and
//!    ω ≤ degeneracy + 1; if either bound equals |C| the greedy clique is returned as optimal.
//!    `I = ∅` is the case "degeneracy + 1 = |C|" of the paper's test;
//! 4. otherwise Alg. 2 ([`relax_from`]) on `G[I]` from `ū = 1` on `I \ C`, 0 on C (line 9),
//!    and the larger clique is kept (line 11).
//!
//! `upper_bound` is always the smaller of the two bounds of step 3, a valid bound on ω.
//! On vertex-transitive graphs every vertex of `I \ C` looks alike; the relaxation's seeded
//! start perturbation (see [`relax`](super::relax)) breaks the tie.
//!
//! Restarts (our addition; `restarts = 0` is exactly Alg. 3): when the relaxation from the
//! complement start does not improve on the greedy clique, step 4 is re-run from the all-ones
//! start on `G[I]` (the start of the stand-alone "Optim" column) with seeds `seed + 1, …`, at
//! most `restarts` times, keeping the largest clique. Default 1: on brock200_4 the complement
//! start ends at the greedy size (15) while the all-ones start finds 16. The price: when the
//! greedy clique is already maximum but not certified, a restart runs in vain and roughly
//! doubles the relaxation time; set `restarts = 0` for the plain algorithm. No restart follows
//! a run that ended on the greedy clique itself (the same vertex set): it started with zero
//! weight on C and still converged onto C, so the all-ones start, which only adds weight on C,
//! is drawn there too. This is what happens on the planted 30-clique in G(8000, 0.02), where
//! skipping the restart saves about a third of CLIPPER+'s time; on the Table I graphs every
//! first run ends on a different clique, so their restarts are kept.

use super::bounds::greedy_coloring_until;
use super::greedy::greedy_clique;
use super::relax::{relax_from, RelaxSettings, RelaxStats};
use super::settings::unknown;
use super::{
    setting_bool, setting_usize, CliqueError, Control, RawClique, SettingValue, SolveStats,
    SolverSettings,
};
use crate::cores::core_decomposition_until;
use crate::graph::Graph;

/// Settings of CLIPPER+: those of the relaxation (same names) plus the bound and restarts.
#[derive(Clone, Debug, PartialEq)]
pub struct ClipperPlusSettings {
    /// Settings of the relaxation step (Alg. 2); see [`RelaxSettings`].
    pub relax: RelaxSettings,
    /// Use the greedy colouring bound for the early exit (besides the k-core bound).
    /// Default true.
    pub use_coloring_bound: bool,
    /// Extra relaxation runs (all-ones start, other seeds) while the relaxation has not
    /// improved on the greedy clique. Default 1; 0 is plain Alg. 3; ≤ 1000.
    pub restarts: usize,
}

impl Default for ClipperPlusSettings {
    fn default() -> Self {
        ClipperPlusSettings {
            relax: RelaxSettings::default(),
            use_coloring_bound: true,
            restarts: 1,
        }
    }
}

impl SolverSettings for ClipperPlusSettings {
    fn fields(&self) -> Vec<(&'static str, SettingValue, &'static str)> {
        let mut f = self.relax.fields();
        f.push((
            "use_coloring_bound",
            SettingValue::Bool(self.use_coloring_bound),
            "early exit on the greedy colouring bound",
        ));
        f.push((
            "restarts",
            SettingValue::Int(self.restarts as i64),
            "extra relaxation runs while greedy is not beaten",
        ));
        f
    }

    fn set(&mut self, name: &str, v: SettingValue) -> Result<(), CliqueError> {
        match name {
            "use_coloring_bound" => {
                self.use_coloring_bound = setting_bool("use_coloring_bound", v)?
            }
            "restarts" => self.restarts = setting_usize("restarts", v)?,
            _ => {
                return self.relax.set(name, v).map_err(|e| match e {
                    CliqueError::UnknownSetting { .. } => {
                        unknown("clipperplus", name, &self.fields())
                    }
                    other => other,
                })
            }
        }
        Ok(())
    }

    fn validate(&self) -> Result<(), CliqueError> {
        self.relax.validate()?;
        if self.restarts > 1000 {
            return Err(CliqueError::InvalidSetting {
                name: "restarts",
                value: self.restarts.to_string(),
                reason: "must be at most 1000",
            });
        }
        Ok(())
    }
}

/// What CLIPPER+ did, for reporting.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ClipperPlusStats {
    /// Size of the greedy clique (Alg. 3 line 4).
    pub greedy_size: usize,
    /// Vertices left after pruning (line 6).
    pub pruned_n: usize,
    /// The bound that certified the greedy clique, if the run exited early.
    pub certified_by: Option<&'static str>,
    /// Statistics of the relaxation runs (empty on early exit).
    pub relax: Vec<RelaxStats>,
}

/// Runs CLIPPER+ Alg. 3; returns the clique, whether it is certified optimal, a valid upper
/// bound on ω, and the statistics.
///
/// # Complexity
/// O(δ m) for the greedy step, O(n + m) for cores, pruning and the colouring bound, plus the
/// relaxation (O(n + m) per evaluation) on the pruned graph. O(n + m) memory.
///
/// # Example
/// ```
/// use accord_core::graph::Graph;
/// use accord_core::clique::{clipperplus::{clipper_plus, ClipperPlusSettings}, Control};
/// let g = Graph::from_edges(5, [(0, 1), (0, 2), (1, 2), (2, 3), (3, 4)]).unwrap();
/// let (c, optimal, ub, _) = clipper_plus(&g, &ClipperPlusSettings::default(), &Control::unlimited());
/// assert_eq!(c.len(), 3);
/// assert!(optimal && ub == 3);
/// ```
pub fn clipper_plus(
    g: &Graph,
    settings: &ClipperPlusSettings,
    control: &Control,
) -> (Vec<u32>, bool, usize, ClipperPlusStats) {
    let mut stats = ClipperPlusStats::default();
    if g.n() == 0 {
        return (vec![], true, 0, stats);
    }
    let Some(cores) = core_decomposition_until(g, control) else {
        // out of time before anything was found: one edge, and the bound Δ + 1
        let edge = (0..g.n() as u32)
            .find_map(|v| g.neighbors(v).first().map(|&w| vec![v, w]))
            .unwrap_or_else(|| vec![0]);
        let ub = (g.max_degree() + 1).max(edge.len());
        return (edge.clone(), ub == edge.len(), ub, stats);
    };
    let greedy = greedy_clique(g, &cores, control); // line 4
    let k = greedy.len();
    stats.greedy_size = k;
    let kcore_ub = cores.degeneracy as usize + 1;
    // line 5, kept in reverse degeneracy order (smallest-last) for the colouring bound
    let pruned: Vec<u32> = cores
        .order
        .iter()
        .rev()
        .copied()
        .filter(|&v| cores.core[v as usize] as usize >= k)
        .collect();
    stats.pruned_n = pruned.len();
    if pruned.is_empty() || kcore_ub <= k {
        stats.certified_by = Some("kcore");
        return (greedy, true, k, stats); // line 7
    }
    let mut ub = kcore_ub;
    if settings.use_coloring_bound && !control.should_stop() {
        let colors = greedy_coloring_until(g, &pruned, control).map_or(ub, |(_, c)| c);
        ub = ub.min(colors.max(k));
        if ub <= k {
            stats.certified_by = Some("coloring");
            return (greedy, true, k, stats);
        }
    }
    if control.should_stop() {
        return (greedy, false, ub, stats);
    }
    // line 6 (vertex order of the subgraph: increasing id, for a canonical relabelling)
    let mut keep = pruned;
    keep.sort_unstable();
    let sub = g
        .induced_subgraph(&keep)
        .expect("pruned vertices are distinct and in range");
    // line 9: 0 on the greedy clique, 1 elsewhere in I
    let mut in_greedy = vec![false; g.n()];
    greedy.iter().for_each(|&v| in_greedy[v as usize] = true);
    let u0: Vec<f64> = keep
        .iter()
        .map(|&v| if in_greedy[v as usize] { 0.0 } else { 1.0 })
        .collect();
    let mut greedy_sorted = greedy.clone();
    greedy_sorted.sort_unstable();
    let mut best = greedy;
    let mut rs = settings.relax.clone();
    let ones = vec![1.0; keep.len()];
    let mut back_on_greedy = false;
    for r in 0..=settings.restarts {
        // restarts only while the relaxation has not improved on the greedy clique, and not
        // after a run that converged onto the greedy clique itself (module docs)
        if best.len() >= ub
            || (r > 0 && (best.len() > k || back_on_greedy || control.should_stop()))
        {
            break;
        }
        rs.seed = settings.relax.seed.wrapping_add(r as u64);
        // run 0: Alg. 3 line 9; restarts: the all-ones start of Alg. 2 on the pruned graph
        let start = if r == 0 { &u0 } else { &ones };
        let (c, st) = relax_from(&sub, start, &rs, control); // line 10
        stats.relax.push(st);
        let mut found: Vec<u32> = c.iter().map(|&i| keep[i as usize]).collect();
        found.sort_unstable();
        back_on_greedy = found == greedy_sorted;
        if c.len() > best.len() {
            best = c.iter().map(|&i| keep[i as usize]).collect(); // line 11
        }
    }
    let optimal = best.len() >= ub;
    (best, optimal, ub, stats)
}

/// The `clipperplus` solver.
pub(crate) fn solve(g: &Graph, settings: &ClipperPlusSettings, control: &Control) -> RawClique {
    let (vertices, optimal, upper_bound, st) = clipper_plus(g, settings, control);
    RawClique {
        vertices,
        optimal,
        upper_bound,
        stats: SolveStats {
            nodes: st.relax.iter().map(|r| r.inner_iterations).sum(),
            timed_out: control.was_stopped(),
        },
    }
}
