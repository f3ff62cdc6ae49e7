"""The voxel size of a registration when none is given: :func:`auto_voxel`, :func:`pair_voxel`."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from .errors import RegistrationError
from .pointcloud import as_points, voxel_downsample

__all__ = ["AUTO_VOXEL_POINTS", "MAX_EXTENT_RATIO", "auto_voxel", "pair_voxel"]

#: Down-sampled size :func:`auto_voxel` aims at for each cloud.
AUTO_VOXEL_POINTS = 4000
#: Largest ratio of the two clouds' bounding-box diagonals :func:`register` accepts without a
#: given voxel. Overlapping scans of one scene (a scan against a larger map) stay well within
#: it; a units mistake (millimetres against metres) is 1000.
MAX_EXTENT_RATIO = 10.0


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
