//! Spectral matching (Leordeanu & Hebert, ICCV 2005): the leading eigenvector of `K` as a
//! soft assignment, discretised by linear assignment.
//!
//! FGM and pygmtools take the eigenvector (MATLAB `eigs`; pygmtools 50 power steps) and
//! discretise it with the Hungarian method; so does this. The eigenvector is found, like
//! `eigs` does, by restarted Lanczos from the all-ones vector (deterministic), run until its
//! residual is below `tol`.
use super::lanczos::{leading_eigenvector, Eigen};
use super::method::{check, check_count, impl_settings};
use super::{AffinityOp, SolverOutput};

/// Settings of [`run`].
#[derive(Clone, Debug, PartialEq)]
pub struct SmSettings {
    /// Most products `K x` of the Lanczos eigensolver. Default 1000; at least 1.
    pub max_iter: usize,
    /// Stop when the eigenvector estimate `x` (unit norm, Rayleigh quotient `θ`) has
    /// `‖K x − θ x‖ ≤ tol · |θ|`. Default 1e-6; in [0, 1].
    pub tol: f64,
}

impl Default for SmSettings {
    fn default() -> Self {
        SmSettings {
            max_iter: 1000,
            tol: 1e-6,
        }
    }
}

impl_settings!(SmSettings, "sm", [
    max_iter: int, "most products K x of the Lanczos eigensolver";
    tol: float, "stop when the eigenvector's residual |Kx - theta x| is below tol |theta|";
], |s| {
    check_count("max_iter", s.max_iter)?;
    check("tol", s.tol, 0.0, false, 1.0, "must be in [0, 1]")
});

/// The leading eigenvector of `k` (unit ℓ2 norm, non-negative sum) as the continuous
/// solution; discretised by [`crate::matching::solve`].
///
/// # Complexity
/// `O(iterations · (cost(Kx) + 20 n1n2))`; 22 vectors of `n1n2` (the Lanczos basis of at
/// most 20, the estimate and a scratch vector).
pub fn run<A: AffinityOp + ?Sized>(k: &A, s: &SmSettings) -> SolverOutput {
    let n = k.dim();
    let (mut x, mut tmp) = (vec![0.0; n], vec![0.0; n]);
    let (iterations, converged) = leading_eigenvector(
        |v, out| k.matvec(v, out),
        &mut x,
        &mut tmp,
        &Eigen {
            max_iter: s.max_iter,
            tol: s.tol,
        },
    );
    SolverOutput {
        x,
        discrete: None,
        iterations,
        converged,
    }
}
