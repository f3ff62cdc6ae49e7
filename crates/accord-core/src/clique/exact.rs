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
//!    [`bnb`](super::bnb) (colour bounds, k_min branching, re-colouring, and the incremental
//!    MaxSAT reasoning of [`maxsat`](super::maxsat) on the branching colour classes).
//! 4. Subproblems run in parallel with rayon and share the incumbent. The answer does not
//!    depend on the thread count or the scheduling (the same vertices, not only the same
//!    size): it is the heuristic clique of steps 1-2 (or 5) when that is maximum; otherwise,
//!    of the roots whose subproblem holds a maximum clique, the latest in the degeneracy
//!    order is searched once more, sequentially, from the bound ω − 1, and the first maximum
//!    clique that search meets is returned. Finding that root costs nothing with one
//!    worker and at most k − 1 extra subproblem searches with k (see `solve`).
//! 5. On dense graphs (held as bitsets, density at least `local_search_density`) the roots
//!    are first searched as one worker would, under a budget of `local_search_after` nodes.
//!    Graphs that finish within it are done (with the answer of 4). The others are hard:
//!    iterated greedy colouring (Culberson & Luo 1996) tightens the colour bound, a tabu
//!    search (after AMTS, Wu & Hao 2013; [`local_search`](super::local_search)) looks for a
//!    larger clique, which stops the solve when it meets the bound (the `gen` family, where
//!    χ = ω) and otherwise is the incumbent of 3-4 run afresh. Budgets count nodes and
//!    iterations, not seconds, and the local search has a fixed seed, so the path a graph
//!    takes and its clique are the same on every run and at every thread count.
//!
//! The time limit (and [`Control::stop`]) is checked inside every phase that can be long:
//! the core decomposition, the greedy clique, the colouring, between roots and inside the
//! search. On time-out the best clique is returned with an upper bound: the largest of the
//! incumbent and the bounds of the subproblems that did not finish (for roots never started,
//! their core numbers).

use super::bnb::{Bounds, Incumbent, Search, INITIAL};
use super::bounds::{greedy_coloring_until, iterated_greedy_colouring};
use super::greedy::greedy_clique;
use super::local_search::tabu_clique;
use super::settings::{check_f64, impl_solver_settings};
use super::{Control, RawClique, SolveStats};
use crate::cores::{core_decomposition_until, Cores};
use crate::graph::{BitGraph, BitSet, Graph};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Settings of the `exact` solver.
#[derive(Clone, Debug, PartialEq)]
pub struct ExactSettings {
    /// Re-colouring (Re-NUMBER, Tomita et al. 2010) inside the colour bound. Default `true`.
    pub recolour: bool,
    /// Infra-chromatic pruning (BBMCX, San Segundo et al. 2015) on top of the colour bound.
    /// Default `false`: it halves the nodes on dense random graphs but costs as much per node
    /// as it saves (see BENCHMARK.md). Has no effect with `maxsat`, which subsumes it.
    pub infra_chromatic: bool,
    /// Incremental MaxSAT reasoning on the branching colour classes (failed literals with
    /// unit propagation and relaxation, after MaxCLQ/IncMaxCLQ/LMC; see `clique::maxsat`).
    /// Default `true`.
    pub maxsat: bool,
    /// Largest pruned graph (vertices) held as a bitset matrix for building subproblems by
    /// word operations; larger graphs build each subproblem from neighbour lists. Memory is
    /// `limit² / 8` bytes at most. Default 20,000 (50 MB); 0 disables the bitset path.
    pub bitset_limit: usize,
    /// Tabu local search for the initial clique (after AMTS; see `clique::local_search`)
    /// and an iterated-greedy colour bound on dense pruned graphs (density at least
    /// `local_search_density`, held as bitsets) that the first `local_search_after` nodes
    /// of search do not finish, so that the colour bounds close subproblems early. It is
    /// deterministic (fixed seed, budgets in nodes and iterations). Graphs that finish
    /// within the node budget get the same clique as with the setting off; on the others
    /// the clique of the local search is returned when it is maximum. Default `true`.
    pub local_search: bool,
    /// Nodes of sequential search after which a dense graph counts as hard and gets the
    /// local search (and an iterated-greedy colour bound) before the parallel search; graphs
    /// that finish within them are solved as without the local search. Default 30,000.
    pub local_search_after: u64,
    /// Iterations of the local search per vertex of the pruned graph (its budget is
    /// proportional to the graph). Default 300.
    pub local_search_effort: u64,
    /// Smallest density (edges over vertex pairs) of the pruned graph on which the local
    /// search runs, in [0, 1]. Default 0.5: on sparser graphs the greedy clique is close to
    /// ω and the search would only add its cost.
    pub local_search_density: f64,
    /// Return the canonical maximum clique: the first one, in a fixed vertex order, of the
    /// latest root that holds one (found by a sequential re-search of the roots that may),
    /// so that the answer does not depend on the thread count or the scheduling. Default
    /// `true`. `false` skips the re-search and returns the maximum clique the workers kept,
    /// which at more than one thread may differ from run to run (this setting exists to
    /// measure what the canonical answer costs).
    pub canonical: bool,
}

