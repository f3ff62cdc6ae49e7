//! Undirected simple graphs.
//!
//! [`Graph`] is the compressed sparse row (CSR) form every algorithm reads: vertex ids are
//! `u32` in `0..n`, each neighbour list is sorted and free of duplicates and self-loops.
//! [`BitGraph`] holds dense subproblems as bitset rows.

pub mod bitgraph;
pub(crate) mod build;
pub mod io;

pub use bitgraph::{BitGraph, BitSet};
pub use io::{
    read_graph, read_graph_from_reader, read_graph_monitored, write_graph, write_graph_to_writer,
    GraphFormat, ReadError, ReadGraph, UnknownFormat, WriteError,
};

use thiserror::Error;

/// Errors raised while building a graph from in-memory data.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum GraphError {
    /// An edge names a vertex outside `0..n`.
    #[error("edge {index} ({u}, {v}) names a vertex outside 0..{n}")]
    VertexOutOfRange {
        /// Position of the edge in the input.
        index: usize,
        /// First endpoint.
        u: i64,
        /// Second endpoint.
        v: i64,
        /// Number of vertices.
        n: usize,
    },
    /// More vertices than `u32` ids can name.
    #[error("{n} vertices exceed the limit of {max} (vertex ids are u32)")]
    TooManyVertices {
        /// Requested vertex count.
        n: usize,
        /// Largest supported vertex count.
        max: usize,
    },
    /// A dense adjacency matrix is not square or has the wrong length.
    #[error("adjacency matrix has {len} entries, expected {n} x {n}")]
    NotSquare {
        /// Number of entries given.
        len: usize,
        /// Side length expected.
        n: usize,
    },
    /// An array of the graph cannot be allocated (the allocator refused): a graph this large
    /// does not fit in memory.
    #[error("not enough memory for {what} ({bytes} bytes)")]
    TooLarge {
        /// Which array.
        what: &'static str,
        /// Bytes requested.
        bytes: u128,
    },
    /// A vertex list handed to [`Graph::induced_subgraph`] is invalid.
    #[error("vertex {v} is out of range or repeated in the vertex list (n = {n})")]
    BadVertexList {
        /// The offending vertex.
        v: u32,
        /// Number of vertices of the graph.
        n: usize,
    },
}

/// Largest number of vertices a [`Graph`] can hold (ids are `u32`; `u32::MAX` is reserved).
pub const MAX_VERTICES: usize = u32::MAX as usize;

/// An undirected simple graph in CSR form with sorted `u32` neighbour lists.
///
/// # Example
/// ```
/// use accord_core::graph::Graph;
/// let g = Graph::from_edges(4, [(0, 1), (1, 2), (2, 0), (2, 2), (1, 0)]).unwrap();
/// assert_eq!(g.n(), 4);
/// assert_eq!(g.m(), 3); // the self-loop is dropped, the duplicate merged
/// assert_eq!(g.neighbors(2), &[0, 1]);
/// assert!(g.has_edge(0, 2) && !g.has_edge(0, 3));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Graph {
    offsets: Vec<usize>,
    adj: Vec<u32>,
}

impl Graph {
    /// The graph with `n` vertices and no edges.
    ///
    /// # Errors
    /// [`GraphError::TooManyVertices`] if `n` exceeds [`MAX_VERTICES`];
    /// [`GraphError::TooLarge`] if the `n + 1` offsets cannot be allocated.
    pub fn empty(n: usize) -> Result<Graph, GraphError> {
        check_n(n)?;
        Ok(Graph {
            offsets: build::try_zeroed(n + 1, "the vertex offsets")?,
            adj: Vec::new(),
        })
    }

