//! Consistency graphs: the parallel builder against naive references, the invariants, and
//! the real 3DMatch correspondences (known edge counts and clique numbers).

mod common;

use accord_core::clique::{max_clique, SolveOptions, Solver, SolverConfig};
use accord_core::consistency::{
    all_to_all, build_graph, gather, reference_graph, BuildSettings, ConsistencyError,
    DistanceSettings, Distinct, Invariant, PairwiseDistance, PointNormal, PointNormalSettings,
    Weighting,
};
use accord_core::graph::Graph;
use common::{apply, random_rotation};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type P = [f64; 3];

fn norm(a: P, b: P) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// `n` associations, a fraction `inliers` of them under a random rigid motion with noise.
fn associations(n: usize, inliers: f64, seed: u64) -> (Vec<P>, Vec<P>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let r = random_rotation(&mut rng);
    let t = [0.3, -1.0, 2.0];
    let (mut src, mut dst) = (vec![], vec![]);
    for _ in 0..n {
        let p: P = [0, 1, 2].map(|_| rng.gen_range(0.0..1.0));
        let q = if rng.gen_bool(inliers) {
            apply(&r, t, p).map(|x| x + rng.gen_range(-0.01..0.01))
        } else {
            [0, 1, 2].map(|_| rng.gen_range(0.0..1.0))
        };
        src.push(p);
        dst.push(q);
    }
    (src, dst)
}

fn naive_edges(src: &[P], dst: &[P], eps: f64, dmin: f64) -> Vec<(u32, u32)> {
    let mut e = vec![];
    for i in 0..src.len() {
        for j in i + 1..src.len() {
            let (a, b) = (norm(src[i], src[j]), norm(dst[i], dst[j]));
            if (a - b).abs() <= eps && a >= dmin && b >= dmin {
                e.push((i as u32, j as u32));
            }
        }
    }
    e
}

fn settings_grid() -> Vec<BuildSettings> {
    let mut out = vec![];
    for threads in [Some(1), Some(2), Some(3), None] {
        for (row_block, col_tile) in [(8, 1024), (1, 1), (3, 7), (64, 50)] {
            out.push(BuildSettings {
                threads,
                weighted: true,
                row_block,
                col_tile,
            });
        }
    }
    out
}

#[test]
fn builder_matches_naive_reference_on_random_data() {
    for (n, seed) in [(2, 1), (3, 2), (57, 3), (400, 4)] {
        let (src, dst) = associations(n, 0.3, seed);
        for (eps, dmin) in [(0.02, 0.0), (0.1, 0.0), (0.1, 0.3), (0.0, 0.0)] {
            let naive = naive_edges(&src, &dst, eps, dmin);
            let s = DistanceSettings {
                epsilon: eps,
                min_distance: dmin,
                weighting: Weighting::Binary,
            };
            let inv = PairwiseDistance::new(&src, &dst, &s).unwrap();
            let (reference, _) = reference_graph(&inv).unwrap();
            assert_eq!(reference.edges().collect::<Vec<_>>(), naive);
            for bs in settings_grid() {
                let cg = build_graph(&inv, &bs).unwrap();
                assert_eq!(cg.graph, reference, "n={n} eps={eps} dmin={dmin} {bs:?}");
                assert!(cg.weights.unwrap().iter().all(|&w| w == 1.0));
            }
        }
    }
}

#[test]
fn weighted_graph_has_the_binary_edges_and_clipper_weights() {
    let (src, dst) = associations(300, 0.2, 9);
    let (eps, sigma) = (0.05, 0.02);
    let binary = PairwiseDistance::new(&src, &dst, &DistanceSettings::binary(eps)).unwrap();
    let inv = PairwiseDistance::new(&src, &dst, &DistanceSettings::gaussian(eps, sigma)).unwrap();
    let unweighted = build_graph(&binary, &BuildSettings::default()).unwrap();
    let (reference, ref_w) = reference_graph(&inv).unwrap();
    for bs in settings_grid() {
        let cg = build_graph(&inv, &bs).unwrap();
        assert_eq!(cg.graph, unweighted.graph);
        assert_eq!(cg.graph, reference);
        let w = cg.weights.unwrap();
        assert_eq!(w, ref_w, "{bs:?}");
        for ((i, j), &wk) in cg.graph.edges().zip(&w) {
            let (a, b) = (
                norm(src[i as usize], src[j as usize]),
                norm(dst[i as usize], dst[j as usize]),
            );
            let c = (a - b).abs();
            assert!(c <= eps);
            let expect = (-c * c / (2.0 * sigma * sigma)).exp();
            assert!(
                (wk - expect).abs() <= 1e-12 * expect.max(1e-300),
                "{wk} vs {expect}"
            );
            assert!(wk > 0.0 && wk <= 1.0);
        }
    }
    // unweighted builds carry no weights
    assert!(unweighted.weights.is_none());
}

