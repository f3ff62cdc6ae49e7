//! Exact solvers against brute force on small random graphs, the same clique at any thread
//! count, and their time-limit behaviour.

use accord_core::clique::{is_clique, max_clique, SolveOptions, Solver, SolverConfig};
use accord_core::graph::Graph;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Duration;

/// ω by exhaustive search over vertex subsets, largest first (n <= 20).
fn brute_force_omega(g: &Graph) -> usize {
    let n = g.n();
    let mut adj = vec![0u32; n];
    for (u, v) in g.edges() {
        adj[u as usize] |= 1 << v;
        adj[v as usize] |= 1 << u;
    }
    let mut best = 0;
    for mask in 0u32..(1u32 << n) {
        let size = mask.count_ones() as usize;
        if size <= best {
            continue;
        }
        let ok = (0..n).all(|v| mask >> v & 1 == 0 || (mask & !(1 << v)) & !adj[v] == 0);
        if ok {
            best = size;
        }
    }
    best
}

fn random_graph(rng: &mut ChaCha8Rng, n: usize, p: f64) -> Graph {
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

fn exact_solvers() -> Vec<Solver> {
    Solver::ALL
        .iter()
        .copied()
        .filter(|s| s.is_exact())
        .collect()
}

#[test]
fn exact_solvers_match_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for trial in 0..600 {
        let n = rng.gen_range(0..=20);
        let p = [0.05, 0.2, 0.4, 0.6, 0.8, 0.9, 0.97, 1.0][trial % 8];
        let g = random_graph(&mut rng, n, p);
        let omega = brute_force_omega(&g);
        for solver in exact_solvers() {
            for threads in [1, 2] {
                let opts = SolveOptions {
                    threads: Some(threads),
                    ..Default::default()
                };
                let r = max_clique(&g, &SolverConfig::default_for(solver), &opts).unwrap();
                assert!(is_clique(&g, &r.vertices));
                assert_eq!(r.size(), omega, "{solver} trial {trial} n={n} p={p}");
                assert!(
                    r.optimal && r.upper_bound == omega,
                    "{solver} trial {trial}"
                );
            }
        }
    }
}

#[test]
fn exact_variants_match_brute_force() {
    use accord_core::clique::SettingValue;
    let variants: [&[(&str, SettingValue)]; 5] = [
        &[("recolour", SettingValue::Bool(false))],
        &[("bitset_limit", SettingValue::Int(0))], // neighbour-list subproblem construction
        &[("maxsat", SettingValue::Bool(false))],
        &[
            ("maxsat", SettingValue::Bool(false)),
            ("infra_chromatic", SettingValue::Bool(true)),
        ],
        &[
            ("maxsat", SettingValue::Bool(true)),
            ("recolour", SettingValue::Bool(false)),
        ],
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for trial in 0..400 {
        let n = rng.gen_range(1..=20);
        let p = [0.3, 0.6, 0.85, 0.95][trial % 4];
        let g = random_graph(&mut rng, n, p);
        let omega = brute_force_omega(&g);
        for variant in variants {
            let mut config = SolverConfig::default_for(Solver::Exact);
            for (name, value) in variant {
                config.settings_mut().set(name, *value).unwrap();
            }
            let r = max_clique(&g, &config, &SolveOptions::default()).unwrap();
            assert_eq!(r.size(), omega, "trial {trial} {variant:?}");
        }
    }
}

/// A sparse random graph on `n` vertices with a planted clique on `k` random vertices.
fn planted(rng: &mut ChaCha8Rng, n: usize, p: f64, k: usize) -> (Graph, Vec<u32>) {
    let mut vertices: Vec<u32> = (0..n as u32).collect();
    for i in 0..k {
        let j = rng.gen_range(i..n);
        vertices.swap(i, j);
    }
    let mut clique = vertices[..k].to_vec();
    clique.sort();
    let mut edges = vec![];
    for u in 0..n as u32 {
        for v in u + 1..n as u32 {
            if rng.gen_bool(p) {
                edges.push((u, v));
            }
        }
    }
    for (i, &a) in clique.iter().enumerate() {
        for &b in &clique[i + 1..] {
            edges.push((a, b));
        }
    }
    (Graph::from_edges(n, edges).unwrap(), clique)
}

#[test]
fn exact_finds_planted_clique_with_any_thread_count() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (g, clique) = planted(&mut rng, 2000, 0.02, 40);
    let mut sizes = vec![];
    for threads in [1, 2, 3] {
        let opts = SolveOptions {
            threads: Some(threads),
            ..Default::default()
        };
        for solver in exact_solvers() {
            let r = max_clique(&g, &SolverConfig::default_for(solver), &opts).unwrap();
            assert!(r.optimal, "{solver}");
            assert_eq!(r.vertices, clique, "{solver} threads={threads}");
            sizes.push(r.size());
        }
    }
    assert!(sizes.iter().all(|&s| s == 40));
}