impl Default for ExactSettings {
    fn default() -> Self {
        ExactSettings {
            recolour: true,
            infra_chromatic: false,
            maxsat: true,
            bitset_limit: 20_000,
            local_search: true,
            local_search_after: 30_000,
            local_search_effort: 300,
            local_search_density: 0.5,
            canonical: true,
        }
    }
}

impl ExactSettings {
    fn bounds(&self) -> Bounds {
        Bounds {
            recolour: self.recolour,
            infra: self.infra_chromatic,
            maxsat: self.maxsat,
        }
    }
}

impl_solver_settings!(ExactSettings, "exact", [
    recolour, "re-colour vertices into lower colour classes to tighten bounds";
    infra_chromatic, "prune vertices by infra-chromatic (MaxSAT-style) colour-class triples";
    maxsat, "prune branching colour classes by incremental MaxSAT reasoning";
    bitset_limit, "largest pruned graph held as a bitset matrix (0 = never)";
    local_search, "tabu local search for the initial clique on dense graphs";
    local_search_after, "search nodes after which a dense graph gets the local search";
    local_search_effort, "local-search iterations per vertex of the pruned graph";
    local_search_density, "smallest pruned-graph density on which the local search runs";
    canonical, "return the canonical maximum clique (independent of the thread count)";
], |s| {
    check_f64(
        "local_search_density",
        s.local_search_density,
        0.0,
        false,
        1.0,
        false,
        "must be in [0, 1]",
    )
});

/// Rounds of iterated greedy colouring on a hard dense graph (it stops earlier once ten
/// rounds bring no fewer colours).
const COLOURING_ROUNDS: usize = 200;

/// Seed of the local search: fixed, so that the initial clique is reproducible.
const LOCAL_SEARCH_SEED: u64 = 0x0acc_0d5e_ed00_0001;

/// Average degree up to which the greedy lower bound runs on the neighbour lists before the
/// global prune (above it, on the bitset rows after the prune).
const SPARSE_AVERAGE_DEGREE: usize = 64;

/// Pruned graphs up to this many vertices go straight to the bitset path (its matrix is at
/// most 2 MB), whatever the density.
const SMALL_PRUNED_GRAPH: usize = 4096;

/// Nodes after which a subproblem is re-searched in smallest-last order: 1 (a subproblem
/// that its root colouring does not close is relabelled at once) from
/// `SMALLEST_LAST_FROM` vertices, 30 below. Relabelling every subproblem up front instead
/// costs the registration graphs, whose many subproblems mostly close at the root, and the
/// small subproblems of sparser graphs (p_hat300-1/-2) are cheaper to finish in degree
/// order.
const SMALLEST_LAST_AFTER: u64 = 1;
const SMALLEST_LAST_AFTER_SMALL: u64 = 30;
const SMALLEST_LAST_FROM: usize = 96;

/// Per-thread scratch for building subproblems.
struct Scratch {
    label: Vec<u32>,
    later: Vec<u32>,
    degree: Vec<u32>,
    alive: Vec<bool>,
    queue: Vec<u32>,
    mask: Vec<u64>,
    local: Vec<u32>,
    /// `seen[c] == epoch`: colour c already counted for the current root.
    seen: Vec<u64>,
    epoch: u64,
    /// Roots this scratch has served (the clock is read every few).
    taken: u64,
}

impl Scratch {
    /// Number of distinct colours among `colours`, stopping once `enough` are seen.
    fn distinct(&mut self, colours: impl Iterator<Item = u32>, enough: usize) -> usize {
        self.epoch += 1;
        let mut count = 0;
        for c in colours {
            let c = c as usize;
            if c >= self.seen.len() {
                self.seen.resize(c + 1, 0);
            }
            if self.seen[c] != self.epoch {
                self.seen[c] = self.epoch;
                count += 1;
                if count >= enough {
                    break;
                }
            }
        }
        count
    }

