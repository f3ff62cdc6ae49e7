//! Rigid estimation, GNC-TLS, ICP and evaluation: synthetic ground truth with stated
//! tolerances, degenerate inputs, and real scan pairs with their ground truth.

mod common;

use accord_core::geometry::{
    estimate_rigid, refine_gnc, refine_icp, rotation_error_deg, translation_error, GeometryError,
    GncSettings, IcpMethod, IcpSettings, Rigid, SuccessCriteria,
};
use accord_core::pointcloud::{read_point_cloud, voxel_downsample, PointCloud, ReadOptions};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_rigid(rng: &mut ChaCha8Rng, max_angle: f64, max_t: f64) -> Rigid {
    let axis = [
        rng.gen_range(-1.0..1.0),
        rng.gen_range(-1.0..1.0),
        rng.gen_range(-1.0..1.0),
    ];
    let t = [0; 3].map(|_| rng.gen_range(-max_t..max_t));
    Rigid::from_axis_angle(axis, rng.gen_range(0.0..max_angle), t)
}

fn random_points(rng: &mut ChaCha8Rng, n: usize, half: f64) -> Vec<[f64; 3]> {
    (0..n)
        .map(|_| [0; 3].map(|_| rng.gen_range(-half..half)))
        .collect()
}

fn gaussian(rng: &mut ChaCha8Rng, sigma: f64) -> f64 {
    // Box-Muller
    let u: f64 = rng.gen_range(1e-12..1.0);
    let v: f64 = rng.gen_range(0.0..1.0);
    sigma * (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

#[test]
fn recovers_random_transforms_exactly_without_noise() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for trial in 0..200 {
        let truth = random_rigid(&mut rng, std::f64::consts::PI, 10.0);
        let n = 3 + trial % 50;
        let src = random_points(&mut rng, n, 2.0);
        let dst = truth.apply_all(&src);
        let est = estimate_rigid(&src, &dst, None).unwrap();
        assert!(rotation_error_deg(&est, &truth) < 1e-8, "trial {trial}");
        assert!(translation_error(&est, &truth) < 1e-10, "trial {trial}");
        assert!((est.rotation.determinant() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn within_tolerance_under_noise() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..20 {
        let truth = random_rigid(&mut rng, std::f64::consts::PI, 5.0);
        let src = random_points(&mut rng, 1000, 1.0);
        let dst: Vec<[f64; 3]> = truth
            .apply_all(&src)
            .into_iter()
            .map(|p| p.map(|x| x + gaussian(&mut rng, 0.01)))
            .collect();
        let est = estimate_rigid(&src, &dst, None).unwrap();
        // σ = 1 cm on a 2 m cube with 1000 points: the estimate is good to ~0.05°, ~1 mm.
        assert!(rotation_error_deg(&est, &truth) < 0.2);
        assert!(translation_error(&est, &truth) < 0.003);
    }
}

#[test]
fn weights_act_as_multiplicities() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let truth = random_rigid(&mut rng, 1.0, 1.0);
    let src = random_points(&mut rng, 30, 1.0);
    let dst: Vec<[f64; 3]> = truth
        .apply_all(&src)
        .into_iter()
        .map(|p| p.map(|x| x + gaussian(&mut rng, 0.05)))
        .collect();
    let w: Vec<f64> = (0..30).map(|i| (1 + i % 3) as f64).collect();
    let weighted = estimate_rigid(&src, &dst, Some(&w)).unwrap();
    let (mut s2, mut d2) = (vec![], vec![]);
    for i in 0..30 {
        for _ in 0..(1 + i % 3) {
            s2.push(src[i]);
            d2.push(dst[i]);
        }
    }
    let repeated = estimate_rigid(&s2, &d2, None).unwrap();
    assert!((weighted.rotation - repeated.rotation).abs().max() < 1e-10);
    assert!((weighted.translation - repeated.translation).norm() < 1e-10);
}

#[test]
fn reflection_guard_returns_a_proper_rotation() {
    // dst is the mirror image of src: the unconstrained orthogonal fit is a reflection.
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let src = random_points(&mut rng, 50, 1.0);
    let dst: Vec<[f64; 3]> = src.iter().map(|p| [p[0], p[1], -p[2]]).collect();
    let est = estimate_rigid(&src, &dst, None).unwrap();
    let r = est.rotation;
    assert!((r.determinant() - 1.0).abs() < 1e-12);
    assert!((r.transpose() * r - Matrix3::identity()).abs().max() < 1e-12);
    // Coplanar points mirrored through their own plane are fit exactly by a rotation (the
    // guard flips the axis normal to the plane): z = 0 points and their mirror coincide.
    let planar: Vec<[f64; 3]> = src.iter().map(|p| [p[0], p[1], 0.0]).collect();
    let truth = random_rigid(&mut rng, 3.0, 1.0);
    let est = estimate_rigid(&planar, &truth.apply_all(&planar), None).unwrap();
    assert!(rotation_error_deg(&est, &truth) < 1e-8);
}

#[test]
fn degenerate_inputs_are_typed_errors() {
    let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let two = &p[..2];
    assert!(matches!(
        estimate_rigid(two, two, None),
        Err(GeometryError::TooFew {
            needed: 3,
            found: 2,
            ..
        })
    ));
    assert!(matches!(
        estimate_rigid(&p, two, None),
        Err(GeometryError::LengthMismatch {
            left: 3,
            right: 2,
            ..
        })
    ));
    let line = [
        [0.0, 0.0, 0.0],
        [1.0, 1.0, 1.0],
        [2.0, 2.0, 2.0],
        [-3.0, -3.0, -3.0],
    ];
    let e = estimate_rigid(&line, &line, None).unwrap_err();
    assert!(
        matches!(e, GeometryError::Degenerate(_)) && e.to_string().contains("collinear"),
        "{e}"
    );
    let same = [[1.0, 2.0, 3.0]; 4];
    let e = estimate_rigid(&same, &same, None).unwrap_err();
    assert!(e.to_string().contains("coincide"), "{e}");
    let mut nan = p;
    nan[1][2] = f64::NAN;
    assert_eq!(
        estimate_rigid(&p, &nan, None).unwrap_err(),
        GeometryError::NonFinite {
            what: "target point",
            index: 1
        }
    );
    assert!(matches!(
        estimate_rigid(&p, &p, Some(&[1.0, 0.0, 1.0])),
        Err(GeometryError::NonPositiveWeight { index: 1, .. })
    ));
    assert!(matches!(
        estimate_rigid(&p, &p, Some(&[1.0, -2.0, 1.0])),
        Err(GeometryError::NonPositiveWeight { .. })
    ));
    assert!(matches!(
        estimate_rigid(&p, &p, Some(&[1.0, f64::NAN, 1.0])),
        Err(GeometryError::NonFinite { .. })
    ));
    assert!(matches!(
        estimate_rigid(&p, &p, Some(&[1.0])),
        Err(GeometryError::LengthMismatch { .. })
    ));
}

#[test]
fn rigid_algebra() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let a = random_rigid(&mut rng, 3.0, 2.0);
    let b = random_rigid(&mut rng, 3.0, 2.0);
    let p = [0.3, -0.2, 1.5];
    let ab = a.compose(&b).apply(p);
    let seq = a.apply(b.apply(p));
    assert!((0..3).all(|c| (ab[c] - seq[c]).abs() < 1e-12));
    let id = a.compose(&a.inverse());
    assert!(
        (id.rotation - Matrix3::identity()).abs().max() < 1e-12 && id.translation.norm() < 1e-12
    );
    let back = Rigid::from_matrix(&a.to_matrix()).unwrap();
    assert!((back.rotation - a.rotation).abs().max() < 1e-14 && back.translation == a.translation);
    // A printed ground truth (6 digits) is accepted and projected onto the rotations.
    let printed = a
        .to_matrix()
        .map(|row| row.map(|x| (x * 1e6).round() / 1e6));
    let r = Rigid::from_matrix(&printed).unwrap().rotation;
    assert!((r.transpose() * r - Matrix3::identity()).abs().max() < 1e-14);
    assert!((r.determinant() - 1.0).abs() < 1e-14 && (r - a.rotation).abs().max() < 2e-6);
    let mut m = a.to_matrix();
    m[3][0] = 1.0;
    assert!(matches!(
        Rigid::from_matrix(&m),
        Err(GeometryError::NotRigid(_))
    ));
    let mut m = Rigid::identity().to_matrix();
    m[2][2] = -1.0;
    assert!(Rigid::from_matrix(&m)
        .unwrap_err()
        .to_string()
        .contains("reflection"));
    m[2][2] = 1.1;
    assert!(Rigid::from_matrix(&m)
        .unwrap_err()
        .to_string()
        .contains("orthonormal"));
}

/// Ground truth, source points, target points, inlier flags.
type Problem = (Rigid, Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<bool>);

/// `n` pairs of which `round(n * outlier_ratio)` are outliers uniform in the cloud's box.
fn outlier_problem(rng: &mut ChaCha8Rng, n: usize, outlier_ratio: f64, sigma: f64) -> Problem {
    let truth = random_rigid(rng, std::f64::consts::PI, 1.0);
    let src = random_points(rng, n, 1.0);
    let mut dst = truth.apply_all(&src);
    let outliers = (n as f64 * outlier_ratio).round() as usize;
    let mut inlier = vec![true; n];
    for i in 0..n {
        if i < outliers {
            dst[i] = [0; 3].map(|_| rng.gen_range(-2.0..2.0));
            inlier[i] = false;
        } else {
            dst[i] = dst[i].map(|x| x + gaussian(rng, sigma));
        }
    }
    (truth, src, dst, inlier)
}

#[test]
fn gnc_recovers_the_transform_with_70_percent_outliers() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut successes = 0;
    let trials = 20;
    for trial in 0..trials {
        let (truth, src, dst, inlier) = outlier_problem(&mut rng, 200, 0.7, 0.01);
        let r = refine_gnc(&src, &dst, None, &GncSettings::new(0.05)).unwrap();
        let ok = rotation_error_deg(&r.transform, &truth) < 1.0
            && translation_error(&r.transform, &truth) < 0.02;
        if ok {
            successes += 1;
            let true_pos = r.inliers.iter().filter(|&&i| inlier[i]).count();
            assert!(
                true_pos >= 58,
                "trial {trial}: {true_pos} of 60 inliers found"
            );
            assert!(
                r.inliers.len() - true_pos <= 3,
                "trial {trial}: {} outliers kept",
                r.inliers.len() - true_pos
            );
        }
        assert!(r.weights.iter().all(|w| (0.0..=1.0).contains(w)));
    }
    // GNC-TLS is a local method without a start: Yang et al. report ~70-80 % as its breakdown.
    assert!(successes >= trials * 9 / 10, "{successes} of {trials}");
}

#[test]
fn gnc_from_a_start_and_its_errors() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (truth, src, dst, _) = outlier_problem(&mut rng, 300, 0.9, 0.005);
    // 90 % outliers: from a start near the truth (as a clique solver gives), GNC finds it.
    let start = Rigid::from_axis_angle([1.0, 0.0, 0.0], 0.05, [0.02, 0.0, 0.0]).compose(&truth);
    let r = refine_gnc(&src, &dst, Some(&start), &GncSettings::new(0.025)).unwrap();
    assert!(r.converged && r.iterations > 0);
    assert!(
        rotation_error_deg(&r.transform, &truth) < 0.5,
        "{}",
        rotation_error_deg(&r.transform, &truth)
    );
    assert!(translation_error(&r.transform, &truth) < 0.01);
    let mut bad = GncSettings::new(0.0);
    assert!(matches!(
        refine_gnc(&src, &dst, None, &bad),
        Err(GeometryError::InvalidSetting {
            name: "noise_bound",
            ..
        })
    ));
    bad = GncSettings {
        gnc_factor: 1.0,
        ..GncSettings::new(0.1)
    };
    assert!(matches!(
        refine_gnc(&src, &dst, None, &bad),
        Err(GeometryError::InvalidSetting {
            name: "gnc_factor",
            ..
        })
    ));
    assert!(matches!(
        refine_gnc(&src[..2], &dst[..2], None, &GncSettings::new(0.1)),
        Err(GeometryError::TooFew { .. })
    ));
    // Noise-free inliers only: all within the bound, the answer is the plain fit.
    let clean = truth.apply_all(&src);
    let r = refine_gnc(&src, &clean, None, &GncSettings::new(0.01)).unwrap();
    assert_eq!((r.iterations, r.inliers.len()), (0, 300));
    assert!(rotation_error_deg(&r.transform, &truth) < 1e-8);
}

