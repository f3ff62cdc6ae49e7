"""A first-order solver for the embedding SDP (Krahn et al. 2021, Eq. 10) via its compact dual.

The SDP
-------
Every embedding ``c`` (points ``P_c``, ``Q_c``, ``d_c x n``; ``m = d_c²`` lifted entries) shares
the doubly stochastic ``X``. With the exact split of :mod:`~accord.matching.pmsdp` the program
is::

    maximise   Σ_c w Σ_ij <C_cij, Y_cij>                 C_cij = vec(q_j p_iᵀ)
    subject to X ∈ Birkhoff polytope
               [[X_ij, Y_cijᵀ], [Y_cij, T_cij]] ⪰ 0,      Σ_j Y_cij = r_c   (every i)
               B_c ⪰ Σ_j T_cij  (every i),                 A(B_c) = (I, I)

with ``A(B) = (RᵀR, RRᵀ)`` read in the lift (the two partial traces of ``B``).

The dual, without forming the lift
----------------------------------
Eliminating ``Y``, ``T`` (each small block's dual is fixed by the rest, as in
:func:`~accord.matching.pmsdp.reduced_costs`), ``X`` (a linear assignment problem: its
dual is integral) and ``r``, ``B``, the Lagrange dual is::

    minimise   LAP(c) + Σ_c (tr S_c + tr S'_c)
    over       μ_ci ∈ R^m with Σ_i μ_ci = 0,  Z_ci ⪰ 0 with Σ_i Z_ci ⪯ S_c ⊗ I + I ⊗ S'_c
    where      c_ij = Σ_c ¼ g_cijᵀ Z_ci⁻¹ g_cij,   g_cij = w C_cij + μ_ci,

``LAP(c)`` the best assignment's value: ``n`` vectors and ``n`` matrices per embedding,
where the interior-point solver's lift has ``n²`` blocks of side ``1 + m`` and ``n`` of side
``m``.

The method
----------
Only ``Z_ci``'s compression onto ``span{g_cij : j}`` enters ``c``, and replacing ``Z_ci`` by
that compression keeps the coupling (it only gets smaller), so without loss ``Z_ci =
V_ci M_ci V_ciᵀ`` with ``V_ci = [p_i ⊗ I | μ_ci]`` (``g_cij = V_ci [w q_j; 1]``) and ``M_ci``
of side ``d + 1`` (factored ``N Nᵀ``, so it stays PSD): the dual blocks are low-rank, and
``c_ij = Σ_c ¼ [w q_j; 1]ᵀ M_ci⁻¹ [w q_j; 1]``. The shift ``t`` of ``S_c`` that restores
``Σ_i Z_ci ⪯ S_c ⊗ I + I ⊗ S'_c`` costs ``d λ_max(Σ_i Z_ci - A*(S_c, S'_c))``; it and the
assignment are smoothed (``ε``: soft-max of the eigenvalues, entropy with explicit
potentials ``alpha, beta``), both upper bounds, so every iterate bounds the SDP from above.
L-BFGS minimises the smoothed bound, with ``ε`` shrinking per round. Its gradients are the
primal: the relaxed ``X`` (the transport plan) and ``B_c`` (``d`` times the soft-max
density matrix). One evaluation costs ``O(n d² (n + d²))`` per embedding plus one
eigendecomposition of side ``d²``.

The parametrisation is bilinear in ``μ`` and ``M``; on CMU House it stalls a few percent
above the optimum (``bench-results/joint-lowrank.md``): the certified gap is reported, not
assumed closed.

The certificate
---------------
Both bounds are exact (up to rounding), whatever the iterates:

* **Upper (dual):** ``S_c`` is shifted by ``t I`` until ``S_c ⊗ I + I ⊗ S'_c ⪰ Σ_i Z_ci``,
  and the smoothing is dropped (``LAP`` by the Hungarian method): a dual feasible point.
* **Lower (integral):** the rounded ``X`` with each embedding's best rotation (``Y = x r``,
  ``B = r rᵀ``) is feasible; it closes the gap when the relaxation is tight.
* **Lower (primal):** ``X`` is moved onto the Birkhoff polytope, each ``Y_c`` shifted to have
  equal row sums ``r_c`` and scaled by ``s_c ∈ [0, 1]``, ``T_cij = Y Yᵀ / X_ij``, and ``B_c =
  s² H_c + (P1 ⊗ P2) / tr P1`` with ``H_c`` the multiplier raised to dominate every
  ``Σ_j T_cij`` and ``P1, P2 = I - s² A(H_c)`` (which fixes ``A(B_c) = (I, I)`` exactly; ``s_c``
  is the largest that keeps them PSD): a primal feasible point.

The gap between them bounds how far both are from the SDP's optimum.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.optimize import linear_sum_assignment

__all__ = ["LowRankResult", "solve_embedding_sdp"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class LowRankResult:
    """The relaxed ``X``, each embedding's relaxed ``R`` and the certified bounds."""

    X: FloatArray
    R: list[FloatArray]
    primal: float
    """Objective of a primal feasible point (a lower bound on the SDP's optimum)."""
    dual: float
    """Objective of a dual feasible point (an upper bound)."""
    seconds: float
    iterations: int
    status: str

    @property
    def gap(self) -> float:
        """``dual - primal``: both bounds are within it of the optimum."""
        return self.dual - self.primal


