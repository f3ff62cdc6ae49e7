//! A k-fixed penalty tabu search for a large clique: the initial incumbent of `exact` on
//! dense graphs (after AMTS, the adaptive multistart tabu search of Wu & Hao, J. Comb. Optim.
//! 26, 2013, and the multi-neighbourhood tabu search of Wu, Hao & Glover, Ann. OR 196, 2012).
//!
//! For a target size k the search keeps a set S of k vertices and minimises f(S), the number
//! of non-adjacent pairs inside S; f(S) = 0 is a k-clique, after which k grows by one (the
//! vertex with the most neighbours in S joins). A move swaps u ∈ S for v ∉ S; with d(x) the
//! number of vertices of S not adjacent to x, it changes f by d(v) − d(u) − [uv ∉ E]. The
//! move is *constrained* (AMTS §3.3): u among the non-tabu vertices of S of largest d, v
//! among the non-tabu vertices outside of smallest d, a non-adjacent pair preferred; a tabu
//! move is allowed when it beats the best f of the run (aspiration). When the best move
//! does not improve f, a random swap is made with a small probability (AMTS's probabilistic
//! diversification). A vertex that leaves S may not return for 10 + rand(|B|) iterations, a
//! vertex that joins may not leave for 0.6 times that. After `STAGNATION` iterations without
//! a better f the run restarts from a set built greedily by neighbours in S, preferring the
//! vertices that were in S least often (AMTS's frequency memory), which spreads the restarts
//! over the graph.
//!
//! Everything is driven by one seeded generator and an iteration budget, so the result does
//! not depend on the clock, the thread count or the machine (except when [`Control`] stops it).

use super::{Control, SplitMix64};
use crate::graph::BitGraph;

/// Iterations without a better f(S) after which a run restarts (AMTS's L).
const STAGNATION: u64 = 4000;

/// How many tied candidates of each side of a move are kept (sampled uniformly).
const SAMPLE_U: usize = 4;
const SAMPLE_V: usize = 16;

const NONE: u32 = u32::MAX;

/// Tabu search for a clique of `g` larger than `start` (a clique of `g`, as vertex indices):
/// at most `iterations` moves, stopping early at a clique of `bound` vertices (a known upper
/// bound) or when `control` says stop. Returns the largest clique found (`start` if none is
/// larger), as sorted indices.
///
/// # Complexity
/// O(n + w + non-neighbours of the two moved vertices) per iteration for n vertices and
/// w = n/64 words, O(n) memory.
pub(crate) fn tabu_clique(
    g: &BitGraph,
    start: &[usize],
    iterations: u64,
    bound: usize,
    seed: u64,
    control: &Control,
) -> Vec<usize> {
    let mut best: Vec<usize> = start.to_vec();
    best.sort_unstable();
    let n = g.n();
    if n == 0 || best.len() >= bound.min(n) || iterations == 0 {
        return best;
    }
    let mut t = Tabu::new(g, seed);
    for &v in &best {
        t.add(v);
    }
    let mut k = best.len() + 1;
    t.grow();
    let mut run_best = t.conflicts;
    let mut since = 0u64;
    while t.iter < iterations {
        if t.iter % 1024 == 1023 && control.should_stop() {
            break;
        }
        if t.conflicts == 0 {
            best = t.members.iter().map(|&v| v as usize).collect();
            best.sort_unstable();
            if k >= bound || k >= n {
                break;
            }
            k += 1;
            t.grow();
            run_best = t.conflicts;
            since = 0;
            continue;
        }
        if t.members.len() >= n {
            break; // S is the whole graph and not a clique
        }
        t.step(run_best);
        if t.conflicts < run_best {
            run_best = t.conflicts;
            since = 0;
        } else {
            since += 1;
            if since >= STAGNATION {
                t.restart(k);
                run_best = t.conflicts;
                since = 0;
            }
        }
    }
    best
}

/// The state of the search: S, the counts d(x), f(S) and the tabu and frequency memories.
struct Tabu<'a> {
    g: &'a BitGraph,
    n: usize,
    rng: SplitMix64,
    members: Vec<u32>,
    /// Index of each vertex in `members`, or NONE.
    slot: Vec<u32>,
    /// d(x): vertices of S not adjacent to x (x itself not counted).
    missing: Vec<u32>,
    /// f(S).
    conflicts: u64,
    /// The iteration from which each vertex may move again.
    tabu_until: Vec<u64>,
    /// How often each vertex joined S.
    joined: Vec<u32>,
    iter: u64,
    /// Scratch: sampled candidates of a move.
    cand_u: Vec<u32>,
    cand_v: Vec<u32>,
    /// `w` words per level d < LEVELS: the vertices outside S with d(x) = d, so that the
    /// best vertices to add are found without scanning the graph.
    level: Vec<u64>,
    w: usize,
}

