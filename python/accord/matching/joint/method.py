"""Stage orchestration: :func:`joint_match` and :func:`joint` (see the package docs)."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ...errors import SolverSettingError
from .._conic import ConicProgram
from ..affinity import Affinity
from ..maxcut import gram, hyperplane_labels, weights
from ..schellewald import round_lifted
from . import lowrank
from .coupling import _cross_block, _Cuts
from .embedding import Embedding, _distances, _embed, _pad, _prepare
from .lift import _build_lifted, _build_matching, _column_generation, _Matching, _Run, _solve
from .result import JointResult, _assignment
from .rounding import _best_cut, _pick_clusters, _polish, _round_matching
from .settings import _Settings, _settings

__all__ = ["joint", "joint_match"]


@dataclass(frozen=True, eq=False)
class _Relaxed:
    """The matching part's relaxed solution, from either solver."""

    X: npt.NDArray[np.float64]
    Rs: list[npt.NDArray[np.float64]]
    value: float
    """The matching term's optimum (interior point), or a primal feasible value (lowrank)."""
    bound: float | None
    """A certified upper bound (lowrank's dual); ``None`` for the interior-point solvers."""
    status: str
    seconds: float
    rounds: int
    pairs: int
    run: _Run | None


def _from_run(run: _Run) -> _Relaxed:
    x = run.sol.x
    return _Relaxed(
        X=run.mat.relaxed(x),
        Rs=run.mat.rotations(x) if run.mat.lift is None else [],
        value=-run.sol.objective,
        bound=None,
        status=run.sol.status,
        seconds=run.seconds,
        rounds=run.rounds,
        pairs=int(np.count_nonzero(run.mat.xv >= 0)),
        run=run,
    )


def _solve_matching(Kp: Affinity, n: int, emb: Embedding, s: _Settings) -> _Relaxed:
    """The matching SDP alone (no cuts), by the chosen solver.

    ``"lowrank"`` (:mod:`~accord.matching.joint.lowrank`) stops at a certified relative gap
    of ``eps`` or at its iteration budget; when the gap stays open and the lift is small
    (every ``d ≤ 2``: Clarabel then takes seconds), Clarabel solves it instead.
    """

    def build(prog: ConicProgram, sup: npt.NDArray[np.bool_] | None) -> tuple[_Matching, Any]:
        if s.relaxation == "schellewald":
            return _build_lifted(prog, n, Kp), None
        return _build_matching(prog, n, emb, s.band, s.split, sup), None

    if s.solver != "lowrank":
        return _from_run(_column_generation(build, Kp, n, s))
    if s.band is not None or s.relaxation != "embedding":
        raise SolverSettingError("solver='lowrank' solves the embedding relaxation without band")
    scale = sum(float(np.linalg.norm(P) * np.linalg.norm(Q)) for P, Q in emb) or 1.0
    res = lowrank.solve_embedding_sdp(
        emb, 1.0 / scale, tol=s.eps if s.eps is not None else 1e-4, verbose=s.verbose
    )
    status = f"lowrank {res.status} (gap {res.gap:.2e})"
    if res.status != "solved" and max(P.shape[0] for P, _ in emb) <= 2:
        fallback = _from_run(_column_generation(build, Kp, n, _clarabel(s)))
        return _Relaxed(
            X=fallback.X,
            Rs=fallback.Rs,
            value=fallback.value,
            bound=None,
            status=f"{status}; clarabel {fallback.status}",
            seconds=res.seconds + fallback.seconds,
            rounds=fallback.rounds,
            pairs=fallback.pairs,
            run=fallback.run,
        )
    return _Relaxed(
        X=res.X,
        Rs=res.R,
        value=res.primal,
        bound=res.dual,
        status=status,
        seconds=res.seconds,
        rounds=1,
        pairs=n * n,
        run=None,
    )


def _clarabel(s: _Settings) -> _Settings:
    """``s`` with the first-order solver replaced by Clarabel (for whole programs)."""
    if s.solver != "lowrank":
        return s
    from dataclasses import replace

    return replace(s, solver="clarabel")


