//! Shared pieces of the list-based solvers (`mcq`, `parra_bustos`) of Parra Bustos, Chin,
//! Neumann, Friedrich & Katzmann, "A Practical Maximum Clique Algorithm for Matching with
//! Pairwise Constraints" (2019): the whole graph as a bitset matrix in the initial degree
//! order, and MCQ's NUMBER-SORT colouring.

use super::{CliqueError, RawClique, SolveStats};
use crate::graph::{BitGraph, Graph};

/// The graph relabelled so that vertex `i` is the `i`-th in decreasing degree (ties by id),
/// as a bitset matrix for O(1) adjacency tests (Alg. 2 line 3 of Parra Bustos et al. 2019).
pub(crate) struct Ordered {
    pub bits: BitGraph,
    /// `original[i]`: the vertex of the input graph that became `i`.
    pub original: Vec<u32>,
    /// Largest degree.
    pub max_degree: usize,
}

impl Ordered {
    pub fn new(g: &Graph, solver: &'static str, max_bytes: usize) -> Result<Ordered, CliqueError> {
        let n = g.n();
        let bytes = n.saturating_mul(n.div_ceil(64)).saturating_mul(8);
        if bytes > max_bytes {
            return Err(CliqueError::TooLarge {
                solver,
                n,
                bytes,
                limit: max_bytes,
            });
        }
        let mut original: Vec<u32> = (0..n as u32).collect();
        original.sort_by(|&a, &b| g.degree(b).cmp(&g.degree(a)).then(a.cmp(&b)));
        let mut label = vec![u32::MAX; n];
        let bits = BitGraph::induced(g, &original, &mut label);
        Ok(Ordered {
            bits,
            original,
            max_degree: g.max_degree(),
        })
    }
}

/// MCQ's NUMBER + SORT (Tomita & Seki 2003): greedy sequential colouring of `list` in its
/// order (each vertex gets the first class with no neighbour of it), then `list` is rewritten
/// in increasing colour with `colours` alongside. `classes` is scratch.
pub(crate) fn number_sort(
    bits: &BitGraph,
    list: &mut [u32],
    colours: &mut Vec<u32>,
    classes: &mut Vec<Vec<u32>>,
) {
    let mut used = 0usize;
    for &p in list.iter() {
        let mut k = 0;
        while k < used
            && classes[k]
                .iter()
                .any(|&q| bits.has_edge(p as usize, q as usize))
        {
            k += 1;
        }
        if k == used {
            if classes.len() == used {
                classes.push(Vec::new());
            }
            classes[used].clear();
            used += 1;
        }
        classes[k].push(p);
    }
    colours.clear();
    let mut at = 0;
    for (k, class) in classes.iter().take(used).enumerate() {
        for &p in class {
            list[at] = p;
            colours.push(k as u32 + 1);
            at += 1;
        }
    }
}

impl Ordered {
    /// The answer of a search on this relabelled graph: `best` mapped back to input ids,
    /// proven optimal unless `stopped`, when `open_bound` bounds what was left unexplored.
    pub fn finish(&self, best: &[u32], nodes: u64, stopped: bool, open_bound: usize) -> RawClique {
        let vertices: Vec<u32> = best.iter().map(|&i| self.original[i as usize]).collect();
        let upper_bound = if stopped {
            open_bound.max(vertices.len())
        } else {
            vertices.len()
        };
        RawClique {
            optimal: !stopped,
            upper_bound,
            vertices,
            stats: SolveStats {
                nodes,
                timed_out: stopped,
            },
        }
    }
}
