//! Normals, FPFH and descriptor matching.

mod common;

use accord_core::features::{
    estimate_normals, fpfh, match_descriptors, pair_features, FeatureError, FpfhSettings,
    MatchMethod, MatchSettings, Neighborhood, NormalSettings, Orientation, FPFH_BINS,
};
use common::{apply, random_rotation};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

type P = [f64; 3];

fn dot(a: P, b: P) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[test]
fn normals_of_a_tilted_plane() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    // the plane through c with unit normal nz
    let nz = {
        let v = [0.2, -0.4, 1.0];
        let l = dot(v, v).sqrt();
        v.map(|x| x / l)
    };
    let (e1, e2) = {
        let a = [1.0, 0.0, -0.2];
        let l = dot(a, a).sqrt();
        let a = a.map(|x| x / l);
        let b = [
            nz[1] * a[2] - nz[2] * a[1],
            nz[2] * a[0] - nz[0] * a[2],
            nz[0] * a[1] - nz[1] * a[0],
        ];
        (a, b)
    };
    let c = [1.0, 2.0, 5.0];
    let pts: Vec<P> = (0..2000)
        .map(|_| {
            let (u, v) = (rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
            [0, 1, 2].map(|a| c[a] + u * e1[a] + v * e2[a])
        })
        .collect();
    assert!(dot(e1, nz).abs() < 1e-12);
    for neighborhood in [
        Neighborhood::Knn(30),
        Neighborhood::Radius {
            radius: 0.2,
            max_neighbors: None,
        },
        Neighborhood::Radius {
            radius: 0.2,
            max_neighbors: Some(10),
        },
    ] {
        for threads in [Some(1), Some(2)] {
            let s = NormalSettings {
                neighborhood,
                threads,
                ..Default::default()
            };
            let n = estimate_normals(&pts, &s).unwrap();
            for (p, v) in pts.iter().zip(&n) {
                assert!((dot(*v, *v) - 1.0).abs() < 1e-12);
                assert!(dot(*v, nz).abs() > 1.0 - 1e-9, "{v:?}");
                // towards the origin
                assert!(dot(*v, p.map(|x| -x)) >= 0.0);
            }
        }
    }
}

