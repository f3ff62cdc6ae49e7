//! Graph matching: the Lawler quadratic assignment problem, its affinity matrices, linear
//! assignment, Sinkhorn normalisation and the classic solvers.
//!
//! Problem (Lawler QAP, eq. (2) of Krahn, Bernard & Golyanik, "Convex Joint Graph Matching
//! and Clustering via Semidefinite Relaxations", 3DV 2021): given an affinity matrix `K` of size
//! `n1·n2 × n1·n2`, find a partial permutation matrix `X` (`n1 × n2`) maximising
//! `vec(X)ᵀ K vec(X)`. `vec` is column-major: the pair (i ∈ G₁, a ∈ G₂) has index
//! `a·n1 + i` (the convention of FGM and pygmtools). `K[(i,a),(i,a)]` is the node affinity of
//! the pair and `K[(i,a),(j,b)]` the affinity of the edges (i, j) and (a, b).
//!
//! - [`affinity`]: the [`AffinityOp`] trait (a matrix–vector product) and the dense, sparse
//!   (CSR) and Koopmans–Beckmann forms of `K`, built from node and edge affinities;
//! - [`delaunay`]: the CMU House/Hotel setting of FGM (Delaunay edges, length affinities);
//! - [`assignment`]: exact rectangular linear assignment (shortest augmenting paths);
//! - [`sinkhorn`]: Sinkhorn–Knopp normalisation;
//! - the solvers, one per file: [`sm`], [`smac`], [`ipfp`], [`rrwm`], [`ga`], [`pm`],
//!   [`sgm`] (unseeded), [`fgm`] (FGM-U/FGM-D, on the factorised form only), all
//!   behind [`solve`], which pads non-square problems with dummy nodes;
//! - [`two_opt`]: the pairwise-exchange local search that polishes any matching.

pub mod affinity;
pub mod assignment;
pub mod delaunay;
mod error;
pub mod fgm;
pub mod ga;
pub mod ipfp;
mod method;
pub mod pm;
mod power;
pub mod rrwm;
pub mod sgm;
pub mod sinkhorn;
pub mod sm;
pub mod smac;
mod solve;
pub mod two_opt;

pub use affinity::{
    Affinity, AffinityOp, DenseAffinity, FactorizedAffinity, KoopmansBeckmann, SparseAffinity,
};
pub use assignment::{linear_assignment, Assignment};
pub use delaunay::{delaunay_affinity, delaunay_edges, delaunay_factorized};
pub use error::MatchingError;
pub use method::{Method, MethodConfig, Settings};
pub use solve::{accuracy, objective, solve, MatchResult, SolverOutput};
