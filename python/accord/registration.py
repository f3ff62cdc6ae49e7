"""Global point-cloud registration by maximum clique.

:func:`register` takes two clouds, :func:`register_correspondences` putative
correspondences.

The pipeline runs in the core, as one call (``accord_core::registration::register`` and
``solve_correspondences``, the same pipeline Rust programs call; see
``crates/accord-core/examples/register.rs``); this module adds reading, the automatic voxel,
the accept/reject test of :mod:`accord.acceptance` and the progress lines, which come when the
core returns. Its stages are public functions too, so any one can be run or swapped alone:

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

from dataclasses import dataclass, field
from typing import Any, Union

import numpy as np
import numpy.typing as npt

from . import _core
from ._reg_inputs import CloudLike, _cloud, _finite_rows, _positive, load_correspondences
from ._stages import Progress, _progress, _Stages
from ._voxel_size import MAX_EXTENT_RATIO, auto_voxel, pair_voxel
from .acceptance import ALPHA, Acceptance, assess
from .clique import CliqueResult, _time_limit
from .consistency import _nonneg
from .errors import FeatureError, RegistrationError, SolverSettingError
from .features import _count
from .features import _positive as _features_positive
from .geometry import IcpResult
from .pointcloud import PointCloud, as_points

__all__ = [
    "MAX_EXTENT_RATIO",
    "Registration",
    "auto_voxel",
    "load_correspondences",
    "pair_voxel",
    "register",
    "register_correspondences",
]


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
        src=np.ascontiguousarray(src, dtype=np.float64),
        dst=np.ascontiguousarray(dst, dtype=np.float64),
        endpoints=None if pairs is None else np.ascontiguousarray(pairs, dtype=np.int64),
        noise_bound=float(noise_bound),
        min_distance=_nonneg(min_distance, "min_distance"),
        solver=solver,
        settings={},
        time_limit=_time_limit(time_limit),
        refine=bool(refine),
        threads=threads,
        progress=stages.running("graph", "of the pairs tested"),
    )
    return _solved(out, len(src), noise_bound, stages)


def _solved(
    out: dict[str, Any], n: int, noise_bound: float, stages: _Stages
) -> tuple[_Refit, CliqueResult, int]:
    """The core solve's dict as (refit, clique, edges), its stages reported to ``stages``."""
    raw = out["clique"]
    clique = CliqueResult(vertices=np.array(raw.pop("vertices"), dtype=np.int64), **raw)
    seconds = out["seconds"]
    m = out["graph_edges"]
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
    if not isinstance(solver, str):
        raise SolverSettingError(f"solver must be a name (str), got {type(solver).__name__}")
    ratio_ = None
    if ratio is not None:
        ratio_ = _features_positive(ratio, "ratio")
        if ratio_ > 1.0:
            raise FeatureError(f"ratio must be in (0, 1], got {ratio!r}")
    out = _core.register_clouds(
        source=P,
        target=Q,
        voxel=v,
        noise_bound=beta,
        k=_count(k, "k", 1),
        mutual=bool(mutual),
        ratio=ratio_,
        normal_neighbors=_count(normal_neighbors, "k", 2),
        feature_neighbors=_count(feature_neighbors, "max_neighbors", 2),
        viewpoints=_viewpoints(viewpoint),
        min_distance=_nonneg(min_distance, "min_distance"),
        solver=solver,
        settings={},
        time_limit=_time_limit(time_limit),
        refine=bool(refine),
        icp=bool(icp),
        threads=threads,
        progress=stages.running("graph", "of the pairs tested"),
    )
    seconds = out["seconds"]
    ps, pt = out["source_points"], out["target_points"]
    n_ps, n_pt = out["downsampled"]
    stages.done(
        "downsample",
        f"voxel {v:g}: source {n_ps:,}, target {n_pt:,} points",
        seconds["downsample"],
    )
    stages.done(
        "normals",
        f"source {len(ps):,}, target {len(pt):,} points with normals",
        seconds["normals"],
    )
    stages.done("features", f"FPFH radius {5 * v:g}", seconds["features"])
    pairs = out["correspondences"]
    stages.done("matching", f"{len(pairs):,} candidate associations", seconds["matching"])
    src, dst = ps[pairs[:, 0]], pt[pairs[:, 1]]
    refit, clique, m = _solved(out["solve"], len(pairs), beta, stages)
    decision = _accept(
        src,
        dst,
        pairs,
        refit.T,
        refit.inliers,
        clique,
        beta,
        min_distance=min_distance,
        alpha=alpha,
        stages=stages,
    )
    T = out["T"]
    icp_result = None
    if out["icp"] is not None:
        icp_result = IcpResult(**out["icp"])
        stages.done(
            "icp",
            f"{icp_result.iterations} iterations, fitness {icp_result.fitness:.3f}, "
            f"rmse {icp_result.rmse:.3g}",
            seconds["icp"],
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