    fn new(n: usize) -> Scratch {
        Scratch {
            label: vec![u32::MAX; n],
            later: Vec::new(),
            degree: Vec::new(),
            alive: Vec::new(),
            queue: Vec::new(),
            mask: Vec::new(),
            local: Vec::new(),
            seen: Vec::new(),
            epoch: 0,
            taken: 0,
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
    let Some(cores) = core_decomposition_until(g, control) else {
        return interrupted(first_edge(g), g.max_degree() + 1);
    };
    let ub_cores = cores.degeneracy as usize + 1;
    let tail = cores.order[n - cores.clique_tail..].to_vec();
    if tail.len() >= ub_cores {
        return certified(tail, ub_cores);
    }
    // On sparse graphs Alg. 1 on the neighbour lists is cheap and its clique shrinks the
    // pruned graph below; on dense ones it runs later on the bitset rows instead.
    let kept_by_tail = cores
        .core
        .iter()
        .filter(|&&c| c as usize >= tail.len())
        .count();
    let sparse = 2 * g.m() <= SPARSE_AVERAGE_DEGREE * n && kept_by_tail > SMALL_PRUNED_GRAPH;
    let mut lower = tail;
    if sparse {
        let greedy = greedy_clique(g, &cores, control);
        if greedy.len() > lower.len() {
            lower = greedy;
        }
        if lower.len() >= ub_cores {
            return certified(lower, ub_cores);
        }
    }
    if control.should_stop() {
        return interrupted(lower, ub_cores);
    }
    // Global prune: only vertices whose core number allows a clique above the incumbent can
    // root or join an improving subproblem. `keep` is in degeneracy order, so core numbers
    // are non-decreasing along it.
    let keep: Vec<u32> = cores
        .order
        .iter()
        .copied()
        .filter(|&v| cores.core[v as usize] as usize >= lower.len())
        .collect();
    let kept = keep.len();
    let keep_core: Vec<u32> = keep.iter().map(|&v| cores.core[v as usize]).collect();
    // Greedy colouring of the pruned graph in smallest-last order: a bound for the whole
    // graph and, per root, the number of distinct colours among its later neighbours
    // bounds its subproblem in O(|N⁺(v)|), which discards most roots before any building.
    let peeled_last_first: Vec<u32> = keep.iter().rev().copied().collect();
    let Some((colour, colours)) = greedy_coloring_until(g, &peeled_last_first, control) else {
        return interrupted(lower, ub_cores);
    };
    let dense = (kept <= settings.bitset_limit).then(|| {
        let mut label = vec![u32::MAX; n];
        BitGraph::induced(g, &keep, &mut label)
    });
    // Lower bound: CLIPPER+ Alg. 1, on the bitset rows when they exist (same clique, far
    // fewer operations on dense graphs).
    let greedy = match (&dense, sparse) {
        (_, true) => vec![],
        (Some(bg), false) => bitset_greedy(bg, &keep_core, lower.len(), control)
            .into_iter()
            .map(|i| keep[i])
            .collect(),
        (None, false) => greedy_clique(g, &cores, control),
    };
    let initial = if greedy.len() > lower.len() {
        greedy
    } else {
        lower
    };
    let upper = ub_cores.min(colours);
    if initial.len() >= upper {
        return certified(initial, upper);
    }
    if control.should_stop() {
        return interrupted(initial, upper);
    }
    let tally = Tally {
        finished_at: (0..kept).map(|_| AtomicU32::new(0)).collect(),
        nodes: AtomicU64::new(0),
        open_bound: AtomicUsize::new(0),
        interrupted: AtomicBool::new(false),
    };
    let incumbent = Incumbent::at(initial, INITIAL);
    let mut upper = upper;
    let mut better_colour: Option<Vec<u32>> = None;
    let mut searched = false;
    let local = dense
        .as_ref()
        .filter(|bg| settings.local_search && dense_enough(bg, settings.local_search_density));
    if let Some(bg) = local {
        // A dense graph: first the sequential search of phase 1 (exactly what one worker
        // does) under a node budget. Most graphs finish within it, with the answer of the
        // plain search; the others are hard, and get a tighter colour bound and a local
        // search for a larger clique before phase 1 starts again from that clique. The
        // budget counts nodes, not seconds, so which path a graph takes, and hence the
        // answer, does not depend on the machine or the thread count.
        let probe = Roots {
            g,
            cores: &cores,
            keep: &keep,
            keep_core: &keep_core,
            colour: &colour,
            dense: Some(bg),
            settings,
            control,
        };
        match probe.probe(&incumbent, &tally, settings.local_search_after) {
            Probe::Finished => searched = true,
            Probe::Stopped => return interrupted(incumbent.into_clique(), upper),
            Probe::Exhausted => {
                let known = incumbent.clique();
                let mut c: Vec<u32> = keep.iter().map(|&v| colour[v as usize]).collect();
                let k =
                    iterated_greedy_colouring(bg, &mut c, COLOURING_ROUNDS, known.len(), control);
                if k < upper {
                    upper = k;
                    let mut full = colour.clone();
                    for (&v, &cv) in keep.iter().zip(&c) {
                        full[v as usize] = cv;
                    }
                    better_colour = Some(full);
                }
                let index = |v: u32| {
                    keep.partition_point(|&u| {
                        cores.position[u as usize] < cores.position[v as usize]
                    })
                };
                let start: Vec<usize> = known.iter().map(|&v| index(v)).collect();
                let budget = settings.local_search_effort.saturating_mul(kept as u64);
                let found = tabu_clique(bg, &start, budget, upper, LOCAL_SEARCH_SEED, control);
                // A larger clique is offered as the heuristic's: returned as is when it is
                // maximum (as the greedy clique is), and deterministic like it. Phase 1 then
                // goes on with the roots the probe did not finish: a finished root proved
                // that it holds no clique above the incumbent of its time, whatever came
                // after, so the canonical re-search stays valid.
                if found.len() > known.len() {
                    let clique: Vec<u32> = found.iter().map(|&i| keep[i]).collect();
                    incumbent.offer(&clique, INITIAL);
                }
                if control.should_stop() {
                    return interrupted(incumbent.into_clique(), upper);
                }
                if incumbent.size() >= upper {
                    if incumbent.priority() == INITIAL {
                        let mut done = certified(incumbent.into_clique(), upper);
                        done.stats.nodes = tally.nodes.load(Ordering::Relaxed);
                        return done;
                    }
                    // The probe's own clique meets the bound: the roots it did not reach
                    // hold nothing larger, and the canonical re-search picks the clique.
                    let size = incumbent.size() as u32;
                    for f in &tally.finished_at {
                        if f.load(Ordering::Relaxed) == 0 {
                            f.store(size, Ordering::Relaxed);
                        }
                    }
                    searched = true;
                }
            }
        }
    }
    let roots = Roots {
        g,
        cores: &cores,
        keep: &keep,
        keep_core: &keep_core,
        colour: better_colour.as_deref().unwrap_or(&colour),
        dense: dense.as_ref(),
        settings,
        control,
    };
    let pool = ScratchPool::new(&roots);
    // Latest roots first: their subproblems are the smallest. With k workers rayon splits
    // the range, so the others start further down the order.
    if !searched {
        (0..kept)
            .into_par_iter()
            .rev()
            .with_max_len(1)
            .for_each(|i| pool.with(|scratch| roots.work(i, &incumbent, &tally, scratch)));
    }
    let finished = |i: usize| tally.finished_at[i].load(Ordering::Relaxed) as usize;
    let mut timed_out = tally.interrupted.load(Ordering::Relaxed);
    if control.was_stopped() {
        // Roots never started: a clique whose earliest vertex is v has at most core(v) + 1
        // vertices.
        let open = (0..kept)
            .filter(|&i| finished(i) == 0)
            .map(|i| keep_core[i] as usize + 1)
            .max();
        if let Some(b) = open {
            timed_out = true;
            tally.open_bound.fetch_max(b, Ordering::Relaxed);
        }
    }
    let mut nodes = tally.nodes.load(Ordering::Relaxed);
    let source = incumbent.priority();
    let size = incumbent.size();
    let mut best = incumbent.into_clique();
    if settings.canonical && !timed_out && source != INITIAL {
        // The canonical clique. A root's search proves that its subproblem holds no clique
        // larger than the incumbent's size when it ended, so the latest root whose
        // subproblem holds a maximum clique is `source` or one of the later roots that
        // ended once the incumbent had reached ω (with one worker there are none). Those
        // are searched again from the bound ω - 1, latest first and `source` (which has
        // one) last, each sequentially and stopping at its first maximum clique; the first
        // root that has one wins. Which clique phase 1 kept depends on the scheduling; this
        // one does not.
        let mut again: Vec<usize> = (source as usize + 1..kept)
            .rev()
            .filter(|&i| finished(i) >= size)
            .collect();
        again.push(source as usize);
        // One root after the other: parallel re-searches spend CPU on roots that a later
        // root's success makes moot.
        let mut scratch = Scratch::new(pool.n);
        for i in again {
            let local = Incumbent::with_size(size - 1);
            let (explored, stopped, _) = roots.root(i, &local, &mut scratch, false, size);
            nodes += explored;
            let clique = local.into_clique();
            if clique.len() == size {
                best = clique;
                break;
            }
            if stopped {
                // the phase-1 clique is maximum too, only not the canonical one
                break;
            }
        }
    }
    let upper_bound = if timed_out {
        // every bound here is valid; the global colouring and k-core bounds cap the per-root ones
        best.len()
            .max(tally.open_bound.load(Ordering::Relaxed).min(upper))
    } else {
        best.len()
    };
    RawClique {
        optimal: upper_bound == best.len(),
        upper_bound,
        vertices: best,
        stats: SolveStats { nodes, timed_out },
    }
}

/// One scratch per worker thread, made on first use: a worker waiting inside a nested
/// parallel search may start another root, which then gets a scratch of its own.
struct ScratchPool {
    slots: Vec<Mutex<Option<Scratch>>>,
    n: usize,
}

impl ScratchPool {
    fn new(roots: &Roots) -> ScratchPool {
        ScratchPool {
            slots: (0..rayon::current_num_threads())
                .map(|_| Mutex::new(None))
                .collect(),
            n: if roots.dense.is_some() {
                0
            } else {
                roots.g.n()
            },
        }
    }

    fn with<R>(&self, f: impl FnOnce(&mut Scratch) -> R) -> R {
        let slot = rayon::current_thread_index().and_then(|t| self.slots.get(t));
        match slot.and_then(|m| m.try_lock().ok()) {
            Some(mut guard) => f(guard.get_or_insert_with(|| Scratch::new(self.n))),
            None => f(&mut Scratch::new(self.n)),
        }
    }
}

/// Counters shared by the workers of a solve.
struct Tally {
    /// Per root: the incumbent's size when its search ended (0: not searched).
    finished_at: Vec<AtomicU32>,
    nodes: AtomicU64,
    /// Largest bound of a root whose search the time limit interrupted.
    open_bound: AtomicUsize,
    /// Whether some root's search was interrupted.
    interrupted: AtomicBool,
}

/// What the roots of a solve share: the pruned graph in degeneracy order and the settings.
struct Roots<'a> {
    g: &'a Graph,
    cores: &'a Cores,
    keep: &'a [u32],
    keep_core: &'a [u32],
    colour: &'a [u32],
    dense: Option<&'a BitGraph>,
    settings: &'a ExactSettings,
    control: &'a Control,
}

/// How the node-budgeted sequential search of [`Roots::probe`] ended.
enum Probe {
    /// Every root was searched: the solve is done.
    Finished,
    /// The node budget ran out.
    Exhausted,
    /// The time limit (or a stop request) ended it.
    Stopped,
}

impl Roots<'_> {
    /// Phase 1 as one worker runs it (latest root first, each root searched against
    /// `incumbent`), with at most about `budget` nodes in all; fills `tally` as phase 1 does.
    fn probe(&self, incumbent: &Incumbent, tally: &Tally, budget: u64) -> Probe {
        let mut scratch = Scratch::new(0);
        let mut used = 0u64;
        for i in (0..self.keep.len()).rev() {
            if self.control.was_stopped() || (i % 16 == 0 && self.control.should_stop()) {
                return Probe::Stopped;
            }
            let limit = budget.saturating_sub(used);
            let (nodes, stopped, _) =
                self.root_limited(i, incumbent, &mut scratch, false, usize::MAX, limit);
            used += nodes;
            tally.nodes.fetch_add(nodes, Ordering::Relaxed);
            if stopped {
                return if self.control.was_stopped() {
                    Probe::Stopped
                } else {
                    Probe::Exhausted
                };
            }
            tally.finished_at[i].store(incumbent.size().max(1) as u32, Ordering::Relaxed);
        }
        Probe::Finished
    }

