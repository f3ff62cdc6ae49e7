//! Iterative closest point on full clouds: point-to-plane (Chen & Medioni, "Object Modelling
//! by Registration of Multiple Range Images", 1992, linearised as in Low, "Linear Least-Squares
//! Optimization for Point-to-Plane ICP Surface Registration", TR04-004, 2004) when target
//! normals are given, point-to-point (Besl & McKay, "A Method for Registration of 3-D Shapes",
//! TPAMI 1992, with the closed form of [`procrustes`](super::procrustes)) otherwise.
//!
//! Nearest neighbours come from a k-d tree of the target (`kiddo`'s `ImmutableKdTree`),
//! queried in parallel; correspondences farther than `max_correspondence_distance` are
//! rejected. Sums are accumulated per fixed chunk of source points and the chunks added in
//! order, so the result does not depend on the number of threads.

use super::procrustes::{check_finite, fit};
use super::{GeometryError, Rigid};
use crate::monitor::Monitor;
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use kiddo::SquaredEuclidean;
use nalgebra::{Matrix6, Vector3, Vector6};
use rayon::prelude::*;
use std::time::Instant;

/// Points per chunk of the parallel passes.
const CHUNK: usize = 2048;

/// Which ICP cost to minimise.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IcpMethod {
    /// `Σ ((T pᵢ − qᵢ) · nᵢ)²` with target normals `nᵢ`.
    PointToPlane,
    /// `Σ ‖T pᵢ − qᵢ‖²`.
    PointToPoint,
}

/// Settings of [`refine_icp`].
#[derive(Clone, Debug, PartialEq)]
pub struct IcpSettings {
    /// Pairs whose nearest neighbour is farther than this are ignored, in the clouds' units.
    /// No default (it depends on the scale and the initial error); > 0 (may be infinite).
    pub max_correspondence_distance: f64,
    /// Most iterations. Default 50; at least 1.
    pub max_iterations: usize,
    /// Converged when an iteration's rotation increment is below this, in radians, and its
    /// translation increment below `translation_tolerance`. Default 1e-5 (0.0006°); ≥ 0.
    pub rotation_tolerance: f64,
    /// See `rotation_tolerance`; in the clouds' units. Default 1e-5 (10 µm for metres); ≥ 0.
    pub translation_tolerance: f64,
    /// Worker threads for the nearest-neighbour queries; `None`: the current rayon pool.
    pub threads: Option<usize>,
}

impl IcpSettings {
    /// The defaults with the given correspondence distance.
    pub fn new(max_correspondence_distance: f64) -> IcpSettings {
        IcpSettings {
            max_correspondence_distance,
            max_iterations: 50,
            rotation_tolerance: 1e-5,
            translation_tolerance: 1e-5,
            threads: None,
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
        let d = self.max_correspondence_distance;
        if d.is_nan() || d <= 0.0 {
            return bad("max_correspondence_distance", d.to_string(), "> 0");
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", "0".into(), ">= 1");
        }
        for (name, v) in [
            ("rotation_tolerance", self.rotation_tolerance),
            ("translation_tolerance", self.translation_tolerance),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v.to_string(), "finite and >= 0");
            }
        }
        if self.threads == Some(0) {
            return bad("threads", "0".into(), ">= 1 (or None)");
        }
        Ok(())
    }
}

/// The outcome of [`refine_icp`].
#[derive(Clone, Debug, PartialEq)]
pub struct IcpResult {
    /// The estimate `T_target_source`.
    pub transform: Rigid,
    /// The cost minimised.
    pub method: IcpMethod,
    /// Iterations run.
    pub iterations: usize,
    /// Whether the increments fell below the tolerances before `max_iterations`.
    pub converged: bool,
    /// Source points with a target neighbour within the distance under `transform`.
    pub correspondences: usize,
    /// `correspondences / source points`.
    pub fitness: f64,
    /// Root mean square of the point-to-point distances of those correspondences.
    pub rmse: f64,
    /// Wall-clock time (including building the k-d tree).
    pub seconds: f64,
}

