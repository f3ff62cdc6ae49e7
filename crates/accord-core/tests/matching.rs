//! Graph matching: the affinity convention, dense/sparse/Koopmans–Beckmann agreement, exact
//! linear assignment against brute force, Sinkhorn, and every solver on noise-free problems.
mod common;

use accord_core::matching::sinkhorn::sinkhorn;
use accord_core::matching::{
    accuracy, delaunay_affinity, delaunay_edges, delaunay_factorized, linear_assignment, objective,
    solve, Affinity, AffinityOp, DenseAffinity, FactorizedAffinity, KoopmansBeckmann,
    MatchingError, Method, MethodConfig, SparseAffinity,
};
use common::{random_edges, random_lawler_inputs};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn dense_of(k: &impl AffinityOp) -> Vec<f64> {
    let n = k.dim();
    let mut out = vec![0.0; n * n];
    let mut e = vec![0.0; n];
    let mut col = vec![0.0; n];
    for c in 0..n {
        e.fill(0.0);
        e[c] = 1.0;
        k.matvec(&e, &mut col);
        for r in 0..n {
            out[r * n + c] = col[r];
        }
    }
    out
}

#[test]
fn affinity_index_convention_by_hand() {
    // G1: 2 nodes, edge e0 = {0, 1}; G2: 3 nodes, edges f0 = {0, 1}, f1 = {1, 2}.
    // Pair (i, a) has index a*n1 + i = 2a + i.
    let node = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]; // (n1, n2) row-major: node[i*3 + a]
    let w = [10.0, 20.0]; // edge_aff[e0, f0], edge_aff[e0, f1]
    let k = SparseAffinity::from_edges(
        2,
        &[[0, 1]],
        3,
        &[[0, 1], [1, 2]],
        Some(&node),
        |e, f| w[e * 2 + f],
        false,
    )
    .unwrap();
    let d = k.to_dense().unwrap();
    let at = |i: usize, a: usize, j: usize, b: usize| d[(2 * a + i) * 6 + (2 * b + j)];
    // diagonal: node affinity of (i, a)
    assert_eq!(at(0, 0, 0, 0), 1.0);
    assert_eq!(at(0, 2, 0, 2), 3.0);
    assert_eq!(at(1, 0, 1, 0), 4.0);
    assert_eq!(at(1, 1, 1, 1), 5.0);
    // e0 with f0 in both orientations, and the transposes
    assert_eq!(at(0, 0, 1, 1), 10.0);
    assert_eq!(at(1, 1, 0, 0), 10.0);
    assert_eq!(at(0, 1, 1, 0), 10.0);
    assert_eq!(at(1, 0, 0, 1), 10.0);
    // e0 with f1
    assert_eq!(at(0, 1, 1, 2), 20.0);
    assert_eq!(at(1, 2, 0, 1), 20.0);
    assert_eq!(at(0, 2, 1, 1), 20.0);
    assert_eq!(at(1, 1, 0, 2), 20.0);
    // nodes 0 and 2 of G2 are not adjacent: nothing between (0,0) and (1,2)
    assert_eq!(at(0, 0, 1, 2), 0.0);
    // same G1 node twice: never an edge pair
    assert_eq!(at(0, 0, 0, 1), 0.0);
    assert_eq!(k.nnz(), 6 + 8);
    // objective of X = {0 -> 1, 1 -> 2}: node 2 + 6, edge pair (e0, f1) twice
    let obj = objective(&k, &[Some(1), Some(2)]).unwrap();
    assert_eq!(obj, 2.0 + 6.0 + 2.0 * 20.0);
    // directed: only the orientation-preserving pair (0->1 with 0->1) and its transpose
    let kd = SparseAffinity::from_edges(2, &[[0, 1]], 3, &[[0, 1]], None, |_, _| 1.0, true)
        .unwrap()
        .to_dense()
        .unwrap();
    let idx = |i: usize, a: usize, j: usize, b: usize| (2 * a + i) * 6 + (2 * b + j);
    assert_eq!(kd[idx(0, 0, 1, 1)], 1.0);
    assert_eq!(kd[idx(1, 1, 0, 0)], 1.0);
    assert_eq!(kd[idx(0, 1, 1, 0)], 0.0);
    assert_eq!(kd.iter().filter(|v| **v != 0.0).count(), 2);
}

