//! Fast Point Feature Histograms (Rusu, Blodow & Beetz, ICRA 2009), as computed by Open3D
//! (`pipelines::registration::ComputeFPFHFeature`) and, up to the self term, PCL.

use super::kdtree::Tree3;
use super::{check_points, in_pool, invalid, FeatureError};
use crate::monitor::Monitor;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Number of FPFH bins: three angle features × 11 bins.
pub const FPFH_BINS: usize = 33;

/// How the neighbours' SPFHs are weighted in the FPFH sum.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FpfhWeight {
    /// `1 / ‖p − p_k‖²`: what Open3D and PCL do (they divide by the squared distance their
    /// radius search returns). Default.
    InverseSquaredDistance,
    /// `1 / ‖p − p_k‖`: the paper's `ω_k` read as the distance.
    InverseDistance,
}

/// Settings of [`fpfh`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FpfhSettings {
    /// Neighbourhood radius (units of the points, finite, `> 0`); typically 5 × the voxel
    /// size. No default.
    pub radius: f64,
    /// At most this many nearest points (the point itself included) within `radius`, as
    /// Open3D's `KDTreeSearchParamHybrid(radius, max_nn)`. Default `None`: all of them.
    /// `Some(m)` needs `m >= 2`.
    pub max_neighbors: Option<usize>,
    /// Neighbour weighting. Default [`FpfhWeight::InverseSquaredDistance`].
    pub weight: FpfhWeight,
    /// Worker threads; `None` (default) uses rayon's global pool.
    pub threads: Option<usize>,
}

impl FpfhSettings {
    /// Open3D's defaults for a radius: all neighbours, inverse squared distance weights.
    pub fn with_radius(radius: f64) -> FpfhSettings {
        FpfhSettings {
            radius,
            max_neighbors: None,
            weight: FpfhWeight::InverseSquaredDistance,
            threads: None,
        }
    }

    /// Checks the ranges documented on the fields.
    ///
    /// # Errors
    /// [`FeatureError::InvalidSetting`] naming the first bad field.
    pub fn validate(&self) -> Result<(), FeatureError> {
        if !(self.radius.is_finite() && self.radius > 0.0) {
            return Err(invalid("radius", self.radius, "must be finite and > 0"));
        }
        if let Some(m) = self.max_neighbors {
            if m < 2 {
                return Err(invalid("max_neighbors", m as f64, "must be >= 2"));
            }
        }
        if let Some(t) = self.threads {
            if t == 0 || t > crate::consistency::MAX_THREADS {
                return Err(invalid("threads", t as f64, "must be in 1..=1024"));
            }
        }
        Ok(())
    }
}

/// The Darboux-frame pair features `[θ, α, φ, d]` of the oriented points `(p1, n1)` and
/// `(p2, n2)`, exactly as Open3D's `ComputePairFeatures`.
///
/// With `u = p2 − p1` and `d = ‖u‖`: the *source* of the pair is the point whose normal makes
/// the smaller angle with the line (`acos |n1·u|/d ≤ acos |n2·u|/d` keeps `p1`; otherwise the
/// points swap and `u` flips). With source normal `n_s`, other normal `n_t`:
/// `v = (u × n_s)/‖u × n_s‖`, `w = n_s × v`, and
/// - `θ = atan2(w · n_t, n_s · n_t)` in `[−π, π]` (bins 0–10),
/// - `α = v · n_t` in `[−1, 1]` (bins 11–21),
/// - `φ = n_s · u / d` in `[−1, 1]` (bins 22–32; after a swap, `−n2 · u / d`).
///
/// Coincident points, or `u` parallel to `n_s`, give all zeros (as Open3D).
///
/// # Example
/// ```
/// use accord_core::features::pair_features;
/// let f = pair_features([0.0; 3], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]);
/// assert_eq!(f, [0.0, 0.0, 0.0, 1.0]); // parallel normals on a plane
/// ```
pub fn pair_features(p1: [f64; 3], n1: [f64; 3], p2: [f64; 3], n2: [f64; 3]) -> [f64; 4] {
    let mut u = sub(p2, p1);
    let d = dot(u, u).sqrt();
    if d == 0.0 {
        return [0.0; 4];
    }
    let (a1, a2) = (dot(n1, u) / d, dot(n2, u) / d);
    // Open3D compares acos|a1| > acos|a2|; acos is decreasing, so compare |a1| < |a2|
    // (clamped as Open3D clamps) without the two acos calls.
    let (ns, nt, phi) = if a1.abs().min(1.0) < a2.abs().min(1.0) {
        u = [-u[0], -u[1], -u[2]];
        (n2, n1, -a2)
    } else {
        (n1, n2, a1)
    };
    let v = cross(u, ns);
    let vn = dot(v, v).sqrt();
    if vn == 0.0 {
        return [0.0; 4];
    }
    let v = [v[0] / vn, v[1] / vn, v[2] / vn];
    let w = cross(ns, v);
    [dot(w, nt).atan2(dot(ns, nt)), dot(v, nt), phi, d]
}

/// The bin of `x` among 11 equal bins of `[lo, hi]` (clamped, as Open3D).
#[inline]
fn bin(x: f64, lo: f64, hi: f64) -> usize {
    let b = (11.0 * (x - lo) / (hi - lo)).floor();
    b.clamp(0.0, 10.0) as usize
}

