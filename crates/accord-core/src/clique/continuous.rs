//! Pieces shared by the continuous (relaxation) heuristics: the implicit `M_d` product, an
//! exact support-is-a-clique test, rounding of a weight vector to a maximal clique, and a small
//! seeded generator for symmetry-breaking perturbations.
//!
//! # The implicit penalty matrix
//! CLIPPER+ eq. (5) defines `M_d(i, j) = M(i, j)` where `M = A + I` is non-zero and `-d`
//! elsewhere, i.e. `M_d = M - d M̄` with the complement mask `M̄ = 11ᵀ - M` (`M̄(i, j) = 1`
//! exactly when `A(i, j) = 0` and `i ≠ j`; the diagonal of `M` is 1, so `M̄` has a zero
//! diagonal). Hence
//!
//! ```text
//! M_d u = M u - d (11ᵀ u - M u) = (1 + d) (A u + u) - d (1ᵀu) 1,
//! M̄ u   = (1ᵀu) 1 - A u - u,
//! ```
//!
//! so one product costs one sparse `A u` (O(n + m)) plus O(n) vector work, and `M_d` is never
//! formed: memory stays O(n + m). The unit test `md_identity_matches_dense` checks the identity
//! against the dense definition.

use super::{extend_to_maximal, Control, RawClique, SolveStats};
use crate::graph::Graph;

/// `y = A x` through whichever of `A` and its complement `Ā` is sparser:
/// `A x = (1ᵀx) 1 - x - Ā x`. DIMACS-style dense graphs (density 0.9) have a complement with a
/// tenth of the edges, so the product is that much cheaper. `Ā` is only built when it has
/// fewer than half the edges of `A`, so memory stays O(n + m); building it costs
/// O(n²) = O(n + m + m̄) = O(n + m) in that case.
///
/// Two kernels: a row-wise gather over the whole stored graph ([`AdjOp::mul`]) and a scatter
/// over the support of a sparse `x` ([`AdjOp::mul_sparse`], O(n + Σ_{j ∈ supp x} deg j)).
/// [`AdjOp::mul_auto`] picks the cheaper from the support's degree sum. The relaxation also
/// uses a dense variant for small graphs of middling density ([`AdjOp::new_dense`]).
pub(crate) enum AdjOp<'a> {
    /// Multiply by `A` directly.
    Direct(&'a Graph),
    /// Multiply through the complement.
    Complement(Graph),
    /// Multiply by a dense row-major 0/1 copy of `A` (`n` rows of `n`); see
    /// [`AdjOp::new_dense`].
    Dense(usize, Vec<f64>),
}

/// A scatter touches each stored neighbour of the support once, as the gather touches each
/// stored entry once, but pays a read-modify-write per entry; it is used when its entry count
/// is below `1 / SCATTER_FACTOR` of the gather's.
const SCATTER_FACTOR: usize = 2;