    /// Builds a graph from an edge list over vertices `0..n`.
    ///
    /// Either direction is accepted, self-loops are dropped and duplicates merged.
    ///
    /// # Errors
    /// [`GraphError::VertexOutOfRange`] if an endpoint is `>= n`;
    /// [`GraphError::TooManyVertices`] if `n` exceeds [`MAX_VERTICES`];
    /// [`GraphError::TooLarge`] if the arrays cannot be allocated (e.g. `n` in the billions):
    /// an error, never an abort.
    ///
    /// # Complexity
    /// O(n + m) time and memory (a counting sort of the endpoints) when the edges come sorted
    /// by `(u, v)` with `u < v`; otherwise each row that is out of order is sorted, O(d log d).
    pub fn from_edges<I>(n: usize, edges: I) -> Result<Graph, GraphError>
    where
        I: IntoIterator<Item = (u32, u32)>,
        I::IntoIter: Clone,
    {
        check_n(n)?;
        let edges = edges.into_iter();
        for (index, (u, v)) in edges.clone().enumerate() {
            if u as usize >= n || v as usize >= n {
                return Err(GraphError::VertexOutOfRange {
                    index,
                    u: u as i64,
                    v: v as i64,
                    n,
                });
            }
        }
        build::csr(n, &build::IterSource(edges))
    }

    /// Builds a graph from a row-major dense `n x n` 0/1 matrix; entry `(i, j)` or `(j, i)`
    /// set means an edge. The diagonal is ignored.
    ///
    /// # Errors
    /// [`GraphError::NotSquare`] if `adjacency.len() != n * n`.
    pub fn from_dense(n: usize, adjacency: &[bool]) -> Result<Graph, GraphError> {
        check_n(n)?;
        if n.checked_mul(n) != Some(adjacency.len()) {
            return Err(GraphError::NotSquare {
                len: adjacency.len(),
                n,
            });
        }
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0);
        let mut adj = Vec::new();
        for i in 0..n {
            for j in 0..n {
                if i != j && (adjacency[i * n + j] || adjacency[j * n + i]) {
                    adj.push(j as u32);
                }
            }
            offsets.push(adj.len());
        }
        Ok(Graph { offsets, adj })
    }

    /// Number of vertices.
    #[inline]
    pub fn n(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Number of (undirected) edges.
    #[inline]
    pub fn m(&self) -> usize {
        self.adj.len() / 2
    }

    /// Sorted neighbours of `v`.
    #[inline]
    pub fn neighbors(&self, v: u32) -> &[u32] {
        &self.adj[self.offsets[v as usize]..self.offsets[v as usize + 1]]
    }

    /// Degree of `v`.
    #[inline]
    pub fn degree(&self, v: u32) -> usize {
        self.offsets[v as usize + 1] - self.offsets[v as usize]
    }

    /// Largest degree (0 for a graph without vertices).
    pub fn max_degree(&self) -> usize {
        (0..self.n())
            .map(|v| self.degree(v as u32))
            .max()
            .unwrap_or(0)
    }

    /// Edge density `2m / (n (n - 1))` (0 when `n < 2`).
    pub fn density(&self) -> f64 {
        let n = self.n() as f64;
        if n < 2.0 {
            0.0
        } else {
            2.0 * self.m() as f64 / (n * (n - 1.0))
        }
    }

    /// Whether `{u, v}` is an edge (binary search in the shorter list). O(log d).
    pub fn has_edge(&self, u: u32, v: u32) -> bool {
        let (a, b) = if self.degree(u) <= self.degree(v) {
            (u, v)
        } else {
            (v, u)
        };
        self.neighbors(a).binary_search(&b).is_ok()
    }

    /// Iterates over every edge once as `(u, v)` with `u < v`, in increasing order.
    pub fn edges(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        (0..self.n() as u32).flat_map(move |u| {
            self.neighbors(u)
                .iter()
                .copied()
                .filter(move |&v| v > u)
                .map(move |v| (u, v))
        })
    }

    /// The CSR arrays `(offsets, neighbours)`: row `v` is `neighbours[offsets[v]..offsets[v+1]]`.
    pub fn csr(&self) -> (&[usize], &[u32]) {
        (&self.offsets, &self.adj)
    }

    /// The subgraph induced by `vertices` (distinct, in range), relabelled so that
    /// `vertices[i]` becomes vertex `i`.
    ///
    /// # Errors
    /// [`GraphError::BadVertexList`] if a vertex is out of range or repeated.
    ///
    /// # Complexity
    /// O(n + sum of the degrees of `vertices`).
    pub fn induced_subgraph(&self, vertices: &[u32]) -> Result<Graph, GraphError> {
        let mut label = vec![u32::MAX; self.n()];
        for (i, &v) in vertices.iter().enumerate() {
            if v as usize >= self.n() || label[v as usize] != u32::MAX {
                return Err(GraphError::BadVertexList { v, n: self.n() });
            }
            label[v as usize] = i as u32;
        }
        let mut offsets = Vec::with_capacity(vertices.len() + 1);
        offsets.push(0);
        let mut adj = Vec::new();
        for &v in vertices {
            let start = adj.len();
            adj.extend(
                self.neighbors(v)
                    .iter()
                    .map(|&w| label[w as usize])
                    .filter(|&l| l != u32::MAX),
            );
            adj[start..].sort_unstable();
            offsets.push(adj.len());
        }
        Ok(Graph { offsets, adj })
    }

    /// The complement graph (for small graphs and tests). O(n²).
    pub fn complement(&self) -> Graph {
        let n = self.n();
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0);
        let mut adj = Vec::new();
        for u in 0..n as u32 {
            let nb = self.neighbors(u);
            let mut k = 0;
            for v in 0..n as u32 {
                while k < nb.len() && nb[k] < v {
                    k += 1;
                }
                if v != u && !(k < nb.len() && nb[k] == v) {
                    adj.push(v);
                }
            }
            offsets.push(adj.len());
        }
        Graph { offsets, adj }
    }

    /// Sparse matrix-vector product `y = A x` with the 0/1 adjacency matrix.
    ///
    /// # Panics
    /// If `x` or `y` does not have length `n` (a programming error, not an input error).
    pub fn adj_mul(&self, x: &[f64], y: &mut [f64]) {
        assert_eq!(x.len(), self.n());
        assert_eq!(y.len(), self.n());
        for (v, out) in y.iter_mut().enumerate() {
            let row = &self.adj[self.offsets[v]..self.offsets[v + 1]];
            *out = row.iter().map(|&w| x[w as usize]).sum();
        }
    }

    /// Bytes held by the graph's arrays.
    pub fn memory_bytes(&self) -> usize {
        self.offsets.len() * std::mem::size_of::<usize>() + self.adj.len() * 4
    }
}

