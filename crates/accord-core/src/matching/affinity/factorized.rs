//! The factorised form of `K` (Zhou & De la Torre, "Factorized Graph Matching", TPAMI 2016):
//! the two graphs, a node affinity `Kp` and an edge affinity `Kq`, with `K` never formed.
use super::sparse::{adjacency, Arc};
use super::{check_dense, checked_dim, AffinityOp, SparseAffinity, MAX_DENSE, PAR_ROWS};
use crate::matching::error::{check_finite, check_len};
use crate::matching::MatchingError;
use rayon::prelude::*;

/// `K = diag(vec Kp) + (G₂ ⊗ G₁) diag(vec Kq) (H₂ ⊗ H₁)ᵀ` (symmetrised), kept as its factors:
/// the edge lists of both graphs (the node–edge incidences `G`, `H`), the node affinity `Kp`
/// (`n1 × n2`) and the dense edge affinity `Kq` (`m1 × m2`).
///
/// It is the same matrix as [`SparseAffinity::from_edges`] builds from the same arguments
/// (see there for the entries of undirected and directed graphs), in `O(n1n2 + m1m2)` memory
/// instead of `O(n1n2 + 4 m1m2)`, and it is the form FGM ([`crate::matching::fgm`]) needs.
/// Every other solver runs on it through [`AffinityOp::matvec`], which costs the same
/// `4 m1m2` multiply–adds as the sparse form.
#[derive(Clone, Debug, PartialEq)]
pub struct FactorizedAffinity {
    n1: usize,
    n2: usize,
    edges1: Vec<[i64; 2]>,
    edges2: Vec<[i64; 2]>,
    directed: bool,
    /// Column-major `n1 × n2` (`node[a·n1 + i]`), like `vec(X)`.
    node: Vec<f64>,
    /// Row-major `m1 × m2`.
    edge: Vec<f64>,
    off1: Vec<usize>,
    adj1: Vec<Arc>,
    off2: Vec<usize>,
    adj2: Vec<Arc>,
}

impl FactorizedAffinity {
    /// From the edge lists, an optional node affinity `node_aff` (`n1 × n2` row-major,
    /// `node_aff[i·n2 + a]`) and the edge affinity `edge_aff(e, f)` of edge `e` of G₁ and
    /// edge `f` of G₂, evaluated once into a dense `m1 × m2` matrix.
    ///
    /// # Errors
    /// As [`SparseAffinity::from_edges`] (bad edges, shapes, non-finite affinities, `n1n2`
    /// past `u32::MAX`), and [`MatchingError::TooLarge`] when `m1·m2` exceeds
    /// [`super::MAX_DENSE`].
    ///
    /// # Complexity
    /// `O(n1n2 + m1m2 + m log m)`.
    ///
    /// # Example
    /// ```
    /// use accord_core::matching::{AffinityOp, FactorizedAffinity, SparseAffinity};
    /// let (e1, e2) = ([[0, 1], [1, 2]], [[0, 2], [1, 2]]);
    /// let w = |e: usize, f: usize| 1.0 + (e + 2 * f) as f64;
    /// let f = FactorizedAffinity::from_edges(3, &e1, 3, &e2, None, w, false).unwrap();
    /// let s = SparseAffinity::from_edges(3, &e1, 3, &e2, None, w, false).unwrap();
    /// let x = [0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0];
    /// assert_eq!(f.quadratic(&x), s.quadratic(&x));
    /// ```
    pub fn from_edges<F>(
        n1: usize,
        edges1: &[[i64; 2]],
        n2: usize,
        edges2: &[[i64; 2]],
        node_aff: Option<&[f64]>,
        edge_aff: F,
        directed: bool,
    ) -> Result<Self, MatchingError>
    where
        F: Fn(usize, usize) -> f64 + Sync,
    {
        let dim = checked_dim(n1, n2)?;
        let mut node = vec![0.0; dim];
        if let Some(na) = node_aff {
            check_len("node_aff", na.len(), dim, || format!("({n1}, {n2})"))?;
            check_finite("node_aff", na)?;
            for i in 0..n1 {
                for a in 0..n2 {
                    node[a * n1 + i] = na[i * n2 + a];
                }
            }
        }
        let (off1, adj1) = adjacency(1, n1, edges1, directed)?;
        let (off2, adj2) = adjacency(2, n2, edges2, directed)?;
        let (m1, m2) = (edges1.len(), edges2.len());
        let size = m1 as u128 * m2 as u128;
        if size > MAX_DENSE as u128 {
            return Err(MatchingError::TooLarge {
                what: "edge affinity entries m1 m2",
                size,
                limit: MAX_DENSE as u128,
            });
        }
        let mut edge = vec![0.0; m1 * m2];
        for e in 0..m1 {
            for f in 0..m2 {
                let w = edge_aff(e, f);
                if !w.is_finite() {
                    return Err(MatchingError::NotFinite {
                        what: "edge_aff",
                        index: e * m2 + f,
                        value: w,
                    });
                }
                edge[e * m2 + f] = w;
            }
        }
        Ok(FactorizedAffinity {
            n1,
            n2,
            edges1: edges1.to_vec(),
            edges2: edges2.to_vec(),
            directed,
            node,
            edge,
            off1,
            adj1,
            off2,
            adj2,
        })
    }