    /// Processes root `i` in phase 1 (unless the solve was stopped).
    fn work(&self, i: usize, incumbent: &Incumbent, tally: &Tally, scratch: &mut Scratch) {
        if tally.finished_at[i].load(Ordering::Relaxed) != 0 {
            return; // searched by the probe
        }
        // the flag on every root, the clock every few (a pruned root is a few word operations)
        scratch.taken += 1;
        if self.control.was_stopped() || (scratch.taken % 16 == 0 && self.control.should_stop()) {
            return;
        }
        let (nodes, stopped, bound) = self.root(i, incumbent, scratch, true, usize::MAX);
        // what this root's search may have cut: cliques up to this size (see `solve`)
        tally.finished_at[i].store(incumbent.size().max(1) as u32, Ordering::Relaxed);
        tally.nodes.fetch_add(nodes, Ordering::Relaxed);
        if stopped {
            tally.interrupted.store(true, Ordering::Relaxed);
            tally.open_bound.fetch_max(bound, Ordering::Relaxed);
        }
    }

    /// Builds and searches the subproblem of root `keep[i]` against `incumbent` (offering
    /// at priority `i`); `split`: a hard subproblem's branches may run in parallel;
    /// `target`: stop at the first clique of this size. Returns (nodes, interrupted, the
    /// subproblem's bound when interrupted).
    fn root(
        &self,
        i: usize,
        incumbent: &Incumbent,
        scratch: &mut Scratch,
        split: bool,
        target: usize,
    ) -> (u64, bool, usize) {
        self.root_limited(i, incumbent, scratch, split, target, u64::MAX)
    }

