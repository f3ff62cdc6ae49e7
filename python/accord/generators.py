"""Random graphs with known answers, for tests, demos and benchmarks."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ._convert import as_index
from .errors import InvalidGraphError
from .graph import Graph

__all__ = ["PlantedClique", "random_consistency_graph"]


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
