//! Incremental MaxSAT reasoning on colour classes (Li & Quan 2010, MaxCLQ; Li, Fang & Xu
//! 2013, IncMaxCLQ; Jiang, Li & Manyà 2016, LMC), used by [`bnb`](super::bnb) to shrink the
//! branching set of a node.
//!
//! A node's candidates are coloured greedily; the classes at most k_min form the set A whose
//! cliques are too small, the other classes are branched on. In MaxSAT terms every class is a
//! soft clause "one of its vertices is in the clique" and every non-edge a hard clause; the
//! number of simultaneously satisfiable soft clauses bounds the clique number.
//!
//! A branching class C is tested by failed literals: each vertex x of C is set true and the
//! clauses of A are unit-propagated. If every x runs into an empty clause, C together with the
//! clauses those conflicts depend on (found by implication analysis) is an inconsistent set:
//! at most all but one of them can be satisfied. C then joins A as a new clause and, instead
//! of retiring the inconsistent set, each of its clauses is *relaxed* by one shared fresh
//! literal y that can satisfy at most one of them (MaxSAT relaxation, as in LMC): the relaxed
//! formula's optimum exceeds the original's by at most one, so A keeps the bound k_min while
//! its clauses stay usable for the next tests. Branching classes are tested in colour order
//! until one is not refuted; that class and the later ones are branched on, with colours
//! renumbered past the refuted ones.
//!
//! Why the renumbered colours stay valid bounds: after p refutations A has k_min + p clauses
//! and p relaxations, so its cliques have at most k_min vertices; a branching vertex of the
//! r-th remaining class meets A plus r independent sets.

use crate::graph::BitGraph;

/// No literal / not yet used.
const NONE: u32 = u32::MAX;

/// Clause states during one propagation.
const FREE: u8 = 0;
const QUEUED: u8 = 1;
const SATISFIED: u8 = 2;

/// A literal: a real vertex or a relaxation variable (`virt`), with the clause it satisfies.
#[derive(Clone, Copy, Debug)]
struct Lit {
    clause: u32,
    virt: bool,
    id: u32,
}

/// The classes of A at a node and the scratch of the MaxSAT reasoning on them, for one
/// search (sized for its subproblem). The colouring of [`bnb`](super::bnb) fills the classes
/// at most k_min ([`MaxSat::reset`], [`MaxSat::add`]); refuted classes are appended.
pub(crate) struct MaxSat {
    w: usize,
    /// Clause bitsets, `w` words each: the classes at most k_min, then the refuted classes.
    pub clauses: Vec<u64>,
    nclauses: usize,
    /// The vertices of A, the clause of each of them, and the number of literals of each
    /// clause (outside a propagation: all of them). The colouring uses the sizes too: the
    /// neighbours of v in a class are its size minus its non-neighbours of v, and on dense
    /// graphs A \ N(v) is small.
    pub inclass: Vec<u64>,
    pub class_of: Vec<u32>,
    pub size: Vec<u32>,
    /// Relaxation variables of each clause, and the clauses of each relaxation variable.
    cvirt: Vec<Vec<u32>>,
    vclauses: Vec<Vec<u32>>,
    nvirt: usize,
    /// The clauses decremented by the current propagation, to restore them.
    decremented: Vec<u32>,
    /// Propagation state: the vertices of A still allowed, the literal that excluded each
    /// vertex, the literal that used each relaxation variable, each clause's state, the
    /// literals set (the tested vertex first) and the queue of unit clauses.
    alive: Vec<u64>,
    reason: Vec<u32>,
    vused: Vec<u32>,
    state: Vec<u8>,
    lits: Vec<Lit>,
    units: Vec<u32>,
    /// Conflict analysis: the literals a conflict needs, and the clauses of the
    /// inconsistent set being collected for the tested class.
    needed: Vec<bool>,
    involved: Vec<bool>,
    involved_list: Vec<u32>,
}

impl MaxSat {
    pub fn new(n: usize, w: usize) -> MaxSat {
        MaxSat {
            w,
            clauses: Vec::new(),
            nclauses: 0,
            inclass: vec![0; w],
            class_of: vec![NONE; n],
            cvirt: Vec::new(),
            vclauses: Vec::new(),
            nvirt: 0,
            size: Vec::new(),
            decremented: Vec::new(),
            alive: vec![0; w],
            reason: vec![0; n],
            vused: Vec::new(),
            state: Vec::new(),
            lits: Vec::new(),
            units: Vec::new(),
            needed: Vec::new(),
            involved: Vec::new(),
            involved_list: Vec::new(),
        }
    }

    /// Empties A for a node with `kmin` classes at most k_min (the caller clears each
    /// class's words when it opens it).
    pub fn reset(&mut self, kmin: usize) {
        if self.clauses.len() < kmin * self.w {
            self.clauses.resize(kmin * self.w, 0);
        }
        self.size.clear();
        self.size.resize(kmin, 0);
        self.inclass.fill(0);
    }

