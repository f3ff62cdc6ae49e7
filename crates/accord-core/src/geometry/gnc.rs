//! Robust refinement of a rigid transform on putative correspondences by graduated
//! non-convexity with a truncated-least-squares cost (GNC-TLS).
//!
//! Follows Yang, Antonante, Tzoumas & Carlone, "Graduated Non-Convexity for Robust Spatial
//! Perception: From Non-Minimal Solvers to Global Outlier Rejection", RA-L 2020 (Sec. IV and
//! Prop. 3 for the TLS weight update), as used by TEASER++ (Yang, Shi & Carlone, T-RO 2021,
//! `GNCTLSRotationSolver`), here on the full rigid residual `rᵢ = ‖dᵢ − (R sᵢ + t)‖` with the
//! weighted closed form of [`procrustes`](super::procrustes) as the non-minimal solver.
//!
//! Choices (documented because the papers leave them open):
//! - Start: the given `T0`, else the unweighted least-squares fit on all pairs.
//! - `μ₀ = c̄² / (2 r²ₘₐₓ − c̄²)` from the start's residuals (Yang et al. Remark 5); if every
//!   residual is already within `c̄`, the answer is the least-squares fit on all pairs.
//! - Warm start: with a given `T0`, `μ₀` is at least `1 / (b² − 1)`, `b` =
//!   [`GncSettings::warm_start_bound`], so pairs farther than `b c̄` from `T0`'s prediction
//!   have weight 0 from the first iteration. Without this, a start among 96 % outliers is
//!   forgotten at once (the first, almost convex, step is the least-squares fit on
//!   everything); measured on the 3DMatch pair of MAC: RE 83° without, see the tests with.
//! - Each iteration: TLS weights from the current residuals and `μ`, weighted fit, `μ ← κ μ`
//!   (`κ` = [`GncSettings::gnc_factor`], 1.4 as TEASER++).
//! - Stop when the weighted cost `Σ wᵢ rᵢ²` changes by less than
//!   `cost_threshold · c̄²` (TEASER++'s rule, made unit-free), or when the weights are binary
//!   and unchanged (a fixed point of TLS), or after `max_iterations` (then `converged` is
//!   false).
//! - Finish: one least-squares fit on the pairs with `rᵢ ≤ c̄` under the GNC estimate
//!   (weights are binary at convergence, so this only removes the residual effect of the
//!   last `μ`); these pairs are the reported inliers.

use super::procrustes::{check_pairs, fit};
use super::{GeometryError, Rigid};
use crate::monitor::Monitor;
use nalgebra::Vector3;
use std::time::Instant;

/// Settings of [`refine_gnc`].
#[derive(Clone, Debug, PartialEq)]
pub struct GncSettings {
    /// `c̄`: the largest residual of an inlier, in the points' units. No default (it depends
    /// on the data's scale and noise); > 0 and finite.
    pub noise_bound: f64,
    /// Factor `κ` by which `μ` grows each iteration. Default 1.4; > 1.
    pub gnc_factor: f64,
    /// Most GNC iterations. Default 100; at least 1.
    pub max_iterations: usize,
    /// Convergence threshold on the change of the weighted cost, relative to `c̄²`.
    /// Default 1e-6; ≥ 0.
    pub cost_threshold: f64,
    /// With a start `T0`: pairs farther than this many noise bounds from `T0`'s prediction
    /// start with weight 0 (see the module documentation). Default 5; > 1 (may be
    /// infinite: no warm start).
    pub warm_start_bound: f64,
}

impl GncSettings {
    /// The defaults with the given noise bound.
    pub fn new(noise_bound: f64) -> GncSettings {
        GncSettings {
            noise_bound,
            gnc_factor: 1.4,
            max_iterations: 100,
            cost_threshold: 1e-6,
            warm_start_bound: 5.0,
        }
    }

    /// Checks every field against its documented range.
    ///
    /// # Errors
    /// [`GeometryError::InvalidSetting`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let bad = |name, value: String, expected| {
            Err(GeometryError::InvalidSetting {
                name,
                value,
                expected,
            })
        };
        if !(self.noise_bound.is_finite() && self.noise_bound > 0.0) {
            return bad(
                "noise_bound",
                self.noise_bound.to_string(),
                "finite and > 0",
            );
        }
        if !(self.gnc_factor.is_finite() && self.gnc_factor > 1.0) {
            return bad("gnc_factor", self.gnc_factor.to_string(), "finite and > 1");
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", "0".into(), ">= 1");
        }
        if !(self.cost_threshold.is_finite() && self.cost_threshold >= 0.0) {
            return bad(
                "cost_threshold",
                self.cost_threshold.to_string(),
                "finite and >= 0",
            );
        }
        if self.warm_start_bound.is_nan() || self.warm_start_bound <= 1.0 {
            return bad("warm_start_bound", self.warm_start_bound.to_string(), "> 1");
        }
        Ok(())
    }
}

/// The outcome of [`refine_gnc`].
#[derive(Clone, Debug, PartialEq)]
pub struct GncResult {
    /// The estimate `T_target_source`.
    pub transform: Rigid,
    /// Indices of the pairs with residual ≤ `noise_bound` under `transform`, increasing.
    pub inliers: Vec<usize>,
    /// The final GNC weights, in `[0, 1]`, one per pair.
    pub weights: Vec<f64>,
    /// GNC iterations run.
    pub iterations: usize,
    /// Whether a stop rule other than `max_iterations` ended the loop.
    pub converged: bool,
    /// The TLS cost `Σ min(rᵢ², c̄²)` of `transform`.
    pub cost: f64,
    /// Wall-clock time.
    pub seconds: f64,
}