/// FPFH descriptor (33 bins) of every point.
///
/// For point `p` with neighbours `p_k` (`0 < ‖p_k − p‖ ≤ radius`, capped by
/// `max_neighbors`):
/// 1. SPFH(p): the [`pair_features`] `(θ, α, φ)` of `(p, p_k)` for every neighbour, each
///    binned in 11 bins (θ over `[−π, π]`, α and φ over `[−1, 1]`), every pair adding
///    `100 / k` so each of the three sub-histograms sums to 100;
/// 2. FPFH(p) = SPFH(p) + N · Σ_k SPFH(p_k) / ω_k, where N rescales each sub-histogram of
///    the sum to 100 (so each sub-histogram of FPFH sums to 200, the whole to 600) and ω_k is
///    [`FpfhSettings::weight`]. This is Open3D's definition; PCL omits the SPFH(p) term.
///
/// A point without neighbours gets the zero histogram. Normals should be unit length;
/// descriptors are invariant under a rigid motion applied to both points and normals.
///
/// # Errors
/// [`FeatureError::LengthMismatch`], [`FeatureError::NonFinite`] (points or normals: a point
/// without a normal must be removed first), an invalid setting.
///
/// # Complexity
/// One radius query per point and O(k) work per neighbour, in parallel; O((33 + k) N)
/// memory.
///
/// # Example
/// ```
/// use accord_core::features::{fpfh, FpfhSettings};
/// let pts: Vec<[f64; 3]> = (0..100).map(|i| [(i % 10) as f64, (i / 10) as f64, 0.0]).collect();
/// let nrm = vec![[0.0, 0.0, 1.0]; 100];
/// let f = fpfh(&pts, &nrm, &FpfhSettings::with_radius(1.5)).unwrap();
/// assert!((f[55].iter().sum::<f64>() - 600.0).abs() < 1e-9);
/// assert!((f[55][5] - 200.0).abs() < 1e-9); // a plane: θ = 0 for every pair
/// ```
pub fn fpfh(
    points: &[[f64; 3]],
    normals: &[[f64; 3]],
    settings: &FpfhSettings,
) -> Result<Vec<[f64; FPFH_BINS]>, FeatureError> {
    fpfh_monitored(points, normals, settings, &Monitor::new())
}

/// [`fpfh`] that gives up when `monitor` is stopped (checked before each point's radius
/// query and histogram).
///
/// # Errors
/// As [`fpfh`], and [`FeatureError::Stopped`].
pub fn fpfh_monitored(
    points: &[[f64; 3]],
    normals: &[[f64; 3]],
    settings: &FpfhSettings,
    monitor: &Monitor,
) -> Result<Vec<[f64; FPFH_BINS]>, FeatureError> {
    settings.validate()?;
    check_points("points", points)?;
    if normals.len() != points.len() {
        return Err(FeatureError::LengthMismatch {
            what: "points and normals",
            left: points.len(),
            right: normals.len(),
        });
    }
    check_points("normals", normals)?;
    let tree = Tree3::new(points);
    let neighbours = |i: usize| -> Option<Vec<(u32, f64)>> {
        if monitor.is_stopped() {
            return None;
        }
        let mut nb = tree.radius(&points[i], settings.radius, settings.max_neighbors);
        nb.retain(|&(j, _)| j as usize != i);
        if let Some(m) = settings.max_neighbors {
            nb.truncate(m - 1);
        }
        Some(nb)
    };
    in_pool(settings.threads, || {
        // one radius query per point, shared by both passes
        let nbs: Vec<Vec<(u32, f64)>> = (0..points.len())
            .into_par_iter()
            .map(neighbours)
            .collect::<Option<_>>()?;
        let spfh: Vec<[f64; FPFH_BINS]> = nbs
            .par_iter()
            .enumerate()
            .map(|(i, nb)| {
                if monitor.is_stopped() {
                    return None;
                }
                let mut h = [0.0; FPFH_BINS];
                if nb.is_empty() {
                    return Some(h);
                }
                let inc = 100.0 / nb.len() as f64;
                for &(j, _) in nb {
                    let j = j as usize;
                    let f = pair_features(points[i], normals[i], points[j], normals[j]);
                    h[bin(f[0], -PI, PI)] += inc;
                    h[11 + bin(f[1], -1.0, 1.0)] += inc;
                    h[22 + bin(f[2], -1.0, 1.0)] += inc;
                }
                Some(h)
            })
            .collect::<Option<_>>()?;
        let out = nbs
            .par_iter()
            .enumerate()
            .map(|(i, nb)| {
                let mut h = [0.0; FPFH_BINS];
                if nb.is_empty() {
                    return h;
                }
                for &(j, d2) in nb {
                    if d2 == 0.0 {
                        continue;
                    }
                    let w = match settings.weight {
                        FpfhWeight::InverseSquaredDistance => 1.0 / d2,
                        FpfhWeight::InverseDistance => 1.0 / d2.sqrt(),
                    };
                    for (x, &s) in h.iter_mut().zip(spfh[j as usize].iter()) {
                        *x += s * w;
                    }
                }
                for (sub, own) in h.chunks_exact_mut(11).zip(spfh[i].chunks_exact(11)) {
                    let s: f64 = sub.iter().sum();
                    let scale = if s != 0.0 { 100.0 / s } else { 1.0 };
                    for (x, &o) in sub.iter_mut().zip(own) {
                        *x = *x * scale + o;
                    }
                }
                h
            })
            .collect::<Vec<_>>();
        Some(out)
    })?
    .ok_or(FeatureError::Stopped)
}

#[inline]
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
