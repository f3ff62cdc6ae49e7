"""Global point-cloud registration by maximum clique.

:func:`register` takes two clouds, :func:`register_correspondences` putative
correspondences.

The pipeline (each stage is a public function, so any one can be swapped):

1. :func:`~accord.voxel_downsample` both clouds (voxel ``v``);
2. :func:`~accord.estimate_normals` (PCA over ``2 v``, at most 30 neighbours, oriented
   towards each cloud's viewpoint; points without a normal are dropped);
3. :func:`~accord.fpfh` descriptors (radius ``5 v``, at most 100 neighbours);
4. :func:`~accord.match_features`: candidate associations (mutual nearest neighbours by
   default; top-k and the ratio test are settings);
5. :func:`~accord.consistency_graph` of the associations (pairwise-distance invariant,
   noise bound ``β``, distinctness);
6. :func:`~accord.max_clique` (``exact`` by default, with a time limit);
7. :func:`~accord.estimate_rigid` on the clique, then a consensus refinement on all
   associations (GNC-TLS with :func:`~accord.refine_gnc`, then least squares on the
   associations within ``β`` until that set stops changing);
8. optionally :func:`~accord.refine_icp` (point-to-plane) on the down-sampled clouds.

Why the consensus step: a graph often has several maximum cliques (that differ in a few
associations), and which one a parallel search finds first depends on the thread count.
Re-selecting the inliers from the transform and refitting until the set is stable maps them
to the same fixed point, so the transform does not depend on the thread count.
"""

from __future__ import annotations

import math
import os
import sys
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Union

import numpy as np
import numpy.typing as npt

from . import _core
from .acceptance import ALPHA, Acceptance, assess
from .clique import CliqueResult, _time_limit
from .consistency import _nonneg
from .errors import GeometryError, RegistrationError, SolverSettingError
from .features import estimate_normals, fpfh, match_features
from .geometry import IcpResult, refine_icp
from .pointcloud import PointCloud, as_points, read_point_cloud, voxel_downsample

__all__ = [
    "Registration",
    "auto_voxel",
    "load_correspondences",
    "pair_voxel",
    "register",
    "register_correspondences",
]

CloudLike = Union[PointCloud, "npt.ArrayLike", str, "os.PathLike[str]"]
Progress = Callable[[str, float, str], None]

#: Down-sampled size :func:`auto_voxel` aims at for each cloud.
AUTO_VOXEL_POINTS = 4000
#: Largest ratio of the two clouds' bounding-box diagonals :func:`register` accepts without a
#: given voxel. Overlapping scans of one scene (a scan against a larger map) stay well within
#: it; a units mistake (millimetres against metres) is 1000.
MAX_EXTENT_RATIO = 10.0