/// Squared distance and index of the nearest target point of each source point under `t`, or
/// `None` beyond `max2`.
fn correspond(
    tree: &ImmutableKdTree<f64, u64, 3, 32>,
    source: &[[f64; 3]],
    t: &Rigid,
    max2: f64,
    monitor: &Monitor,
) -> Result<Vec<Option<(f64, usize)>>, GeometryError> {
    let pairs = source
        .par_iter()
        .with_min_len(CHUNK)
        .map(|&p| {
            if monitor.is_stopped() {
                return None; // the result is discarded below
            }
            let nn = tree.nearest_one::<SquaredEuclidean>(&t.apply(p));
            (nn.distance <= max2).then_some((nn.distance, nn.item as usize))
        })
        .collect();
    if monitor.is_stopped() {
        return Err(GeometryError::Stopped);
    }
    Ok(pairs)
}

/// Refines `T_target_source` so that `source`, mapped into the target frame, lies on
/// `target`, starting from `t0`.
///
/// Point-to-plane when `target_normals` is given (unit normals, one per target point),
/// point-to-point otherwise. Each iteration matches every source point to its nearest target
/// point, drops pairs farther than the distance, solves the linearised cost for an increment
/// `ΔT` (Low 2004, eq. 8–10, via a 6×6 solve; Cholesky, with an SVD pseudo-inverse when the
/// geometry leaves directions unconstrained, e.g. a plane) or the closed form, and sets
/// `T ← ΔT ∘ T`.
///
/// # Errors
/// [`GeometryError::InvalidSetting`], [`GeometryError::NonFinite`] for NaN/inf points or
/// normals, [`GeometryError::LengthMismatch`] for normals of the wrong length,
/// [`GeometryError::TooFew`] for an empty target or when fewer than 3 (point-to-point) or 6
/// (point-to-plane) pairs are within the distance, [`GeometryError::Degenerate`] when the
/// matched points do not determine the point-to-point increment,
/// [`GeometryError::ThreadPool`].
///
/// # Complexity
/// O(m log m) to build the tree over `m` target points, then O(n log m) per iteration.
pub fn refine_icp(
    source: &[[f64; 3]],
    target: &[[f64; 3]],
    target_normals: Option<&[[f64; 3]]>,
    t0: &Rigid,
    settings: &IcpSettings,
) -> Result<IcpResult, GeometryError> {
    refine_icp_monitored(
        source,
        target,
        target_normals,
        t0,
        settings,
        &Monitor::new(),
    )
}

/// [`refine_icp`] that gives up with [`GeometryError::Stopped`] when `monitor` is stopped
/// (polled for every source point while matching, so within one point's nearest-neighbour
/// query; building the target's tree is not interrupted).
///
/// # Errors
/// As [`refine_icp`], and [`GeometryError::Stopped`].
pub fn refine_icp_monitored(
    source: &[[f64; 3]],
    target: &[[f64; 3]],
    target_normals: Option<&[[f64; 3]]>,
    t0: &Rigid,
    settings: &IcpSettings,
    monitor: &Monitor,
) -> Result<IcpResult, GeometryError> {
    let start = Instant::now();
    settings.validate()?;
    check_finite(source, "source point")?;
    check_finite(target, "target point")?;
    if let Some(normals) = target_normals {
        if normals.len() != target.len() {
            return Err(GeometryError::LengthMismatch {
                what: "target normals and target points",
                left: normals.len(),
                right: target.len(),
            });
        }
        check_finite(normals, "target normal")?;
    }
    if target.is_empty() || source.is_empty() {
        return Err(GeometryError::TooFew {
            what: if target.is_empty() {
                "target points"
            } else {
                "source points"
            },
            needed: 1,
            found: 0,
        });
    }
    let run = || icp(source, target, target_normals, t0, settings, start, monitor);
    crate::parallel::with_threads(settings.threads, run).map_err(|e| GeometryError::ThreadPool {
        threads: settings.threads.unwrap_or(0),
        reason: e.to_string(),
    })?
}

