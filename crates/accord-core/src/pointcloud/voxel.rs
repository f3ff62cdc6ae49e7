//! Voxel-grid down-sampling: one point per occupied cell, the centroid of the cell's points
//! (as PCL's `VoxelGrid` and Open3D's `voxel_down_sample`).

use super::{PointCloud, PointCloudError};
use crate::fmt::Sig;
use rayon::prelude::*;

/// Below this many points the parallel passes cost more than they save.
const PARALLEL_MIN: usize = 1 << 14;

/// The centroid of each occupied cell of a grid of cubes of side `voxel` anchored at the
/// cloud's minimum corner; normals, if present, are averaged per cell and re-normalised
/// (a cell whose normals cancel keeps the zero vector).
///
/// The output order is deterministic and independent of the thread count: cells in
/// lexicographic order of their integer `(ix, iy, iz)` coordinates, and each centroid is
/// summed in input order. Uses the current rayon pool for clouds of 16 384 points or more.
///
/// # Errors
/// [`PointCloudError::InvalidInput`] if `voxel` is not finite and positive, a point is not
/// finite, the cell indices would overflow (extent / voxel ≥ 2⁶²), or the normals and points
/// differ in length.
///
/// # Complexity
/// O(n log n) time (a sort of the cell keys), O(n) memory.
///
/// # Example
/// ```
/// use accord_core::pointcloud::{voxel_downsample, PointCloud};
/// let cloud = PointCloud::new(vec![[0.0, 0.0, 0.0], [0.2, 0.0, 0.0], [1.5, 0.0, 0.0]]);
/// let down = voxel_downsample(&cloud, 1.0).unwrap();
/// assert_eq!(down.points, vec![[0.1, 0.0, 0.0], [1.5, 0.0, 0.0]]);
/// ```
pub fn voxel_downsample(cloud: &PointCloud, voxel: f64) -> Result<PointCloud, PointCloudError> {
    if !(voxel.is_finite() && voxel > 0.0) {
        return Err(PointCloudError::InvalidInput(format!(
            "the voxel size must be finite and positive, got {}",
            Sig(voxel)
        )));
    }
    let points = &cloud.points;
    if let Some(normals) = &cloud.normals {
        if normals.len() != points.len() {
            return Err(PointCloudError::InvalidInput(format!(
                "{} points but {} normals",
                points.len(),
                normals.len()
            )));
        }
    }
    if let Some(i) = points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(PointCloudError::InvalidInput(format!(
            "point {i} is not finite: {:?}",
            points[i]
        )));
    }
    if points.is_empty() {
        return Ok(cloud.clone());
    }
    let mut min = points[0];
    let mut max = points[0];
    for p in points {
        for c in 0..3 {
            min[c] = min[c].min(p[c]);
            max[c] = max[c].max(p[c]);
        }
    }
    for c in 0..3 {
        if (max[c] - min[c]) / voxel >= (1u64 << 62) as f64 {
            return Err(PointCloudError::InvalidInput(format!(
                "voxel {} is too small for the cloud's extent {} (more than 2^62 cells per axis)",
                Sig(voxel),
                Sig(max[c] - min[c])
            )));
        }
    }
    let key =
        |p: &[f64; 3]| -> [i64; 3] { [0, 1, 2].map(|c| ((p[c] - min[c]) / voxel).floor() as i64) };
    // (cell, index) pairs sorted by cell, then index: runs of equal cells are the voxels.
    let parallel = points.len() >= PARALLEL_MIN;
    let mut keyed: Vec<([i64; 3], usize)> = if parallel {
        points
            .par_iter()
            .enumerate()
            .map(|(i, p)| (key(p), i))
            .collect()
    } else {
        points
            .iter()
            .enumerate()
            .map(|(i, p)| (key(p), i))
            .collect()
    };
    if parallel {
        keyed.par_sort_unstable();
    } else {
        keyed.sort_unstable();
    }
    let mut starts: Vec<usize> = Vec::new();
    for i in 0..keyed.len() {
        if i == 0 || keyed[i].0 != keyed[i - 1].0 {
            starts.push(i);
        }
    }
    starts.push(keyed.len());
    let mean = |source: &[[f64; 3]], run: &[([i64; 3], usize)]| -> [f64; 3] {
        let mut s = [0.0; 3];
        for &(_, i) in run {
            let p = source[i];
            for c in 0..3 {
                s[c] += p[c];
            }
        }
        s.map(|x| x / run.len() as f64)
    };
    let runs = |k: usize| &keyed[starts[k]..starts[k + 1]];
    let cells = starts.len() - 1;
    let centroid = |k: usize| mean(points, runs(k));
    let out_points: Vec<[f64; 3]> = if parallel {
        (0..cells).into_par_iter().map(centroid).collect()
    } else {
        (0..cells).map(centroid).collect()
    };
    let out_normals = cloud.normals.as_ref().map(|normals| {
        (0..cells)
            .map(|k| {
                let m = mean(normals, runs(k));
                let len = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
                if len > 0.0 {
                    m.map(|x| x / len)
                } else {
                    m
                }
            })
            .collect()
    });
    Ok(PointCloud {
        points: out_points,
        normals: out_normals,
    })
}
