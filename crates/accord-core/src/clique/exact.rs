//! `exact`: maximum clique with a proof of optimality.
//!
//! 1. Core decomposition and a greedy lower bound (CLIPPER+ Alg. 1, and the complete tail of
//!    the peeling); stop when it meets the k-core bound `degeneracy + 1`.
//! 2. Degeneracy decomposition (Eppstein, Löffler & Strash 2010; MC-BRB, LMC): a clique whose
//!    earliest vertex in the degeneracy order is `v` lies in `{v} ∪ N⁺(v)`, the later
//!    neighbours of `v`, so every subproblem has at most `degeneracy` vertices. Vertices whose
//!    core number cannot beat the incumbent are dropped.
//! 3. Each subproblem is reduced to the `(lb − 1)`-core of `N⁺(v)` against the current
//!    incumbent `lb`, re-indexed in decreasing global core number, and solved on bitsets by
//!    [`bnb`](super::bnb) (colour bounds, k_min branching, re-colouring).
//! 4. Subproblems run in parallel with rayon and share the incumbent; the answer's size does
//!    not depend on the thread count.
//!
//! On time-out the best clique is returned with an upper bound: the largest of the
//! incumbent and the bounds of the subproblems that did not finish.

use super::bnb::{Incumbent, Search};
use super::greedy::greedy_clique;
use super::{CliqueError, Control, RawClique, SettingValue, SolveStats, SolverSettings};
use crate::cores::{core_decomposition, Cores};
use crate::graph::{BitGraph, Graph};
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

/// Settings of the `exact` solver.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExactSettings {
    /// Re-colouring (Re-NUMBER, Tomita et al. 2010) inside the colour bound. Default `true`.
    pub recolour: bool,
}

impl Default for ExactSettings {
    fn default() -> Self {
        ExactSettings { recolour: true }
    }
}

impl SolverSettings for ExactSettings {
    fn fields(&self) -> Vec<(&'static str, SettingValue, &'static str)> {
        vec![(
            "recolour",
            SettingValue::Bool(self.recolour),
            "re-colour vertices into lower colour classes to tighten bounds",
        )]
    }
    fn set(&mut self, name: &str, value: SettingValue) -> Result<(), CliqueError> {
        match name {
            "recolour" => self.recolour = super::setting_bool("recolour", value)?,
            _ => {
                return Err(CliqueError::UnknownSetting {
                    solver: "exact",
                    name: name.to_string(),
                    valid: "recolour".into(),
                })
            }
        }
        Ok(())
    }
    fn validate(&self) -> Result<(), CliqueError> {
        Ok(())
    }
}

/// Per-thread scratch for building subproblems.
struct Scratch {
    label: Vec<u32>,
    later: Vec<u32>,
    degree: Vec<u32>,
    alive: Vec<bool>,
    queue: Vec<u32>,
}

impl Scratch {
    fn new(n: usize) -> Scratch {
        Scratch {
            label: vec![u32::MAX; n],
            later: Vec::new(),
            degree: Vec::new(),
            alive: Vec::new(),
            queue: Vec::new(),
        }
    }
}

pub(crate) fn solve(g: &Graph, settings: &ExactSettings, control: &Control) -> RawClique {
    let n = g.n();
    if n == 0 {
        return RawClique {
            optimal: true,
            ..Default::default()
        };
    }
    let cores = core_decomposition(g);
    let mut initial = greedy_clique(g, &cores, control);
    if cores.clique_tail > initial.len() {
        initial = cores.order[n - cores.clique_tail..].to_vec();
    }
    let ub_cores = cores.degeneracy as usize + 1;
    if initial.len() >= ub_cores {
        return RawClique {
            vertices: initial,
            optimal: true,
            upper_bound: ub_cores,
            stats: SolveStats::default(),
        };
    }
    let incumbent = Incumbent::new(initial);
    // Subproblem roots: vertices whose core number could still beat the incumbent, latest
    // in the degeneracy order first (their subproblems are the smallest).
    let lb0 = incumbent.size();
    let roots: Vec<u32> = cores
        .order
        .iter()
        .rev()
        .copied()
        .filter(|&v| cores.core[v as usize] as usize >= lb0)
        .collect();
    let nodes = AtomicU64::new(0);
    let open_bound = AtomicUsize::new(0);
    roots.par_iter().with_max_len(1).for_each_init(
        || Scratch::new(n),
        |scratch, &v| {
            if control.was_stopped() {
                // Not started: its bound is 1 + |N⁺(v)| <= 1 + core(v).
                open_bound.fetch_max(cores.core[v as usize] as usize + 1, Ordering::Relaxed);
                return;
            }
            let (explored, bound) =
                solve_root(g, &cores, v, settings, control, &incumbent, scratch);
            nodes.fetch_add(explored, Ordering::Relaxed);
            if let Some(b) = bound {
                open_bound.fetch_max(b, Ordering::Relaxed);
            }
        },
    );
    let timed_out = control.was_stopped();
    let best = incumbent.into_clique();
    let upper_bound = if timed_out {
        best.len().max(open_bound.load(Ordering::Relaxed))
    } else {
        best.len()
    };
    RawClique {
        optimal: !timed_out || upper_bound == best.len(),
        upper_bound,
        vertices: best,
        stats: SolveStats {
            nodes: nodes.load(Ordering::Relaxed),
            timed_out,
        },
    }
}

