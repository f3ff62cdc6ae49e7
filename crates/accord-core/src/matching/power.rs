//! Power iteration for the leading (algebraically largest) eigenvector of a symmetric
//! operator, shared by SM and SMAC.

/// Buffers and stopping rule of [`leading_eigenvector`].
pub(crate) struct Power {
    pub max_iter: usize,
    pub tol: f64,
}

/// Runs power iteration on `apply` (a symmetric linear map of `x.len()` entries) from the
/// normalised all-ones vector, leaving the unit eigenvector in `x` with a non-negative sum.
/// `tmp` is scratch of the same length. Returns `(iterations, converged)`.
///
/// Plain power iteration finds the eigenvalue of largest magnitude. When that one is
/// negative (the Rayleigh quotient ends below 0), the map is shifted by `|λ|` and the
/// iteration restarted, which makes the largest algebraic eigenvalue dominant.
pub(crate) fn leading_eigenvector(
    mut apply: impl FnMut(&[f64], &mut [f64]),
    x: &mut [f64],
    tmp: &mut [f64],
    p: &Power,
) -> (usize, bool) {
    let n = x.len();
    if n == 0 {
        return (0, true);
    }
    let mut shift = 0.0;
    let mut total = 0;
    for _attempt in 0..2 {
        x.fill(1.0 / (n as f64).sqrt());
        let mut lambda = 0.0;
        let mut converged = false;
        for _ in 0..p.max_iter {
            total += 1;
            apply(x, tmp);
            if shift != 0.0 {
                for (t, &v) in tmp.iter_mut().zip(x.iter()) {
                    *t += shift * v;
                }
            }
            lambda = super::affinity::dot(x, tmp) - shift;
            let norm = tmp.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm == 0.0 {
                // K x = 0: every vector is as good; keep the uniform one.
                return (total, true);
            }
            let mut diff = 0.0;
            for (v, &t) in x.iter_mut().zip(tmp.iter()) {
                let nv = t / norm;
                diff += (nv - *v) * (nv - *v);
                *v = nv;
            }
            if diff.sqrt() < p.tol {
                converged = true;
                break;
            }
        }
        if lambda < 0.0 && shift == 0.0 {
            shift = -lambda;
            continue;
        }
        if x.iter().sum::<f64>() < 0.0 {
            x.iter_mut().for_each(|v| *v = -*v);
        }
        return (total, converged);
    }
    (total, false)
}
