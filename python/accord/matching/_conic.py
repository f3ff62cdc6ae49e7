"""A small conic-program builder for the SDPs of :mod:`accord.matching.joint`.

The joint SDP has thousands of small PSD blocks (one per candidate pair and Kronecker
term, see :mod:`accord.matching.pmsdp`). cvxpy canonicalises each constraint in Python,
which for the 900 blocks of one 30-node embedding took longer than solving it. So the
programs are assembled here with vectorised index arithmetic in the
standard form both Clarabel and SCS take::

    minimise cᵀx  subject to  b - A x ∈ {0}^m0 x R_+^m1 x S_+^{s_1} x ... x S_+^{s_p}

and handed to Clarabel or SCS directly; :meth:`ConicProgram.to_cvxpy` writes the same
program as a cvxpy model for every other solver cvxpy knows (MOSEK, when licensed).

A PSD block is described entry by entry on its lower triangle: ``M[p, q] = const + Σ coef ·
x[var]``. The two solvers vectorise the triangle differently (Clarabel: upper triangle by
columns; SCS: lower triangle by columns), both scaling off-diagonal entries by √2.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp

from ..errors import SolverSettingError

__all__ = ["SOLVERS", "ConicProgram", "ConicSolution"]

SOLVERS = ("clarabel", "scs", "mosek")
"""Solver names :func:`accord.matching.joint` accepts (``cvxpy:NAME`` routes any other)."""

_LOOSE = 1e-6
"""Clarabel tolerances from this one up skip the KKT's iterative refinement."""

IntArray = npt.NDArray[np.int64]
FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class ConicSolution:
    """Primal values, constraint duals and solver statistics of a solved program."""

    x: FloatArray
    duals: FloatArray
    """One dual value per scalar row: zero rows first, then the non-negative rows."""
    status: str
    objective: float
    seconds: float
    iterations: int
    solver: str
    cone_duals: FloatArray | None = None
    """Every dual in the solver's standard form (``None`` through cvxpy): zero rows,
    non-negative rows, then each PSD block's scaled triangle
    (:meth:`ConicProgram.psd_duals` unpacks them)."""


def _arr(v: Any, dtype: Any) -> Any:
    return np.atleast_1d(np.asarray(v, dtype=dtype)).ravel()


