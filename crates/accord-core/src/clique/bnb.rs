//! The bitset branch-and-bound engine behind `exact`: greedy colouring bounds (BBMC, San
//! Segundo et al. 2011), colour-ordered branching with the k_min rule (MCQ/MCR, Tomita et al.)
//! and optional re-colouring (Re-NUMBER of MCS, Tomita et al. 2010).
//!
//! The engine searches one subproblem — a [`BitGraph`] plus a candidate set — for a clique
//! that, together with an already fixed prefix, beats a shared [`Incumbent`]. It allocates only
//! when a new depth is first reached; all per-node buffers are reused.

use super::Control;
use crate::graph::BitGraph;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The best clique found so far, shared by every worker of a solve.
#[derive(Debug)]
pub(crate) struct Incumbent {
    size: AtomicUsize,
    clique: Mutex<Vec<u32>>,
}

impl Incumbent {
    pub fn new(clique: Vec<u32>) -> Incumbent {
        Incumbent {
            size: AtomicUsize::new(clique.len()),
            clique: Mutex::new(clique),
        }
    }

    /// Size of the best clique so far.
    #[inline]
    pub fn size(&self) -> usize {
        self.size.load(Ordering::Relaxed)
    }

    /// Replaces the incumbent if `clique` is larger. Returns whether it did.
    pub fn offer(&self, clique: &[u32]) -> bool {
        if clique.len() <= self.size() {
            return false;
        }
        let mut best = self.clique.lock().unwrap_or_else(|e| e.into_inner());
        if clique.len() > best.len() {
            best.clear();
            best.extend_from_slice(clique);
            self.size.store(clique.len(), Ordering::Relaxed);
            true
        } else {
            false
        }
    }

    pub fn into_clique(self) -> Vec<u32> {
        self.clique.into_inner().unwrap_or_else(|e| e.into_inner())
    }
}

/// Which bound refinements the search applies on top of greedy colouring.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Bounds {
    /// Re-NUMBER (Tomita et al. 2010): move a vertex into a class at most k_min by one swap.
    pub recolour: bool,
    /// Infra-chromatic pruning (San Segundo, Nikolaev & Batsyn 2015, BBMCX): a vertex v with
    /// a single neighbour w in class C_i and no common neighbour with w in class C_j makes
    /// {v} ∪ C_i ∪ C_j hold a clique of at most 2, so v joins the pruned set and both classes
    /// are frozen (each such triple is disjoint from the others).
    pub infra: bool,
    /// Failed-literal test by unit propagation over the colour classes (MaxCLQ, Li & Quan
    /// 2010; IncMaxCLQ/MoMC/LMC): a vertex v that would open a class above k_min is kept out
    /// of the branching set when setting v true and propagating the classes at most k_min as
    /// clauses ("at least one vertex of the class is in the clique") empties a class. The
    /// classes the conflict depends on (found by implication analysis) and v form an
    /// inconsistent set, so they are frozen like the infra-chromatic triples, which this
    /// test subsumes.
    pub maxsat: bool,
}

/// States of a class during a failed-literal test.
const FREE: u8 = 0;
const QUEUED: u8 = 1;
const PROPAGATED: u8 = 2;

