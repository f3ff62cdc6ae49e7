//! Factorized graph matching (Zhou & De la Torre, CVPR 2012; TPAMI 2016): FGM-U for undirected
//! graphs with symmetric edge affinities, FGM-D for directed ones.
//!
//! `K` is never formed. With the node–edge incidences of both graphs, the Lawler objective is
//! `J_gm(X) = vec(X)ᵀ K vec(X)`, evaluated from the factors, and two relaxations that agree
//! with it on permutation matrices are followed along `J_α = (1 - α) J_vex + α J_cav`, `α`
//! from 0 to 1 (`steps` values): `J_vex` is concave (its maximisation is a convex problem,
//! solved from the barycentre `X = 1/n`), `J_cav` is convex (its maximisation is the
//! combinatorial one). Each `α` runs the modified Frank–Wolfe method of the paper (the LAP
//! vertex, or the mean of the last `history` vertices when that direction is steeper; exact
//! line search, since `J_α` is quadratic) from the previous `α`'s solution, and the final `X`
//! is discretised by linear assignment.
//!
//! - **FGM-U** (TPAMI §4, Lemma 1): with `G` the unsigned incidence (`n × m`) and
//!   `H = [G, I]`, `K = (H₂ ⊗ H₁) diag(vec L) (H₂ ⊗ H₁)ᵀ` for
//!   `L = [Kq, -Kq G₂ᵀ; -G₁ Kq, G₁ Kq G₂ᵀ + Kp]`, i.e. `J_gm = Σ L ∘ (H₁ᵀ X H₂)²`. With the
//!   balanced SVD `L = U Vᵀ`, `J_vex = J_gm - ½ tr(Xᵀ H₁(UUᵀ ∘ H₁ᵀH₁)H₁ᵀ X) -
//!   ½ tr(X H₂(VVᵀ ∘ H₂ᵀH₂)H₂ᵀ Xᵀ)` (`= -½ Σ_c ‖A_c X - X B_c‖²` plus a constant on
//!   permutations) and `J_cav = Σ Kq ∘ (G₁ᵀ X G₂)² + tr((Kp - G₁ Kq G₂ᵀ)ᵀ X)` (convex for
//!   `Kq ≥ 0`).
//! - **FGM-D** (TPAMI §5): arcs with tail incidence `G` and head incidence `H`,
//!   `J_gm = tr(Kpᵀ X) + Σ Kq ∘ (G₁ᵀ X G₂) ∘ (H₁ᵀ X H₂)`. With `Kq = Q₁ᵀ Q₂` (balanced SVD),
//!   `J_con = tr(Xᵀ G₁(Q₁ᵀQ₁ ∘ H₁ᵀH₁)G₁ᵀ X) + tr(X H₂(Q₂ᵀQ₂ ∘ G₂ᵀG₂)H₂ᵀ Xᵀ)` is constant
//!   on permutations, `J_vex = J_gm - ½ J_con` is concave and `J_cav = J_gm + ½ J_con` is
//!   convex, so `J_α = J_gm + (α - ½) J_con`. An undirected graph enters as both
//!   orientations of every edge. (The authors' code pairs the second term as
//!   `tr(Xᵀ G₂(Q₂ᵀQ₂ ∘ H₂ᵀH₂)G₂ᵀ X)`, which is constant on permutations too but makes
//!   `J_vex` concave only when `XXᵀ = XᵀX`; the pairing here is the one that factorises.)
use super::affinity::{dot, FactorizedAffinity};
use super::assignment::Lap;
use super::method::{check, check_count, impl_settings};
use super::{Affinity, AffinityOp, MatchingError, SolverOutput};
use nalgebra::DMatrix;