@dataclass(frozen=True, eq=False)
class Registration:
    """The outcome of :func:`register` or :func:`register_correspondences`.

    Attributes
    ----------
    T_target_source : numpy.ndarray of float64, shape (4, 4)
        The estimated transform: ``p_target = R p_source + t``.
    correspondences : numpy.ndarray of int64, shape (m, 2)
        The candidate associations ``(s, t)``: rows of ``source_points`` and
        ``target_points`` (for :func:`register_correspondences`, ``(i, i)``).
    source_points, target_points : numpy.ndarray of float64
        The points the associations index: the down-sampled clouds with normals for
        :func:`register`, the given arrays for :func:`register_correspondences`.
    inliers : numpy.ndarray of int64
        Rows of ``correspondences`` within ``noise_bound`` of the final transform.
    clique : CliqueResult
        The maximum clique of the consistency graph (vertices are rows of
        ``correspondences``; ``clique.optimal`` says whether it was proven maximum).
    graph_edges : int
        Edges of the consistency graph.
    noise_bound : float
        The noise bound β used (a pair is consistent if its distances differ by ``<= 2 β``,
        an association is an inlier if its residual is ``<= β``).
    voxel : float or None
        The voxel size (``None`` for :func:`register_correspondences`).
    timings : dict of str to float
        Seconds per stage, in pipeline order, and ``"total"``.
    icp : IcpResult or None
        The ICP outcome, when ICP ran.
    refit_rounds : int
        Rounds of the consensus refit (select the inliers of the transform, refit on them).
    refit_converged : bool
        Whether the refit reached a fixed point (a round selected the set it was fitted on).
        When false (a cycle, or the round limit), the largest set met was refitted, and
        another maximum clique of the same graph may lead to another transform.
    accepted : bool
        Whether the transform is supported by more agreement than associations without any
        alignment show (:mod:`accord.acceptance`: false-acceptance probability ``alpha``).
    confidence : float
        ``1 -`` the p-value of that test, in [0, 1], times the null tail of the associations
        only a reflection explains (near 0 for a mirror image).
    reason : str
        Why it was rejected, one line; empty when accepted.
    acceptance : Acceptance or None
        The numbers behind the decision.
    """

    T_target_source: npt.NDArray[np.float64]
    correspondences: npt.NDArray[np.int64]
    source_points: npt.NDArray[np.float64]
    target_points: npt.NDArray[np.float64]
    inliers: npt.NDArray[np.int64]
    clique: CliqueResult
    graph_edges: int
    noise_bound: float
    voxel: float | None
    timings: dict[str, float] = field(default_factory=dict)
    icp: IcpResult | None = None
    refit_rounds: int = 0
    refit_converged: bool = True
    accepted: bool = False
    confidence: float = 0.0
    reason: str = "not assessed"
    acceptance: Acceptance | None = None

    def __repr__(self) -> str:
        return (
            f"Registration(correspondences={len(self.correspondences)}, "
            f"clique={self.clique.size}{'' if self.clique.optimal else ' (not proven)'}, "
            f"inliers={len(self.inliers)}, "
            f"{'accepted' if self.accepted else 'rejected'} ({self.confidence:.3g}), "
            f"seconds={self.timings.get('total', 0.0):.3f})"
        )

    def to_dict(self) -> dict[str, Any]:
        """The result as JSON-ready values (without the point arrays)."""
        return {
            "T_target_source": self.T_target_source.tolist(),
            "voxel": self.voxel,
            "noise_bound": self.noise_bound,
            "source_points": len(self.source_points),
            "target_points": len(self.target_points),
            "correspondences": len(self.correspondences),
            "graph_edges": self.graph_edges,
            "clique": {
                "size": self.clique.size,
                "optimal": self.clique.optimal,
                "upper_bound": self.clique.upper_bound,
                "solver": self.clique.solver,
                "seconds": self.clique.seconds,
            },
            "inliers": len(self.inliers),
            "refit": {"rounds": self.refit_rounds, "converged": self.refit_converged},
            "icp": None
            if self.icp is None
            else {
                "iterations": self.icp.iterations,
                "converged": self.icp.converged,
                "fitness": self.icp.fitness,
                "rmse": self.icp.rmse,
            },
            "accepted": self.accepted,
            "confidence": self.confidence,
            "reason": self.reason,
            "acceptance": None if self.acceptance is None else self.acceptance.to_dict(),
            "seconds": dict(self.timings),  # the name DESIGN.md gives the JSON field
        }


class _Stages:
    """Times the pipeline's stages and reports each to the progress callback."""

    def __init__(self, progress: Progress | None) -> None:
        self.progress = progress
        self.timings: dict[str, float] = {}
        self.start = time.perf_counter()
        self.last = self.start

    def running(self, stage: str, what: str) -> Callable[[float], None] | None:
        """A progress callback for a long stage (``None`` without a progress callback).

        It reports ``stage`` with info ``"N % <what> (running)"`` at most every 5 s.
        """
        report = self.progress
        if report is None:
            return None
        last = [time.perf_counter()]

        def tick(fraction: float) -> None:
            now = time.perf_counter()
            if now - last[0] >= 5.0:
                last[0] = now
                report(stage, now - self.last, f"{100 * fraction:.0f} % {what} (running)")

        return tick

    def done(self, stage: str, info: str, seconds: float | None = None) -> None:
        """Report ``stage`` as finished.

        It took the time since the last stage ended, or ``seconds`` when a core call timed
        it (several stages of one call).
        """
        now = time.perf_counter()
        self.timings[stage] = now - self.last if seconds is None else seconds
        self.last = now
        if self.progress is not None:
            self.progress(stage, self.timings[stage], info)

    def finish(self) -> dict[str, float]:
        self.timings["total"] = time.perf_counter() - self.start
        return self.timings


