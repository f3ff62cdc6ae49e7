"""The point-registration SDP of Maron et al. (2016) as Krahn et al. (2021) use it.

Eq. 10 of Krahn, Bernard & Golyanik, "Convex Joint Graph Matching and Clustering via
Semidefinite Relaxations", 3DV 2021.

One embedding pair: G1 points ``P`` (``d x n``) and G2 points ``Q`` (``d x n``), a
permutation ``X`` (``X[i, j] = 1`` when node ``i`` of G1 goes to node ``j`` of G2) and an
orthogonal ``R``: minimise ``Σ_i ‖R p_i - Σ_j X_ij q_j‖²``. For a permutation the squared
norms are constant, so this maximises ``Σ_ij X_ij q_jᵀ R p_i``, bilinear in ``X`` and
``r = vec(R)`` (column-major). Maron et al. lift, per point ``i`` of G1, the products
``Y_i = x_i rᵀ`` (``n x d²``) and ``B = r rᵀ`` into one PSD block::

    [[1,   x_iᵀ,       rᵀ ],
     [x_i, Diag(x_i),  Y_i],      ⪰ 0,   1ᵀ Y_i = rᵀ,   B encodes RᵀR = RRᵀ = I.
     [r,   Y_iᵀ,       B  ]]

with ``x_i`` row ``i`` of a doubly stochastic ``X``: ``n`` blocks of side ``1 + n + d²``.

**Exact split of each block.** With ``1ᵀx_i = 1`` the Schur complement of the
``Diag(x_i)`` block shows the block is PSD exactly when ``r = Σ_j Y_ij`` and
``B ⪰ Σ_j Y_ijᵀ Y_ij / X_ij`` (rows with ``X_ij = 0`` forced to zero). The matrix-fractional
inequality is, again exactly, ``[[X_ij, Y_ijᵀ], [Y_ij, T_ij]] ⪰ 0`` and ``B ⪰ Σ_j T_ij``.
So each big block becomes ``n`` blocks of side ``1 + d²`` and one of side ``d²``: for CMU
House (``n = 30``, ``d = 2``) a solver's dense cone blocks shrink from
``30 · 630²`` to ``900 · 15² + 30 · 10²`` scalars per embedding, with the same optimum
(checked against the unsplit block in ``tests/test_joint.py``); it pays for large ``n``
only (:func:`split_pays`). ``[[1, rᵀ], [r, B]] ⪰ 0``
follows (Cauchy-Schwarz) and is not added.

``band`` keeps only the entries of ``R`` with ``|row - col| <= band`` (the published code's
``Rtol``; not in the paper's equations): the lift then has ``(#kept)²`` entries.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ._conic import ConicProgram, ConicSolution

__all__ = [
    "Registration",
    "add_registration",
    "kept_entries",
    "polar",
    "reduced_costs",
    "split_pays",
]


@dataclass(frozen=True, eq=False)
class Registration:
    """Where one embedding's variables live in the program."""

    r: npt.NDArray[np.int64]
    """Indices of the kept entries of ``vec(R)``."""
    kept: npt.NDArray[np.int64]
    """Positions (column-major) in ``vec(R)`` of those entries."""
    d: int
    C: npt.NDArray[np.float64]
    """``(n, n, m)`` objective coefficients of ``Y_ij`` (maximised, before ``weight``)."""
    weight: float
    sum_rows: npt.NDArray[np.int64] | None = None
    """``(n, m)`` ids of the equations ``Σ_j Y_ij = r`` (split form only)."""
    big: npt.NDArray[np.int64] | None = None
    """The ``n`` blocks ``B - Σ_j T_ij ⪰ 0`` (split form only)."""


def kept_entries(d: int, band: int | None) -> npt.NDArray[np.int64]:
    """Column-major positions ``a + b d`` of the entries ``R[a, b]`` that stay free."""
    a, b = np.meshgrid(np.arange(d), np.arange(d), indexing="ij")
    keep = np.ones((d, d), bool) if band is None else np.abs(a - b) <= band
    return np.flatnonzero(keep.reshape(-1, order="F")).astype(np.int64)


def _tril(m: int) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    p, q = np.tril_indices(m)
    return p.astype(np.int64), q.astype(np.int64)


