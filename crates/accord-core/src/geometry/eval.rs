//! Evaluation of an estimated transform against ground truth, with the success rules of
//! the registration benchmarks.

use super::Rigid;

/// The rotation error in degrees: the angle of `R_estᵀ R_gt`, in `[0, 180]`.
///
/// # Example
/// ```
/// use accord_core::geometry::{rotation_error_deg, Rigid};
/// let a = Rigid::from_axis_angle([0.0, 0.0, 1.0], 0.1, [0.0; 3]);
/// let b = Rigid::from_axis_angle([0.0, 0.0, 1.0], 0.3, [0.0; 3]);
/// assert!((rotation_error_deg(&a, &b) - 0.2f64.to_degrees()).abs() < 1e-9);
/// ```
pub fn rotation_error_deg(estimate: &Rigid, truth: &Rigid) -> f64 {
    super::rigid::rotation_angle(&(estimate.rotation.transpose() * truth.rotation)).to_degrees()
}

/// The translation error `‖t_est − t_gt‖`, in the transforms' units.
pub fn translation_error(estimate: &Rigid, truth: &Rigid) -> f64 {
    (estimate.translation - truth.translation).norm()
}

/// Thresholds of a successful registration: rotation error below `max_rotation_deg` and
/// translation error below `max_translation` (strictly).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuccessCriteria {
    /// Largest rotation error, degrees.
    pub max_rotation_deg: f64,
    /// Largest translation error, in the transforms' units (metres for the presets).
    pub max_translation: f64,
}

impl SuccessCriteria {
    /// 3DMatch / 3DLoMatch: RE < 15°, TE < 30 cm (as in PointDSC, Bai et al. CVPR 2021, and
    /// MAC, Zhang et al. CVPR 2023).
    pub const THREEDMATCH: SuccessCriteria = SuccessCriteria {
        max_rotation_deg: 15.0,
        max_translation: 0.30,
    };
    /// Outdoor LiDAR (KITTI): RE < 5°, TE < 60 cm (same papers).
    pub const LIDAR: SuccessCriteria = SuccessCriteria {
        max_rotation_deg: 5.0,
        max_translation: 0.60,
    };
    /// Stanford bunny scans: RE < 5°, TE < 1 cm.
    pub const BUNNY: SuccessCriteria = SuccessCriteria {
        max_rotation_deg: 5.0,
        max_translation: 0.01,
    };

    /// The preset named `"3dmatch"`, `"lidar"` (alias `"kitti"`) or `"bunny"`.
    pub fn preset(name: &str) -> Option<SuccessCriteria> {
        match name.to_ascii_lowercase().as_str() {
            "3dmatch" | "3dlomatch" => Some(Self::THREEDMATCH),
            "lidar" | "kitti" => Some(Self::LIDAR),
            "bunny" => Some(Self::BUNNY),
            _ => None,
        }
    }

    /// Whether `estimate` is within both thresholds of `truth`.
    pub fn success(&self, estimate: &Rigid, truth: &Rigid) -> bool {
        rotation_error_deg(estimate, truth) < self.max_rotation_deg
            && translation_error(estimate, truth) < self.max_translation
    }
}
