//! The Koopmans–Beckmann form `K = A₂ ⊗ A₁ + diag(vec N)`.
use super::{checked_dim, AffinityOp, SparseAffinity};
use crate::matching::error::{check_finite, check_len};
use crate::matching::MatchingError;
use std::sync::Mutex;

/// `K = A₂ ⊗ A₁ + diag(vec N)`, so that `vec(X)ᵀ K vec(X) = tr(Xᵀ A₁ X A₂ᵀ) + ⟨N, X⟩`
/// (the Koopmans–Beckmann QAP as a Lawler QAP, eq. (1)–(2) of Krahn, Bernard & Golyanik,
/// "Convex Joint Graph Matching and Clustering via Semidefinite Relaxations", 3DV 2021).
///
/// `K` is never formed: a product costs `O(n1 n2 (n1 + n2))` instead of `O((n1n2)²)`.
#[derive(Debug)]
pub struct KoopmansBeckmann {
    n1: usize,
    n2: usize,
    a1: Vec<f64>,
    a2: Vec<f64>,
    /// Column-major `n1 × n2` (`node[a·n1 + i]`), like `vec(X)`.
    node: Vec<f64>,
    /// `X A₂ᵀ`, reused by every product.
    scratch: Mutex<Vec<f64>>,
}

impl Clone for KoopmansBeckmann {
    fn clone(&self) -> Self {
        KoopmansBeckmann {
            n1: self.n1,
            n2: self.n2,
            a1: self.a1.clone(),
            a2: self.a2.clone(),
            node: self.node.clone(),
            scratch: Mutex::new(vec![0.0; self.n1 * self.n2]),
        }
    }
}

fn check_square_symmetric(what: &'static str, a: &[f64], n: usize) -> Result<(), MatchingError> {
    check_len(what, a.len(), n * n, || format!("({n}, {n})"))?;
    check_finite(what, a)?;
    for r in 0..n {
        for c in r + 1..n {
            let (x, y) = (a[r * n + c], a[c * n + r]);
            if (x - y).abs() > 1e-9 * x.abs().max(y.abs()) {
                return Err(MatchingError::NotSymmetric {
                    row: r,
                    col: c,
                    a: x,
                    b: y,
                });
            }
        }
    }
    Ok(())
}

impl KoopmansBeckmann {
    /// From the weighted adjacency matrices `a1` (`n1 × n1`) and `a2` (`n2 × n2`), both
    /// row-major and symmetric, and an optional node affinity `node_aff` (`n1 × n2`
    /// row-major).
    ///
    /// # Errors
    /// [`MatchingError::Shape`], [`MatchingError::NotFinite`], [`MatchingError::NotSymmetric`]
    /// (`a1` or `a2`, relative 1e-9), [`MatchingError::TooLarge`].
    ///
    /// # Example
    /// ```
    /// use accord_core::matching::{AffinityOp, KoopmansBeckmann};
    /// let a = vec![0.0, 1.0, 1.0, 0.0];
    /// let k = KoopmansBeckmann::new(2, a.clone(), 2, a, None).unwrap();
    /// // tr(Xᵀ A X Aᵀ) with X = I: tr(A²) = 2
    /// assert_eq!(k.quadratic(&[1.0, 0.0, 0.0, 1.0]), 2.0);
    /// ```
    pub fn new(
        n1: usize,
        a1: Vec<f64>,
        n2: usize,
        a2: Vec<f64>,
        node_aff: Option<&[f64]>,
    ) -> Result<Self, MatchingError> {
        let dim = checked_dim(n1, n2)?;
        check_square_symmetric("A1", &a1, n1)?;
        check_square_symmetric("A2", &a2, n2)?;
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
        Ok(KoopmansBeckmann {
            n1,
            n2,
            a1,
            a2,
            node,
            scratch: Mutex::new(vec![0.0; dim]),
        })
    }

    /// `K` in CSR form (`nnz(A₁)·nnz(A₂)` off-diagonal entries plus the node diagonal).
    pub fn to_sparse(&self) -> SparseAffinity {
        let (n1, n2) = (self.n1, self.n2);
        let mut indptr = vec![0];
        let (mut indices, mut values) = (Vec::new(), Vec::new());
        for a in 0..n2 {
            for i in 0..n1 {
                let r = a * n1 + i;
                for b in 0..n2 {
                    let w2 = self.a2[a * n2 + b];
                    for j in 0..n1 {
                        let c = b * n1 + j;
                        let v = w2 * self.a1[i * n1 + j] + if c == r { self.node[r] } else { 0.0 };
                        if v != 0.0 {
                            indices.push(c as u32);
                            values.push(v);
                        }
                    }
                }
                indptr.push(indices.len());
            }
        }
        SparseAffinity::from_parts_unchecked(n1, n2, indptr, indices, values)
    }

    pub(crate) fn padded(&self, p1: usize, p2: usize) -> Self {
        let (n1, n2) = (self.n1, self.n2);
        let mut a1 = vec![0.0; p1 * p1];
        for i in 0..n1 {
            a1[i * p1..i * p1 + n1].copy_from_slice(&self.a1[i * n1..(i + 1) * n1]);
        }
        let mut a2 = vec![0.0; p2 * p2];
        for a in 0..n2 {
            a2[a * p2..a * p2 + n2].copy_from_slice(&self.a2[a * n2..(a + 1) * n2]);
        }
        let mut node = vec![0.0; p1 * p2];
        for a in 0..n2 {
            node[a * p1..a * p1 + n1].copy_from_slice(&self.node[a * n1..(a + 1) * n1]);
        }
        KoopmansBeckmann {
            n1: p1,
            n2: p2,
            a1,
            a2,
            node,
            scratch: Mutex::new(vec![0.0; p1 * p2]),
        }
    }
}

impl AffinityOp for KoopmansBeckmann {
    fn n1(&self) -> usize {
        self.n1
    }
    fn n2(&self) -> usize {
        self.n2
    }
    fn matvec(&self, x: &[f64], y: &mut [f64]) {
        let (n1, n2) = (self.n1, self.n2);
        let mut guard = self.scratch.lock().unwrap_or_else(|p| p.into_inner());
        let t = &mut guard[..];
        // T = X A₂ᵀ: column b is Σ_a A₂[b, a] X[:, a]
        t.fill(0.0);
        for b in 0..n2 {
            let tb = &mut t[b * n1..(b + 1) * n1];
            for a in 0..n2 {
                let w = self.a2[b * n2 + a];
                if w != 0.0 {
                    for (o, &xv) in tb.iter_mut().zip(&x[a * n1..(a + 1) * n1]) {
                        *o += w * xv;
                    }
                }
            }
        }
        // Y = A₁ T + N ∘ X
        for b in 0..n2 {
            let tb = &t[b * n1..(b + 1) * n1];
            for i in 0..n1 {
                let r = b * n1 + i;
                y[r] = super::dot(&self.a1[i * n1..(i + 1) * n1], tb) + self.node[r] * x[r];
            }
        }
    }
    fn entry(&self, r: usize, c: usize) -> f64 {
        // K[(i,a), (j,b)] = A₁[i, j] A₂[a, b] (+ N[i, a] on the diagonal)
        let (n1, n2) = (self.n1, self.n2);
        let (a, i, b, j) = (r / n1, r % n1, c / n1, c % n1);
        let diag = if r == c { self.node[r] } else { 0.0 };
        self.a1[i * n1 + j] * self.a2[a * n2 + b] + diag
    }
}