#[test]
fn dense_sparse_and_koopmans_beckmann_agree() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for trial in 0..20 {
        let (n1, n2, e1, e2, node, w) = random_lawler_inputs(&mut rng, 7, 0.5);
        let m2 = e2.len();
        let sparse =
            SparseAffinity::from_edges(n1, &e1, n2, &e2, Some(&node), |e, f| w[e * m2 + f], false)
                .unwrap();
        let dense_values = sparse.to_dense().unwrap();
        assert_eq!(dense_values, dense_of(&sparse), "trial {trial}");
        let dense = DenseAffinity::new(n1, n2, dense_values.clone()).unwrap();
        let x: Vec<f64> = (0..n1 * n2).map(|_| rng.gen()).collect();
        let (mut ys, mut yd) = (vec![0.0; n1 * n2], vec![0.0; n1 * n2]);
        sparse.matvec(&x, &mut ys);
        dense.matvec(&x, &mut yd);
        for (a, b) in ys.iter().zip(&yd) {
            assert!((a - b).abs() < 1e-12);
        }
        assert_eq!(dense.to_sparse(), sparse);
        // K from CSR arrays round-trips
        let (ip, ix, v) = sparse.csr();
        let again = SparseAffinity::from_csr(n1, n2, ip.to_vec(), ix.to_vec(), v.to_vec()).unwrap();
        assert_eq!(again, sparse);
        // Koopmans–Beckmann with 0/1 adjacencies is the Lawler K with unit edge affinity
        let adj = |n: usize, e: &[[i64; 2]]| {
            let mut a = vec![0.0; n * n];
            for &[u, v] in e {
                a[u as usize * n + v as usize] = 1.0;
                a[v as usize * n + u as usize] = 1.0;
            }
            a
        };
        let kb = KoopmansBeckmann::new(n1, adj(n1, &e1), n2, adj(n2, &e2), Some(&node)).unwrap();
        let lawler =
            SparseAffinity::from_edges(n1, &e1, n2, &e2, Some(&node), |_, _| 1.0, false).unwrap();
        assert_eq!(dense_of(&kb), lawler.to_dense().unwrap(), "trial {trial}");
        assert_eq!(kb.to_sparse(), lawler);
        // padding keeps every affinity between real nodes and adds nothing else
        let k = Affinity::Sparse(sparse.clone());
        let p = k.padded(n1 + 2, n2 + 1).unwrap();
        let pd = p.to_dense().unwrap();
        let np = (n1 + 2) * (n2 + 1);
        let map = |r: usize| (r / n1) * (n1 + 2) + r % n1;
        for r in 0..n1 * n2 {
            for c in 0..n1 * n2 {
                assert_eq!(pd[map(r) * np + map(c)], dense_values[r * n1 * n2 + c]);
            }
        }
        assert_eq!(p.nnz(), sparse.nnz());
        let kbp = Affinity::KoopmansBeckmann(kb)
            .padded(n1 + 2, n2 + 1)
            .unwrap();
        let lp = Affinity::Sparse(lawler).padded(n1 + 2, n2 + 1).unwrap();
        assert_eq!(kbp.to_dense().unwrap(), lp.to_dense().unwrap());
    }
}

