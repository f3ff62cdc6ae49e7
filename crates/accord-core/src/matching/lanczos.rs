//! The leading (algebraically largest) eigenvector of a symmetric operator, shared by SM and
//! SMAC (and IPFP-S through SM).
//!
//! Thick-restart Lanczos (Wu & Simon, "Thick-restart Lanczos method for large symmetric
//! eigenvalue problems", SIAM J. Matrix Anal. Appl. 22(2), 2000) with full
//! reorthogonalisation: a basis of at most [`BASIS`] vectors is grown from the normalised
//! all-ones vector, the operator projected onto it (Rayleigh–Ritz), and, when the leading
//! Ritz pair has not converged, the basis restarts from the [`KEEP`] leading Ritz vectors and
//! the residual direction. Plain power iteration, which this replaces, converges at the rate
//! `λ₂/λ₁` per product; on large matching problems (1,000 nodes) that ratio is so close to 1
//! that a thousand products did not meet the stopping test. Lanczos converges at a
//! rate set by the square root of the relative gap, and, working on the algebraic order, needs
//! no shift when the eigenvalue of largest magnitude is negative.
//!
//! Stopping test: the residual of the leading Ritz pair `(θ, y)`, `‖K y − θ y‖`, which the
//! projection gives without a product (`β |s_last|`), is at most `tol · |θ|`.
use super::affinity::dot_rows;

/// Most basis vectors (the memory is `BASIS` vectors of the operator's size).
const BASIS: usize = 20;
/// Ritz vectors kept at a restart.
const KEEP: usize = 8;

/// Stopping rule of [`leading_eigenvector`].
pub(crate) struct Eigen {
    /// Most operator products.
    pub max_iter: usize,
    /// Relative residual `‖Kx − θx‖ / |θ|` to reach.
    pub tol: f64,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    dot_rows([a], b)[0]
}

/// `y -= c x`.
fn axpy(y: &mut [f64], c: f64, x: &[f64]) {
    y.iter_mut().zip(x).for_each(|(v, &w)| *v -= c * w);
}

/// Finds the leading eigenvector of `apply` (a symmetric linear map of `x.len()` entries),
/// starting from the normalised all-ones vector, and leaves it in `x` with unit norm and a
/// non-negative sum. `tmp` is scratch of the same length. Returns `(products, converged)`.
///
/// When the Krylov space of the start vector is invariant (`K` has no component outside it,
/// e.g. `K = 0` or a small `n`), its leading Ritz pair is exact and counts as converged,
/// as power iteration from the same start would.
///
/// # Complexity
/// `O(products · (cost(Kx) + BASIS · n))`; `BASIS + 1` vectors of `n`.
pub(crate) fn leading_eigenvector(
    mut apply: impl FnMut(&[f64], &mut [f64]),
    x: &mut [f64],
    w: &mut [f64],
    p: &Eigen,
) -> (usize, bool) {
    let n = x.len();
    if n == 0 {
        return (0, true);
    }
    let m = n.min(BASIS);
    x.fill(1.0 / (n as f64).sqrt());
    let mut basis: Vec<Vec<f64>> = vec![vec![1.0 / (n as f64).sqrt(); n]];
    let mut t = vec![0.0; m * m]; // the projection VᵀKV, row-major
    let (mut kept, mut products) = (0, 0);
    loop {
        // grow the basis from column `kept` (after a restart, columns below are Ritz vectors
        // whose block of `t` is diagonal; their coupling to the new direction is recomputed)
        let mut size = m;
        let mut beta = 0.0;
        for j in kept..m {
            if products == p.max_iter || super::stop::requested() {
                size = j;
                break;
            }
            apply(&basis[j], w);
            products += 1;
            let scale = dot(w, w).sqrt();
            for (i, v) in basis.iter().enumerate() {
                let h = dot(v, w);
                t[i * m + j] = h;
                t[j * m + i] = h;
            }
            for (i, v) in basis.iter().enumerate() {
                axpy(w, t[i * m + j], v);
            }
            // a second pass restores the orthogonality that rounding erodes
            for v in &basis {
                let c = dot(v, w);
                axpy(w, c, v);
            }
            beta = dot(w, w).sqrt();
            if beta <= 1e-12 * scale || scale == 0.0 {
                // the Krylov space is invariant: its Ritz pairs are exact
                beta = 0.0;
                size = j + 1;
                break;
            }
            if j + 1 < m {
                let inv = 1.0 / beta;
                basis.push(w.iter().map(|v| v * inv).collect());
            }
        }
        if size == 0 {
            // no product allowed (`max_iter` 0): the start vector is the estimate
            return (products, false);
        }
        let (theta, s) = symmetric_eigen(&t, m, size);
        // the residual of the leading Ritz pair: K V = V T + r e_lastᵀ with ‖r‖ = β
        let residual = beta * s[(size - 1) * size].abs();
        let converged = residual <= p.tol * theta[0].abs();
        if converged || products >= p.max_iter {
            x.fill(0.0);
            for (j, v) in basis.iter().take(size).enumerate() {
                let c = s[j * size];
                x.iter_mut().zip(v).for_each(|(o, &e)| *o += c * e);
            }
            let norm = dot(x, x).sqrt();
            let sign = if x.iter().sum::<f64>() < 0.0 {
                -1.0
            } else {
                1.0
            };
            x.iter_mut().for_each(|v| *v *= sign / norm);
            return (products, converged);
        }
        // restart: basis ← [y₁ … y_keep, r/β], the projection ← diag(θ₁ … θ_keep)
        kept = KEEP.min(size - 1);
        let mut row = vec![0.0; size];
        for e in 0..n {
            for (j, r) in row.iter_mut().enumerate() {
                *r = basis[j][e];
            }
            for (i, v) in basis.iter_mut().take(kept).enumerate() {
                v[e] = (0..size).map(|j| row[j] * s[j * size + i]).sum();
            }
        }
        basis.truncate(kept);
        let inv = 1.0 / beta;
        basis.push(w.iter().map(|v| v * inv).collect());
        t.fill(0.0);
        for i in 0..kept {
            t[i * m + i] = theta[i];
        }
    }
}