    /// [`Roots::root`] that stops as if interrupted after about `limit` nodes.
    fn root_limited(
        &self,
        i: usize,
        incumbent: &Incumbent,
        scratch: &mut Scratch,
        split: bool,
        target: usize,
        limit: u64,
    ) -> (u64, bool, usize) {
        let v = self.keep[i];
        let lb = incumbent.size();
        let built = match self.dense {
            Some(bg) => {
                build_from_bitset(bg, self.keep, self.keep_core, self.colour, i, lb, scratch)
            }
            None => build_from_csr(self.g, self.cores, self.colour, v, lb, scratch),
        };
        let Some((sub, map)) = built else {
            return (0, false, 0);
        };
        let all = BitSet::full(sub.n(), sub.n());
        let bounds = self.settings.bounds();
        let mut search = Search::new(&sub, &map, &[v], bounds, self.control, incumbent);
        search.priority = i as u32;
        search.target = target;
        search.node_limit = limit;
        // Most subproblems finish in a handful of nodes in the cheap degree order; one that
        // exceeds the budget is hard and is searched again from scratch in smallest-last
        // order (what it found meanwhile stays in the incumbent).
        search.node_budget = if sub.n() >= SMALLEST_LAST_FROM {
            SMALLEST_LAST_AFTER
        } else {
            SMALLEST_LAST_AFTER_SMALL
        };
        search.run(all.words());
        let mut explored = search.nodes;
        let mut stopped = search.stopped;
        let mut root_bound = search.root_bound;
        if search.exhausted && !stopped && !search.reached {
            let (sub, map) = smallest_last(&sub, &map);
            let hard = Hard {
                sub: &sub,
                map: &map,
                v,
                priority: i as u32,
                bounds,
                control: self.control,
                incumbent,
                target,
                limit: limit.saturating_sub(explored),
            };
            let (more, interrupted, bound) = hard.search(split);
            explored += more;
            stopped = interrupted;
            root_bound = bound.or(root_bound);
        }
        // If the root colouring did not finish either, fall back to the size bound.
        let bound = if stopped {
            root_bound.unwrap_or(1 + sub.n())
        } else {
            0
        };
        (explored, stopped, bound)
    }
}

/// Whether the bitset graph has at least `density` times all vertex pairs as edges.
fn dense_enough(bg: &BitGraph, density: f64) -> bool {
    let n = bg.n();
    if n < 2 {
        return false;
    }
    let twice_m: usize = (0..n).map(|i| bg.degree(i)).sum();
    twice_m as f64 >= density * (n * (n - 1)) as f64
}

/// A clique that meets the k-core bound.
fn certified(vertices: Vec<u32>, upper_bound: usize) -> RawClique {
    RawClique {
        vertices,
        optimal: true,
        upper_bound,
        stats: SolveStats::default(),
    }
}

