//! Integration tests of the continuous / heuristic clique solvers against brute force.

use accord_core::clique::{
    is_clique, is_maximal, max_clique, CliqueError, SettingValue, SolveOptions, Solver,
    SolverConfig,
};
use accord_core::graph::Graph;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

const HEURISTICS: [Solver; 6] = [
    Solver::Relax,
    Solver::ClipperPlus,
    Solver::Pelillo,
    Solver::Ding,
    Solver::BelachewGillis,
    Solver::Clipper,
];

fn random_graph(n: usize, p: f64, rng: &mut ChaCha8Rng) -> Graph {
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

/// ω by Bron–Kerbosch with pivoting over u32 bitmasks (n ≤ 32).
fn brute_omega(g: &Graph) -> usize {
    let n = g.n();
    let nb: Vec<u32> = (0..n as u32)
        .map(|v| g.neighbors(v).iter().fold(0u32, |m, &w| m | 1 << w))
        .collect();
    fn bk(r: usize, mut p: u32, mut x: u32, nb: &[u32], best: &mut usize) {
        if p == 0 && x == 0 {
            *best = (*best).max(r);
            return;
        }
        if r + (p.count_ones() as usize) <= *best {
            return;
        }
        let pivot = (p | x).trailing_zeros() as usize;
        let mut cand = p & !nb[pivot];
        while cand != 0 {
            let v = cand.trailing_zeros() as usize;
            cand &= cand - 1;
            bk(r + 1, p & nb[v], x & nb[v], nb, best);
            p &= !(1 << v);
            x |= 1 << v;
        }
    }
    let mut best = 0;
    let all = if n == 32 { u32::MAX } else { (1u32 << n) - 1 };
    bk(0, all, 0, &nb, &mut best);
    best
}

fn solve(g: &Graph, s: Solver, threads: Option<usize>) -> accord_core::clique::Clique {
    let opts = SolveOptions {
        threads,
        ..Default::default()
    };
    max_clique(g, &SolverConfig::default_for(s), &opts)
        .unwrap_or_else(|e| panic!("{s} failed: {e}"))
}

#[test]
fn brute_force_reference_is_right() {
    let g = Graph::from_edges(5, [(0, 1), (0, 2), (1, 2), (2, 3), (3, 4)]).unwrap();
    assert_eq!(brute_omega(&g), 3);
    assert_eq!(brute_omega(&Graph::empty(4).unwrap()), 1);
}

#[test]
fn every_heuristic_returns_a_maximal_clique_within_omega() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut optimal_claims = 0;
    for trial in 0..240 {
        let n = 1 + trial % 20;
        let p = [0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95, 1.0][trial % 8];
        let g = random_graph(n, p, &mut rng);
        let omega = brute_omega(&g);
        for s in HEURISTICS {
            let r = solve(&g, s, None);
            assert!(is_clique(&g, &r.vertices), "{s} trial {trial}");
            assert!(is_maximal(&g, &r.vertices), "{s} trial {trial} not maximal");
            assert!(
                r.size() <= omega,
                "{s} trial {trial}: {} > ω = {omega}",
                r.size()
            );
            assert!(r.upper_bound >= omega, "{s} trial {trial}: bound below ω");
            if r.optimal {
                assert_eq!(r.size(), omega, "{s} trial {trial} claims optimality");
                optimal_claims += (s == Solver::ClipperPlus) as usize;
            }
            assert!(r.vertices.windows(2).all(|w| w[0] < w[1]));
        }
    }
    assert!(
        optimal_claims > 50,
        "clipperplus certified only {optimal_claims} graphs"
    );
}

#[test]
fn heuristics_are_deterministic_and_thread_independent() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for trial in 0..20 {
        let g = random_graph(40 + trial, 0.5 + 0.02 * trial as f64, &mut rng);
        for s in HEURISTICS {
            let a = solve(&g, s, Some(1));
            let b = solve(&g, s, Some(2));
            let c = solve(&g, s, Some(1));
            assert_eq!(a.vertices, b.vertices, "{s}: threads 1 vs 2");
            assert_eq!(a.vertices, c.vertices, "{s}: repeated run");
        }
    }
}

#[test]
fn seed_is_a_setting_and_changes_nothing_about_validity() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let g = random_graph(60, 0.6, &mut rng);
    for s in HEURISTICS {
        for seed in [0i64, 1, 17] {
            let mut cfg = SolverConfig::default_for(s);
            cfg.settings_mut()
                .set("seed", SettingValue::Int(seed))
                .unwrap();
            let r1 = max_clique(&g, &cfg, &SolveOptions::default()).unwrap();
            let r2 = max_clique(&g, &cfg, &SolveOptions::default()).unwrap();
            assert_eq!(r1.vertices, r2.vertices, "{s} seed {seed}");
            assert!(is_maximal(&g, &r1.vertices));
        }
    }
}