#[test]
fn invalid_inputs_are_typed_errors() {
    let e = SparseAffinity::from_edges(2, &[[0, 2]], 2, &[[0, 1]], None, |_, _| 1.0, false);
    assert!(matches!(
        e,
        Err(MatchingError::BadEdge {
            graph: 1,
            index: 0,
            ..
        })
    ));
    let e = SparseAffinity::from_edges(2, &[[0, 1]], 2, &[[1, 1]], None, |_, _| 1.0, false);
    assert!(matches!(
        e,
        Err(MatchingError::BadEdge {
            graph: 2,
            reason: "self-loop",
            ..
        })
    ));
    let e = SparseAffinity::from_edges(3, &[[0, 1], [1, 0]], 2, &[], None, |_, _| 1.0, false);
    assert!(matches!(
        e,
        Err(MatchingError::BadEdge {
            reason: "repeated edge",
            ..
        })
    ));
    // both orientations are distinct directed edges
    assert!(
        SparseAffinity::from_edges(3, &[[0, 1], [1, 0]], 2, &[], None, |_, _| 1.0, true).is_ok()
    );
    let e = SparseAffinity::from_edges(2, &[[0, 1]], 2, &[[0, 1]], None, |_, _| f64::NAN, false);
    assert!(matches!(e, Err(MatchingError::NotFinite { .. })));
    let e = DenseAffinity::new(1, 2, vec![1.0, 0.5, 0.4, 2.0]);
    assert!(matches!(
        e,
        Err(MatchingError::NotSymmetric { row: 0, col: 1, .. })
    ));
    let e = DenseAffinity::new(1, 2, vec![1.0, 0.5, 0.5]);
    assert!(matches!(e, Err(MatchingError::Shape { .. })));
    let e = SparseAffinity::from_csr(1, 2, vec![0, 1, 1], vec![1], vec![1.0]);
    assert!(matches!(e, Err(MatchingError::NotSymmetric { .. })));
    let e = SparseAffinity::from_csr(1, 2, vec![0, 2, 2], vec![1, 0], vec![1.0, 1.0]);
    assert!(matches!(e, Err(MatchingError::BadSparse(_))));
    assert!(matches!(
        delaunay_affinity(&[[0.0, 0.0]], &[[f64::NAN, 0.0]], 2500.0),
        Err(MatchingError::NotFinite { .. })
    ));
    assert!(matches!(
        delaunay_affinity(&[[0.0, 0.0]], &[[0.0, 0.0]], 0.0),
        Err(MatchingError::InvalidSetting { name: "sigma", .. })
    ));
    assert!(matches!(
        linear_assignment(2, 2, &[1.0, f64::INFINITY, 0.0, 0.0], false),
        Err(MatchingError::NotFinite { .. })
    ));
    assert!(matches!(
        "nope".parse::<Method>(),
        Err(MatchingError::UnknownMethod(_))
    ));
    let mut c = MethodConfig::default_for(Method::Rrwm);
    assert!(matches!(
        c.settings_mut().set("gamma", 1.0),
        Err(MatchingError::UnknownSetting { .. })
    ));
    assert!(matches!(
        c.settings_mut().set("max_iter", 2.5),
        Err(MatchingError::InvalidSetting { .. })
    ));
    c.settings_mut().set("alpha", 1.5).unwrap();
    let k = Affinity::Sparse(delaunay_affinity(&[[0.0, 0.0]], &[[0.0, 0.0]], 2500.0).unwrap());
    assert!(matches!(
        solve(&k, &c),
        Err(MatchingError::InvalidSetting { name: "alpha", .. })
    ));
    assert_eq!("ipfp-u".parse::<Method>().unwrap(), Method::Ipfp);
}

/// The optimum over all injections rows -> columns (or columns -> rows), by enumeration.
fn brute_force(nr: usize, nc: usize, cost: &[f64]) -> f64 {
    fn rec(r: usize, nr: usize, nc: usize, cost: &[f64], used: &mut [bool], acc: f64) -> f64 {
        if r == nr {
            return acc;
        }
        let mut best = f64::INFINITY;
        for c in 0..nc {
            if !used[c] {
                used[c] = true;
                best = best.min(rec(r + 1, nr, nc, cost, used, acc + cost[r * nc + c]));
                used[c] = false;
            }
        }
        best
    }
    if nr <= nc {
        rec(0, nr, nc, cost, &mut vec![false; nc], 0.0)
    } else {
        let t: Vec<f64> = (0..nc * nr).map(|k| cost[(k % nr) * nc + k / nr]).collect();
        rec(0, nc, nr, &t, &mut vec![false; nr], 0.0)
    }
}