/// The best clique known when the solve was stopped before its search, with a valid bound.
fn interrupted(vertices: Vec<u32>, upper_bound: usize) -> RawClique {
    let upper_bound = upper_bound.max(vertices.len());
    RawClique {
        optimal: upper_bound == vertices.len(),
        upper_bound,
        vertices,
        stats: SolveStats {
            nodes: 0,
            timed_out: true,
        },
    }
}

/// The first edge of `g` as a clique (one vertex if there is none); `g` is not empty.
fn first_edge(g: &Graph) -> Vec<u32> {
    (0..g.n() as u32)
        .find_map(|v| g.neighbors(v).first().map(|&w| vec![v, w]))
        .unwrap_or_else(|| vec![0])
}

/// CLIPPER+ Alg. 1 on the bitset form of the pruned graph (indices in degeneracy order, so
/// decreasing index = decreasing core number with Alg. 1's tie order). Seeds and candidates
/// are restricted to core numbers that can beat the incumbent size `start`; each seed's
/// clique takes the highest remaining candidate and intersects with its row, which is Alg. 1's
/// scan in sorted order. A seed stops as soon as it cannot beat the incumbent. Returns the
/// best clique found if it is larger than `start` (else empty).
fn bitset_greedy(bg: &BitGraph, keep_core: &[u32], start: usize, control: &Control) -> Vec<usize> {
    let k = bg.n();
    let w = bg.words();
    let mut best: Vec<usize> = Vec::new();
    let mut best_len = start;
    let mut p = vec![0u64; w];
    let mut current: Vec<usize> = Vec::new();
    for (step, i) in (0..k).rev().enumerate() {
        if (keep_core[i] as usize) < best_len {
            break;
        }
        if step % 256 == 255 && control.should_stop() {
            break;
        }
        let from = keep_core.partition_point(|&c| (c as usize) < best_len);
        let row = bg.row(i);
        let mut live = 0usize;
        for j in 0..w {
            let lo = j * 64;
            let mask = if lo + 64 <= from {
                0
            } else if lo >= from {
                !0
            } else {
                !0u64 << (from - lo)
            };
            p[j] = row[j] & mask;
            live += p[j].count_ones() as usize;
        }
        current.clear();
        current.push(i);
        while current.len() + live > best_len {
            let Some(j) = (0..w).rev().find(|&j| p[j] != 0) else {
                break;
            };
            let s = j * 64 + 63 - p[j].leading_zeros() as usize;
            current.push(s);
            let rs = bg.row(s);
            live = 0;
            for t in 0..=j {
                p[t] &= rs[t];
                live += p[t].count_ones() as usize;
            }
        }
        if current.len() > best_len {
            best_len = current.len();
            best.clone_from(&current);
        }
    }
    best
}

/// Peels `sub` (the subproblem on `later`, all alive) to its `need`-core and compacts it to
/// the survivors, ordered by decreasing degree inside the subproblem. Returns `None` when
/// fewer than `lb` vertices survive (then the root cannot beat the incumbent).
fn peel_and_compact(
    sub: &BitGraph,
    later: &[u32],
    lb: usize,
    s: &mut Scratch,
) -> Option<(BitGraph, Vec<u32>)> {
    let k = later.len();
    let need = lb.saturating_sub(1) as u32;
    s.degree.clear();
    s.degree.extend((0..k).map(|i| sub.degree(i) as u32));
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
            return None;
        }
        let x = s.queue[head] as usize;
        head += 1;
        for (wi, &word) in sub.row(x).iter().enumerate() {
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
        return None;
    }
    let mut survivors: Vec<usize> = (0..k).filter(|&i| s.alive[i]).collect();
    survivors.sort_by(|&a, &b| s.degree[b].cmp(&s.degree[a]).then(a.cmp(&b)));
    let mut small = BitGraph::new(survivors.len());
    for (a, &i) in survivors.iter().enumerate() {
        for (b, &j) in survivors.iter().enumerate().skip(a + 1) {
            if sub.has_edge(i, j) {
                small.add_edge(a, b);
            }
        }
    }
    let map = survivors.iter().map(|&i| later[i]).collect();
    Some((small, map))
}

/// A hard subproblem rooted at `v`, relabelled in smallest-last order.
struct Hard<'a> {
    sub: &'a BitGraph,
    map: &'a [u32],
    v: u32,
    priority: u32,
    bounds: Bounds,
    control: &'a Control,
    incumbent: &'a Incumbent,
    target: usize,
    /// Node limit of each search (see [`Search::node_limit`]).
    limit: u64,
}