fn residuals2(t: &Rigid, src: &[[f64; 3]], dst: &[[f64; 3]]) -> Vec<f64> {
    src.iter()
        .zip(dst)
        .map(|(s, d)| (Vector3::from(t.apply(*s)) - Vector3::from(*d)).norm_squared())
        .collect()
}

/// TLS weight of Yang et al. 2020, Prop. 3, for squared residual `r2`, `c2 = c̄²`.
fn tls_weight(r2: f64, c2: f64, mu: f64) -> f64 {
    if r2 >= (mu + 1.0) / mu * c2 {
        0.0
    } else if r2 <= mu / (mu + 1.0) * c2 {
        1.0
    } else {
        (c2 * mu * (mu + 1.0) / r2).sqrt() - mu
    }
}

/// Refines `T_target_source` on putative pairs `dst[i] ≈ T src[i]`, most of which may be
/// outliers, by GNC-TLS (see the module documentation for the schedule and stop rules).
///
/// # Arguments
/// - `src`, `dst`: the pairs.
/// - `t0`: the start, e.g. from a clique of consistent pairs; `None`: least squares on all.
///
/// # Errors
/// [`GeometryError::InvalidSetting`], the input errors of
/// [`estimate_rigid`](super::estimate_rigid), and [`GeometryError::TooFew`] /
/// [`GeometryError::Degenerate`] if the pairs GNC keeps (or the final inliers) do not
/// determine a transform.
///
/// # Complexity
/// O(n) per iteration, at most `max_iterations` iterations.
///
/// # Example
/// ```
/// use accord_core::geometry::{refine_gnc, GncSettings, Rigid};
/// let truth = Rigid::from_axis_angle([0.0, 0.0, 1.0], 0.5, [1.0, 0.0, 0.0]);
/// let mut src: Vec<[f64; 3]> = (0..20).map(|i| [i as f64, (i * i % 7) as f64, (i % 3) as f64]).collect();
/// let mut dst = truth.apply_all(&src);
/// dst[3] = [100.0, 0.0, 0.0]; // an outlier
/// let r = refine_gnc(&src, &dst, None, &GncSettings::new(0.01)).unwrap();
/// assert!(!r.inliers.contains(&3) && r.inliers.len() == 19);
/// assert!((r.transform.rotation - truth.rotation).abs().max() < 1e-9);
/// ```
pub fn refine_gnc(
    src: &[[f64; 3]],
    dst: &[[f64; 3]],
    t0: Option<&Rigid>,
    settings: &GncSettings,
) -> Result<GncResult, GeometryError> {
    refine_gnc_monitored(src, dst, t0, settings, &Monitor::new())
}

/// [`refine_gnc`] that gives up with [`GeometryError::Stopped`] when `monitor` is stopped
/// (polled before every iteration).
///
/// # Errors
/// As [`refine_gnc`], and [`GeometryError::Stopped`].
pub fn refine_gnc_monitored(
    src: &[[f64; 3]],
    dst: &[[f64; 3]],
    t0: Option<&Rigid>,
    settings: &GncSettings,
    monitor: &Monitor,
) -> Result<GncResult, GeometryError> {
    let start = Instant::now();
    settings.validate()?;
    check_pairs(src, dst)?;
    let c2 = settings.noise_bound * settings.noise_bound;
    let n = src.len();
    let mut t = match t0 {
        Some(t) => *t,
        None => fit(src, dst, |_| 1.0)?,
    };
    let mut r2 = residuals2(&t, src, dst);
    let max_r2 = r2.iter().copied().fold(0.0, f64::max);
    let mut weights = vec![1.0; n];
    let mut iterations = 0;
    let mut converged = true;
    if max_r2 > c2 {
        converged = false;
        let mut mu = c2 / (2.0 * max_r2 - c2);
        if t0.is_some() {
            let b2 = settings.warm_start_bound * settings.warm_start_bound;
            mu = mu.max(1.0 / (b2 - 1.0));
        }
        let mut prev_cost = f64::INFINITY;
        while iterations < settings.max_iterations {
            if monitor.is_stopped() {
                return Err(GeometryError::Stopped);
            }
            iterations += 1;
            let mut binary_unchanged = true;
            for (w, &r) in weights.iter_mut().zip(&r2) {
                let new = tls_weight(r, c2, mu);
                binary_unchanged &= (new == 0.0 || new == 1.0) && new == *w;
                *w = new;
            }
            t = fit(src, dst, |i| weights[i])?;
            r2 = residuals2(&t, src, dst);
            let cost: f64 = weights.iter().zip(&r2).map(|(w, r)| w * r).sum();
            if (cost - prev_cost).abs() < settings.cost_threshold * c2 || binary_unchanged {
                converged = true;
                break;
            }
            prev_cost = cost;
            mu *= settings.gnc_factor;
        }
    }
    let mask: Vec<bool> = r2.iter().map(|&r| r <= c2).collect();
    t = fit(src, dst, |i| if mask[i] { 1.0 } else { 0.0 })?;
    r2 = residuals2(&t, src, dst);
    let inliers = (0..n).filter(|&i| r2[i] <= c2).collect();
    let cost = r2.iter().map(|&r| r.min(c2)).sum();
    Ok(GncResult {
        transform: t,
        inliers,
        weights,
        iterations,
        converged,
        cost,
        seconds: start.elapsed().as_secs_f64(),
    })
}
