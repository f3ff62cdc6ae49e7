//! The point + normal invariant (the point-pair feature of Drost et al., as used for
//! oriented-point associations by CLIPPER's point/normal and plane invariants).

use super::distance::gaussian;
use super::{check_associations, check_finite, check_nonneg, ConsistencyError, Invariant, Soa};

/// Settings of [`PointNormal`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointNormalSettings {
    /// ε, the largest accepted distance residual (units of the points, finite, `>= 0`).
    pub epsilon: f64,
    /// The largest accepted difference of each of the three angles, in radians
    /// (finite, `>= 0`). No default.
    pub max_angle: f64,
    /// Pairs closer than this in either cloud are not edges. Default `0.0`; finite, `>= 0`.
    /// Coincident endpoints (distance 0) are never edges: their angles are undefined.
    pub min_distance: f64,
    /// Whether the normals are consistently oriented in both clouds (default `true`). When
    /// `false`, the sign of each normal is ignored: the angles are taken between lines, in
    /// `[0, π/2]`.
    pub oriented: bool,
    /// `Some((σ, σ_θ))` weights a consistent pair
    /// `exp(−c²/2σ²) · Π_k exp(−Δ_k²/2σ_θ²)` (CLIPPER's product of Gaussians); `None`
    /// (default) gives binary weights. Both must be finite and `> 0`.
    pub sigmas: Option<(f64, f64)>,
}

impl PointNormalSettings {
    /// Binary test with thresholds `epsilon` (distance) and `max_angle` (radians).
    pub fn binary(epsilon: f64, max_angle: f64) -> PointNormalSettings {
        PointNormalSettings {
            epsilon,
            max_angle,
            min_distance: 0.0,
            oriented: true,
            sigmas: None,
        }
    }

    /// Checks the ranges documented on the fields.
    ///
    /// # Errors
    /// [`ConsistencyError::InvalidSetting`] naming the first bad field.
    pub fn validate(&self) -> Result<(), ConsistencyError> {
        check_nonneg("epsilon", self.epsilon, false)?;
        check_nonneg("max_angle", self.max_angle, false)?;
        check_nonneg("min_distance", self.min_distance, false)?;
        if let Some((s, st)) = self.sigmas {
            check_nonneg("sigma", s, true)?;
            check_nonneg("sigma_angle", st, true)?;
        }
        Ok(())
    }
}

/// Oriented-point associations `(p_i, n_i) ↔ (q_i, m_i)`.
///
/// For the pair `(i, j)` in one cloud, with `u = p_j − p_i` and `d = ‖u‖`, the invariant is
/// the point-pair feature `(d, α₁, α₂, α₃)`:
/// `α₁ = ∠(n_i, u)`, `α₂ = ∠(n_j, u)`, `α₃ = ∠(n_i, n_j)` (each in `[0, π]`, via `acos` of
/// the clamped cosine; with `oriented = false`, of its absolute value, so in `[0, π/2]`).
/// All four are preserved by a rigid motion. The pair is consistent iff
/// `|d_p − d_q| ≤ ε`, `|α_k^p − α_k^q| ≤ max_angle` for `k = 1, 2, 3`, both distances are
/// `≥ min_distance` and `> 0`.
///
/// Normals are normalised on construction; a zero normal is an error.
///
/// # Example
/// ```
/// use accord_core::consistency::{Invariant, PointNormal, PointNormalSettings};
/// let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
/// let n = [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]];
/// // the target is the source rotated 90° about x: distances and angles agree
/// let q = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
/// let m = [[0.0, -1.0, 0.0], [0.0, -1.0, 0.0]];
/// let s = PointNormalSettings::binary(0.01, 0.05);
/// assert_eq!(PointNormal::new(&p, &n, &q, &m, &s).unwrap().score(0, 1), 1.0);
/// // tilt one target normal by 90°: α₂ and α₃ now differ
/// let m2 = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0]];
/// assert_eq!(PointNormal::new(&p, &n, &q, &m2, &s).unwrap().score(0, 1), 0.0);
/// ```
#[derive(Clone, Debug)]
pub struct PointNormal {
    p: Soa,
    n: Soa,
    q: Soa,
    m: Soa,
    settings: PointNormalSettings,
}