def _round(
    Kp: Affinity, rel: _Relaxed, emb: Embedding, s: _Settings, refine: bool
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """The paper's rounding of the matching and, with ``refine``, the polished one."""
    if rel.run is not None and rel.run.mat.lift is not None:
        rounded = round_lifted(rel.run.mat.lifted(rel.run.sol.x), Kp, s.tries, s.seed)
        return rounded, (_polish(Kp, [rounded], rel.X) if refine else rounded)
    return _round_matching(Kp, rel.X, rel.Rs, emb, refine)


def joint_match(
    P1: npt.ArrayLike,
    P2: npt.ArrayLike,
    *,
    K: Affinity | None = None,
    sigma: float = 2500.0,
    k: int = 4,
    threshold: float = 0.93,
    max_dim: int | None = 2,
    dims: tuple[int, ...] | None = None,
    band: int | None = None,
    split: bool | None = None,
    solver: str = "clarabel",
    eps: float | None = 1e-5,
    refine: bool = True,
    support: int | None = None,
    verbose: bool = False,
) -> JointResult:
    """Graph matching alone by the embedding SDP of Krahn et al. 2021 (§3.2, no clustering).

    The parameters are those of :func:`joint` without the clustering ones; the default
    ``k = 4`` (the paper uses 7): on CMU House (first 10 pairs of every gap) the polished
    answer is as accurate with 4 terms (m-acc 1.0 at every gap) in half the time (≈6 s
    per pair, ``bench-results/joint-cmu-k4.md``).

    Example
    -------
    >>> import numpy as np, accord.matching as M
    >>> rng = np.random.default_rng(1)
    >>> P = rng.uniform(0, 300, (8, 2)); perm = rng.permutation(8)
    >>> r = M.joint_match(P, P[perm], k=2)
    >>> M.accuracy(r.assignment, np.argsort(perm))
    1.0
    """
    t0 = time.perf_counter()
    s = _settings(
        k, threshold, max_dim, dims, band, split, solver, eps, "none", 1.0, 1, 0, support, verbose
    )
    a, b, K, n = _prepare(P1, P2, K, sigma)
    Kp, emb, stages = _embed(K, n, s, t0)
    t = time.perf_counter()
    rel = _solve_matching(Kp, n, emb, s)
    stages["sdp"] = rel.seconds
    stages["build"] = time.perf_counter() - t - rel.seconds
    t = time.perf_counter()
    rounded, perm = _round(Kp, rel, emb, s, refine)
    stages["rounding"] = time.perf_counter() - t
    assignment = _assignment(perm, len(a), len(b))
    return JointResult(
        assignment=assignment,
        clusters1=None,
        clusters2=None,
        objective=K.objective(assignment),
        seconds=time.perf_counter() - t0,
        sdp_seconds=rel.seconds,
        sdp_value=rel.value,
        status=rel.status,
        dims=tuple(P.shape[0] for P, _ in emb),
        coupling_active=0,
        X=rel.X,
        stages=stages,
        rounded=_assignment(rounded, len(a), len(b)),
        pairs=rel.pairs,
        rounds=rel.rounds,
        sdp_bound=rel.bound,
    )


# Long only by its signature and docstring (one entry per setting); the stages are below.
def joint(
    P1: npt.ArrayLike,
    P2: npt.ArrayLike,
    *,
    K: Affinity | None = None,
    W1: npt.ArrayLike | None = None,
    W2: npt.ArrayLike | None = None,
    sigma: float = 2500.0,
    k: int = 4,
    threshold: float = 0.93,
    max_dim: int | None = 2,
    dims: tuple[int, ...] | None = None,
    band: int | None = None,
    split: bool | None = None,
    coupling: str = "joint",
    cluster_weight: float = 1.0,
    solver: str = "clarabel",
    eps: float | None = 1e-5,
    refine: bool = True,
    tries: int = 200,
    seed: int = 0,
    support: int | None = None,
    decompose: bool = True,
    relaxation: str = "embedding",
    verbose: bool = False,
) -> JointResult:
    """Match two point sets' Delaunay graphs and split each in two clusters, jointly.

    Parameters
    ----------
    P1, P2 : array_like, shape (n1, 2|3) and (n2, 2|3)
        Node coordinates; they give the graphs (Delaunay) and the clustering weights.
    K : Affinity, optional
        A ready-made affinity for the two graphs (default: :func:`point_affinity`).
    W1, W2 : array_like, optional
        Intra-graph weights for the cut (default: Euclidean distances, §2.1).
    sigma : float, default 2500.0
        Edge-affinity scale s² (pixels² for CMU).
    k : int, default 4
        Kronecker terms kept (the paper: 7 for CMU and 28 nodes, 6 for 11 nodes). With the
        default polish 4 is as accurate as the paper's counts at a fraction of the time:
        11 nodes, 50 instances: m-acc 0.707 (k = 4) against 0.691 (k = 6) in 0.46 s
        against 0.57 s; 28 nodes, 10 instances: 0.636 with k = 7 in 9.4 s, 0.707 with
        k = 5 in 5.9 s, 0.564 with k = 3 in 3.3 s; CMU House: 1.0 at every gap with k = 4
        (``bench-results/joint.md``, Kronecker terms; ``joint-cmu-k4.md``). On CMU House
        :func:`joint` costs ≈11 s CPU per pair with ``k = 4`` and ≈2.6 s with ``k = 2``,
        but ``k = 2`` drops to m-acc 0.88 at gap 80 (``bench-results/joint-lowrank.md``),
        hence the default. The paper's rounding alone (``refine=False``) gains from more
        terms.
    threshold : float, default 0.93
        HOPE energy threshold that picks each term's dimension (then unified over the two
        graphs, at least 2).
    max_dim : int or None, default 2
        Cap on that dimension (the lift grows as ``d⁴``; ``None``: no cap).
    dims : tuple of int, optional
        Fixed dimension per term instead (the last one repeats).
    band : int, optional
        Keep only entries ``|row - col| <= band`` of each ``R`` (the published code's Rtol).
    split : bool, optional
        Split each Maron block into per-pair blocks (exact; default: where measured faster,
        see :func:`~accord.matching.pmsdp.split_pays`).
    coupling : {"joint", "paper", "none"}, default "joint"
        See the module docs.
    cluster_weight : float, default 1.0
        Weight of the (normalised) cuts against the (normalised) matching term.
    solver : str, default "clarabel"
        ``"clarabel"``, ``"scs"`` (both called directly), ``"mosek"`` or ``"cvxpy:NAME"``
        for the whole program; or ``"lowrank"``: the matching SDP by the first-order
        solver of :mod:`~accord.matching.joint.lowrank` (its compact dual: ``n`` blocks
        of side ``d + 1`` per embedding instead of the lift's ``n²`` of side ``1 + d²``),
        with a certified bound (``JointResult.sdp_bound``; ``sdp_value`` is then a primal
        feasible value), the cuts and the coupling by Clarabel. It stops at a relative
        gap of ``eps``, after 12 rounds or 60 s; when the gap stays open at ``d = 2``
        Clarabel solves the matching again. The default stays Clarabel at ``d = 2``
        (``max_dim``), ``k = 4``: on CMU House that is ≈12 s per pair on an idle 2-core
        machine and, with the polish, m-acc 1.0 at every gap, while ``"lowrank"`` does
        not close its gap at any ``d`` within its budget (60 s; ``d = 6`` and ``d = 10``:
        ``bench-results/joint-lowrank.md``).
    eps : float or None, default 1e-5
        Solver tolerance (gap and feasibility); ``None``: the solver's own (1e-8 for
        Clarabel). 1e-5 saves a fifth of the iterations on CMU House with the same
        matchings (``bench-results/joint.md``, formulation choices). For ``"lowrank"``
        the certified relative gap it stops at (``None``: 1e-4).
    refine : bool, default True
        Polish each rounding of the SDP's answer, and the relaxed ``X`` itself, by IPFP on
        the Lawler objective (:func:`ipfp_refine`) and then 2-opt exchanges
        (:func:`~accord.matching.two_opt`), and keep the best (never lower than the best
        unpolished rounding). Not part of the paper's method: ``False`` gives the
        paper's rounding alone. On CMU House (first 10 pairs of every gap) the polish lifts
        m-acc from ≈0.67 to 1.0 at the large gaps (``bench-results/joint-cmu-k4.md``).
    tries : int, default 200
        Random hyperplanes for the cluster rounding.
    seed : int, default 0
        Seed of the hyperplanes.
    support : int, optional
        Solve by column generation: start from the ``support`` best partners of every node
        by spectral matching, and add left-out pairs whose reduced cost is negative until
        none is (:func:`~accord.matching.pmsdp.reduced_costs`). The optimum is the full
        relaxation's (certified by the dual), reached through smaller programs when the
        relaxed ``X`` is sparse. Default ``None``: every pair from the start. On CMU House
        (``k = 7``, ``d = 2``) the dual is degenerate, the support grows to ~835 of 900
        pairs and the solve takes longer (``bench-results/joint.md``), hence the default.
    decompose : bool, default True
        Solve a coupled program (``coupling`` ``"joint"`` or ``"paper"``) in parts when that
        is exact: the matching SDP and the two cuts alone bound its optimum; the cuts
        coupled to that matching's ``X`` (``X`` fixed) reach the bound when the coupling
        costs nothing at the optimum, and the parts together are then an optimum of the
        coupled program (within the solver tolerance, ``JointResult.decomposed``).
        Otherwise the coupled program is solved whole. The coupling's dense Gram block
        over both graphs no longer meets the matching's blocks in one interior-point
        solve (``bench-results/joint.md``, formulation choices). ``False``: always
        solve the coupled program whole.
    relaxation : {"embedding", "schellewald"}, default "embedding"
        The matching part of the SDP: the paper's embedding relaxation (Eq. 10), or the
        lift of Schellewald & Schnörr (2005) (:func:`~accord.matching.schellewald`, a PSD
        block of side ``n² + 1``), which with the cuts and the coupling is the paper's
        "Schellewald with clustering" baseline of Fig. 6 (left). The lift's term is
        ``<K, Z> / (n λ_max(K))``, at most 1 on permutations; ``k``, ``threshold``,
        ``max_dim``, ``dims``, ``band``, ``split`` and ``support`` do not apply. Its
        matching is rounded as :func:`~accord.matching.schellewald` does (``tries``
        Gaussian samples), then polished (``refine``). Use ``solver="scs"`` beyond about
        8 nodes: an interior-point solver's time grows as ``n¹²`` there.
    verbose : bool, default False
        Let the SDP solver print its iterations (on stdout), for long solves.

    Returns
    -------
    JointResult

    Raises
    ------
    MatchingInputError
        For bad point arrays, a ``K`` or ``W`` of the wrong size.
    ProblemTooLargeError
        For Schellewald's lift beyond 30 nodes (``n² > 900``).
    SolverSettingError
        For a setting out of range, an unknown or missing solver, or a solver failure.

    Example
    -------
    >>> import numpy as np, accord.matching as M
    >>> rng = np.random.default_rng(0)
    >>> P = np.vstack([rng.uniform(0, 100, (5, 2)), rng.uniform(400, 500, (5, 2))])
    >>> perm = rng.permutation(10)
    >>> r = M.joint(P, P[perm], k=2)
    >>> M.accuracy(r.assignment, np.argsort(perm))
    1.0
    >>> M.fscore(r.clusters1, [0] * 5 + [1] * 5)
    1.0
    """
    t0 = time.perf_counter()
    s = _settings(
        k,
        threshold,
        max_dim,
        dims,
        band,
        split,
        solver,
        eps,
        coupling,
        cluster_weight,
        tries,
        seed,
        support,
        verbose,
        decompose,
        relaxation,
    )
    a, b, K, n = _prepare(P1, P2, K, sigma)
    n1, n2 = len(a), len(b)
    w1 = _distances(a, n) if W1 is None else _pad(weights(W1, "W1"), n1, n, "W1")
    w2 = _distances(b, n) if W2 is None else _pad(weights(W2, "W2"), n2, n, "W2")
    Kp, emb, stages = _embed(K, n, s, t0)
    cuts = _Cuts(s, w1, w2, n)
    t = time.perf_counter()
    sdp: _Coupled | float = 0.0
    if s.coupling == "joint" and s.decompose:
        sdp = _solve_parts(Kp, n, emb, s, cuts)
    if not isinstance(sdp, _Coupled):  # solve whole, counting a failed decomposition's time
        sdp = _solve_whole(Kp, n, emb, s, cuts, sdp_seconds=sdp)
    rel = sdp.rel
    stages["build"] = time.perf_counter() - t - sdp.seconds
    stages["sdp"] = sdp.seconds

    t = time.perf_counter()
    rounded, perm = _round(Kp, rel, emb, s, refine)
    c1, c2 = _clusters(sdp.grams, cuts, perm, n1, n2)
    stages["rounding"] = time.perf_counter() - t
    assignment = _assignment(perm, n1, n2)
    return JointResult(
        assignment=assignment,
        clusters1=c1,
        clusters2=c2,
        objective=K.objective(assignment),
        seconds=time.perf_counter() - t0,
        sdp_seconds=sdp.seconds,
        sdp_value=float(sdp.value),
        status=sdp.status,
        dims=tuple(P.shape[0] for P, _ in emb),
        coupling_active=sdp.active,
        X=rel.X,
        stages=stages,
        rounded=_assignment(rounded, n1, n2),
        pairs=rel.pairs,
        rounds=rel.rounds,
        decomposed=sdp.decomposed,
        sdp_bound=None if rel.bound is None else rel.bound + sdp.cut_value,
    )


@dataclass(frozen=True, eq=False)
class _Coupled:
    """The coupled program's solution: the matching part, the Gram matrices, the value."""

    rel: _Relaxed
    grams: list[npt.NDArray[np.float64]]
    value: float
    status: str
    seconds: float
    active: int
    decomposed: bool
    cut_value: float = 0.0
    """The cuts' part of ``value`` (added to a lowrank bound to bound the whole)."""


def _solve_parts(
    Kp: Affinity, n: int, emb: Embedding, s: _Settings, cuts: _Cuts
) -> _Coupled | float:
    """``coupling="joint"`` in parts, when that is exact (``decompose``; package docs).

    The matching and the cuts alone bound the coupled optimum from above; it is reached
    when a cross block couples the cuts' Gram matrices to the matching's ``X``, or when
    the cuts coupled to that ``X`` (every Gram entry free) reach the bound. ``None``: the
    coupled program must be solved whole.
    """
    rel = _solve_matching(Kp, n, emb, s)
    bound, cut_seconds, sep = cuts.separate()
    seconds = rel.seconds + cut_seconds
    tol = 10.0 * (s.eps if s.eps is not None else 1e-7)
    cross = _cross_block(sep[0], sep[1], rel.X, tol, _clarabel(s).solver)
    if cross is not None:
        C, extra = cross
        grams = [np.block([[sep[0], C], [C.T, sep[1]]])]
        return _Coupled(rel, grams, rel.value + bound, rel.status, seconds + extra, 0, True, bound)
    # the cuts coupled to this X, with every Gram entry free
    prog = ConicProgram()
    xv = np.arange(n * n, dtype=np.int64).reshape(n, n)
    const, crows, gram_idx = cuts.add(prog, xv, rel.X)
    sol = _solve(prog, _clarabel(s))
    seconds += sol.seconds
    value = const - sol.objective
    if bound - value > tol * (1.0 + abs(bound)):
        return seconds
    active = int(np.count_nonzero(np.abs(sol.duals[crows]) > 1e-6))
    status = rel.status if sol.status == rel.status else f"{rel.status}; {sol.status}"
    grams = [gram(sol.x, gram_idx[0])]
    return _Coupled(rel, grams, rel.value + value, status, seconds, active, True, value)


def _solve_whole(
    Kp: Affinity, n: int, emb: Embedding, s: _Settings, cuts: _Cuts, sdp_seconds: float
) -> _Coupled:
    """The coupled program as one conic program (or, ``"none"``, the parts apart).

    The first-order solver handles the matching alone: a coupled program goes to Clarabel.
    """
    coupled = s.coupling != "none"
    if not coupled:
        rel = _solve_matching(Kp, n, emb, s)
        value, cut_seconds, grams = cuts.separate()
        seconds = rel.seconds + cut_seconds
        return _Coupled(rel, grams, rel.value + value, rel.status, seconds, 0, False, value)
    sc = _clarabel(s)

    def build(prog: ConicProgram, sup: npt.NDArray[np.bool_] | None) -> tuple[_Matching, Any]:
        if sc.relaxation == "schellewald":
            mat = _build_lifted(prog, n, Kp)
        else:
            mat = _build_matching(prog, n, emb, sc.band, sc.split, sup)
        return mat, cuts.add(prog, mat.xv, None)

    run = _column_generation(build, Kp, n, sc)
    const, coupling_rows, gram_idx = run.extra
    active = 0
    if len(coupling_rows):
        active = int(np.count_nonzero(np.abs(run.sol.duals[coupling_rows]) > 1e-6))
    grams = [gram(run.sol.x, G) for G in gram_idx]
    value = const - run.sol.objective
    rel = _from_run(run)
    return _Coupled(rel, grams, value, run.sol.status, run.seconds + sdp_seconds, active, False)


def _clusters(
    grams: list[npt.NDArray[np.float64]],
    cuts: _Cuts,
    perm: npt.NDArray[np.int64],
    n1: int,
    n2: int,
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """Random-hyperplane labels from the Gram matrices, the pair agreeing best with ``perm``."""
    s, n = cuts.s, cuts.n
    rng = np.random.default_rng(s.seed)
    if s.coupling == "joint":
        labels = hyperplane_labels(grams[0], s.tries, rng)
        l1, l2 = labels[:, :n], labels[:, n:]
    else:
        l1 = hyperplane_labels(grams[0], s.tries, rng)
        l2 = hyperplane_labels(grams[1], s.tries, rng)
        if s.coupling == "none":
            l1, l2 = l1[[_best_cut(cuts.w1, l1)]], l2[[_best_cut(cuts.w2, l2)]]
    c1, c2 = _pick_clusters(cuts.w1, cuts.w2, l1, l2, perm, n1, n2)
    c1.setflags(write=False)
    c2.setflags(write=False)
    return c1, c2