#[test]
fn time_limit_returns_a_valid_bound() {
    // A dense random graph where proving optimality takes far longer than the limit.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let g = random_graph(&mut rng, 600, 0.9);
    for solver in exact_solvers() {
        let opts = SolveOptions {
            time_limit: Some(Duration::from_millis(100)),
            threads: Some(2),
        };
        let r = max_clique(&g, &SolverConfig::default_for(solver), &opts).unwrap();
        assert!(is_clique(&g, &r.vertices));
        assert!(r.size() >= 30, "{solver}: {}", r.size());
        assert!(!r.optimal && r.stats.timed_out, "{solver}");
        assert!(r.upper_bound > r.size() && r.upper_bound <= 600, "{solver}");
        // How fast the limit is honoured is measured by the benchmarks, not asserted on a
        // shared machine's wall clock.
    }
}

#[test]
fn an_expired_limit_stops_every_solver_in_its_first_phase() {
    // A large sparse random graph: the core decomposition, the colouring and the root loop
    // each take a while, none of them runs a search node, and the old root loop never read
    // the clock there. With a limit that has already expired every solver must stop at its
    // first check and say so (deterministic: the deadline is passed before the solve
    // starts), and still return a clique with a valid bound.
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    let n = 200_000u32;
    let edges: Vec<(u32, u32)> = (0..1_000_000)
        .map(|_| (rng.gen_range(0..n), rng.gen_range(0..n)))
        .collect();
    let g = Graph::from_edges(n as usize, edges).unwrap();
    for &solver in Solver::ALL {
        let opts = SolveOptions {
            time_limit: Some(Duration::ZERO),
            threads: Some(2),
        };
        let r = match max_clique(&g, &SolverConfig::default_for(solver), &opts) {
            Ok(r) => r,
            // the textbook baselines refuse a 200,000-vertex bitset matrix up front
            Err(accord_core::clique::CliqueError::TooLarge { .. }) => continue,
            Err(e) => panic!("{solver}: {e}"),
        };
        assert!(is_clique(&g, &r.vertices) && r.size() >= 1, "{solver}");
        assert!(r.stats.timed_out, "{solver} ignored an expired limit");
        assert!(!r.optimal && r.upper_bound > r.size(), "{solver}");
        if solver == Solver::Exact {
            assert_eq!(r.stats.nodes, 0, "exact searched after its limit");
        }
    }
}

#[test]
fn exact_variants_and_baselines_agree_on_larger_graphs() {
    use accord_core::clique::SettingValue;
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for trial in 0..60 {
        let n = rng.gen_range(30..=70);
        let p = [0.5, 0.7, 0.85, 0.95][trial % 4];
        let g = random_graph(&mut rng, n, p);
        let reference = max_clique(
            &g,
            &SolverConfig::default_for(Solver::Mcq),
            &SolveOptions::default(),
        )
        .unwrap();
        let mut configs: Vec<SolverConfig> = exact_solvers()
            .into_iter()
            .map(SolverConfig::default_for)
            .collect();
        for (name, value) in [
            ("infra_chromatic", SettingValue::Bool(true)),
            ("recolour", SettingValue::Bool(false)),
            ("bitset_limit", SettingValue::Int(0)),
            ("maxsat", SettingValue::Bool(false)),
        ] {
            let mut c = SolverConfig::default_for(Solver::Exact);
            c.settings_mut().set(name, value).unwrap();
            configs.push(c);
        }
        for c in configs {
            let r = max_clique(&g, &c, &SolveOptions::default()).unwrap();
            assert_eq!(r.size(), reference.size(), "trial {trial} {:?}", c);
            assert!(r.optimal);
        }
    }
}

#[test]
fn list_solvers_refuse_graphs_over_their_memory_limit() {
    use accord_core::clique::{CliqueError, SettingValue};
    let g = Graph::from_edges(1000, [(0, 1)]).unwrap();
    for solver in [Solver::Mcq, Solver::ParraBustos] {
        let mut c = SolverConfig::default_for(solver);
        c.settings_mut()
            .set("max_bitset_bytes", SettingValue::Int(1000))
            .unwrap();
        let err = max_clique(&g, &c, &SolveOptions::default()).unwrap_err();
        assert!(
            matches!(err, CliqueError::TooLarge { n: 1000, .. }),
            "{err}"
        );
        assert!(err.to_string().contains("use `exact`"));
    }
}

