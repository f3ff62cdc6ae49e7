//! `parra_bustos`: Alg. 3 ("PMC") of Parra Bustos, Chin, Neumann, Friedrich & Katzmann,
//! "A Practical Maximum Clique Algorithm for Matching with Pairwise Constraints" (2019),
//! exactly as written — MCQ plus the extra pruning step of their Theorem 1.
//!
//! Each node keeps its candidates S (in increasing colour), the set F of vertices already
//! expanded and removed (F' = F ∩ Γ(v) for a child, line 15) and picks
//! v_k ∈ S ∪ F maximising |S ∩ Γ(v_k)| (eq. 12); only the vertices of C = S \ Γ(v_k) are
//! expanded (line 11). The colour bound is a node cut on the largest colour left in S
//! (line 7), with colours renumbered to consecutive values after each removal (line 24).
//! Same initial order as `mcq` (decreasing degree), no core pruning, single-threaded, the
//! graph as an `n × n` bitset matrix.

use super::bounds::greedy_coloring;
use super::listbnb::{number_sort, Ordered};
use super::mcq::McqSettings;
use super::{CliqueError, Control, RawClique, SettingValue, SolverSettings};
use crate::graph::{BitGraph, Graph};

/// Settings of `parra_bustos` (the same memory bound as `mcq`).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct ParraBustosSettings {
    /// Largest bitset matrix (bytes); see [`McqSettings::max_bitset_bytes`].
    pub memory: McqSettings,
}

impl SolverSettings for ParraBustosSettings {
    fn fields(&self) -> Vec<(&'static str, SettingValue, &'static str)> {
        self.memory.fields()
    }
    fn set(&mut self, name: &str, value: SettingValue) -> Result<(), CliqueError> {
        self.memory.set(name, value).map_err(|e| match e {
            CliqueError::UnknownSetting { name, valid, .. } => CliqueError::UnknownSetting {
                solver: "parra_bustos",
                name,
                valid,
            },
            other => other,
        })
    }
    fn validate(&self) -> Result<(), CliqueError> {
        self.memory.validate()
    }
}

struct Pmc<'a> {
    bits: &'a BitGraph,
    control: &'a Control,
    current: Vec<u32>,
    best: Vec<u32>,
    classes: Vec<Vec<u32>>,
    nodes: u64,
    stopped: bool,
    /// While the root is being searched: the root's bound (largest colour left in S).
    root_bound: usize,
}

impl Pmc<'_> {
    fn expand(&mut self, mut s: Vec<u32>, mut f: Vec<u32>, mut removed: Vec<u32>, depth: usize) {
        self.nodes += 1;
        if self.nodes % 256 == 0 && self.control.should_stop() {
            self.stopped = true;
        }
        // Line 4, eq. (12): the pivot v_k ∈ S ∪ F with the most neighbours in S.
        let pivot = s
            .iter()
            .chain(removed.iter())
            .copied()
            .max_by_key(|&u| {
                s.iter()
                    .filter(|&&x| self.bits.has_edge(u as usize, x as usize))
                    .count()
            })
            .expect("S is non-empty at every node");
        let mut i = s.len();
        while i > 0 {
            if self.stopped {
                return;
            }
            // Line 7: node cut on the largest colour left in S (colours are consecutive and
            // sorted, so it is the last one).
            let max_colour = f.last().copied().unwrap_or(0) as usize;
            if depth == 0 {
                self.root_bound = max_colour;
            }
            if self.current.len() + max_colour <= self.best.len() {
                return;
            }
            let idx = i - 1;
            let v = s[idx];
            // Line 11: expand only C = S \ Γ(v_k).
            if !self.bits.has_edge(pivot as usize, v as usize) {
                self.current.push(v);
                let mut child: Vec<u32> = s
                    .iter()
                    .copied()
                    .filter(|&p| self.bits.has_edge(v as usize, p as usize))
                    .collect();
                if child.is_empty() {
                    if self.current.len() > self.best.len() {
                        self.best.clone_from(&self.current);
                    }
                } else {
                    let child_removed: Vec<u32> = removed
                        .iter()
                        .copied()
                        .filter(|&p| self.bits.has_edge(v as usize, p as usize))
                        .collect();
                    let mut child_f = Vec::with_capacity(child.len());
                    number_sort(self.bits, &mut child, &mut child_f, &mut self.classes);
                    self.expand(child, child_f, child_removed, depth + 1);
                }
                self.current.pop();
                // Lines 22-24: S ← S \ {v}, F ← F ∪ {v}, colours made consecutive again.
                s.remove(idx);
                f.remove(idx);
                removed.push(v);
                renumber(&mut f);
            }
            i -= 1;
        }
    }
}

/// Makes a sorted colour sequence consecutive from 1 (line 24 of Alg. 3).
fn renumber(f: &mut [u32]) {
    let mut last = 0u32;
    let mut next = 0u32;
    for c in f.iter_mut() {
        if *c != last {
            last = *c;
            next += 1;
        }
        *c = next;
    }
}

pub(crate) fn solve(
    g: &Graph,
    settings: &ParraBustosSettings,
    control: &Control,
) -> Result<RawClique, CliqueError> {
    let n = g.n();
    if n == 0 {
        return Ok(RawClique {
            optimal: true,
            ..Default::default()
        });
    }
    let ordered = Ordered::new(g, "parra_bustos", settings.memory.max_bitset_bytes)?;
    // Line 3: the same initial order as MCQ. The root needs a proper colouring (the node cut
    // of line 7 reads the largest colour left after arbitrary removals, which MCQ's initial
    // numbering min(i, Δ + 1) does not bound), so the root is coloured greedily in that order
    // (O(n + m) on the neighbour lists) and sorted by colour, as NUMBER-SORT does below it.
    let (colour, _) = greedy_coloring(g, &ordered.original);
    let mut s: Vec<u32> = (0..n as u32).collect();
    s.sort_by_key(|&i| colour[ordered.original[i as usize] as usize]);
    let f: Vec<u32> = s
        .iter()
        .map(|&i| colour[ordered.original[i as usize] as usize])
        .collect();
    let mut search = Pmc {
        bits: &ordered.bits,
        control,
        current: Vec::new(),
        best: Vec::new(),
        classes: Vec::new(),
        nodes: 0,
        stopped: false,
        root_bound: n,
    };
    search.expand(s, f, Vec::new(), 0);
    Ok(ordered.finish(
        &search.best,
        search.nodes,
        search.stopped,
        search.root_bound,
    ))
}

#[cfg(test)]
mod tests {
    use super::renumber;

    #[test]
    fn renumber_makes_colours_consecutive() {
        let mut f = vec![1, 1, 3, 4, 4, 7];
        renumber(&mut f);
        assert_eq!(f, vec![1, 1, 2, 3, 3, 4]);
    }
}
