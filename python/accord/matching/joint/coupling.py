"""Stage 4, the clustering part: the two cuts, the coupling to the matching, the cross block.

See the package docs ("The coupling") for the variants and for ``decompose``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._conic import ConicProgram
from ..maxcut import add_gram, cut_objective, gram, gram_factor
from .lift import _paper_coupling
from .settings import _Settings

__all__: list[str] = []


@dataclass(frozen=True, eq=False)
class _Cuts:
    """Both graphs' cut weights (padded to ``n``) and their normalisation."""

    s: _Settings
    w1: npt.NDArray[np.float64]
    w2: npt.NDArray[np.float64]
    n: int

    @property
    def norms(self) -> tuple[float, float]:
        return max(self.w1.sum() / 2.0, 1e-300), max(self.w2.sum() / 2.0, 1e-300)

    def add(
        self, prog: ConicProgram, xv: npt.NDArray[np.int64], xfix: npt.NDArray[np.float64] | None
    ) -> tuple[float, npt.NDArray[np.int64], list[npt.NDArray[np.int64]]]:
        """Both cuts and the coupling on ``X``'s variables ``xv``, or on a fixed ``xfix``.

        Returns the objective's constant, the coupling rows and the Gram index arrays
        (one over both graphs for ``"joint"``, one per graph for ``"paper"``).
        """
        n, w = self.n, self.s.cluster_weight
        norm1, norm2 = self.norms
        if self.s.coupling == "joint":
            _, G = add_gram(prog, 2 * n)
            const = cut_objective(prog, G[:n, :n], self.w1, w / norm1)
            const += cut_objective(prog, G[n:, n:], self.w2, w / norm2)
            ii, jj = np.nonzero(xv >= 0)
            rows = np.arange(len(ii))
            # X_ij - G[i, n + j] / 2 <= 1/2 (a left-out pair has X_ij = 0: always true)
            if xfix is not None:
                crows = prog.less(len(ii), rows, G[ii, n + jj], -0.5, 0.5 - xfix[ii, jj])
                return const, crows, [G]
            crows = prog.less(
                len(ii),
                np.concatenate([rows, rows]),
                np.concatenate([xv[ii, jj], G[ii, n + jj]]),
                np.concatenate([np.ones(len(ii)), -0.5 * np.ones(len(ii))]),
                0.5,
            )
            return const, crows, [G]
        y1, G1 = add_gram(prog, n)
        y2, G2 = add_gram(prog, n)
        const = cut_objective(prog, G1, self.w1, w / norm1)
        const += cut_objective(prog, G2, self.w2, w / norm2)
        crows = _paper_coupling(prog, xv, np.concatenate([y1, y2]), n)
        return const, crows, [G1, G2]

    def separate(self) -> tuple[float, float, list[npt.NDArray[np.float64]]]:
        """The two cuts as their own SDPs: their value, seconds and Gram matrices."""
        value = seconds = 0.0
        out = []
        w = self.s.cluster_weight
        for W_, norm in zip((self.w1, self.w2), self.norms):
            sub = ConicProgram()
            _, Gs = add_gram(sub, self.n)
            value += cut_objective(sub, Gs, W_, w / norm)
            ssol = sub.solve(_cut_solver(self.s.solver, self.n), verbose=self.s.verbose)
            seconds += ssol.seconds
            value -= ssol.objective
            out.append(gram(ssol.x, Gs))
        return value, seconds, out


def _cut_solver(solver: str, n: int) -> str:
    """The solver of a MAX-CUT SDP alone.

    SCS is 100x faster than Clarabel on MAX-CUT at n = 100, but less accurate; Clarabel
    takes 0.2 s at n = 30. The first-order matching solver (``"lowrank"``) leaves the cuts
    (one block each) to Clarabel.
    """
    if solver == "lowrank":
        solver = "clarabel"
    return "scs" if solver == "clarabel" and n > 50 else solver


def _cross_block(
    G1: npt.NDArray[np.float64],
    G2: npt.NDArray[np.float64],
    X: npt.NDArray[np.float64],
    tol: float,
    solver: str,
) -> tuple[npt.NDArray[np.float64], float] | None:
    """A cross block ``C`` that couples two cut Gram matrices to a relaxed matching, if any.

    Wanted: ``[[G1, C], [Cᵀ, G2]] ⪰ 0`` and ``X_ij ≤ (1 + C_ij) / 2`` for every pair.
    With ``G1 ⪰ V1 V1ᵀ`` and ``G2 ⪰ V2 V2ᵀ`` (their dominant eigenpairs, ``G - V Vᵀ ⪰ 0``),
    every ``C = V1 Q V2ᵀ`` with ``‖Q‖₂ ≤ 1`` keeps the block PSD, so a small SDP over ``Q``
    (side ``rank G1 + rank G2``) decides it: maximise the least slack ``t`` of the
    coupling. Returns ``C`` and the solver's seconds when ``t ≥ -tol``, else ``None``
    (either no ``C`` exists or one needs the dropped eigenvectors: the caller then
    solves the coupled cuts in full).
    """

    def factor(G: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        V = gram_factor(G)  # column c: eigenvector times sqrt(eigenvalue), clipped at 0
        w = (V * V).sum(axis=0)
        out: npt.NDArray[np.float64] = V[:, w > 1e-6 * max(float(w.max()), 1e-300)]
        return out

    V1, V2 = factor(G1), factor(G2)
    r1, r2 = V1.shape[1], V2.shape[1]
    ii, jj = np.nonzero(X > 0)
    prog = ConicProgram()
    q = prog.variables(r1 * r2)  # Q[a, b] at a * r2 + b
    t = prog.variables(1)
    blk = prog.psd([r1 + r2])[0]
    prog.psd_const(blk, np.arange(r1 + r2), np.arange(r1 + r2), 1.0)
    a, b = np.divmod(np.arange(r1 * r2), r2)
    prog.psd_entry(blk, r1 + b, a, q)
    # t - (V1 Q V2ᵀ)_ij <= 1 - 2 X_ij, and t <= 1 to keep the program bounded
    coef = (V1[ii][:, a] * V2[jj][:, b]).ravel()
    rows = np.repeat(np.arange(len(ii)), r1 * r2)
    prog.less(
        len(ii),
        np.concatenate([rows, np.arange(len(ii))]),
        np.concatenate([np.tile(q, len(ii)), np.repeat(t, len(ii))]),
        np.concatenate([-coef, np.ones(len(ii))]),
        1.0 - 2.0 * X[ii, jj],
    )
    prog.less(1, [0], t, 1.0, 1.0)
    prog.minimise(t, -1.0)
    sol = prog.solve(solver if solver in ("clarabel", "scs") else "clarabel")
    if not np.all(np.isfinite(sol.x)):
        return None
    Q = sol.x[q].reshape(r1, r2)
    # the solver's answer may sit just outside ‖Q‖₂ <= 1: scale it in, then recheck
    Q = Q / max(1.0, float(np.linalg.norm(Q, 2)))
    C = V1 @ Q @ V2.T
    if np.any(X[ii, jj] > (1.0 + C[ii, jj]) / 2.0 + tol):
        return None
    return C, sol.seconds