/// Solves the subproblem rooted at `v`. Returns the nodes explored and, if the search was
/// interrupted, an upper bound on the cliques it could still contain.
fn solve_root(
    g: &Graph,
    cores: &Cores,
    v: u32,
    settings: &ExactSettings,
    control: &Control,
    incumbent: &Incumbent,
    s: &mut Scratch,
) -> (u64, Option<usize>) {
    let lb = incumbent.size();
    let core = &cores.core;
    let pos = &cores.position;
    if (core[v as usize] as usize) < lb {
        return (0, None);
    }
    // N⁺(v), restricted to vertices whose core number allows a clique larger than lb.
    s.later.clear();
    s.later.extend(
        g.neighbors(v)
            .iter()
            .copied()
            .filter(|&w| pos[w as usize] > pos[v as usize] && core[w as usize] as usize >= lb),
    );
    if s.later.len() < lb {
        return (0, None);
    }
    // Decreasing core number, then decreasing degree: dense vertices get the low colours.
    s.later.sort_unstable_by(|&a, &b| {
        core[b as usize]
            .cmp(&core[a as usize])
            .then(g.degree(b).cmp(&g.degree(a)))
            .then(a.cmp(&b))
    });
    let k = s.later.len();
    let bg = BitGraph::induced(g, &s.later, &mut s.label);
    // Peel to the (lb-1)-core of the subproblem: a clique of size lb inside N⁺(v) (which,
    // with v, beats the incumbent) has every member adjacent to lb-1 others.
    let need = lb.saturating_sub(1) as u32;
    s.degree.clear();
    s.degree.extend((0..k).map(|i| bg.degree(i) as u32));
    s.alive.clear();
    s.alive.resize(k, true);
    s.queue.clear();
    s.queue
        .extend((0..k as u32).filter(|&i| s.degree[i as usize] < need));
    for &i in &s.queue {
        s.alive[i as usize] = false;
    }
    let mut alive_count = k - s.queue.len();
    let mut head = 0;
    while head < s.queue.len() {
        if alive_count < lb {
            return (0, None);
        }
        let x = s.queue[head] as usize;
        head += 1;
        for (wi, &word) in bg.row(x).iter().enumerate() {
            let mut word = word;
            while word != 0 {
                let y = wi * 64 + word.trailing_zeros() as usize;
                word &= word - 1;
                if s.alive[y] {
                    s.degree[y] -= 1;
                    if s.degree[y] < need {
                        s.alive[y] = false;
                        alive_count -= 1;
                        s.queue.push(y as u32);
                    }
                }
            }
        }
    }
    if alive_count < lb {
        return (0, None);
    }
    // Compact to the survivors when that shrinks the rows noticeably.
    let (bg, map): (BitGraph, Vec<u32>) = if alive_count * 4 < k * 3 {
        let keep: Vec<usize> = (0..k).filter(|&i| s.alive[i]).collect();
        let mut small = BitGraph::new(keep.len());
        for (a, &i) in keep.iter().enumerate() {
            for (b, &j) in keep.iter().enumerate().skip(a + 1) {
                if bg.has_edge(i, j) {
                    small.add_edge(a, b);
                }
            }
        }
        let map = keep.iter().map(|&i| s.later[i]).collect();
        (small, map)
    } else {
        (bg, s.later.clone())
    };
    let mut candidates = vec![0u64; bg.words()];
    if map.len() == k {
        for i in (0..k).filter(|&i| s.alive[i]) {
            candidates[i >> 6] |= 1u64 << (i & 63);
        }
    } else {
        for i in 0..map.len() {
            candidates[i >> 6] |= 1u64 << (i & 63);
        }
    }
    let mut search = Search::new(&bg, &map, &[v], settings.recolour, control, incumbent);
    search.run(&candidates);
    let open = if search.stopped {
        // If the root colouring did not finish either, fall back to the size bound.
        Some(search.root_bound.unwrap_or(1 + alive_count))
    } else {
        None
    };
    (search.nodes, open)
}