class ConicProgram:
    """Variables, linear rows and PSD blocks of one conic program (see the module docs)."""

    def __init__(self) -> None:
        self.n_vars = 0
        self.c: list[tuple[IntArray, FloatArray]] = []
        self._rows: dict[str, list[tuple[IntArray, IntArray, FloatArray]]] = {"z": [], "l": []}
        self._rhs: dict[str, list[tuple[IntArray, FloatArray]]] = {"z": [], "l": []}
        self._m = {"z": 0, "l": 0}
        self.psd_sizes: list[int] = []
        self._psd_terms: list[tuple[IntArray, IntArray, IntArray, IntArray, FloatArray]] = []
        self._psd_consts: list[tuple[IntArray, IntArray, IntArray, FloatArray]] = []

    # -- building -------------------------------------------------------------------------
    def variables(self, count: int) -> IntArray:
        """``count`` new free variables; returns their indices."""
        out = np.arange(self.n_vars, self.n_vars + count, dtype=np.int64)
        self.n_vars += count
        return out

    def minimise(self, var: Any, coef: Any) -> None:
        """Add ``Σ coef · x[var]`` to the objective."""
        self.c.append((_arr(var, np.int64), np.broadcast_to(_arr(coef, float), np.shape(var))))

    def _linear(self, kind: str, rows: int, row: Any, var: Any, coef: Any, rhs: Any) -> IntArray:
        start = self._m[kind]
        r, v = np.broadcast_arrays(_arr(row, np.int64), _arr(var, np.int64))
        cf = np.broadcast_to(_arr(coef, float), r.shape)
        self._rows[kind].append((r + start, v.copy(), cf.copy()))
        self._rhs[kind].append(
            (np.arange(start, start + rows), np.broadcast_to(_arr(rhs, float), (rows,)).copy())
        )
        self._m[kind] += rows
        return np.arange(start, start + rows, dtype=np.int64)

    def equal(self, rows: int, row: Any, var: Any, coef: Any, rhs: Any) -> IntArray:
        """``rows`` equations ``Σ_{t: row[t]=r} coef[t] x[var[t]] = rhs[r]``; their row ids."""
        return self._linear("z", rows, row, var, coef, rhs)

    def less(self, rows: int, row: Any, var: Any, coef: Any, rhs: Any) -> IntArray:
        """``rows`` inequalities ``Σ coef x ≤ rhs``; their ids (offset by the zero rows)."""
        return self._linear("l", rows, row, var, coef, rhs)

    def psd(self, sizes: Any) -> IntArray:
        """New PSD blocks of the given sizes; returns their block ids."""
        sizes = _arr(sizes, np.int64)
        start = len(self.psd_sizes)
        self.psd_sizes.extend(int(s) for s in sizes)
        return np.arange(start, start + len(sizes), dtype=np.int64)

    def psd_entry(self, block: Any, p: Any, q: Any, var: Any, coef: Any = 1.0) -> None:
        """Add ``coef · x[var]`` to entry ``(p, q)`` (``p >= q``) of the blocks."""
        b, pp, qq, v, cf = (
            np.ravel(a)
            for a in np.broadcast_arrays(
                *(np.asarray(a, dtype=np.int64) for a in (block, p, q, var)),
                np.asarray(coef, dtype=float),
            )
        )
        if np.any(pp < qq):
            raise ValueError("PSD entries are given on the lower triangle (p >= q)")
        self._psd_terms.append((b.copy(), pp.copy(), qq.copy(), v.copy(), cf.copy()))

    def psd_const(self, block: Any, p: Any, q: Any, value: Any) -> None:
        """Add a constant to entry ``(p, q)`` (``p >= q``) of the blocks."""
        b, pp, qq, val = (
            np.ravel(a)
            for a in np.broadcast_arrays(
                *(np.asarray(a, dtype=np.int64) for a in (block, p, q)),
                np.asarray(value, dtype=float),
            )
        )
        self._psd_consts.append((b.copy(), pp.copy(), qq.copy(), val.copy()))

    @property
    def n_rows(self) -> int:
        """Scalar rows (zero + non-negative) before the PSD blocks."""
        return self._m["z"] + self._m["l"]

    # -- assembly -------------------------------------------------------------------------
    def _cat(self, kind: str) -> tuple[sp.coo_matrix, FloatArray]:
        m = self._m[kind]
        parts = self._rows[kind]
        if parts:
            r = np.concatenate([p[0] for p in parts])
            v = np.concatenate([p[1] for p in parts])
            cf = np.concatenate([p[2] for p in parts])
        else:
            r = v = np.zeros(0, np.int64)
            cf = np.zeros(0)
        b = np.zeros(m)
        for idx, val in self._rhs[kind]:
            b[idx] = val
        return sp.coo_matrix((cf, (r, v)), shape=(m, self.n_vars)), b

    def _psd_offsets(self) -> tuple[IntArray, IntArray]:
        sizes = np.asarray(self.psd_sizes, dtype=np.int64)
        tri = sizes * (sizes + 1) // 2
        return sizes, np.concatenate([[0], np.cumsum(tri)]).astype(np.int64)

    def _psd_position(self, layout: str, b: IntArray, p: IntArray, q: IntArray) -> IntArray:
        """Row (within the PSD part) of entry ``(p, q)``, ``p >= q``, of blocks ``b``."""
        sizes, offs = self._psd_offsets()
        s = sizes[b]
        if layout == "upper-col":  # Clarabel: (q, p) in the upper triangle, by columns
            local = p * (p + 1) // 2 + q
        else:  # SCS: (p, q) in the lower triangle, by columns
            local = q * s - q * (q - 1) // 2 + (p - q)
        return np.asarray(offs[b] + local, dtype=np.int64)

    def psd_duals(self, sol: ConicSolution, blocks: Any) -> FloatArray:
        """The dual matrices of PSD blocks of one size, ``(len(blocks), s, s)``.

        Raises
        ------
        SolverSettingError
            When the solution carries no cone duals (solved through cvxpy).
        """
        if sol.cone_duals is None:
            raise SolverSettingError(f"{sol.solver} through cvxpy returns no PSD duals")
        blocks = _arr(blocks, np.int64)
        sizes = {self.psd_sizes[int(b)] for b in blocks}
        if len(sizes) > 1:
            raise ValueError(f"blocks of different sizes {sorted(sizes)}")
        s = sizes.pop() if sizes else 0
        p, q = np.tril_indices(s)
        layout = "upper-col" if sol.solver == "clarabel" else "lower-col"
        pos = self._psd_position(layout, blocks[:, None], p[None, :], q[None, :])
        vals = sol.cone_duals[self.n_rows + pos] / np.where(p == q, 1.0, np.sqrt(2.0))
        out = np.zeros((len(blocks), s, s))
        out[:, p, q] = vals
        out[:, q, p] = vals
        return out

    def _psd_rows(self, layout: str) -> tuple[sp.coo_matrix, FloatArray]:
        total = int(self._psd_offsets()[1][-1])

        def position(b: IntArray, p: IntArray, q: IntArray) -> IntArray:
            return self._psd_position(layout, b, p, q)

        def scale(p: IntArray, q: IntArray) -> FloatArray:
            return np.where(p == q, 1.0, np.sqrt(2.0))

        rows, cols, vals = [], [], []
        for b, p, q, v, cf in self._psd_terms:
            rows.append(position(b, p, q))
            cols.append(v)
            vals.append(-cf * scale(p, q))  # the slack is b - A x
        h = np.zeros(total)
        for b, p, q, val in self._psd_consts:
            np.add.at(h, position(b, p, q), val * scale(p, q))
        if rows:
            A = sp.coo_matrix(
                (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                shape=(total, self.n_vars),
            )
        else:
            A = sp.coo_matrix((total, self.n_vars))
        return A, h

    def standard_form(self, layout: str) -> tuple[sp.csc_matrix, FloatArray, FloatArray]:
        """``(A, b, c)`` with rows: zero cone, non-negative cone, then the PSD blocks."""
        Az, bz = self._cat("z")
        Al, bl = self._cat("l")
        As, bs = self._psd_rows(layout)
        A = sp.vstack([Az, Al, As], format="csc")
        A.sum_duplicates()
        c = np.zeros(self.n_vars)
        for v, cf in self.c:
            np.add.at(c, v, cf)
        return A, np.concatenate([bz, bl, bs]), c

    # -- solving --------------------------------------------------------------------------
    def solve(
        self,
        solver: str = "clarabel",
        *,
        eps: float | None = None,
        max_iter: int | None = None,
        warm: ConicSolution | None = None,
        verbose: bool = False,
    ) -> ConicSolution:
        """Solve with Clarabel or SCS directly, or any cvxpy solver (``"mosek"``, ``"cvxpy:NAME"``).

        Raises
        ------
        SolverSettingError
            For an unknown or uninstalled solver.
        """
        name = solver.lower()
        if name == "clarabel":
            return self._clarabel(eps, max_iter, verbose)
        if name == "scs":
            return self._scs(eps, max_iter, warm, verbose)
        if name == "mosek" or name.startswith("cvxpy:"):
            return self._cvxpy(name.removeprefix("cvxpy:").upper(), verbose)
        raise SolverSettingError(
            f"unknown solver {solver!r}; choose 'clarabel', 'scs', 'mosek' or 'cvxpy:NAME'"
        )

    def _clarabel(self, eps: float | None, max_iter: int | None, verbose: bool) -> ConicSolution:
        clarabel = _import("clarabel")
        A, b, c = self.standard_form("upper-col")
        cones: list[Any] = []
        if self._m["z"]:
            cones.append(clarabel.ZeroConeT(self._m["z"]))
        if self._m["l"]:
            cones.append(clarabel.NonnegativeConeT(self._m["l"]))
        cones.extend(clarabel.PSDTriangleConeT(int(s)) for s in self.psd_sizes)
        settings = clarabel.DefaultSettings()
        settings.verbose = verbose
        # At a loose tolerance the KKT solves need no iterative refinement (to 1e-13): CMU
        # House's matching SDP is 25% faster without it, with the same optimum to 7
        # digits (bench-results/joint.md, formulation choices). A solve that fails
        # without it is repeated with it.
        loose = eps is not None and eps >= _LOOSE
        if eps is not None:
            settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = eps
        if max_iter is not None:
            settings.max_iter = max_iter
        settings.iterative_refinement_enable = not loose
        t0 = time.perf_counter()
        P = sp.csc_matrix((self.n_vars, self.n_vars))
        sol = clarabel.DefaultSolver(P, c, A, b, cones, settings).solve()
        if loose and str(sol.status) not in ("Solved", "AlmostSolved", "MaxIterations"):
            settings.iterative_refinement_enable = True
            sol = clarabel.DefaultSolver(P, c, A, b, cones, settings).solve()
        seconds = time.perf_counter() - t0
        return ConicSolution(
            x=np.asarray(sol.x),
            duals=np.asarray(sol.z)[: self.n_rows],
            status=str(sol.status),
            objective=float(c @ np.asarray(sol.x)),
            seconds=seconds,
            iterations=int(sol.iterations),
            solver="clarabel",
            cone_duals=np.asarray(sol.z),
        )

    def _scs(
        self, eps: float | None, max_iter: int | None, warm: ConicSolution | None, verbose: bool
    ) -> ConicSolution:
        scs = _import("scs")
        A, b, c = self.standard_form("lower-col")
        cone = {"z": self._m["z"], "l": self._m["l"], "s": [int(s) for s in self.psd_sizes]}
        settings: dict[str, Any] = {"verbose": verbose}
        if eps is not None:
            settings["eps_abs"] = settings["eps_rel"] = eps
        if max_iter is not None:
            settings["max_iters"] = max_iter
        t0 = time.perf_counter()
        solver = scs.SCS({"A": A, "b": b, "c": c}, cone, **settings)
        if warm is not None and warm.solver == "scs" and warm.x.shape == (self.n_vars,):
            out = solver.solve(warm_start=True, x=warm.x)
        else:
            out = solver.solve()
        seconds = time.perf_counter() - t0
        info = out["info"]
        return ConicSolution(
            x=np.asarray(out["x"]),
            duals=np.asarray(out["y"])[: self.n_rows],
            status=str(info["status"]),
            objective=float(c @ out["x"]),
            seconds=seconds,
            iterations=int(info["iter"]),
            solver="scs",
            cone_duals=np.asarray(out["y"]),
        )

    def to_cvxpy(self) -> tuple[Any, Any, list[Any]]:
        """The program as ``(problem, x, [zero rows, non-negative rows, *PSD blocks])``."""
        cp = _import("cvxpy")
        Az, bz = self._cat("z")
        Al, bl = self._cat("l")
        As, h = self._psd_rows("lower-col")
        c = self.standard_form("lower-col")[2]
        x = cp.Variable(self.n_vars)
        cons: list[Any] = []
        if self._m["z"]:
            cons.append(sp.csr_matrix(Az) @ x == bz)
        if self._m["l"]:
            cons.append(sp.csr_matrix(Al) @ x <= bl)
        As = sp.csr_matrix(As)
        start = 0
        for s in self.psd_sizes:
            t = s * (s + 1) // 2
            vec = h[start : start + t] - As[start : start + t] @ x
            start += t
            # undo the √2 scaling and fill the symmetric matrix from its lower triangle
            p, q = np.tril_indices(s)
            order = np.lexsort((p, q))  # by columns, as in the SCS layout
            p, q = p[order], q[order]
            w = np.where(p == q, 1.0, 1.0 / np.sqrt(2.0))
            low = sp.coo_matrix((w, (p * s + q, np.arange(t))), shape=(s * s, t))
            up = sp.coo_matrix((w, (q * s + p, np.arange(t))), shape=(s * s, t))
            full = sp.csr_matrix(
                low
                + up
                - sp.coo_matrix(
                    (np.where(p == q, 1.0, 0.0), (p * s + q, np.arange(t))), shape=(s * s, t)
                )
            )
            M = cp.reshape(full @ vec, (s, s), order="C")
            cons.append(M >> 0)
        prob = cp.Problem(cp.Minimize(c @ x), cons)
        return prob, x, cons

    def _cvxpy(self, name: str, verbose: bool) -> ConicSolution:
        cp = _import("cvxpy")
        if name not in cp.installed_solvers():
            raise SolverSettingError(
                f"solver {name} is not installed for cvxpy (installed: {cp.installed_solvers()})"
            )
        prob, x, cons = self.to_cvxpy()
        t0 = time.perf_counter()
        prob.solve(solver=name, verbose=verbose)
        seconds = time.perf_counter() - t0
        duals = []
        for con in cons[: int(bool(self._m["z"])) + int(bool(self._m["l"]))]:
            duals.append(np.atleast_1d(np.asarray(con.dual_value, dtype=float)))
        stats = prob.solver_stats
        return ConicSolution(
            x=np.asarray(x.value),
            duals=np.concatenate(duals) if duals else np.zeros(0),
            status=str(prob.status),
            objective=float(prob.value),
            seconds=seconds,
            iterations=int(stats.num_iters or 0),
            solver=name.lower(),
        )


def _import(name: str) -> Any:
    import importlib

    try:
        return importlib.import_module(name)
    except ImportError:
        raise SolverSettingError(
            f"{name} is not installed: pip install 'accord[joint]' (cvxpy, clarabel, scs)"
        ) from None
