//! Helpers shared by the integration tests: where the benchmark data lives, readers of its
//! text files, random rigid motions and random graphs.
//!
//! Use from a test file with `mod common;`.
#![allow(dead_code)]

use accord_core::geometry::Rigid;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};

/// The benchmark data directory (`shared/data`, see its README), or `None` when it is absent.
///
/// The location is `$ACCORD_DATA` if set, else `../../../shared/data` relative to this
/// crate's directory (the `shared/` folder beside the repository). When the directory is
/// missing, a skip reason is printed and `None` returned, so the calling test can `return`
/// early, unless `ACCORD_REQUIRE_DATA=1` (as in CI), in which case this panics.
///
/// ```ignore
/// let Some(data) = common::data_dir() else { return };
/// ```
pub fn data_dir() -> Option<PathBuf> {
    let (dir, source) = match std::env::var_os("ACCORD_DATA") {
        Some(dir) => (PathBuf::from(dir), "ACCORD_DATA"),
        None => (
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"),
            "the default location (set ACCORD_DATA to override)",
        ),
    };
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("ACCORD_REQUIRE_DATA").is_ok_and(|v| v == "1") {
        panic!(
            "ACCORD_REQUIRE_DATA=1 but the data directory {} from {source} does not exist",
            dir.display()
        );
    }
    eprintln!(
        "skipping: data directory {} from {source} does not exist \
         (ACCORD_REQUIRE_DATA=1 turns this into a failure)",
        dir.display()
    );
    None
}

/// The rows of a text file of whitespace-separated numbers; blank lines and `#` comments are
/// skipped. Panics (naming the file) when it cannot be read or a token is not a number.
pub fn read_rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| {
            l.split_whitespace()
                .map(|x| {
                    x.parse()
                        .unwrap_or_else(|e| panic!("{}: {x:?}: {e}", path.display()))
                })
                .collect()
        })
        .collect()
}

/// Correspondences from rows `xs ys zs xt yt zt ...` (further columns ignored): the source
/// points and the target points.
pub fn read_correspondences(path: &Path) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    read_rows(path)
        .iter()
        .map(|r| ([r[0], r[1], r[2]], [r[3], r[4], r[5]]))
        .unzip()
}

/// A rigid transform from a file holding its 4x4 matrix, row-major.
pub fn read_rigid(path: &Path) -> Rigid {
    let v: Vec<f64> = read_rows(path).concat();
    assert_eq!(v.len(), 16, "{}: expected a 4x4 matrix", path.display());
    Rigid::from_matrix(&[0, 1, 2, 3].map(|i| [0, 1, 2, 3].map(|j| v[4 * i + j]))).unwrap()
}

/// A rotation matrix from a random unit quaternion.
pub fn random_rotation(rng: &mut ChaCha8Rng) -> [[f64; 3]; 3] {
    let q: Vec<f64> = (0..4).map(|_| rng.gen_range(-1.0..1.0)).collect();
    let l = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (w, x, y, z) = (q[0] / l, q[1] / l, q[2] / l, q[3] / l);
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// `r p + t`.
pub fn apply(r: &[[f64; 3]; 3], t: [f64; 3], p: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|a| r[a][0] * p[0] + r[a][1] * p[1] + r[a][2] * p[2] + t[a])
}

/// The edges `(u, v)`, `u < v`, of an Erdős–Rényi graph on `n` nodes with edge probability `p`.
pub fn random_edges(rng: &mut ChaCha8Rng, n: usize, p: f64) -> Vec<[i64; 2]> {
    let mut e = Vec::new();
    for u in 0..n {
        for v in u + 1..n {
            if rng.gen::<f64>() < p {
                e.push([u as i64, v as i64]);
            }
        }
    }
    e
}

/// Random inputs of a Lawler affinity: `(n1, n2, edges1, edges2, node, w)` with `n1, n2` in
/// `1..max_n`, Erdős–Rényi edges of probability `p`, node affinities (`n1 × n2` row-major)
/// and edge affinities (`m1 × m2` row-major), uniform in `[0, 1)`.
#[allow(clippy::type_complexity)]
pub fn random_lawler_inputs(
    rng: &mut ChaCha8Rng,
    max_n: usize,
    p: f64,
) -> (
    usize,
    usize,
    Vec<[i64; 2]>,
    Vec<[i64; 2]>,
    Vec<f64>,
    Vec<f64>,
) {
    let (n1, n2) = (rng.gen_range(1..max_n), rng.gen_range(1..max_n));
    let (e1, e2) = (random_edges(rng, n1, p), random_edges(rng, n2, p));
    let node: Vec<f64> = (0..n1 * n2).map(|_| rng.gen()).collect();
    let w: Vec<f64> = (0..e1.len() * e2.len()).map(|_| rng.gen()).collect();
    (n1, n2, e1, e2, node, w)
}