    /// Puts `v` into class `c` of A.
    #[inline]
    pub fn add(&mut self, c: usize, v: usize) {
        self.clauses[c * self.w + (v >> 6)] |= 1u64 << (v & 63);
        self.inclass[v >> 6] |= 1u64 << (v & 63);
        self.class_of[v] = c as u32;
        self.size[c] += 1;
    }

    /// Shrinks the branching set of a node whose `kmin` classes of A are filled;
    /// `order[..listed]` are the branching vertices in increasing colour with
    /// their colours in `colour`. Refuted classes are removed from the front of the list
    /// and the later colours renumbered. Returns (vertices still listed, classes refuted).
    pub fn prune(
        &mut self,
        g: &BitGraph,
        kmin: usize,
        order: &mut [u32],
        colour: &mut [u32],
        listed: usize,
    ) -> (usize, usize) {
        let w = self.w;
        self.load(kmin);
        let mut i = 0;
        let mut refuted = 0;
        while i < listed {
            let c = colour[i];
            let mut j = i;
            while j < listed && colour[j] == c {
                j += 1;
            }
            if !self.refute(g, &order[i..j]) {
                break;
            }
            // C joins A as a clause relaxed, like every clause of its inconsistent set, by
            // one fresh variable.
            let nc = self.nclauses;
            self.nclauses += 1;
            if self.clauses.len() < self.nclauses * w {
                self.clauses.resize(self.nclauses * w, 0);
            }
            if self.cvirt.len() < self.nclauses {
                self.cvirt.resize_with(self.nclauses, Vec::new);
            }
            self.clauses[nc * w..(nc + 1) * w].fill(0);
            for &x in &order[i..j] {
                let x = x as usize;
                self.clauses[nc * w + (x >> 6)] |= 1u64 << (x & 63);
                self.inclass[x >> 6] |= 1u64 << (x & 63);
                self.class_of[x] = nc as u32;
            }
            let y = self.nvirt;
            self.nvirt += 1;
            if self.vclauses.len() < self.nvirt {
                self.vclauses.resize_with(self.nvirt, Vec::new);
            }
            self.vclauses[y].clear();
            self.cvirt[nc].clear();
            self.cvirt[nc].push(y as u32);
            self.vclauses[y].push(nc as u32);
            self.size.push((j - i) as u32 + 1);
            for t in 0..self.involved_list.len() {
                let c = self.involved_list[t];
                self.cvirt[c as usize].push(y as u32);
                self.vclauses[y].push(c);
                self.size[c as usize] += 1;
            }
            refuted += 1;
            i = j;
        }
        if i > 0 {
            order.copy_within(i..listed, 0);
            colour.copy_within(i..listed, 0);
            for c in &mut colour[..listed - i] {
                *c -= refuted as u32;
            }
        }
        (listed - i, refuted)
    }

    /// Makes the `kmin` classes of A the clauses, without relaxations.
    fn load(&mut self, kmin: usize) {
        self.nclauses = kmin;
        self.nvirt = 0;
        if self.cvirt.len() < kmin {
            self.cvirt.resize_with(kmin, Vec::new);
        }
        for c in 0..kmin {
            self.cvirt[c].clear();
        }
    }

    /// Whether every vertex of `class` fails; if so, `involved_list` holds the clauses of
    /// the inconsistent set (without `class` itself).
    fn refute(&mut self, g: &BitGraph, class: &[u32]) -> bool {
        self.involved.clear();
        self.involved.resize(self.nclauses, false);
        self.involved_list.clear();
        for &x in class {
            match self.propagate(g, x as usize) {
                Some(e) => self.analyse(g, x as usize, e),
                None => return false,
            }
        }
        true
    }

    /// The literal of clause `c` still available (its size is 1).
    fn last_literal(&self, c: usize) -> Lit {
        let w = self.w;
        for (j, (&a, &b)) in self.clauses[c * w..(c + 1) * w]
            .iter()
            .zip(&self.alive)
            .enumerate()
        {
            if a & b != 0 {
                return Lit {
                    clause: c as u32,
                    virt: false,
                    id: (j * 64 + (a & b).trailing_zeros() as usize) as u32,
                };
            }
        }
        let y = self.cvirt[c]
            .iter()
            .copied()
            .find(|&y| self.vused[y as usize] == NONE)
            .unwrap_or(NONE);
        Lit {
            clause: c as u32,
            virt: true,
            id: y,
        }
    }

    /// Falsifies one literal of clause `c`; returns `Some(c)` if it became empty, and queues
    /// it if it became unit.
    #[inline]
    fn falsify(&mut self, c: usize) -> Option<usize> {
        self.size[c] -= 1;
        self.decremented.push(c as u32);
        if self.state[c] == FREE {
            if self.size[c] == 0 {
                return Some(c);
            }
            if self.size[c] == 1 {
                self.state[c] = QUEUED;
                self.units.push(c as u32);
            }
        }
        None
    }

