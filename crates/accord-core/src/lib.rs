//! accord-core: the algorithms of accord, in pure Rust.
//!
//! - [`graph`]: undirected graphs in CSR form, bitset subgraphs, readers and writers;
//! - [`cores`]: k-core numbers and the degeneracy order;
//! - [`clique`]: maximum-clique solvers, exact and heuristic, behind [`clique::max_clique`];
//! - [`pointcloud`]: point clouds, their file formats and voxel down-sampling;
//! - [`geometry`]: rigid transforms, closed-form alignment, GNC-TLS and ICP refinement;
//! - [`parallel`]: bounded rayon pools shared by every parallel call.
//! - [`monitor`]: a stop request and a progress counter shared with a long call.
//! - [`consistency`]: invariants and the parallel consistency-graph builder;
//! - [`features`]: normals, FPFH descriptors, descriptor matching.
//! - [`registration`]: the registration pipeline (correspondences or clouds to a transform);
//! - [`matching`]: graph matching (Lawler QAP): affinities, assignment, SM/SMAC/IPFP/RRWM/GA/PM.
#![warn(missing_docs)]
// Index loops over several parallel arrays (bitset words, CSR rows) read better than zips.
#![allow(clippy::needless_range_loop)]

pub mod clique;
pub mod consistency;
pub mod cores;
pub mod features;
mod fmt;
pub mod geometry;
pub mod graph;
pub mod matching;
pub mod monitor;
pub mod parallel;
pub mod pointcloud;
pub mod registration;