fn unit_normals(
    what: &'static str,
    normals: &[[f64; 3]],
) -> Result<Vec<[f64; 3]>, ConsistencyError> {
    check_finite(what, normals)?;
    normals
        .iter()
        .enumerate()
        .map(|(index, v)| {
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if l > 0.0 {
                Ok([v[0] / l, v[1] / l, v[2] / l])
            } else {
                Err(ConsistencyError::ZeroNormal { what, index })
            }
        })
        .collect()
}

/// The three angles and the distance of the pair `(i, j)` in one cloud.
#[inline(always)]
fn ppf(p: &Soa, n: &Soa, i: usize, j: usize, oriented: bool) -> (f64, [f64; 3]) {
    let u = [p.x[j] - p.x[i], p.y[j] - p.y[i], p.z[j] - p.z[i]];
    let d = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let ni = [n.x[i], n.y[i], n.z[i]];
    let nj = [n.x[j], n.y[j], n.z[j]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let inv = if d > 0.0 { 1.0 / d } else { 0.0 };
    let c = [dot(ni, u) * inv, dot(nj, u) * inv, dot(ni, nj)];
    let ang = |x: f64| {
        let x = if oriented { x } else { x.abs() };
        x.clamp(-1.0, 1.0).acos()
    };
    (d, [ang(c[0]), ang(c[1]), ang(c[2])])
}

impl PointNormal {
    /// The invariant over `(points_src[i], normals_src[i]) ↔ (points_dst[i], normals_dst[i])`.
    ///
    /// # Errors
    /// [`ConsistencyError::LengthMismatch`], [`ConsistencyError::TooFew`],
    /// [`ConsistencyError::NonFinite`], [`ConsistencyError::ZeroNormal`], an invalid setting.
    pub fn new(
        points_src: &[[f64; 3]],
        normals_src: &[[f64; 3]],
        points_dst: &[[f64; 3]],
        normals_dst: &[[f64; 3]],
        settings: &PointNormalSettings,
    ) -> Result<PointNormal, ConsistencyError> {
        settings.validate()?;
        check_associations(points_src, points_dst)?;
        for (what, v) in [
            ("source normals", normals_src),
            ("target normals", normals_dst),
        ] {
            if v.len() != points_src.len() {
                return Err(ConsistencyError::LengthMismatch {
                    what,
                    left: v.len(),
                    right: points_src.len(),
                });
            }
        }
        Ok(PointNormal {
            p: Soa::new(points_src),
            n: Soa::new(&unit_normals("source normals", normals_src)?),
            q: Soa::new(points_dst),
            m: Soa::new(&unit_normals("target normals", normals_dst)?),
            settings: *settings,
        })
    }
}

impl Invariant for PointNormal {
    fn len(&self) -> usize {
        self.p.x.len()
    }

    fn score(&self, i: usize, j: usize) -> f64 {
        let st = &self.settings;
        let (dp, ap) = ppf(&self.p, &self.n, i, j, st.oriented);
        let (dq, aq) = ppf(&self.q, &self.m, i, j, st.oriented);
        let c = (dp - dq).abs();
        let delta = [
            (ap[0] - aq[0]).abs(),
            (ap[1] - aq[1]).abs(),
            (ap[2] - aq[2]).abs(),
        ];
        let dmin = st.min_distance;
        let ok = c <= st.epsilon
            && delta.iter().all(|&x| x <= st.max_angle)
            && dp >= dmin
            && dq >= dmin
            && dp > 0.0
            && dq > 0.0;
        if !ok {
            return 0.0;
        }
        match st.sigmas {
            None => 1.0,
            Some((s, sa)) => {
                let ga = -1.0 / (2.0 * sa * sa);
                let g = -1.0 / (2.0 * s * s);
                (gaussian(c, g) * delta.iter().map(|&x| gaussian(x, ga)).product::<f64>())
                    .max(f64::MIN_POSITIVE)
            }
        }
    }
}