/// Settings of [`run`] (the defaults are those of the paper's CMU experiments).
#[derive(Clone, Debug, PartialEq)]
pub struct FgmSettings {
    /// Values of `α`, evenly spaced in [0, 1]. Default 101; at least 2.
    pub steps: usize,
    /// Most Frank–Wolfe steps per `α`. Default 100; at least 1.
    pub max_iter: usize,
    /// Vertices averaged by the modified Frank–Wolfe direction. Default 10; at least 1
    /// (1: plain Frank–Wolfe).
    pub history: usize,
    /// A Frank–Wolfe run stops when the step length or `‖ΔX‖_F` falls below this.
    /// Default 1e-10; ≥ 0.
    pub tol: f64,
}

impl Default for FgmSettings {
    fn default() -> Self {
        FgmSettings {
            steps: 101,
            max_iter: 100,
            history: 10,
            tol: 1e-10,
        }
    }
}

impl_settings!(FgmSettings, "fgm", [
    steps: int, "values of alpha, evenly spaced in [0, 1]";
    max_iter: int, "most Frank-Wolfe steps per alpha";
    history: int, "vertices averaged by the modified Frank-Wolfe direction";
    tol: float, "stop a Frank-Wolfe run when the step or |dX|_F is below tol";
], |s| {
    check("steps", s.steps as f64, 2.0, false, f64::MAX, "must be at least 2")?;
    check_count("max_iter", s.max_iter)?;
    check_count("history", s.history)?;
    check("tol", s.tol, 0.0, false, f64::MAX, "must be >= 0")
});

/// Which FGM.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// FGM-U: undirected graphs (symmetric edge affinity).
    Undirected,
    /// FGM-D: directed graphs; undirected ones enter as both orientations of every edge.
    Directed,
}

impl Variant {
    fn name(self) -> &'static str {
        match self {
            Variant::Undirected => "fgm-u",
            Variant::Directed => "fgm-d",
        }
    }
}

/// `J_α` of one variant: its gradient and its curvature along a direction.
trait Relaxation {
    /// `∇J_α(X)`, column-major like `X`.
    fn gradient(&mut self, x: &[f64], alpha: f64, g: &mut [f64]);
    /// `q` with `J_α(X + tV) = J_α(X) + t⟨∇J_α(X), V⟩ + q t²`.
    fn curvature(&mut self, v: &[f64], alpha: f64) -> f64;
}

/// FGM on a factorised affinity; written for `n1 = n2` ([`crate::matching::solve`] pads).
///
/// # Errors
/// [`MatchingError::Unsupported`] when `k` is not [`Affinity::Factorized`] (FGM needs the
/// graphs), for FGM-U on directed graphs, or when an SVD fails to converge.
///
/// # Panics
/// When `n1 ≠ n2`.
///
/// # Complexity
/// Set-up: one SVD of an `(m1 + n) × (m2 + n)` (FGM-U) or `2m1 × 2m2` (FGM-D, undirected
/// input) matrix, `O(m³)`. Each Frank–Wolfe step: `O(m1 m2 + n³)`; at most
/// `steps · max_iter` of them.
pub fn run(k: &Affinity, s: &FgmSettings, variant: Variant) -> Result<SolverOutput, MatchingError> {
    let Affinity::Factorized(f) = k else {
        return Err(MatchingError::Unsupported {
            method: variant.name(),
            reason: format!(
                "it needs the graphs, not only K (got a {} affinity); build K in the \
                 factorized form (delaunay_affinity or affinity with factorized=True)",
                k.kind()
            ),
        });
    };
    let n = f.n1();
    assert_eq!(n, f.n2(), "fgm::run needs n1 == n2; use solve()");
    let mut relax: Box<dyn Relaxation> = match variant {
        Variant::Undirected => Box::new(Undirected::new(f)?),
        Variant::Directed => Box::new(Directed::new(f)?),
    };
    Ok(path_following(relax.as_mut(), n, s))
}