/// A smooth bumpy surface `z = 0.1 sin(3x) cos(2y)` on `[-1, 1]²`, with unit normals.
fn surface(steps: usize) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let mut points = vec![];
    let mut normals = vec![];
    for i in 0..steps {
        for j in 0..steps {
            let x = -1.0 + 2.0 * i as f64 / (steps - 1) as f64;
            let y = -1.0 + 2.0 * j as f64 / (steps - 1) as f64;
            let z = 0.1 * (3.0 * x).sin() * (2.0 * y).cos();
            let (dx, dy) = (
                0.3 * (3.0 * x).cos() * (2.0 * y).cos(),
                -0.2 * (3.0 * x).sin() * (2.0 * y).sin(),
            );
            let len = (dx * dx + dy * dy + 1.0).sqrt();
            points.push([x, y, z]);
            normals.push([-dx / len, -dy / len, 1.0 / len]);
        }
    }
    (points, normals)
}

#[test]
fn icp_converges_from_a_small_perturbation() {
    let (target, normals) = surface(120);
    let truth = Rigid::from_axis_angle([0.2, -0.5, 1.0], 0.3, [0.4, -0.1, 0.2]);
    // Source: a different sampling of the same surface, in its own frame.
    let (patch, _) = surface(77);
    let source: Vec<[f64; 3]> = truth.inverse().apply_all(
        &patch
            .into_iter()
            .filter(|p| p[0].abs() < 0.8 && p[1].abs() < 0.8)
            .collect::<Vec<_>>(),
    );
    let start = Rigid::from_axis_angle([1.0, 1.0, 0.0], 5f64.to_radians(), [0.05, -0.03, 0.02])
        .compose(&truth);
    let settings = IcpSettings {
        max_iterations: 100,
        ..IcpSettings::new(0.2)
    };
    let plane = refine_icp(&source, &target, Some(&normals), &start, &settings).unwrap();
    assert_eq!(plane.method, IcpMethod::PointToPlane);
    assert!(plane.converged, "{plane:?}");
    // Grids of spacing 1.7 cm and 2.6 cm. Measured: RE 0.0009 deg, TE 7 µm, 3 iterations.
    assert!(
        rotation_error_deg(&plane.transform, &truth) < 0.1,
        "{}",
        rotation_error_deg(&plane.transform, &truth)
    );
    assert!(translation_error(&plane.transform, &truth) < 2e-3);
    assert!(plane.fitness == 1.0 && plane.rmse < 0.01);
    // Point-to-point slides slowly along a surface (Besl & McKay's linear convergence).
    let slow = IcpSettings {
        max_iterations: 1000,
        ..settings.clone()
    };
    let point = refine_icp(&source, &target, None, &start, &slow).unwrap();
    assert_eq!(point.method, IcpMethod::PointToPoint);
    assert!(
        rotation_error_deg(&point.transform, &truth) < 0.5,
        "{}",
        rotation_error_deg(&point.transform, &truth)
    );
    // Measured: RE 0.15 deg, TE 9.8 mm after 164 iterations (grid-sampling bias).
    assert!(translation_error(&point.transform, &truth) < 0.02);
    assert!(point.iterations >= plane.iterations);
    // Same answer whatever the number of threads.
    for threads in [1, 2] {
        let s = IcpSettings {
            threads: Some(threads),
            ..settings.clone()
        };
        let r = refine_icp(&source, &target, Some(&normals), &start, &s).unwrap();
        assert_eq!(r.transform, plane.transform);
    }
}