@dataclass
class _Emb:
    d: int
    m: int
    C: FloatArray  # (n, n, m), already times the weight
    nu: FloatArray  # (n, m)
    P: FloatArray  # (d, n): G1's points times the weight, C_ij = kron(p_i, q_j)
    Q: FloatArray  # (d, n)
    N: FloatArray  # (n, d + 1, d + 1): M_i = N_i N_iᵀ
    S1: FloatArray  # (d, d)
    S2: FloatArray

    def frames(self, mu: FloatArray) -> FloatArray:
        """``V_i = [p_i ⊗ I | μ_i]`` (``(n, m, d + 1)``): ``g_ij = V_i [q_j; 1]``."""
        n, d = self.P.shape[1], self.d
        E = np.einsum("bi,ac->ibac", self.P, np.eye(d)).reshape(n, self.m, d)
        out: FloatArray = np.concatenate([E, mu[:, :, None]], axis=2)
        return out

    @property
    def h(self) -> FloatArray:
        """``h_j = [q_j; 1]`` as columns, ``(d + 1, n)``."""
        out: FloatArray = np.vstack([self.Q, np.ones((1, self.Q.shape[1]))])
        return out


def _ptr1(H: FloatArray, d: int) -> FloatArray:
    """``A_1(H)[b, b'] = Σ_a H[a + b d, a + b' d]`` (``RᵀR`` in the lift)."""
    out: FloatArray = np.einsum("iaja->ij", H.reshape(d, d, d, d))
    return out


def _ptr2(H: FloatArray, d: int) -> FloatArray:
    """``A_2(H)[a, a'] = Σ_b H[a + b d, a' + b d]`` (``RRᵀ`` in the lift)."""
    out: FloatArray = np.einsum("kakb->ab", H.reshape(d, d, d, d))
    return out


def _lift(S1: FloatArray, S2: FloatArray) -> FloatArray:
    """``A*(S1, S2) = S1 ⊗ I + I ⊗ S2`` (the adjoint of the two partial traces)."""
    d = S1.shape[0]
    eye = np.eye(d)
    out: FloatArray = np.kron(S1, eye) + np.kron(eye, S2)
    return out


def _lse(a: FloatArray, axis: int) -> FloatArray:
    top = a.max(axis=axis, keepdims=True)
    out: FloatArray = (np.log(np.exp(a - top).sum(axis=axis, keepdims=True)) + top).squeeze(axis)
    return out


def _sinkhorn(
    c: FloatArray, eps: float, beta: FloatArray, tol: float = 1e-9, max_iter: int = 3000
) -> tuple[float, FloatArray, FloatArray]:
    """``max_{X doubly stochastic} <c, X> - ε Σ X log X``: its value, ``X`` and the potential.

    Log-domain Sinkhorn from the column potential ``beta`` (warm start). The value is
    ``ε (Σ alpha + Σ β)`` at the last row update (rows exact, columns within ``tol``).
    """
    a = c / eps
    b = beta / eps
    for it in range(max_iter):
        al = _lse(a - b[None, :], 1)
        E = a - al[:, None]
        b = _lse(E, 0)
        if it % 5 == 4 and np.abs(np.exp(E - b[None, :]).sum(axis=1) - 1.0).max() < tol:
            break
    al = _lse(a - b[None, :], 1)
    X = np.exp(a - al[:, None] - b[None, :])
    value = eps * float(al.sum() + b.sum())
    return value, X, b * eps


