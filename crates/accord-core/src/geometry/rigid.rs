//! [`Rigid`]: a proper rigid transform `p ↦ R p + t` of 3-D space.

use super::GeometryError;
use nalgebra::{Matrix3, Matrix4, Rotation3, Unit, Vector3};

/// A rigid transform `T_target_source`: maps a point expressed in the source frame to the
/// target frame, `p_target = R p_source + t`, with `R` a rotation (`RᵀR = I`, `det R = +1`).
///
/// # Example
/// ```
/// use accord_core::geometry::Rigid;
/// let t_b_a = Rigid::from_axis_angle([0.0, 0.0, 1.0], std::f64::consts::FRAC_PI_2, [1.0, 0.0, 0.0]);
/// let p = t_b_a.apply([1.0, 0.0, 0.0]);
/// assert!((p[0] - 1.0).abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12);
/// let back = t_b_a.inverse().apply(p);
/// assert!((back[0] - 1.0).abs() < 1e-12 && back[1].abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid {
    /// The rotation `R`.
    pub rotation: Matrix3<f64>,
    /// The translation `t`.
    pub translation: Vector3<f64>,
}

impl Default for Rigid {
    fn default() -> Self {
        Rigid::identity()
    }
}

/// Largest deviation from orthonormality accepted by [`Rigid::from_matrix`] (‖RᵀR − I‖∞):
/// ground-truth files print rotations with 6–8 digits, so exact orthonormality cannot be
/// asked for.
pub const RIGID_TOLERANCE: f64 = 1e-4;

impl Rigid {
    /// The identity.
    pub fn identity() -> Rigid {
        Rigid {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// The rotation by `angle` radians about `axis` (any non-zero length), then translation
    /// by `t`.
    pub fn from_axis_angle(axis: [f64; 3], angle: f64, t: [f64; 3]) -> Rigid {
        let axis = Unit::new_normalize(Vector3::from(axis));
        Rigid {
            rotation: *Rotation3::from_axis_angle(&axis, angle).matrix(),
            translation: Vector3::from(t),
        }
    }

    /// The exponential map: rotation vector `omega` (axis × angle, radians) and translation.
    pub fn from_rotation_vector(omega: [f64; 3], t: [f64; 3]) -> Rigid {
        Rigid {
            rotation: *Rotation3::new(Vector3::from(omega)).matrix(),
            translation: Vector3::from(t),
        }
    }

    /// A transform from a homogeneous 4x4 matrix (row-major `m[row][col]`). A rotation block
    /// within [`RIGID_TOLERANCE`] of orthonormal is replaced by the nearest rotation (the
    /// orthogonal polar factor, from its SVD), so the result is exactly rigid.
    ///
    /// # Errors
    /// [`GeometryError::NonFinite`] for NaN/inf entries, [`GeometryError::NotRigid`] if the
    /// last row is not `0 0 0 1` or the rotation block is not orthonormal with determinant
    /// +1 within [`RIGID_TOLERANCE`].
    pub fn from_matrix(m: &[[f64; 4]; 4]) -> Result<Rigid, GeometryError> {
        for (i, row) in m.iter().enumerate() {
            if let Some(j) = row.iter().position(|x| !x.is_finite()) {
                return Err(GeometryError::NonFinite {
                    what: "transform entry (row-major)",
                    index: 4 * i + j,
                });
            }
        }
        if m[3] != [0.0, 0.0, 0.0, 1.0] {
            return Err(GeometryError::NotRigid(format!(
                "the last row is {:?}, expected [0, 0, 0, 1]",
                m[3]
            )));
        }
        let r = Matrix3::from_fn(|i, j| m[i][j]);
        let dev = (r.transpose() * r - Matrix3::identity()).abs().max();
        if dev > RIGID_TOLERANCE {
            return Err(GeometryError::NotRigid(format!(
                "the rotation block is not orthonormal (max |RᵀR − I| = {dev:.3e})"
            )));
        }
        let det = r.determinant();
        if det < 0.0 {
            return Err(GeometryError::NotRigid(format!(
                "the rotation block is a reflection (det = {det:.6})"
            )));
        }
        let svd = r.svd(true, true);
        let rotation = svd.u.unwrap() * svd.v_t.unwrap();
        Ok(Rigid {
            rotation,
            translation: Vector3::new(m[0][3], m[1][3], m[2][3]),
        })
    }

    /// The homogeneous 4x4 matrix, row-major.
    pub fn to_matrix(&self) -> [[f64; 4]; 4] {
        let m = self.to_homogeneous();
        [0, 1, 2, 3].map(|i| [0, 1, 2, 3].map(|j| m[(i, j)]))
    }

    /// The homogeneous 4x4 matrix.
    pub fn to_homogeneous(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        m
    }

    /// `self ∘ other`: with `self = T_c_b` and `other = T_b_a`, the result is `T_c_a`
    /// (apply `other` first).
    pub fn compose(&self, other: &Rigid) -> Rigid {
        Rigid {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// The inverse: `T_a_b` from `T_b_a` (`Rᵀ`, `−Rᵀt`).
    pub fn inverse(&self) -> Rigid {
        let rt = self.rotation.transpose();
        Rigid {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// `R p + t`.
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let q = self.rotation * Vector3::from(p) + self.translation;
        [q.x, q.y, q.z]
    }

    /// `R p + t` for each point.
    pub fn apply_all(&self, points: &[[f64; 3]]) -> Vec<[f64; 3]> {
        points.iter().map(|&p| self.apply(p)).collect()
    }

    /// The rotation angle of `R`, in radians, in `[0, π]`.
    pub fn angle(&self) -> f64 {
        rotation_angle(&self.rotation)
    }
}

/// The angle of a rotation matrix, in radians in `[0, π]`, as
/// `atan2(‖axial(R − Rᵀ)‖, (tr R − 1)/2)`: accurate near 0 and π, where `acos` of the
/// trace loses half the digits.
pub fn rotation_angle(r: &Matrix3<f64>) -> f64 {
    let s = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    )
    .norm()
        / 2.0;
    let c = (r.trace() - 1.0) / 2.0;
    s.atan2(c)
}