impl<'a> AdjOp<'a> {
    pub(crate) fn new(g: &'a Graph) -> AdjOp<'a> {
        let n = g.n();
        let all = n * n.saturating_sub(1) / 2;
        if n > 0 && 2 * (all - g.m()) < g.m() {
            AdjOp::Complement(g.complement())
        } else {
            AdjOp::Direct(g)
        }
    }

    /// Like [`AdjOp::new`], but a small graph of middling density (`n ≤ DENSE_MAX_N`, at
    /// least a third of all pairs adjacent, not dense enough for the complement) gets a dense
    /// 0/1 copy of `A`: its products are straight-line SIMD loops over `n²` entries instead of
    /// an indexed gather over `2m ≥ n²/3`, and its memory, 8n² ≤ 12·(2m) bytes, stays O(m).
    /// It made CLIPPER+ faster on every DIMACS graph of that density tried (keller4, the
    /// brock200 graphs, hamming8-4; `heuristics_bench` measures it).
    pub(crate) fn new_dense(g: &'a Graph) -> AdjOp<'a> {
        let n = g.n();
        match AdjOp::new(g) {
            AdjOp::Direct(g) if n <= DENSE_MAX_N && 3 * 2 * g.m() >= n * n => {
                let mut a = vec![0.0; n * n];
                for v in 0..n {
                    for &w in g.neighbors(v as u32) {
                        a[v * n + w as usize] = 1.0;
                    }
                }
                AdjOp::Dense(n, a)
            }
            op => op,
        }
    }

    /// The graph whose adjacency lists are walked (not called for `Dense`).
    fn stored(&self) -> &Graph {
        match self {
            AdjOp::Direct(g) => g,
            AdjOp::Complement(c) => c,
            AdjOp::Dense(..) => unreachable!("dense operator has no adjacency lists"),
        }
    }

    /// `y = A x` (full gather, O(n + m)).
    pub(crate) fn mul(&self, x: &[f64], y: &mut [f64]) {
        if let AdjOp::Dense(n, a) = self {
            assert!(x.len() == *n && y.len() == *n);
            for (row, out) in a.chunks_exact(*n).zip(y.iter_mut()) {
                *out = dense_dot(row, x);
            }
            return;
        }
        let g = self.stored();
        assert_eq!(x.len(), g.n());
        assert_eq!(y.len(), g.n());
        for (v, out) in y.iter_mut().enumerate() {
            *out = row_sum(g.neighbors(v as u32), x);
        }
        if let AdjOp::Complement(_) = self {
            let s: f64 = x.iter().sum();
            for (yi, &xi) in y.iter_mut().zip(x) {
                *yi = s - xi - *yi;
            }
        }
    }

    /// `y = A x` for `x` zero outside `idx` (scatter, O(n + Σ_{j ∈ idx} deg j)).
    pub(crate) fn mul_sparse(&self, idx: &[u32], x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        self.add_sparse(idx, |j| x[j as usize], 1.0, y);
    }

    /// `y += c A x` for the vector `x` with entries `val(j)` on `idx` and zero elsewhere
    /// (scatter, O(Σ_{j ∈ idx} deg j), plus O(n) through the complement).
    pub(crate) fn add_sparse(&self, idx: &[u32], val: impl Fn(u32) -> f64, c: f64, y: &mut [f64]) {
        if let AdjOp::Dense(n, a) = self {
            // A is symmetric: column j is row j
            for &j in idx {
                let xj = c * val(j);
                let row = &a[j as usize * n..(j as usize + 1) * n];
                y.iter_mut().zip(row).for_each(|(yi, &aij)| *yi += xj * aij);
            }
            return;
        }
        let g = self.stored();
        match self {
            AdjOp::Direct(_) => {
                for &j in idx {
                    let xj = c * val(j);
                    for &w in g.neighbors(j) {
                        y[w as usize] += xj;
                    }
                }
            }
            AdjOp::Complement(_) => {
                // A x = (1ᵀx) 1 - x - Ā x
                let mut s = 0.0;
                for &j in idx {
                    let xj = c * val(j);
                    s += xj;
                    y[j as usize] -= xj;
                    for &w in g.neighbors(j) {
                        y[w as usize] -= xj;
                    }
                }
                y.iter_mut().for_each(|v| *v += s);
            }
            AdjOp::Dense(..) => unreachable!(),
        }
    }

    /// Stored entries a scatter over `idx` walks.
    pub(crate) fn scatter_cost(&self, idx: &[u32]) -> usize {
        if let AdjOp::Dense(n, _) = self {
            return idx.len() * n;
        }
        let g = self.stored();
        idx.iter().map(|&j| g.degree(j)).sum()
    }

    /// Whether a scatter over a support with `cost` stored entries beats the full gather.
    pub(crate) fn prefer_scatter(&self, cost: usize) -> bool {
        if let AdjOp::Dense(n, _) = self {
            // row axpys and row dots run at the same speed: scatter while |supp| < n
            return cost < n * n;
        }
        let g = self.stored();
        cost * SCATTER_FACTOR < 2 * g.m() + g.n()
    }

    /// `y = A x` by the cheaper kernel; `idx` is scratch (left holding `supp x`).
    /// Returns whether the scatter was used.
    pub(crate) fn mul_auto(&self, x: &[f64], y: &mut [f64], idx: &mut Vec<u32>) -> bool {
        idx.clear();
        idx.extend((0..x.len() as u32).filter(|&j| x[j as usize] != 0.0));
        self.mul_on_support(idx, x, y)
    }

    /// `y = A x` by the cheaper kernel for `x` zero outside `idx`. Returns whether the
    /// scatter was used.
    pub(crate) fn mul_on_support(&self, idx: &[u32], x: &[f64], y: &mut [f64]) -> bool {
        if self.prefer_scatter(self.scatter_cost(idx)) {
            self.mul_sparse(idx, x, y);
            true
        } else {
            self.mul(x, y);
            false
        }
    }

    /// Loads `x` (values `vals` on `idx`, zero elsewhere) into `sc` so that
    /// [`AdjOp::entry`] returns `(A x)_i` in O(1); O(Σ_{j ∈ idx} deg j). `sc` must be clear
    /// ([`AdjOp::clear`] undoes this call).
    pub(crate) fn scatter_into(&self, idx: &[u32], vals: &[f64], sc: &mut Scratch) {
        if let AdjOp::Dense(..) = self {
            for (&j, &xj) in idx.iter().zip(vals) {
                sc.x[j as usize] = xj;
            }
            self.add_sparse(idx, |j| sc.x[j as usize], 1.0, &mut sc.acc);
            return;
        }
        let g = self.stored();
        sc.sum = 0.0;
        for (&j, &xj) in idx.iter().zip(vals) {
            sc.x[j as usize] = xj;
            sc.sum += xj;
            for &w in g.neighbors(j) {
                sc.acc[w as usize] += xj;
            }
        }
    }

    /// `(A x)_i` for the `x` loaded by [`AdjOp::scatter_into`].
    #[inline]
    pub(crate) fn entry(&self, sc: &Scratch, i: usize) -> f64 {
        match self {
            AdjOp::Direct(_) | AdjOp::Dense(..) => sc.acc[i],
            AdjOp::Complement(_) => sc.sum - sc.x[i] - sc.acc[i],
        }
    }

    /// Zeroes what [`AdjOp::scatter_into`] wrote for the same `idx`.
    pub(crate) fn clear(&self, idx: &[u32], sc: &mut Scratch) {
        if let AdjOp::Dense(..) = self {
            if !idx.is_empty() {
                idx.iter().for_each(|&j| sc.x[j as usize] = 0.0);
                sc.acc.iter_mut().for_each(|v| *v = 0.0);
            }
            return;
        }
        let g = self.stored();
        for &j in idx {
            sc.x[j as usize] = 0.0;
            for &w in g.neighbors(j) {
                sc.acc[w as usize] = 0.0;
            }
        }
        sc.sum = 0.0;
    }
}

/// Two zeroed length-`n` vectors for [`AdjOp::scatter_into`]: a sparse `x` and its scattered
/// neighbour sums.
pub(crate) struct Scratch {
    x: Vec<f64>,
    acc: Vec<f64>,
    sum: f64,
}

impl Scratch {
    pub(crate) fn new(n: usize) -> Scratch {
        Scratch {
            x: vec![0.0; n],
            acc: vec![0.0; n],
            sum: 0.0,
        }
    }
}

/// Largest `n` given a dense operator by [`AdjOp::new_dense`] (8 MB of matrix at most).
const DENSE_MAX_N: usize = 1024;

/// `Σ_k a_k x_k` with eight independent accumulators (vectorised by the compiler).
#[inline]
fn dense_dot(a: &[f64], x: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let (ac, xc) = (a.chunks_exact(8), x.chunks_exact(8));
    let (ar, xr) = (ac.remainder(), xc.remainder());
    for (ca, cx) in ac.zip(xc) {
        for k in 0..8 {
            acc[k] += ca[k] * cx[k];
        }
    }
    let mut t = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
    for (&ak, &xk) in ar.iter().zip(xr) {
        t += ak * xk;
    }
    t
}

/// `Σ_{w ∈ row} x_w` with four independent accumulators: a single running sum is one
/// dependent `addsd` per entry (4-cycle latency), which made the product latency-bound —
/// the gather ran at ~4 cycles per entry and was ~85% of CLIPPER+'s time on Table I graphs.
#[inline]
fn row_sum(row: &[u32], x: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let chunks = row.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        acc[0] += x[c[0] as usize];
        acc[1] += x[c[1] as usize];
        acc[2] += x[c[2] as usize];
        acc[3] += x[c[3] as usize];
    }
    let mut t = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for &w in rest {
        t += x[w as usize];
    }
    t
}

/// `out = M_d u` given `au = A u`; returns nothing, `s = 1ᵀu` is passed in.
#[inline]
pub(crate) fn md_from_au(d: f64, u: &[f64], au: &[f64], s: f64, out: &mut [f64]) {
    for ((o, &ui), &ai) in out.iter_mut().zip(u).zip(au) {
        *o = (1.0 + d) * (ai + ui) - d * s;
    }
}

/// `(M̄ u)_i = 1ᵀu - (A u)_i - u_i`.
#[inline]
pub(crate) fn mbar_entry(s: f64, ui: f64, aui: f64) -> f64 {
    s - aui - ui
}

/// Whether `{i : w_i > eps}` is a clique, by counting support neighbours (exact, integer
/// arithmetic, O(n + m)). `count` is scratch of length `n`.
pub(crate) fn support_is_clique(g: &Graph, w: &[f64], eps: f64, count: &mut [u32]) -> bool {
    let k = w.iter().filter(|&&x| x > eps).count() as u32;
    for (v, c) in count.iter_mut().enumerate() {
        if w[v] > eps {
            *c = g
                .neighbors(v as u32)
                .iter()
                .filter(|&&j| w[j as usize] > eps)
                .count() as u32;
            if *c + 1 != k {
                return false;
            }
        }
    }
    true
}

/// Rounds weights to a maximal clique: candidates (in decreasing weight, ties by id) are
/// added when adjacent to every vertex already chosen, then the clique is completed with
/// [`extend_to_maximal`] in decreasing weight. If the candidates form a clique they are all
/// kept, so a clean support is returned unchanged (plus any vertex that extends it).
/// Returns the clique and whether the candidate set itself was a clique.
///
/// O(k² log Δ + n + m) for `k` candidates.
///
/// After a time-out (`control` stopped) only the [`ROUND_AFTER_STOP`] heaviest candidates
/// are tried: a run cut short early has almost every vertex in its support, and sorting and
/// testing a million of them would overrun the limit.
pub(crate) fn round_to_clique(
    g: &Graph,
    w: &[f64],
    candidates: &[u32],
    control: &Control,
) -> (Vec<u32>, bool) {
    let heavier = |a: &u32, b: &u32| w[*b as usize].total_cmp(&w[*a as usize]).then(a.cmp(b));
    let mut order: Vec<u32> = candidates.to_vec();
    let mut was_clique = true;
    if control.was_stopped() && order.len() > ROUND_AFTER_STOP {
        order.select_nth_unstable_by(ROUND_AFTER_STOP, heavier);
        order.truncate(ROUND_AFTER_STOP);
        was_clique = false;
    }
    order.sort_by(heavier);
    let mut clique: Vec<u32> = Vec::new();
    for &v in &order {
        if clique.iter().all(|&c| g.has_edge(c, v)) {
            clique.push(v);
        } else {
            was_clique = false;
        }
    }
    if g.n() > 0 {
        extend_to_maximal(g, &mut clique, &|v| w[v as usize]);
    }
    (clique, was_clique)
}

/// Candidates [`round_to_clique`] tries after a time-out.
pub(crate) const ROUND_AFTER_STOP: usize = 4096;

/// Vertices with weight above `eps`.
pub(crate) fn support(w: &[f64], eps: f64) -> Vec<u32> {
    (0..w.len() as u32)
        .filter(|&v| w[v as usize] > eps)
        .collect()
}

/// The k-core bound `degeneracy + 1` (0 for the empty graph), a valid upper bound on ω that
/// the heuristics report.
///
/// After a time-out (or when the decomposition itself runs out of time) the cheaper bound
/// `Δ + 1` is reported instead.
pub(crate) fn kcore_bound(g: &Graph, control: &Control) -> usize {
    if g.n() == 0 {
        return 0;
    }
    let cores = (!control.was_stopped())
        .then(|| crate::cores::core_decomposition_until(g, control))
        .flatten();
    match cores {
        Some(c) => c.degeneracy as usize + 1,
        None => g.max_degree() + 1,
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny, seedable, portable generator. accord-core
/// has no `rand` dependency; perturbations only need reproducible uniform numbers.
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    pub(crate) fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed ^ 0x5851_f42d_4c95_7f2d)
    }

    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub(crate) fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Multiplies every entry by `1 + eps * r_i`, `r_i` uniform in `[-1, 1)` from `seed`: breaks
/// the symmetry of vertex-transitive graphs (keller, hamming), where a uniform start is a
/// stationary point with zero projected gradient. Zero entries stay zero.
pub(crate) fn perturb(x: &mut [f64], eps: f64, seed: u64) {
    if eps == 0.0 {
        return;
    }
    let mut rng = SplitMix64::new(seed);
    for xi in x.iter_mut() {
        *xi *= 1.0 + eps * (2.0 * rng.next_f64() - 1.0);
    }
}

/// Euclidean norm.
#[inline]
pub(crate) fn norm2(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// One run of the multiplicative simplex dynamics of [`simplex_clique`].
pub(crate) struct SimplexRun {
    /// Diagonal regularisation `c` of `B = A + c I`.
    pub c: f64,
    /// Exponent `p` of the update ratio.
    pub p: f64,
    /// Most steps.
    pub max_iter: usize,
    /// Stop when the ℓ1 change of `x` in one step falls below this.
    pub tol: f64,
    /// Relative size of the seeded start perturbation, and its seed.
    pub perturbation: f64,
    pub seed: u64,
    /// Support threshold relative to the barycentre value `1/n`.
    pub eps: f64,
}

/// The clique of the `pelillo` and `ding` solvers: [`simplex_dynamics`], then the entries
/// above `eps / n` rounded greedily in decreasing `x` and completed to a maximal clique.
/// The upper bound reported is the k-core bound; `nodes` counts the steps.
pub(crate) fn simplex_clique(g: &Graph, run: &SimplexRun, control: &Control) -> RawClique {
    let n = g.n();
    if n == 0 {
        return RawClique::default();
    }
    let (x, iters, timed_out) = simplex_dynamics(g, run, control);
    let (vertices, _) = round_to_clique(g, &x, &support(&x, run.eps / n as f64), control);
    RawClique {
        vertices,
        optimal: false,
        upper_bound: kcore_bound(g, control),
        stats: SolveStats {
            nodes: iters,
            timed_out,
        },
    }
}

/// Multiplicative dynamics on the standard simplex for the (regularised) Motzkin–Straus
/// program `max xᵀ(A + c I)x, 1ᵀx = 1, x ≥ 0`: `x_i ← x_i ((B x)_i / xᵀBx)^p`, renormalised to
/// `1ᵀx = 1`, with `B = A + c I` applied as `A x + c x` (O(n + m) per step). `p = 1` is the
/// replicator (Baum–Eagon) update, `p = ½` the square-root update. Starts at the barycentre
/// perturbed by `perturbation` (seeded); stops when `‖Δx‖₁ < tol`, after `max_iter` steps or
/// on the time limit. Returns `x`, the steps taken and whether the time limit stopped it.
fn simplex_dynamics(g: &Graph, run: &SimplexRun, control: &Control) -> (Vec<f64>, u64, bool) {
    let SimplexRun {
        c,
        p,
        max_iter,
        tol,
        perturbation,
        seed,
        ..
    } = *run;
    let n = g.n();
    let mut x = vec![1.0 / n as f64; n];
    perturb(&mut x, perturbation, seed);
    let s: f64 = x.iter().sum();
    x.iter_mut().for_each(|v| *v /= s);
    let mut bx = vec![0.0; n];
    let op = AdjOp::new(g);
    let mut iters = 0u64;
    let mut timed_out = false;
    for _ in 0..max_iter {
        if control.should_stop() {
            timed_out = true;
            break;
        }
        op.mul(&x, &mut bx);
        let mut q = 0.0;
        for i in 0..n {
            bx[i] += c * x[i];
            q += x[i] * bx[i];
        }
        if q <= 0.0 {
            break; // no edge carries weight: every support vertex is isolated
        }
        let mut total = 0.0;
        for i in 0..n {
            let r = bx[i] / q;
            bx[i] = x[i] * if p == 1.0 { r } else { r.powf(p) };
            total += bx[i];
        }
        let mut change = 0.0;
        for i in 0..n {
            let v = bx[i] / total;
            change += (v - x[i]).abs();
            x[i] = v;
        }
        iters += 1;
        if change < tol {
            break;
        }
    }
    (x, iters, timed_out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn md_identity_matches_dense() {
        let g = Graph::from_edges(5, [(0, 1), (1, 2), (0, 2), (2, 3), (3, 4)]).unwrap();
        let n = g.n();
        let u = [0.3, 0.1, 0.5, 0.2, 0.7];
        let d = 2.5;
        let mut au = vec![0.0; n];
        g.adj_mul(&u, &mut au);
        let mut au2 = vec![0.0; n];
        AdjOp::Complement(g.complement()).mul(&u, &mut au2);
        for i in 0..n {
            assert!((au[i] - au2[i]).abs() < 1e-12);
        }
        let s: f64 = u.iter().sum();
        let mut fast = vec![0.0; n];
        md_from_au(d, &u, &au, s, &mut fast);
        for i in 0..n {
            let mut dense = 0.0;
            let mut mbar = 0.0;
            for (j, &uj) in u.iter().enumerate() {
                let m = if i == j || g.has_edge(i as u32, j as u32) {
                    1.0
                } else {
                    0.0
                };
                dense += if m != 0.0 { m } else { -d } * uj;
                mbar += (1.0 - m) * uj;
            }
            assert!((dense - fast[i]).abs() < 1e-12);
            assert!((mbar - mbar_entry(s, u[i], au[i])).abs() < 1e-12);
        }
    }

    #[test]
    fn gather_scatter_and_entry_kernels_agree() {
        // a 0.8-dense graph, so AdjOp::new picks the complement; check both variants
        let n = 23u32;
        let mut rng = SplitMix64::new(9);
        let edges: Vec<(u32, u32)> = (0..n)
            .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
            .filter(|_| rng.next_f64() < 0.8)
            .collect();
        let g = Graph::from_edges(n as usize, edges).unwrap();
        assert!(matches!(AdjOp::new(&g), AdjOp::Complement(_)));
        let mut rng = SplitMix64::new(3);
        let x: Vec<f64> = (0..n)
            .map(|_| {
                let r = rng.next_f64();
                if r < 0.6 {
                    0.0
                } else {
                    r - 0.8
                }
            })
            .collect();
        let mut reference = vec![0.0; n as usize];
        g.adj_mul(&x, &mut reference);
        let mut dense = vec![0.0; (n * n) as usize];
        for v in 0..n {
            for &w in g.neighbors(v) {
                dense[(v * n + w) as usize] = 1.0;
            }
        }
        let ops = [
            AdjOp::Direct(&g),
            AdjOp::Complement(g.complement()),
            AdjOp::Dense(n as usize, dense),
        ];
        for op in ops {
            let mut y = vec![0.0; n as usize];
            op.mul(&x, &mut y);
            let mut z = vec![1.0; n as usize];
            let mut idx = vec![];
            op.mul_sparse(
                &{ (0..n).filter(|&j| x[j as usize] != 0.0).collect::<Vec<_>>() },
                &x,
                &mut z,
            );
            let mut w = vec![0.0; n as usize];
            op.mul_auto(&x, &mut w, &mut idx);
            let vals: Vec<f64> = idx.iter().map(|&j| x[j as usize]).collect();
            let mut sc = Scratch::new(n as usize);
            op.scatter_into(&idx, &vals, &mut sc);
            for i in 0..n as usize {
                for got in [y[i], z[i], w[i], op.entry(&sc, i)] {
                    assert!((got - reference[i]).abs() < 1e-12);
                }
            }
            op.clear(&idx, &mut sc);
            assert!(sc.x.iter().chain(&sc.acc).all(|&v| v == 0.0) && sc.sum == 0.0);
        }
    }

    #[test]
    fn rounding_repairs_a_non_clique() {
        // path 0-1-2: support {0,1,2} is not a clique; rounding keeps the heaviest edge.
        let g = Graph::from_edges(3, [(0, 1), (1, 2)]).unwrap();
        let (c, was) = round_to_clique(&g, &[0.5, 0.9, 0.1], &[0, 1, 2], &Control::unlimited());
        assert!(!was);
        assert_eq!(c, vec![1, 0]);
        let mut count = vec![0; 3];
        assert!(!support_is_clique(&g, &[0.5, 0.9, 0.1], 0.0, &mut count));
        assert!(support_is_clique(&g, &[0.5, 0.9, 0.0], 0.0, &mut count));
    }
}
