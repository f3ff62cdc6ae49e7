//! The pairwise-distance invariant (TEASER++, CLIPPER, Parra Bustos et al. Sec. 2).

use super::{check_associations, check_nonneg, ConsistencyError, Invariant, Soa};

/// How a consistent pair is weighted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Weighting {
    /// Every consistent pair has weight 1 (an unweighted graph).
    Binary,
    /// CLIPPER's weight `exp(−c² / 2σ²)` for a residual `c ≤ ε` (0 above ε).
    Gaussian {
        /// σ in the units of the points; must be finite and `> 0`.
        sigma: f64,
    },
}

/// Settings of [`PairwiseDistance`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistanceSettings {
    /// ε, the largest accepted residual `c = | ‖p_i − p_j‖ − ‖q_i − q_j‖ |` (units of the
    /// points, finite, `>= 0`). No default: it is the noise model. With a per-point noise
    /// bound β (TEASER++'s `noise_bound`), `ε = 2β`.
    pub epsilon: f64,
    /// d_min: a pair whose endpoints are closer than this in either cloud is not an edge
    /// (their distance says little about the transform). Default `0.0` (off); finite, `>= 0`.
    pub min_distance: f64,
    /// Binary or Gaussian weights. Default [`Weighting::Binary`].
    pub weighting: Weighting,
}

impl DistanceSettings {
    /// Binary test with threshold `epsilon` and no minimum distance.
    pub fn binary(epsilon: f64) -> DistanceSettings {
        DistanceSettings {
            epsilon,
            min_distance: 0.0,
            weighting: Weighting::Binary,
        }
    }

    /// CLIPPER's weighted test: threshold `epsilon`, weight `exp(−c²/2σ²)`.
    pub fn gaussian(epsilon: f64, sigma: f64) -> DistanceSettings {
        DistanceSettings {
            weighting: Weighting::Gaussian { sigma },
            ..DistanceSettings::binary(epsilon)
        }
    }

    /// Checks the ranges documented on the fields.
    ///
    /// # Errors
    /// [`ConsistencyError::InvalidSetting`] naming the first bad field.
    pub fn validate(&self) -> Result<(), ConsistencyError> {
        check_nonneg("epsilon", self.epsilon, false)?;
        check_nonneg("min_distance", self.min_distance, false)?;
        if let Weighting::Gaussian { sigma } = self.weighting {
            check_nonneg("sigma", sigma, true)?;
        }
        Ok(())
    }
}

/// The pairwise-distance invariant: associations `i` and `j` are consistent iff
/// `c = | ‖p_i − p_j‖ − ‖q_i − q_j‖ | ≤ ε` and both distances are `≥ d_min`.
///
/// A rigid motion preserves distances, so two inlier associations with per-point noise at
/// most β have `c ≤ 2β`. The weighted form scores a consistent pair `exp(−c²/2σ²)`, as in
/// CLIPPER (the edge set is the same as the binary one; CLIPPER's strict `c < ε` differs
/// only on exact ties).
///
/// # Example
/// ```
/// use accord_core::consistency::{DistanceSettings, Invariant, PairwiseDistance};
/// let src = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
/// let dst = [[0.0, 0.0, 0.0], [0.0, 1.05, 0.0]];
/// let inv = PairwiseDistance::new(&src, &dst, &DistanceSettings::gaussian(0.1, 0.05)).unwrap();
/// assert!((inv.score(0, 1) - (-0.5f64).exp()).abs() < 1e-9); // c = σ
/// ```
#[derive(Clone, Debug)]
pub struct PairwiseDistance {
    src: Soa,
    dst: Soa,
    settings: DistanceSettings,
}

impl PairwiseDistance {
    /// The invariant over associations `src[i] ↔ dst[i]`.
    ///
    /// # Errors
    /// [`ConsistencyError::LengthMismatch`], [`ConsistencyError::TooFew`] (fewer than 2),
    /// [`ConsistencyError::NonFinite`], [`ConsistencyError::TooMany`], or an invalid setting.
    pub fn new(
        src: &[[f64; 3]],
        dst: &[[f64; 3]],
        settings: &DistanceSettings,
    ) -> Result<PairwiseDistance, ConsistencyError> {
        settings.validate()?;
        check_associations(src, dst)?;
        Ok(PairwiseDistance {
            src: Soa::new(src),
            dst: Soa::new(dst),
            settings: *settings,
        })
    }

    /// The settings in use.
    pub fn settings(&self) -> &DistanceSettings {
        &self.settings
    }