#[test]
fn inliers_form_a_clique() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let r = random_rotation(&mut rng);
    let src: Vec<P> = (0..40)
        .map(|_| [0, 1, 2].map(|_| rng.gen_range(-1.0..1.0)))
        .collect();
    let dst: Vec<P> = src.iter().map(|&p| apply(&r, [1.0, 2.0, 3.0], p)).collect();
    let inv = PairwiseDistance::new(&src, &dst, &DistanceSettings::binary(1e-9)).unwrap();
    let g = build_graph(&inv, &BuildSettings::default()).unwrap().graph;
    assert_eq!(g.m(), 40 * 39 / 2);
}

#[test]
fn distinctness_on_all_to_all_candidates() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let r = random_rotation(&mut rng);
    let cloud: Vec<P> = (0..9)
        .map(|_| [0, 1, 2].map(|_| rng.gen_range(-1.0..1.0)))
        .collect();
    let moved: Vec<P> = cloud
        .iter()
        .map(|&p| apply(&r, [0.5, 0.0, -0.5], p))
        .collect();
    let target: Vec<P> = moved[..7].to_vec(); // the target sees 7 of the 9 points
    let pairs = all_to_all(cloud.len(), target.len()).unwrap();
    assert_eq!(pairs.len(), 63);
    assert_eq!(pairs[8], (1, 1));
    let (p, q) = gather(&cloud, &target, &pairs).unwrap();
    let inv = PairwiseDistance::new(&p, &q, &DistanceSettings::binary(1e-9)).unwrap();
    let (s_idx, t_idx): (Vec<u32>, Vec<u32>) = pairs.iter().copied().unzip();
    let d = Distinct::new(inv.clone(), s_idx, t_idx).unwrap();
    let (reference, _) = reference_graph(&d).unwrap();
    for bs in settings_grid() {
        assert_eq!(build_graph(&d, &bs).unwrap().graph, reference);
    }
    // naive: consistent distances and no shared endpoint
    for a in 0..pairs.len() {
        for b in a + 1..pairs.len() {
            let (pa, pb) = (pairs[a], pairs[b]);
            let shares = pa.0 == pb.0 || pa.1 == pb.1;
            let edge = !shares && inv.score(a, b) > 0.0;
            assert_eq!(reference.has_edge(a as u32, b as u32), edge);
        }
    }
    // the true matches (i, i), i < 7, form the maximum clique
    let r = max_clique(
        &reference,
        &SolverConfig::default_for(Solver::Exact),
        &SolveOptions::default(),
    )
    .unwrap();
    let truth: Vec<u32> = (0..7).map(|i| i * 7 + i).collect();
    assert_eq!(r.vertices, truth);
    // without distinctness, (s, t) and (s, t') with t ≈ t' would also be edges
    assert!(
        build_graph(&inv, &BuildSettings::default())
            .unwrap()
            .graph
            .m()
            >= reference.m()
    );
}

fn unit(v: P) -> P {
    let l = norm(v, [0.0; 3]);
    v.map(|x| x / l)
}

