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