fn check_n(n: usize) -> Result<(), GraphError> {
    if n > MAX_VERTICES {
        Err(GraphError::TooManyVertices {
            n,
            max: MAX_VERTICES,
        })
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builds_sorted_deduplicated_rows() {
        let g = Graph::from_edges(5, [(3, 1), (1, 3), (0, 4), (4, 4), (1, 0)]).unwrap();
        assert_eq!(g.m(), 3);
        assert_eq!(g.neighbors(1), &[0, 3]);
        assert_eq!(g.neighbors(4), &[0]);
        assert_eq!(g.neighbors(2), &[] as &[u32]);
        assert_eq!(g.edges().collect::<Vec<_>>(), vec![(0, 1), (0, 4), (1, 3)]);
    }

    #[test]
    fn rejects_out_of_range() {
        let err = Graph::from_edges(3, [(0, 1), (2, 3)]).unwrap_err();
        assert!(matches!(err, GraphError::VertexOutOfRange { index: 1, .. }));
    }

    #[test]
    fn dense_and_complement_and_induced() {
        let a = [
            false, true, true, false, //
            false, false, true, false, //
            false, false, false, true, //
            false, false, false, false,
        ];
        let g = Graph::from_dense(4, &a).unwrap();
        assert_eq!(
            g.edges().collect::<Vec<_>>(),
            vec![(0, 1), (0, 2), (1, 2), (2, 3)]
        );
        let c = g.complement();
        assert_eq!(c.edges().collect::<Vec<_>>(), vec![(0, 3), (1, 3)]);
        let s = g.induced_subgraph(&[3, 2, 0]).unwrap();
        assert_eq!(s.edges().collect::<Vec<_>>(), vec![(0, 1), (1, 2)]);
        assert!(g.induced_subgraph(&[1, 1]).is_err());
        assert!(Graph::from_dense(3, &a).is_err());
    }

    #[test]
    fn adjacency_product() {
        let g = Graph::from_edges(3, [(0, 1), (1, 2)]).unwrap();
        let mut y = vec![0.0; 3];
        g.adj_mul(&[1.0, 2.0, 3.0], &mut y);
        assert_eq!(y, vec![2.0, 4.0, 2.0]);
    }
}
