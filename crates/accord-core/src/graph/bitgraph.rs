//! Bitset rows for dense subproblems: `P ∩ N(v)` is a word-wise AND, sizes are popcounts.

use super::Graph;

/// A fixed-capacity set of small integers stored as `u64` words.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct BitSet {
    words: Vec<u64>,
}

impl BitSet {
    /// An empty set able to hold `0..capacity`.
    pub fn new(capacity: usize) -> BitSet {
        BitSet {
            words: vec![0; capacity.div_ceil(64)],
        }
    }

    /// The set `0..len` with capacity `capacity >= len`.
    pub fn full(capacity: usize, len: usize) -> BitSet {
        let mut s = BitSet::new(capacity);
        for i in 0..len / 64 {
            s.words[i] = u64::MAX;
        }
        if len % 64 != 0 {
            s.words[len / 64] = (1u64 << (len % 64)) - 1;
        }
        s
    }

    /// The words, lowest element first.
    #[inline]
    pub fn words(&self) -> &[u64] {
        &self.words
    }

    /// Mutable words.
    #[inline]
    pub fn words_mut(&mut self) -> &mut [u64] {
        &mut self.words
    }

    /// Inserts `i`.
    #[inline]
    pub fn insert(&mut self, i: usize) {
        self.words[i >> 6] |= 1u64 << (i & 63);
    }

    /// Removes `i`.
    #[inline]
    pub fn remove(&mut self, i: usize) {
        self.words[i >> 6] &= !(1u64 << (i & 63));
    }

    /// Whether `i` is in the set.
    #[inline]
    pub fn contains(&self, i: usize) -> bool {
        self.words[i >> 6] >> (i & 63) & 1 == 1
    }

    /// Number of elements.
    #[inline]
    pub fn count(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Whether the set is empty.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.words.iter().all(|&w| w == 0)
    }

    /// Removes every element.
    #[inline]
    pub fn clear(&mut self) {
        self.words.iter_mut().for_each(|w| *w = 0);
    }

    /// Smallest element, if any.
    #[inline]
    pub fn first(&self) -> Option<usize> {
        self.words
            .iter()
            .enumerate()
            .find(|(_, &w)| w != 0)
            .map(|(i, &w)| i * 64 + w.trailing_zeros() as usize)
    }

    /// `self = self ∩ other`.
    #[inline]
    pub fn intersect_with(&mut self, other: &[u64]) {
        for (a, &b) in self.words.iter_mut().zip(other) {
            *a &= b;
        }
    }

    /// `self = self \ other`.
    #[inline]
    pub fn difference_with(&mut self, other: &[u64]) {
        for (a, &b) in self.words.iter_mut().zip(other) {
            *a &= !b;
        }
    }

    /// `|self ∩ other|`.
    #[inline]
    pub fn intersection_count(&self, other: &[u64]) -> usize {
        self.words
            .iter()
            .zip(other)
            .map(|(&a, &b)| (a & b).count_ones() as usize)
            .sum()
    }

    /// Iterates over the elements in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.words.iter().enumerate().flat_map(|(i, &w)| {
            let mut w = w;
            std::iter::from_fn(move || {
                if w == 0 {
                    None
                } else {
                    let b = w.trailing_zeros() as usize;
                    w &= w - 1;
                    Some(i * 64 + b)
                }
            })
        })
    }
}

/// An undirected graph on `0..n` stored as one bitset row per vertex.
///
/// Memory is `n * ceil(n / 64)` words, so it is meant for subproblems of a few thousand
/// vertices (the later-neighbourhoods of a degeneracy order), not for whole sparse graphs.
#[derive(Clone, Debug)]
pub struct BitGraph {
    n: usize,
    words: usize,
    rows: Vec<u64>,
}

impl BitGraph {
    /// An edgeless graph on `n` vertices.
    pub fn new(n: usize) -> BitGraph {
        let words = n.div_ceil(64).max(1);
        BitGraph {
            n,
            words,
            rows: vec![0; n * words],
        }
    }

    /// The bitset form of the subgraph of `g` induced by `vertices` (`vertices[i]` becomes `i`).
    /// `label` must map every vertex of `g` to `u32::MAX` and is restored before returning.
    pub fn induced(g: &Graph, vertices: &[u32], label: &mut [u32]) -> BitGraph {
        let mut bg = BitGraph::new(vertices.len());
        for (i, &v) in vertices.iter().enumerate() {
            label[v as usize] = i as u32;
        }
        for (i, &v) in vertices.iter().enumerate() {
            let base = i * bg.words;
            for &w in g.neighbors(v) {
                let j = label[w as usize];
                if j != u32::MAX {
                    bg.rows[base + (j as usize >> 6)] |= 1u64 << (j & 63);
                }
            }
        }
        for &v in vertices {
            label[v as usize] = u32::MAX;
        }
        bg
    }

    /// Builds from a [`Graph`] (all vertices).
    pub fn from_graph(g: &Graph) -> BitGraph {
        let all: Vec<u32> = (0..g.n() as u32).collect();
        let mut label = vec![u32::MAX; g.n()];
        BitGraph::induced(g, &all, &mut label)
    }

    /// Number of vertices.
    #[inline]
    pub fn n(&self) -> usize {
        self.n
    }

    /// Words per row.
    #[inline]
    pub fn words(&self) -> usize {
        self.words
    }

    /// Adds the edge `{u, v}` (`u != v`).
    pub fn add_edge(&mut self, u: usize, v: usize) {
        self.rows[u * self.words + (v >> 6)] |= 1u64 << (v & 63);
        self.rows[v * self.words + (u >> 6)] |= 1u64 << (u & 63);
    }

    /// The neighbourhood row of `v`.
    #[inline]
    pub fn row(&self, v: usize) -> &[u64] {
        &self.rows[v * self.words..(v + 1) * self.words]
    }

    /// Whether `{u, v}` is an edge.
    #[inline]
    pub fn has_edge(&self, u: usize, v: usize) -> bool {
        self.rows[u * self.words + (v >> 6)] >> (v & 63) & 1 == 1
    }

    /// Degree of `v`.
    pub fn degree(&self, v: usize) -> usize {
        self.row(v).iter().map(|w| w.count_ones() as usize).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bitset_ops() {
        let mut s = BitSet::full(130, 70);
        assert_eq!(s.count(), 70);
        s.remove(0);
        s.insert(129);
        assert_eq!(s.first(), Some(1));
        assert!(s.contains(129) && !s.contains(70));
        let v: Vec<_> = s.iter().collect();
        assert_eq!(v.len(), 70);
        assert_eq!(*v.last().unwrap(), 129);
        let mut t = BitSet::new(130);
        t.insert(5);
        t.insert(129);
        assert_eq!(s.intersection_count(t.words()), 2);
        s.difference_with(t.words());
        assert_eq!(s.count(), 68);
    }

    #[test]
    fn induced_bitgraph() {
        let g = Graph::from_edges(4, [(0, 1), (1, 2), (2, 3)]).unwrap();
        let mut label = vec![u32::MAX; 4];
        let b = BitGraph::induced(&g, &[2, 1, 3], &mut label);
        assert!(b.has_edge(0, 1) && b.has_edge(0, 2) && !b.has_edge(1, 2));
        assert!(label.iter().all(|&l| l == u32::MAX));
        assert_eq!(b.degree(0), 2);
    }
}
