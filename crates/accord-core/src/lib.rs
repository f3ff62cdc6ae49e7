//! accord-core: the algorithms of accord, in pure Rust.
//!
//! - [`graph`]: undirected graphs in CSR form, bitset subgraphs, readers and writers;
//! - [`cores`]: k-core numbers and the degeneracy order;
//! - [`clique`]: maximum-clique solvers, exact and heuristic, behind [`clique::max_clique`];
//! - [`matching`]: graph matching (Lawler QAP): affinities, assignment, SM/SMAC/IPFP/RRWM/GA/PM.
#![warn(missing_docs)]
// Index loops over several parallel arrays (bitset words, CSR rows) read better than zips.
#![allow(clippy::needless_range_loop)]

pub mod clique;
pub mod cores;
pub mod graph;
pub mod matching;
