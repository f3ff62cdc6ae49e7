//! The bitset branch-and-bound engine behind `exact`: greedy colouring bounds (BBMC, San
//! Segundo et al. 2011), colour-ordered branching with the k_min rule (MCQ/MCR, Tomita et al.)
//! and optional re-colouring (Re-NUMBER of MCS, Tomita et al. 2010).
//!
//! The engine searches one subproblem — a [`BitGraph`] plus a candidate set — for a clique
//! that, together with an already fixed prefix, beats a shared [`Incumbent`]. It allocates only
//! when a new depth is first reached; all per-node buffers are reused.

use super::maxsat::MaxSat;
use super::Control;
use crate::graph::BitGraph;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// The priority of the clique an [`Incumbent`] starts from (the heuristic's).
pub(crate) const INITIAL: u32 = u32::MAX;

/// The best clique found so far, shared by every worker of a solve, with the *priority* of
/// the subproblem that found it (its root's index, or [`INITIAL`]). Only a larger clique
/// replaces it, so the priority names the first subproblem to reach the final size.
#[derive(Debug)]
pub(crate) struct Incumbent {
    /// `size << 32 | priority`: one word, so size and priority are read consistently.
    state: AtomicU64,
    clique: Mutex<Vec<u32>>,
}

impl Incumbent {
    #[cfg(test)]
    pub fn new(clique: Vec<u32>) -> Incumbent {
        Incumbent::at(clique, INITIAL)
    }

    /// An incumbent holding `clique`, found at `priority`.
    pub fn at(clique: Vec<u32>, priority: u32) -> Incumbent {
        Incumbent {
            state: AtomicU64::new(key(clique.len(), priority)),
            clique: Mutex::new(clique),
        }
    }

    /// An incumbent of size `size` without a clique: searches started from it look only for
    /// cliques larger than `size`.
    pub fn with_size(size: usize) -> Incumbent {
        Incumbent {
            state: AtomicU64::new(key(size, INITIAL)),
            clique: Mutex::new(Vec::new()),
        }
    }

    /// Size of the best clique so far.
    #[inline]
    pub fn size(&self) -> usize {
        (self.state.load(Ordering::Relaxed) >> 32) as usize
    }

    /// Priority of the best clique so far.
    #[inline]
    pub fn priority(&self) -> u32 {
        self.state.load(Ordering::Relaxed) as u32
    }

    /// Replaces the incumbent if `clique`, found at `priority`, is larger. Returns whether
    /// it did.
    pub fn offer(&self, clique: &[u32], priority: u32) -> bool {
        if clique.len() <= self.size() {
            return false;
        }
        let mut best = self.clique.lock().unwrap_or_else(|e| e.into_inner());
        // every store happens under the lock, so this is the current size
        if clique.len() > self.size() {
            best.clear();
            best.extend_from_slice(clique);
            self.state
                .store(key(clique.len(), priority), Ordering::Relaxed);
            true
        } else {
            false
        }
    }

    /// A copy of the best clique so far.
    pub fn clique(&self) -> Vec<u32> {
        self.clique
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    pub fn into_clique(self) -> Vec<u32> {
        self.clique.into_inner().unwrap_or_else(|e| e.into_inner())
    }
}

#[inline]
fn key(size: usize, priority: u32) -> u64 {
    (size as u64) << 32 | priority as u64
}

/// Which bound refinements the search applies on top of greedy colouring.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Bounds {
    /// Re-NUMBER (Tomita et al. 2010): move a vertex into a class at most k_min by one swap.
    pub recolour: bool,
    /// Infra-chromatic pruning (San Segundo, Nikolaev & Batsyn 2015, BBMCX): a vertex v with
    /// a single neighbour w in class C_i and no common neighbour with w in class C_j makes
    /// {v} ∪ C_i ∪ C_j hold a clique of at most 2, so v joins the pruned set and both classes
    /// are frozen (each such triple is disjoint from the others). Ignored with `maxsat`,
    /// whose relaxed classes must not be frozen.
    pub infra: bool,
    /// Incremental MaxSAT reasoning on the branching classes ([`MaxSat`], after LMC).
    pub maxsat: bool,
}