    /// Whether the edges are directed.
    pub fn directed(&self) -> bool {
        self.directed
    }

    /// The edges of G₁ (`m1`) and of G₂ (`m2`), as given.
    pub fn edges(&self) -> (&[[i64; 2]], &[[i64; 2]]) {
        (&self.edges1, &self.edges2)
    }

    /// The node affinity, column-major `n1 × n2` (`node[a·n1 + i]`).
    pub fn node_affinity(&self) -> &[f64] {
        &self.node
    }

    /// The edge affinity, row-major `m1 × m2`.
    pub fn edge_affinity(&self) -> &[f64] {
        &self.edge
    }

    /// `K` in CSR form (the matrix of [`SparseAffinity::from_edges`]).
    pub fn to_sparse(&self) -> SparseAffinity {
        let (n1, n2) = (self.n1, self.n2);
        let mut node = vec![0.0; n1 * n2];
        for i in 0..n1 {
            for a in 0..n2 {
                node[i * n2 + a] = self.node[a * n1 + i];
            }
        }
        let m2 = self.edges2.len();
        SparseAffinity::from_edges(
            n1,
            &self.edges1,
            n2,
            &self.edges2,
            Some(&node),
            |e, f| self.edge[e * m2 + f],
            self.directed,
        )
        .expect("validated at construction")
    }

    /// `K` as a dense row-major array.
    ///
    /// # Errors
    /// [`MatchingError::TooLarge`] past [`super::MAX_DENSE`] entries.
    pub fn to_dense(&self) -> Result<Vec<f64>, MatchingError> {
        check_dense(self.dim())?;
        self.to_sparse().to_dense()
    }

    /// The same graphs with isolated dummy nodes up to `p1` and `p2` nodes (zero affinity).
    pub(crate) fn padded(&self, p1: usize, p2: usize) -> Result<Self, MatchingError> {
        let dim = checked_dim(p1, p2)?;
        let (n1, n2) = (self.n1, self.n2);
        let mut node = vec![0.0; dim];
        for a in 0..n2 {
            node[a * p1..a * p1 + n1].copy_from_slice(&self.node[a * n1..(a + 1) * n1]);
        }
        let extend = |off: &[usize], p: usize| {
            let mut o = off.to_vec();
            let last = *o.last().unwrap_or(&0);
            o.resize(p + 1, last);
            o
        };
        Ok(FactorizedAffinity {
            n1: p1,
            n2: p2,
            node,
            off1: extend(&self.off1, p1),
            off2: extend(&self.off2, p2),
            ..self.clone()
        })
    }
}

impl AffinityOp for FactorizedAffinity {
    fn n1(&self) -> usize {
        self.n1
    }
    fn n2(&self) -> usize {
        self.n2
    }
    fn matvec(&self, x: &[f64], y: &mut [f64]) {
        let (n1, m2) = (self.n1, self.edges2.len());
        // y[(i,a)] = Kp[i,a] x[(i,a)] + Σ over arcs (i→j, e) of G₁ and (a→b, f) of G₂ with
        // the same orientation (any, when undirected) of Kq[e, f] x[(j,b)]
        let row = |r: usize| -> f64 {
            let (a, i) = (r / n1, r % n1);
            let mut s = self.node[r] * x[r];
            let arcs1 = &self.adj1[self.off1[i]..self.off1[i + 1]];
            for &(b, f, out2) in &self.adj2[self.off2[a]..self.off2[a + 1]] {
                let col = b as usize * n1;
                for &(j, e, out1) in arcs1 {
                    if self.directed && out1 != out2 {
                        continue;
                    }
                    s += self.edge[e as usize * m2 + f as usize] * x[col + j as usize];
                }
            }
            s
        };
        if 4 * self.edges1.len() * m2 >= 1 << 18 {
            y.par_chunks_mut(PAR_ROWS)
                .enumerate()
                .for_each(|(c, chunk)| {
                    for (k, out) in chunk.iter_mut().enumerate() {
                        *out = row(c * PAR_ROWS + k);
                    }
                });
        } else {
            for (r, out) in y.iter_mut().enumerate() {
                *out = row(r);
            }
        }
    }
    fn entry(&self, r: usize, c: usize) -> f64 {
        // the terms of row r of `matvec` that multiply x[c]
        let (n1, m2) = (self.n1, self.edges2.len());
        let (a, i, b, j) = (r / n1, r % n1, c / n1, c % n1);
        let mut s = if r == c { self.node[r] } else { 0.0 };
        for &(b2, f, out2) in &self.adj2[self.off2[a]..self.off2[a + 1]] {
            if b2 as usize != b {
                continue;
            }
            for &(j1, e, out1) in &self.adj1[self.off1[i]..self.off1[i + 1]] {
                if j1 as usize == j && (!self.directed || out1 == out2) {
                    s += self.edge[e as usize * m2 + f as usize];
                }
            }
        }
        s
    }
}
