//! The CMU House/Hotel setting of FGM (Zhou & De la Torre 2012) and of §5 of Krahn, Bernard
//! & Golyanik, "Convex Joint Graph Matching and Clustering via Semidefinite Relaxations"
//! (3DV 2021):
//! Delaunay graphs of 2-D landmarks, edge weight = Euclidean length, edge affinity
//! `exp(-(e₁ - e₂)² / σ²)` with `σ² = 2500`, no node affinity.
use super::error::check_finite;
use super::{FactorizedAffinity, MatchingError, SparseAffinity};
use delaunator::{triangulate, Point};

/// The edges of the Delaunay triangulation of `points`, each once as `[u, v]` with `u < v`,
/// sorted.
///
/// Degenerate inputs: when all points are collinear (or there are fewer than three), the
/// triangulation is empty and the points are joined along the line instead (the limit of
/// Delaunay for collinear points). A point that repeats an earlier one gets no edge.
///
/// # Errors
/// [`MatchingError::NotFinite`] for NaN or infinite coordinates.
///
/// # Complexity
/// `O(n log n)` expected.
///
/// # Example
/// ```
/// use accord_core::matching::delaunay_edges;
/// let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.1], [0.0, 1.0]];
/// assert_eq!(delaunay_edges(&square).unwrap().len(), 5); // 4 sides + 1 diagonal
/// ```
pub fn delaunay_edges(points: &[[f64; 2]]) -> Result<Vec<[i64; 2]>, MatchingError> {
    check_finite("points", points.as_flattened())?;
    let pts: Vec<Point> = points.iter().map(|p| Point { x: p[0], y: p[1] }).collect();
    let tri = triangulate(&pts);
    let mut edges: Vec<[i64; 2]> = Vec::with_capacity(3 * points.len());
    if tri.triangles.is_empty() {
        collinear_path(points, &mut edges);
    } else {
        for t in tri.triangles.chunks_exact(3) {
            for k in 0..3 {
                let (u, v) = (t[k] as i64, t[(k + 1) % 3] as i64);
                edges.push([u.min(v), u.max(v)]);
            }
        }
    }
    edges.sort_unstable();
    edges.dedup();
    Ok(edges)
}

/// Joins collinear points in order along their line, skipping repeated points.
fn collinear_path(points: &[[f64; 2]], edges: &mut Vec<[i64; 2]>) {
    if points.len() < 2 {
        return;
    }
    let spread = |k: usize| {
        let (lo, hi) = points.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(p[k]), hi.max(p[k]))
        });
        hi - lo
    };
    let axis = if spread(0) >= spread(1) { 0 } else { 1 };
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        points[a][axis]
            .total_cmp(&points[b][axis])
            .then(points[a][1 - axis].total_cmp(&points[b][1 - axis]))
            .then(a.cmp(&b))
    });
    let mut prev = order[0];
    for &v in &order[1..] {
        if points[v] != points[prev] {
            edges.push([prev.min(v) as i64, prev.max(v) as i64]);
            prev = v;
        }
    }
}

fn lengths(points: &[[f64; 2]], edges: &[[i64; 2]]) -> Vec<f64> {
    edges
        .iter()
        .map(|&[u, v]| {
            let (p, q) = (points[u as usize], points[v as usize]);
            (p[0] - q[0]).hypot(p[1] - q[1])
        })
        .collect()
}

/// The sparse Lawler affinity of the Delaunay graphs of `p1` and `p2` in the CMU setting:
/// undirected edges, `K[(i,a),(j,b)] = exp(-(‖pᵢ - pⱼ‖ - ‖qₐ - q_b‖)² / scale)` for every
/// pair of edges {i, j} ∈ G₁, {a, b} ∈ G₂ (both orientations), zero diagonal.
/// `scale` is σ²; FGM and Krahn et al. 2021 use 2500 (pixels²).
///
/// # Errors
/// [`MatchingError::NotFinite`] for bad coordinates, [`MatchingError::InvalidSetting`] for
/// a `scale` that is not positive and finite, [`MatchingError::TooLarge`] when
/// `n1·n2 > u32::MAX`.
///
/// # Complexity
/// `O(n log n)` for the triangulations plus `O(n1n2 + 4 m1 m2)` for `K` (`m ≤ 3n`).
///
/// # Example
/// ```
/// use accord_core::matching::{delaunay_affinity, AffinityOp};
/// let p = [[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]];
/// let k = delaunay_affinity(&p, &p, 2500.0).unwrap();
/// assert_eq!((k.n1(), k.n2(), k.nnz()), (3, 3, 36)); // 3 edges x 3 edges x 4 entries
/// ```
pub fn delaunay_affinity(
    p1: &[[f64; 2]],
    p2: &[[f64; 2]],
    scale: f64,
) -> Result<SparseAffinity, MatchingError> {
    let (e1, e2, l1, l2, inv) = delaunay_parts(p1, p2, scale)?;
    SparseAffinity::from_edges(
        p1.len(),
        &e1,
        p2.len(),
        &e2,
        None,
        |e, f| length_affinity(l1[e], l2[f], inv),
        false,
    )
}

/// The same `K` as [`delaunay_affinity`] in FGM's factorised form (the Delaunay graphs and
/// the `m1 × m2` edge affinity), which FGM-U/FGM-D need and every other solver accepts.
///
/// # Errors
/// As [`delaunay_affinity`], and [`MatchingError::TooLarge`] when `m1·m2` exceeds
/// [`super::affinity::MAX_DENSE`].
///
/// # Complexity
/// `O(n log n + m1 m2)` time and memory (`m ≤ 3n`).
///
/// # Example
/// ```
/// use accord_core::matching::{delaunay_affinity, delaunay_factorized, AffinityOp};
/// let p = [[0.0, 0.0], [10.0, 0.0], [0.0, 10.0], [12.0, 9.0]];
/// let q = [[1.0, 0.0], [10.0, 1.0], [0.0, 11.0], [12.0, 8.0]];
/// let x = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0];
/// let (s, f) = (delaunay_affinity(&p, &q, 2500.0).unwrap(), delaunay_factorized(&p, &q, 2500.0).unwrap());
/// assert!((s.quadratic(&x) - f.quadratic(&x)).abs() < 1e-12);
/// ```
pub fn delaunay_factorized(
    p1: &[[f64; 2]],
    p2: &[[f64; 2]],
    scale: f64,
) -> Result<FactorizedAffinity, MatchingError> {
    let (e1, e2, l1, l2, inv) = delaunay_parts(p1, p2, scale)?;
    FactorizedAffinity::from_edges(
        p1.len(),
        &e1,
        p2.len(),
        &e2,
        None,
        |e, f| length_affinity(l1[e], l2[f], inv),
        false,
    )
}

fn length_affinity(d1: f64, d2: f64, inv: f64) -> f64 {
    let d = d1 - d2;
    (-d * d * inv).exp()
}

type Parts = (Vec<[i64; 2]>, Vec<[i64; 2]>, Vec<f64>, Vec<f64>, f64);

/// Both edge lists, their lengths and `1 / scale`.
fn delaunay_parts(p1: &[[f64; 2]], p2: &[[f64; 2]], scale: f64) -> Result<Parts, MatchingError> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(MatchingError::InvalidSetting {
            name: "sigma",
            value: scale,
            reason: "must be positive and finite",
        });
    }
    let (e1, e2) = (delaunay_edges(p1)?, delaunay_edges(p2)?);
    let (l1, l2) = (lengths(p1, &e1), lengths(p2, &e2));
    Ok((e1, e2, l1, l2, 1.0 / scale))
}
