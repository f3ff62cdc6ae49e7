//! `mcq`: Tomita & Seki (2003), as summarised in Alg. 2 of Parra Bustos, Chin, Neumann,
//! Friedrich & Katzmann, "A Practical Maximum Clique Algorithm for Matching with Pairwise
//! Constraints" (2019) — branch and bound over the whole graph with greedy colouring bounds,
//! vertices expanded from the highest colour.
//!
//! Kept as the paper's baseline: no core pruning, no decomposition, no initial heuristic,
//! single-threaded. The graph is held as an `n × n` bitset matrix, so memory is `n² / 8`
//! bytes (bounded by the `max_bitset_bytes` setting).

use super::listbnb::{number_sort, Ordered};
use super::{CliqueError, Control, RawClique, SettingValue, SolverSettings};
use crate::graph::{BitGraph, Graph};

/// Settings of `mcq`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct McqSettings {
    /// Largest bitset matrix (bytes) the solver may allocate; larger graphs are refused with
    /// [`CliqueError::TooLarge`]. Default 2 GiB.
    pub max_bitset_bytes: usize,
}

impl Default for McqSettings {
    fn default() -> Self {
        McqSettings {
            max_bitset_bytes: 2 << 30,
        }
    }
}

impl SolverSettings for McqSettings {
    fn fields(&self) -> Vec<(&'static str, SettingValue, &'static str)> {
        vec![(
            "max_bitset_bytes",
            SettingValue::Int(self.max_bitset_bytes as i64),
            "largest n x n bitset matrix allowed, in bytes",
        )]
    }
    fn set(&mut self, name: &str, value: SettingValue) -> Result<(), CliqueError> {
        match name {
            "max_bitset_bytes" => {
                self.max_bitset_bytes = super::setting_usize("max_bitset_bytes", value)?
            }
            _ => {
                return Err(CliqueError::UnknownSetting {
                    solver: "mcq",
                    name: name.to_string(),
                    valid: "max_bitset_bytes".into(),
                })
            }
        }
        Ok(())
    }
    fn validate(&self) -> Result<(), CliqueError> {
        Ok(())
    }
}

struct Mcq<'a> {
    bits: &'a BitGraph,
    control: &'a Control,
    current: Vec<u32>,
    best: Vec<u32>,
    classes: Vec<Vec<u32>>,
    nodes: u64,
    stopped: bool,
}

impl Mcq<'_> {
    /// EXPAND(S, f): `list` is S in increasing colour, `colours` its colouring.
    fn expand(&mut self, mut list: Vec<u32>, colours: Vec<u32>) {
        self.nodes += 1;
        if self.nodes % 256 == 0 && self.control.should_stop() {
            self.stopped = true;
        }
        while let Some(&v) = list.last() {
            if self.stopped {
                return;
            }
            let f = colours[list.len() - 1] as usize;
            if self.current.len() + f <= self.best.len() {
                return; // Alg. 2 lines 6-7
            }
            self.current.push(v);
            let mut child: Vec<u32> = list[..list.len() - 1]
                .iter()
                .copied()
                .filter(|&p| self.bits.has_edge(v as usize, p as usize))
                .collect();
            if child.is_empty() {
                if self.current.len() > self.best.len() {
                    self.best.clone_from(&self.current);
                }
            } else {
                let mut child_colours = Vec::with_capacity(child.len());
                number_sort(self.bits, &mut child, &mut child_colours, &mut self.classes);
                self.expand(child, child_colours);
            }
            self.current.pop();
            list.pop();
        }
    }
}

pub(crate) fn solve(
    g: &Graph,
    settings: &McqSettings,
    control: &Control,
) -> Result<RawClique, CliqueError> {
    let n = g.n();
    if n == 0 {
        return Ok(RawClique {
            optimal: true,
            ..Default::default()
        });
    }
    let ordered = Ordered::new(g, "mcq", settings.max_bitset_bytes)?;
    // Initial colouring of MCQ: the i-th vertex in degree order gets min(i, Δ + 1); the
    // list is expanded from the end (lowest degree, highest number) first.
    let list: Vec<u32> = (0..n as u32).collect();
    let colours: Vec<u32> = (1..=n)
        .map(|i| i.min(ordered.max_degree + 1) as u32)
        .collect();
    let mut search = Mcq {
        bits: &ordered.bits,
        control,
        current: Vec::new(),
        best: Vec::new(),
        classes: Vec::new(),
        nodes: 0,
        stopped: false,
    };
    search.expand(list, colours);
    // On time-out the root's remaining vertices are coloured at most Δ + 1 (and at most n).
    let open = (ordered.max_degree + 1).min(n);
    Ok(ordered.finish(&search.best, search.nodes, search.stopped, open))
}