#[test]
fn icp_errors() {
    let (target, normals) = surface(10);
    let far: Vec<[f64; 3]> = target.iter().map(|p| [p[0] + 100.0, p[1], p[2]]).collect();
    let e = refine_icp(
        &far,
        &target,
        None,
        &Rigid::identity(),
        &IcpSettings::new(0.1),
    )
    .unwrap_err();
    assert!(matches!(e, GeometryError::TooFew { found: 0, .. }), "{e}");
    let e = refine_icp(
        &target,
        &target,
        Some(&normals[1..]),
        &Rigid::identity(),
        &IcpSettings::new(0.1),
    )
    .unwrap_err();
    assert!(matches!(e, GeometryError::LengthMismatch { .. }));
    let e = refine_icp(
        &target,
        &[],
        None,
        &Rigid::identity(),
        &IcpSettings::new(0.1),
    )
    .unwrap_err();
    assert!(matches!(e, GeometryError::TooFew { .. }));
    let e = refine_icp(
        &target,
        &target,
        None,
        &Rigid::identity(),
        &IcpSettings::new(-1.0),
    )
    .unwrap_err();
    assert!(matches!(
        e,
        GeometryError::InvalidSetting {
            name: "max_correspondence_distance",
            ..
        }
    ));
    let mut nan = target.clone();
    nan[4][0] = f64::INFINITY;
    let e = refine_icp(
        &nan,
        &target,
        None,
        &Rigid::identity(),
        &IcpSettings::new(0.1),
    )
    .unwrap_err();
    assert_eq!(
        e,
        GeometryError::NonFinite {
            what: "source point",
            index: 4
        }
    );
}