impl Hard<'_> {
    fn new_search(&self, prefix: &[u32]) -> Search<'_> {
        let mut s = Search::new(
            self.sub,
            self.map,
            prefix,
            self.bounds,
            self.control,
            self.incumbent,
        );
        s.priority = self.priority;
        s.target = self.target;
        s.node_limit = self.limit;
        s
    }

    /// Searches the subproblem. With one worker thread (or `split` false) this is one
    /// search; with more, the root is coloured once and each of its branches (vertex `t` of
    /// the colour order, with the candidates the sequential search would give it: those
    /// before `t`, intersected with N(t)) becomes a rayon task sharing the incumbent, so one
    /// dominant subproblem no longer serialises the solve. Returns (nodes, interrupted, root
    /// bound).
    fn search(&self, split: bool) -> (u64, bool, Option<usize>) {
        let n = self.sub.n();
        let all = BitSet::full(n, n);
        let mut root = self.new_search(&[self.v]);
        if !split || rayon::current_num_threads() == 1 {
            root.run(all.words());
            return (root.nodes, root.stopped, root.root_bound);
        }
        let (order, colours, bound) = root.root_colouring(all.words());
        let explored = AtomicU64::new(1);
        let interrupted = AtomicBool::new(false);
        (0..order.len())
            .into_par_iter()
            .rev()
            .with_max_len(1)
            .for_each(|t| {
                if self.control.should_stop() {
                    interrupted.store(true, Ordering::Relaxed);
                    return;
                }
                if (colours[t] as usize) < self.incumbent.size() {
                    return; // the colour bound of this branch, as in the sequential loop
                }
                let vt = order[t] as usize;
                let mut cand = all.clone();
                for &u in &order[t..] {
                    cand.remove(u as usize);
                }
                cand.intersect_with(self.sub.row(vt));
                let prefix = [self.v, self.map[vt]];
                if cand.is_empty() {
                    self.incumbent.offer(&prefix, self.priority);
                    return;
                }
                let mut search = self.new_search(&prefix);
                search.run(cand.words());
                explored.fetch_add(search.nodes, Ordering::Relaxed);
                if search.stopped {
                    interrupted.store(true, Ordering::Relaxed);
                }
            });
        (
            explored.load(Ordering::Relaxed),
            interrupted.load(Ordering::Relaxed),
            Some(bound),
        )
    }
}

/// Relabels a subproblem in smallest-last (degeneracy) order, the vertex peeled last first
/// (ties: the later vertex of the current order is peeled first): the initial order of
/// BBMC/MCS, under which greedy colouring needs fewer colours. The peeling keeps one bitset
/// of vertices per degree, so a step costs a few word operations plus the neighbours of the
/// peeled vertex: O(k·w + m) for k vertices and m edges, and the relabelled graph is built
/// from the rows in O(m).
fn smallest_last(sub: &BitGraph, map: &[u32]) -> (BitGraph, Vec<u32>) {
    let k = sub.n();
    let w = sub.words();
    let mut degree: Vec<usize> = (0..k).map(|i| sub.degree(i)).collect();
    let max_degree = degree.iter().copied().max().unwrap_or(0);
    let mut bucket = vec![0u64; (max_degree + 1) * w];
    for (i, &d) in degree.iter().enumerate() {
        bucket[d * w + (i >> 6)] |= 1u64 << (i & 63);
    }
    let mut alive = vec![0u64; w];
    for i in 0..k {
        alive[i >> 6] |= 1u64 << (i & 63);
    }
    let mut order = vec![0usize; k];
    let mut low = 0usize;
    for slot in (0..k).rev() {
        // the smallest non-empty degree, then its largest vertex
        let v = loop {
            let words = &bucket[low * w..(low + 1) * w];
            if let Some(j) = (0..w).rev().find(|&j| words[j] != 0) {
                break j * 64 + 63 - words[j].leading_zeros() as usize;
            }
            low += 1;
        };
        bucket[degree[v] * w + (v >> 6)] &= !(1u64 << (v & 63));
        alive[v >> 6] &= !(1u64 << (v & 63));
        order[slot] = v;
        for (wi, (&r, &a)) in sub.row(v).iter().zip(&alive).enumerate() {
            let mut word = r & a;
            while word != 0 {
                let y = wi * 64 + word.trailing_zeros() as usize;
                word &= word - 1;
                let d = degree[y];
                bucket[d * w + wi] &= !(1u64 << (y & 63));
                bucket[(d - 1) * w + wi] |= 1u64 << (y & 63);
                degree[y] = d - 1;
            }
        }
        low = low.saturating_sub(1);
    }
    let mut position = vec![0usize; k];
    for (a, &v) in order.iter().enumerate() {
        position[v] = a;
    }
    let mut out = BitGraph::new(k);
    for (a, &v) in order.iter().enumerate() {
        for (wi, &word) in sub.row(v).iter().enumerate() {
            let mut word = word;
            while word != 0 {
                let b = position[wi * 64 + word.trailing_zeros() as usize];
                word &= word - 1;
                if b > a {
                    out.add_edge(a, b);
                }
            }
        }
    }
    (out, order.iter().map(|&i| map[i]).collect())
}