/// Eigenvalues (descending) and eigenvectors of the leading `size × size` block of the
/// symmetric row-major `m × m` matrix `a`, by cyclic Jacobi rotations (exact to rounding, and
/// cheap at these sizes). The eigenvectors are the columns of the row-major `size × size`
/// result, in the order of the eigenvalues (ties by position, so the result is deterministic).
pub(crate) fn symmetric_eigen(a: &[f64], m: usize, size: usize) -> (Vec<f64>, Vec<f64>) {
    let k = size;
    let mut b: Vec<f64> = (0..k * k).map(|e| a[(e / k) * m + e % k]).collect();
    let mut v = vec![0.0; k * k];
    (0..k).for_each(|i| v[i * k + i] = 1.0);
    for _sweep in 0..64 {
        let off: f64 = (0..k)
            .flat_map(|p| (p + 1..k).map(move |q| (p, q)))
            .map(|(p, q)| b[p * k + q] * b[p * k + q])
            .sum();
        let diag: f64 = (0..k).map(|p| b[p * k + p] * b[p * k + p]).sum();
        if off <= 1e-32 * diag || off == 0.0 {
            break;
        }
        for p in 0..k {
            for q in p + 1..k {
                let apq = b[p * k + q];
                if apq == 0.0 {
                    continue;
                }
                let h = (b[q * k + q] - b[p * k + p]) / (2.0 * apq);
                let t = if h.abs() > 1e150 {
                    0.5 / h
                } else {
                    h.signum() / (h.abs() + (h * h + 1.0).sqrt())
                };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for r in 0..k {
                    let (x, y) = (b[r * k + p], b[r * k + q]);
                    b[r * k + p] = c * x - s * y;
                    b[r * k + q] = s * x + c * y;
                }
                for r in 0..k {
                    let (x, y) = (b[p * k + r], b[q * k + r]);
                    b[p * k + r] = c * x - s * y;
                    b[q * k + r] = s * x + c * y;
                }
                for r in 0..k {
                    let (x, y) = (v[r * k + p], v[r * k + q]);
                    v[r * k + p] = c * x - s * y;
                    v[r * k + q] = s * x + c * y;
                }
            }
        }
    }
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&i, &j| b[j * k + j].total_cmp(&b[i * k + i]).then(i.cmp(&j)));
    let values = order.iter().map(|&i| b[i * k + i]).collect();
    let mut vectors = vec![0.0; k * k];
    for (c, &i) in order.iter().enumerate() {
        for r in 0..k {
            vectors[r * k + c] = v[r * k + i];
        }
    }
    (values, vectors)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn apply_dense(a: &[f64], n: usize) -> impl FnMut(&[f64], &mut [f64]) + '_ {
        move |x, y| {
            for r in 0..n {
                y[r] = (0..n).map(|c| a[r * n + c] * x[c]).sum();
            }
        }
    }

    #[test]
    fn jacobi_diagonalises() {
        let a = [4.0, 1.0, -2.0, 1.0, 3.0, 0.5, -2.0, 0.5, -1.0];
        let (vals, vecs) = symmetric_eigen(&a, 3, 3);
        assert!(vals[0] >= vals[1] && vals[1] >= vals[2]);
        for c in 0..3 {
            for r in 0..3 {
                let av: f64 = (0..3).map(|j| a[r * 3 + j] * vecs[j * 3 + c]).sum();
                assert!((av - vals[c] * vecs[r * 3 + c]).abs() < 1e-12);
            }
        }
        assert!((vals.iter().sum::<f64>() - 6.0).abs() < 1e-12);
    }

    /// The dense adjacency matrix of the path graph on `n` vertices.
    fn path_adjacency(n: usize) -> Vec<f64> {
        let mut a = vec![0.0; n * n];
        for i in 0..n - 1 {
            a[i * n + i + 1] = 1.0;
            a[(i + 1) * n + i] = 1.0;
        }
        a
    }

    /// A path graph's adjacency has eigenvalues `2 cos(kπ/(n+1))`: the top two are close
    /// (relative gap ≈ 3π²/(2(n+1)²)), the case where power iteration crawls, and the most
    /// negative has the same magnitude as the leading one, so it would not converge at all.
    #[test]
    fn finds_the_leading_eigenvector_of_a_path() {
        let n = 300;
        let a = path_adjacency(n);
        let (mut x, mut w) = (vec![0.0; n], vec![0.0; n]);
        let p = Eigen {
            max_iter: 5000,
            tol: 1e-10,
        };
        let (products, converged) = leading_eigenvector(apply_dense(&a, n), &mut x, &mut w, &p);
        assert!(converged, "{products} products");
        let lambda = 2.0 * (std::f64::consts::PI / (n + 1) as f64).cos();
        let norm = (2.0 / (n + 1) as f64).sqrt();
        for (i, v) in x.iter().enumerate() {
            let want = norm * (((i + 1) as f64) * std::f64::consts::PI / (n + 1) as f64).sin();
            assert!((v - want).abs() < 1e-6, "entry {i}: {v} vs {want}");
        }
        apply_dense(&a, n)(&x, &mut w);
        let res: f64 = w
            .iter()
            .zip(&x)
            .map(|(y, v)| (y - lambda * v).powi(2))
            .sum();
        assert!(res.sqrt() <= 1e-9);
    }

    /// The algebraically largest eigenvalue wins over a negative one of larger magnitude.
    #[test]
    fn prefers_the_algebraically_largest() {
        // diag(-5, 1, 2) rotated: eigenvector of 2 is e3
        let a = [-5.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0];
        let (mut x, mut w) = (vec![0.0; 3], vec![0.0; 3]);
        let p = Eigen {
            max_iter: 100,
            tol: 1e-12,
        };
        let (_, converged) = leading_eigenvector(apply_dense(&a, 3), &mut x, &mut w, &p);
        assert!(converged);
        assert!((x[2] - 1.0).abs() < 1e-12 && x[0].abs() < 1e-12, "{x:?}");
    }

    #[test]
    fn zero_operator_keeps_the_uniform_vector() {
        let (mut x, mut w) = (vec![0.0; 5], vec![0.0; 5]);
        let p = Eigen {
            max_iter: 10,
            tol: 1e-6,
        };
        let (products, converged) = leading_eigenvector(|_, y| y.fill(0.0), &mut x, &mut w, &p);
        assert!(converged && products == 1);
        assert!(x.iter().all(|v| (v - 1.0 / 5f64.sqrt()).abs() < 1e-15));
    }

    /// The iteration limit is honoured exactly and reported as not converged.
    #[test]
    fn stops_at_the_limit() {
        let n = 200;
        let a = path_adjacency(n);
        let (mut x, mut w) = (vec![0.0; n], vec![0.0; n]);
        let p = Eigen {
            max_iter: 7,
            tol: 1e-14,
        };
        let (products, converged) = leading_eigenvector(apply_dense(&a, n), &mut x, &mut w, &p);
        assert_eq!((products, converged), (7, false));
        assert!((dot(&x, &x) - 1.0).abs() < 1e-12);
    }
}