fn icp(
    source: &[[f64; 3]],
    target: &[[f64; 3]],
    normals: Option<&[[f64; 3]]>,
    t0: &Rigid,
    settings: &IcpSettings,
    start: Instant,
    monitor: &Monitor,
) -> Result<IcpResult, GeometryError> {
    if monitor.is_stopped() {
        return Err(GeometryError::Stopped);
    }
    let tree: ImmutableKdTree<f64, u64, 3, 32> = ImmutableKdTree::new_from_slice(target);
    let d = settings.max_correspondence_distance;
    let max2 = d * d;
    let method = if normals.is_some() {
        IcpMethod::PointToPlane
    } else {
        IcpMethod::PointToPoint
    };
    let needed = if normals.is_some() { 6 } else { 3 };
    let mut t = *t0;
    let mut converged = false;
    let mut iterations = 0;
    while iterations < settings.max_iterations {
        iterations += 1;
        let pairs = correspond(&tree, source, &t, max2, monitor)?;
        let found = pairs.iter().flatten().count();
        if found < needed {
            return Err(GeometryError::TooFew {
                what: "ICP correspondences within max_correspondence_distance",
                needed,
                found,
            });
        }
        let delta = match normals {
            Some(normals) => point_to_plane_step(source, target, normals, &pairs, &t),
            None => {
                let (src, dst): (Vec<[f64; 3]>, Vec<[f64; 3]>) = pairs
                    .iter()
                    .zip(source)
                    .filter_map(|(pair, &p)| pair.map(|(_, j)| (t.apply(p), target[j])))
                    .unzip();
                fit(&src, &dst, |_| 1.0)?
            }
        };
        t = delta.compose(&t);
        if delta.angle() < settings.rotation_tolerance
            && delta.translation.norm() < settings.translation_tolerance
        {
            converged = true;
            break;
        }
    }
    let pairs = correspond(&tree, source, &t, max2, monitor)?;
    let (count, sum2) = pairs
        .iter()
        .flatten()
        .fold((0usize, 0.0), |(c, s), &(d2, _)| (c + 1, s + d2));
    Ok(IcpResult {
        transform: t,
        method,
        iterations,
        converged,
        correspondences: count,
        fitness: count as f64 / source.len() as f64,
        rmse: if count > 0 {
            (sum2 / count as f64).sqrt()
        } else {
            0.0
        },
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// The increment minimising the linearised point-to-plane cost (Low 2004): with `p' = T p`,
/// `e ≈ (p' − q)·n + ω·(p' × n) + δ·n`, solved for `x = (ω, δ)` in the normal equations.
fn point_to_plane_step(
    source: &[[f64; 3]],
    target: &[[f64; 3]],
    normals: &[[f64; 3]],
    pairs: &[Option<(f64, usize)>],
    t: &Rigid,
) -> Rigid {
    let partial: Vec<(Matrix6<f64>, Vector6<f64>)> = source
        .par_chunks(CHUNK)
        .zip(pairs.par_chunks(CHUNK))
        .map(|(points, pairs)| {
            let mut ata = Matrix6::zeros();
            let mut atb = Vector6::zeros();
            for (p, pair) in points.iter().zip(pairs) {
                let Some((_, j)) = *pair else { continue };
                let p = Vector3::from(t.apply(*p));
                let n = Vector3::from(normals[j]);
                let c = p.cross(&n);
                let a = Vector6::new(c.x, c.y, c.z, n.x, n.y, n.z);
                let r = (p - Vector3::from(target[j])).dot(&n);
                ata += a * a.transpose();
                atb -= a * r;
            }
            (ata, atb)
        })
        .collect();
    let (ata, atb) = partial
        .into_iter()
        .fold((Matrix6::zeros(), Vector6::zeros()), |(a, b), (pa, pb)| {
            (a + pa, b + pb)
        });
    let x = match ata.cholesky() {
        Some(ch) if ch.l().diagonal().min() > 1e-9 * ch.l().diagonal().max() => ch.solve(&atb),
        _ => {
            // Unconstrained directions (a plane, a cylinder): minimum-norm increment.
            let svd = ata.svd(true, true);
            let tol = 1e-9 * svd.singular_values.max();
            svd.solve(&atb, tol).unwrap_or_else(|_| Vector6::zeros())
        }
    };
    Rigid::from_rotation_vector([x[0], x[1], x[2]], [x[3], x[4], x[5]])
}