/// The path from `α = 0` to 1 (modified Frank–Wolfe at each `α`).
fn path_following(relax: &mut dyn Relaxation, n: usize, s: &FgmSettings) -> SolverOutput {
    let dim = n * n;
    let mut x = vec![1.0 / n.max(1) as f64; dim];
    let mut g = vec![0.0; dim];
    let mut v = vec![0.0; dim];
    let mut w = vec![0.0; dim];
    let mut y = vec![0.0; dim];
    let mut hist = vec![vec![0.0; dim]; s.history];
    let mut sum = vec![0.0; dim];
    let mut lap = Lap::new(n, n);
    let (mut iterations, mut converged) = (0, false);
    for step in 0..s.steps {
        let alpha = step as f64 / (s.steps - 1) as f64;
        converged = false;
        for it in 0..s.max_iter {
            if super::stop::requested() {
                break;
            }
            iterations += 1;
            relax.gradient(&x, alpha, &mut g);
            let cols = lap.solve(|i, a| -g[a * n + i]);
            y.fill(0.0);
            for (i, &a) in cols.iter().enumerate() {
                y[a * n + i] = 1.0;
            }
            for p in 0..dim {
                v[p] = y[p] - x[p];
            }
            // running sum of the last `history` vertices (one vertex per step)
            let slot = &mut hist[it % s.history];
            if it < s.history {
                if it == 0 {
                    sum.fill(0.0);
                }
                sum.iter_mut().zip(&y).for_each(|(a, b)| *a += b);
            } else {
                for p in 0..dim {
                    sum[p] += y[p] - slot[p];
                }
            }
            slot.copy_from_slice(&y);
            if s.history > 1 && it + 1 >= s.history {
                // the mean of the last vertices as an alternative direction (paper §6.1)
                let inv = 1.0 / s.history as f64;
                for p in 0..dim {
                    w[p] = sum[p] * inv - x[p];
                }
                let (nv, nw) = (dot(&v, &v).sqrt(), dot(&w, &w).sqrt());
                if nw > 0.0 && nv > 0.0 && dot(&g, &w) / nw > dot(&g, &v) / nv {
                    std::mem::swap(&mut v, &mut w);
                }
            }
            let b = dot(&g, &v);
            let a = relax.curvature(&v, alpha);
            let t = best_step(a, b);
            for p in 0..dim {
                x[p] += t * v[p];
            }
            if t <= s.tol || t * dot(&v, &v).sqrt() <= s.tol {
                converged = true;
                break;
            }
        }
    }
    SolverOutput {
        x,
        discrete: None,
        iterations,
        converged,
    }
}

/// `argmax_{t ∈ [0, 1]} a t² + b t`.
fn best_step(a: f64, b: f64) -> f64 {
    if a < 0.0 {
        (-b / (2.0 * a)).clamp(0.0, 1.0)
    } else if a + b > 0.0 {
        1.0
    } else {
        0.0
    }
}

/// `(U S Uᵀ, V S Vᵀ)` of the SVD `M = U S Vᵀ` (`r × c`, row-major), both row-major.
fn balanced_grams(
    m: &[f64],
    r: usize,
    c: usize,
    method: &'static str,
) -> Result<(Vec<f64>, Vec<f64>), MatchingError> {
    if r == 0 || c == 0 {
        return Ok((vec![0.0; r * r], vec![0.0; c * c]));
    }
    let svd = DMatrix::from_row_slice(r, c, m)
        .try_svd(true, true, f64::EPSILON, 0)
        .ok_or_else(|| MatchingError::Unsupported {
            method,
            reason: "the SVD of the edge affinity did not converge".into(),
        })?;
    let (u, vt) = (svd.u.expect("computed"), svd.v_t.expect("computed"));
    let s = &svd.singular_values;
    let mut us = u.clone();
    for (k, mut col) in us.column_iter_mut().enumerate() {
        col *= s[k];
    }
    let uu = &us * u.transpose();
    let mut sv = vt.clone();
    for (k, mut row) in sv.row_iter_mut().enumerate() {
        row *= s[k];
    }
    let vv = vt.transpose() * sv;
    let row_major = |a: &DMatrix<f64>| {
        let (nr, nc) = a.shape();
        let mut out = vec![0.0; nr * nc];
        for i in 0..nr {
            for j in 0..nc {
                out[i * nc + j] = a[(i, j)];
            }
        }
        out
    };
    Ok((row_major(&uu), row_major(&vv)))
}