def print_progress(stage: str, seconds: float, info: str) -> None:
    """A progress callback that prints one line per stage on stderr."""
    print(f"accord: {stage:<12} {seconds * 1e3:9.1f} ms  {info}", file=sys.stderr, flush=True)


def _progress(progress: bool | Progress | None) -> Progress | None:
    if progress is True:
        return print_progress
    if progress is False or progress is None:
        return None
    if not callable(progress):
        raise RegistrationError(f"progress must be a bool or a callable, got {progress!r}")
    return progress


def _cloud(data: CloudLike, what: str, drop: bool = False) -> npt.NDArray[np.float64]:
    """The points of ``data``; non-finite rows are an error, or dropped when ``drop``."""
    if isinstance(data, (str, os.PathLike)):
        data = read_point_cloud(data, drop_non_finite=drop)
    if isinstance(data, PointCloud):
        points = data.points
    else:
        points = as_points(data, what)
    if len(points) == 0:
        raise RegistrationError(f"{what} is empty")
    points = _finite_rows(points, what, drop)
    if len(points) == 0:
        raise RegistrationError(f"{what} has no finite point")
    return points


def _finite_rows(points: npt.NDArray[np.float64], what: str, drop: bool) -> npt.NDArray[np.float64]:
    """``points`` without its non-finite rows when ``drop``.

    Without ``drop``, ``points`` if every row is finite, else a ``RegistrationError`` naming
    the first bad row.
    """
    ok = np.isfinite(points).all(axis=1)
    if ok.all():
        return points
    if drop:
        return points[ok]
    bad = np.flatnonzero(~ok)
    raise RegistrationError(
        f"{what} row {int(bad[0])} is not finite ({len(bad)} such rows; pass "
        "drop_non_finite=True, or --drop-invalid to `accord register`, to skip them)"
    )


def _positive(value: object, what: str, allow_none: bool = False) -> float | None:
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise RegistrationError(f"{what} must be a positive number, got {value!r}")
    v = float(value)
    if not (v > 0.0 and math.isfinite(v)):
        raise RegistrationError(f"{what} must be a positive finite number, got {value!r}")
    return v


def auto_voxel(points: npt.ArrayLike, target_points: int = AUTO_VOXEL_POINTS) -> float:
    """A voxel size that down-samples ``points`` to about ``target_points`` points.

    Starts from the bounding-box diagonal / 100 and corrects by the square root of the
    count ratio (down-sampled scans are surfaces, so counts scale as ``v^-2``), three times,
    then rounds to two significant digits so that the choice is readable and stable. A cloud
    of at most ``target_points`` points needs no down-sampling: its voxel is then the median
    nearest-neighbour spacing, so that it keeps most of its points (rather than a voxel that
    shrinks without end as the count correction chases points the cloud does not have).

    Example
    -------
    >>> import numpy as np, accord
    >>> g = np.stack(np.meshgrid(np.linspace(0, 1, 300), np.linspace(0, 1, 300)), -1)
    >>> plane = np.c_[g.reshape(-1, 2), np.zeros(300 * 300)]
    >>> v = accord.auto_voxel(plane, 2500)
    >>> 1500 < len(accord.voxel_downsample(plane, v)) < 4000
    True
    """
    p = as_points(points, "points")
    if len(p) == 0:
        raise RegistrationError("cannot choose a voxel size for an empty cloud")
    if target_points < 10:
        raise RegistrationError(f"target_points must be >= 10, got {target_points}")
    diag = float(np.linalg.norm(p.max(axis=0) - p.min(axis=0)))
    if not (diag > 0.0 and math.isfinite(diag)):
        raise RegistrationError(
            "cannot choose a voxel size: the points are all equal or not finite"
        )
    if len(p) <= target_points:
        return _spacing_voxel(p, diag)
    v = diag / 100.0
    for _ in range(3):
        n = len(voxel_downsample(p, v))
        v *= math.sqrt(n / target_points)
    return _round2(v)


def _round2(v: float) -> float:
    digits = 1 - math.floor(math.log10(v))
    return float(round(v, digits))


def _spacing_voxel(p: npt.NDArray[np.float64], diag: float) -> float:
    """For a cloud already smaller than the aim: its median nearest-neighbour spacing.

    Down-sampling at the spacing keeps most points, while the normal (``2 v``) and feature
    (``5 v``) neighbourhoods still hold several neighbours each.
    """
    from scipy.spatial import cKDTree

    d, _ = cKDTree(p).query(p, k=2)
    gaps = d[:, 1][d[:, 1] > 0.0]
    spacing = float(np.median(gaps)) if len(gaps) else diag
    return _round2(min(spacing, diag))