#[test]
fn settings_are_validated() {
    let bad: [(Solver, &str, SettingValue); 10] = [
        (Solver::Relax, "sigma", SettingValue::Float(1.5)),
        (Solver::Relax, "beta", SettingValue::Float(0.0)),
        (Solver::Relax, "max_inner", SettingValue::Int(0)),
        (Solver::ClipperPlus, "alpha_min", SettingValue::Float(-1.0)),
        (Solver::ClipperPlus, "restarts", SettingValue::Int(5000)),
        (Solver::Pelillo, "regularization", SettingValue::Float(1.0)),
        (Solver::Ding, "exponent", SettingValue::Float(0.0)),
        (Solver::BelachewGillis, "d_growth", SettingValue::Float(1.0)),
        (Solver::Clipper, "step", SettingValue::Float(0.0)),
        (Solver::Clipper, "tol_u", SettingValue::Float(f64::NAN)),
    ];
    let g = Graph::empty(3).unwrap();
    for (s, name, v) in bad {
        let mut cfg = SolverConfig::default_for(s);
        cfg.settings_mut().set(name, v).unwrap();
        let e = max_clique(&g, &cfg, &SolveOptions::default()).unwrap_err();
        assert!(
            matches!(e, CliqueError::InvalidSetting { .. }),
            "{s}.{name}: {e}"
        );
    }
    for s in HEURISTICS {
        let mut cfg = SolverConfig::default_for(s);
        assert!(cfg.validate().is_ok());
        assert!(matches!(
            cfg.settings_mut().set("nope", SettingValue::Int(1)),
            Err(CliqueError::UnknownSetting { .. })
        ));
        assert!(cfg
            .settings_mut()
            .set("seed", SettingValue::Bool(true))
            .is_err());
        // every listed field can be set back to its own value
        let fields = cfg.settings().fields();
        for (name, value, _) in fields {
            cfg.settings_mut().set(name, value).unwrap();
        }
        assert_eq!(cfg, SolverConfig::default_for(s));
    }
}

#[test]
fn clipperplus_finds_a_planted_clique() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (n, k) = (300, 25);
    let mut edges = vec![];
    for u in 0..n as u32 {
        for v in u + 1..n as u32 {
            if rng.gen_bool(0.1) {
                edges.push((u, v));
            }
        }
    }
    let mut ids: Vec<u32> = (0..n as u32).collect();
    for i in 0..k {
        let j = rng.gen_range(i..n);
        ids.swap(i, j);
    }
    let mut planted = ids[..k].to_vec();
    planted.sort_unstable();
    for (i, &a) in planted.iter().enumerate() {
        for &b in &planted[i + 1..] {
            edges.push((a, b));
        }
    }
    let g = Graph::from_edges(n, edges).unwrap();
    let r = solve(&g, Solver::ClipperPlus, None);
    assert_eq!(r.vertices, planted);
    let r = solve(&g, Solver::Relax, None);
    assert_eq!(r.vertices, planted);
}

fn data_file(rel: &str) -> Option<PathBuf> {
    let root = std::env::var_os("ACCORD_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"));
    let p = root.join(rel);
    if p.exists() {
        Some(p)
    } else if std::env::var("ACCORD_REQUIRE_DATA").as_deref() == Ok("1") {
        panic!("required data file {p:?} is missing (ACCORD_REQUIRE_DATA=1)");
    } else {
        eprintln!("skipping: data file {p:?} not found (set ACCORD_DATA)");
        None
    }
}

/// Minimal DIMACS `.clq` reader for the test (the real reader lives in `graph::io`).
fn read_clq(path: &PathBuf) -> Graph {
    let text = std::fs::read_to_string(path).unwrap();
    let mut n = 0;
    let mut edges = vec![];
    for line in text.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        match t.first() {
            Some(&"p") => n = t[2].parse().unwrap(),
            Some(&"e") => edges.push((
                t[1].parse::<u32>().unwrap() - 1,
                t[2].parse::<u32>().unwrap() - 1,
            )),
            _ => {}
        }
    }
    Graph::from_edges(n, edges).unwrap()
}

#[test]
fn vertex_transitive_dimacs_graphs_give_valid_cliques() {
    for (name, omega) in [("hamming8-4", 16), ("keller4", 11)] {
        let Some(p) = data_file(&format!("dimacs/{name}.clq")) else {
            continue;
        };
        let g = read_clq(&p);
        for s in HEURISTICS {
            let r = solve(&g, s, None);
            assert!(is_clique(&g, &r.vertices) && is_maximal(&g, &r.vertices));
            assert!(r.size() <= omega && r.upper_bound >= omega, "{s} on {name}");
            eprintln!("{name}: {s} size {} (ω = {omega})", r.size());
        }
    }
}