def add_registration(
    prog: ConicProgram,
    xv: npt.NDArray[np.int64],
    P: npt.NDArray[np.float64],
    Q: npt.NDArray[np.float64],
    weight: float,
    band: int | None = None,
    split: bool | None = None,
) -> Registration:
    """Add one embedding's lifted registration term (maximised with ``weight``).

    ``xv`` is the ``n x n`` array of the indices of ``X`` (rows: G1, columns: G2), already
    constrained to be doubly stochastic by the caller; ``-1`` marks a pair left out of the
    support (``X_ij = 0``, no lifted variables: see :func:`reduced_costs`). ``split``
    chooses the split blocks (default: whichever gives the solver fewer dense cone
    entries, :func:`split_pays`); a restricted support always uses them.
    """
    n = xv.shape[0]
    d = P.shape[0]
    kept = kept_entries(d, band)
    m = len(kept)
    lp, lq = _tril(m)
    t = len(lp)
    ii, jj = np.nonzero(xv >= 0)  # the supported pairs, row-major
    full = len(ii) == n * n
    r = prog.variables(m)
    Bv = prog.variables(t)  # lower triangle of B, in (lp, lq) order
    Y = prog.variables(len(ii) * m).reshape(len(ii), m)
    if split is None or not full:
        split = split_pays(n, m) or not full
    sum_rows = big = None
    if split:
        big = _split_blocks(prog, xv[ii, jj], ii, Y, Bv, n, m, lp, lq)
    else:
        # Maron's block per point i: [[1, x_iᵀ, rᵀ], [x_i, Diag(x_i), Y_i], [r, Y_iᵀ, B]]
        Yf = Y.reshape(n, n, m)
        blk = prog.psd(np.full(n, 1 + n + m))
        j = np.arange(n)
        prog.psd_const(blk, 0, 0, 1.0)
        prog.psd_entry(blk[:, None], 1 + j, 0, xv)
        prog.psd_entry(blk[:, None], 1 + j, 1 + j, xv)
        for a in range(m):
            prog.psd_entry(blk, 1 + n + a, 0, r[a])
            prog.psd_entry(blk[:, None], 1 + n + a, 1 + j, Yf[:, :, a])
        for e in range(t):
            prog.psd_entry(blk, 1 + n + lp[e], 1 + n + lq[e], Bv[e])

    # Σ_j Y_ij = r, i.e. 1ᵀ Y_i = rᵀ
    rows = _sum_rows(prog, Y, ii, r, n, m)
    if split:
        sum_rows = rows
    _orthogonality(prog, Bv, kept, d, lp, lq)

    # maximise Σ_ij ⟨vec(q_j p_iᵀ), Y_ij⟩ (restricted to the kept entries)
    C = np.einsum("aj,bi->ijba", Q, P).reshape(n, n, d * d)[:, :, kept]  # at a + b d
    prog.minimise(Y.ravel(), -weight * C[ii, jj].ravel())
    return Registration(r=r, kept=kept, d=d, C=C, weight=weight, sum_rows=sum_rows, big=big)


def split_pays(n: int, m: int) -> bool:
    """Whether the split blocks are the faster form for ``n`` nodes and ``m`` lifted entries.

    Counting dense cone entries favours the split at every size, but the ``T_ij`` that tie
    each point's ``n`` small blocks to its ``B`` block cost fill-in. Measured with Clarabel
    (the formulation choices of ``bench-results/joint.md``): at ``m = 4`` the unsplit form is
    faster for 11 nodes and the split one for 30. The rule splits past ``n > 4 (1 + m)``.
    """
    return n > 4 * (1 + m)


def _split_blocks(
    prog: ConicProgram,
    x: npt.NDArray[np.int64],
    ii: npt.NDArray[np.int64],
    Y: npt.NDArray[np.int64],
    Bv: npt.NDArray[np.int64],
    n: int,
    m: int,
    lp: npt.NDArray[np.int64],
    lq: npt.NDArray[np.int64],
) -> npt.NDArray[np.int64]:
    t = len(lp)
    T = prog.variables(len(ii) * t).reshape(len(ii), t)
    # [[X_ij, Y_ijᵀ], [Y_ij, T_ij]] ⪰ 0, one block per supported pair (i, j)
    small = prog.psd(np.full(len(ii), m + 1))
    prog.psd_entry(small, 0, 0, x)
    for a in range(m):
        prog.psd_entry(small, a + 1, 0, Y[:, a])
    for e in range(t):
        prog.psd_entry(small, lp[e] + 1, lq[e] + 1, T[:, e])

    # B - Σ_j T_ij ⪰ 0, one block per point i of G1
    big = prog.psd(np.full(n, m))
    for e in range(t):
        prog.psd_entry(big, lp[e], lq[e], Bv[e])
        prog.psd_entry(big[ii], lp[e], lq[e], T[:, e], -1.0)
    return big