#[test]
fn success_presets() {
    let truth = Rigid::identity();
    let est = Rigid::from_axis_angle([0.0, 0.0, 1.0], 10f64.to_radians(), [0.2, 0.0, 0.0]);
    assert!((rotation_error_deg(&est, &truth) - 10.0).abs() < 1e-9);
    assert!((translation_error(&est, &truth) - 0.2).abs() < 1e-12);
    assert!(SuccessCriteria::THREEDMATCH.success(&est, &truth));
    assert!(!SuccessCriteria::LIDAR.success(&est, &truth));
    assert!(!SuccessCriteria::BUNNY.success(&est, &truth));
    assert_eq!(
        SuccessCriteria::preset("KITTI"),
        Some(SuccessCriteria::LIDAR)
    );
    assert_eq!(SuccessCriteria::preset("nope"), None);
    let flip = Rigid::from_axis_angle([0.0, 1.0, 0.0], std::f64::consts::PI, [0.0; 3]);
    assert!((rotation_error_deg(&flip, &truth) - 180.0).abs() < 1e-9);
}

/// `W_k` of `bun.conf` (the convention verified in the data README: `R(q)ᵀ`, scipy's
/// `(qx, qy, qz, qw)` order).
fn bunny_pose(conf: &str, scan: &str) -> Rigid {
    let line = conf
        .lines()
        .find(|l| l.split_whitespace().nth(1) == Some(scan))
        .unwrap();
    let v: Vec<f64> = line
        .split_whitespace()
        .skip(2)
        .map(|x| x.parse().unwrap())
        .collect();
    let q = UnitQuaternion::from_quaternion(Quaternion::new(v[6], v[3], v[4], v[5]));
    Rigid {
        rotation: q.to_rotation_matrix().matrix().transpose(),
        translation: nalgebra::Vector3::new(v[0], v[1], v[2]),
    }
}