/// How often (in nodes) the clock is read: a node is a few bitset passes on the subproblem
/// sizes we build, so reading the clock every 64 nodes keeps a time limit's overshoot small
/// without the clock showing in the profile.
const CLOCK_EVERY: u64 = 64;

/// Branch-and-bound search over one bitset subproblem.
pub(crate) struct Search<'a> {
    g: &'a BitGraph,
    w: usize,
    bounds: Bounds,
    control: &'a Control,
    incumbent: &'a Incumbent,
    /// Original ids of the vertices fixed before this subproblem (they are adjacent to all
    /// of it), then the subproblem's current clique (as subproblem indices mapped by `map`).
    prefix: Vec<u32>,
    map: &'a [u32],
    /// Candidate sets, `w` words per depth.
    cand: Vec<u64>,
    /// Branching order and colours, `n` entries per depth.
    order: Vec<u32>,
    colour: Vec<u32>,
    /// Scratch: the uncoloured set, the current class's candidates.
    uncoloured: Vec<u64>,
    class_cand: Vec<u64>,
    /// Per class at most k_min: frozen by an infra-chromatic triple.
    locked: Vec<bool>,
    /// Scratch of `prune_into_classes`: non-neighbours of v per class, (class, its single
    /// neighbour of v), and N(v) ∩ N(u).
    missing: Vec<u32>,
    missing_u: Vec<u32>,
    single: Vec<(u32, u32)>,
    /// `stuck[u] == epoch`: u found no later class to move to during this colouring.
    stuck: Vec<u32>,
    epoch: u32,
    common: Vec<u64>,
    current: Vec<u32>,
    /// The classes at most k_min (the set A) and the MaxSAT reasoning on them.
    maxsat: MaxSat,
    /// Nodes explored.
    pub nodes: u64,
    /// Colour bound of the subproblem's root (prefix + colours), once it was coloured.
    pub root_bound: Option<usize>,
    /// Whether the time limit interrupted the search.
    pub stopped: bool,
    /// Nodes after which the search gives up (`u64::MAX`: never).
    pub node_budget: u64,
    /// Nodes after which the search stops as if interrupted (`u64::MAX`: never).
    pub node_limit: u64,
    /// Whether the node budget interrupted the search.
    pub exhausted: bool,
    /// Priority of the cliques this search offers (see [`Incumbent`]); [`INITIAL`] by default.
    pub priority: u32,
    /// The search ends as soon as it offers a clique of this size (`usize::MAX`: never).
    pub target: usize,
    /// Whether a clique of `target` vertices was found.
    pub reached: bool,
}

