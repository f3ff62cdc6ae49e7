//! Cheap upper bounds on the clique number ω.

use super::Control;
use crate::graph::{BitGraph, Graph};

/// Number of colours used by greedy sequential colouring of the vertices in `order`.
///
/// Each vertex of `order`, in turn, gets the smallest colour not used by its already coloured
/// neighbours. Vertices of `g` not listed in `order` are ignored, so the result bounds the
/// clique number of the subgraph induced by `order` (a clique needs pairwise distinct colours):
/// with `order` a permutation of all vertices it is an upper bound on ω(g). Colouring in
/// reverse degeneracy order (smallest-last) uses at most `degeneracy + 1` colours.
///
/// # Arguments
/// - `g`: the graph;
/// - `order`: distinct vertices of `g`, the colouring order.
///
/// # Returns
/// The number of colours (0 for an empty `order`).
///
/// # Panics
/// If a vertex in `order` is out of range.
///
/// # Complexity
/// O(n + Σ deg(v) over `order`) time, O(n) memory.
///
/// # Example
/// ```
/// use accord_core::graph::Graph;
/// use accord_core::clique::bounds::coloring_bound;
/// // a 5-cycle needs 3 colours; ω = 2 <= 3
/// let g = Graph::from_edges(5, [(0, 1), (1, 2), (2, 3), (3, 4), (4, 0)]).unwrap();
/// assert_eq!(coloring_bound(&g, &[0, 1, 2, 3, 4]), 3);
/// assert_eq!(coloring_bound(&g, &[0, 1]), 2);
/// ```
pub fn coloring_bound(g: &Graph, order: &[u32]) -> usize {
    greedy_coloring(g, order).1
}

/// Greedy sequential colouring of the vertices in `order` (see [`coloring_bound`]): returns
/// the colour of every vertex (`1..=k` for listed vertices, 0 for the others) and `k`.
///
/// # Complexity
/// O(n + Σ deg(v) over `order`) time, O(n) memory.
pub fn greedy_coloring(g: &Graph, order: &[u32]) -> (Vec<u32>, usize) {
    greedy_coloring_until(g, order, &Control::unlimited())
        .expect("an unlimited control never stops")
}

/// [`greedy_coloring`] that gives up (`None`) once `control` says stop (checked every few
/// thousand vertices).
pub(crate) fn greedy_coloring_until(
    g: &Graph,
    order: &[u32],
    control: &Control,
) -> Option<(Vec<u32>, usize)> {
    const NONE: u32 = 0;
    let mut color = vec![NONE; g.n()];
    // used[c] == stamp + 1  <=>  colour c + 1 is taken by a neighbour of the current vertex
    let mut used: Vec<u32> = Vec::new();
    let mut ncolors = 0usize;
    for (stamp, &v) in order.iter().enumerate() {
        if stamp % 4096 == 4095 && control.should_stop() {
            return None;
        }
        let stamp = stamp as u32 + 1;
        for &w in g.neighbors(v) {
            let c = color[w as usize];
            if c != NONE {
                used[c as usize - 1] = stamp;
            }
        }
        // a vertex with k coloured neighbours finds a free colour among the first k + 1, so
        // the scan is bounded by its degree
        let c = (0..ncolors).find(|&c| used[c] != stamp).unwrap_or(ncolors);
        if c == ncolors {
            ncolors += 1;
            used.push(0);
        }
        color[v as usize] = c as u32 + 1;
    }
    Some((color, ncolors))
}

