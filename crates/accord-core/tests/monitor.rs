//! A caller's `Monitor` stops long calls (the clique solvers, the consistency-graph builder)
//! and sees their progress; a time limit on the builder is an error, never a partial graph.

use accord_core::clique::{is_clique, max_clique_monitored, SolveOptions, Solver, SolverConfig};
use accord_core::consistency::{
    build_graph, build_graph_monitored, BuildSettings, ConsistencyError, DistanceSettings,
    PairwiseDistance,
};
use accord_core::graph::Graph;
use accord_core::monitor::Monitor;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Duration;

/// G(n, p): dense enough at n = 250, p = 0.9 that no exact solver finishes in minutes.
fn random_graph(n: usize, p: f64, seed: u64) -> Graph {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut edges = vec![];
    for u in 0..n as u32 {
        for v in u + 1..n as u32 {
            if rng.gen_bool(p) {
                edges.push((u, v));
            }
        }
    }
    Graph::from_edges(n, edges).unwrap()
}

#[test]
fn a_stop_request_ends_every_solver_with_a_clique_not_proven_optimal() {
    let g = random_graph(250, 0.9, 1);
    for solver in Solver::names() {
        let solver: Solver = solver.parse().unwrap();
        let monitor = Monitor::new();
        let stopper = monitor.clone();
        // stop from another thread while the solver runs (a hang fails the test by time-out)
        let t = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(50));
            stopper.stop();
        });
        let config = SolverConfig::default_for(solver);
        let r = max_clique_monitored(&g, &config, &SolveOptions::default(), &monitor).unwrap();
        t.join().unwrap();
        assert!(is_clique(&g, &r.vertices), "{solver:?}");
        if solver.is_exact() {
            assert!(r.stats.timed_out && !r.optimal, "{solver:?}: {:?}", r.stats);
        }
    }
}

fn cloud(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| [0, 1, 2].map(|_| rng.gen_range(0.0..1.0)))
        .collect()
}

#[test]
fn the_builder_reports_progress_and_honours_stop_and_time_limit() {
    let (p, q) = (cloud(3000, 1), cloud(3000, 2));
    let inv = PairwiseDistance::new(&p, &q, &DistanceSettings::binary(0.01)).unwrap();
    let settings = BuildSettings::default();

    let monitor = Monitor::new();
    let cg =
        build_graph_monitored(&inv, &settings, Some(Duration::from_secs(600)), &monitor).unwrap();
    assert_eq!(monitor.fraction(), Some(1.0));
    assert_eq!(cg.graph, build_graph(&inv, &settings).unwrap().graph);

    let stopped = Monitor::new();
    stopped.stop();
    assert_eq!(
        build_graph_monitored(&inv, &settings, None, &stopped),
        Err(ConsistencyError::Stopped)
    );

    let e = build_graph_monitored(
        &inv,
        &settings,
        Some(Duration::from_nanos(1)),
        &Monitor::new(),
    );
    match e {
        Err(ConsistencyError::TimeLimit {
            fraction, pairs, ..
        }) => {
            assert_eq!(pairs, 3000 * 2999 / 2);
            assert!((0.0..1.0).contains(&fraction), "{fraction}");
        }
        other => panic!("expected a time-limit error, got {other:?}"),
    }
}

#[test]
fn a_stop_request_ends_normals_and_fpfh() {
    use accord_core::features::{
        estimate_normals_monitored, fpfh_monitored, FeatureError, FpfhSettings, NormalSettings,
    };
    let p = cloud(2000, 3);
    let up = vec![[0.0, 0.0, 1.0]; p.len()];
    let stopped = Monitor::new();
    stopped.stop();
    let normals = estimate_normals_monitored(&p, &NormalSettings::default(), &stopped);
    assert_eq!(normals, Err(FeatureError::Stopped));
    let f = fpfh_monitored(&p, &up, &FpfhSettings::with_radius(0.1), &stopped);
    assert_eq!(f.map(|_| ()), Err(FeatureError::Stopped));
    // not stopped: the same as the plain calls
    let live = Monitor::new();
    assert_eq!(
        estimate_normals_monitored(&p, &NormalSettings::default(), &live).unwrap(),
        accord_core::features::estimate_normals(&p, &NormalSettings::default()).unwrap()
    );
}