impl<'a> Search<'a> {
    pub fn new(
        g: &'a BitGraph,
        map: &'a [u32],
        prefix: &[u32],
        bounds: Bounds,
        control: &'a Control,
        incumbent: &'a Incumbent,
    ) -> Search<'a> {
        let w = g.words();
        Search {
            g,
            w,
            bounds,
            control,
            incumbent,
            prefix: prefix.to_vec(),
            map,
            cand: vec![0; w],
            order: Vec::new(),
            colour: Vec::new(),
            uncoloured: vec![0; w],
            class_cand: vec![0; w],
            locked: Vec::new(),
            missing: Vec::new(),
            missing_u: Vec::new(),
            single: Vec::new(),
            stuck: vec![0; g.n()],
            epoch: 0,
            common: vec![0; w],
            current: Vec::new(),
            maxsat: MaxSat::new(g.n(), w),
            nodes: 0,
            root_bound: None,
            stopped: false,
            node_budget: u64::MAX,
            node_limit: u64::MAX,
            exhausted: false,
            priority: INITIAL,
            target: usize::MAX,
            reached: false,
        }
    }

    /// Searches the subproblem restricted to `candidates` (a `w`-word bitset).
    pub fn run(&mut self, candidates: &[u64]) {
        self.cand[..self.w].copy_from_slice(candidates);
        self.expand(0);
    }

    /// Colours the root of the subproblem restricted to `candidates` without searching it:
    /// the branching vertices in increasing colour, their colours, and the root's bound
    /// (prefix + colours). Used to split a hard subproblem into independent branches.
    pub fn root_colouring(&mut self, candidates: &[u64]) -> (Vec<u32>, Vec<u32>, usize) {
        self.cand[..self.w].copy_from_slice(candidates);
        self.ensure_depth(1);
        let csize = self.prefix.len();
        let kmin = self.incumbent.size().saturating_sub(csize);
        let (listed, colours) = self.colour_classes(0, kmin);
        (
            self.order[..listed].to_vec(),
            self.colour[..listed].to_vec(),
            csize + colours,
        )
    }

    fn ensure_depth(&mut self, depth: usize) {
        let n = self.g.n();
        if self.cand.len() < (depth + 1) * self.w {
            self.cand.resize((depth + 1) * self.w, 0);
        }
        if self.order.len() < (depth + 1) * n {
            self.order.resize((depth + 1) * n, 0);
            self.colour.resize((depth + 1) * n, 0);
        }
    }

    /// Greedy sequential colouring of the candidates at `depth`, class by class in index
    /// order (BBMC). Vertices whose colour is at most `kmin` cannot lead to a better clique
    /// through the colour bound and are not listed; with `recolour`, a vertex that would get
    /// a colour above `kmin` is moved into a lower class when one swap allows it (Re-NUMBER);
    /// with `maxsat`, branching classes refuted by MaxSAT reasoning are dropped and the
    /// colours renumbered. Returns (number of listed vertices, number of colours).
    fn colour_classes(&mut self, depth: usize, kmin: usize) -> (usize, usize) {
        let w = self.w;
        let n = self.g.n();
        let base = depth * n;
        self.uncoloured
            .copy_from_slice(&self.cand[depth * w..(depth + 1) * w]);
        let use_classes =
            (self.bounds.recolour || self.bounds.infra || self.bounds.maxsat) && kmin > 0;
        if use_classes {
            self.epoch = self.epoch.wrapping_add(1);
            if self.epoch == 0 {
                self.stuck.fill(0);
                self.epoch = 1;
            }
            self.maxsat.reset(kmin);
            self.locked.clear();
            self.locked.resize(kmin, false);
        }
        let mut k = 0usize;
        let mut listed = 0usize;
        while self.uncoloured.iter().any(|&x| x != 0) {
            k += 1;
            self.class_cand.copy_from_slice(&self.uncoloured);
            if use_classes && k <= kmin {
                self.maxsat.clauses[(k - 1) * w..k * w].fill(0);
            }
            for wi in 0..w {
                while self.class_cand[wi] != 0 {
                    let bit = self.class_cand[wi].trailing_zeros() as usize;
                    let v = wi * 64 + bit;
                    self.class_cand[wi] &= self.class_cand[wi] - 1;
                    self.uncoloured[wi] &= !(1u64 << bit);
                    if k > kmin && use_classes && self.prune_into_classes(v, kmin) {
                        continue;
                    }
                    let row = self.g.row(v);
                    for j in wi..w {
                        self.class_cand[j] &= !row[j];
                    }
                    if k <= kmin {
                        if use_classes {
                            self.class_add(k - 1, v);
                        }
                    } else {
                        self.order[base + listed] = v as u32;
                        self.colour[base + listed] = k as u32;
                        listed += 1;
                    }
                }
            }
        }
        if self.bounds.maxsat && listed > 0 && kmin > 0 {
            let (left, refuted) = self.maxsat.prune(
                self.g,
                kmin,
                &mut self.order[base..base + listed],
                &mut self.colour[base..base + listed],
                listed,
            );
            return (left, k - refuted);
        }
        (listed, k)
    }

    /// Puts `v` into class `c`.
    #[inline]
    fn class_add(&mut self, c: usize, v: usize) {
        self.maxsat.add(c, v);
    }

    /// Tries to keep `v` out of the branching set (classes above `kmin`): Re-NUMBER (put it
    /// into a class where it has no neighbour, or where it has one neighbour `u` that can move
    /// to a later class without conflict), then the infra-chromatic test. The neighbours of
    /// `v` per class are counted once and shared by both rules.
    fn prune_into_classes(&mut self, v: usize, kmin: usize) -> bool {
        let w = self.w;
        let row_v = self.g.row(v);
        // Non-neighbours of v per class, from A \ N(v) when that is the cheaper side.
        self.missing.clear();
        self.missing.resize(kmin, 0);
        let outside: u32 = self
            .maxsat
            .inclass
            .iter()
            .zip(row_v)
            .map(|(&a, &r)| (a & !r).count_ones())
            .sum();
        let by_complement = (outside as usize) < kmin * w;
        if by_complement {
            for j in 0..w {
                let mut x = self.maxsat.inclass[j] & !row_v[j];
                while x != 0 {
                    let y = j * 64 + x.trailing_zeros() as usize;
                    x &= x - 1;
                    self.missing[self.maxsat.class_of[y] as usize] += 1;
                }
            }
        }
        self.single.clear();
        for c1 in 0..kmin {
            if self.locked[c1] {
                continue;
            }
            if by_complement && self.maxsat.size[c1] - self.missing[c1] > 1 {
                continue;
            }
            let class = &self.maxsat.clauses[c1 * w..(c1 + 1) * w];
            let mut only = usize::MAX;
            let mut many = false;
            for (j, (&a, &b)) in class.iter().zip(row_v).enumerate() {
                let x = a & b;
                if x != 0 {
                    if only != usize::MAX || x.count_ones() > 1 {
                        many = true;
                        break;
                    }
                    only = j * 64 + x.trailing_zeros() as usize;
                }
            }
            if many {
                continue;
            }
            if only == usize::MAX {
                if self.bounds.recolour {
                    self.class_add(c1, v);
                    return true;
                }
                continue;
            }
            let u = only;
            if self.bounds.recolour && self.stuck[u] != self.epoch {
                let row_u = self.g.row(u);
                // A later class without a neighbour of u: the classes whose vertices are all
                // in A \ N(u), counted on that (small, on dense graphs) set.
                let outside_u: u32 = self
                    .maxsat
                    .inclass
                    .iter()
                    .zip(row_u)
                    .map(|(&a, &r)| (a & !r).count_ones())
                    .sum();
                let u_by_complement = (outside_u as usize) < kmin - c1;
                if u_by_complement {
                    self.missing_u.clear();
                    self.missing_u.resize(kmin, 0);
                    for j in 0..w {
                        let mut x = self.maxsat.inclass[j] & !row_u[j];
                        while x != 0 {
                            let y = j * 64 + x.trailing_zeros() as usize;
                            x &= x - 1;
                            self.missing_u[self.maxsat.class_of[y] as usize] += 1;
                        }
                    }
                }
                for c2 in c1 + 1..kmin {
                    if self.locked[c2] {
                        continue;
                    }
                    let free = if u_by_complement {
                        self.missing_u[c2] == self.maxsat.size[c2]
                    } else {
                        self.maxsat.clauses[c2 * w..(c2 + 1) * w]
                            .iter()
                            .zip(row_u)
                            .all(|(&a, &b)| a & b == 0)
                    };
                    if free {
                        self.maxsat.clauses[c1 * w + (u >> 6)] &= !(1u64 << (u & 63));
                        self.maxsat.size[c1] -= 1;
                        self.class_add(c1, v);
                        self.class_add(c2, u);
                        return true;
                    }
                }
                // Classes only gain vertices during a colouring (a swap replaces one), so
                // u will rarely fit later either: it is not tried again at this node.
                self.stuck[u] = self.epoch;
            }
            self.single.push((c1 as u32, u as u32));
        }
        if !self.bounds.infra || self.bounds.maxsat {
            return false;
        }
        for t in 0..self.single.len() {
            let (ci, u) = self.single[t];
            let (ci, u) = (ci as usize, u as usize);
            let row_u = self.g.row(u);
            for (j, (&a, &b)) in row_v.iter().zip(row_u).enumerate() {
                self.common[j] = a & b;
            }
            for cj in 0..kmin {
                if cj == ci || self.locked[cj] {
                    continue;
                }
                let disjoint = self.maxsat.clauses[cj * w..(cj + 1) * w]
                    .iter()
                    .zip(&self.common)
                    .all(|(&c, &x)| c & x == 0);
                if disjoint {
                    self.locked[ci] = true;
                    self.locked[cj] = true;
                    return true;
                }
            }
        }
        false
    }

    /// Expands the node at `depth`.
    fn expand(&mut self, depth: usize) {
        self.nodes += 1;
        if self.nodes % CLOCK_EVERY == 0 && self.control.should_stop() {
            self.stopped = true;
        }
        if self.nodes > self.node_limit {
            self.stopped = true;
        }
        if self.nodes > self.node_budget {
            self.exhausted = true;
        }
        if self.stopped || self.exhausted || self.reached {
            return;
        }
        self.ensure_depth(depth + 1);
        let w = self.w;
        let n = self.g.n();
        let csize = self.prefix.len() + self.current.len();
        let best = self.incumbent.size();
        let kmin = best.saturating_sub(csize);
        let (listed, colours) = self.colour_classes(depth, kmin);
        if depth == 0 {
            self.root_bound = Some(csize + colours);
        }
        let base = depth * n;
        for i in (0..listed).rev() {
            let best = self.incumbent.size();
            if csize + self.colour[base + i] as usize <= best {
                break;
            }
            let v = self.order[base + i] as usize;
            let row = self.g.row(v);
            let (head, tail) = self.cand.split_at_mut((depth + 1) * w);
            let parent = &mut head[depth * w..];
            let child = &mut tail[..w];
            let mut any = 0u64;
            for j in 0..w {
                child[j] = parent[j] & row[j];
                any |= child[j];
            }
            self.current.push(v as u32);
            if any == 0 {
                if csize + 1 > best {
                    self.offer();
                }
            } else {
                self.expand(depth + 1);
            }
            self.current.pop();
            self.cand[depth * w + (v >> 6)] &= !(1u64 << (v & 63));
            if self.stopped || self.exhausted || self.reached {
                return;
            }
        }
    }

    fn offer(&mut self) {
        let mut clique = self.prefix.clone();
        clique.extend(self.current.iter().map(|&i| self.map[i as usize]));
        if self.incumbent.offer(&clique, self.priority) && clique.len() >= self.target {
            self.reached = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clique::continuous::SplitMix64;

    fn random_bitgraph(rng: &mut SplitMix64, n: usize, p: f64) -> BitGraph {
        let mut g = BitGraph::new(n);
        for u in 0..n {
            for v in u + 1..n {
                if rng.next_f64() < p {
                    g.add_edge(u, v);
                }
            }
        }
        g
    }

    fn brute_force(g: &BitGraph) -> usize {
        let n = g.n();
        let adj: Vec<u32> = (0..n).map(|v| g.row(v)[0] as u32).collect();
        let mut best = 0;
        for mask in 0u32..(1u32 << n) {
            let size = mask.count_ones() as usize;
            if size > best && (0..n).all(|v| mask >> v & 1 == 0 || mask & !(1 << v) & !adj[v] == 0)
            {
                best = size;
            }
        }
        best
    }

    fn all_bounds() -> Vec<Bounds> {
        let mut out = vec![];
        for bits in 0..8 {
            out.push(Bounds {
                recolour: bits & 1 != 0,
                infra: bits & 2 != 0,
                maxsat: bits & 4 != 0,
            });
        }
        out
    }

    /// Searches `g` from the incumbent `start`; returns the final incumbent.
    fn search(g: &BitGraph, bounds: Bounds, start: Vec<u32>) -> Vec<u32> {
        let map: Vec<u32> = (0..g.n() as u32).collect();
        let control = Control::unlimited();
        let incumbent = Incumbent::new(start);
        let mut s = Search::new(g, &map, &[], bounds, &control, &incumbent);
        s.run(crate::graph::BitSet::full(g.n(), g.n()).words());
        assert!(!s.stopped && !s.exhausted);
        incumbent.into_clique()
    }

    fn assert_clique(g: &BitGraph, c: &[u32]) {
        for (i, &a) in c.iter().enumerate() {
            for &b in &c[i + 1..] {
                assert!(g.has_edge(a as usize, b as usize), "{a} {b} not adjacent");
            }
        }
    }

    #[test]
    fn every_bound_combination_matches_brute_force() {
        let mut rng = SplitMix64::new(17);
        for trial in 0..400 {
            let n = 1 + trial % 20;
            let p = [0.3, 0.6, 0.8, 0.9, 0.95][trial % 5];
            let g = random_bitgraph(&mut rng, n, p);
            let omega = brute_force(&g);
            for bounds in all_bounds() {
                let c = search(&g, bounds, vec![]);
                assert_clique(&g, &c);
                assert_eq!(c.len(), omega, "trial {trial} {bounds:?}");
                // from an incumbent one short of the optimum (k_min > 0 at the root)
                let mut start = c.clone();
                start.pop();
                let c = search(&g, bounds, start);
                assert_eq!(c.len(), omega, "trial {trial} {bounds:?} warm");
            }
        }
    }

    #[test]
    fn every_bound_combination_agrees_on_larger_graphs() {
        let mut rng = SplitMix64::new(23);
        for trial in 0..48 {
            let n = 30 + (trial * 7) % 41;
            let p = [0.5, 0.7, 0.85, 0.9, 0.95, 0.98][trial % 6];
            let g = random_bitgraph(&mut rng, n, p);
            let plain = Bounds {
                recolour: false,
                infra: false,
                maxsat: false,
            };
            let omega = search(&g, plain, vec![]).len();
            for bounds in all_bounds() {
                let c = search(&g, bounds, vec![]);
                assert_clique(&g, &c);
                assert_eq!(c.len(), omega, "trial {trial} n={n} p={p} {bounds:?}");
                let start = c[..c.len().saturating_sub(2)].to_vec();
                assert_eq!(search(&g, bounds, start).len(), omega, "trial {trial} warm");
            }
        }
    }

    #[test]
    fn maxsat_refutes_branching_classes_on_dense_graphs() {
        // The reasoning must actually fire: fewer nodes than the colour bound alone, on every
        // one of a few dense random graphs, for the same optimum.
        let mut rng = SplitMix64::new(31);
        for _ in 0..5 {
            let g = random_bitgraph(&mut rng, 90, 0.9);
            let nodes = |maxsat| {
                let map: Vec<u32> = (0..g.n() as u32).collect();
                let control = Control::unlimited();
                let incumbent = Incumbent::new(vec![]);
                let bounds = Bounds {
                    recolour: true,
                    infra: false,
                    maxsat,
                };
                let mut s = Search::new(&g, &map, &[], bounds, &control, &incumbent);
                s.run(crate::graph::BitSet::full(g.n(), g.n()).words());
                (s.nodes, incumbent.into_clique().len())
            };
            let (with, omega_with) = nodes(true);
            let (without, omega_without) = nodes(false);
            assert_eq!(omega_with, omega_without);
            assert!(
                with < without,
                "{with} nodes with maxsat, {without} without"
            );
        }
    }
}