def _extent(p: npt.NDArray[np.float64]) -> float:
    return float(np.linalg.norm(p.max(axis=0) - p.min(axis=0)))


def pair_voxel(
    source: npt.ArrayLike, target: npt.ArrayLike, target_points: int = AUTO_VOXEL_POINTS
) -> float:
    """The voxel :func:`register` uses by default: one size that suits both clouds.

    The features of the two clouds must be computed at the same radii, so the voxel is
    shared: the smaller of the two clouds' :func:`auto_voxel`, but no less than half the
    larger one (the other cloud then has at most about ``4 target_points`` points).

    Raises
    ------
    RegistrationError
        When the bounding-box diagonals differ by more than :data:`MAX_EXTENT_RATIO` (the
        message names both: mixed units, or clouds that cannot overlap), or a cloud is
        empty or has all points equal.

    Example
    -------
    >>> import accord
    >>> from accord.registration import pair_voxel
    >>> source, target, _ = accord.synthetic_scene(8000, seed=0)
    >>> pair_voxel(source, target) == accord.auto_voxel(source)
    True
    >>> try:
    ...     pair_voxel(source, target / 1000)
    ... except accord.RegistrationError as e:
    ...     print(str(e)[:48])
    the source extent 2.582 and the target extent 0.
    """
    p, q = as_points(source, "source"), as_points(target, "target")
    for what, pts in (("source", p), ("target", q)):
        if len(pts) == 0:
            raise RegistrationError(f"{what} is empty")
    ep, eq = _extent(p), _extent(q)
    for what, e in (("source", ep), ("target", eq)):
        if not (e > 0.0 and math.isfinite(e)):
            raise RegistrationError(f"cannot choose a voxel size: the {what} points are all equal")
    ratio = max(ep, eq) / min(ep, eq)
    if ratio > MAX_EXTENT_RATIO:
        raise RegistrationError(
            f"the source extent {ep:.4g} and the target extent {eq:.4g} (bounding-box "
            f"diagonals) differ by a factor {ratio:.3g}, more than {MAX_EXTENT_RATIO:g}: are "
            "they in the same units? Give voxel= to register them anyway"
        )
    vp, vq = auto_voxel(p, target_points), auto_voxel(q, target_points)
    return max(min(vp, vq), 0.5 * max(vp, vq))


@dataclass(frozen=True)
class _Refit:
    """The consensus refit's outcome: transform, inliers, rounds, whether a fixed point held."""

    T: npt.NDArray[np.float64]
    inliers: npt.NDArray[np.int64]
    rounds: int
    converged: bool


def _consensus(
    src: npt.NDArray[np.float64],
    dst: npt.NDArray[np.float64],
    T: npt.NDArray[np.float64],
    bound: float,
    max_rounds: int = 30,
) -> _Refit:
    """Refit on the associations within ``bound`` of ``T`` until that set is stable.

    Each round selects the inliers of the current transform and refits on them; the refit
    has converged when a round selects the set it was fitted on (a fixed point). A sequence
    that returns to an earlier set (a cycle) or runs out of rounds has not: then the largest
    set met (the first of equal size) is refitted and returned, and ``converged`` is false.
    (The core's ``registration::consensus_refit``, which :func:`_solve` runs in the core.)
    """
    r = _core.consensus_refit(
        np.ascontiguousarray(src, dtype=np.float64),
        np.ascontiguousarray(dst, dtype=np.float64),
        np.ascontiguousarray(T, dtype=np.float64),
        float(bound),
        int(max_rounds),
    )
    return _Refit(r["T"], r["inliers"], r["rounds"], r["converged"])