/// The best vertices to join S seen so far in a move's scan.
struct PickV {
    d: Option<u32>,
    d_all: u32,
    v_all: u32,
    ties: usize,
}

/// Levels of d(x) kept as bitsets (a move's best v almost always has d(v) below this).
const LEVELS: usize = 4;

impl<'a> Tabu<'a> {
    fn new(g: &'a BitGraph, seed: u64) -> Tabu<'a> {
        let n = g.n();
        Tabu {
            g,
            n,
            rng: SplitMix64::new(seed),
            members: Vec::new(),
            slot: vec![NONE; n],
            missing: vec![0; n],
            conflicts: 0,
            tabu_until: vec![0; n],
            joined: vec![0; n],
            iter: 0,
            cand_u: Vec::new(),
            cand_v: Vec::new(),
            level: Self::all_at_level_zero(n),
            w: g.words(),
        }
    }

    /// The levels of an empty S: every vertex outside with d = 0.
    fn all_at_level_zero(n: usize) -> Vec<u64> {
        let w = n.div_ceil(64);
        let mut level = vec![0u64; LEVELS * w];
        for x in 0..n {
            level[x >> 6] |= 1u64 << (x & 63);
        }
        level
    }

    #[inline]
    fn level_flip(level: &mut [u64], w: usize, d: u32, x: usize) {
        if (d as usize) < LEVELS {
            level[d as usize * w + (x >> 6)] ^= 1u64 << (x & 63);
        }
    }

    fn below(&mut self, k: usize) -> usize {
        (self.rng.next_u64() % k as u64) as usize
    }

    fn random_member(&mut self) -> usize {
        let r = self.below(self.members.len());
        self.members[r] as usize
    }

    /// Calls `f` on every vertex other than `v` that is not adjacent to `v`.
    #[inline]
    fn for_non_neighbours(g: &BitGraph, n: usize, v: usize, mut f: impl FnMut(usize)) {
        for (j, &word) in g.row(v).iter().enumerate() {
            let lo = j * 64;
            let valid = if lo + 64 <= n {
                !0u64
            } else {
                (1u64 << (n - lo)) - 1
            };
            let mut x = !word & valid;
            if v >> 6 == j {
                x &= !(1u64 << (v & 63));
            }
            while x != 0 {
                f(lo + x.trailing_zeros() as usize);
                x &= x - 1;
            }
        }
    }

    fn add(&mut self, v: usize) {
        debug_assert_eq!(self.slot[v], NONE);
        self.conflicts += self.missing[v] as u64;
        Self::level_flip(&mut self.level, self.w, self.missing[v], v);
        self.slot[v] = self.members.len() as u32;
        self.members.push(v as u32);
        self.joined[v] += 1;
        let (missing, level, slot, w) = (&mut self.missing, &mut self.level, &self.slot, self.w);
        Self::for_non_neighbours(self.g, self.n, v, |x| {
            if slot[x] == NONE {
                Self::level_flip(level, w, missing[x], x);
                Self::level_flip(level, w, missing[x] + 1, x);
            }
            missing[x] += 1;
        });
    }

    fn remove(&mut self, u: usize) {
        let s = self.slot[u] as usize;
        self.members.swap_remove(s);
        if let Some(&moved) = self.members.get(s) {
            self.slot[moved as usize] = s as u32;
        }
        self.slot[u] = NONE;
        self.conflicts -= self.missing[u] as u64;
        let (missing, level, slot, w) = (&mut self.missing, &mut self.level, &self.slot, self.w);
        Self::for_non_neighbours(self.g, self.n, u, |x| {
            if slot[x] == NONE {
                Self::level_flip(level, w, missing[x], x);
                Self::level_flip(level, w, missing[x] - 1, x);
            }
            missing[x] -= 1;
        });
        Self::level_flip(&mut self.level, self.w, self.missing[u], u);
    }

    /// The vertex outside S with the fewest non-neighbours in S, ties by fewer joins, then
    /// at random (reservoir sampling).
    fn best_outside(&mut self) -> usize {
        let mut pick = NONE as usize;
        let mut key = (u32::MAX, u32::MAX);
        let mut ties = 0usize;
        for x in 0..self.n {
            if self.slot[x] != NONE {
                continue;
            }
            let k = (self.missing[x], self.joined[x]);
            if k < key {
                key = k;
                pick = x;
                ties = 1;
            } else if k == key {
                ties += 1;
                if self.below(ties) == 0 {
                    pick = x;
                }
            }
        }
        pick
    }

    /// Adds the best vertex outside S (S is not the whole graph).
    fn grow(&mut self) {
        let v = self.best_outside();
        self.add(v);
    }

    /// Rebuilds S with `k` vertices from scratch: the least used vertex, then repeatedly the
    /// vertex with the fewest non-neighbours in S.
    fn restart(&mut self, k: usize) {
        while let Some(&u) = self.members.last() {
            self.remove(u as usize);
        }
        for x in self.tabu_until.iter_mut() {
            *x = 0;
        }
        while self.members.len() < k {
            self.grow();
        }
    }

    /// Counts `x` (outside S) as a candidate to join S: the smallest d over all and over the
    /// non-tabu vertices, whose ties are sampled into `cand_v`.
    #[inline]
    fn consider_v(&mut self, x: usize, it: u64, pick: &mut PickV) {
        let d = self.missing[x];
        if d < pick.d_all {
            pick.d_all = d;
            pick.v_all = x as u32;
        }
        if self.tabu_until[x] > it {
            return;
        }
        match pick.d {
            Some(b) if d > b => {}
            Some(b) if d == b => {
                pick.ties += 1;
                if self.cand_v.len() < SAMPLE_V {
                    self.cand_v.push(x as u32);
                } else {
                    let r = self.below(pick.ties);
                    if r < SAMPLE_V {
                        self.cand_v[r] = x as u32;
                    }
                }
            }
            _ => {
                pick.d = Some(d);
                self.cand_v.clear();
                self.cand_v.push(x as u32);
                pick.ties = 1;
            }
        }
    }

    /// One move (see the module doc); `run_best` is the best f of the current run.
    fn step(&mut self, run_best: u64) {
        self.iter += 1;
        let it = self.iter;
        // u: largest d in S, non-tabu (and, for aspiration, over all of S)
        let (mut du, mut du_all, mut u_all) = (None::<u32>, 0u32, NONE);
        self.cand_u.clear();
        let mut ties_u = 0usize;
        for i in 0..self.members.len() {
            let x = self.members[i];
            let d = self.missing[x as usize];
            if d > du_all || u_all == NONE {
                du_all = d;
                u_all = x;
            }
            if self.tabu_until[x as usize] > it {
                continue;
            }
            match du {
                Some(b) if d < b => {}
                Some(b) if d == b => {
                    ties_u += 1;
                    if self.cand_u.len() < SAMPLE_U {
                        self.cand_u.push(x);
                    } else {
                        let r = self.below(ties_u);
                        if r < SAMPLE_U {
                            self.cand_u[r] = x;
                        }
                    }
                }
                _ => {
                    du = Some(d);
                    self.cand_u.clear();
                    self.cand_u.push(x);
                    ties_u = 1;
                }
            }
        }
        // v: smallest d outside S, non-tabu (and over all), from the levels when the
        // smallest d is below LEVELS, else by a scan of the graph
        let mut pick = PickV {
            d: None,
            d_all: u32::MAX,
            v_all: NONE,
            ties: 0,
        };
        self.cand_v.clear();
        let w = self.w;
        let first = (0..LEVELS).find(|&d| self.level[d * w..(d + 1) * w].iter().any(|&x| x != 0));
        if let Some(d0) = first {
            for d in d0..LEVELS {
                for j in 0..w {
                    let mut word = self.level[d * w + j];
                    while word != 0 {
                        let x = j * 64 + word.trailing_zeros() as usize;
                        word &= word - 1;
                        self.consider_v(x, it, &mut pick);
                    }
                }
                if pick.d.is_some() {
                    break;
                }
            }
        }
        if pick.d.is_none() {
            for x in 0..self.n {
                if self.slot[x] == NONE {
                    self.consider_v(x, it, &mut pick);
                }
            }
        }
        let (dv_all, v_all, ties_v) = (pick.d_all, pick.v_all, pick.ties);
        let f = self.conflicts as i64;
        let aspiration = if u_all != NONE && v_all != NONE {
            let nonadj = !self.g.has_edge(u_all as usize, v_all as usize) as i64;
            let delta = dv_all as i64 - du_all as i64 - nonadj;
            (f + delta < run_best as i64).then_some((u_all as usize, v_all as usize))
        } else {
            None
        };
        let (u, v) = if let Some(m) = aspiration {
            m
        } else if self.cand_u.is_empty() || self.cand_v.is_empty() {
            // everything tabu on one side: a random swap
            let u = self.random_member();
            let v = loop {
                let x = self.below(self.n);
                if self.slot[x] == NONE {
                    break x;
                }
            };
            (u, v)
        } else {
            // a non-adjacent pair of the tied candidates if there is one (one less conflict)
            let mut chosen = None;
            let start = self.below(self.cand_u.len());
            'pairs: for a in 0..self.cand_u.len() {
                let u = self.cand_u[(start + a) % self.cand_u.len()] as usize;
                for &v in &self.cand_v {
                    if !self.g.has_edge(u, v as usize) {
                        chosen = Some((u, v as usize));
                        break 'pairs;
                    }
                }
            }
            let (u, v) = chosen.unwrap_or_else(|| {
                let u = {
                    let r = self.below(self.cand_u.len());
                    self.cand_u[r] as usize
                };
                let v = {
                    let r = self.below(self.cand_v.len());
                    self.cand_v[r] as usize
                };
                (u, v)
            });
            let delta =
                self.missing[v] as i64 - self.missing[u] as i64 - (!self.g.has_edge(u, v)) as i64;
            let p = ((f as f64 + 2.0) / self.n as f64).min(0.1);
            if delta > 0 && self.rng.next_f64() < p {
                // probabilistic diversification: a random vertex of S for a random one out
                let u = self.random_member();
                let v = loop {
                    let x = self.below(self.n);
                    if self.slot[x] == NONE {
                        break x;
                    }
                };
                (u, v)
            } else {
                (u, v)
            }
        };
        self.remove(u);
        self.add(v);
        let tenure = 10 + self.below(ties_v.min(self.n) + 1) as u64;
        self.tabu_until[u] = it + tenure;
        self.tabu_until[v] = it + (tenure * 6) / 10;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    fn is_clique(g: &BitGraph, c: &[usize]) -> bool {
        c.iter()
            .enumerate()
            .all(|(i, &a)| c[i + 1..].iter().all(|&b| g.has_edge(a, b)))
    }

    #[test]
    fn finds_a_planted_clique_and_returns_cliques() {
        let mut rng = SplitMix64::new(5);
        for trial in 0..3 {
            let n = 150 + 20 * trial;
            let mut g = random_bitgraph(&mut rng, n, 0.5);
            let planted: Vec<usize> = (0..n).filter(|i| i % 7 == 3).take(18).collect();
            for (i, &a) in planted.iter().enumerate() {
                for &b in &planted[i + 1..] {
                    g.add_edge(a, b);
                }
            }
            let c = tabu_clique(&g, &[], 50_000, usize::MAX, 1, &Control::unlimited());
            assert!(is_clique(&g, &c), "trial {trial}");
            assert!(c.len() >= planted.len(), "trial {trial}: {}", c.len());
            assert!(c.windows(2).all(|p| p[0] < p[1]));
        }
    }

    #[test]
    fn deterministic_bounded_and_keeps_the_start() {
        let mut rng = SplitMix64::new(9);
        let g = random_bitgraph(&mut rng, 120, 0.8);
        let control = Control::unlimited();
        let a = tabu_clique(&g, &[], 20_000, usize::MAX, 3, &control);
        let b = tabu_clique(&g, &[], 20_000, usize::MAX, 3, &control);
        assert_eq!(a, b);
        assert!(is_clique(&g, &a));
        // a start at the bound, or no budget: the start itself
        assert_eq!(tabu_clique(&g, &a, 20_000, a.len(), 3, &control), a);
        assert_eq!(tabu_clique(&g, &a, 0, usize::MAX, 3, &control), a);
        // never smaller than the start
        let c = tabu_clique(&g, &a, 500, usize::MAX, 4, &control);
        assert!(c.len() >= a.len() && is_clique(&g, &c));
    }

    #[test]
    fn tiny_graphs() {
        let control = Control::unlimited();
        let empty = BitGraph::new(0);
        assert!(tabu_clique(&empty, &[], 100, usize::MAX, 1, &control).is_empty());
        let mut rng = SplitMix64::new(2);
        for n in 1..12 {
            for p in [0.0, 0.3, 0.7, 1.0] {
                let g = random_bitgraph(&mut rng, n, p);
                let c = tabu_clique(&g, &[], 2_000, usize::MAX, 7, &control);
                assert!(!c.is_empty() && is_clique(&g, &c), "n={n} p={p}");
            }
        }
    }
}