/// Builds the subproblem of root `keep[i]` from the bitset form of the pruned graph: the
/// later neighbours are `row(i)` above `i` (and above the first vertex whose core number can
/// still beat the incumbent); degrees inside the subproblem are popcounts of row
/// intersections and the peeling runs on those rows, so a root that cannot beat the
/// incumbent costs word operations only. Survivors are compacted into a small bitset graph.
#[allow(clippy::too_many_arguments)]
fn build_from_bitset(
    bg: &BitGraph,
    keep: &[u32],
    keep_core: &[u32],
    colour: &[u32],
    i: usize,
    lb: usize,
    s: &mut Scratch,
) -> Option<(BitGraph, Vec<u32>)> {
    if (keep_core[i] as usize) < lb {
        return None;
    }
    let from = (i + 1).max(keep_core.partition_point(|&c| (c as usize) < lb));
    let words = bg.words();
    let w0 = from >> 6;
    // alive = N⁺(v) as a bitset over words w0.. of the global rows
    s.mask.clear();
    s.mask.extend_from_slice(&bg.row(i)[w0..]);
    if let Some(first) = s.mask.first_mut() {
        *first &= !0u64 << (from & 63);
    }
    let count: usize = s.mask.iter().map(|x| x.count_ones() as usize).sum();
    if count < lb {
        return None;
    }
    let mask = std::mem::take(&mut s.mask);
    let members = mask.iter().enumerate().flat_map(|(j, &x)| {
        let mut x = x;
        std::iter::from_fn(move || {
            (x != 0).then(|| {
                let p = (w0 + j) * 64 + x.trailing_zeros() as usize;
                x &= x - 1;
                p
            })
        })
    });
    let distinct = s.distinct(members.map(|p| colour[keep[p] as usize]), lb);
    s.mask = mask;
    if distinct < lb {
        return None;
    }
    let need = lb.saturating_sub(1) as u32;
    if s.local.len() < bg.n() {
        s.local.resize(bg.n(), u32::MAX);
    }
    s.later.clear();
    s.degree.clear();
    // More than `count - lb` vertices below the degree threshold leave fewer than lb
    // candidates after peeling: stop computing degrees as soon as that is certain.
    let mut low = 0usize;
    let mut hopeless = false;
    'scan: for (j, &x) in s.mask.iter().enumerate() {
        let mut x = x;
        while x != 0 {
            let p = (w0 + j) * 64 + x.trailing_zeros() as usize;
            x &= x - 1;
            s.local[p] = s.later.len() as u32;
            s.later.push(p as u32);
            let d: u32 = bg.row(p)[w0..words]
                .iter()
                .zip(&s.mask)
                .map(|(&a, &b)| (a & b).count_ones())
                .sum();
            s.degree.push(d);
            if d < need {
                low += 1;
                if low > count - lb {
                    hopeless = true;
                    break 'scan;
                }
            }
        }
    }
    if hopeless {
        for &p in &s.later {
            s.local[p as usize] = u32::MAX;
        }
        return None;
    }
    s.queue.clear();
    for a in 0..s.later.len() {
        if s.degree[a] < need {
            let p = s.later[a] as usize;
            s.mask[(p >> 6) - w0] &= !(1u64 << (p & 63));
            s.queue.push(a as u32);
        }
    }
    let mut alive_count = count - s.queue.len();
    let mut head = 0;
    while head < s.queue.len() && alive_count >= lb {
        let x = s.later[s.queue[head] as usize] as usize;
        head += 1;
        let row = &bg.row(x)[w0..words];
        for j in 0..row.len() {
            let mut hit = row[j] & s.mask[j];
            while hit != 0 {
                let p = (w0 + j) * 64 + hit.trailing_zeros() as usize;
                hit &= hit - 1;
                let a = s.local[p] as usize;
                s.degree[a] -= 1;
                if s.degree[a] < need {
                    s.mask[j] &= !(1u64 << (p & 63));
                    alive_count -= 1;
                    s.queue.push(a as u32);
                }
            }
        }
    }
    let result = if alive_count < lb {
        None
    } else {
        let mut survivors: Vec<usize> = (0..s.later.len())
            .filter(|&a| {
                let p = s.later[a] as usize;
                s.mask[(p >> 6) - w0] >> (p & 63) & 1 == 1
            })
            .collect();
        survivors.sort_by(|&a, &b| s.degree[b].cmp(&s.degree[a]).then(a.cmp(&b)));
        let mut small = BitGraph::new(survivors.len());
        for (a, &x) in survivors.iter().enumerate() {
            let px = s.later[x] as usize;
            for (b, &y) in survivors.iter().enumerate().skip(a + 1) {
                if bg.has_edge(px, s.later[y] as usize) {
                    small.add_edge(a, b);
                }
            }
        }
        let map = survivors
            .iter()
            .map(|&a| keep[s.later[a] as usize])
            .collect();
        Some((small, map))
    };
    for &p in &s.later {
        s.local[p as usize] = u32::MAX;
    }
    result
}

/// Builds the subproblem of root `v` from the CSR graph (used when the pruned graph is too
/// large for a bitset matrix).
fn build_from_csr(
    g: &Graph,
    cores: &Cores,
    colour: &[u32],
    v: u32,
    lb: usize,
    s: &mut Scratch,
) -> Option<(BitGraph, Vec<u32>)> {
    let core = &cores.core;
    let pos = &cores.position;
    if (core[v as usize] as usize) < lb {
        return None;
    }
    s.later.clear();
    s.later.extend(
        g.neighbors(v)
            .iter()
            .copied()
            .filter(|&w| pos[w as usize] > pos[v as usize] && core[w as usize] as usize >= lb),
    );
    if s.later.len() < lb {
        return None;
    }
    let later = std::mem::take(&mut s.later);
    let distinct = s.distinct(later.iter().map(|&w| colour[w as usize]), lb);
    s.later = later;
    if distinct < lb {
        return None;
    }
    let sub = BitGraph::induced(g, &s.later, &mut s.label);
    let later = std::mem::take(&mut s.later);
    let out = peel_and_compact(&sub, &later, lb, s);
    s.later = later;
    out
}