def _sum_rows(
    prog: ConicProgram,
    Y: npt.NDArray[np.int64],
    ii: npt.NDArray[np.int64],
    r: npt.NDArray[np.int64],
    n: int,
    m: int,
) -> npt.NDArray[np.int64]:
    rows = np.arange(n * m).reshape(n, m)
    ids = prog.equal(
        n * m,
        np.concatenate([rows[ii].ravel(), rows.ravel()]),
        np.concatenate([Y.ravel(), np.tile(r, n)]),
        np.concatenate([np.ones(Y.size), -np.ones(n * m)]),
        0.0,
    )
    return ids.reshape(n, m)


def reduced_costs(
    prog: ConicProgram,
    sol: ConicSolution,
    regs: list[Registration],
    base: npt.NDArray[np.float64],
) -> npt.NDArray[np.float64]:
    """Reduced cost ``rho_ij`` of every pair for a solution on a restricted support.

    Adding a left-out pair ``(i, j)`` (its ``X_ij``, ``Y_ij``, ``T_ij`` at zero, its small
    blocks and ``X_ij >= 0``) keeps the dual feasible exactly when PSD duals of its small
    blocks exist: their ``Y``/``T`` parts are fixed by the kept duals (``(μ_i - w C_ij) / 2``
    with ``μ_i`` the dual of ``Σ_j Y_ij = r`` and, by the Schur complement, the dual
    ``Z_i`` of ``B - Σ_j T_ij ⪰ 0``), and their corners must add up to at most
    ``base[i, j]`` (what the kept rows price ``X_ij`` at: the row and column sums' duals).
    So ``rho_ij = base_ij - Σ_c ¼ gᵀ Z_{c,i}⁺ g ≥ 0`` for every left-out pair certifies that
    the restricted optimum is the optimum of the full program. Split form only.
    """
    rho = np.array(base, dtype=np.float64, copy=True)
    assert sol.cone_duals is not None
    z = sol.cone_duals
    for reg in regs:
        assert reg.sum_rows is not None and reg.big is not None
        mu = z[reg.sum_rows]  # (n, m)
        Z = prog.psd_duals(sol, reg.big)  # (n, m, m)
        w, U = np.linalg.eigh(Z)
        scale = max(float(np.abs(w).max()), 1e-300)
        inv = np.where(w > 1e-12 * scale, 1.0 / np.maximum(w, 1e-300), 0.0)
        g = (mu[:, None, :] - reg.weight * reg.C) / 2.0  # (n, n, m)
        proj = np.einsum("ijm,imk->ijk", g, U)  # coordinates in Z_i's eigenbasis
        rho -= np.einsum("ijk,ik->ij", proj**2, inv)
        # a component of g outside the range of Z_i cannot be matched by any PSD block
        outside = np.einsum("ijk,ik->ij", proj**2, (inv == 0).astype(float))
        rho[outside > 1e-12] = -np.inf
    return rho


def _orthogonality(
    prog: ConicProgram,
    Bv: npt.NDArray[np.int64],
    kept: npt.NDArray[np.int64],
    d: int,
    lp: npt.NDArray[np.int64],
    lq: npt.NDArray[np.int64],
) -> None:
    """RᵀR = I and RRᵀ = I in the lift: Σ_a B[a+bd, a+b'd] = δ, Σ_b B[a+bd, a'+bd] = δ."""
    t = len(lp)
    where = {int(k): i for i, k in enumerate(kept)}
    tri = {(int(lp[e]), int(lq[e])): e for e in range(t)}

    def b_entry(u: int, v: int) -> int | None:
        if u not in where or v not in where:
            return None
        iu, iv = where[u], where[v]
        return int(Bv[tri[(max(iu, iv), min(iu, iv))]])

    rows_o: list[int] = []
    vars_o: list[int] = []
    rhs_o: list[float] = []
    for first in (True, False):
        for s1 in range(d):
            for s2 in range(s1, d):
                terms = []
                for a in range(d):
                    if first:  # (RᵀR)[s1, s2] = Σ_a R[a, s1] R[a, s2]
                        e = b_entry(a + s1 * d, a + s2 * d)
                    else:  # (RRᵀ)[s1, s2] = Σ_b R[s1, b] R[s2, b]
                        e = b_entry(s1 + a * d, s2 + a * d)
                    if e is not None:
                        terms.append(e)
                if not terms:
                    continue
                row = len(rhs_o)
                rows_o.extend([row] * len(terms))
                vars_o.extend(terms)
                rhs_o.append(1.0 if s1 == s2 else 0.0)
    prog.equal(len(rhs_o), rows_o, vars_o, 1.0, rhs_o)


def polar(M: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """The orthogonal matrix nearest ``M`` (``U Vᵀ`` of its SVD)."""
    U, _, Vt = np.linalg.svd(M)
    out: npt.NDArray[np.float64] = U @ Vt
    return out
