//! `exact` on the real benchmark graphs in `shared/data` (ω known), as far as CI time allows:
//! the optimum, proven, and the same vertices at any thread count.
//!
//! Graphs whose proof takes more than a few seconds here (p_hat500-3, brock400_*, C250.9,
//! keller5) are left to the benchmarks (`python -m benchmarks maxclique`,
//! `python -m benchmarks.frontier`). gen400_p0.9_55 stays: there the local search finds ω
//! and the iterated-greedy colour bound proves it, so its clique is the local search's.

mod common;

use accord_core::clique::{is_clique, max_clique, SolveOptions, Solver, SolverConfig};
use accord_core::graph::{read_graph, Graph};
use std::path::Path;
use std::time::Duration;

const SLOW: &[&str] = &[
    "p_hat500-3",
    "brock400_1",
    "brock400_4",
    "C250.9",
    "keller5",
];

fn solve_exact(g: &Graph, threads: usize) -> accord_core::clique::Clique {
    let opts = SolveOptions {
        // a safety net against a hang, not a performance check
        time_limit: Some(Duration::from_secs(300)),
        threads: Some(threads),
    };
    max_clique(g, &SolverConfig::default_for(Solver::Exact), &opts).unwrap()
}

/// ω proven at every thread count, and the same vertices at 1, 2 and 4 threads and across
/// repeated runs (the canonical maximum clique, whatever the workers' scheduling).
fn check(name: &str, g: &Graph, omega: usize) {
    let mut first: Option<Vec<u32>> = None;
    for threads in [1, 2, 4, 2, 4] {
        let r = solve_exact(g, threads);
        assert!(is_clique(g, &r.vertices), "{name}");
        assert_eq!(r.size(), omega, "{name} threads={threads}");
        assert!(r.optimal && r.upper_bound == omega, "{name} not proven");
        match &first {
            None => first = Some(r.vertices),
            Some(c) => assert_eq!(
                &r.vertices, c,
                "{name}: another clique at threads={threads}"
            ),
        }
    }
}

#[test]
fn dimacs_graphs_reach_known_optima() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let table = std::fs::read_to_string(data.join("dimacs/OPTIMA.tsv")).unwrap();
    let mut checked = 0;
    for line in table.lines().skip(1) {
        let f: Vec<&str> = line.split('\t').collect();
        let (name, omega) = (f[0], f[3].parse::<usize>().unwrap());
        if SLOW.contains(&name) {
            continue;
        }
        let g = read_graph(data.join(format!("dimacs/{name}.clq")), None)
            .unwrap()
            .graph;
        check(name, &g, omega);
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} DIMACS graphs checked");
}

#[test]
fn snap_graphs_reach_known_optima() {
    let Some(data) = common::data_dir() else {
        return;
    };
    // ω from the table in sparse/README.md: | file | graph | n | m | ω | source |
    let readme = std::fs::read_to_string(data.join("sparse/README.md")).unwrap();
    let mut checked = 0;
    for line in readme.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if cells.len() < 7 || !cells[1].ends_with(".txt") {
            continue;
        }
        let omega: usize = cells[5].parse().unwrap();
        let g = read_graph(data.join("sparse").join(cells[1]), None)
            .unwrap()
            .graph;
        check(cells[1], &g, omega);
        checked += 1;
    }
    assert_eq!(checked, 7, "expected the 7 SNAP graphs of sparse/README.md");
}

/// Consistency graph of correspondences `xs ys zs xt yt zt`: edge iff the pairwise
/// distances differ by at most 2τ.
fn consistency_graph(path: &Path, tau: f64) -> Graph {
    let (src, dst) = common::read_correspondences(path);
    let dist = |a: &[f64; 3], b: &[f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let mut edges = vec![];
    for i in 0..src.len() {
        for j in i + 1..src.len() {
            let d = dist(&src[i], &src[j]) - dist(&dst[i], &dst[j]);
            if d.abs() <= 2.0 * tau {
                edges.push((i as u32, j as u32));
            }
        }
    }
    Graph::from_edges(src.len(), edges).unwrap()
}

#[test]
fn registration_consistency_graphs_reach_known_optima() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let path = data.join("registration/3dmatch_mac_correspondences/corr_data.txt");
    for (tau, omega) in [(0.025, 53), (0.05, 149), (0.1, 307)] {
        let g = consistency_graph(&path, tau);
        assert_eq!(g.n(), 5678);
        check(&format!("3dmatch tau={tau}"), &g, omega);
    }
}
