//! Surface normals by principal component analysis of local neighbourhoods.

use super::kdtree::Tree3;
use super::{check_points, in_pool, invalid, FeatureError};
use crate::monitor::Monitor;
use rayon::prelude::*;

/// Which neighbours of a point enter its covariance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Neighborhood {
    /// The `k` nearest points, the point itself included (Open3D's `KDTreeSearchParamKNN`);
    /// `k >= 3`.
    Knn(usize),
    /// The points within `radius`, at most `max_neighbors` nearest of them when given
    /// (Open3D's `KDTreeSearchParamHybrid`); `radius` finite and `> 0`.
    Radius {
        /// Search radius (units of the points).
        radius: f64,
        /// Cap on the neighbour count; `None` keeps all, `Some(m)` needs `m >= 3`.
        max_neighbors: Option<usize>,
    },
}

/// How the sign of each normal is chosen (PCA only gives a line).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Orientation {
    /// Flip each normal so that it points towards the viewpoint: `n · (v − p) ≥ 0`. This is
    /// exact for a single scan seen from `v` (the sensor origin of the scan's frame), purely
    /// local (hence parallel and deterministic), and what Open3D's
    /// `orient_normals_towards_camera_location` does. We chose it over propagation along a
    /// minimum spanning tree, which is sequential and fails across thin structures.
    TowardsViewpoint([f64; 3]),
    /// Keep the sign the eigen solver returns (arbitrary but deterministic).
    Unoriented,
}

/// Settings of [`estimate_normals`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalSettings {
    /// Neighbourhood. Default `Knn(30)`.
    pub neighborhood: Neighborhood,
    /// Orientation. Default `TowardsViewpoint([0, 0, 0])`, the scanner origin.
    pub orientation: Orientation,
    /// Worker threads; `None` (default) uses rayon's global pool.
    pub threads: Option<usize>,
}

impl Default for NormalSettings {
    fn default() -> Self {
        NormalSettings {
            neighborhood: Neighborhood::Knn(30),
            orientation: Orientation::TowardsViewpoint([0.0; 3]),
            threads: None,
        }
    }
}