#[test]
fn normals_of_a_sphere_point_to_the_viewpoint() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let (c, r) = ([0.5, -1.0, 2.0], 1.5);
    let pts: Vec<P> = (0..3000)
        .map(|_| {
            let v: P = [0, 1, 2].map(|_| rng.gen_range(-1.0..1.0f64));
            let l = dot(v, v).sqrt();
            [0, 1, 2].map(|a| c[a] + r * v[a] / l)
        })
        .collect();
    // viewpoint at the centre: normals point inwards; far outside along +z: the top half up
    let s = NormalSettings {
        neighborhood: Neighborhood::Knn(20),
        orientation: Orientation::TowardsViewpoint(c),
        threads: None,
    };
    let n = estimate_normals(&pts, &s).unwrap();
    let mut errs: Vec<f64> = pts
        .iter()
        .zip(&n)
        .map(|(p, v)| {
            let radial = [0, 1, 2].map(|a| (c[a] - p[a]) / r);
            dot(*v, radial).clamp(-1.0, 1.0).acos()
        })
        .collect();
    errs.sort_by(f64::total_cmp);
    assert!(
        errs[errs.len() / 2] < 0.02,
        "median {}",
        errs[errs.len() / 2]
    );
    assert!(errs[errs.len() - 1] < 0.2, "max {}", errs[errs.len() - 1]);
    let un = estimate_normals(
        &pts,
        &NormalSettings {
            orientation: Orientation::Unoriented,
            ..s
        },
    )
    .unwrap();
    for (a, b) in n.iter().zip(&un) {
        assert!((dot(*a, *b).abs() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn isolated_points_get_nan_normals_and_bad_input_is_rejected() {
    let pts = [
        [0.0; 3],
        [0.1, 0.0, 0.0],
        [0.0, 0.1, 0.0],
        [0.1, 0.1, 0.0],
        [9.0, 9.0, 9.0],
    ];
    let s = NormalSettings {
        neighborhood: Neighborhood::Radius {
            radius: 0.5,
            max_neighbors: None,
        },
        ..Default::default()
    };
    let n = estimate_normals(&pts, &s).unwrap();
    assert!(n[4].iter().all(|x| x.is_nan()));
    assert!(n[..4].iter().all(|v| (v[2].abs() - 1.0).abs() < 1e-12));
    assert!(matches!(
        estimate_normals(&pts, &NormalSettings::default()),
        Err(FeatureError::TooFew {
            need: 30,
            got: 5,
            ..
        })
    ));
    let mut bad = pts;
    bad[1][2] = f64::INFINITY;
    assert!(matches!(
        estimate_normals(&bad, &s),
        Err(FeatureError::NonFinite { index: 1, .. })
    ));
    for neighborhood in [
        Neighborhood::Knn(2),
        Neighborhood::Radius {
            radius: -1.0,
            max_neighbors: None,
        },
    ] {
        let s = NormalSettings {
            neighborhood,
            ..Default::default()
        };
        assert!(matches!(
            estimate_normals(&pts, &s),
            Err(FeatureError::InvalidSetting { .. })
        ));
    }
}

#[test]
fn pair_features_follow_open3d_conventions() {
    // n1 along z, p2 on the x axis with its normal tilted by 30° towards +x about y
    let (s, c) = ((PI / 6.0).sin(), (PI / 6.0).cos());
    let f = pair_features([0.0; 3], [0.0, 0.0, 1.0], [2.0, 0.0, 0.0], [s, 0.0, c]);
    // acos|n1·u| = 90° > acos|n2·u| = 60°: the points swap, u = p1 - p2 = -x, source normal n2
    // φ = -n2·u/d (Open3D's result(2) = -angle2) = -sin 30°
    assert!((f[2] + s).abs() < 1e-12, "{f:?}");
    assert!((f[3] - 2.0).abs() < 1e-12);
    // v = u × n_s ∝ (-x) × (s, 0, c) = (0, c, 0) -> +y; α = v·n_t = v·z = 0
    assert!(f[1].abs() < 1e-12);
    // w = n_s × v; θ = atan2(w·n_t, n_s·n_t) with n_s·n_t = cos 30°, w·n_t = -sin 30° ... magnitude 30°
    assert!((f[0].abs() - PI / 6.0).abs() < 1e-12);
    // the symmetric call gives the same features (the source choice is by the angles)
    let g = pair_features([2.0, 0.0, 0.0], [s, 0.0, c], [0.0; 3], [0.0, 0.0, 1.0]);
    for k in 0..4 {
        assert!((f[k] - g[k]).abs() < 1e-12, "{f:?} {g:?}");
    }
    assert_eq!(
        pair_features([1.0; 3], [0.0, 0.0, 1.0], [1.0; 3], [1.0, 0.0, 0.0]),
        [0.0; 4]
    );
}

/// A smooth bumpy surface z = 0.3 sin(2x) cos(3y) with its analytic unit normals.
fn surface(n: usize, seed: u64) -> (Vec<P>, Vec<P>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut pts = vec![];
    let mut nrm = vec![];
    for _ in 0..n {
        let (x, y): (f64, f64) = (rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
        let z = 0.3 * (2.0 * x).sin() * (3.0 * y).cos();
        let (zx, zy) = (
            0.6 * (2.0 * x).cos() * (3.0 * y).cos(),
            -0.9 * (2.0 * x).sin() * (3.0 * y).sin(),
        );
        let l = (zx * zx + zy * zy + 1.0).sqrt();
        pts.push([x, y, z]);
        nrm.push([-zx / l, -zy / l, 1.0 / l]);
    }
    (pts, nrm)
}

#[test]
fn fpfh_mass_and_rigid_invariance() {
    let (pts, nrm) = surface(3000, 3);
    let settings = FpfhSettings::with_radius(0.12);
    let f = fpfh(&pts, &nrm, &settings).unwrap();
    assert_eq!(f.len(), pts.len());
    for h in &f {
        for k in 0..3 {
            let mass: f64 = h[11 * k..11 * k + 11].iter().sum();
            assert!((mass - 200.0).abs() < 1e-9, "sub-histogram {k} mass {mass}");
        }
        assert!(h.iter().all(|&x| x >= 0.0));
    }
    // the same descriptors after a random rigid motion of points and normals
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let r = random_rotation(&mut rng);
    let t = [3.0, -2.0, 0.5];
    let pts2: Vec<P> = pts.iter().map(|&p| apply(&r, t, p)).collect();
    let nrm2: Vec<P> = nrm.iter().map(|&n| apply(&r, [0.0; 3], n)).collect();
    let f2 = fpfh(
        &pts2,
        &nrm2,
        &FpfhSettings {
            threads: Some(1),
            ..settings
        },
    )
    .unwrap();
    let mut diffs: Vec<f64> = f
        .iter()
        .zip(&f2)
        .map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum::<f64>())
        .collect();
    diffs.sort_by(f64::total_cmp);
    // identical up to rounding, except a rare pair feature landing on a bin edge
    assert!(
        diffs[diffs.len() * 99 / 100] < 1e-6,
        "{}",
        diffs[diffs.len() * 99 / 100]
    );
    assert!(diffs[diffs.len() - 1] < 60.0, "{}", diffs[diffs.len() - 1]);
    // descriptors are not all alike (they say something about the local shape)
    let spread = f
        .iter()
        .map(|h| h.iter().zip(&f[0]).map(|(x, y)| (x - y).abs()).sum::<f64>())
        .fold(0.0, f64::max);
    assert!(spread > 100.0);
}

#[test]
fn fpfh_isolated_points_and_errors() {
    let pts = [[0.0; 3], [0.05, 0.0, 0.0], [5.0, 5.0, 5.0]];
    let nrm = [[0.0, 0.0, 1.0]; 3];
    let f = fpfh(&pts, &nrm, &FpfhSettings::with_radius(0.1)).unwrap();
    assert_eq!(f[2], [0.0; FPFH_BINS]);
    assert!((f[0].iter().sum::<f64>() - 600.0).abs() < 1e-9);
    assert!(matches!(
        fpfh(&pts, &nrm[..2], &FpfhSettings::with_radius(0.1)),
        Err(FeatureError::LengthMismatch { .. })
    ));
    let mut nan = nrm;
    nan[1][0] = f64::NAN;
    assert!(matches!(
        fpfh(&pts, &nan, &FpfhSettings::with_radius(0.1)),
        Err(FeatureError::NonFinite { index: 1, .. })
    ));
    assert!(matches!(
        fpfh(&pts, &nrm, &FpfhSettings::with_radius(0.0)),
        Err(FeatureError::InvalidSetting { .. })
    ));
    // max_neighbors caps the neighbourhood: with a cap of 2 (the point and its nearest)
    let capped = fpfh(
        &pts,
        &nrm,
        &FpfhSettings {
            max_neighbors: Some(2),
            ..FpfhSettings::with_radius(100.0)
        },
    )
    .unwrap();
    assert_eq!(capped[0], f[0]);
}

/// The naive matcher: sort all distances per source, then the same filters.
fn naive_matches(
    src: &[Vec<f64>],
    dst: &[Vec<f64>],
    k: usize,
    mutual: bool,
    ratio: Option<f64>,
) -> Vec<(u32, u32)> {
    let d2 =
        |a: &Vec<f64>, b: &Vec<f64>| a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>();
    let ranked = |from: &[Vec<f64>], to: &[Vec<f64>], i: usize| {
        let mut v: Vec<(usize, f64)> = to
            .iter()
            .enumerate()
            .map(|(j, t)| (j, d2(&from[i], t)))
            .collect();
        v.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        v
    };
    let mut out = vec![];
    for s in 0..src.len() {
        let r = ranked(src, dst, s);
        for &(t, d) in r.iter().take(k) {
            if let Some(q) = ratio {
                if d.sqrt() >= q * r[k].1.sqrt() {
                    continue;
                }
            }
            if mutual && !ranked(dst, src, t).iter().take(k).any(|&(b, _)| b == s) {
                continue;
            }
            out.push((s as u32, t as u32));
        }
    }
    out
}

#[test]
fn matching_agrees_with_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for dim in [33usize, 5] {
        let (ns, nt) = (150, 170);
        let src: Vec<Vec<f64>> = (0..ns)
            .map(|_| (0..dim).map(|_| rng.gen_range(0.0..1.0)).collect())
            .collect();
        // targets: noisy copies of the first 100 sources plus random rows
        let dst: Vec<Vec<f64>> = (0..nt)
            .map(|i| {
                if i < 100 {
                    src[(i * 37) % ns]
                        .iter()
                        .map(|x| x + rng.gen_range(-0.05..0.05))
                        .collect()
                } else {
                    (0..dim).map(|_| rng.gen_range(0.0..1.0)).collect()
                }
            })
            .collect();
        let flat = |v: &[Vec<f64>]| v.iter().flatten().copied().collect::<Vec<f64>>();
        let (fs, fd) = (flat(&src), flat(&dst));
        for k in [1, 3] {
            for mutual in [false, true] {
                for ratio in [None, Some(0.8)] {
                    let expect = naive_matches(&src, &dst, k, mutual, ratio);
                    let methods: &[MatchMethod] = if dim == 33 {
                        &[
                            MatchMethod::Auto,
                            MatchMethod::KdTree,
                            MatchMethod::BruteForce,
                        ]
                    } else {
                        &[MatchMethod::Auto, MatchMethod::BruteForce]
                    };
                    for &method in methods {
                        for threads in [Some(1), Some(2)] {
                            let s = MatchSettings {
                                k,
                                mutual,
                                ratio,
                                method,
                                threads,
                            };
                            let m = match_descriptors(&fs, &fd, dim, &s).unwrap();
                            assert_eq!(
                                m.pairs, expect,
                                "dim={dim} k={k} mutual={mutual} ratio={ratio:?} {method:?}"
                            );
                            for (&(a, b), &d) in m.pairs.iter().zip(&m.distances) {
                                let d2: f64 = src[a as usize]
                                    .iter()
                                    .zip(&dst[b as usize])
                                    .map(|(x, y)| (x - y) * (x - y))
                                    .sum();
                                assert!((d - d2.sqrt()).abs() < 1e-12);
                            }
                        }
                    }
                }
            }
        }
        // the planted copies are found by mutual nearest neighbours
        let m = match_descriptors(&fs, &fd, dim, &MatchSettings::default()).unwrap();
        let found = m
            .pairs
            .iter()
            .filter(|&&(s, t)| t < 100 && s as usize == (t as usize * 37) % ns)
            .count();
        assert!(found >= 95, "{found}");
    }
}

#[test]
fn matching_errors() {
    let s = MatchSettings::default();
    assert!(matches!(
        match_descriptors(&[0.0; 6], &[0.0; 4], 3, &s),
        Err(FeatureError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        match_descriptors(&[0.0; 6], &[0.0; 6], 0, &s),
        Err(FeatureError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        match_descriptors(&[], &[0.0; 6], 3, &s),
        Err(FeatureError::TooFew { .. })
    ));
    assert!(matches!(
        match_descriptors(&[0.0, f64::NAN, 0.0], &[0.0; 3], 3, &s),
        Err(FeatureError::NonFinite { index: 0, .. })
    ));
    let ratio = MatchSettings {
        ratio: Some(0.8),
        ..s
    };
    assert!(matches!(
        match_descriptors(&[0.0; 3], &[0.0; 3], 3, &ratio),
        Err(FeatureError::TooFew { .. })
    ));
    for bad in [
        MatchSettings { k: 0, ..s },
        MatchSettings {
            ratio: Some(1.5),
            ..s
        },
        MatchSettings {
            method: MatchMethod::KdTree,
            ..s
        },
        MatchSettings {
            threads: Some(0),
            ..s
        },
    ] {
        assert!(matches!(
            match_descriptors(&[0.0; 3], &[0.0; 3], 3, &bad),
            Err(FeatureError::InvalidSetting { .. })
        ));
    }
}
