//! Cheap upper bounds on the clique number ω.

use super::Control;
use crate::graph::Graph;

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
}