#[test]
fn a_stop_request_ends_the_readers() {
    use accord_core::graph::{read_graph_monitored, ReadError};
    use accord_core::pointcloud::{read_point_cloud_monitored, PointCloudError, ReadOptions};
    let dir = std::env::temp_dir().join(format!("accord-stop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let graph = dir.join("g.clq");
    std::fs::write(&graph, "p edge 3 2\ne 1 2\ne 2 3\n").unwrap();
    let cloud = dir.join("c.xyz");
    std::fs::write(&cloud, "0 0 0\n1 0 0\n0 1 0\n").unwrap();
    let stopped = Monitor::new();
    stopped.stop();
    let live = Monitor::new();
    let err = read_graph_monitored(&graph, None, &stopped).unwrap_err();
    assert!(matches!(err, ReadError::Stopped { .. }), "{err}");
    assert_eq!(
        err.to_string(),
        format!(
            "{}: reading stopped before the end of the file",
            graph.display()
        )
    );
    assert_eq!(
        read_graph_monitored(&graph, None, &live).unwrap().graph.m(),
        2
    );
    let options = ReadOptions::default();
    let err = read_point_cloud_monitored(&cloud, &options, &stopped).unwrap_err();
    assert!(matches!(err, PointCloudError::Stopped { .. }), "{err}");
    let read = read_point_cloud_monitored(&cloud, &options, &live).unwrap();
    assert_eq!(read.cloud.points.len(), 3);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_stop_request_ends_icp_ransac_gnc_and_descriptor_matching() {
    use accord_core::features::{match_descriptors_monitored, FeatureError, MatchSettings};
    use accord_core::geometry::{
        ransac_monitored, refine_gnc_monitored, refine_icp_monitored, GeometryError, GncSettings,
        IcpSettings, RansacSettings, Rigid,
    };
    let p = cloud(500, 4);
    let t = Rigid::from_axis_angle([0.0, 0.0, 1.0], 0.1, [0.01, 0.0, 0.0]);
    let q = t.apply_all(&p);
    let stopped = Monitor::new();
    stopped.stop();
    let live = Monitor::new();
    let id = Rigid::identity();
    let icp = IcpSettings::new(0.5);
    assert_eq!(
        refine_icp_monitored(&p, &q, None, &id, &icp, &stopped).map(|_| ()),
        Err(GeometryError::Stopped)
    );
    assert!(refine_icp_monitored(&p, &q, None, &id, &icp, &live).is_ok());
    let ransac = RansacSettings::new(1e-6);
    assert_eq!(
        ransac_monitored(&p, &q, &ransac, &stopped).map(|_| ()),
        Err(GeometryError::Stopped)
    );
    assert_eq!(
        ransac_monitored(&p, &q, &ransac, &live)
            .unwrap()
            .inliers
            .len(),
        500
    );
    // GNC polls between iterations: make the first fit leave outliers so that it iterates
    let mut q_out = q.clone();
    for x in q_out.iter_mut().step_by(5) {
        x[2] += 1.0;
    }
    let gnc = GncSettings::new(1e-3);
    assert_eq!(
        refine_gnc_monitored(&p, &q_out, None, &gnc, &stopped).map(|_| ()),
        Err(GeometryError::Stopped)
    );
    assert_eq!(
        refine_gnc_monitored(&p, &q_out, None, &gnc, &live)
            .unwrap()
            .inliers
            .len(),
        400
    );
    let flat: Vec<f64> = p.iter().flatten().copied().collect();
    let m = MatchSettings::default();
    assert_eq!(
        match_descriptors_monitored(&flat, &flat, 3, &m, &stopped).map(|_| ()),
        Err(FeatureError::Stopped)
    );
    let pairs = match_descriptors_monitored(&flat, &flat, 3, &m, &live)
        .unwrap()
        .pairs;
    assert_eq!(pairs.len(), 500);
}