/// Iterated greedy colouring (Culberson & Luo, "Exploring the k-colorable landscape with
/// iterated greedy", DIMACS Series 26, 1996) of a bitset graph: `colour[v]` in `1..=k` is a
/// proper colouring on entry and a proper colouring with at most as many colours on return.
/// Each round re-colours greedily, class after class, in reversed class order or by
/// decreasing class size (alternately); a vertex goes into the first class without a
/// neighbour of it. Keeping each old class together means no round needs more colours than
/// the one before. Stops after `rounds` rounds, after `STALL` rounds without fewer colours,
/// at `target` colours or when `control` says stop. Returns the number of colours.
///
/// On graphs built with a planted colouring (the `gen` family of DIMACS, whose χ equals ω)
/// this reaches ω where one greedy pass is far above it.
///
/// # Complexity
/// O(n · k · w) per round for n vertices, k colours and w = n/64 words; O(k · w) memory.
pub(crate) fn iterated_greedy_colouring(
    bg: &BitGraph,
    colour: &mut [u32],
    rounds: usize,
    target: usize,
    control: &Control,
) -> usize {
    const STALL: usize = 10;
    let n = bg.n();
    let w = bg.words();
    let mut k = colour.iter().copied().max().unwrap_or(0) as usize;
    let mut classes: Vec<Vec<u32>> = vec![Vec::new(); k];
    for v in 0..n {
        classes[colour[v] as usize - 1].push(v as u32);
    }
    let mut bits: Vec<u64> = Vec::new();
    let mut stall = 0;
    for round in 0..rounds {
        if k <= target || stall >= STALL || control.should_stop() {
            break;
        }
        if round % 2 == 0 {
            classes.reverse();
        } else {
            classes.sort_by_key(|c| std::cmp::Reverse(c.len()));
        }
        bits.clear();
        let mut next: Vec<Vec<u32>> = Vec::with_capacity(k);
        for class in &classes {
            for &v in class {
                let row = bg.row(v as usize);
                let c = (0..next.len())
                    .find(|&c| {
                        bits[c * w..(c + 1) * w]
                            .iter()
                            .zip(row)
                            .all(|(a, b)| a & b == 0)
                    })
                    .unwrap_or(next.len());
                if c == next.len() {
                    next.push(Vec::new());
                    bits.resize(next.len() * w, 0);
                }
                bits[c * w + (v as usize >> 6)] |= 1u64 << (v & 63);
                next[c].push(v);
            }
        }
        if next.len() < k {
            stall = 0;
        } else {
            stall += 1;
        }
        k = next.len();
        classes = next;
    }
    for (c, class) in classes.iter().enumerate() {
        for &v in class {
            colour[v as usize] = c as u32 + 1;
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn complete_graph_needs_n_colours() {
        let mut e = vec![];
        for a in 0..6u32 {
            for b in a + 1..6 {
                e.push((a, b));
            }
        }
        let g = Graph::from_edges(6, e).unwrap();
        assert_eq!(coloring_bound(&g, &[5, 4, 3, 2, 1, 0]), 6);
        assert_eq!(coloring_bound(&Graph::empty(4).unwrap(), &[0, 1, 2, 3]), 1);
        assert_eq!(coloring_bound(&g, &[]), 0);
    }

    #[test]
    fn iterated_greedy_keeps_a_proper_colouring_and_never_adds_colours() {
        use crate::clique::SplitMix64;
        let mut rng = SplitMix64::new(4);
        for trial in 0..20 {
            let n = 30 + trial * 5;
            // a planted 6-colouring: edges only between different classes
            let mut bg = BitGraph::new(n);
            for u in 0..n {
                for v in u + 1..n {
                    if u % 6 != v % 6 && rng.next_f64() < 0.8 {
                        bg.add_edge(u, v);
                    }
                }
            }
            // start from one greedy pass in index order
            let mut colour = vec![0u32; n];
            for v in 0..n {
                let used: Vec<u32> = (0..v)
                    .filter(|&u| bg.has_edge(u, v))
                    .map(|u| colour[u])
                    .collect();
                colour[v] = (1..).find(|c| !used.contains(c)).unwrap();
            }
            let before = *colour.iter().max().unwrap() as usize;
            let k = iterated_greedy_colouring(&bg, &mut colour, 50, 0, &Control::unlimited());
            assert!(k <= before && k >= 1);
            assert_eq!(*colour.iter().max().unwrap() as usize, k);
            for u in 0..n {
                for v in u + 1..n {
                    assert!(
                        !bg.has_edge(u, v) || colour[u] != colour[v],
                        "trial {trial}"
                    );
                }
            }
        }
    }
}