    /// The residual `c` of the pair and the two endpoint distances `(c, d_src, d_dst)`.
    pub fn residual(&self, i: usize, j: usize) -> (f64, f64, f64) {
        let (s, d) = (&self.src, &self.dst);
        let a = dist(s, i, j);
        let b = dist(d, i, j);
        ((a - b).abs(), a, b)
    }
}

/// `exp(g c²)` with `g = −1/2σ²`, kept `> 0` so that a consistent pair stays an edge even
/// when the weight underflows.
#[inline(always)]
pub(crate) fn gaussian(c: f64, g: f64) -> f64 {
    (c * c * g).exp().max(f64::MIN_POSITIVE)
}

#[inline(always)]
fn dist(s: &Soa, i: usize, j: usize) -> f64 {
    let (dx, dy, dz) = (s.x[j] - s.x[i], s.y[j] - s.y[i], s.z[j] - s.z[i]);
    (dx * dx + dy * dy + dz * dz).sqrt()
}

impl Invariant for PairwiseDistance {
    fn len(&self) -> usize {
        self.src.x.len()
    }

    fn score(&self, i: usize, j: usize) -> f64 {
        let (c, a, b) = self.residual(i, j);
        let st = &self.settings;
        if c <= st.epsilon && a >= st.min_distance && b >= st.min_distance {
            match st.weighting {
                Weighting::Binary => 1.0,
                Weighting::Gaussian { sigma } => gaussian(c, -1.0 / (2.0 * sigma * sigma)),
            }
        } else {
            0.0
        }
    }

    fn score_row(&self, i: usize, j0: usize, out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            unsafe { self.row_avx2(i, j0, out) };
            return;
        }
        self.row(i, j0, out);
    }
}

impl PairwiseDistance {
    /// [`Invariant::score_row`] compiled for AVX2: four square roots per instruction instead
    /// of two. Same operations in the same order (no FMA contraction), so the same bits.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn row_avx2(&self, i: usize, j0: usize, out: &mut [f64]) {
        self.row(i, j0, out);
    }

    #[inline(always)]
    fn row(&self, i: usize, j0: usize, out: &mut [f64]) {
        let (s, d) = (&self.src, &self.dst);
        let n = out.len();
        let (sx, sy, sz) = (&s.x[j0..j0 + n], &s.y[j0..j0 + n], &s.z[j0..j0 + n]);
        let (dx, dy, dz) = (&d.x[j0..j0 + n], &d.y[j0..j0 + n], &d.z[j0..j0 + n]);
        let (pxi, pyi, pzi) = (s.x[i], s.y[i], s.z[i]);
        let (qxi, qyi, qzi) = (d.x[i], d.y[i], d.z[i]);
        let eps = self.settings.epsilon;
        let dmin = self.settings.min_distance;
        match self.settings.weighting {
            Weighting::Binary => {
                // Branch-free body over equal-length slices: the square roots vectorise.
                for k in 0..n {
                    let (ax, ay, az) = (sx[k] - pxi, sy[k] - pyi, sz[k] - pzi);
                    let (bx, by, bz) = (dx[k] - qxi, dy[k] - qyi, dz[k] - qzi);
                    let a = (ax * ax + ay * ay + az * az).sqrt();
                    let b = (bx * bx + by * by + bz * bz).sqrt();
                    let ok = ((a - b).abs() <= eps) & (a >= dmin) & (b >= dmin);
                    out[k] = if ok { 1.0 } else { 0.0 };
                }
            }
            Weighting::Gaussian { sigma } => {
                for k in 0..n {
                    let (ax, ay, az) = (sx[k] - pxi, sy[k] - pyi, sz[k] - pzi);
                    let (bx, by, bz) = (dx[k] - qxi, dy[k] - qyi, dz[k] - qzi);
                    let a = (ax * ax + ay * ay + az * az).sqrt();
                    let b = (bx * bx + by * by + bz * bz).sqrt();
                    let c = (a - b).abs();
                    let ok = (c <= eps) & (a >= dmin) & (b >= dmin);
                    out[k] = if ok { c } else { f64::INFINITY };
                }
                // exp only for the consistent pairs, gathered branch-free (a branch per pair
                // mispredicts at the usual densities, and exp does not vectorise).
                let g = -1.0 / (2.0 * sigma * sigma);
                let mut ks = [0u32; 256];
                let mut cs = [0.0f64; 256];
                for block in out.chunks_mut(256) {
                    let mut cnt = 0usize;
                    for (k, o) in block.iter_mut().enumerate() {
                        ks[cnt] = k as u32;
                        cs[cnt] = *o;
                        cnt += usize::from(o.is_finite());
                        *o = 0.0;
                    }
                    for t in 0..cnt {
                        block[ks[t] as usize] = gaussian(cs[t], g);
                    }
                }
            }
        }
    }
}