/// `Σ_a V[:,a]ᵀ C V[:,a] = tr(Vᵀ C V)` (`C` row-major `n × n`, `V` column-major).
fn left_form(c: &[f64], v: &[f64], n: usize) -> f64 {
    let mut s = 0.0;
    for a in 0..n {
        let col = &v[a * n..(a + 1) * n];
        for i in 0..n {
            if col[i] != 0.0 {
                s += col[i] * dot(&c[i * n..(i + 1) * n], col);
            }
        }
    }
    s
}

/// `tr(V C Vᵀ)` (`C` row-major `n × n`, `V` column-major).
fn right_form(c: &[f64], v: &[f64], n: usize) -> f64 {
    let mut s = 0.0;
    for a in 0..n {
        for b in 0..n {
            let cab = c[a * n + b];
            if cab != 0.0 {
                s += cab * dot(&v[a * n..(a + 1) * n], &v[b * n..(b + 1) * n]);
            }
        }
    }
    s
}

/// `g += scale · (C X + X D)` (`C`, `D` row-major symmetric `n × n`, `X`, `g` column-major).
fn add_sandwich(g: &mut [f64], c: &[f64], d: &[f64], x: &[f64], n: usize, scale: f64) {
    for a in 0..n {
        let xa = &x[a * n..(a + 1) * n];
        for i in 0..n {
            // (C X)[i, a] = C[i, :] · X[:, a]
            g[a * n + i] += scale * dot(&c[i * n..(i + 1) * n], xa);
        }
        for b in 0..n {
            // (X D)[:, a] += X[:, b] D[b, a]
            let dba = scale * d[b * n + a];
            if dba != 0.0 {
                for i in 0..n {
                    g[a * n + i] += dba * x[b * n + i];
                }
            }
        }
    }
}

/// Columns of `H = [G, I]`: an edge `{u, v}` or a node `[k, NONE]`.
const NONE: u32 = u32::MAX;

/// FGM-U's factors.
struct Undirected {
    n: usize,
    m1: usize,
    m2: usize,
    /// The nodes of each column of `H₁` and `H₂`.
    cols1: Vec<[u32; 2]>,
    cols2: Vec<[u32; 2]>,
    /// `L`, row-major `(m1 + n) × (m2 + n)`.
    l: Vec<f64>,
    /// `Kp - G₁ Kq G₂ᵀ`, column-major `n × n`.
    lin: Vec<f64>,
    /// `H₁(UUᵀ ∘ H₁ᵀH₁)H₁ᵀ` and `H₂(VVᵀ ∘ H₂ᵀH₂)H₂ᵀ`, row-major `n × n`.
    huh: Vec<f64>,
    hvh: Vec<f64>,
    /// `H₁ᵀ X` (`(m1 + n) × n`, row-major) and `H₁ᵀ X H₂` (row-major).
    t: Vec<f64>,
    m: Vec<f64>,
    /// `R H₂ᵀ` for the gradient, row-major `(m1 + n) × n`.
    s: Vec<f64>,
}

fn columns(edges: &[[i64; 2]], n: usize) -> Vec<[u32; 2]> {
    let mut c: Vec<[u32; 2]> = edges.iter().map(|e| [e[0] as u32, e[1] as u32]).collect();
    c.extend((0..n as u32).map(|k| [k, NONE]));
    c
}

fn nodes(col: [u32; 2]) -> impl Iterator<Item = usize> {
    col.into_iter().filter(|&v| v != NONE).map(|v| v as usize)
}

/// `H(Gram ∘ HᵀH)Hᵀ` for the columns of `H` (`gram` row-major, one row per column).
fn incidence_sandwich(cols: &[[u32; 2]], gram: &[f64], n: usize) -> Vec<f64> {
    let p = cols.len();
    let mut inc: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (c, &col) in cols.iter().enumerate() {
        for k in nodes(col) {
            inc[k].push(c);
        }
    }
    // (HᵀH)[c, c'] counts the nodes that c and c' share
    let mut out = vec![0.0; n * n];
    for list in &inc {
        for &c in list {
            for &c2 in list {
                let v = gram[c * p + c2];
                for i in nodes(cols[c]) {
                    for j in nodes(cols[c2]) {
                        out[i * n + j] += v;
                    }
                }
            }
        }
    }
    out
}

