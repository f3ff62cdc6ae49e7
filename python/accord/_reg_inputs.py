"""The inputs of a registration, checked with errors that name the problem.

Clouds (arrays, point clouds or files), correspondence files and positive settings.
"""

from __future__ import annotations

import os
from typing import Union

import numpy as np
import numpy.typing as npt

from . import _checks
from .errors import GeometryError, RegistrationError
from .pointcloud import PointCloud, as_points, read_point_cloud

__all__ = ["CloudLike", "load_correspondences"]

CloudLike = Union[PointCloud, "npt.ArrayLike", str, "os.PathLike[str]"]
"""A cloud as :func:`accord.register` takes it: points, a :class:`PointCloud` or a file."""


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
    return _checks.positive(value, what, RegistrationError)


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