impl NormalSettings {
    /// Checks the ranges documented on the fields.
    ///
    /// # Errors
    /// [`FeatureError::InvalidSetting`] naming the first bad field.
    pub fn validate(&self) -> Result<(), FeatureError> {
        match self.neighborhood {
            Neighborhood::Knn(k) if k < 3 => return Err(invalid("k", k as f64, "must be >= 3")),
            Neighborhood::Radius { radius, .. } if !(radius.is_finite() && radius > 0.0) => {
                return Err(invalid("radius", radius, "must be finite and > 0"))
            }
            Neighborhood::Radius {
                max_neighbors: Some(m),
                ..
            } if m < 3 => return Err(invalid("max_neighbors", m as f64, "must be >= 3")),
            _ => {}
        }
        if let Orientation::TowardsViewpoint(v) = self.orientation {
            if let Some(&x) = v.iter().find(|x| !x.is_finite()) {
                return Err(invalid("viewpoint", x, "must be finite"));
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

/// Unit normal of every point: the eigenvector of the smallest eigenvalue of the covariance
/// of its neighbourhood (the total-least-squares plane normal), oriented as asked.
///
/// A point with fewer than 3 neighbours (possible with [`Neighborhood::Radius`] only), or
/// whose neighbours are coincident or collinear (they span no plane), has no defined normal
/// and gets `[NaN; 3]`, so it cannot be mistaken for a real one.
///
/// # Errors
/// [`FeatureError::NonFinite`] for a non-finite coordinate, [`FeatureError::TooFew`] for
/// `Knn(k)` with fewer than `k` points (or fewer than 3 points), an invalid setting.
///
/// # Complexity
/// O(N (log N + k)) expected time for the tree queries, in parallel; O(N) memory.
///
/// # Example
/// ```
/// use accord_core::features::{estimate_normals, NormalSettings, Neighborhood};
/// // a 10 x 10 grid on the plane z = 1, seen from the origin
/// let pts: Vec<[f64; 3]> = (0..100).map(|i| [(i % 10) as f64, (i / 10) as f64, 1.0]).collect();
/// let s = NormalSettings { neighborhood: Neighborhood::Knn(8), ..Default::default() };
/// let n = estimate_normals(&pts, &s).unwrap();
/// assert!(n.iter().all(|v| (v[2] + 1.0).abs() < 1e-9)); // pointing down, to the origin
/// ```
pub fn estimate_normals(
    points: &[[f64; 3]],
    settings: &NormalSettings,
) -> Result<Vec<[f64; 3]>, FeatureError> {
    estimate_normals_monitored(points, settings, &Monitor::new())
}

/// [`estimate_normals`] that gives up when `monitor` is stopped (checked before each point).
///
/// # Errors
/// As [`estimate_normals`], and [`FeatureError::Stopped`].
pub fn estimate_normals_monitored(
    points: &[[f64; 3]],
    settings: &NormalSettings,
    monitor: &Monitor,
) -> Result<Vec<[f64; 3]>, FeatureError> {
    settings.validate()?;
    check_points("points", points)?;
    let need = match settings.neighborhood {
        Neighborhood::Knn(k) => k,
        Neighborhood::Radius { .. } => 3,
    };
    if points.len() < need {
        return Err(FeatureError::TooFew {
            what: "normal estimation",
            need,
            got: points.len(),
        });
    }
    let tree = Tree3::new(points);
    in_pool(settings.threads, || {
        points
            .par_iter()
            .map(|p| {
                if monitor.is_stopped() {
                    return None;
                }
                let nb = match settings.neighborhood {
                    Neighborhood::Knn(k) => tree.knn(p, k),
                    Neighborhood::Radius {
                        radius,
                        max_neighbors,
                    } => tree.radius(p, radius, max_neighbors),
                };
                if nb.len() < 3 {
                    return Some([f64::NAN; 3]);
                }
                let n = plane_normal(points, &nb);
                Some(match settings.orientation {
                    Orientation::TowardsViewpoint(v) => {
                        let s = n[0] * (v[0] - p[0]) + n[1] * (v[1] - p[1]) + n[2] * (v[2] - p[2]);
                        if s < 0.0 {
                            [-n[0], -n[1], -n[2]]
                        } else {
                            n
                        }
                    }
                    Orientation::Unoriented => n,
                })
            })
            .collect::<Option<Vec<_>>>()
    })?
    .ok_or(FeatureError::Stopped)
}

/// Normal of the least-squares plane through the neighbours.
fn plane_normal(points: &[[f64; 3]], nb: &[(u32, f64)]) -> [f64; 3] {
    let mut mean = [0.0; 3];
    for &(j, _) in nb {
        for a in 0..3 {
            mean[a] += points[j as usize][a];
        }
    }
    let inv = 1.0 / nb.len() as f64;
    mean.iter_mut().for_each(|m| *m *= inv);
    let mut c = [[0.0; 3]; 3];
    for &(j, _) in nb {
        let p = points[j as usize];
        let d = [p[0] - mean[0], p[1] - mean[1], p[2] - mean[2]];
        for a in 0..3 {
            for b in a..3 {
                c[a][b] += d[a] * d[b];
            }
        }
    }
    for a in 0..3 {
        for b in 0..a {
            c[a][b] = c[b][a];
        }
    }
    smallest_eigenvector(c)
}

/// Unit eigenvector of the smallest eigenvalue of a symmetric 3 × 3 matrix (cyclic Jacobi:
/// unconditionally convergent and accurate for the repeated eigenvalues of degenerate
/// neighbourhoods, unlike the closed-form cubic). `[NaN; 3]` when the middle eigenvalue is
/// below `1e-12` of the largest: coincident or collinear points span no plane.
pub(crate) fn smallest_eigenvector(mut a: [[f64; 3]; 3]) -> [f64; 3] {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..50 {
        let off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        let diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
        if off <= 1e-30 * diag.max(f64::MIN_POSITIVE) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < f64::MIN_POSITIVE {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A <- J^T A J with the rotation J in the (p, q) plane
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for k in 0..3 {
                let (vkp, vkq) = (v[k][p], v[k][q]);
                v[k][p] = c * vkp - s * vkq;
                v[k][q] = s * vkp + c * vkq;
            }
        }
    }
    let mut m = 0;
    for k in 1..3 {
        if a[k][k] < a[m][m] {
            m = k;
        }
    }
    let mut ev = [a[0][0], a[1][1], a[2][2]];
    ev.sort_by(f64::total_cmp);
    if ev[1] <= 1e-12 * ev[2] {
        return [f64::NAN; 3];
    }
    let e = [v[0][m], v[1][m], v[2][m]];
    let l = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
    [e[0] / l, e[1] / l, e[2] / l]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_finds_the_smallest_axis() {
        assert!(smallest_eigenvector([[0.0; 3]; 3])[0].is_nan());
        assert!(
            smallest_eigenvector([[1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])[0].is_nan()
        );
        let e = smallest_eigenvector([[2.0, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 3.0]]);
        assert!((e[1].abs() - 1.0).abs() < 1e-12);
        // a rotated diagonal matrix
        let (c, s) = (0.6f64, 0.8f64);
        // R diag(1, 4, 9) R^T with R a rotation about z
        let d = [1.0, 4.0, 9.0];
        let r = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        let mut a = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] = (0..3).map(|k| r[i][k] * d[k] * r[j][k]).sum();
            }
        }
        let e = smallest_eigenvector(a);
        assert!((e[0] * c + e[1] * s).abs() > 1.0 - 1e-12);
    }
}