impl Undirected {
    fn new(f: &FactorizedAffinity) -> Result<Self, MatchingError> {
        if f.directed() {
            return Err(MatchingError::Unsupported {
                method: "fgm-u",
                reason: "its graphs must be undirected; use fgm-d for directed graphs".into(),
            });
        }
        let n = f.n1();
        let (e1, e2) = f.edges();
        let (m1, m2) = (e1.len(), e2.len());
        let (cols1, cols2) = (columns(e1, n), columns(e2, n));
        let (p1, p2) = (m1 + n, m2 + n);
        let kq = f.edge_affinity();
        let kp = f.node_affinity();
        // L = [Kq, -Kq G₂ᵀ; -G₁ Kq, G₁ Kq G₂ᵀ + Kp]
        let mut l = vec![0.0; p1 * p2];
        for e in 0..m1 {
            for fi in 0..m2 {
                let w = kq[e * m2 + fi];
                l[e * p2 + fi] = w;
                for a in nodes(cols2[fi]) {
                    l[e * p2 + m2 + a] -= w;
                }
                for i in nodes(cols1[e]) {
                    l[(m1 + i) * p2 + fi] -= w;
                    for a in nodes(cols2[fi]) {
                        l[(m1 + i) * p2 + m2 + a] += w;
                    }
                }
            }
        }
        let mut lin = vec![0.0; n * n];
        for i in 0..n {
            for a in 0..n {
                l[(m1 + i) * p2 + m2 + a] += kp[a * n + i];
                // Kp - G₁ Kq G₂ᵀ = 2 Kp - L₂₂
                lin[a * n + i] = 2.0 * kp[a * n + i] - l[(m1 + i) * p2 + m2 + a];
            }
        }
        let (uu, vv) = balanced_grams(&l, p1, p2, "fgm-u")?;
        let huh = incidence_sandwich(&cols1, &uu, n);
        let hvh = incidence_sandwich(&cols2, &vv, n);
        Ok(Undirected {
            n,
            m1,
            m2,
            cols1,
            cols2,
            l,
            lin,
            huh,
            hvh,
            t: vec![0.0; p1 * n],
            m: vec![0.0; p1 * p2],
            s: vec![0.0; p1 * n],
        })
    }

    /// `self.m = H₁ᵀ X H₂`.
    fn project(&mut self, x: &[f64]) {
        let n = self.n;
        let p2 = self.cols2.len();
        for (p, &col) in self.cols1.iter().enumerate() {
            let row = &mut self.t[p * n..(p + 1) * n];
            row.fill(0.0);
            for i in nodes(col) {
                for a in 0..n {
                    row[a] += x[a * n + i];
                }
            }
        }
        for p in 0..self.cols1.len() {
            let trow = &self.t[p * n..(p + 1) * n];
            for (q, &col) in self.cols2.iter().enumerate() {
                self.m[p * p2 + q] = nodes(col).map(|a| trow[a]).sum();
            }
        }
    }
}