def _weights(
    emb: list[tuple[FloatArray, FloatArray]], weight: float
) -> list[tuple[int, FloatArray]]:
    out = []
    for P, Q in emb:
        d, n = P.shape
        C = np.einsum("aj,bi->ijba", Q, P).reshape(n, n, d * d) * weight
        out.append((d, C))
    return out


class _Problem:
    """The smoothed dual (module docs) over a flat parameter vector.

    Every parameter value is dual feasible: the traces pay for ``d λ_max(Σ_i Z_ci - A_c)``
    (the shift of ``S_c``), smoothed as ``d ε log tr exp(·/ε)``, an upper bound on it, and
    the assignment is smoothed by entropy, also an upper bound. So the smoothed value
    bounds the SDP from above throughout; its gradients are the primal ``X`` (the transport
    plan) and ``B_c = d_c D_c`` (``D_c`` the soft-max density matrix).
    """

    def __init__(self, embs: list[_Emb], n: int) -> None:
        self.embs = embs
        self.n = n
        self.eps = 1e-2
        self.alpha = np.zeros(n)
        self.beta = np.zeros(n)
        self.X = np.full((n, n), 1.0 / n)
        self.B: list[FloatArray] = [np.eye(e.m) / e.d for e in embs]

    def pack(self) -> FloatArray:
        parts = [self.alpha, self.beta]
        for e in self.embs:
            parts += [e.nu.ravel(), e.N.ravel(), e.S1.ravel(), e.S2.ravel()]
        return np.concatenate(parts)

    def unpack(self, v: FloatArray) -> None:
        n = self.n
        self.alpha, self.beta = v[:n], v[n : 2 * n]
        at = 2 * n
        for e in self.embs:
            m, d = e.m, e.d
            k = (d + 1) * (d + 1)
            e.nu = v[at : at + n * m].reshape(n, m)
            at += n * m
            e.N = v[at : at + n * k].reshape(n, d + 1, d + 1)
            at += n * k
            e.S1 = v[at : at + d * d].reshape(d, d)
            at += d * d
            e.S2 = v[at : at + d * d].reshape(d, d)
            at += d * d

    def costs(self) -> tuple[FloatArray, list[tuple[FloatArray, FloatArray, FloatArray]]]:
        """``c`` and, per embedding, ``(V, M, W)`` with ``W_ij = M_i⁻¹ h_j``.

        ``Z_i = V_i M_i V_iᵀ``, ``c_ij = Σ_c ¼ h_jᵀ M_ci⁻¹ h_j`` (an upper bound on
        ``¼ gᵀ Z⁺ g`` when ``V_i`` loses rank, so the bound stays valid).
        """
        n = self.n
        c = np.zeros((n, n))
        parts = []
        for e in self.embs:
            mu = e.nu - e.nu.mean(axis=0)
            V = e.frames(mu)
            M = e.N @ e.N.transpose(0, 2, 1)
            h = e.h
            W = np.linalg.solve(M, np.broadcast_to(h, (n, *h.shape)))  # (n, d + 1, n)
            c += np.einsum("aj,iaj->ij", h, W)
            parts.append((V, M, W))
        return 0.25 * c, parts

    def coupling(self, e: _Emb, V: FloatArray, M: FloatArray) -> FloatArray:
        """``D = Σ_i V_i M_i V_iᵀ - (S1 ⊗ I + I ⊗ S2)``."""
        Z = np.einsum("iap,ipq,ibq->ab", V, M, V, optimize=True)
        D = Z - _lift(e.S1, e.S2)
        out: FloatArray = (D + D.T) / 2.0
        return out

    def value_grad(self, v: FloatArray) -> tuple[float, FloatArray]:
        self.unpack(v)
        try:
            c, parts = self.costs()
        except np.linalg.LinAlgError:
            return np.inf, np.zeros_like(v)
        if not np.all(np.isfinite(c)):
            return np.inf, np.zeros_like(v)
        # Σalpha + Σβ + ε Σ exp((c - alpha - β)/ε - 1) >= LAP(c) for every alpha, β (weak duality)
        X = np.exp(np.minimum((c - self.alpha[:, None] - self.beta[None, :]) / self.eps - 1, 600))
        self.X = X
        total = float(self.alpha.sum() + self.beta.sum() + self.eps * X.sum())
        grads = [1.0 - X.sum(axis=1), 1.0 - X.sum(axis=0)]
        for k, (e, (V, M, W)) in enumerate(zip(self.embs, parts)):
            d = e.d
            D = self.coupling(e, V, M)
            w, U = np.linalg.eigh(D)
            top = float(w[-1])
            p = np.exp((w - top) / self.eps)
            lse = top + self.eps * float(np.log(p.sum()))
            p /= p.sum()
            B = d * (U * p) @ U.T  # gradient of d lse wrt D: the primal B
            self.B[k] = B
            total += float(np.trace(e.S1) + np.trace(e.S2)) + d * lse
            BV = B @ V  # (n, m, d + 1)
            dM = np.einsum("iap,iaq->ipq", V, BV) - 0.25 * np.einsum("ipj,ij,iqj->ipq", W, X, W)
            dN = 2.0 * dM @ e.N
            dmu = 2.0 * np.einsum("iap,ip->ia", BV, M[:, :, d])
            dnu = dmu - dmu.mean(axis=0)
            dS1 = np.eye(d) - _ptr1(B, d)
            dS2 = np.eye(d) - _ptr2(B, d)
            grads += [dnu.ravel(), dN.ravel(), dS1.ravel(), dS2.ravel()]
        return float(total), np.concatenate(grads)

    def rebalance(self) -> None:
        """Re-solve ``alpha, β`` exactly for the current ``c`` (Sinkhorn): lowers the value."""
        c, _ = self.costs()
        _, _, beta = _sinkhorn(c, self.eps, self.beta)
        a = c / self.eps - beta[None, :] / self.eps
        top = a.max(axis=1)
        al = self.eps * (np.log(np.exp(a - top[:, None]).sum(axis=1)) + top)
        # X = exp((c - alpha - β)/ε - 1) with rows summing to 1: alpha = ε lse(...) - ε
        self.alpha = al - self.eps
        self.beta = beta

    def dual_bound(self) -> float:
        """A dual feasible point's objective (see the module docs)."""
        c, parts = self.costs()
        ii, jj = linear_sum_assignment(c, maximize=True)
        out = float(c[ii, jj].sum())
        for e, (V, M, _W) in zip(self.embs, parts):
            top = float(np.linalg.eigvalsh(self.coupling(e, V, M))[-1])
            out += float(np.trace(e.S1) + np.trace(e.S2)) + e.d * top
        return out

    def primal_bound(self) -> tuple[float, FloatArray, list[FloatArray]]:
        """A primal feasible point's objective, its ``X`` and relaxed ``R`` (module docs)."""
        X = _birkhoff(self.X)
        _, parts = self.costs()
        total = 0.0
        Rs = []
        for k, (e, (V, _M, W)) in enumerate(zip(self.embs, parts)):
            d, m = e.d, e.m
            # u_ij = ½ Z_i⁺ g_ij = ½ V_i (V_iᵀ V_i)⁻¹ M_i⁻¹ h_j (the range part of the primal)
            G = V.transpose(0, 2, 1) @ V
            G += 1e-12 * np.trace(G, axis1=1, axis2=2)[:, None, None] * np.eye(d + 1)
            u = 0.5 * V @ np.linalg.solve(G, W)  # (n, m, n)
            Y = X[:, :, None] * u.transpose(0, 2, 1)  # (n, n, m)
            rows = Y.sum(axis=1)  # (n, m)
            r = rows.mean(axis=0)
            Y = Y + X[:, :, None] * (r - rows)[:, None, :]
            obj = float(np.sum(e.C * Y))
            Rs.append(r.reshape(d, d, order="F"))
            if obj <= 0:
                continue  # s = 0: Y = 0, B = I / d is feasible
            safe = np.where(X > 0, X, np.inf)[:, :, None]
            Gi = np.einsum("ija,ijb->iab", Y / safe, Y)
            H = (self.B[k] + self.B[k].T) / 2.0
            tau = max(0.0, float(np.linalg.eigvalsh(Gi - H[None])[:, -1].max()))
            H = H + tau * np.eye(m)
            top = max(
                float(np.linalg.eigvalsh(_ptr1(H, d))[-1]),
                float(np.linalg.eigvalsh(_ptr2(H, d))[-1]),
            )
            s = 1.0 if top <= 1.0 else 1.0 / np.sqrt(top)
            total += s * obj
        return total, X, Rs


