"""Random graphs with known answers, for tests, demos and benchmarks."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ._convert import as_index
from .errors import GeometryError, InvalidGraphError
from .graph import Graph

__all__ = ["PlantedClique", "SyntheticScene", "random_consistency_graph", "synthetic_scene"]


class PlantedClique(NamedTuple):
    """A graph together with the clique planted in it.

    Attributes
    ----------
    graph : Graph
    clique : numpy.ndarray of int64
        The planted vertices, sorted.
    """

    graph: Graph
    clique: npt.NDArray[np.int64]


def random_consistency_graph(
    n: int = 1000,
    inlier_ratio: float = 0.05,
    density: float = 0.01,
    seed: int | None = None,
) -> PlantedClique:
    """A random graph shaped like the consistency graph of a registration problem.

    Of ``n`` candidate associations, ``round(inlier_ratio * n)`` random ones are inliers:
    they are mutually consistent, so they form a clique. Every other pair (outlier-outlier
    and outlier-inlier) is consistent by chance, independently with probability ``density``,
    as in an Erdős-Rényi graph. For small ``density`` the planted clique is, with
    overwhelming probability, the unique maximum clique, which is what a robust estimator
    must recover.

    Parameters
    ----------
    n : int, default 1000
        Number of vertices (associations).
    inlier_ratio : float, default 0.05
        Fraction of vertices in the planted clique, in ``[0, 1]``.
    density : float, default 0.01
        Probability of each edge not inside the planted clique, in ``[0, 1]``.
    seed : int, optional
        Seed of numpy's default generator; the same seed gives the same graph.

    Returns
    -------
    PlantedClique
        ``(graph, clique)``: the graph and the sorted planted vertices.

    Raises
    ------
    InvalidGraphError
        If ``n`` is negative or a ratio lies outside ``[0, 1]``.

    Complexity
    ----------
    O(n + m) expected time and memory, with m ≈ density n² / 2.

    Example
    -------
    >>> import accord
    >>> g, planted = accord.random_consistency_graph(200, inlier_ratio=0.1, seed=1)
    >>> len(planted), accord.is_clique(g, planted)
    (20, True)
    """
    n = as_index(n, "n")
    if n < 0:
        raise InvalidGraphError(f"n must be non-negative, got {n}")
    for name, value in (("inlier_ratio", inlier_ratio), ("density", density)):
        if not (isinstance(value, (int, float)) and 0.0 <= value <= 1.0):
            raise InvalidGraphError(f"{name} must be a number in [0, 1], got {value!r}")
    rng = np.random.default_rng(seed)
    k = round(inlier_ratio * n)
    clique = np.sort(rng.choice(n, size=k, replace=False)).astype(np.int64)
    iu, ju = np.triu_indices(k, 1)
    planted_edges = np.stack([clique[iu], clique[ju]], axis=1)
    pairs = n * (n - 1) // 2
    m = int(rng.binomial(pairs, density)) if pairs else 0
    # A uniform m-subset of all pairs, decoded from its index in the row-major upper triangle.
    random_edges = _decode_pairs(n, rng.choice(pairs, size=m, replace=False)) if m else None
    edges = planted_edges if random_edges is None else np.vstack([planted_edges, random_edges])
    return PlantedClique(Graph.from_edges(n, edges), clique)


def _decode_pairs(n: int, index: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
    """Pairs ``(u, v)``, ``u < v``, at positions ``index`` of the row-major upper triangle."""
    index = index.astype(np.int64)
    # Row u starts at s(u) = u (2n - u - 1) / 2; invert with the quadratic formula, then fix
    # the floating-point rounding by one step either way.
    b = 2 * n - 1
    u = np.floor((b - np.sqrt(float(b) ** 2 - 8.0 * index)) / 2).astype(np.int64)
    u = np.clip(u, 0, max(n - 2, 0))

    def start(r: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
        return r * (2 * n - r - 1) // 2

    u = np.where(start(u) > index, u - 1, u)
    u = np.where(start(u + 1) <= index, u + 1, u)
    v = index - start(u) + u + 1
    return np.stack([u, v], axis=1)


class SyntheticScene(NamedTuple):
    """Two partial, noisy views of one shape and the transform between them.

    Attributes
    ----------
    source, target : numpy.ndarray of float64, shape (n, 3)
        Each in its own sensor frame (the sensor at the origin).
    T_target_source : numpy.ndarray of float64, shape (4, 4)
        The ground truth: ``target ≈ R source + t`` on the overlap.
    """

    source: npt.NDArray[np.float64]
    target: npt.NDArray[np.float64]
    T_target_source: npt.NDArray[np.float64]


def _random_rotation(rng: np.random.Generator) -> npt.NDArray[np.float64]:
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def synthetic_scene(
    n_points: int = 20000,
    *,
    overlap: float = 0.6,
    noise: float = 0.002,
    outlier_ratio: float = 0.05,
    seed: int | None = 0,
) -> SyntheticScene:
    """Two overlapping scans of a random rough terrain, as a test scene for :func:`accord.register`.

    The terrain is a height field on ``[0, L] x [0, 1]`` (``L = 2 w - overlap · w``), a sum
    of 30 random plane waves over five octaves (frequencies 1.5 to 24 per unit, amplitudes
    ``0.25 / frequency``), so that its local geometry is distinctive at every scale. Each
    scan samples ``n_points`` uniform positions in its crop of width ``w = 1 / (2 -
    overlap)`` (the crops share a fraction ``overlap`` of their area), adds Gaussian noise
    (``noise`` per axis) and replaces ``outlier_ratio · n_points`` samples with uniform
    clutter in the scan's bounding box. Each scan is then expressed in its own sensor frame:
    the sensor 2 units above the crop's centre (the origin, which the normals face), with
    a random orientation, so the transform between the scans is a random rotation (any
    angle) and translation.

    Parameters
    ----------
    n_points : int, default 20000
        Points per scan (``>= 100``).
    overlap : float, default 0.6
        Shared fraction of each crop, in ``(0, 1]``.
    noise : float, default 0.002
        Standard deviation of the coordinate noise (the terrain is about 1 unit wide).
    outlier_ratio : float, default 0.05
        Fraction of each scan replaced by uniform clutter, in ``[0, 1)``.
    seed : int, optional

    Returns
    -------
    SyntheticScene

    Raises
    ------
    GeometryError
        A setting out of range.

    Example
    -------
    >>> import numpy as np, accord
    >>> src, dst, T = accord.synthetic_scene(seed=1)
    >>> src.shape, bool(np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3)))
    ((20000, 3), True)
    """
    if isinstance(n_points, bool) or not isinstance(n_points, (int, np.integer)):
        raise GeometryError(f"n_points must be an integer, got {n_points!r}")
    if n_points < 100:
        raise GeometryError(f"n_points must be >= 100, got {n_points}")
    if not 0.0 < overlap <= 1.0:
        raise GeometryError(f"overlap must be in (0, 1], got {overlap!r}")
    if not (noise >= 0.0 and np.isfinite(noise)):
        raise GeometryError(f"noise must be a finite number >= 0, got {noise!r}")
    if not 0.0 <= outlier_ratio < 1.0:
        raise GeometryError(f"outlier_ratio must be in [0, 1), got {outlier_ratio!r}")
    rng = np.random.default_rng(seed)
    waves = []
    for octave in range(5):
        f = 1.5 * 2.0**octave
        for _ in range(6):
            th = rng.uniform(0.0, 2.0 * np.pi)
            waves.append((f * np.cos(th), f * np.sin(th), rng.uniform(0.0, 2.0 * np.pi), 0.25 / f))
    wv = np.array(waves)

    def height(xy: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        phase = 2.0 * np.pi * (xy @ wv[:, :2].T) + wv[:, 2]
        return np.asarray((np.sin(phase) * wv[:, 3]).sum(axis=1))

    w = 1.0 / (2.0 - overlap)

    def scan(
        x0: float,
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        xy = np.c_[rng.uniform(x0, x0 + w, n_points), rng.uniform(0.0, 1.0, n_points)]
        p = np.c_[xy, height(xy)] + rng.normal(scale=noise, size=(n_points, 3))
        n_out = round(outlier_ratio * n_points)
        if n_out:
            lo, hi = p.min(axis=0), p.max(axis=0)
            p[rng.choice(n_points, n_out, replace=False)] = rng.uniform(lo, hi, (n_out, 3))
        sensor = np.array([x0 + w / 2.0, 0.5, 2.0])
        R = _random_rotation(rng)  # world -> sensor
        return (p - sensor) @ R.T, R, sensor

    source, Rs, cs = scan(0.0)
    target, Rt, ct = scan(1.0 - w)
    T = np.eye(4)
    T[:3, :3] = Rt @ Rs.T
    T[:3, 3] = Rt @ (cs - ct)
    return SyntheticScene(source, target, T)