#[test]
fn icp_on_real_bunny_scans_from_a_perturbed_ground_truth() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = data.join("registration/stanford_bunny_scans");
    let conf = std::fs::read_to_string(dir.join("bun.conf")).unwrap();
    let read = |name: &str| {
        read_point_cloud(&dir.join(name), &ReadOptions::default())
            .unwrap()
            .cloud
    };
    let (source, target) = (read("bun045.ply"), read("bun000.ply"));
    let truth = bunny_pose(&conf, "bun000.ply")
        .inverse()
        .compose(&bunny_pose(&conf, "bun045.ply"));
    let source = voxel_downsample(&source, 0.002).unwrap();
    let start = Rigid::from_axis_angle([0.3, 1.0, 0.2], 3f64.to_radians(), [0.004, -0.003, 0.002])
        .compose(&truth);
    let r = refine_icp(
        &source.points,
        &target.points,
        None,
        &start,
        &IcpSettings {
            max_iterations: 300,
            ..IcpSettings::new(0.003)
        },
    )
    .unwrap();
    let (re, te) = (
        rotation_error_deg(&r.transform, &truth),
        translation_error(&r.transform, &truth),
    );
    eprintln!(
        "bun045->bun000 ICP: RE {re:.3} deg, TE {:.2} mm, fitness {:.3}, {} iterations",
        te * 1e3,
        r.fitness,
        r.iterations
    );
    assert!(SuccessCriteria::BUNNY.success(&r.transform, &truth));
    // Measured: RE 0.23 deg, TE 0.1 mm. A 1 cm distance admits the non-overlapping rim and
    // biases the estimate by ~2 deg; 3 mm (about the scan spacing) does not.
    assert!(re < 0.5 && te < 0.001, "RE {re}, TE {te}");
}