def _lbfgs(
    fun: Callable[[FloatArray], tuple[float, FloatArray]],
    x: FloatArray,
    iters: int,
    memory: int = 20,
    gtol: float = 1e-9,
) -> tuple[FloatArray, float, int]:
    """L-BFGS with a backtracking (Armijo) line search that steps back from ``inf``.

    The dual's domain is open (the last ``Z_ci`` must stay positive definite): a step
    that leaves it returns ``inf`` and is halved, which scipy's line search does not do.
    """
    f, g = fun(x)
    S: list[FloatArray] = []
    Yv: list[FloatArray] = []
    done = 0
    for done in range(1, iters + 1):  # noqa: B007 (returned)
        q = g.copy()
        alphas = []
        for s_, y_ in zip(reversed(S), reversed(Yv)):
            a_ = float(s_ @ q) / float(y_ @ s_)
            alphas.append(a_)
            q -= a_ * y_
        if S:
            q *= float(S[-1] @ Yv[-1]) / float(Yv[-1] @ Yv[-1])
        else:
            q /= max(1.0, float(np.linalg.norm(g)))
        for (s_, y_), a_ in zip(zip(S, Yv), reversed(alphas)):
            b_ = float(y_ @ q) / float(y_ @ s_)
            q += (a_ - b_) * s_
        direction = -q
        slope = float(g @ direction)
        if slope >= 0:
            S.clear()
            Yv.clear()
            direction = -g / max(1.0, float(np.linalg.norm(g)))
            slope = float(g @ direction)
        step = 1.0
        for _ in range(40):
            xn = x + step * direction
            fn, gn = fun(xn)
            if np.isfinite(fn) and fn <= f + 1e-4 * step * slope:
                break
            step *= 0.5
        else:
            break
        sk, yk = xn - x, gn - g
        if float(sk @ yk) > 1e-12 * float(np.linalg.norm(sk) * np.linalg.norm(yk)):
            S.append(sk)
            Yv.append(yk)
            if len(S) > memory:
                S.pop(0)
                Yv.pop(0)
        x, f, g = xn, fn, gn
        if float(np.abs(g).max()) < gtol:
            break
    return x, f, done


