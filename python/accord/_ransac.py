"""RANSAC for a rigid transform from putative correspondences (the robust-fitting baseline).

The baseline of Parra Bustos et al. 2019 (Sec. 5): 3-point minimal samples, the closed-form
fit of :func:`accord.estimate_rigid`, consensus counting, the adaptive stopping rule at a
given confidence (0.99 in the paper), and a final least-squares fit on the best consensus set.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _checks, _core
from .errors import GeometryError
from .pointcloud import as_points

__all__ = ["RansacResult", "ransac"]


@dataclass(frozen=True, eq=False)
class RansacResult:
    """The outcome of :func:`ransac`.

    Attributes
    ----------
    T_target_source : numpy.ndarray of float64, shape (4, 4)
        Least-squares fit on the best consensus set.
    inliers : numpy.ndarray of int64
        Increasing indices of the pairs within ``inlier_threshold`` of ``T_target_source``.
    iterations : int
        Minimal samples drawn (those rejected by the pre-check or degenerate included).
    models : int
        Samples whose transform was fitted and its consensus counted.
    converged : bool
        Whether the confidence rule stopped the loop (False: ``max_iterations`` did).
    seconds : float
        Wall-clock time of the call.
    """

    T_target_source: npt.NDArray[np.float64]
    inliers: npt.NDArray[np.int64]
    iterations: int
    models: int
    converged: bool
    seconds: float


def ransac(
    src: npt.ArrayLike,
    dst: npt.ArrayLike,
    inlier_threshold: float,
    *,
    confidence: float = 0.99,
    max_iterations: int = 1_000_000,
    seed: int = 0,
    precheck: bool = True,
) -> RansacResult:
    """Estimate ``T_target_source`` from putative pairs by RANSAC.

    Draws 3 distinct pairs uniformly, fits their rigid transform in closed form (Arun et al.
    1987, with Umeyama's reflection guard), and counts the pairs within ``inlier_threshold``
    of it. After each larger consensus set of ``k`` of ``n`` pairs, the number of samples
    needed becomes ``ceil(log(1 - confidence) / log(1 - (k/n)^3))`` (Fischler & Bolles 1981);
    the loop stops there or at ``max_iterations``. The answer is the least-squares fit on the
    best consensus set. Deterministic given ``seed``; single-threaded.

    Parameters
    ----------
    src, dst : array-like of shape (n, 3)
        Putative pairs ``dst[i] ~ T @ src[i]``; n >= 3; many may be outliers.
    inlier_threshold : float
        Largest residual ``|R src_i + t - dst_i|`` of an inlier, in the points' units (> 0).
    confidence : float
        Probability of drawing at least one all-inlier sample, in (0, 1).
    max_iterations : int
        Most samples drawn, >= 1.
    seed : int
        Seed of the sampler, in 0..2**64-1.
    precheck : bool
        Reject a sample before fitting it when its three pairwise distances differ between the
        clouds by more than ``2 * inlier_threshold``: three inliers always pass, so the
        stopping rule is unaffected, and outlier samples skip the O(n) consensus count.

    Returns
    -------
    RansacResult

    Raises
    ------
    GeometryError
        Fewer than 3 pairs, shapes other than (n, 3) or different lengths, NaN/inf values,
        a setting out of range, or no sample with at least 3 inliers (e.g. collinear points):
        never a transform that was not found.

    Example
    -------
    >>> import numpy as np, accord
    >>> rng = np.random.default_rng(0)
    >>> src = rng.uniform(-1, 1, (200, 3))
    >>> dst = src + [0.5, 0.0, 0.0]
    >>> dst[:100] = rng.uniform(-1, 1, (100, 3))  # 50 % outliers
    >>> r = accord.ransac(src, dst, 0.01)
    >>> len(r.inliers), r.converged
    (100, True)
    >>> bool(np.allclose(r.T_target_source[:3, 3], [0.5, 0, 0], atol=1e-9))
    True
    """
    threshold = _checks.number(inlier_threshold, "inlier_threshold", GeometryError)
    if not (math.isfinite(threshold) and threshold > 0):
        raise GeometryError(f"inlier_threshold must be finite and > 0, got {inlier_threshold!r}")
    p = _checks.number(confidence, "confidence", GeometryError)
    if not 0 < p < 1:
        raise GeometryError(f"confidence must be in (0, 1), got {confidence!r}")
    if not isinstance(precheck, (bool, np.bool_)):
        raise GeometryError(f"precheck must be a bool, got {type(precheck).__name__}")
    raw = _core.ransac(
        src=as_points(src, "src"),
        dst=as_points(dst, "dst"),
        inlier_threshold=threshold,
        confidence=p,
        max_iterations=_checks.integer(max_iterations, "max_iterations", GeometryError, 1),
        seed=_checks.integer(seed, "seed", GeometryError),
        precheck=bool(precheck),
    )
    return RansacResult(**raw)
