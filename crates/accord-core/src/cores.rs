//! k-core numbers and the degeneracy (smallest-last) order, after Batagelj & Zaversnik (2003).

use crate::clique::Control;
use crate::graph::Graph;

/// Core decomposition of a graph.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cores {
    /// `core[v]`: the largest k such that v belongs to the k-core.
    pub core: Vec<u32>,
    /// Vertices in the order they were peeled (smallest-last order, non-decreasing core
    /// number). Every vertex has at most `degeneracy` neighbours *later* in this order.
    pub order: Vec<u32>,
    /// `position[v]`: index of `v` in `order`.
    pub position: Vec<u32>,
    /// The degeneracy: the largest core number (0 for an empty graph).
    pub degeneracy: u32,
    /// Size of the complete remainder found while peeling: when the peeling reaches a point
    /// where every remaining vertex has degree `remaining - 1`, those vertices form a clique.
    /// `clique_tail` is the length of the longest such suffix of `order` (at least 1 for a
    /// non-empty graph).
    pub clique_tail: usize,
}

/// Computes core numbers and a degeneracy order in O(n + m) (bucket peeling).
///
/// # Example
/// ```
/// use accord_core::{graph::Graph, cores::core_decomposition};
/// // a triangle with a pendant vertex
/// let g = Graph::from_edges(4, [(0, 1), (1, 2), (2, 0), (2, 3)]).unwrap();
/// let c = core_decomposition(&g);
/// assert_eq!(c.core, vec![2, 2, 2, 1]);
/// assert_eq!(c.degeneracy, 2);
/// assert_eq!(c.order[0], 3);
/// assert_eq!(c.clique_tail, 3);
/// ```
pub fn core_decomposition(g: &Graph) -> Cores {
    core_decomposition_until(g, &Control::unlimited()).expect("an unlimited control never stops")
}

/// [`core_decomposition`] that gives up (`None`) once `control` says stop; the clock is read
/// every few thousand peeled vertices, so on a graph of millions of edges the answer to a
/// time limit or an interrupt comes within milliseconds.
pub fn core_decomposition_until(g: &Graph, control: &Control) -> Option<Cores> {
    let n = g.n();
    if n == 0 {
        return Some(Cores {
            core: vec![],
            order: vec![],
            position: vec![],
            degeneracy: 0,
            clique_tail: 0,
        });
    }
    let mut deg: Vec<u32> = (0..n).map(|v| g.degree(v as u32) as u32).collect();
    let md = *deg.iter().max().unwrap() as usize;
    // bin[d] = start of the block of vertices with current degree d in `vert`.
    let mut bin = vec![0u32; md + 2];
    for &d in &deg {
        bin[d as usize + 1] += 1;
    }
    for d in 0..=md {
        bin[d + 1] += bin[d];
    }
    let mut pos = vec![0u32; n];
    let mut vert = vec![0u32; n];
    {
        let mut next = bin.clone();
        for v in 0..n {
            let d = deg[v] as usize;
            pos[v] = next[d];
            vert[next[d] as usize] = v as u32;
            next[d] += 1;
        }
    }
    let mut clique_tail = 1usize;
    let mut tail_found = false;
    // The remainder is complete iff its edge count is r(r-1)/2; `deg` is clamped at the
    // current core level (BZ do not decrement equal-degree neighbours), so the remaining
    // edge count is tracked on its own.
    let mut alive = vec![true; n];
    let mut remaining_edges = g.m();
    for i in 0..n {
        if i % 4096 == 4095 && control.should_stop() {
            return None;
        }
        let v = vert[i] as usize;
        let remaining = n - i;
        if !tail_found && 2 * remaining_edges == remaining * (remaining - 1) {
            clique_tail = remaining;
            tail_found = true;
        }
        alive[v] = false;
        for &w in g.neighbors(v as u32) {
            let w = w as usize;
            if alive[w] {
                remaining_edges -= 1;
            }
            if deg[w] > deg[v] {
                let dw = deg[w] as usize;
                let pw = pos[w];
                let start = bin[dw];
                let u = vert[start as usize] as usize;
                if u != w {
                    vert[pw as usize] = u as u32;
                    pos[u] = pw;
                    vert[start as usize] = w as u32;
                    pos[w] = start;
                }
                bin[dw] += 1;
                deg[w] -= 1;
            }
        }
    }
    let degeneracy = *deg.iter().max().unwrap();
    Some(Cores {
        core: deg,
        order: vert,
        position: pos,
        degeneracy,
        clique_tail,
    })
}

/// Core numbers only; see [`core_decomposition`].
pub fn core_numbers(g: &Graph) -> Vec<u32> {
    core_decomposition(g).core
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: repeatedly delete a vertex of minimum degree, recording the running max.
    fn naive_cores(g: &Graph) -> Vec<u32> {
        let n = g.n();
        let mut alive = vec![true; n];
        let mut deg: Vec<usize> = (0..n).map(|v| g.degree(v as u32)).collect();
        let mut core = vec![0u32; n];
        let mut k = 0usize;
        for _ in 0..n {
            let v = (0..n)
                .filter(|&v| alive[v])
                .min_by_key(|&v| deg[v])
                .unwrap();
            k = k.max(deg[v]);
            core[v] = k as u32;
            alive[v] = false;
            for &w in g.neighbors(v as u32) {
                if alive[w as usize] {
                    deg[w as usize] -= 1;
                }
            }
        }
        core
    }

    #[test]
    fn matches_naive_on_pseudo_random_graphs() {
        let mut state = 0x9e3779b97f4a7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for trial in 0..200 {
            let n = 1 + trial % 30;
            let p = (trial % 10) as u64;
            let mut edges = vec![];
            for u in 0..n as u32 {
                for v in u + 1..n as u32 {
                    if next() % 10 < p {
                        edges.push((u, v));
                    }
                }
            }
            let g = Graph::from_edges(n, edges).unwrap();
            let c = core_decomposition(&g);
            assert_eq!(c.core, naive_cores(&g));
            // later-neighbourhoods are bounded by the degeneracy
            for v in 0..n as u32 {
                let later = g
                    .neighbors(v)
                    .iter()
                    .filter(|&&w| c.position[w as usize] > c.position[v as usize])
                    .count();
                assert!(later as u32 <= c.degeneracy);
                assert_eq!(c.order[c.position[v as usize] as usize], v);
            }
            // the complete tail really is a clique
            let tail = &c.order[n - c.clique_tail..];
            for (i, &a) in tail.iter().enumerate() {
                for &b in &tail[i + 1..] {
                    assert!(g.has_edge(a, b));
                }
            }
        }
    }
}