def _integral_value(raw: list[tuple[int, FloatArray]], perm: npt.NDArray[np.int64]) -> float:
    """The SDP objective at a permutation with each embedding's best rotation.

    ``Σ_i <C_{c,i,π(i)}, vec(R)> = tr(Rᵀ M)`` with ``M = Σ_i q_π(i) p_iᵀ`` (read off ``C``):
    its maximum over orthogonal ``R`` is the nuclear norm of ``M``.
    """
    n = len(perm)
    total = 0.0
    for d, C in raw:
        Mv = C[np.arange(n), perm].sum(axis=0)  # (m,): vec(M), column-major
        total += float(np.linalg.svd(Mv.reshape(d, d, order="F"), compute_uv=False).sum())
    return total


def _birkhoff(X: FloatArray) -> FloatArray:
    """``X`` moved onto the doubly stochastic matrices (affine correction, then mixing)."""
    n = X.shape[0]
    a = 1.0 - X.sum(axis=1)
    b = 1.0 - X.sum(axis=0)
    Y = X + a[:, None] / n + b[None, :] / n - a.sum() / n**2
    low = float(Y.min())
    if low < 0:
        theta = -low / (1.0 / n - low)
        Y = (1.0 - theta) * Y + theta / n
    out: FloatArray = np.clip(Y, 0.0, None)
    return out