/// `count` disjoint planted cliques of `k` vertices on a sparse random background (whose own
/// cliques are far smaller), so the maximum clique is one of `count` ties.
fn tied_cliques(rng: &mut ChaCha8Rng, n: usize, p: f64, k: usize, count: usize) -> Graph {
    let mut vertices: Vec<u32> = (0..n as u32).collect();
    for i in 0..k * count {
        let j = rng.gen_range(i..n);
        vertices.swap(i, j);
    }
    let mut edges = vec![];
    for u in 0..n as u32 {
        for v in u + 1..n as u32 {
            if rng.gen_bool(p) {
                edges.push((u, v));
            }
        }
    }
    for clique in vertices[..k * count].chunks(k) {
        for (i, &a) in clique.iter().enumerate() {
            for &b in &clique[i + 1..] {
                edges.push((a, b));
            }
        }
    }
    Graph::from_edges(n, edges).unwrap()
}

#[test]
fn exact_solvers_return_the_same_clique_at_any_thread_count() {
    // Graphs with many maximum cliques: planted ties, and dense random graphs (whose
    // maximum cliques usually tie). Workers that find different ties must still agree.
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    let mut graphs = vec![];
    for _ in 0..4 {
        graphs.push(tied_cliques(&mut rng, 1000, 0.01, 8, 30));
    }
    for trial in 0..8 {
        graphs.push(random_graph(&mut rng, 90 + 10 * trial, 0.75));
    }
    for (index, g) in graphs.iter().enumerate() {
        for solver in exact_solvers() {
            if solver != Solver::Exact && g.n() > 100 && g.density() > 0.5 {
                continue; // the single-threaded textbook baselines are slow there
            }
            let solve = |threads| {
                let opts = SolveOptions {
                    threads: Some(threads),
                    ..Default::default()
                };
                let r = max_clique(g, &SolverConfig::default_for(solver), &opts).unwrap();
                assert!(r.optimal, "{solver} graph {index}");
                r.vertices
            };
            let reference = solve(1);
            for threads in [1, 2, 4, 2, 4] {
                assert_eq!(
                    solve(threads),
                    reference,
                    "{solver} graph {index} threads={threads}"
                );
            }
        }
    }
}

#[test]
fn exact_does_not_certify_after_its_limit_expired() {
    // A sparse background of 5,000 vertices, a dense random block (high core numbers, small
    // cliques) and a planted 40-clique: the greedy clique is the planted one after a few
    // hundred seeds and every root is pruned by its colour bound, so no search runs long
    // enough to read the clock. The old solver then read it nowhere, ignored an expired
    // limit and reported a proof; now the first phase notices it.
    let mut rng = ChaCha8Rng::seed_from_u64(37);
    let n = 5000u32;
    let mut edges: Vec<(u32, u32)> = (0..15_000)
        .map(|_| (rng.gen_range(0..n), rng.gen_range(0..n)))
        .collect();
    for u in 0..200 {
        for v in u + 1..200 {
            if rng.gen_bool(0.5) {
                edges.push((u, v));
            }
        }
    }
    for u in 200..240 {
        for v in u + 1..240 {
            edges.push((u, v));
        }
    }
    let g = Graph::from_edges(n as usize, edges).unwrap();
    let config = SolverConfig::default_for(Solver::Exact);
    let free = max_clique(&g, &config, &SolveOptions::default()).unwrap();
    assert!(free.optimal && free.size() == 40);
    let opts = SolveOptions {
        time_limit: Some(Duration::ZERO),
        threads: Some(1),
    };
    let r = max_clique(&g, &config, &opts).unwrap();
    assert!(is_clique(&g, &r.vertices));
    assert!(r.stats.timed_out, "an expired limit was ignored");
    assert!(!r.optimal, "a proof reported after the limit expired");
}

