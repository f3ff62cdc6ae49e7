//! `AffinityOp::entry` in every storage form, and the 2-opt local search against an
//! exhaustive check of its neighbourhood on small random problems.
mod common;

use accord_core::matching::two_opt::{self, TwoOptSettings};
use accord_core::matching::{
    objective, AffinityOp, DenseAffinity, FactorizedAffinity, KoopmansBeckmann, MatchingError,
    SparseAffinity,
};
use common::random_lawler_inputs;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn entries(k: &impl AffinityOp) -> Vec<f64> {
    let n = k.dim();
    (0..n * n).map(|t| k.entry(t / n, t % n)).collect()
}

#[test]
fn entry_agrees_with_the_dense_matrix_in_every_form() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for trial in 0..20 {
        let (n1, n2, e1, e2, node, w) = random_lawler_inputs(&mut rng, 6, 0.6);
        let m2 = e2.len();
        let aff = |e: usize, f: usize| w[e * m2 + f];
        for directed in [false, true] {
            let sparse =
                SparseAffinity::from_edges(n1, &e1, n2, &e2, Some(&node), aff, directed).unwrap();
            let dense = sparse.to_dense().unwrap();
            assert_eq!(entries(&sparse), dense, "sparse, trial {trial}");
            let fact = FactorizedAffinity::from_edges(n1, &e1, n2, &e2, Some(&node), aff, directed)
                .unwrap();
            assert_eq!(entries(&fact), dense, "factorized, trial {trial}");
            let d = DenseAffinity::new(n1, n2, dense.clone()).unwrap();
            assert_eq!(entries(&d), dense, "dense, trial {trial}");
        }
        let sym = |n: usize, rng: &mut ChaCha8Rng| {
            let mut a = vec![0.0; n * n];
            for u in 0..n {
                for v in u..n {
                    let x: f64 = rng.gen();
                    a[u * n + v] = x;
                    a[v * n + u] = x;
                }
            }
            a
        };
        let (a1, a2) = (sym(n1, &mut rng), sym(n2, &mut rng));
        let kb = KoopmansBeckmann::new(n1, a1, n2, a2, Some(&node)).unwrap();
        assert_eq!(
            entries(&kb),
            kb.to_sparse().to_dense().unwrap(),
            "kb, trial {trial}"
        );
    }
}

fn random_symmetric(rng: &mut ChaCha8Rng, n1: usize, n2: usize) -> DenseAffinity {
    let n = n1 * n2;
    let mut v = vec![0.0; n * n];
    for r in 0..n {
        for c in r..n {
            let x = if rng.gen::<f64>() < 0.6 {
                rng.gen_range(-0.5..1.0)
            } else {
                0.0
            };
            v[r * n + c] = x;
            v[c * n + r] = x;
        }
    }
    DenseAffinity::new(n1, n2, v).unwrap()
}

/// Every matching one exchange away: two nodes of G₁ trade partners (either may be
/// unmatched), or one takes a node of G₂ nobody has.
fn neighbours(a: &[Option<usize>], n2: usize) -> Vec<Vec<Option<usize>>> {
    let mut out = Vec::new();
    for i in 0..a.len() {
        for j in i + 1..a.len() {
            let mut b = a.to_vec();
            b.swap(i, j);
            out.push(b);
        }
        for c in 0..n2 {
            if !a.contains(&Some(c)) {
                let mut b = a.to_vec();
                b[i] = Some(c);
                out.push(b);
            }
        }
    }
    out
}

fn random_start(rng: &mut ChaCha8Rng, n1: usize, n2: usize) -> Vec<Option<usize>> {
    let mut cols: Vec<usize> = (0..n2).collect();
    cols.shuffle(rng);
    (0..n1)
        .map(|i| {
            if i < n2 && rng.gen::<f64>() < 0.8 {
                Some(cols[i])
            } else {
                None
            }
        })
        .collect()
}

#[test]
fn two_opt_ends_where_no_exchange_improves_and_never_loses() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for trial in 0..200 {
        let (n1, n2) = (rng.gen_range(1..6), rng.gen_range(1..6));
        let k = random_symmetric(&mut rng, n1, n2);
        let start = random_start(&mut rng, n1, n2);
        let out = two_opt::run(&k, &start, &TwoOptSettings::default()).unwrap();
        assert!(out.converged, "trial {trial}");
        let value = objective(&k, &out.assignment).unwrap();
        assert!((value - out.objective).abs() < 1e-9, "trial {trial}");
        assert!(
            value >= objective(&k, &start).unwrap() - 1e-12,
            "trial {trial}"
        );
        for b in neighbours(&out.assignment, n2) {
            let v = objective(&k, &b).unwrap();
            assert!(
                v <= value + 1e-9 * value.abs().max(1.0),
                "trial {trial}: {b:?} scores {v} > {value} of {:?}",
                out.assignment
            );
        }
        if out.swaps == 0 {
            assert_eq!(out.assignment, start, "trial {trial}");
        }
    }
}

#[test]
fn two_opt_repairs_a_scrambled_planted_permutation() {
    // K rewards the identity's pairs together: from any permutation, exchanges reach it
    let n = 7;
    let dim = n * n;
    let mut v = vec![0.0; dim * dim];
    for i in 0..n {
        for j in 0..n {
            v[(i * n + i) * dim + (j * n + j)] = 1.0;
        }
    }
    let k = DenseAffinity::new(n, n, v).unwrap();
    let start: Vec<Option<usize>> = [3, 5, 0, 6, 1, 2, 4].iter().map(|&c| Some(c)).collect();
    let out = two_opt::run(&k, &start, &TwoOptSettings::default()).unwrap();
    assert_eq!(out.objective, (n * n) as f64);
    assert_eq!(out.assignment, (0..n).map(Some).collect::<Vec<_>>());
    let capped = two_opt::run(&k, &start, &TwoOptSettings { max_swaps: Some(1) }).unwrap();
    assert_eq!((capped.swaps, capped.converged), (1, false));
}

#[test]
fn two_opt_rejects_bad_starts() {
    let k = DenseAffinity::new(2, 2, vec![0.0; 16]).unwrap();
    // each message names the problem: the length, the repeated node, the node out of range
    let cases = [
        (vec![Some(0)], "1 entries, expected 2"),
        (
            vec![Some(0), Some(0)],
            "node 0 of G2 is assigned twice, at entries 0 and 1",
        ),
        (vec![Some(2), None], "entry 0 is node 2, but G2 has 2 nodes"),
    ];
    for (bad, says) in cases {
        match two_opt::run(&k, &bad, &TwoOptSettings::default()) {
            Err(e @ MatchingError::BadAssignment(_)) => {
                assert!(e.to_string().contains(says), "{e} (wanted {says:?})")
            }
            other => panic!("{bad:?}: {other:?}"),
        }
    }
}