def _solve(
    src: npt.NDArray[np.float64],
    dst: npt.NDArray[np.float64],
    pairs: npt.NDArray[np.int64] | None,
    noise_bound: float,
    *,
    min_distance: float,
    solver: str,
    time_limit: float | None,
    refine: bool,
    threads: int | None,
    stages: _Stages,
) -> tuple[_Refit, CliqueResult, int]:
    """The graph, clique, transform and refit, as one call of the core's pipeline.

    That is ``accord_core::registration::solve_correspondences``; its stages are reported
    when it returns.
    """
    if not isinstance(solver, str):
        raise SolverSettingError(f"solver must be a name (str), got {type(solver).__name__}")
    out = _core.solve_correspondences(
        np.ascontiguousarray(src, dtype=np.float64),
        np.ascontiguousarray(dst, dtype=np.float64),
        None if pairs is None else np.ascontiguousarray(pairs, dtype=np.int64),
        float(noise_bound),
        _nonneg(min_distance, "min_distance"),
        solver,
        {},
        _time_limit(time_limit),
        bool(refine),
        threads,
        stages.running("graph", "of the pairs tested"),
    )
    raw = out["clique"]
    clique = CliqueResult(vertices=np.array(raw.pop("vertices"), dtype=np.int64), **raw)
    seconds = out["seconds"]
    n, m = len(src), out["graph_edges"]
    density = 2.0 * m / (n * (n - 1)) if n > 1 else 0.0
    stages.done(
        "graph", f"{n:,} associations, {m:,} edges (density {density:.4f})", seconds["graph"]
    )
    status = "optimal" if clique.optimal else f"not proven (upper bound {clique.upper_bound})"
    stages.done(
        "clique", f"{clique.size} associations, {clique.solver}, {status}", seconds["clique"]
    )
    refit = _Refit(out["T"], out["inliers"], out["refit_rounds"], out["refit_converged"])
    status = "fixed point" if refit.converged else "no fixed point"
    stages.done(
        "estimate",
        f"{len(refit.inliers)} inliers within {noise_bound:g} "
        f"(refit: {refit.rounds} rounds, {status})",
        seconds["estimate"],
    )
    return refit, clique, m


def _accept(
    src: npt.NDArray[np.float64],
    dst: npt.NDArray[np.float64],
    pairs: npt.NDArray[np.int64] | None,
    T: npt.NDArray[np.float64],
    inliers: npt.NDArray[np.int64],
    clique: CliqueResult,
    noise_bound: float,
    *,
    min_distance: float,
    alpha: float,
    stages: _Stages,
) -> Acceptance:
    """The accept/reject decision of :mod:`accord.acceptance`, timed as the "accept" stage."""
    a = _alpha(alpha)
    decision = assess(
        src,
        dst,
        T,
        inliers,
        clique.vertices,
        noise_bound,
        endpoints=pairs,
        min_distance=min_distance,
        alpha=a,
    )
    verdict = "accepted" if decision.accepted else "REJECTED"
    stages.done(
        "accept",
        f"{verdict}: {decision.agreeing} agree, {decision.needed} needed "
        f"(null cliques {', '.join(map(str, decision.null_cliques))}; "
        f"p = {decision.p_value:.2g}, alpha = {a:g})",
    )
    return decision


def _alpha(alpha: object) -> float:
    if isinstance(alpha, bool) or not isinstance(alpha, (int, float, np.floating, np.integer)):
        raise RegistrationError(f"alpha must be a number in (0, 1), got {alpha!r}")
    a = float(alpha)
    if not (0.0 < a < 1.0):
        raise RegistrationError(f"alpha must be in (0, 1), got {alpha!r}")
    return a


