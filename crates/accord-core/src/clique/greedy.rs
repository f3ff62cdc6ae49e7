//! Degeneracy-ordered greedy maximal clique (CLIPPER+ Alg. 1, after PMC's heuristic).

use super::{CliqueError, Control, RawClique, SettingValue, SolveStats, SolverSettings};
#[cfg(test)]
use crate::cores::core_decomposition;
use crate::cores::{core_decomposition_until, Cores};
use crate::graph::Graph;

/// Settings of the greedy solver. It has no tunable parameters; the struct exists so every
/// solver is configured the same way.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GreedySettings {}

impl SolverSettings for GreedySettings {
    fn fields(&self) -> Vec<(&'static str, SettingValue, &'static str)> {
        vec![]
    }
    fn set(&mut self, name: &str, _value: SettingValue) -> Result<(), CliqueError> {
        Err(CliqueError::UnknownSetting {
            solver: "greedy",
            name: name.to_string(),
            valid: "none".into(),
        })
    }
    fn validate(&self) -> Result<(), CliqueError> {
        Ok(())
    }
}

/// Runs CLIPPER+ Alg. 1 and reports the k-core bound `degeneracy + 1` as upper bound.
pub(crate) fn solve(g: &Graph, _settings: &GreedySettings, control: &Control) -> RawClique {
    let Some(cores) = core_decomposition_until(g, control) else {
        // out of time in the decomposition: one edge, and the bound Δ + 1
        let vertices = (0..g.n() as u32)
            .find_map(|v| g.neighbors(v).first().map(|&w| vec![v, w]))
            .unwrap_or_else(|| vec![0]);
        return RawClique {
            upper_bound: (g.max_degree() + 1).max(vertices.len()),
            optimal: false,
            vertices,
            stats: SolveStats {
                timed_out: true,
                ..Default::default()
            },
        };
    };
    let vertices = greedy_clique(g, &cores, control);
    RawClique {
        upper_bound: if g.n() == 0 {
            0
        } else {
            cores.degeneracy as usize + 1
        },
        optimal: false,
        vertices,
        stats: SolveStats {
            timed_out: control.was_stopped(),
            ..Default::default()
        },
    }
}

/// The clique of CLIPPER+ Alg. 1: for each vertex in decreasing core number (while its core
/// number can still beat the incumbent), grow a clique through its neighbours of core number
/// at least the incumbent size, taken in decreasing core number. Ties are broken by the
/// degeneracy order (later first), so the result is deterministic.
///
/// The result is a maximal clique (each grown clique absorbs every candidate neighbour of its
/// seed that stays adjacent, and the best one is returned). O(δ m) time, O(n) extra memory.
pub fn greedy_clique(g: &Graph, cores: &Cores, control: &Control) -> Vec<u32> {
    let n = g.n();
    if n == 0 {
        return vec![];
    }
    let core = &cores.core;
    // Decreasing core number = reverse degeneracy order (the order is non-decreasing in core).
    let order: Vec<u32> = cores.order.iter().rev().copied().collect();
    let rank = &cores.position; // larger position = earlier in `order`
    let by_position = &cores.order; // the vertex at each degeneracy position
    let mut best: Vec<u32> = vec![order[0]];
    // u64 epochs never wrap in practice, so stamps are never cleared.
    let mut stamp = vec![0u64; n];
    let mut epoch = 0u64;
    let mut candidates: Vec<u32> = Vec::new();
    let mut current: Vec<u32> = Vec::new();
    for (i, &v) in order.iter().enumerate() {
        let c_max = best.len() as u32;
        if core[v as usize] < c_max {
            break; // Alg. 1 line 7; the order is sorted, so no later vertex qualifies
        }
        if i % 1024 == 1023 && control.should_stop() {
            break;
        }
        // Candidates as degeneracy positions: decreasing position is decreasing core number
        // with ties later-in-the-order first (the order is sorted by core number), so one
        // plain u32 sort orders them, without looking anything up per comparison.
        candidates.clear();
        candidates.extend(
            g.neighbors(v)
                .iter()
                .filter(|&&w| core[w as usize] >= c_max)
                .map(|&w| rank[w as usize]),
        );
        if candidates.len() < c_max as usize {
            continue; // cannot beat the incumbent
        }
        candidates.sort_unstable_by(|a, b| b.cmp(a));
        for p in candidates.iter_mut() {
            *p = by_position[*p as usize];
        }
        current.clear();
        current.push(v);
        // `live` marks the candidates adjacent to every member of `current` so far.
        epoch += 1;
        for &w in &candidates {
            stamp[w as usize] = epoch;
        }
        let mut live = candidates.len();
        for k in 0..candidates.len() {
            // Nothing grown from here can beat the incumbent (PMC's heuristic cut); the
            // result is unchanged, only this seed's remaining work is skipped.
            if current.len() + live <= best.len() {
                break;
            }
            let s = candidates[k];
            if stamp[s as usize] != epoch {
                continue;
            }
            current.push(s);
            // keep only the remaining candidates adjacent to s
            let prev = epoch;
            epoch += 1;
            live = 0;
            for &w in g.neighbors(s) {
                if stamp[w as usize] == prev {
                    stamp[w as usize] = epoch;
                    live += 1;
                }
            }
        }
        if current.len() > best.len() {
            best.clone_from(&current);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clique::{is_clique, is_maximal};

    #[test]
    fn finds_planted_triangle_and_is_maximal() {
        let g = Graph::from_edges(6, [(0, 1), (1, 2), (0, 2), (2, 3), (3, 4), (4, 5)]).unwrap();
        let c = greedy_clique(&g, &core_decomposition(&g), &Control::unlimited());
        let mut s = c.clone();
        s.sort();
        assert_eq!(s, vec![0, 1, 2]);
        assert!(is_clique(&g, &c) && is_maximal(&g, &c));
    }
}