#[test]
fn gnc_on_the_real_3dmatch_correspondences_of_mac() {
    // 5,678 putative pairs, 210 (3.7 %) within 10 cm of the ground truth.
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = data.join("registration/3dmatch_mac_correspondences");
    let (src, dst) = common::read_correspondences(&dir.join("corr_data.txt"));
    let truth = common::read_rigid(&dir.join("GTmat.txt"));
    let inliers: Vec<usize> = (0..src.len())
        .filter(|&i| {
            let p = truth.apply(src[i]);
            (0..3).map(|c| (p[c] - dst[i][c]).powi(2)).sum::<f64>() < 0.01
        })
        .collect();
    assert_eq!(inliers.len(), 210);
    // A start from 10 inliers (what a clique of consistent pairs gives): GNC keeps it.
    let (s10, d10): (Vec<_>, Vec<_>) = inliers[..10].iter().map(|&i| (src[i], dst[i])).unzip();
    let start = estimate_rigid(&s10, &d10, None).unwrap();
    // These 10 are clustered: the start is poor (measured RE 27°, TE 59 cm).
    assert!(!SuccessCriteria::THREEDMATCH.success(&start, &truth));
    let r = refine_gnc(&src, &dst, Some(&start), &GncSettings::new(0.1)).unwrap();
    let (re, te) = (
        rotation_error_deg(&r.transform, &truth),
        translation_error(&r.transform, &truth),
    );
    eprintln!(
        "MAC 3DMatch pair, GNC from 10 inliers: RE {re:.3} deg, TE {:.2} cm, {} inliers",
        te * 100.0,
        r.inliers.len()
    );
    assert!(SuccessCriteria::THREEDMATCH.success(&r.transform, &truth));
    // Measured: RE 4.3°, TE 2.8 cm, 232 pairs within 10 cm (least squares on the 210 true
    // inliers: RE 0.8°, TE 0.9 cm).
    assert!(re < 5.0 && te < 0.05, "RE {re}, TE {te}");
    // Without the warm start the start is forgotten among 96 % outliers.
    let cold = GncSettings {
        warm_start_bound: f64::INFINITY,
        ..GncSettings::new(0.1)
    };
    let r = refine_gnc(&src, &dst, Some(&start), &cold).unwrap();
    assert!(!SuccessCriteria::THREEDMATCH.success(&r.transform, &truth));
}

#[test]
fn icp_on_the_real_lidar_pair_from_identity() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = data.join("registration/lidar_small_gicp");
    let read = |name: &str| {
        read_point_cloud(&dir.join(name), &ReadOptions::default())
            .unwrap()
            .cloud
    };
    let (source, target) = (read("source.ply"), read("target.ply"));
    // The shipped matrix is orthonormal to ~1e-6 only.
    let truth = common::read_rigid(&dir.join("T_target_source.txt"));
    let source = voxel_downsample(&PointCloud::new(source.points), 0.25).unwrap();
    let r = refine_icp(
        &source.points,
        &target.points,
        None,
        &Rigid::identity(),
        &IcpSettings::new(1.0),
    )
    .unwrap();
    let (re, te) = (
        rotation_error_deg(&r.transform, &truth),
        translation_error(&r.transform, &truth),
    );
    eprintln!(
        "LiDAR ICP from identity: RE {re:.3} deg, TE {:.3} m, fitness {:.3}, {} iterations",
        te, r.fitness, r.iterations
    );
    assert!(SuccessCriteria::LIDAR.success(&r.transform, &truth));
    assert!(re < 0.5 && te < 0.1, "RE {re}, TE {te}");
}
