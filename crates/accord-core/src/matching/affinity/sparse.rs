//! The CSR form of `K` and the Lawler construction from node and edge affinities.
use super::{check_dense, checked_dim, AffinityOp, PAR_ROWS};
use crate::matching::error::{check_finite, check_len};
use crate::matching::MatchingError;
use rayon::prelude::*;

/// A sparse symmetric affinity matrix in compressed sparse rows (sorted, distinct columns).
#[derive(Clone, Debug, PartialEq)]
pub struct SparseAffinity {
    n1: usize,
    n2: usize,
    indptr: Vec<usize>,
    indices: Vec<u32>,
    values: Vec<f64>,
}

/// One end of an edge in an adjacency list: `(neighbour, edge index, outgoing?)`.
pub(super) type Arc = (u32, u32, bool);

/// The rows of one node of G₂: per-row counts, columns, values.
type Block = (Vec<usize>, Vec<u32>, Vec<f64>);

impl SparseAffinity {
    /// Wraps CSR arrays of a `(n1n2) × (n1n2)` matrix (scipy's `indptr`, `indices`, `data`).
    ///
    /// # Errors
    /// [`MatchingError::BadSparse`] for inconsistent arrays or unsorted/repeated columns,
    /// [`MatchingError::NotFinite`], [`MatchingError::NotSymmetric`] (relative 1e-9),
    /// [`MatchingError::TooLarge`] when `n1n2` exceeds `u32::MAX`.
    pub fn from_csr(
        n1: usize,
        n2: usize,
        indptr: Vec<usize>,
        indices: Vec<u32>,
        values: Vec<f64>,
    ) -> Result<Self, MatchingError> {
        let dim = checked_dim(n1, n2)?;
        check_len("indptr", indptr.len(), dim + 1, || format!("({})", dim + 1))?;
        check_len("data", values.len(), indices.len(), || {
            format!("({},) like indices", indices.len())
        })?;
        if indptr[0] != 0 || indptr[dim] != indices.len() {
            return Err(MatchingError::BadSparse(format!(
                "indptr must start at 0 and end at nnz = {}",
                indices.len()
            )));
        }
        for r in 0..dim {
            if indptr[r] > indptr[r + 1] {
                return Err(MatchingError::BadSparse(format!(
                    "indptr decreases at row {r}"
                )));
            }
            let row = &indices[indptr[r]..indptr[r + 1]];
            if row.windows(2).any(|w| w[0] >= w[1]) {
                return Err(MatchingError::BadSparse(format!(
                    "row {r} has unsorted or repeated column indices (call sum_duplicates and sort_indices)"
                )));
            }
            if let Some(&c) = row.last() {
                if c as usize >= dim {
                    return Err(MatchingError::BadSparse(format!(
                        "column {c} in row {r} is out of range for dimension {dim}"
                    )));
                }
            }
        }
        check_finite("K", &values)?;
        let k = SparseAffinity::from_parts_unchecked(n1, n2, indptr, indices, values);
        k.check_symmetric()?;
        Ok(k)
    }

    pub(crate) fn from_parts_unchecked(
        n1: usize,
        n2: usize,
        indptr: Vec<usize>,
        indices: Vec<u32>,
        values: Vec<f64>,
    ) -> Self {
        SparseAffinity {
            n1,
            n2,
            indptr,
            indices,
            values,
        }
    }

    fn get(&self, r: usize, c: usize) -> f64 {
        let (lo, hi) = (self.indptr[r], self.indptr[r + 1]);
        match self.indices[lo..hi].binary_search(&(c as u32)) {
            Ok(p) => self.values[lo + p],
            Err(_) => 0.0,
        }
    }

    fn check_symmetric(&self) -> Result<(), MatchingError> {
        for r in 0..self.dim() {
            for p in self.indptr[r]..self.indptr[r + 1] {
                let c = self.indices[p] as usize;
                let (a, b) = (self.values[p], self.get(c, r));
                if (a - b).abs() > 1e-9 * a.abs().max(b.abs()) {
                    return Err(MatchingError::NotSymmetric {
                        row: r,
                        col: c,
                        a,
                        b,
                    });
                }
            }
        }
        Ok(())
    }

