//! Closed-form weighted least-squares rigid alignment of corresponding points.
//!
//! Minimises `Σ wᵢ ‖R sᵢ + t − dᵢ‖²` over rotations `R` and translations `t`. The solution is
//! the SVD of the weighted cross-covariance (Arun, Huang & Blostein, "Least-Squares Fitting of
//! Two 3-D Point Sets", TPAMI 1987), with the reflection guard of Umeyama ("Least-Squares
//! Estimation of Transformation Parameters Between Two Point Patterns", TPAMI 1991, eq. 39–40):
//! `R = V diag(1, 1, det(V Uᵀ)) Uᵀ`, so `R` is always a proper rotation. Horn's quaternion
//! method (JOSA A 1987) gives the same minimiser.

use super::{GeometryError, Rigid};
use nalgebra::{Matrix3, Vector3};

/// Relative size under which a second principal variance (or singular value of the
/// cross-covariance) counts as zero: the configuration is collinear.
const DEGENERACY: f64 = 1e-12;

/// The rigid transform `T_target_source` minimising `Σ wᵢ ‖R srcᵢ + t − dstᵢ‖²`.
///
/// # Arguments
/// - `src`, `dst`: corresponding points, `dst[i] ≈ T src[i]`.
/// - `weights`: one positive weight per pair; `None` for all ones.
///
/// # Errors
/// [`GeometryError::LengthMismatch`] if the lengths differ, [`GeometryError::TooFew`] for
/// fewer than 3 pairs, [`GeometryError::NonFinite`] for a NaN/inf coordinate or weight,
/// [`GeometryError::NonPositiveWeight`], [`GeometryError::Degenerate`] if the points are all
/// coincident or collinear (the rotation about their line is then undetermined) in either
/// cloud.
///
/// # Complexity
/// O(n) time, O(1) extra memory.
///
/// # Example
/// ```
/// use accord_core::geometry::{estimate_rigid, Rigid};
/// let truth = Rigid::from_axis_angle([1.0, 2.0, 3.0], 0.7, [0.5, -1.0, 2.0]);
/// let src = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
/// let dst = truth.apply_all(&src);
/// let est = estimate_rigid(&src, &dst, None).unwrap();
/// assert!((est.rotation - truth.rotation).abs().max() < 1e-12);
/// ```
pub fn estimate_rigid(
    src: &[[f64; 3]],
    dst: &[[f64; 3]],
    weights: Option<&[f64]>,
) -> Result<Rigid, GeometryError> {
    check_pairs(src, dst)?;
    if let Some(w) = weights {
        if w.len() != src.len() {
            return Err(GeometryError::LengthMismatch {
                what: "weights and points",
                left: w.len(),
                right: src.len(),
            });
        }
        if let Some(index) = w.iter().position(|x| !x.is_finite()) {
            return Err(GeometryError::NonFinite {
                what: "weight",
                index,
            });
        }
        if let Some(index) = w.iter().position(|&x| x <= 0.0) {
            return Err(GeometryError::NonPositiveWeight {
                index,
                value: w[index],
            });
        }
    }
    fit(src, dst, |i| weights.map_or(1.0, |w| w[i]))
}

/// Checks lengths, count and finiteness of two corresponding point lists.
pub(crate) fn check_pairs(src: &[[f64; 3]], dst: &[[f64; 3]]) -> Result<(), GeometryError> {
    if src.len() != dst.len() {
        return Err(GeometryError::LengthMismatch {
            what: "source and target points",
            left: src.len(),
            right: dst.len(),
        });
    }
    if src.len() < 3 {
        return Err(GeometryError::TooFew {
            what: "point pairs for a rigid transform",
            needed: 3,
            found: src.len(),
        });
    }
    check_finite(src, "source point")?;
    check_finite(dst, "target point")
}

/// [`GeometryError::NonFinite`] for the first point with a NaN/inf coordinate.
pub(crate) fn check_finite(points: &[[f64; 3]], what: &'static str) -> Result<(), GeometryError> {
    match points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        Some(index) => Err(GeometryError::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// The weighted fit on checked input; weights may be zero (GNC), but their sum must be
/// positive and at least 3 must be positive.
pub(crate) fn fit(
    src: &[[f64; 3]],
    dst: &[[f64; 3]],
    weight: impl Fn(usize) -> f64,
) -> Result<Rigid, GeometryError> {
    let mut total = 0.0;
    let mut positive = 0;
    let mut cs = Vector3::zeros();
    let mut cd = Vector3::zeros();
    for i in 0..src.len() {
        let w = weight(i);
        if w > 0.0 {
            positive += 1;
            total += w;
            cs += w * Vector3::from(src[i]);
            cd += w * Vector3::from(dst[i]);
        }
    }
    if positive < 3 {
        return Err(GeometryError::TooFew {
            what: "point pairs with positive weight",
            needed: 3,
            found: positive,
        });
    }
    cs /= total;
    cd /= total;
    // H = Σ w s̃ d̃ᵀ (Arun eq. 11) and the source scatter, for the degeneracy test.
    let mut h = Matrix3::zeros();
    let mut scatter_s = Matrix3::zeros();
    let mut scatter_d = Matrix3::zeros();
    for i in 0..src.len() {
        let w = weight(i);
        if w > 0.0 {
            let s = Vector3::from(src[i]) - cs;
            let d = Vector3::from(dst[i]) - cd;
            h += w * s * d.transpose();
            scatter_s += w * s * s.transpose();
            scatter_d += w * d * d.transpose();
        }
    }
    for (scatter, which) in [(scatter_s, "source"), (scatter_d, "target")] {
        let mut ev = scatter.symmetric_eigenvalues();
        ev.as_mut_slice().sort_by(|a, b| b.total_cmp(a));
        let centroid = if which == "source" { cs } else { cd };
        // Coincident: the spread is at rounding level of the coordinates.
        let floor = (1e-10 * (1.0 + centroid.norm())).powi(2) * total;
        if ev[0] <= floor {
            return Err(GeometryError::Degenerate(format!(
                "all {which} points coincide"
            )));
        }
        if ev[1] <= DEGENERACY * ev[0] {
            return Err(GeometryError::Degenerate(format!(
                "the {which} points are collinear; the rotation about their line is undetermined"
            )));
        }
    }
    let svd = h.svd(true, true);
    let (u, v_t) = (svd.u.unwrap(), svd.v_t.unwrap());
    let v = v_t.transpose();
    let mut sigma = svd.singular_values;
    sigma.as_mut_slice().sort_by(|a, b| b.total_cmp(a));
    if sigma[1] <= DEGENERACY.sqrt() * sigma[0] {
        return Err(GeometryError::Degenerate(
            "the cross-covariance has rank < 2; the correspondences do not determine a rotation"
                .into(),
        ));
    }
    // Umeyama's guard: flip the axis of the smallest singular value if V Uᵀ is a reflection
    // (nalgebra's SVD does not sort the values, so find that axis).
    let d = (v * u.transpose()).determinant().signum();
    let sv = &svd.singular_values;
    let smallest = (0..3).min_by(|&a, &b| sv[a].total_cmp(&sv[b])).unwrap();
    let mut guard = Matrix3::identity();
    guard[(smallest, smallest)] = d;
    let rotation = v * guard * u.transpose();
    Ok(Rigid {
        rotation,
        translation: cd - rotation * cs,
    })
}
