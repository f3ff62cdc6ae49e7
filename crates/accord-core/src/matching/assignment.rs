//! Exact linear assignment for rectangular cost matrices.
//!
//! Shortest augmenting paths with dual potentials (Jonker & Volgenant 1987, in the
//! rectangular form of Crouse 2016, the algorithm behind scipy's `linear_sum_assignment`):
//! one Dijkstra-like search per row, `O(nr² nc)` worst case. It is exact, needs no cost
//! scaling, and reuses its buffers across calls ([`Lap`]), which the solvers rely on: IPFP
//! solves one assignment per iteration. (`pathfinding`'s Kuhn–Munkres would also be exact
//! but takes integer-like weights, allocates per call and is the `O(n³)` Hungarian method.)
use super::error::{check_finite, check_len};
use super::MatchingError;

const NONE: usize = usize::MAX;

/// A solution of [`linear_assignment`].
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    /// For each row, its column, or `None` when there are more rows than columns and the row
    /// is left out.
    pub col_of_row: Vec<Option<usize>>,
    /// Total cost (or profit, when maximising) of the chosen entries.
    pub total: f64,
}

/// Buffers of the shortest-augmenting-path solver for `nr ≤ nc`, reused across calls.
pub(crate) struct Lap {
    nr: usize,
    nc: usize,
    u: Vec<f64>,
    v: Vec<f64>,
    shortest: Vec<f64>,
    path: Vec<usize>,
    col4row: Vec<usize>,
    row4col: Vec<usize>,
    in_rows: Vec<bool>,
    in_cols: Vec<bool>,
    remaining: Vec<usize>,
}

impl Lap {
    pub(crate) fn new(nr: usize, nc: usize) -> Lap {
        debug_assert!(nr <= nc);
        Lap {
            nr,
            nc,
            u: vec![0.0; nr],
            v: vec![0.0; nc],
            shortest: vec![0.0; nc],
            path: vec![NONE; nc],
            col4row: vec![NONE; nr],
            row4col: vec![NONE; nc],
            in_rows: vec![false; nr],
            in_cols: vec![false; nc],
            remaining: vec![0; nc],
        }
    }

    /// Minimises `Σ cost(i, col[i])` over injections rows → columns; returns `col` (length
    /// `nr`). Costs must be finite.
    pub(crate) fn solve(&mut self, cost: impl Fn(usize, usize) -> f64) -> &[usize] {
        let (nr, nc) = (self.nr, self.nc);
        self.u.fill(0.0);
        self.v.fill(0.0);
        self.col4row.fill(NONE);
        self.row4col.fill(NONE);
        for cur in 0..nr {
            self.shortest.fill(f64::INFINITY);
            self.in_rows.fill(false);
            self.in_cols.fill(false);
            for (k, r) in self.remaining.iter_mut().enumerate() {
                *r = nc - 1 - k;
            }
            let mut left = nc;
            let mut min_val = 0.0;
            let mut i = cur;
            let sink = loop {
                self.in_rows[i] = true;
                let mut best = NONE;
                let mut lowest = f64::INFINITY;
                for k in 0..left {
                    let j = self.remaining[k];
                    let r = min_val + cost(i, j) - self.u[i] - self.v[j];
                    if r < self.shortest[j] {
                        self.path[j] = i;
                        self.shortest[j] = r;
                    }
                    if self.shortest[j] < lowest
                        || (self.shortest[j] == lowest && self.row4col[j] == NONE)
                    {
                        lowest = self.shortest[j];
                        best = k;
                    }
                }
                // finite costs: lowest is finite and best is set
                min_val = lowest;
                let j = self.remaining[best];
                self.in_cols[j] = true;
                left -= 1;
                self.remaining[best] = self.remaining[left];
                if self.row4col[j] == NONE {
                    break j;
                }
                i = self.row4col[j];
            };
            self.u[cur] += min_val;
            for r in 0..nr {
                if self.in_rows[r] && r != cur {
                    self.u[r] += min_val - self.shortest[self.col4row[r]];
                }
            }
            for c in 0..nc {
                if self.in_cols[c] {
                    self.v[c] -= min_val - self.shortest[c];
                }
            }
            let mut j = sink;
            loop {
                let r = self.path[j];
                self.row4col[j] = r;
                let prev = std::mem::replace(&mut self.col4row[r], j);
                if r == cur {
                    break;
                }
                j = prev;
            }
        }
        &self.col4row
    }
}

/// The optimal assignment of a rectangular `nr × nc` cost matrix (row-major).
///
/// Every row is assigned a distinct column when `nr ≤ nc`; otherwise every column gets a
/// distinct row and `nr - nc` rows stay unassigned. `maximize` maximises the total instead.
///
/// # Errors
/// [`MatchingError::Shape`] when `cost.len() ≠ nr·nc`, [`MatchingError::NotFinite`] for NaN
/// or infinite costs.
///
/// # Complexity
/// `O(k² l)` time with `k = min(nr, nc)`, `l = max(nr, nc)`; `O(nr + nc)` extra memory.
///
/// # Example
/// ```
/// use accord_core::matching::linear_assignment;
/// let cost = [4.0, 1.0, 3.0, 2.0, 0.0, 5.0]; // 2 x 3
/// let a = linear_assignment(2, 3, &cost, false).unwrap();
/// assert_eq!(a.col_of_row, vec![Some(1), Some(0)]);
/// assert_eq!(a.total, 3.0);
/// ```
pub fn linear_assignment(
    nr: usize,
    nc: usize,
    cost: &[f64],
    maximize: bool,
) -> Result<Assignment, MatchingError> {
    check_len("cost", cost.len(), nr * nc, || format!("({nr}, {nc})"))?;
    check_finite("cost", cost)?;
    let sign = if maximize { -1.0 } else { 1.0 };
    let mut col_of_row = vec![None; nr];
    if nr <= nc {
        let mut lap = Lap::new(nr, nc);
        for (i, &j) in lap.solve(|i, j| sign * cost[i * nc + j]).iter().enumerate() {
            col_of_row[i] = Some(j);
        }
    } else {
        let mut lap = Lap::new(nc, nr);
        for (j, &i) in lap.solve(|j, i| sign * cost[i * nc + j]).iter().enumerate() {
            col_of_row[i] = Some(j);
        }
    }
    let total = col_of_row
        .iter()
        .enumerate()
        .filter_map(|(i, c)| c.map(|j| cost[i * nc + j]))
        .sum();
    Ok(Assignment { col_of_row, total })
}