    /// The Lawler affinity of two graphs from node and edge affinities (eq. (2) of Krahn,
    /// Bernard & Golyanik, "Convex Joint Graph Matching and Clustering via Semidefinite
    /// Relaxations", 3DV 2021; FGM's `K = diag(vec Kp) + (H₂ ⊗ H₁) diag(vec Kq) (H₂ ⊗ H₁)ᵀ`
    /// without the
    /// incidence matrices).
    ///
    /// Arguments: `edges1` (`m1` pairs of G₁'s nodes) and `edges2` (`m2`); `node_aff`, when
    /// given, is `n1 × n2` row-major (`node_aff[i·n2 + a]` for the pair (i, a)) and goes on
    /// the diagonal; `edge_aff(e, f)` is the affinity of edge `e` of G₁ and edge `f` of G₂.
    /// For an undirected graph (`directed = false`) the edges `e = {i, j}` and `f = {a, b}`
    /// support both (i→a, j→b) and (i→b, j→a): `K[(i,a),(j,b)] = K[(j,b),(i,a)] =
    /// K[(i,b),(j,a)] = K[(j,a),(i,b)] = edge_aff(e, f)`. For a directed one only the
    /// orientation-preserving pair and its transpose are set. Exact zeros are not stored.
    ///
    /// # Errors
    /// [`MatchingError::BadEdge`] for endpoints out of range, self-loops or repeated edges
    /// (`{u, v}` and `{v, u}` are the same undirected edge), [`MatchingError::Shape`] for a
    /// `node_aff` of the wrong length, [`MatchingError::NotFinite`] for a non-finite
    /// affinity, [`MatchingError::TooLarge`] when `n1n2` exceeds `u32::MAX`.
    ///
    /// # Complexity
    /// `O(n1n2 + Σᵢₐ deg(i)·deg(a)) = O(n1n2 + 4 m1 m2)` time and memory; rows are built in
    /// parallel.
    ///
    /// # Example
    /// ```
    /// use accord_core::matching::{AffinityOp, SparseAffinity};
    /// // two single-edge graphs: K pairs (0,0)-(1,1) and (0,1)-(1,0)
    /// let k = SparseAffinity::from_edges(2, &[[0, 1]], 2, &[[0, 1]], None, |_, _| 1.0, false)
    ///     .unwrap();
    /// assert_eq!(k.nnz(), 4);
    /// // X = identity, vec(X) = (1, 0, 0, 1): score 2
    /// assert_eq!(k.quadratic(&[1.0, 0.0, 0.0, 1.0]), 2.0);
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
        if let Some(node) = node_aff {
            check_len("node_aff", node.len(), dim, || format!("({n1}, {n2})"))?;
            check_finite("node_aff", node)?;
        }
        let (off1, adj1) = adjacency(1, n1, edges1, directed)?;
        let (off2, adj2) = adjacency(2, n2, edges2, directed)?;
        // One block of n1 rows per node a of G₂, in parallel; each row's columns are
        // (b, j) in increasing b·n1 + j order, so undirected rows come out sorted.
        let build = |a: usize| -> Result<Block, MatchingError> {
            let arcs2 = &adj2[off2[a]..off2[a + 1]];
            let mut counts = Vec::with_capacity(n1);
            let (mut cols, mut vals) = (Vec::new(), Vec::new());
            let mut row: Vec<(u32, f64)> = Vec::new();
            for i in 0..n1 {
                row.clear();
                if let Some(node) = node_aff {
                    let v = node[i * n2 + a];
                    if v != 0.0 {
                        row.push(((a * n1 + i) as u32, v));
                    }
                }
                let arcs1 = &adj1[off1[i]..off1[i + 1]];
                for &(b, f, out2) in arcs2 {
                    for &(j, e, out1) in arcs1 {
                        if directed && out1 != out2 {
                            continue;
                        }
                        let w = edge_aff(e as usize, f as usize);
                        if !w.is_finite() {
                            return Err(MatchingError::NotFinite {
                                what: "edge_aff",
                                index: e as usize * edges2.len() + f as usize,
                                value: w,
                            });
                        }
                        if w != 0.0 {
                            row.push((b * n1 as u32 + j, w));
                        }
                    }
                }
                if !row.windows(2).all(|w| w[0].0 < w[1].0) {
                    row.sort_by_key(|&(c, _)| c);
                    merge_duplicates(&mut row);
                }
                counts.push(row.len());
                cols.extend(row.iter().map(|&(c, _)| c));
                vals.extend(row.iter().map(|&(_, v)| v));
            }
            Ok((counts, cols, vals))
        };
        // threads only pay off past a few hundred thousand entries (4 m1 m2 of them)
        let blocks: Vec<Result<Block, MatchingError>> =
            if 4 * edges1.len() * edges2.len() >= 1 << 18 {
                (0..n2).into_par_iter().map(build).collect()
            } else {
                (0..n2).map(build).collect()
            };
        let mut indptr = Vec::with_capacity(dim + 1);
        indptr.push(0);
        let mut nnz = 0;
        let mut parts = Vec::with_capacity(n2);
        for block in blocks {
            let block = block?;
            for &c in &block.0 {
                nnz += c;
                indptr.push(nnz);
            }
            parts.push(block);
        }
        let mut indices = Vec::with_capacity(nnz);
        let mut values = Vec::with_capacity(nnz);
        for (_, c, v) in parts {
            indices.extend_from_slice(&c);
            values.extend_from_slice(&v);
        }
        Ok(SparseAffinity::from_parts_unchecked(
            n1, n2, indptr, indices, values,
        ))
    }

    /// Stored non-zeros.
    pub fn nnz(&self) -> usize {
        self.indices.len()
    }

    /// The CSR arrays `(indptr, indices, values)`.
    pub fn csr(&self) -> (&[usize], &[u32], &[f64]) {
        (&self.indptr, &self.indices, &self.values)
    }

    /// The matrix as a dense row-major `dim × dim` array.
    ///
    /// # Errors
    /// [`MatchingError::TooLarge`] past [`super::MAX_DENSE`] entries.
    pub fn to_dense(&self) -> Result<Vec<f64>, MatchingError> {
        let dim = self.dim();
        let mut out = vec![0.0; check_dense(dim)?];
        for r in 0..dim {
            for p in self.indptr[r]..self.indptr[r + 1] {
                out[r * dim + self.indices[p] as usize] = self.values[p];
            }
        }
        Ok(out)
    }

    pub(crate) fn padded(&self, p1: usize, p2: usize) -> Result<Self, MatchingError> {
        let dim = checked_dim(p1, p2)?;
        let n1 = self.n1;
        let map = |r: usize| (r / n1) * p1 + r % n1;
        let mut indptr = vec![0usize; dim + 1];
        for r in 0..self.dim() {
            indptr[map(r) + 1] = self.indptr[r + 1] - self.indptr[r];
        }
        for r in 0..dim {
            indptr[r + 1] += indptr[r];
        }
        let indices = self
            .indices
            .iter()
            .map(|&c| map(c as usize) as u32)
            .collect();
        Ok(SparseAffinity::from_parts_unchecked(
            p1,
            p2,
            indptr,
            indices,
            self.values.clone(),
        ))
    }
}