#[test]
fn linear_assignment_matches_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for trial in 0..400 {
        let (nr, nc) = (rng.gen_range(0..7), rng.gen_range(0..7));
        let integer = trial % 2 == 0; // ties
        let cost: Vec<f64> = (0..nr * nc)
            .map(|_| {
                if integer {
                    rng.gen_range(-3..4) as f64
                } else {
                    rng.gen_range(-10.0..10.0)
                }
            })
            .collect();
        for maximize in [false, true] {
            let a = linear_assignment(nr, nc, &cost, maximize).unwrap();
            let sign = if maximize { -1.0 } else { 1.0 };
            let signed: Vec<f64> = cost.iter().map(|c| sign * c).collect();
            let best = sign * brute_force(nr, nc, &signed);
            assert!(
                (a.total - best).abs() < 1e-9,
                "trial {trial}: {} vs {best}",
                a.total
            );
            let cols: Vec<usize> = a.col_of_row.iter().flatten().copied().collect();
            assert_eq!(cols.len(), nr.min(nc));
            let mut sorted = cols.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), cols.len(), "columns must be distinct");
            let total: f64 = (0..nr)
                .filter_map(|i| a.col_of_row[i].map(|j| cost[i * nc + j]))
                .sum();
            assert!((total - a.total).abs() < 1e-12);
        }
    }
}

#[test]
fn sinkhorn_makes_doubly_stochastic() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for (n1, n2) in [(5, 5), (3, 6), (6, 3)] {
        let mut x: Vec<f64> = (0..n1 * n2).map(|_| rng.gen_range(0.1..5.0)).collect();
        sinkhorn(&mut x, n1, n2, 10_000, 1e-12);
        for i in 0..n1 {
            let s: f64 = (0..n2).map(|a| x[a * n1 + i]).sum();
            assert!((s - 1.0).abs() < 1e-9);
        }
        for a in 0..n2 {
            let s: f64 = x[a * n1..(a + 1) * n1].iter().sum();
            assert!((s - n1 as f64 / n2 as f64).abs() < 1e-9);
        }
    }
}

/// Points in a 1000 × 1000 box and the same points listed in a random order: G₂ node `a`
/// is G₁ node `perm[a]`, so the true match of G₁ node i is `inv[i]`.
fn permuted_problem(n: usize, seed: u64) -> (Affinity, Affinity, Vec<Option<usize>>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let p: Vec<[f64; 2]> = (0..n)
        .map(|_| [rng.gen_range(0.0..1000.0), rng.gen_range(0.0..1000.0)])
        .collect();
    let mut perm: Vec<usize> = (0..n).collect();
    perm.shuffle(&mut rng);
    let q: Vec<[f64; 2]> = perm.iter().map(|&i| p[i]).collect();
    let mut truth = vec![None; n];
    for (a, &i) in perm.iter().enumerate() {
        truth[i] = Some(a);
    }
    let k = delaunay_affinity(&p, &q, 2500.0).unwrap();
    let f = delaunay_factorized(&p, &q, 2500.0).unwrap();
    (Affinity::Sparse(k), Affinity::Factorized(f), truth)
}

fn is_fgm(method: Method) -> bool {
    matches!(method, Method::FgmU | Method::FgmD)
}

#[test]
fn every_solver_recovers_a_noise_free_permutation() {
    for (n, seed) in [(10, 1), (12, 2), (15, 3), (18, 4), (20, 5)] {
        let (sparse, fact, truth) = permuted_problem(n, seed);
        let best = objective(&sparse, &truth).unwrap();
        let dense = Affinity::Dense(DenseAffinity::new(n, n, sparse.to_dense().unwrap()).unwrap());
        for &method in Method::ALL {
            let config = MethodConfig::default_for(method);
            // FGM needs the factorised form; the others give the same answer on it
            let k = if is_fgm(method) { &fact } else { &sparse };
            let r = solve(k, &config).unwrap();
            assert_eq!(
                accuracy(&r.assignment, &truth),
                1.0,
                "{method} on n = {n}, seed {seed}"
            );
            assert!((r.objective - best).abs() < 1e-9 * best);
            assert_eq!(r.x.len(), n * n);
            // dense K gives the same matching; a second run is identical (deterministic)
            if !is_fgm(method) {
                let rd = solve(&dense, &config).unwrap();
                assert_eq!(rd.assignment, r.assignment, "{method} dense vs sparse");
                let rf = solve(&fact, &config).unwrap();
                assert_eq!(rf.assignment, r.assignment, "{method} factorised vs sparse");
            }
            let again = solve(k, &config).unwrap();
            assert_eq!(again.x, r.x);
        }
    }
}

