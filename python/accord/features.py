"""Local geometric features: normals, FPFH descriptors and descriptor matching.

These turn two raw point clouds into candidate associations for :func:`consistency_graph`:
normals by PCA, FPFH descriptors (Rusu, Blodow & Beetz, ICRA 2009; Open3D's conventions),
then nearest neighbours in descriptor space.

Example
-------
>>> import numpy as np, accord
>>> rng = np.random.default_rng(1)
>>> xy = rng.random((2000, 2)) * 2 - 1
>>> pts = np.c_[xy, 0.3 * np.sin(2 * xy[:, 0]) * np.cos(3 * xy[:, 1])]
>>> normals = accord.estimate_normals(pts, k=20, viewpoint=(0, 0, 10))
>>> desc = accord.fpfh(pts, normals, radius=0.15)
>>> desc.shape
(2000, 33)
>>> pairs = accord.match_features(desc, desc)     # a cloud against itself
>>> bool((pairs[:, 0] == pairs[:, 1]).all()) and len(pairs) > 1900   # ties are not mutual
True
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from . import _checks, _core
from .errors import FeatureError
from .graph import ArrayLike

__all__ = ["estimate_normals", "fpfh", "match_features"]


def _array(data: object, what: str, width: int | None) -> npt.NDArray[np.float64]:
    try:
        a = np.asarray(data, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise FeatureError(f"{what} must be a numeric 2-D array: {e}") from None
    if a.ndim != 2 or (width is not None and a.shape[1] != width):
        want = f"(n, {width})" if width is not None else "(n, d)"
        raise FeatureError(f"{what} must have shape {want}, got {a.shape}")
    return np.ascontiguousarray(a)


def _count(value: object, what: str, minimum: int, maximum: int = 2**32 - 1) -> int:
    return _checks.integer(value, what, FeatureError, minimum, maximum)


def _positive(value: object, what: str) -> float:
    return _checks.positive(value, what, FeatureError)


def estimate_normals(
    points: ArrayLike,
    *,
    k: int | None = 30,
    radius: float | None = None,
    viewpoint: tuple[float, float, float] | None = (0.0, 0.0, 0.0),
    threads: int | None = None,
) -> npt.NDArray[np.float64]:
    """Estimate unit surface normals by PCA of local neighbourhoods.

    Each normal is the eigenvector of the smallest eigenvalue of the covariance of the point's
    neighbours (the total-least-squares plane), flipped to face ``viewpoint``.

    Parameters
    ----------
    points : array_like of float, shape (n, 3)
    k : int or None, default 30
        Without ``radius``: the ``k`` nearest points (the point included, ``k >= 3``). With
        ``radius``: a cap on the neighbours within it (Open3D's hybrid search); ``None``
        keeps them all.
    radius : float, optional
        Search radius (units of the points).
    viewpoint : (x, y, z) or None, default (0, 0, 0)
        Normals satisfy ``n · (viewpoint - p) >= 0`` (right for a scan taken from there);
        ``None`` leaves the sign as the eigen solver gives it.
    threads : int, optional
        Worker threads (default: all cores).

    Returns
    -------
    numpy.ndarray of float64, shape (n, 3)
        Unit normals; NaN rows for points with fewer than 3 neighbours within ``radius``
        or whose neighbours are coincident or collinear.

    Raises
    ------
    FeatureError
        Bad shape, NaN coordinates, fewer than ``k`` points, a setting out of range.

    Complexity
    ----------
    O(n (log n + k)) expected, in parallel; the GIL is released.

    Example
    -------
    >>> import numpy as np, accord
    >>> g = np.stack(np.meshgrid(np.arange(5.0), np.arange(5.0)), -1).reshape(-1, 2)
    >>> pts = np.c_[g, np.full(25, 2.0)]            # the plane z = 2
    >>> (accord.estimate_normals(pts, k=6)[0].round(6) + 0.0).tolist()
    [0.0, 0.0, -1.0]
    """
    p = _array(points, "points", 3)
    kk = None if k is None else _count(k, "k", 3 if radius is None else 2)
    r = None if radius is None else _positive(radius, "radius")
    if kk is None and r is None:
        raise FeatureError("give k, radius, or both")
    vp = None
    if viewpoint is not None:
        v = _array([viewpoint], "viewpoint", 3)[0]
        vp = (float(v[0]), float(v[1]), float(v[2]))
    return _core.estimate_normals(p, kk, r, vp, threads)


def fpfh(
    points: ArrayLike,
    normals: ArrayLike,
    *,
    radius: float,
    max_neighbors: int | None = None,
    threads: int | None = None,
) -> npt.NDArray[np.float64]:
    """Compute FPFH descriptors (33 bins), as Open3D's ``compute_fpfh_feature``.

    SPFH(p) bins the angle triples ``(θ, alpha, φ)`` of ``p`` with each neighbour within
    ``radius`` (11 bins each: θ over [-π, π], alpha and φ over [-1, 1]; each sub-histogram sums
    to 100). FPFH(p) = SPFH(p) + the neighbours' SPFHs weighted by 1 / distance² and
    rescaled to 100 per sub-histogram, so each of the three sub-histograms sums to 200.
    See ``accord_core::features::pair_features`` for the exact angle conventions.

    Parameters
    ----------
    points, normals : array_like of float, shape (n, 3)
        Points and their unit normals (e.g. from :func:`estimate_normals`).
    radius : float
        Neighbourhood radius, typically 5 x the voxel size.
    max_neighbors : int, optional
        At most this many nearest points within ``radius`` (the point included), as
        Open3D's ``KDTreeSearchParamHybrid(radius, max_nn)``.
    threads : int, optional
        Worker threads (default: all cores).

    Returns
    -------
    numpy.ndarray of float64, shape (n, 33)
        One descriptor per point; zeros for a point without neighbours.

    Raises
    ------
    FeatureError
        Bad shapes, NaN points or normals (remove points without normals first), a setting
        out of range.

    Example
    -------
    >>> import numpy as np, accord
    >>> g = np.stack(np.meshgrid(np.arange(10.0), np.arange(10.0)), -1).reshape(-1, 2)
    >>> pts = np.c_[g, np.zeros(100)]
    >>> d = accord.fpfh(pts, np.tile([0.0, 0.0, 1.0], (100, 1)), radius=1.5)
    >>> float(d[55].sum()), float(d[55, 5])          # a plane: every θ is 0
    (600.0, 200.0)
    """
    p = _array(points, "points", 3)
    n = _array(normals, "normals", 3)
    r = _positive(radius, "radius")
    mn = None if max_neighbors is None else _count(max_neighbors, "max_neighbors", 2)
    return _core.fpfh(p, n, r, mn, True, threads)


def match_features(
    desc_src: ArrayLike,
    desc_dst: ArrayLike,
    *,
    mutual: bool = True,
    k: int = 1,
    ratio: float | None = None,
    method: str = "auto",
    threads: int | None = None,
) -> npt.NDArray[np.int64]:
    """Match descriptors by nearest neighbours: candidate associations ``(s, t)``.

    For each source descriptor, its ``k`` nearest target descriptors (Euclidean), kept if

    - ``mutual``: the source is also among the ``k`` nearest sources of that target;
    - ``ratio``: (Lowe's test) the candidate's distance is below ``ratio`` times the distance
      of the ``(k+1)``-th nearest target (for ``k = 1``: best < ratio x second best).

    Parameters
    ----------
    desc_src, desc_dst : array_like of float, shape (n_src, d), (n_dst, d)
    mutual : bool, default True
    k : int, default 1
    ratio : float, optional
        In ``(0, 1]``; typical 0.8 to 0.9. Needs at least ``k + 1`` targets.
    method : {"auto", "kdtree", "brute"}, default "auto"
        ``"brute"`` is the exhaustive search (SIMD, both directions of the mutual test in one
        pass), ``"kdtree"`` (kiddo) is for ``d = 33`` (FPFH) only. ``"auto"`` is the
        exhaustive search, measured faster than the tree on FPFH. Both are exact.
    threads : int, optional
        Worker threads (default: all cores).

    Returns
    -------
    numpy.ndarray of int64, shape (m, 2)
        Rows ``(s, t)`` by source, then by rank. Use them as ``endpoints`` and to gather the
        associated points: ``src_pts[pairs[:, 0]]``, ``dst_pts[pairs[:, 1]]``.

    Raises
    ------
    FeatureError
        Different widths, NaN values, an empty set, a setting out of range.

    Example
    -------
    >>> import accord
    >>> accord.match_features([[0.0, 0.0], [10.0, 10.0]], [[9.0, 9.0], [1.0, 0.0]]).tolist()
    [[0, 1], [1, 0]]
    """
    a = _array(desc_src, "desc_src", None)
    b = _array(desc_dst, "desc_dst", None)
    kk = _count(k, "k", 1)
    q = None
    if ratio is not None:
        q = _positive(ratio, "ratio")
        if q > 1.0:
            raise FeatureError(f"ratio must be in (0, 1], got {ratio!r}")
    if method not in ("auto", "kdtree", "brute"):
        raise FeatureError(f"method must be 'auto', 'kdtree' or 'brute', got {method!r}")
    pairs, _ = _core.match_features(a, b, kk, bool(mutual), q, method, threads)
    return pairs
