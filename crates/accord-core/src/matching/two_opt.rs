//! 2-opt (pairwise exchange) local search on the Lawler objective `vec(X)ᵀ K vec(X)`.
//!
//! The classic QAP neighbourhood (Burkard, Karisch & Rendl's 2-exchange; Taillard's robust
//! tabu search uses the same move): exchange the partners of two nodes of G₁. Partial
//! matchings are handled by padding both sides with dummy nodes (a pair with a dummy has
//! no affinity), so a move can also send a node to an unmatched node of G₂, or leave it
//! unmatched when G₁ is the larger graph. Each round evaluates every exchange and applies
//! the best one while it raises the objective: the answer is never worse than the start
//! and no single exchange improves it.
//!
//! A move changes four entries of `x = vec(X)`: with `d = e_q1 + e_q2 - e_p1 - e_p2` the
//! gain is `2 dᵀKx + dᵀKd`, ten entries of `K` ([`AffinityOp::entry`]) and four of `Kx`.
//! IPFP ([`crate::matching::ipfp`]) stops at a point no linear-assignment step improves;
//! this search starts there and climbs further (used by the joint SDP's polish in Python).
use super::affinity::dot;
use super::solve::indicator;
use super::{AffinityOp, MatchingError};
use crate::monitor::Monitor;
use rayon::prelude::*;

/// Settings of [`run`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TwoOptSettings {
    /// Most exchanges applied; `None`: `10 · (n1 + n2)`. Every exchange raises the
    /// objective, so the search also ends without the cap.
    pub max_swaps: Option<usize>,
}

/// What [`run`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct TwoOptOutput {
    /// Partner in G₂ of every node of G₁ (`None`: unmatched).
    pub assignment: Vec<Option<usize>>,
    /// `vec(X)ᵀ K vec(X)` of `assignment`.
    pub objective: f64,
    /// Exchanges applied.
    pub swaps: usize,
    /// `true` when no exchange improves `assignment` (`false`: stopped by `max_swaps`).
    pub converged: bool,
}

/// Rows at which a round's evaluation is split over threads.
const PAR_SIDE: usize = 128;

/// The 2-opt local search from `start` (see the module docs).
///
/// # Errors
/// [`MatchingError::BadAssignment`] when `start` has not `n1` entries or repeats or exceeds a node
/// of G₂.
///
/// # Complexity
/// Per round `O(N²)` entry lookups (`N = n1 + n2 - |matched|`, `max(n1, n2)` for a full
/// start) and one product `Kx`.
///
/// # Example
/// ```
/// use accord_core::matching::{two_opt, DenseAffinity};
/// // two nodes each side; matching 0→0, 1→1 scores 2, the exchange scores 4
/// let k = DenseAffinity::new(2, 2, vec![
///     1.0, 0.0, 0.0, 0.0, //
///     0.0, 2.0, 0.0, 0.0, //
///     0.0, 0.0, 2.0, 0.0, //
///     0.0, 0.0, 0.0, 1.0,
/// ]).unwrap();
/// let out = two_opt::run(&k, &[Some(0), Some(1)], &Default::default()).unwrap();
/// assert_eq!(out.assignment, [Some(1), Some(0)]);
/// assert_eq!(out.objective, 4.0);
/// ```
pub fn run<A: AffinityOp + ?Sized>(
    k: &A,
    start: &[Option<usize>],
    s: &TwoOptSettings,
) -> Result<TwoOptOutput, MatchingError> {
    run_monitored(k, start, s, &Monitor::new())
}

/// [`run`] that gives up with [`MatchingError::Stopped`] when `monitor` is stopped (polled
/// once per round).
///
/// # Errors
/// As [`run`], and [`MatchingError::Stopped`].
pub fn run_monitored<A: AffinityOp + ?Sized>(
    k: &A,
    start: &[Option<usize>],
    s: &TwoOptSettings,
    monitor: &Monitor,
) -> Result<TwoOptOutput, MatchingError> {
    let out = super::stop::with(monitor, || search(k, start, s));
    if monitor.is_stopped() {
        return Err(MatchingError::Stopped);
    }
    out
}