#[test]
fn unequal_sizes_use_dummy_nodes() {
    // G₂ has 4 extra outlier points; G₁ is a subset of G₂ (first 12 points).
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let q: Vec<[f64; 2]> = (0..16)
        .map(|_| [rng.gen_range(0.0..1000.0), rng.gen_range(0.0..1000.0)])
        .collect();
    let p = q[..12].to_vec();
    for (a, b, n1, n2) in [(&p, &q, 12, 16), (&q, &p, 16, 12)] {
        let sparse = Affinity::Sparse(delaunay_affinity(a, b, 2500.0).unwrap());
        let fact = Affinity::Factorized(delaunay_factorized(a, b, 2500.0).unwrap());
        assert_eq!((sparse.n1(), sparse.n2()), (n1, n2));
        for &method in Method::ALL {
            let k = if is_fgm(method) { &fact } else { &sparse };
            let r = solve(k, &MethodConfig::default_for(method)).unwrap();
            assert_eq!(r.assignment.len(), n1);
            let matched: Vec<usize> = r.assignment.iter().flatten().copied().collect();
            assert_eq!(matched.len(), n1.min(n2), "{method}");
            let mut s = matched.clone();
            s.sort_unstable();
            s.dedup();
            assert_eq!(s.len(), matched.len());
            assert!(matched.iter().all(|&x| x < n2));
            assert_eq!(r.x.len(), n1 * n2);
            assert!((objective(k, &r.assignment).unwrap() - r.objective).abs() < 1e-9);
        }
    }
}

#[test]
fn delaunay_edges_of_degenerate_inputs() {
    assert!(delaunay_edges(&[]).unwrap().is_empty());
    assert!(delaunay_edges(&[[1.0, 1.0]]).unwrap().is_empty());
    assert_eq!(
        delaunay_edges(&[[0.0, 0.0], [1.0, 1.0]]).unwrap(),
        vec![[0, 1]]
    );
    let line = [[2.0, 0.0], [0.0, 0.0], [1.0, 0.0], [3.0, 0.0]];
    assert_eq!(delaunay_edges(&line).unwrap(), vec![[0, 2], [0, 3], [1, 2]]);
    // a triangulation is planar: at most 3n - 6 edges
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let pts: Vec<[f64; 2]> = (0..200).map(|_| [rng.gen(), rng.gen()]).collect();
    let e = delaunay_edges(&pts).unwrap();
    assert!(e.len() <= 3 * 200 - 6 && e.len() >= 2 * 200 - 3);
    assert!(e.iter().all(|&[u, v]| u < v));
}

#[test]
fn factorized_form_equals_the_sparse_one() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    for directed in [false, true] {
        let (n1, n2) = (5, 6);
        let e1 = random_edges(&mut rng, n1, 0.5);
        let mut e2 = random_edges(&mut rng, n2, 0.5);
        if directed {
            e2.iter_mut().for_each(|e| e.swap(0, 1));
        }
        let node: Vec<f64> = (0..n1 * n2).map(|_| rng.gen()).collect();
        let w: Vec<f64> = (0..e1.len() * e2.len()).map(|_| rng.gen()).collect();
        let m2 = e2.len();
        let aff = |e: usize, f: usize| w[e * m2 + f];
        let s = SparseAffinity::from_edges(n1, &e1, n2, &e2, Some(&node), aff, directed).unwrap();
        let f =
            FactorizedAffinity::from_edges(n1, &e1, n2, &e2, Some(&node), aff, directed).unwrap();
        let (ds, df) = (dense_of(&s), dense_of(&f));
        assert!(ds.iter().zip(&df).all(|(a, b)| (a - b).abs() < 1e-12));
        let fp = Affinity::Factorized(f).padded(7, 7).unwrap();
        let sp = Affinity::Sparse(s).padded(7, 7).unwrap();
        assert_eq!(dense_of(&fp), dense_of(&sp));
    }
}