def register_correspondences(
    src_pts: npt.ArrayLike,
    dst_pts: npt.ArrayLike,
    noise_bound: float,
    *,
    min_distance: float = 0.0,
    solver: str = "exact",
    time_limit: float | None = 10.0,
    refine: bool = True,
    alpha: float = ALPHA,
    threads: int | None = None,
    progress: bool | Progress | None = None,
    drop_non_finite: bool = False,
) -> Registration:
    """Register from putative correspondences ``src_pts[i] <-> dst_pts[i]`` (many outliers).

    The TEASER++ use case: the consistency graph of the associations, its maximum clique,
    the rigid transform of the clique, then the consensus refinement of the module docs.

    Parameters
    ----------
    src_pts, dst_pts : array_like of float, shape (n, 3)
        The associated points, ``n >= 3``.
    noise_bound : float
        β: an inlier's residual ``|R p + t - q|`` is at most β, so two inliers' distances
        differ by at most ``2 β`` (the graph's threshold).
    min_distance : float, default 0.0
        Pairs closer than this in either cloud are not edges.
    solver : str, default "exact"
        Any of :func:`accord.solvers`.
    time_limit : float or None, default 10.0
        Seconds for the consistency graph and the clique search together. The graph must be
        complete within it (else :class:`TimeLimitError`); the clique search gets the rest,
        and on time-out the best clique found is used and ``clique.optimal`` is false.
    refine : bool, default True
        GNC-TLS on all associations, started from the clique's transform, before the
        consensus refit.
    alpha : float, default 1e-3
        The false-acceptance probability of the accept/reject test
        (:mod:`accord.acceptance`): ``accepted`` is false unless associations without any
        alignment would agree as much with probability at most ``alpha``.
    threads : int, optional
        Worker threads (default: all cores). The transform does not depend on it.
    progress : bool or callable, optional
        ``True`` prints one line per stage on stderr; a callable gets
        ``(stage, seconds, info)``. A long graph stage also reports every 5 s while it
        runs, with ``info`` ending in ``"(running)"``.
    drop_non_finite : bool, default False
        Skip the correspondences with a NaN or infinite coordinate (on either side) instead
        of raising; the rest keep their order (the CLI's ``--drop-invalid``).

    Returns
    -------
    Registration

    Raises
    ------
    RegistrationError
        Fewer than 3 consistent associations, a degenerate (collinear) consistent set,
        empty input, NaN or infinite coordinates.
    ConsistencyError, GeometryError, SolverSettingError
        Mismatched shapes or bad settings.
    TimeLimitError
        The consistency graph was not complete within ``time_limit``.

    Example
    -------
    >>> import numpy as np, accord
    >>> rng = np.random.default_rng(1)
    >>> src = rng.uniform(-1, 1, (200, 3))
    >>> dst = src + [0.5, 0.0, 0.0]
    >>> dst[:120] = rng.uniform(-1, 1, (120, 3))          # 60 % outliers
    >>> r = accord.register_correspondences(src, dst, noise_bound=0.01)
    >>> r.clique.size, (np.round(r.T_target_source[:3, 3], 6) + 0.0).tolist()  # no -0.0
    (80, [0.5, 0.0, 0.0])
    """
    progress_fn = _progress(progress)
    stages = _Stages(progress_fn)
    p = src_pts.points if isinstance(src_pts, PointCloud) else as_points(src_pts, "src_pts")
    q = dst_pts.points if isinstance(dst_pts, PointCloud) else as_points(dst_pts, "dst_pts")
    if p.shape != q.shape:
        raise RegistrationError(
            f"src_pts and dst_pts must have the same shape, got {p.shape} and {q.shape}"
        )
    if len(p) == 0:
        raise RegistrationError("src_pts is empty")
    if drop_non_finite:
        ok = np.isfinite(p).all(axis=1) & np.isfinite(q).all(axis=1)
        p, q = p[ok], q[ok]
    else:
        p, q = _finite_rows(p, "src_pts", False), _finite_rows(q, "dst_pts", False)
    if len(p) < 3:
        raise RegistrationError(f"at least 3 correspondences are needed, got {len(p)}")
    beta = _positive(noise_bound, "noise_bound")
    assert beta is not None
    refit, clique, m = _solve(
        p,
        q,
        None,
        beta,
        min_distance=min_distance,
        solver=solver,
        time_limit=time_limit,
        refine=refine,
        threads=threads,
        stages=stages,
    )
    decision = _accept(
        p,
        q,
        None,
        refit.T,
        refit.inliers,
        clique,
        beta,
        min_distance=min_distance,
        alpha=alpha,
        stages=stages,
    )
    idx = np.arange(len(p), dtype=np.int64)
    return Registration(
        T_target_source=refit.T,
        correspondences=np.stack([idx, idx], axis=1),
        source_points=p,
        target_points=q,
        inliers=refit.inliers,
        clique=clique,
        graph_edges=m,
        noise_bound=beta,
        voxel=None,
        timings=stages.finish(),
        refit_rounds=refit.rounds,
        refit_converged=refit.converged,
        accepted=decision.accepted,
        confidence=decision.confidence,
        reason=decision.reason,
        acceptance=decision,
    )


Point3 = tuple[float, float, float]
Viewpoint = Union[Point3, tuple[Point3, Point3], "npt.ArrayLike", None]