    /// Sets `x` true, unit-propagates the clauses and restores their sizes; returns the
    /// clause that became empty. Clause sizes are maintained by decrements, so a literal
    /// costs a pass over the words of its row plus one step per literal it falsifies.
    fn propagate(&mut self, g: &BitGraph, x: usize) -> Option<usize> {
        let conflict = self.run_propagation(g, x);
        for i in 0..self.decremented.len() {
            self.size[self.decremented[i] as usize] += 1;
        }
        self.decremented.clear();
        conflict
    }

    fn run_propagation(&mut self, g: &BitGraph, x: usize) -> Option<usize> {
        let w = self.w;
        self.vused.clear();
        self.vused.resize(self.nvirt, NONE);
        self.state.clear();
        self.state.resize(self.nclauses, FREE);
        self.lits.clear();
        self.lits.push(Lit {
            clause: NONE,
            virt: false,
            id: x as u32,
        });
        self.units.clear();
        for c in 0..self.nclauses {
            if self.size[c] == 1 {
                self.state[c] = QUEUED;
                self.units.push(c as u32);
            }
        }
        self.alive.copy_from_slice(&self.inclass);
        let mut head = 0;
        let mut lit_index = 0u32;
        let mut real = x;
        loop {
            // falsify the non-neighbours of the real literal just set
            let row = g.row(real);
            for j in 0..w {
                let mut removed = self.alive[j] & !row[j];
                self.alive[j] &= row[j];
                while removed != 0 {
                    let y = j * 64 + removed.trailing_zeros() as usize;
                    removed &= removed - 1;
                    self.reason[y] = lit_index;
                    if let Some(e) = self.falsify(self.class_of[y] as usize) {
                        return Some(e);
                    }
                }
            }
            // next real unit, propagating relaxation variables on the way
            loop {
                if head == self.units.len() {
                    return None;
                }
                let c = self.units[head] as usize;
                head += 1;
                if self.size[c] == 0 {
                    return Some(c); // its last literal was falsified meanwhile
                }
                let lit = self.last_literal(c);
                self.state[c] = SATISFIED;
                lit_index = self.lits.len() as u32;
                self.lits.push(lit);
                if !lit.virt {
                    real = lit.id as usize;
                    break;
                }
                let y = lit.id as usize;
                self.vused[y] = lit_index;
                for k in 0..self.vclauses[y].len() {
                    let c2 = self.vclauses[y][k] as usize;
                    if c2 != c {
                        if let Some(e) = self.falsify(c2) {
                            return Some(e);
                        }
                    }
                }
            }
        }
    }

    /// Implication analysis of the conflict at clause `e` after setting `x`: marks the
    /// clauses it depends on as involved. Every falsified literal of an empty or unit clause
    /// was falsified first by `x` (a non-neighbour of it) or by the literal in `reason` /
    /// `vused`; those literals are needed, and so are, in turn, the falsified literals of
    /// their clauses. Reasons precede the literals they explain, so one backward pass does.
    fn analyse(&mut self, g: &BitGraph, x: usize, e: usize) {
        let t = self.lits.len();
        self.needed.clear();
        self.needed.resize(t, false);
        let row_x = g.row(x);
        self.explain(e, None, row_x);
        self.involve(e);
        for i in (1..t).rev() {
            if self.needed[i] {
                let lit = self.lits[i];
                self.explain(lit.clause as usize, Some(lit), row_x);
                self.involve(lit.clause as usize);
            }
        }
    }

    fn involve(&mut self, c: usize) {
        if !self.involved[c] {
            self.involved[c] = true;
            self.involved_list.push(c as u32);
        }
    }

    /// Marks the literals that falsified the literals of clause `c` other than `skip`.
    fn explain(&mut self, c: usize, skip: Option<Lit>, row_x: &[u64]) {
        let w = self.w;
        let skip_real = skip
            .filter(|l| !l.virt)
            .map_or(usize::MAX, |l| l.id as usize);
        let skip_virt = skip.filter(|l| l.virt).map_or(NONE, |l| l.id);
        for j in 0..w {
            let mut bits = self.clauses[c * w + j];
            while bits != 0 {
                let y = j * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                if y == skip_real {
                    continue;
                }
                let by = if row_x[j] >> (y & 63) & 1 == 0 {
                    0
                } else {
                    self.reason[y] as usize
                };
                self.needed[by] = true;
            }
        }
        for k in 0..self.cvirt[c].len() {
            let y = self.cvirt[c][k];
            if y != skip_virt {
                debug_assert!(self.vused[y as usize] != NONE);
                self.needed[self.vused[y as usize] as usize] = true;
            }
        }
    }
}
