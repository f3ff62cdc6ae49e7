"""Rigid transforms: closed-form estimation, GNC-TLS and ICP refinement, evaluation.

Every transform is a (4, 4) float64 homogeneous matrix ``T_target_source``: it maps source
points into the target frame, ``p_target = T[:3, :3] @ p_source + T[:3, 3]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _checks, _core
from .errors import GeometryError
from .pointcloud import PointCloud, as_points

__all__ = [
    "SUCCESS_PRESETS",
    "GncResult",
    "IcpResult",
    "estimate_rigid",
    "refine_gnc",
    "refine_icp",
    "registration_success",
    "rotation_error_deg",
    "transform_points",
    "translation_error",
]

#: Success thresholds ``(max rotation error in degrees, max translation error in metres)``
#: of the registration benchmarks: 3DMatch/3DLoMatch (15°, 30 cm), outdoor LiDAR / KITTI
#: (5°, 60 cm), Stanford bunny scans (5°, 1 cm).
SUCCESS_PRESETS: dict[str, tuple[float, float]] = {
    name: (rot, trans) for name, rot, trans in _core.success_presets()
}


def _matrix(data: object, what: str) -> npt.NDArray[np.float64]:
    try:
        a = np.asarray(data, dtype=np.float64)
    except (ValueError, TypeError) as e:
        raise GeometryError(f"{what} is not a (4, 4) matrix of numbers: {e}") from None
    if a.shape != (4, 4):
        raise GeometryError(f"{what} must be a (4, 4) matrix, got shape {a.shape}")
    return np.ascontiguousarray(a)


def _homogeneous(data: object, what: str) -> npt.NDArray[np.float64]:
    """A (4, 4) transform, or a (3, 3) rotation completed with a zero translation."""
    a = np.asarray(data, dtype=np.float64)
    if a.shape == (3, 3):
        t = np.eye(4)
        t[:3, :3] = a
        return t
    return _matrix(a, what)


def _cloud_points(cloud: PointCloud | npt.ArrayLike, what: str) -> npt.NDArray[np.float64]:
    return as_points(cloud.points if isinstance(cloud, PointCloud) else cloud, what)


def estimate_rigid(
    src: npt.ArrayLike, dst: npt.ArrayLike, weights: npt.ArrayLike | None = None
) -> npt.NDArray[np.float64]:
    """The rigid transform minimising ``sum_i w_i |R src_i + t - dst_i|^2``.

    Closed form by SVD (Arun et al. 1987) with Umeyama's reflection guard (1991), so the
    rotation always has determinant +1.

    Parameters
    ----------
    src, dst : array-like of shape (n, 3)
        Corresponding points, ``dst[i] ~ T @ src[i]``; n >= 3.
    weights : array-like of shape (n,), optional
        Positive weights. Default: all ones.

    Returns
    -------
    numpy.ndarray of float64, shape (4, 4)
        ``T_target_source``.

    Raises
    ------
    GeometryError
        For fewer than 3 pairs, mismatched lengths, non-finite values, a non-positive weight,
        or coincident/collinear points (the rotation is then undetermined).

    Example
    -------
    >>> import numpy as np, accord
    >>> src = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    >>> T = accord.estimate_rigid(src, src + [1, 2, 3])
    >>> bool(np.allclose(T[:3, 3], [1, 2, 3])), bool(np.allclose(T[:3, :3], np.eye(3)))
    (True, True)
    """
    w = None
    if weights is not None:
        w = np.ascontiguousarray(np.asarray(weights, dtype=np.float64))
        if w.ndim != 1:
            raise GeometryError(f"weights must have shape (n,), got {w.shape}")
    return _core.estimate_rigid(as_points(src, "src"), as_points(dst, "dst"), w)


@dataclass(frozen=True, eq=False)
class GncResult:
    """The outcome of :func:`refine_gnc`.

    Attributes
    ----------
    T_target_source : numpy.ndarray of float64, shape (4, 4)
    inliers : numpy.ndarray of int64
        Increasing indices of the pairs with residual <= ``noise_bound``.
    weights : numpy.ndarray of float64, shape (n,)
        Final GNC weights in [0, 1].
    iterations : int
    converged : bool
        False if ``max_iterations`` ended the loop.
    cost : float
        The truncated least-squares cost ``sum_i min(r_i^2, noise_bound^2)``.
    seconds : float
    """

    T_target_source: npt.NDArray[np.float64]
    inliers: npt.NDArray[np.int64]
    weights: npt.NDArray[np.float64]
    iterations: int
    converged: bool
    cost: float
    seconds: float


def refine_gnc(
    src: npt.ArrayLike,
    dst: npt.ArrayLike,
    T0: npt.ArrayLike | None = None,
    *,
    noise_bound: float,
    gnc_factor: float = 1.4,
    max_iterations: int = 100,
    cost_threshold: float = 1e-6,
    warm_start_bound: float = 5.0,
) -> GncResult:
    """Robustly refine a rigid transform on putative correspondences (GNC-TLS).

    Graduated non-convexity with a truncated-least-squares cost (Yang et al., RA-L 2020;
    the TEASER++ schedule): ``mu`` starts at ``c^2 / (2 r_max^2 - c^2)`` and grows by
    ``gnc_factor``; the loop stops when the weighted cost changes by less than
    ``cost_threshold * c^2``, or the weights are binary and unchanged. A final
    least-squares fit uses the pairs within ``noise_bound``. With a start ``T0``, pairs
    farther than ``warm_start_bound * noise_bound`` from its prediction start with weight 0,
    so a good start survives heavy outlier rates.

    Parameters
    ----------
    src, dst : array-like of shape (n, 3)
        Putative pairs ``dst[i] ~ T @ src[i]``; many may be outliers.
    T0 : array-like of shape (4, 4), optional
        Start (e.g. from a maximum clique). Default: least squares on all pairs.
    noise_bound : float
        ``c``: the largest inlier residual, in the points' units (required).
    gnc_factor : float
        Growth of ``mu`` per iteration, > 1.
    max_iterations : int
        At least 1.
    cost_threshold : float
        Relative convergence threshold, >= 0.
    warm_start_bound : float
        In noise bounds, > 1 (``math.inf``: ignore ``T0`` beyond the first residuals).

    Returns
    -------
    GncResult

    Raises
    ------
    GeometryError
        For bad input or settings, or if the kept pairs do not determine a transform.

    Example
    -------
    >>> import numpy as np, accord
    >>> rng = np.random.default_rng(0)
    >>> src = rng.uniform(-1, 1, (100, 3))
    >>> dst = src + [0.5, 0.0, 0.0]
    >>> dst[:30] = rng.uniform(-1, 1, (30, 3))  # 30 % outliers
    >>> r = accord.refine_gnc(src, dst, noise_bound=0.01)
    >>> len(r.inliers), bool(np.allclose(r.T_target_source[:3, 3], [0.5, 0, 0], atol=1e-9))
    (70, True)
    """
    t0 = None if T0 is None else _matrix(T0, "T0")
    raw = _core.refine_gnc(
        src=as_points(src, "src"),
        dst=as_points(dst, "dst"),
        t0=t0,
        noise_bound=float(noise_bound),
        gnc_factor=float(gnc_factor),
        max_iterations=_checks.integer(max_iterations, "max_iterations", GeometryError),
        cost_threshold=float(cost_threshold),
        warm_start_bound=float(warm_start_bound),
    )
    return GncResult(**raw)


@dataclass(frozen=True, eq=False)
class IcpResult:
    """The outcome of :func:`refine_icp`.

    Attributes
    ----------
    T_target_source : numpy.ndarray of float64, shape (4, 4)
    method : {"point_to_plane", "point_to_point"}
    iterations : int
    converged : bool
        Whether the increments fell below the tolerances before ``max_iterations``.
    correspondences : int
        Source points with a target point within ``max_distance`` at the result.
    fitness : float
        ``correspondences / len(source)``.
    rmse : float
        Root mean square distance of those correspondences.
    seconds : float
    """

    T_target_source: npt.NDArray[np.float64]
    method: str
    iterations: int
    converged: bool
    correspondences: int
    fitness: float
    rmse: float
    seconds: float


def refine_icp(
    source: PointCloud | npt.ArrayLike,
    target: PointCloud | npt.ArrayLike,
    T0: npt.ArrayLike | None = None,
    *,
    max_distance: float,
    target_normals: npt.ArrayLike | None = None,
    max_iterations: int = 50,
    rotation_tolerance: float = 1e-5,
    translation_tolerance: float = 1e-5,
    threads: int | None = None,
) -> IcpResult:
    """Refine ``T_target_source`` by iterative closest point on full clouds.

    Point-to-plane (Chen & Medioni 1992, linearised as Low 2004) when target normals are
    given, point-to-point (Besl & McKay 1992) otherwise; nearest neighbours from a k-d tree,
    queried in parallel.

    Parameters
    ----------
    source, target : PointCloud or array-like of shape (n, 3)
    T0 : array-like of shape (4, 4), optional
        Start. Default: identity.
    max_distance : float
        Correspondences farther than this are ignored (required; may be ``math.inf``).
    target_normals : array-like of shape (m, 3), optional
        Unit normals of the target. Default: ``target.normals`` for a PointCloud.
    max_iterations : int
    rotation_tolerance : float
        Radians; converged when an increment is below this and ``translation_tolerance``.
    translation_tolerance : float
        In the clouds' units.
    threads : int, optional
        Worker threads. Default: all cores.

    Returns
    -------
    IcpResult

    Raises
    ------
    GeometryError
        For bad input or settings, or too few correspondences within ``max_distance``.

    Example
    -------
    >>> import numpy as np, accord
    >>> g = np.linspace(-1, 1, 30)
    >>> x, y = np.meshgrid(g, g)
    >>> target = np.stack([x.ravel(), y.ravel(), 0.2 * np.sin(3 * x.ravel()) * y.ravel()], 1)
    >>> source = target - [0.02, 0.0, 0.01]
    >>> r = accord.refine_icp(source, target, max_distance=0.1, max_iterations=200)
    >>> bool(np.allclose(r.T_target_source[:3, 3], [0.02, 0, 0.01], atol=1e-3)), r.method
    (True, 'point_to_point')
    """
    normals = target_normals
    if normals is None and isinstance(target, PointCloud):
        normals = target.normals
    raw = _core.refine_icp(
        source=_cloud_points(source, "source"),
        target=_cloud_points(target, "target"),
        t0=np.eye(4) if T0 is None else _matrix(T0, "T0"),
        target_normals=None if normals is None else as_points(normals, "target_normals"),
        max_distance=float(max_distance),
        max_iterations=_checks.integer(max_iterations, "max_iterations", GeometryError),
        rotation_tolerance=float(rotation_tolerance),
        translation_tolerance=float(translation_tolerance),
        threads=threads,
    )
    return IcpResult(**raw)


def rotation_error_deg(T_est: npt.ArrayLike, T_gt: npt.ArrayLike) -> float:
    """The angle of ``R_est^T R_gt`` in degrees, in [0, 180].

    Parameters
    ----------
    T_est, T_gt : array-like of shape (4, 4) or (3, 3)
        Transforms or rotation matrices.

    Example
    -------
    >>> import numpy as np, accord
    >>> c, s = np.cos(0.1), np.sin(0.1)
    >>> round(accord.rotation_error_deg([[c, -s, 0], [s, c, 0], [0, 0, 1]], np.eye(3)), 6)
    5.729578
    """
    re, _ = _core.transform_errors(_homogeneous(T_est, "T_est"), _homogeneous(T_gt, "T_gt"))
    return float(re)


def translation_error(T_est: npt.ArrayLike, T_gt: npt.ArrayLike) -> float:
    """The distance ``|t_est - t_gt|`` between the translations of two (4, 4) transforms.

    Example
    -------
    >>> import numpy as np, accord
    >>> T = np.eye(4)
    >>> T[:3, 3] = [3, 4, 0]
    >>> accord.translation_error(T, np.eye(4))
    5.0
    """
    _, te = _core.transform_errors(_matrix(T_est, "T_est"), _matrix(T_gt, "T_gt"))
    return float(te)


def registration_success(
    T_est: npt.ArrayLike,
    T_gt: npt.ArrayLike,
    preset: str = "3dmatch",
    *,
    max_rotation_deg: float | None = None,
    max_translation: float | None = None,
) -> bool:
    """Whether a registration succeeded: rotation and translation errors below thresholds.

    Parameters
    ----------
    T_est, T_gt : array-like of shape (4, 4)
    preset : {"3dmatch", "lidar", "bunny"}
        Named thresholds (:data:`SUCCESS_PRESETS`): 3DMatch RE < 15°, TE < 30 cm; LiDAR
        (KITTI) RE < 5°, TE < 60 cm; bunny RE < 5°, TE < 1 cm.
    max_rotation_deg, max_translation : float, optional
        Override the preset's thresholds.

    Raises
    ------
    GeometryError
        For an unknown preset or a matrix that is not rigid.

    Example
    -------
    >>> import numpy as np, accord
    >>> T = np.eye(4)
    >>> T[0, 3] = 0.2
    >>> accord.registration_success(T, np.eye(4), "lidar")
    True
    >>> accord.registration_success(T, np.eye(4), "bunny")
    False
    """
    key = preset.lower()
    if key == "kitti":
        key = "lidar"
    if key not in SUCCESS_PRESETS:
        raise GeometryError(
            f"unknown success preset {preset!r} (expected one of {sorted(SUCCESS_PRESETS)})"
        )
    rot, trans = SUCCESS_PRESETS[key]
    rot = rot if max_rotation_deg is None else float(max_rotation_deg)
    trans = trans if max_translation is None else float(max_translation)
    if not (rot > 0 and trans > 0 and math.isfinite(rot) and math.isfinite(trans)):
        raise GeometryError(f"thresholds must be finite and positive, got {rot}, {trans}")
    return bool(
        _core.registration_success(_matrix(T_est, "T_est"), _matrix(T_gt, "T_gt"), rot, trans)
    )


def transform_points(T: npt.ArrayLike, points: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """``points`` mapped by the (4, 4) transform ``T``: ``points @ R.T + t``.

    Example
    -------
    >>> import numpy as np, accord
    >>> T = np.eye(4)
    >>> T[:3, 3] = [1, 0, 0]
    >>> accord.transform_points(T, [[0, 0, 0]]).tolist()
    [[1.0, 0.0, 0.0]]
    """
    m = _matrix(T, "T")
    p = as_points(points, "points")
    return np.asarray(p @ m[:3, :3].T + m[:3, 3], dtype=np.float64)