impl Relaxation for Undirected {
    fn gradient(&mut self, x: &[f64], alpha: f64, g: &mut [f64]) {
        let (n, m1, m2) = (self.n, self.m1, self.m2);
        let p2 = self.cols2.len();
        self.project(x);
        // ∇ = 2 H₁ R H₂ᵀ - (1-α)(HUH X + X HVH) + α (Kp - G₁KqG₂ᵀ), with
        // R = (1-α) L ∘ M + α [Kq ∘ M on the edge-edge block]
        self.s.fill(0.0);
        for p in 0..self.cols1.len() {
            for (q, &col) in self.cols2.iter().enumerate() {
                let lm = self.l[p * p2 + q] * self.m[p * p2 + q];
                let r = if p < m1 && q < m2 {
                    lm
                } else {
                    (1.0 - alpha) * lm
                };
                if r != 0.0 {
                    for a in nodes(col) {
                        self.s[p * n + a] += r;
                    }
                }
            }
        }
        for (gv, lv) in g.iter_mut().zip(&self.lin) {
            *gv = alpha * lv;
        }
        for (p, &col) in self.cols1.iter().enumerate() {
            let srow = &self.s[p * n..(p + 1) * n];
            for i in nodes(col) {
                for a in 0..n {
                    g[a * n + i] += 2.0 * srow[a];
                }
            }
        }
        add_sandwich(g, &self.huh, &self.hvh, x, n, -(1.0 - alpha));
    }

    fn curvature(&mut self, v: &[f64], alpha: f64) -> f64 {
        let (n, m1, m2) = (self.n, self.m1, self.m2);
        let p2 = self.cols2.len();
        self.project(v);
        let (mut edge, mut all) = (0.0, 0.0);
        for p in 0..self.cols1.len() {
            for q in 0..p2 {
                let mv = self.m[p * p2 + q];
                let c = self.l[p * p2 + q] * mv * mv;
                all += c;
                if p < m1 && q < m2 {
                    edge += c;
                }
            }
        }
        let vex = all - 0.5 * left_form(&self.huh, v, n) - 0.5 * right_form(&self.hvh, v, n);
        (1.0 - alpha) * vex + alpha * edge
    }
}

/// FGM-D's factors.
struct Directed {
    n: usize,
    /// The edges as given: arcs (tail, head), or undirected pairs entering in both
    /// orientations.
    edges1: Vec<(usize, usize)>,
    edges2: Vec<(usize, usize)>,
    undirected: bool,
    /// `Kq` over the edges, row-major `m1 × m2`. Over arcs, an undirected graph's `Kq` is
    /// `(1 1ᵀ) ⊗ Kq` (each orientation pair of two edges has the edges' affinity).
    kq: Vec<f64>,
    /// `Kp`, column-major.
    kp: Vec<f64>,
    /// `G₁(Q₁ᵀQ₁ ∘ H₁ᵀH₁)G₁ᵀ` and `H₂(Q₂ᵀQ₂ ∘ G₂ᵀG₂)H₂ᵀ`, row-major `n × n`.
    c1: Vec<f64>,
    c2: Vec<f64>,
}

/// Arcs of a graph and, for each, its edge: both orientations when undirected.
fn arcs(edges: &[(usize, usize)], undirected: bool) -> (Vec<(usize, usize)>, Vec<usize>) {
    let mut a = Vec::with_capacity(2 * edges.len());
    let mut of = Vec::with_capacity(2 * edges.len());
    for (e, &(u, v)) in edges.iter().enumerate() {
        a.push((u, v));
        of.push(e);
        if undirected {
            a.push((v, u));
            of.push(e);
        }
    }
    (a, of)
}

/// `Σ_{c, c'} gram[e(c), e(c')] [key(c) = key(c')] e_{out(c)} e_{out(c')}ᵀ` over arcs `c`
/// of edges `e(c)`, `n × n` row-major.
fn grouped_sandwich(
    (arcs, of): &(Vec<(usize, usize)>, Vec<usize>),
    gram: &[f64],
    n: usize,
    key: impl Fn((usize, usize)) -> usize,
    out_node: impl Fn((usize, usize)) -> usize,
) -> Vec<f64> {
    let m = of.iter().max().map_or(0, |&e| e + 1);
    let mut groups: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (c, &arc) in arcs.iter().enumerate() {
        groups[key(arc)].push(c);
    }
    let mut out = vec![0.0; n * n];
    for list in &groups {
        for &c in list {
            for &c2 in list {
                out[out_node(arcs[c]) * n + out_node(arcs[c2])] += gram[of[c] * m + of[c2]];
            }
        }
    }
    out
}

