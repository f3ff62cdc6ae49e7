"""Point clouds: reading and writing PLY, PCD, XYZ, NPY and KITTI files; voxel down-sampling."""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any, Union, overload

import numpy as np
import numpy.typing as npt

from . import _core
from .errors import GeometryError

__all__ = [
    "PointCloud",
    "point_cloud_formats",
    "read_point_cloud",
    "voxel_downsample",
    "write_point_cloud",
]

PathLike = Union[str, "os.PathLike[str]"]


@dataclass(frozen=True, eq=False)
class PointCloud:
    """A set of 3-D points with optional per-point normals.

    Attributes
    ----------
    points : numpy.ndarray of float64, shape (n, 3)
    normals : numpy.ndarray of float64, shape (n, 3), or None
        Unit normals, if the file had them (PLY ``nx ny nz``, PCD ``normal_x ...``, XYZN).
    dropped : int
        Points skipped for NaN/infinite values when read with ``drop_non_finite=True``.
    """

    points: npt.NDArray[np.float64]
    normals: npt.NDArray[np.float64] | None = None
    dropped: int = 0

    def __len__(self) -> int:
        return int(self.points.shape[0])

    def __repr__(self) -> str:
        return f"PointCloud(n={len(self)}, normals={self.normals is not None})"


def as_points(data: object, what: str) -> npt.NDArray[np.float64]:
    """An ``(n, 3)`` array-like as a C-contiguous float64 array (private helper)."""
    try:
        a = np.asarray(data, dtype=np.float64)
    except (ValueError, TypeError) as e:
        raise GeometryError(f"{what} is not an (n, 3) array of numbers: {e}") from None
    if a.size == 0 and a.ndim <= 2:
        return np.empty((0, 3), dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 3:
        raise GeometryError(f"{what} must have shape (n, 3), got {a.shape}")
    return np.ascontiguousarray(a)


def _split(
    cloud: PointCloud | npt.ArrayLike, normals: Any, what: str
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64] | None]:
    if isinstance(cloud, PointCloud):
        if normals is None:
            normals = cloud.normals
        cloud = cloud.points
    points = as_points(cloud, what)
    return points, None if normals is None else as_points(normals, "normals")


def point_cloud_formats() -> list[str]:
    """The names ``format=`` accepts.

    Example
    -------
    >>> import accord
    >>> accord.point_cloud_formats()[:3]
    ['ply', 'ply_big_endian', 'ply_ascii']
    """
    return list(_core.point_cloud_formats())


def read_point_cloud(
    path: PathLike, *, format: str | None = None, drop_non_finite: bool = False
) -> PointCloud:
    r"""Read a point-cloud file.

    Parameters
    ----------
    path : str or os.PathLike
    format : str, optional
        One of :func:`point_cloud_formats` (for reading only the kind matters: the encoding
        is in the header). Default: from the extension: ``.ply``, ``.pcd``, ``.xyz``/``.txt``
        (x y z in the first three columns), ``.xyzn`` (x y z nx ny nz), ``.npy`` ((n, 3)
        float32/float64), ``.bin`` (KITTI float32 x y z intensity).
    drop_non_finite : bool
        Skip points with NaN/infinite values (counted in ``PointCloud.dropped``) instead of
        raising. Default False.

    Returns
    -------
    PointCloud
        Positions as float64, and normals if the file has them.

    Raises
    ------
    OSError
        If the file cannot be read, with ``filename`` set.
    PointCloudFormatError
        For an unknown format, a malformed file (the message starts with ``file:line:`` or
        ``file:byte N:``), an unsupported variant (PCD ``binary_compressed``), or a
        NaN/infinite value unless ``drop_non_finite``. The readers are strict (there is no
        lenient mode): rows or bytes beyond what the header declares (PLY elements, PCD
        ``POINTS``, the ``.npy`` shape), a PLY version other than 1.0, and a property,
        field or header keyword given twice are errors too.
    ProblemTooLargeError
        If the points do not fit in memory.

    Example
    -------
    >>> import os, tempfile, accord
    >>> path = os.path.join(tempfile.mkdtemp(), "two.xyz")
    >>> _ = open(path, "w").write("# x y z\n0 0 0\n1.5, 2, 3\n")
    >>> accord.read_point_cloud(path).points.tolist()
    [[0.0, 0.0, 0.0], [1.5, 2.0, 3.0]]
    """
    points, normals, _format, dropped = _core.read_point_cloud(
        os.fspath(path), format, bool(drop_non_finite)
    )
    return PointCloud(points, normals, dropped)


def write_point_cloud(
    path: PathLike,
    cloud: PointCloud | npt.ArrayLike,
    *,
    normals: npt.ArrayLike | None = None,
    format: str | None = None,
) -> None:
    """Write a point-cloud file that :func:`read_point_cloud` reads back unchanged.

    Parameters
    ----------
    path : str or os.PathLike
    cloud : PointCloud or array-like of shape (n, 3)
    normals : array-like of shape (n, 3), optional
        Default: ``cloud.normals`` for a :class:`PointCloud`.
    format : str, optional
        One of :func:`point_cloud_formats`. Default: from the extension (``.ply`` binary
        little-endian, ``.pcd`` binary, ``.xyz``/``.txt``, ``.xyzn``, ``.npy``, ``.bin``).
        Values are written exactly (shortest round-trip text or float64), except ``kitti``
        (float32).

    Raises
    ------
    OSError
        If the file cannot be written.
    PointCloudFormatError
        For an unknown format, or normals in a format without them (xyz, npy, kitti).
    GeometryError
        For arrays of the wrong shape.

    Example
    -------
    >>> import os, tempfile, numpy as np, accord
    >>> path = os.path.join(tempfile.mkdtemp(), "cloud.ply")
    >>> accord.write_point_cloud(path, np.eye(3))
    >>> accord.read_point_cloud(path).points.tolist()
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    """
    points, n = _split(cloud, normals, "points")
    _core.write_point_cloud(os.fspath(path), points, n, format)


@overload
def voxel_downsample(cloud: PointCloud, voxel: float) -> PointCloud: ...
@overload
def voxel_downsample(cloud: npt.ArrayLike, voxel: float) -> npt.NDArray[np.float64]: ...
def voxel_downsample(
    cloud: PointCloud | npt.ArrayLike, voxel: float
) -> PointCloud | npt.NDArray[np.float64]:
    """Replace the points of each occupied voxel by their centroid.

    Parameters
    ----------
    cloud : PointCloud or array-like of shape (n, 3)
    voxel : float
        The side of the cubic cells (in the points' units), > 0. The grid is anchored at the
        cloud's minimum corner.

    Returns
    -------
    PointCloud or numpy.ndarray
        A :class:`PointCloud` (normals averaged and re-normalised) for a PointCloud, else an
        ``(m, 3)`` float64 array; cells in lexicographic order of their grid coordinates
        (deterministic, independent of the thread count).

    Raises
    ------
    GeometryError
        For a non-positive voxel, a non-finite point, or a bad shape.

    Complexity
    ----------
    O(n log n); the GIL is released and large clouds use several threads.

    Example
    -------
    >>> import accord
    >>> accord.voxel_downsample([[0, 0, 0], [0.2, 0, 0], [1.5, 0, 0]], 1.0).tolist()
    [[0.1, 0.0, 0.0], [1.5, 0.0, 0.0]]
    """
    points, normals = _split(cloud, None, "points")
    down, down_normals = _core.voxel_downsample(points, normals, float(voxel))
    if isinstance(cloud, PointCloud):
        return PointCloud(down, down_normals)
    return down