#[test]
fn point_normal_invariant() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let r = random_rotation(&mut rng);
    let n = 120;
    let p: Vec<P> = (0..n)
        .map(|_| [0, 1, 2].map(|_| rng.gen_range(0.0..1.0)))
        .collect();
    let nrm: Vec<P> = (0..n)
        .map(|_| unit([0, 1, 2].map(|_| rng.gen_range(-1.0..1.0))))
        .collect();
    // 60 inliers under (R, t), normals rotated; 60 outliers with the same points but random normals
    let q: Vec<P> = p.iter().map(|&x| apply(&r, [1.0, 1.0, 1.0], x)).collect();
    let mut m: Vec<P> = nrm.iter().map(|&x| apply(&r, [0.0; 3], x)).collect();
    for v in m.iter_mut().skip(60) {
        *v = unit([0, 1, 2].map(|_| rng.gen_range(-1.0..1.0)));
    }
    let s = PointNormalSettings::binary(1e-6, 0.05);
    let inv = PointNormal::new(&p, &nrm, &q, &m, &s).unwrap();
    let (reference, _) = reference_graph(&inv).unwrap();
    for bs in settings_grid() {
        assert_eq!(build_graph(&inv, &bs).unwrap().graph, reference);
    }
    // every inlier pair is an edge; the distance test alone would accept every pair
    for i in 0..60u32 {
        for j in i + 1..60 {
            assert!(reference.has_edge(i, j));
        }
    }
    let outlier_edges = reference.edges().filter(|&(_, j)| j >= 60).count();
    assert!(outlier_edges < 60 * 120 / 10, "{outlier_edges}");
    // an independent check of one pair's angles
    let angle = |a: P, b: P| {
        (a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
            .clamp(-1.0, 1.0)
            .acos()
    };
    for (i, j) in [(0usize, 70usize), (61, 99), (3, 4)] {
        let u = unit([0, 1, 2].map(|a| p[j][a] - p[i][a]));
        let v = unit([0, 1, 2].map(|a| q[j][a] - q[i][a]));
        let ok = (angle(nrm[i], u) - angle(m[i], v)).abs() <= 0.05
            && (angle(nrm[j], u) - angle(m[j], v)).abs() <= 0.05
            && (angle(nrm[i], nrm[j]) - angle(m[i], m[j])).abs() <= 0.05;
        assert_eq!(
            reference.has_edge(i as u32, j as u32),
            ok,
            "pair ({i}, {j})"
        );
    }
    // flipping target normals breaks the oriented test but not the unoriented one
    let flipped: Vec<P> = m.iter().map(|v| v.map(|x| -x)).collect();
    let mut un = s;
    un.oriented = false;
    let g_flip = build_graph(
        &PointNormal::new(&p, &nrm, &q, &flipped, &un).unwrap(),
        &BuildSettings::default(),
    )
    .unwrap()
    .graph;
    for i in 0..60u32 {
        assert!(g_flip.has_edge(i, i + 1 - (i == 59) as u32 * 2));
    }
    let g_or = build_graph(
        &PointNormal::new(&p, &nrm, &q, &flipped, &s).unwrap(),
        &BuildSettings::default(),
    )
    .unwrap()
    .graph;
    // n_i·u flips sign under a flip of every normal, so inlier pairs are no longer edges
    // (except where the angle is near π/2)
    assert!(
        g_or.induced_subgraph(&(0..60).collect::<Vec<_>>())
            .unwrap()
            .m()
            < 60 * 59 / 4
    );
    // weights: product of Gaussians, same edges
    let mut w = s;
    w.sigmas = Some((0.01, 0.02));
    let wi = PointNormal::new(&p, &nrm, &q, &m, &w).unwrap();
    let cg = build_graph(
        &wi,
        &BuildSettings {
            weighted: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(cg.graph, reference);
    assert!(cg.weights.unwrap().iter().all(|&x| x > 0.0 && x <= 1.0));
}

#[test]
fn bad_input_is_rejected() {
    let ok = [[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let s = DistanceSettings::binary(0.1);
    assert!(matches!(
        PairwiseDistance::new(&ok, &ok[..2], &s),
        Err(ConsistencyError::LengthMismatch {
            left: 3,
            right: 2,
            ..
        })
    ));
    assert!(matches!(
        PairwiseDistance::new(&ok[..1], &ok[..1], &s),
        Err(ConsistencyError::TooFew { n: 1 })
    ));
    let mut nan = ok;
    nan[2][1] = f64::NAN;
    assert!(matches!(
        PairwiseDistance::new(&ok, &nan, &s),
        Err(ConsistencyError::NonFinite { index: 2, .. })
    ));
    for bad in [
        DistanceSettings::binary(-1.0),
        DistanceSettings::binary(f64::NAN),
        DistanceSettings::gaussian(0.1, 0.0),
        DistanceSettings {
            min_distance: f64::INFINITY,
            ..s
        },
    ] {
        assert!(matches!(
            PairwiseDistance::new(&ok, &ok, &bad),
            Err(ConsistencyError::InvalidSetting { .. })
        ));
    }
    let inv = PairwiseDistance::new(&ok, &ok, &s).unwrap();
    for bad in [
        BuildSettings {
            threads: Some(0),
            ..Default::default()
        },
        BuildSettings {
            row_block: 0,
            ..Default::default()
        },
        BuildSettings {
            col_tile: 0,
            ..Default::default()
        },
    ] {
        assert!(matches!(
            build_graph(&inv, &bad),
            Err(ConsistencyError::InvalidSetting { .. })
        ));
    }
    assert!(matches!(
        Distinct::new(inv.clone(), vec![0, 1], vec![0, 1, 2]),
        Err(ConsistencyError::LengthMismatch { .. })
    ));
    assert!(matches!(
        gather(&ok, &ok, &[(0, 3)]),
        Err(ConsistencyError::IndexOutOfRange {
            index: 3,
            len: 3,
            ..
        })
    ));
    assert!(matches!(
        all_to_all(1 << 20, 1 << 20),
        Err(ConsistencyError::TooMany { .. })
    ));
    let zero = [[0.0; 3], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]];
    assert!(matches!(
        PointNormal::new(
            &ok,
            &zero,
            &ok,
            &zero,
            &PointNormalSettings::binary(0.1, 0.1)
        ),
        Err(ConsistencyError::ZeroNormal { index: 0, .. })
    ));
}

/// The MAC 3DMatch correspondences: m for ε = 2τ (the same counts as an independent numpy
/// evaluation of the test; the fpfh_correspondences README quotes TEASER++'s graph, about
/// 0.6 % smaller) and the clique numbers of data_exact.rs.
#[test]
fn real_3dmatch_edge_counts_and_clique_numbers() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let (src, dst) = common::read_correspondences(
        &data.join("registration/3dmatch_mac_correspondences/corr_data.txt"),
    );
    assert_eq!(src.len(), 5678);
    for (tau, m, omega) in [
        (0.025, 809_605, 53),
        (0.05, 1_567_895, 149),
        (0.1, 2_902_607, 307),
    ] {
        let inv = PairwiseDistance::new(&src, &dst, &DistanceSettings::binary(2.0 * tau)).unwrap();
        let g1 = build_graph(
            &inv,
            &BuildSettings {
                threads: Some(1),
                ..Default::default()
            },
        )
        .unwrap()
        .graph;
        let g2 = build_graph(
            &inv,
            &BuildSettings {
                threads: Some(2),
                ..Default::default()
            },
        )
        .unwrap()
        .graph;
        assert_eq!(g1, g2);
        assert_eq!(g1.m(), m, "tau = {tau}");
        let r = max_clique(
            &g2,
            &SolverConfig::default_for(Solver::Exact),
            &SolveOptions {
                threads: Some(2),
                time_limit: Some(std::time::Duration::from_secs(300)),
            },
        )
        .unwrap();
        assert!(r.optimal);
        assert_eq!(r.size(), omega, "tau = {tau}");
    }
}

#[test]
fn graph_order_matches_weights_order() {
    // weights[k] belongs to the k-th edge of graph.edges(), also with a custom invariant
    struct Custom;
    impl Invariant for Custom {
        fn len(&self) -> usize {
            50
        }
        fn score(&self, i: usize, j: usize) -> f64 {
            if (i * 7 + j * 3) % 5 == 0 {
                1.0 / (1.0 + (i + j) as f64)
            } else {
                0.0
            }
        }
    }
    let cg = build_graph(
        &Custom,
        &BuildSettings {
            weighted: true,
            threads: Some(2),
            row_block: 4,
            col_tile: 9,
        },
    )
    .unwrap();
    let w = cg.weights.unwrap();
    assert_eq!(w.len(), cg.graph.m());
    for ((i, j), wk) in cg.graph.edges().zip(w) {
        assert_eq!(wk, Custom.score(i as usize, j as usize));
    }
    let _: &Graph = &cg.graph;
}
