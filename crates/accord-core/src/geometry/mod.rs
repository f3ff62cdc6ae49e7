//! Rigid geometry: the [`Rigid`] transform type, closed-form weighted alignment
//! ([`estimate_rigid`]), robust refinement on correspondences ([`refine_gnc`]), RANSAC on
//! correspondences ([`ransac`]), ICP on full clouds ([`refine_icp`]) and evaluation against
//! ground truth ([`rotation_error_deg`], [`translation_error`], [`SuccessCriteria`]).
//!
//! Frames are named: a [`Rigid`] `T_target_source` maps source points into the target frame.

mod error;
mod eval;
mod gnc;
mod icp;
mod procrustes;
mod ransac;
mod rigid;

pub use error::GeometryError;
pub use eval::{rotation_error_deg, translation_error, SuccessCriteria};
pub use gnc::{refine_gnc, refine_gnc_monitored, GncResult, GncSettings};
pub use icp::{refine_icp, refine_icp_monitored, IcpMethod, IcpResult, IcpSettings};
pub use procrustes::estimate_rigid;
pub use ransac::{ransac, ransac_monitored, RansacResult, RansacSettings};
pub use rigid::{rotation_angle, Rigid, RIGID_TOLERANCE};