def _viewpoints(viewpoint: Viewpoint) -> tuple[Point3 | None, Point3 | None]:
    if viewpoint is None:
        return None, None
    a = np.asarray(viewpoint, dtype=np.float64)
    if a.shape == (3,):
        a = np.stack([a, a])
    if a.shape != (2, 3) or not np.isfinite(a).all():
        raise RegistrationError(
            f"viewpoint must be None, a finite (x, y, z) or a pair of them, got {viewpoint!r}"
        )
    s, t = a.tolist()
    return (s[0], s[1], s[2]), (t[0], t[1], t[2])


def register(
    source: CloudLike,
    target: CloudLike,
    *,
    voxel: float | None = None,
    noise_bound: float | None = None,
    k: int = 1,
    mutual: bool = True,
    ratio: float | None = None,
    normal_neighbors: int = 30,
    feature_neighbors: int = 100,
    viewpoint: Viewpoint = (0.0, 0.0, 0.0),
    min_distance: float = 0.0,
    solver: str = "exact",
    time_limit: float | None = 10.0,
    refine: bool = True,
    icp: bool = False,
    alpha: float = ALPHA,
    threads: int | None = None,
    progress: bool | Progress | None = None,
    drop_non_finite: bool = False,
) -> Registration:
    """Register two point clouds by FPFH correspondences and a maximum clique.

    Parameters
    ----------
    source, target : PointCloud, array_like of shape (n, 3), or path
        The clouds (a path is read with :func:`accord.read_point_cloud`). Each should be in
        its sensor's frame (the origin is the viewpoint the normals face).
    voxel : float, optional
        Down-sampling voxel size; the feature radii are ``2 v`` (normals) and ``5 v``
        (FPFH). Default: :func:`pair_voxel` of the two clouds (about 4,000 points each;
        an error when their extents differ by more than :data:`MAX_EXTENT_RATIO`).
    noise_bound : float, optional
        β of the consistency graph (see :func:`register_correspondences`). Default ``voxel``.
    k, mutual, ratio
        Candidate generation, as in :func:`accord.match_features`: the ``k`` nearest
        target descriptors of each source descriptor, kept if mutual and/or passing the
        ratio test. Default: mutual nearest neighbours.
    normal_neighbors, feature_neighbors : int
        Caps on the neighbours of the normal and FPFH neighbourhoods (Open3D's hybrid
        search; defaults 30 and 100).
    viewpoint : (x, y, z), a pair of them, or None
        Where each scan was taken from, in its own frame: normals are flipped to face it.
        Default the origin (clouds in their sensor's frame). Give ``(source_vp, target_vp)``
        for clouds in other frames. ``None`` leaves the signs as the eigen solver gives
        them (as Open3D does); FPFH depends on them, so consistent orientation matters: it
        is what makes the hard bunny pairs (bun090→bun000, bun180→bun270) succeed.
    min_distance, solver, time_limit, refine, alpha, threads, progress
        As in :func:`register_correspondences`.
    icp : bool, default False
        Finish with point-to-plane ICP on the down-sampled clouds (correspondences within
        ``2 voxel``).
    drop_non_finite : bool, default False
        Skip points with a NaN or infinite coordinate (files are read with
        ``drop_non_finite=True``, arrays filtered) instead of raising (the CLI's
        ``--drop-invalid``).

    Returns
    -------
    Registration

    Raises
    ------
    RegistrationError
        An empty cloud, NaN/infinite coordinates, a cloud too sparse for normals at this
        voxel size, or no consistent set of 3 correspondences.
    PointCloudFormatError, OSError
        An unreadable file.
    TimeLimitError
        The consistency graph was not complete within ``time_limit``.

    Example
    -------
    >>> import accord
    >>> source, target, T_gt = accord.synthetic_scene(seed=3)
    >>> r = accord.register(source, target)
    >>> accord.rotation_error_deg(r.T_target_source, T_gt) < 2.0
    True
    """
    progress_fn = _progress(progress)
    stages = _Stages(progress_fn)
    P = _cloud(source, "source", bool(drop_non_finite))
    Q = _cloud(target, "target", bool(drop_non_finite))
    stages.done("read", f"source {len(P):,} points, target {len(Q):,} points")
    v = pair_voxel(P, Q) if voxel is None else _positive(voxel, "voxel")
    assert v is not None
    beta = v if noise_bound is None else _positive(noise_bound, "noise_bound")
    assert beta is not None
    ps = voxel_downsample(P, v)
    pt = voxel_downsample(Q, v)
    stages.done("downsample", f"voxel {v:g}: source {len(ps):,}, target {len(pt):,} points")
    vs, vt = _viewpoints(viewpoint)
    ns = estimate_normals(ps, k=normal_neighbors, radius=2.0 * v, viewpoint=vs, threads=threads)
    nt = estimate_normals(pt, k=normal_neighbors, radius=2.0 * v, viewpoint=vt, threads=threads)
    oks, okt = np.isfinite(ns).all(axis=1), np.isfinite(nt).all(axis=1)
    ps, ns, pt, nt = ps[oks], ns[oks], pt[okt], nt[okt]
    for what, pts in (("source", ps), ("target", pt)):
        if len(pts) < 3:
            raise RegistrationError(
                f"{what}: {len(pts)} points have a normal at voxel {v:g} (radius {2 * v:g}); "
                "the cloud is too sparse for this voxel size"
            )
    stages.done("normals", f"source {len(ps):,}, target {len(pt):,} points with normals")
    fs = fpfh(ps, ns, radius=5.0 * v, max_neighbors=feature_neighbors, threads=threads)
    ft = fpfh(pt, nt, radius=5.0 * v, max_neighbors=feature_neighbors, threads=threads)
    stages.done("features", f"FPFH radius {5 * v:g}")
    pairs = match_features(fs, ft, mutual=mutual, k=k, ratio=ratio, threads=threads)
    stages.done("matching", f"{len(pairs):,} candidate associations")
    if len(pairs) < 3:
        raise RegistrationError(
            f"only {len(pairs)} candidate associations (need 3): try a larger k, "
            "mutual=False, or another voxel size"
        )
    src, dst = ps[pairs[:, 0]], pt[pairs[:, 1]]
    refit, clique, m = _solve(
        src,
        dst,
        pairs,
        beta,
        min_distance=min_distance,
        solver=solver,
        time_limit=time_limit,
        refine=refine,
        threads=threads,
        stages=stages,
    )
    T = refit.T
    decision = _accept(
        src,
        dst,
        pairs,
        T,
        refit.inliers,
        clique,
        beta,
        min_distance=min_distance,
        alpha=alpha,
        stages=stages,
    )
    icp_result = None
    if icp:
        icp_result = refine_icp(ps, pt, T, max_distance=2.0 * v, target_normals=nt, threads=threads)
        T = icp_result.T_target_source
        stages.done(
            "icp",
            f"{icp_result.iterations} iterations, fitness {icp_result.fitness:.3f}, "
            f"rmse {icp_result.rmse:.3g}",
        )
    return Registration(
        T_target_source=T,
        correspondences=pairs,
        source_points=ps,
        target_points=pt,
        inliers=refit.inliers,
        clique=clique,
        graph_edges=m,
        noise_bound=beta,
        voxel=v,
        timings=stages.finish(),
        icp=icp_result,
        refit_rounds=refit.rounds,
        refit_converged=refit.converged,
        accepted=decision.accepted,
        confidence=decision.confidence,
        reason=decision.reason,
        acceptance=decision,
    )


def load_correspondences(path: str | os.PathLike[str]) -> npt.NDArray[np.float64]:
    """Read a correspondence file: ``.npy`` or text rows ``xs ys zs xt yt zt``.

    Raises
    ------
    GeometryError
        If the file is not a table of numbers or its rows do not hold 6 numbers.
    OSError
        If the file cannot be read.
    """
    name = os.fspath(path)
    if name.endswith(".npy"):
        try:
            data = np.load(name, allow_pickle=False)
        except ValueError as e:  # not an .npy array (or an object array)
            raise GeometryError(f"{name}: not a .npy array of numbers: {e}") from None
    else:
        try:
            data = np.loadtxt(name, dtype=np.float64, ndmin=2)
        except ValueError as e:
            raise GeometryError(f"{name}: not a table of numbers: {e}") from None
    if data.ndim != 2 or data.shape[1] != 6:
        raise GeometryError(
            f"{name}: expected rows of 6 numbers 'xs ys zs xt yt zt', got shape {data.shape}"
        )
    return np.asarray(data, dtype=np.float64)
