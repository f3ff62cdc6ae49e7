//! Sinkhorn–Knopp normalisation of a non-negative matrix towards a doubly stochastic one.

/// Alternately scales the rows and the columns of the column-major `n1 × n2` matrix `x`
/// (entry `(i, a)` at `x[a·n1 + i]`) so that rows sum to 1 and columns to `n1/n2`
/// (both 1 for a square matrix), until the largest row-sum error after a column pass is
/// below `tol` or `max_iter` passes were made. Rows or columns that sum to 0 are left at 0.
/// Returns the number of passes.
///
/// Entries must be non-negative.
///
/// # Example
/// ```
/// use accord_core::matching::sinkhorn::sinkhorn;
/// let mut x = [1.0, 3.0, 2.0, 2.0]; // [[1, 2], [3, 2]]
/// sinkhorn(&mut x, 2, 2, 1000, 1e-12);
/// assert!((x[0] + x[2] - 1.0).abs() < 1e-9 && (x[0] + x[1] - 1.0).abs() < 1e-9);
/// ```
pub fn sinkhorn(x: &mut [f64], n1: usize, n2: usize, max_iter: usize, tol: f64) -> usize {
    let mut rows = vec![0.0; n1];
    sinkhorn_with(x, n1, n2, max_iter, tol, &mut rows)
}

/// [`sinkhorn`] with a caller-provided buffer of length `n1` (no allocation).
pub(crate) fn sinkhorn_with(
    x: &mut [f64],
    n1: usize,
    n2: usize,
    max_iter: usize,
    tol: f64,
    rows: &mut [f64],
) -> usize {
    debug_assert_eq!(x.len(), n1 * n2);
    if n1 == 0 || n2 == 0 {
        return 0;
    }
    let col_target = n1 as f64 / n2 as f64;
    row_sums(x, n1, rows);
    for pass in 1..=max_iter {
        for r in rows.iter_mut() {
            *r = if *r > 0.0 { 1.0 / *r } else { 0.0 };
        }
        for col in x.chunks_exact_mut(n1) {
            let mut s = 0.0;
            for (v, &f) in col.iter_mut().zip(rows.iter()) {
                *v *= f;
                s += *v;
            }
            if s > 0.0 {
                let f = col_target / s;
                col.iter_mut().for_each(|v| *v *= f);
            }
        }
        row_sums(x, n1, rows);
        let err = rows
            .iter()
            .filter(|&&s| s > 0.0)
            .fold(0.0f64, |e, &s| e.max((s - 1.0).abs()));
        if err < tol {
            return pass;
        }
    }
    max_iter
}

fn row_sums(x: &[f64], n1: usize, rows: &mut [f64]) {
    rows.fill(0.0);
    for col in x.chunks_exact(n1) {
        for (r, &v) in rows.iter_mut().zip(col) {
            *r += v;
        }
    }
}