/// `exact` with its local-search path forced (`local_search_after = 0`: every graph counts
/// as hard; `local_search_density = 0`: sparse graphs too), alone and with the other bounds
/// switched, and with the local search off.
fn local_search_variants() -> Vec<SolverConfig> {
    use accord_core::clique::SettingValue;
    let forced: &[(&str, SettingValue)] = &[
        ("local_search_after", SettingValue::Int(0)),
        ("local_search_density", SettingValue::Float(0.0)),
    ];
    let extra: [&[(&str, SettingValue)]; 6] = [
        &[],
        &[("local_search_effort", SettingValue::Int(1))],
        &[("maxsat", SettingValue::Bool(false))],
        &[
            ("maxsat", SettingValue::Bool(false)),
            ("recolour", SettingValue::Bool(false)),
        ],
        &[("infra_chromatic", SettingValue::Bool(true))],
        &[("local_search_after", SettingValue::Int(5))],
    ];
    let mut out = vec![];
    for e in extra {
        let mut c = SolverConfig::default_for(Solver::Exact);
        for (name, value) in forced.iter().chain(e) {
            c.settings_mut().set(name, *value).unwrap();
        }
        out.push(c);
    }
    let mut off = SolverConfig::default_for(Solver::Exact);
    off.settings_mut()
        .set("local_search", SettingValue::Bool(false))
        .unwrap();
    out.push(off);
    // without the canonical re-search: still a maximum clique, only perhaps another one
    let mut any = SolverConfig::default_for(Solver::Exact);
    any.settings_mut()
        .set("canonical", SettingValue::Bool(false))
        .unwrap();
    out.push(any);
    out
}

#[test]
fn exact_local_search_variants_match_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let configs = local_search_variants();
    for trial in 0..150 {
        let n = rng.gen_range(1..=20);
        let p = [0.2, 0.5, 0.75, 0.9, 0.97][trial % 5];
        let g = random_graph(&mut rng, n, p);
        let omega = brute_force_omega(&g);
        for c in &configs {
            for threads in [1, 2] {
                let opts = SolveOptions {
                    threads: Some(threads),
                    ..Default::default()
                };
                let r = max_clique(&g, c, &opts).unwrap();
                assert!(is_clique(&g, &r.vertices), "trial {trial} {c:?}");
                assert_eq!(r.size(), omega, "trial {trial} n={n} p={p} {c:?}");
                assert!(r.optimal && r.upper_bound == omega, "trial {trial} {c:?}");
            }
        }
    }
}

#[test]
fn exact_local_search_variants_agree_on_larger_graphs() {
    let mut rng = ChaCha8Rng::seed_from_u64(43);
    let configs = local_search_variants();
    for trial in 0..16 {
        let n = rng.gen_range(40..=90);
        let p = [0.5, 0.7, 0.85, 0.95][trial % 4];
        let g = random_graph(&mut rng, n, p);
        let reference = max_clique(
            &g,
            &SolverConfig::default_for(Solver::Mcq),
            &SolveOptions::default(),
        )
        .unwrap();
        for c in &configs {
            let r = max_clique(&g, c, &SolveOptions::default()).unwrap();
            assert!(is_clique(&g, &r.vertices));
            assert_eq!(r.size(), reference.size(), "trial {trial} {c:?}");
            assert!(r.optimal && r.upper_bound == r.size(), "trial {trial}");
        }
    }
}

#[test]
fn local_search_clique_is_the_same_at_any_thread_count() {
    // Dense graphs with a planted clique above the random ones: the greedy clique misses it,
    // the local search finds ω, and, whether that clique meets the colour bound at once or
    // phase 1 has to prove it, the answer is the same vertices at every thread count.
    let mut rng = ChaCha8Rng::seed_from_u64(47);
    let config = &local_search_variants()[0];
    for trial in 2..4 {
        let n = 150 + 25 * trial;
        let mut edges = vec![];
        for u in 0..n as u32 {
            for v in u + 1..n as u32 {
                if rng.gen_bool(0.6) {
                    edges.push((u, v));
                }
            }
        }
        let planted: Vec<u32> = (0..n as u32).filter(|v| v % 6 == 1).take(22).collect();
        for (i, &a) in planted.iter().enumerate() {
            for &b in &planted[i + 1..] {
                edges.push((a, b));
            }
        }
        let g = Graph::from_edges(n, edges).unwrap();
        let solve = |threads| {
            let opts = SolveOptions {
                threads: Some(threads),
                ..Default::default()
            };
            let r = max_clique(&g, config, &opts).unwrap();
            assert!(r.optimal && is_clique(&g, &r.vertices), "trial {trial}");
            r.vertices
        };
        let reference = solve(1);
        assert_eq!(reference, planted, "trial {trial}: the planted clique is ω");
        for threads in [2, 4, 2, 1] {
            assert_eq!(solve(threads), reference, "trial {trial} threads={threads}");
        }
    }
}