fn search<A: AffinityOp + ?Sized>(
    k: &A,
    start: &[Option<usize>],
    s: &TwoOptSettings,
) -> Result<TwoOptOutput, MatchingError> {
    let (n1, n2) = (k.n1(), k.n2());
    let mut x = indicator(k, start)?;
    // the padded permutation: row r < n1 is a node of G₁, column c < n2 one of G₂
    let matched = start.iter().flatten().count();
    let side = n1 + n2 - matched;
    let mut perm = vec![usize::MAX; side];
    let mut used = vec![false; side];
    for (i, a) in start.iter().enumerate() {
        if let Some(a) = *a {
            perm[i] = a;
            used[a] = true;
        }
    }
    // unmatched nodes of G₁ take the dummy columns, the dummy rows the unmatched nodes of G₂
    let (mut dummies, mut free) = (n2..side, (0..n2).filter(|&c| !used[c]));
    for (r, p) in perm
        .iter_mut()
        .enumerate()
        .filter(|(_, p)| **p == usize::MAX)
    {
        let next = if r < n1 { dummies.next() } else { free.next() };
        *p = next.expect("as many dummy columns as unmatched rows, and vice versa");
    }
    let cap = s.max_swaps.unwrap_or(10 * (n1 + n2));
    let mut g = vec![0.0; k.dim()];
    k.matvec(&x, &mut g);
    let mut value = dot(&x, &g);
    let mut swaps = 0;
    let mut converged = false;
    let pair = |r: usize, c: usize| (r < n1 && c < n2).then(|| c * n1 + r);
    while swaps < cap {
        if super::stop::requested() {
            break;
        }
        let gain_of = |i: usize, j: usize| -> f64 {
            let d = [
                (pair(i, perm[j]), 1.0),
                (pair(j, perm[i]), 1.0),
                (pair(i, perm[i]), -1.0),
                (pair(j, perm[j]), -1.0),
            ];
            let mut lin = 0.0;
            let mut quad = 0.0;
            for (u, &(pu, su)) in d.iter().enumerate() {
                let Some(pu) = pu else { continue };
                lin += su * g[pu];
                quad += k.entry(pu, pu);
                for &(pv, sv) in &d[u + 1..] {
                    if let Some(pv) = pv {
                        quad += 2.0 * su * sv * k.entry(pu, pv);
                    }
                }
            }
            2.0 * lin + quad
        };
        let best_in_row = |i: usize| -> (f64, usize, usize) {
            let mut best = (f64::NEG_INFINITY, i, i);
            if i >= n1 && perm[i] >= n2 {
                return best; // a dummy pair: exchanging it with another dummy changes nothing
            }
            for j in i + 1..side {
                let gain = gain_of(i, j);
                if gain > best.0 {
                    best = (gain, i, j);
                }
            }
            best
        };
        let pick = |a: (f64, usize, usize), b: (f64, usize, usize)| {
            // the larger gain, ties to the earlier pair: the same answer on any thread count
            if b.0 > a.0 || (b.0 == a.0 && (b.1, b.2) < (a.1, a.2)) {
                b
            } else {
                a
            }
        };
        let none = (f64::NEG_INFINITY, 0, 0);
        let (gain, i, j) = if side >= PAR_SIDE {
            (0..side)
                .into_par_iter()
                .map(best_in_row)
                .reduce(|| none, pick)
        } else {
            (0..side).map(best_in_row).fold(none, pick)
        };
        // NaN gains (a non-finite K) stop the search too
        if gain.is_nan() || gain <= 1e-12 * value.abs().max(1.0) {
            converged = true;
            break;
        }
        for (r, c, v) in [(i, perm[i], 0.0), (j, perm[j], 0.0)] {
            if let Some(p) = pair(r, c) {
                x[p] = v;
            }
        }
        perm.swap(i, j);
        for r in [i, j] {
            if let Some(p) = pair(r, perm[r]) {
                x[p] = 1.0;
            }
        }
        k.matvec(&x, &mut g); // recomputed, not updated: no drift over many exchanges
        value = dot(&x, &g);
        swaps += 1;
    }
    let assignment = perm[..n1].iter().map(|&c| (c < n2).then_some(c)).collect();
    Ok(TwoOptOutput {
        assignment,
        objective: value,
        swaps,
        converged,
    })
}
