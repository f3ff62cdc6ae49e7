//! The registration pipeline (`accord_core::registration`): correspondences with most of them
//! outliers to the true transform, the consensus refit, the errors, and a real scan pair.

mod common;

use accord_core::geometry::{rotation_error_deg, translation_error, Rigid};
use accord_core::monitor::Monitor;
use accord_core::pointcloud::{read_point_cloud, ReadOptions};
use accord_core::registration::{
    consensus_refit, register, solve_correspondences, RegisterSettings, RegistrationError,
    SolveSettings,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `n` associations, the first `n_in` of them `truth`-consistent up to `noise` per axis.
fn problem(n: usize, n_in: usize, noise: f64, seed: u64) -> (Vec<[f64; 3]>, Vec<[f64; 3]>, Rigid) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let truth = Rigid::from_axis_angle([0.3, -0.5, 0.8], 0.7, [0.4, -0.2, 1.1]);
    let mut point = || [0; 3].map(|_| rng.gen_range(-1.0..1.0));
    let src: Vec<[f64; 3]> = (0..n).map(|_| point()).collect();
    let mut dst = truth.apply_all(&src);
    let mut rng = ChaCha8Rng::seed_from_u64(seed + 1);
    for (i, d) in dst.iter_mut().enumerate() {
        if i < n_in {
            if noise > 0.0 {
                for x in d.iter_mut() {
                    *x += rng.gen_range(-noise..noise);
                }
            }
        } else {
            *d = [0; 3].map(|_| rng.gen_range(-2.0..2.0));
        }
    }
    (src, dst, truth)
}

#[test]
fn ninety_percent_outliers_give_the_true_transform_at_any_thread_count() {
    let (src, dst, truth) = problem(400, 40, 0.002, 7);
    let mut first: Option<(Vec<u32>, [[f64; 4]; 4])> = None;
    for threads in [1, 2, 4] {
        let settings = SolveSettings {
            threads: Some(threads),
            ..SolveSettings::new(0.01)
        };
        let r = solve_correspondences(&src, &dst, None, &settings, &Monitor::new()).unwrap();
        assert!(r.clique.optimal);
        assert!((0..40).all(|i| r.inliers.contains(&i)), "{:?}", r.inliers);
        assert!(rotation_error_deg(&r.transform, &truth) < 0.5);
        assert!(translation_error(&r.transform, &truth) < 0.01);
        assert!(r.refit_converged && r.refit_rounds >= 1);
        let got = (r.clique.vertices.clone(), r.transform.to_matrix());
        match &first {
            None => first = Some(got),
            Some(f) => assert_eq!(*f, got, "threads = {threads}"),
        }
    }
}

#[test]
fn the_refit_reports_its_fixed_point_and_its_round_limit() {
    let (src, dst, truth) = problem(60, 40, 0.0, 3);
    let near = Rigid::from_axis_angle([0.3, -0.5, 0.8], 0.7, [0.41, -0.2, 1.1]);
    let r = consensus_refit(&src, &dst, &near, 0.05, 30);
    assert!(r.converged && r.rounds >= 2, "{r:?}");
    assert!((0..40).all(|i| r.inliers.contains(&i)));
    assert!(translation_error(&r.transform, &truth) < 1e-9);
    let short = consensus_refit(&src, &dst, &near, 0.05, 1);
    assert!(!short.converged && short.rounds == 1);
}

#[test]
fn too_few_consistent_associations_and_bad_settings_are_errors() {
    let (src, dst, _) = problem(50, 0, 0.0, 5); // all outliers
    let err = solve_correspondences(&src, &dst, None, &SolveSettings::new(1e-9), &Monitor::new())
        .unwrap_err();
    assert!(
        matches!(err, RegistrationError::TooFewConsistent { .. }),
        "{err}"
    );
    let err = solve_correspondences(&src, &dst, None, &SolveSettings::new(-1.0), &Monitor::new())
        .unwrap_err();
    assert!(matches!(err, RegistrationError::InvalidInput(_)), "{err}");
    let stopped = Monitor::new();
    stopped.stop();
    let (src, dst, _) = problem(200, 40, 0.002, 9);
    let err =
        solve_correspondences(&src, &dst, None, &SolveSettings::new(0.01), &stopped).unwrap_err();
    assert!(matches!(err, RegistrationError::Stopped), "{err}");
}

#[test]
fn a_bunny_scan_pair_from_the_raw_clouds() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let reg = data.join("registration");
    let read = |name: &str| {
        let path = reg.join("stanford_bunny_scans").join(name);
        read_point_cloud(&path, &ReadOptions::default())
            .unwrap()
            .cloud
            .points
    };
    let (p, q) = (read("bun045.ply"), read("bun000.ply"));
    let gt_text =
        std::fs::read_to_string(reg.join("fpfh_correspondences/bunny_bun045_to_bun000.T_gt.txt"))
            .unwrap();
    let v: Vec<f64> = gt_text
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    let m: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| v[4 * i + j]));
    let truth = Rigid::from_matrix(&m).unwrap();
    let r = register(&p, &q, &RegisterSettings::new(0.003), &Monitor::new()).unwrap();
    // the bunny success rule of the benchmark: RE < 5 degrees and TE < 1 cm
    assert!(rotation_error_deg(&r.transform, &truth) < 5.0);
    assert!(translation_error(&r.transform, &truth) < 0.01);
    assert!(r.solved.inliers.len() >= 100, "{}", r.solved.inliers.len());
    assert!(r.icp.is_none()); // off by default, as in accord.register
}
