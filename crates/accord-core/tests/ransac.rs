//! RANSAC: synthetic ground truth with stated tolerances at 50 % and 90 % outliers, the
//! stopping rule and the iteration cap, determinism, typed errors, and a real bunny pair.

mod common;

use accord_core::geometry::{
    ransac, rotation_error_deg, translation_error, GeometryError, RansacSettings, Rigid,
    SuccessCriteria,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Ground truth, source points, target points, inlier flags.
type Problem = (Rigid, Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<bool>);

/// `n` pairs in a 2 m box, the
/// first `round(n * outlier_ratio)` replaced by uniform points, the rest with uniform noise of
/// half-width `noise` per coordinate.
fn problem(seed: u64, n: usize, outlier_ratio: f64, noise: f64) -> Problem {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let axis = [0; 3].map(|_| rng.gen_range(-1.0..1.0));
    let t = [0; 3].map(|_| rng.gen_range(-1.0..1.0));
    let truth = Rigid::from_axis_angle(axis, rng.gen_range(0.0..3.0), t);
    let src: Vec<[f64; 3]> = (0..n)
        .map(|_| [0; 3].map(|_| rng.gen_range(-1.0..1.0)))
        .collect();
    let outliers = (n as f64 * outlier_ratio).round() as usize;
    let mut dst = truth.apply_all(&src);
    let mut inlier = vec![true; n];
    for (i, d) in dst.iter_mut().enumerate() {
        if i < outliers {
            *d = [0; 3].map(|_| rng.gen_range(-2.0..2.0));
            inlier[i] = false;
        } else {
            *d = d.map(|x| x + rng.gen_range(-noise..noise));
        }
    }
    (truth, src, dst, inlier)
}

#[test]
fn recovers_the_transform_at_50_percent_outliers() {
    for seed in 0..10 {
        let (truth, src, dst, inlier) = problem(seed, 200, 0.5, 0.01);
        // Inliers are within sqrt(3) * 0.01 of the truth.
        let r = ransac(&src, &dst, &RansacSettings::new(0.02)).unwrap();
        let (re, te) = (
            rotation_error_deg(&r.transform, &truth),
            translation_error(&r.transform, &truth),
        );
        assert!(re < 0.5 && te < 0.01, "seed {seed}: RE {re}, TE {te}");
        let true_pos = r.inliers.iter().filter(|&&i| inlier[i]).count();
        assert_eq!(true_pos, 100, "seed {seed}");
        assert!(r.inliers.len() - true_pos <= 2, "seed {seed}");
        assert!(r.converged, "seed {seed}");
        // w ≈ 0.5 needs 35 samples; with the pre-check most draws are not counted.
        assert!(r.iterations < 200, "seed {seed}: {} samples", r.iterations);
        assert!(r.models <= r.iterations);
    }
}

#[test]
fn recovers_the_transform_at_90_percent_outliers() {
    let (truth, src, dst, _) = problem(42, 500, 0.9, 0.005);
    for precheck in [true, false] {
        let settings = RansacSettings {
            precheck,
            ..RansacSettings::new(0.01)
        };
        let r = ransac(&src, &dst, &settings).unwrap();
        assert!(r.converged);
        // w = 0.1: log(0.01) / log(1 - 0.001) = 4,603 samples once the model is found.
        assert!(r.iterations >= 4603, "{}", r.iterations);
        assert!(rotation_error_deg(&r.transform, &truth) < 0.5);
        assert!(translation_error(&r.transform, &truth) < 0.01);
        assert!((48..=53).contains(&r.inliers.len()), "{}", r.inliers.len());
        if precheck {
            assert!(r.models < r.iterations / 10, "{} models", r.models);
        } else {
            assert!(r.models > r.iterations * 9 / 10);
        }
    }
}

#[test]
fn deterministic_given_the_seed() {
    let (_, src, dst, _) = problem(7, 300, 0.8, 0.01);
    let s = RansacSettings::new(0.02);
    let a = ransac(&src, &dst, &s).unwrap();
    let b = ransac(&src, &dst, &s).unwrap();
    assert_eq!(a.transform, b.transform);
    assert_eq!(a.inliers, b.inliers);
    assert_eq!(a.iterations, b.iterations);
    let c = ransac(&src, &dst, &RansacSettings { seed: 1, ..s }).unwrap();
    assert_ne!(a.iterations, c.iterations);
}

#[test]
fn the_iteration_cap_stops_the_loop() {
    // w = 0.5 needs 35 samples; 20 are allowed (and include an all-inlier one for this seed).
    let (_, src, dst, _) = problem(3, 400, 0.5, 0.01);
    let s = RansacSettings {
        max_iterations: 20,
        precheck: false,
        ..RansacSettings::new(0.02)
    };
    let r = ransac(&src, &dst, &s).unwrap();
    assert_eq!(r.iterations, 20);
    assert!(r.inliers.len() >= 195);
    assert!(!r.converged);
}

#[test]
fn bad_input_is_a_typed_error() {
    let s = RansacSettings::new(0.1);
    let p = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
    assert!(matches!(
        ransac(&p, &p, &s),
        Err(GeometryError::TooFew { found: 2, .. })
    ));
    let q = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    assert!(matches!(
        ransac(&q, &q[..2], &s),
        Err(GeometryError::LengthMismatch { .. })
    ));
    let mut nan = q.clone();
    nan[1][2] = f64::NAN;
    assert!(matches!(
        ransac(&q, &nan, &s),
        Err(GeometryError::NonFinite { index: 1, .. })
    ));
    assert!(matches!(
        ransac(&q, &q, &RansacSettings::new(-1.0)),
        Err(GeometryError::InvalidSetting {
            name: "inlier_threshold",
            ..
        })
    ));
    // Collinear points never give a model: an error, not an identity.
    let line: Vec<[f64; 3]> = (0..10).map(|i| [i as f64, 0.0, 0.0]).collect();
    let small = RansacSettings {
        max_iterations: 100,
        ..s
    };
    assert!(matches!(
        ransac(&line, &line, &small),
        Err(GeometryError::Degenerate(_))
    ));
}

#[test]
fn registers_a_real_bunny_pair_from_fpfh_correspondences() {
    // bun045 -> bun000: 884 mutual FPFH pairs, 497 (56 %) within 6 mm of the ground truth.
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = data.join("registration/fpfh_correspondences");
    let (src, dst) = common::read_correspondences(&dir.join("bunny_bun045_to_bun000.txt"));
    let truth = common::read_rigid(&dir.join("bunny_bun045_to_bun000.T_gt.txt"));
    let r = ransac(&src, &dst, &RansacSettings::new(0.006)).unwrap();
    let (re, te) = (
        rotation_error_deg(&r.transform, &truth),
        translation_error(&r.transform, &truth),
    );
    eprintln!(
        "bun045->bun000 RANSAC: RE {re:.3} deg, TE {:.2} mm, {} inliers, {} samples",
        te * 1e3,
        r.inliers.len(),
        r.iterations
    );
    assert!(SuccessCriteria::BUNNY.success(&r.transform, &truth));
    assert!(r.inliers.len() >= 450, "{}", r.inliers.len());
}