fn merge_duplicates(row: &mut Vec<(u32, f64)>) {
    let mut w = 0;
    for r in 0..row.len() {
        if w > 0 && row[w - 1].0 == row[r].0 {
            row[w - 1].1 += row[r].1;
        } else {
            row[w] = row[r];
            w += 1;
        }
    }
    row.truncate(w);
}

/// Adjacency lists (CSR) of both orientations of every edge, sorted by neighbour.
pub(super) fn adjacency(
    graph: u8,
    n: usize,
    edges: &[[i64; 2]],
    directed: bool,
) -> Result<(Vec<usize>, Vec<Arc>), MatchingError> {
    let bad = |index: usize, u: i64, v: i64, reason: &'static str| MatchingError::BadEdge {
        graph,
        index,
        u,
        v,
        n,
        reason,
    };
    let mut keys = Vec::with_capacity(edges.len());
    for (index, &[u, v]) in edges.iter().enumerate() {
        if u < 0 || v < 0 || u as u64 >= n as u64 || v as u64 >= n as u64 {
            return Err(bad(index, u, v, "endpoint out of range"));
        }
        if u == v {
            return Err(bad(index, u, v, "self-loop"));
        }
        let key = if directed {
            (u, v)
        } else {
            (u.min(v), u.max(v))
        };
        keys.push((key, index));
    }
    keys.sort_unstable();
    if let Some(w) = keys.windows(2).find(|w| w[0].0 == w[1].0) {
        let [u, v] = edges[w[1].1];
        return Err(bad(w[1].1, u, v, "repeated edge"));
    }
    let mut deg = vec![0usize; n + 1];
    for &[u, v] in edges {
        deg[u as usize + 1] += 1;
        deg[v as usize + 1] += 1;
    }
    for i in 0..n {
        deg[i + 1] += deg[i];
    }
    let mut fill = deg.clone();
    let mut arcs = vec![(0u32, 0u32, false); 2 * edges.len()];
    for (e, &[u, v]) in edges.iter().enumerate() {
        let (u, v) = (u as usize, v as usize);
        arcs[fill[u]] = (v as u32, e as u32, true);
        fill[u] += 1;
        arcs[fill[v]] = (u as u32, e as u32, false);
        fill[v] += 1;
    }
    for i in 0..n {
        arcs[deg[i]..deg[i + 1]].sort_unstable();
    }
    Ok((deg, arcs))
}

impl AffinityOp for SparseAffinity {
    fn n1(&self) -> usize {
        self.n1
    }
    fn n2(&self) -> usize {
        self.n2
    }
    fn matvec(&self, x: &[f64], y: &mut [f64]) {
        let x = &x[..self.dim()];
        let row = |r: usize| -> f64 {
            let (lo, hi) = (self.indptr[r], self.indptr[r + 1]);
            let (vals, cols) = (&self.values[lo..hi], &self.indices[lo..hi]);
            // four partial sums: independent chains keep the FPU busy on short rows
            let mut acc = [0.0; 4];
            let (v4, c4) = (vals.chunks_exact(4), cols.chunks_exact(4));
            let (vr, cr) = (v4.remainder(), c4.remainder());
            for (v, c) in v4.zip(c4) {
                for k in 0..4 {
                    acc[k] += v[k] * x[c[k] as usize];
                }
            }
            let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
            for (v, &c) in vr.iter().zip(cr) {
                s += v * x[c as usize];
            }
            s
        };
        if self.nnz() >= 1 << 18 {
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
        let (lo, hi) = (self.indptr[r], self.indptr[r + 1]);
        let cols = &self.indices[lo..hi];
        // columns are sorted and distinct (checked on construction)
        cols.binary_search(&(c as u32))
            .map_or(0.0, |k| self.values[lo + k])
    }
}