impl Directed {
    fn new(f: &FactorizedAffinity) -> Result<Self, MatchingError> {
        let n = f.n1();
        let undirected = !f.directed();
        let pairs = |e: &[[i64; 2]]| -> Vec<(usize, usize)> {
            e.iter().map(|p| (p[0] as usize, p[1] as usize)).collect()
        };
        let (e1, e2) = f.edges();
        let (edges1, edges2) = (pairs(e1), pairs(e2));
        // the library's directed K holds each arc pair twice (K and Kᵀ), FGM-D's J_gm once
        let scale = if undirected { 1.0 } else { 2.0 };
        let kq: Vec<f64> = f.edge_affinity().iter().map(|w| scale * w).collect();
        // the balanced SVD of (1 1ᵀ) ⊗ Kq has Gram matrices (1 1ᵀ) ⊗ (U S Uᵀ), (1 1ᵀ) ⊗ (V S Vᵀ)
        let (qq1, qq2) = balanced_grams(&kq, edges1.len(), edges2.len(), "fgm-d")?;
        // G₁(QQ₁ ∘ H₁ᵀH₁)G₁ᵀ: arcs sharing a head, by their tails
        let c1 = grouped_sandwich(&arcs(&edges1, undirected), &qq1, n, |a| a.1, |a| a.0);
        // H₂(QQ₂ ∘ G₂ᵀG₂)H₂ᵀ: arcs sharing a tail, by their heads
        let c2 = grouped_sandwich(&arcs(&edges2, undirected), &qq2, n, |a| a.0, |a| a.1);
        Ok(Directed {
            n,
            edges1,
            edges2,
            undirected,
            kq,
            kp: f.node_affinity().to_vec(),
            c1,
            c2,
        })
    }
}

impl Relaxation for Directed {
    fn gradient(&mut self, x: &[f64], alpha: f64, g: &mut [f64]) {
        let (n, m2) = (self.n, self.edges2.len());
        g.copy_from_slice(&self.kp);
        for (e, &(u, v)) in self.edges1.iter().enumerate() {
            let row = &self.kq[e * m2..(e + 1) * m2];
            for (&w, &(a, b)) in row.iter().zip(&self.edges2) {
                // J_gm ∋ w x_ua x_vb (directed, w = 2 Kq), or 2w (x_ua x_vb + x_ub x_va)
                if self.undirected {
                    let w = 2.0 * w;
                    g[a * n + u] += w * x[b * n + v];
                    g[b * n + v] += w * x[a * n + u];
                    g[b * n + u] += w * x[a * n + v];
                    g[a * n + v] += w * x[b * n + u];
                } else {
                    g[a * n + u] += w * x[b * n + v];
                    g[b * n + v] += w * x[a * n + u];
                }
            }
        }
        add_sandwich(g, &self.c1, &self.c2, x, n, 2.0 * (alpha - 0.5));
    }

