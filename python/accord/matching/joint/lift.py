"""Stage 4 with an interior-point solver: the SDP assembled as a conic program and solved.

The matching part (the doubly stochastic ``X`` and the registration blocks of
:mod:`~accord.matching.pmsdp`, or Schellewald's lift), the paper's coupling block, and the
column generation over the support of ``X``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ...errors import SolverSettingError
from .._conic import ConicProgram, ConicSolution
from ..affinity import Affinity
from ..pmsdp import Registration, add_registration, reduced_costs
from ..schellewald import gangster_free
from ..solve import solve
from .embedding import Embedding
from .settings import _Settings

__all__: list[str] = []


@dataclass(frozen=True, eq=False)
class _Matching:
    """The matching part of a program: ``X`` (``-1`` off the support) and its rows."""

    xv: npt.NDArray[np.int64]
    regs: list[Registration]
    row_sums: npt.NDArray[np.int64]
    col_sums: npt.NDArray[np.int64]
    lift: tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.int64]] | None = None
    """Schellewald's lift: ``(p, q, var)``, ``Z[p, q]`` (``p > q``) at ``x[var]``."""

    def lifted(self, x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """``Y = [[1, xᵀ], [x, Z]]`` of Schellewald's lift (``x = vec(X)``, column-major)."""
        assert self.lift is not None
        p, q, z = self.lift
        xf = self.relaxed(x).reshape(-1, order="F")
        Y = np.zeros((len(xf) + 1, len(xf) + 1))
        Y[0, 0] = 1.0
        Y[0, 1:] = Y[1:, 0] = xf
        Y[1 + np.arange(len(xf)), 1 + np.arange(len(xf))] = xf
        Y[1 + p, 1 + q] = Y[1 + q, 1 + p] = x[z]
        return Y

    @property
    def pairs(self) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
        ii, jj = np.nonzero(self.xv >= 0)
        return ii.astype(np.int64), jj.astype(np.int64)

    def rotations(self, x: npt.NDArray[np.float64]) -> list[npt.NDArray[np.float64]]:
        """The relaxed ``R`` of every embedding (entries off the band at zero)."""
        out = []
        for reg in self.regs:
            r = np.zeros(reg.d * reg.d)
            r[reg.kept] = x[reg.r]
            out.append(r.reshape(reg.d, reg.d, order="F"))
        return out

    def relaxed(self, x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        out: npt.NDArray[np.float64] = np.where(self.xv >= 0, x[np.maximum(self.xv, 0)], 0.0)
        return out


def _build_matching(
    prog: ConicProgram,
    n: int,
    emb: Embedding,
    band: int | None,
    split: bool | None,
    support: npt.NDArray[np.bool_] | None = None,
) -> _Matching:
    xv, row_sums, col_sums = _doubly_stochastic(prog, n, support)
    scale = sum(float(np.linalg.norm(P) * np.linalg.norm(Q)) for P, Q in emb) or 1.0
    regs = [add_registration(prog, xv, P, Q, 1.0 / scale, band, split) for P, Q in emb]
    return _Matching(xv, regs, row_sums, col_sums)


def _doubly_stochastic(
    prog: ConicProgram, n: int, support: npt.NDArray[np.bool_] | None
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """``X ≥ 0`` with unit row and column sums on ``support``: its indices and sum rows."""
    xv = np.full((n, n), -1, dtype=np.int64)
    keep = np.ones((n, n), bool) if support is None else support
    ii, jj = np.nonzero(keep)
    xv[ii, jj] = prog.variables(len(ii))
    x = xv[ii, jj]
    row_sums = prog.equal(n, ii, x, 1.0, 1.0)  # rows sum to 1
    col_sums = prog.equal(n, jj, x, 1.0, 1.0)  # columns sum to 1
    prog.less(len(ii), np.arange(len(ii)), x, -1.0, 0.0)  # X >= 0
    return xv, row_sums, col_sums


def _build_lifted(prog: ConicProgram, n: int, K: Affinity) -> _Matching:
    """Schellewald & Schnörr's lift of ``x = vec(X)`` (see :mod:`~accord.matching.schellewald`).

    ``[[1, xᵀ], [x, Z]] ⪰ 0`` with ``diag(Z) = x``, the gangster zeros and ``X`` doubly
    stochastic; maximises ``<K, Z> / (n λ_max(K))``, at most 1 on permutations
    (``xᵀKx ≤ ‖x‖² λ_max`` with ``‖x‖² = n``) like the cuts' normalised terms.
    """
    xv, row_sums, col_sums = _doubly_stochastic(prog, n, None)
    xf = xv.reshape(-1, order="F")  # x_p at p = j n + i, K's order
    N = n * n
    p, q = gangster_free(n)
    z = prog.variables(len(p))
    blk = prog.psd([N + 1])[0]
    idx = 1 + np.arange(N)
    prog.psd_const(blk, 0, 0, 1.0)
    prog.psd_entry(blk, idx, 0, xf)
    prog.psd_entry(blk, idx, idx, xf)  # diag(Z) = x
    prog.psd_entry(blk, 1 + p, 1 + q, z)
    Kd = K.to_dense()
    lam = float(np.linalg.eigvalsh((Kd + Kd.T) / 2.0)[-1])
    scale = n * lam if lam > 0 else 1.0
    prog.minimise(xf, -np.diag(Kd) / scale)
    prog.minimise(z, -(Kd[p, q] + Kd[q, p]) / scale)
    return _Matching(xv, [], row_sums, col_sums, lift=(p, q, z))


def _initial_support(K: Affinity, n: int, per_node: int) -> npt.NDArray[np.bool_]:
    """The ``per_node`` best partners of every node by spectral matching, plus its assignment.

    Scores are the leading eigenvector of ``K`` (SM, Leordeanu & Hebert 2005, through
    :func:`~accord.matching.solve`); its assignment keeps the support's doubly stochastic
    polytope non-empty.
    """
    sm = solve(K, n, n, method="sm")
    S = np.asarray(sm.X)
    keep = np.zeros((n, n), bool)
    t = min(per_node, n)
    rows = np.argsort(-S, axis=1)[:, :t]
    keep[np.arange(n)[:, None], rows] = True
    cols = np.argsort(-S, axis=0)[:t, :]
    keep[cols, np.arange(n)[None, :]] = True
    keep[np.arange(n), sm.assignment] = True
    return keep


def _solve(prog: ConicProgram, s: _Settings) -> ConicSolution:
    sol = prog.solve(s.solver, eps=s.eps, verbose=s.verbose)
    if not np.all(np.isfinite(sol.x)):
        raise SolverSettingError(f"{s.solver} returned no solution (status {sol.status})")
    return sol


_CERTIFY_TOL = 1e-7
"""Reduced costs above ``-_CERTIFY_TOL`` (objective normalised to [0, 1]) count as >= 0."""


@dataclass(frozen=True, eq=False)
class _Run:
    prog: ConicProgram
    sol: ConicSolution
    mat: _Matching
    extra: Any
    seconds: float
    rounds: int


def _column_generation(
    build: Callable[[ConicProgram, npt.NDArray[np.bool_] | None], tuple[_Matching, Any]],
    Kp: Affinity,
    n: int,
    s: _Settings,
) -> _Run:
    """Solve the SDP on a small support of ``X`` and grow it until its optimum is certified.

    The support starts from :func:`_initial_support`; after each solve the reduced cost of
    every left-out pair (:func:`~accord.matching.pmsdp.reduced_costs`) is checked, the
    pairs with a negative one join the support, and the SDP is solved again. When none is
    left, the dual of the restricted program is feasible for the full one, so both have the
    same optimum: the result is the full relaxation's, at the cost of the support's.
    Solvers reached through cvxpy return no PSD duals; they solve the full program.
    """
    direct = s.solver in ("clarabel", "scs")  # the solvers that return PSD duals
    support = None
    if s.support is not None and s.support < n and direct:
        support = _initial_support(Kp, n, s.support)
    seconds = 0.0
    rounds = 0
    while True:
        prog = ConicProgram()
        mat, extra = build(prog, support)
        sol = _solve(prog, s)
        seconds += sol.seconds
        rounds += 1
        if support is None or bool(support.all()):
            break
        if sol.cone_duals is None:  # no certificate possible: solve the full program
            support = None
            continue
        z = sol.cone_duals
        base = z[mat.row_sums][:, None] + z[mat.col_sums][None, :]
        rho = reduced_costs(prog, sol, mat.regs, base)
        grow = ~support & (rho < -_CERTIFY_TOL)
        if not grow.any():
            break
        support = support | grow
    return _Run(prog, sol, mat, extra, seconds, rounds)


def _paper_coupling(
    prog: ConicProgram, xv: npt.NDArray[np.int64], y: npt.NDArray[np.int64], n: int
) -> npt.NDArray[np.int64]:
    """Eqs. 12-14: ``[[1, zᵀ], [z, L̄]] ⪰ 0``, ``z = (1 + y)/2 = diag(L̄)``, ``X_ij ≤ L̄[i, n+j]``."""
    m = 2 * n
    p, q = np.tril_indices(m, -1)
    lv = prog.variables(len(p))
    L = np.full((m, m), -1, dtype=np.int64)
    L[p, q] = lv
    L[q, p] = lv
    blk = prog.psd([m + 1])[0]
    idx = np.arange(m)
    prog.psd_const(blk, 0, 0, 1.0)
    # z_u = (1 + y_u) / 2 in the border and on the diagonal (the tie diag(L̄) = z)
    for col in (0, idx + 1):
        prog.psd_const(blk, idx + 1, col, 0.5)
        prog.psd_entry(blk, idx + 1, col, y, 0.5)
    prog.psd_entry(blk, p + 1, q + 1, lv)
    ii, jj = np.nonzero(xv >= 0)
    rows = np.arange(len(ii))
    return prog.less(
        len(ii),
        np.concatenate([rows, rows]),
        np.concatenate([xv[ii, jj], L[n + jj, ii]]),
        np.concatenate([np.ones(len(ii)), -np.ones(len(ii))]),
        0.0,
    )
