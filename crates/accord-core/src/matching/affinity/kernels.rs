//! The inner loop of the dense products, written out for AVX2.
//!
//! The compiler does not vectorise these loops by itself (a floating-point sum may not be
//! reordered, and it leaves the hand-split partial sums scalar), so it has a portable
//! version and an AVX2 one chosen at run time. Both do the same operations in the same
//! order — `LANES` partial sums, element `c` going to sum `c mod LANES`, no FMA contraction —
//! so they give the same bits, on any machine.

/// Independent partial sums per row.
pub(crate) const LANES: usize = 8;

/// Adds `LANES` partial sums in a fixed order.
#[inline(always)]
fn total(a: &[f64; LANES]) -> f64 {
    ((a[0] + a[4]) + (a[2] + a[6])) + ((a[1] + a[5]) + (a[3] + a[7]))
}

/// `[rows[k] · x for k]` (each row at least as long as `x`) with `LANES` partial sums per
/// row: several rows share each load of `x`.
pub(crate) fn dot_rows<const R: usize>(rows: [&[f64]; R], x: &[f64]) -> [f64; R] {
    let n = x.len();
    assert!(rows.iter().all(|r| r.len() >= n), "rows shorter than x");
    let full = n - n % LANES;
    #[cfg(target_arch = "x86_64")]
    let acc = if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: AVX2 is present (checked above); every row holds at least `full` entries.
        unsafe { dot_rows_avx2(&rows, &x[..full]) }
    } else {
        dot_rows_portable(&rows, &x[..full])
    };
    #[cfg(not(target_arch = "x86_64"))]
    let acc = dot_rows_portable(&rows, &x[..full]);
    std::array::from_fn(|k| {
        let mut s = total(&acc[k]);
        for (v, w) in rows[k][full..n].iter().zip(&x[full..]) {
            s += v * w;
        }
        s
    })
}

fn dot_rows_portable<const R: usize>(rows: &[&[f64]; R], x: &[f64]) -> [[f64; LANES]; R] {
    let mut acc = [[0.0f64; LANES]; R];
    for (c, xs) in x.chunks_exact(LANES).enumerate() {
        for (k, row) in rows.iter().enumerate() {
            let rs = &row[c * LANES..(c + 1) * LANES];
            for l in 0..LANES {
                acc[k][l] += rs[l] * xs[l];
            }
        }
    }
    acc
}

/// # Safety
/// AVX2 must be available; `x.len()` is a multiple of `LANES` and no longer than any row.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn dot_rows_avx2<const R: usize>(rows: &[&[f64]; R], x: &[f64]) -> [[f64; LANES]; R] {
    use std::arch::x86_64::*;
    let mut lo = [_mm256_setzero_pd(); R];
    let mut hi = [_mm256_setzero_pd(); R];
    let mut c = 0;
    while c < x.len() {
        // SAFETY: c + LANES <= x.len() <= every row's length; unaligned loads.
        let (x0, x1) = (
            _mm256_loadu_pd(x.as_ptr().add(c)),
            _mm256_loadu_pd(x.as_ptr().add(c + 4)),
        );
        for k in 0..R {
            let p = rows[k].as_ptr().add(c);
            lo[k] = _mm256_add_pd(lo[k], _mm256_mul_pd(_mm256_loadu_pd(p), x0));
            hi[k] = _mm256_add_pd(hi[k], _mm256_mul_pd(_mm256_loadu_pd(p.add(4)), x1));
        }
        c += LANES;
    }
    let mut out = [[0.0f64; LANES]; R];
    for k in 0..R {
        _mm256_storeu_pd(out[k].as_mut_ptr(), lo[k]);
        _mm256_storeu_pd(out[k].as_mut_ptr().add(4), hi[k]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(n: usize, seed: f64) -> Vec<f64> {
        (0..n)
            .map(|i| ((i as f64 + seed) * 0.731).sin() * 1e3)
            .collect()
    }

    /// The AVX2 and portable versions give the same bits, and equal the plain sums to rounding.
    #[test]
    fn both_versions_agree() {
        for n in [0, 1, 7, 8, 9, 31, 64, 100] {
            let (a, b, c, x) = (data(n, 1.0), data(n, 2.0), data(n, 3.0), data(n, 4.0));
            let got = dot_rows([&a, &b, &c], &x);
            let full = n - n % LANES;
            let portable = dot_rows_portable(&[&a[..], &b, &c], &x[..full]);
            for (k, row) in [&a, &b, &c].iter().enumerate() {
                let plain: f64 = row.iter().zip(&x).map(|(p, q)| p * q).sum();
                assert!((got[k] - plain).abs() <= 1e-9 * (1.0 + plain.abs()));
                let mut s = total(&portable[k]);
                for (v, w) in row[full..].iter().zip(&x[full..]) {
                    s += v * w;
                }
                assert_eq!(got[k].to_bits(), s.to_bits(), "n {n} row {k}");
            }
        }
    }
}