def _start(
    emb: list[tuple[FloatArray, FloatArray]],
    raw: list[tuple[int, FloatArray]],
    weight: float,
    seed: int,
) -> tuple[list[_Emb], float]:
    """The starting point, in units scaled by ``a`` (returned) so that ``Z_ci ≈ I``."""
    n = emb[0][0].shape[1]
    embs = []
    rng = np.random.default_rng(seed)  # μ starts off zero: there its gradient vanishes
    # the dual is homogeneous in C: scale it so that the starting Z is the identity
    cn = max(float(np.sqrt(np.mean(np.sum(C * C, axis=2)))) / (2.0 * np.sqrt(d)) for d, C in raw)
    a = 1.0 / max(cn, 1e-300)
    for (d, C), (P, Q) in zip(raw, emb):
        C = C * a
        m = d * d
        Pw = P * (weight * a)
        # Z_i = (p_i p_iᵀ) ⊗ z I, so Σ_i Z_i = (P Pᵀ) ⊗ z I = S1 ⊗ I with S1 = z P Pᵀ; z
        # balances the assignment's ¼ n (‖q‖² + 1) / z against the trace z ‖P‖²
        z = float(np.sqrt(n * (np.mean(np.sum(Q * Q, axis=0)) + 1.0) / (4.0 * np.sum(Pw * Pw))))
        embs.append(
            _Emb(
                d=d,
                m=m,
                C=C,
                nu=rng.normal(0.0, 0.1, (n, m)),
                P=Pw,
                Q=np.asarray(Q, dtype=np.float64),
                N=np.tile(np.sqrt(z) * np.eye(d + 1), (n, 1, 1)),
                S1=z * Pw @ Pw.T,
                S2=np.zeros((d, d)),
            )
        )
    return embs, a


def solve_embedding_sdp(
    emb: list[tuple[FloatArray, FloatArray]],
    weight: float,
    *,
    tol: float = 1e-4,
    max_outer: int = 12,
    inner: int = 400,
    eps0: float = 0.05,
    shrink: float = 0.5,
    eps_min: float = 1e-4,
    max_seconds: float = 60.0,
    seed: int = 0,
    verbose: bool = False,
) -> LowRankResult:
    """Solve the embedding SDP (module docs) to a certified relative gap of ``tol``.

    ``emb`` holds the ``(P_c, Q_c)`` pairs (``d_c x n``), ``weight`` the objective's scale.
    Each of at most ``max_outer`` rounds runs ``inner`` L-BFGS steps at a smoothing ``ε``
    (in units where the starting ``Z_ci`` is the identity; from ``eps0``, times ``shrink``
    per round, down to ``eps_min``), then evaluates both bounds; it stops at the gap, the
    rounds or ``max_seconds`` (``status`` ``"solved"`` only at the gap).
    """
    t0 = time.perf_counter()
    n = emb[0][0].shape[1]
    raw = _weights(emb, weight)
    embs, a = _start(emb, raw, weight, seed)
    prob = _Problem(embs, n)
    prob.eps = eps0
    v = prob.pack()
    status = "max_iterations"
    primal = -np.inf
    dual = np.inf
    best_X, best_R = prob.X, [np.eye(e.d) for e in embs]
    its = 0
    for outer in range(max_outer):
        prob.unpack(v)
        prob.rebalance()
        v = prob.pack()
        v, fval, nit = _lbfgs(prob.value_grad, v, inner)
        its += nit
        prob.value_grad(v)
        dual = min(dual, prob.dual_bound() / a)
        p, X, Rs = prob.primal_bound()
        if p / a > primal:
            primal, best_X, best_R = p / a, X, Rs
        # the rounded matching with each embedding's best rotation is feasible too (Y = x r,
        # B = r rᵀ): it closes the gap when the relaxation is tight
        q = _integral_value(raw, linear_sum_assignment(prob.X, maximize=True)[1])
        if q > primal:
            primal = q
        gap = dual - primal
        if verbose:
            print(
                f"outer {outer}: f {fval / a:.6f} primal {primal:.6f} dual {dual:.6f} "
                f"gap {gap:.2e} eps {prob.eps:.1e} it {nit} {time.perf_counter() - t0:.2f}s"
            )
        if gap <= tol * max(1.0, abs(dual)):
            status = "solved"
            break
        if time.perf_counter() - t0 > max_seconds:
            break
        prob.eps = max(prob.eps * shrink, eps_min)
    return LowRankResult(
        X=best_X,
        R=best_R,
        primal=float(primal),
        dual=float(dual),
        seconds=time.perf_counter() - t0,
        iterations=its,
        status=status,
    )