    fn curvature(&mut self, v: &[f64], alpha: f64) -> f64 {
        let (n, m2) = (self.n, self.edges2.len());
        let mut gm = 0.0;
        for (e, &(i, j)) in self.edges1.iter().enumerate() {
            let row = &self.kq[e * m2..(e + 1) * m2];
            for (&w, &(a, b)) in row.iter().zip(&self.edges2) {
                let mut t = v[a * n + i] * v[b * n + j];
                if self.undirected {
                    t = 2.0 * (t + v[b * n + i] * v[a * n + j]);
                }
                gm += w * t;
            }
        }
        let con = left_form(&self.c1, v, n) + right_form(&self.c2, v, n);
        gm + (alpha - 0.5) * con
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matching::affinity::FactorizedAffinity;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    fn instance(directed: bool, seed: u64) -> FactorizedAffinity {
        let mut s = seed;
        let n = 6;
        let mut e1 = Vec::new();
        let mut e2 = Vec::new();
        for u in 0..n as i64 {
            for v in 0..n as i64 {
                if (directed && u != v) || u < v {
                    if lcg(&mut s) < 0.5 {
                        e1.push([u, v]);
                    }
                    if lcg(&mut s) < 0.5 {
                        e2.push([u, v]);
                    }
                }
            }
        }
        let node: Vec<f64> = (0..n * n).map(|_| lcg(&mut s)).collect();
        let w: Vec<f64> = (0..e1.len() * e2.len()).map(|_| lcg(&mut s)).collect();
        let m2 = e2.len();
        FactorizedAffinity::from_edges(n, &e1, n, &e2, Some(&node), |e, f| w[e * m2 + f], directed)
            .unwrap()
    }

    /// `J_α(X) = ⟨∇J_α(0), X⟩ + q(X)` (no constant term) against `vec(X)ᵀ K vec(X)`.
    fn check(relax: &mut dyn Relaxation, f: &FactorizedAffinity, seed: u64) {
        let n = f.n1();
        let mut s = seed;
        let perm = |s: &mut u64| {
            let mut p: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                p.swap(i, (lcg(s) * (i + 1) as f64) as usize);
            }
            let mut x = vec![0.0; n * n];
            for (i, &a) in p.iter().enumerate() {
                x[a * n + i] = 1.0;
            }
            x
        };
        // J_α(X) from the line X₀ = 0: J(tV) = J(0) + t⟨∇J(0), V⟩ + t² q(V)
        let j = |relax: &mut dyn Relaxation, x: &[f64], alpha: f64| {
            let mut g = vec![0.0; n * n];
            relax.gradient(&vec![0.0; n * n], alpha, &mut g);
            dot(&g, x) + relax.curvature(x, alpha)
        };
        for _ in 0..5 {
            let x = perm(&mut s);
            for alpha in [0.0, 0.3, 1.0] {
                // the gradient at X is the derivative of J_α along any direction
                let mut g = vec![0.0; n * n];
                relax.gradient(&x, alpha, &mut g);
                let v: Vec<f64> = (0..n * n).map(|_| lcg(&mut s) - 0.5).collect();
                let h = 1e-6;
                let xp: Vec<f64> = x.iter().zip(&v).map(|(a, b)| a + h * b).collect();
                let xm: Vec<f64> = x.iter().zip(&v).map(|(a, b)| a - h * b).collect();
                let num = (j(relax, &xp, alpha) - j(relax, &xm, alpha)) / (2.0 * h);
                let ana = dot(&g, &v);
                assert!(
                    (num - ana).abs() < 1e-5 * (1.0 + num.abs()),
                    "{num} vs {ana}"
                );
            }
        }
        // concave at α = 0, and J_α - J_gm is the same constant on every permutation
        for _ in 0..5 {
            let v: Vec<f64> = (0..n * n).map(|_| lcg(&mut s) - 0.5).collect();
            assert!(relax.curvature(&v, 0.0) <= 1e-9, "J_vex must be concave");
        }
        for alpha in [0.0, 0.5, 1.0] {
            let consts: Vec<f64> = (0..6)
                .map(|_| {
                    let x = perm(&mut s);
                    j(relax, &x, alpha) - f.quadratic(&x)
                })
                .collect();
            for c in &consts {
                assert!((c - consts[0]).abs() < 1e-8, "{consts:?} at alpha {alpha}");
            }
        }
    }

    #[test]
    fn relaxations_agree_with_k_and_are_concave_at_zero() {
        for seed in 0..4 {
            let f = instance(false, seed);
            check(&mut Undirected::new(&f).unwrap(), &f, seed);
            check(&mut Directed::new(&f).unwrap(), &f, seed);
            let fd = instance(true, seed + 10);
            check(&mut Directed::new(&fd).unwrap(), &fd, seed);
            assert!(Undirected::new(&fd).is_err());
        }
    }

    #[test]
    fn best_step_maximises_the_parabola() {
        assert_eq!(best_step(-1.0, 1.0), 0.5);
        assert_eq!(best_step(-1.0, 5.0), 1.0);
        assert_eq!(best_step(1.0, 0.5), 1.0);
        assert_eq!(best_step(0.0, -1.0), 0.0);
    }
}