/// How often (in nodes) the clock is read; a node costs at most a few microseconds on the
/// subproblem sizes we build, so this keeps time limits within a millisecond or so.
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
    /// Scratch: the uncoloured set, the current class's candidates, the colour classes.
    uncoloured: Vec<u64>,
    class_cand: Vec<u64>,
    classes: Vec<u64>,
    /// Per class at most k_min: frozen by an infra-chromatic triple.
    locked: Vec<bool>,
    /// Scratch of `prune_into_classes`: (class, its single neighbour of v), and N(v) ∩ N(u).
    single: Vec<(u32, u32)>,
    common: Vec<u64>,
    /// Scratch of the failed-literal test: the vertices still allowed by the literals set
    /// so far, the literals (vertex, class; v first), a class's state (0 free, 1 queued,
    /// 2 propagated), the unit queue, which literals a conflict needs, the vertices left to
    /// explain.
    alive: Vec<u64>,
    lits: Vec<u32>,
    state: Vec<u8>,
    units: Vec<(u32, u32)>,
    needed: Vec<bool>,
    /// With `maxsat`: the vertices in classes at most k_min, the class of each of them, and
    /// the literal that excluded a vertex during the current test.
    inclass: Vec<u64>,
    removed: Vec<u64>,
    class_of: Vec<u32>,
    reason: Vec<u32>,
    current: Vec<u32>,
    /// Nodes explored.
    pub nodes: u64,
    /// Colour bound of the subproblem's root (prefix + colours), once it was coloured.
    pub root_bound: Option<usize>,
    /// Whether the time limit interrupted the search.
    pub stopped: bool,
    /// Nodes after which the search gives up (`u64::MAX`: never).
    pub node_budget: u64,
    /// Whether the node budget interrupted the search.
    pub exhausted: bool,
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
            classes: Vec::new(),
            locked: Vec::new(),
            single: Vec::new(),
            common: vec![0; w],
            alive: vec![0; w],
            lits: Vec::new(),
            state: Vec::new(),
            units: Vec::new(),
            needed: Vec::new(),
            inclass: vec![0; w],
            removed: vec![0; w],
            class_of: vec![0; g.n()],
            reason: vec![0; g.n()],
            current: Vec::new(),
            nodes: 0,
            root_bound: None,
            stopped: false,
            node_budget: u64::MAX,
            exhausted: false,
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
    /// a colour above `kmin` is moved into a lower class when one swap allows it (Re-NUMBER).
    /// Returns (number of listed vertices, number of colours).
    fn colour_classes(&mut self, depth: usize, kmin: usize) -> (usize, usize) {
        let w = self.w;
        let n = self.g.n();
        let base = depth * n;
        self.uncoloured
            .copy_from_slice(&self.cand[depth * w..(depth + 1) * w]);
        let use_classes =
            (self.bounds.recolour || self.bounds.infra || self.bounds.maxsat) && kmin > 0;
        if use_classes && self.classes.len() < kmin * w {
            self.classes.resize(kmin * w, 0);
        }
        if use_classes {
            self.locked.clear();
            self.locked.resize(kmin, false);
        }
        let track = use_classes && self.bounds.maxsat;
        if track {
            self.inclass.iter_mut().for_each(|x| *x = 0);
        }
        let mut k = 0usize;
        let mut listed = 0usize;
        while self.uncoloured.iter().any(|&x| x != 0) {
            k += 1;
            self.class_cand.copy_from_slice(&self.uncoloured);
            if use_classes && k <= kmin {
                self.classes[(k - 1) * w..k * w]
                    .iter_mut()
                    .for_each(|x| *x = 0);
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
                            self.classes[(k - 1) * w + wi] |= 1u64 << bit;
                        }
                        if track {
                            self.inclass[wi] |= 1u64 << bit;
                            self.class_of[v] = (k - 1) as u32;
                        }
                    } else {
                        self.order[base + listed] = v as u32;
                        self.colour[base + listed] = k as u32;
                        listed += 1;
                    }
                }
            }
        }
        (listed, k)
    }

    /// Tries to keep `v` out of the branching set (classes above `kmin`): Re-NUMBER (put it
    /// into a class where it has no neighbour, or where it has one neighbour `u` that can move
    /// to a later class without conflict), then the infra-chromatic test. Each class's
    /// intersection with N(v) is counted once and shared by both rules.
    fn prune_into_classes(&mut self, v: usize, kmin: usize) -> bool {
        let w = self.w;
        let row_v = self.g.row(v);
        // Classes where v has exactly one neighbour, with that neighbour, for the
        // infra-chromatic pass if Re-NUMBER fails.
        self.single.clear();
        for c1 in 0..kmin {
            if self.locked[c1] {
                continue;
            }
            let class = &self.classes[c1 * w..(c1 + 1) * w];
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
                    self.classes[c1 * w + (v >> 6)] |= 1u64 << (v & 63);
                    self.joined(v, c1);
                    return true;
                }
                continue;
            }
            let u = only;
            if self.bounds.recolour {
                let row_u = self.g.row(u);
                for c2 in c1 + 1..kmin {
                    if self.locked[c2] {
                        continue;
                    }
                    let free = self.classes[c2 * w..(c2 + 1) * w]
                        .iter()
                        .zip(row_u)
                        .all(|(&a, &b)| a & b == 0);
                    if free {
                        self.classes[c1 * w + (u >> 6)] &= !(1u64 << (u & 63));
                        self.classes[c1 * w + (v >> 6)] |= 1u64 << (v & 63);
                        self.classes[c2 * w + (u >> 6)] |= 1u64 << (u & 63);
                        self.joined(v, c1);
                        self.joined(u, c2);
                        return true;
                    }
                }
            }
            self.single.push((c1 as u32, u as u32));
        }
        if self.bounds.maxsat {
            return self.failed_literal(v, kmin);
        }
        if !self.bounds.infra {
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
                let disjoint = self.classes[cj * w..(cj + 1) * w]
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

    /// Records that `v` joined class `c` (with `maxsat`, which needs each class vertex's class).
    #[inline]
    fn joined(&mut self, v: usize, c: usize) {
        if self.bounds.maxsat {
            self.inclass[v >> 6] |= 1u64 << (v & 63);
            self.class_of[v] = c as u32;
        }
    }

    /// The failed-literal test of [`Bounds::maxsat`] for `v`, starting from the classes where
    /// `v` has a single neighbour (`self.single`, filled by `prune_into_classes`; a class
    /// with no neighbour of `v` is a conflict at once). On a conflict, freezes the classes it
    /// depends on and returns true.
    ///
    /// Cost: one pass over the words of N(v) and, per propagated unit, over the vertices it
    /// excludes (each touched class is recounted on its words), so a test is about as cheap
    /// as the Re-NUMBER scan that precedes it.
    fn failed_literal(&mut self, v: usize, kmin: usize) -> bool {
        let w = self.w;
        let row_v = self.g.row(v);
        for ((a, &r), &m) in self.alive.iter_mut().zip(row_v).zip(&self.inclass) {
            *a = r & m;
        }
        self.lits.clear();
        self.lits.push(v as u32);
        self.state.clear();
        self.state.resize(kmin, FREE);
        self.units.clear();
        let mut conflict = None;
        if !self.bounds.recolour {
            // A class without a neighbour of v (Re-NUMBER would have moved v there).
            conflict = (0..kmin).find(|&c| {
                !self.locked[c]
                    && self.classes[c * w..(c + 1) * w]
                        .iter()
                        .zip(&self.alive)
                        .all(|(&a, &b)| a & b == 0)
            });
        }
        if conflict.is_none() {
            for &(c, u) in &self.single {
                self.state[c as usize] = QUEUED;
                self.units.push((c, u));
            }
        }
        let mut head = 0;
        while conflict.is_none() && head < self.units.len() {
            let (c, u) = self.units[head];
            head += 1;
            let (c, u) = (c as usize, u as usize);
            if self.alive[u >> 6] >> (u & 63) & 1 == 0 {
                conflict = Some(c); // the unit's last vertex was excluded meanwhile
                break;
            }
            self.state[c] = PROPAGATED;
            let lit = self.lits.len() as u32;
            self.lits.push(u as u32);
            let row_u = self.g.row(u);
            for j in 0..w {
                let removed = self.alive[j] & !row_u[j];
                self.removed[j] = removed;
                self.alive[j] &= row_u[j];
                let mut x = removed;
                while x != 0 {
                    self.reason[j * 64 + x.trailing_zeros() as usize] = lit;
                    x &= x - 1;
                }
            }
            'words: for j in 0..w {
                let mut removed = self.removed[j];
                while removed != 0 {
                    let x = j * 64 + removed.trailing_zeros() as usize;
                    removed &= removed - 1;
                    let c2 = self.class_of[x] as usize;
                    if self.locked[c2] || self.state[c2] != FREE {
                        continue;
                    }
                    let class = &self.classes[c2 * w..(c2 + 1) * w];
                    let mut count = 0u32;
                    let mut only = 0usize;
                    for (i, (&a, &b)) in class.iter().zip(&self.alive).enumerate() {
                        let y = a & b;
                        if y != 0 {
                            count += y.count_ones();
                            only = i * 64 + y.trailing_zeros() as usize;
                            if count > 1 {
                                break;
                            }
                        }
                    }
                    if count == 0 {
                        conflict = Some(c2);
                        break 'words;
                    }
                    if count == 1 {
                        self.state[c2] = QUEUED;
                        self.units.push((c2 as u32, only as u32));
                    }
                }
            }
        }
        let Some(e) = conflict else {
            return false;
        };
        // Implication analysis: each vertex of a class that became empty, or of a unit's
        // class other than the unit, was excluded first by v or by the literal in
        // `reason`; the conflict needs those literals, and the classes of the units among
        // them. Reasons precede the literals they explain, so one backward pass suffices.
        let t = self.lits.len();
        self.needed.clear();
        self.needed.resize(t, false);
        self.mark_reasons(e, usize::MAX, row_v);
        for i in (1..t).rev() {
            if self.needed[i] {
                let u = self.lits[i] as usize;
                let c = self.class_of[u] as usize;
                self.mark_reasons(c, u, row_v);
            }
        }
        self.locked[e] = true;
        for i in 1..t {
            if self.needed[i] {
                self.locked[self.class_of[self.lits[i] as usize] as usize] = true;
            }
        }
        true
    }

    /// Marks in `needed` the literal that excluded each vertex of class `c` except `skip`
    /// (literal 0, v itself, for the non-neighbours of v).
    fn mark_reasons(&mut self, c: usize, skip: usize, row_v: &[u64]) {
        let w = self.w;
        for j in 0..w {
            let mut x = self.classes[c * w + j];
            while x != 0 {
                let y = j * 64 + x.trailing_zeros() as usize;
                x &= x - 1;
                if y == skip {
                    continue;
                }
                let by = if row_v[j] >> (y & 63) & 1 == 0 {
                    0
                } else {
                    self.reason[y] as usize
                };
                self.needed[by] = true;
            }
        }
    }

    /// Expands the node at `depth`.
    fn expand(&mut self, depth: usize) {
        self.nodes += 1;
        if self.nodes % CLOCK_EVERY == 0 && self.control.should_stop() {
            self.stopped = true;
        }
        if self.nodes > self.node_budget {
            self.exhausted = true;
        }
        if self.stopped || self.exhausted {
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
            if self.stopped || self.exhausted {
                return;
            }
        }
    }

    fn offer(&mut self) {
        let mut clique = self.prefix.clone();
        clique.extend(self.current.iter().map(|&i| self.map[i as usize]));
        self.incumbent.offer(&clique);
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
}