#[test]
fn fgm_recovers_a_permutation_and_needs_the_factors() {
    for seed in 0..3 {
        let mut rng = ChaCha8Rng::seed_from_u64(100 + seed);
        let n = 18;
        let p: Vec<[f64; 2]> = (0..n)
            .map(|_| [rng.gen_range(0.0..400.0), rng.gen_range(0.0..400.0)])
            .collect();
        let mut perm: Vec<usize> = (0..n).collect();
        perm.shuffle(&mut rng);
        let q: Vec<[f64; 2]> = perm.iter().map(|&i| p[i]).collect();
        let mut truth = vec![None; n];
        for (a, &i) in perm.iter().enumerate() {
            truth[i] = Some(a);
        }
        let k = Affinity::Factorized(delaunay_factorized(&p, &q, 2500.0).unwrap());
        for method in [Method::FgmU, Method::FgmD] {
            let r = solve(&k, &MethodConfig::default_for(method)).unwrap();
            assert_eq!(accuracy(&r.assignment, &truth), 1.0, "{method} seed {seed}");
        }
        let sparse = Affinity::Sparse(delaunay_affinity(&p, &q, 2500.0).unwrap());
        let e = solve(&sparse, &MethodConfig::default_for(Method::FgmD));
        assert!(matches!(e, Err(MatchingError::Unsupported { .. })));
    }
    assert_eq!("fgm".parse::<Method>().unwrap(), Method::FgmD);
}

#[test]
fn ga_normalize_equals_ga_on_the_scaled_matrix() {
    // FGM's GA scales K so that its entries sum to n1·n2; `normalize = 1` does it inside
    let (sparse, _, _) = permuted_problem(12, 9);
    let values = sparse.to_dense().unwrap();
    let total: f64 = values.iter().sum();
    let dim = 12 * 12;
    let scaled: Vec<f64> = values.iter().map(|v| v * dim as f64 / total).collect();
    let scaled = Affinity::Dense(DenseAffinity::new(12, 12, scaled).unwrap());
    let mut norm = MethodConfig::default_for(Method::Ga);
    norm.settings_mut().set("normalize", 1.0).unwrap();
    let a = solve(&sparse, &norm).unwrap();
    let b = solve(&scaled, &MethodConfig::default_for(Method::Ga)).unwrap();
    assert_eq!(a.assignment, b.assignment);
    for (u, v) in a.x.iter().zip(&b.x) {
        assert!((u - v).abs() < 1e-9);
    }
    assert!(norm.settings_mut().set("normalize", 2.0).is_ok()); // range checked on solve
    assert!(matches!(
        solve(&sparse, &norm),
        Err(MatchingError::InvalidSetting {
            name: "normalize",
            ..
        })
    ));
}

#[test]
fn pm_with_the_authors_projection() {
    // Zass & Shashua's Bregman projection (precision 0.01) instead of Sinkhorn
    for (n, seed) in [(10, 3), (16, 4)] {
        let (sparse, _, truth) = permuted_problem(n, seed);
        let mut c = MethodConfig::default_for(Method::Pm);
        c.settings_mut().set("projection", 1.0).unwrap();
        let r = solve(&sparse, &c).unwrap();
        assert_eq!(r.assignment, truth, "n = {n}");
        // near the doubly stochastic set: the three iterates agree to 0.01 per entry
        let total: f64 = r.x.iter().sum();
        assert!(
            (total - n as f64).abs() < 0.01 * (n * n) as f64,
            "total {total}"
        );
        for i in 0..n {
            let row: f64 = (0..n).map(|a| r.x[a * n + i]).sum();
            assert!(row > 0.0 && row < 1.0 + 0.01 * n as f64, "row {i}: {row}");
        }
        assert!(r.x.iter().all(|v| v.is_finite() && *v >= 0.0));
    }
    let (sparse, _, _) = permuted_problem(6, 1);
    let mut c = MethodConfig::default_for(Method::Pm);
    c.settings_mut().set("projection", 2.0).unwrap();
    assert!(matches!(
        solve(&sparse, &c),
        Err(MatchingError::InvalidSetting {
            name: "projection",
            ..
        })
    ));
}
