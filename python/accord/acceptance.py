"""Accept or reject a registration: is its consensus more than chance agreement.

A registration is only as good as the evidence for it. Two clouds that share no surface
still produce candidate associations, and some of them agree by chance, so every pipeline
returns *a* transform. :func:`assess` decides whether the transform is supported by more
agreement than associations without any alignment would show.

The statistic
-------------
``k``: the associations within the noise bound β of the final transform (its inliers,
counted once per source and per target point). Every two of them are consistent (their
distances differ by at most ``2 β``), so they form a clique of the consistency graph, and
``k`` can be no larger than the graph's clique number ω.

The null model (from the data itself)
-------------------------------------
H0: the associations carry no alignment. Permuting the target ends of the associations
destroys any alignment while keeping everything else of the data: the same source points,
the same target points, the same distance distributions, the same noise bound and graph
rules. :func:`assess` builds the consistency graph of ``resamples`` seeded permutations and
solves each for its maximum clique ω_b (exact, one thread, a short time limit; a search
that the limit cuts short counts by its proven upper bound, so the null is never
underestimated). Beyond :data:`NULL_LARGE` associations one resample is used: the clique
number of a large random graph concentrates more tightly, and its search costs more.

One number cannot come from a few resamples: a false-acceptance probability of 1e-3 is
beyond what three samples can show. The tail comes from the analytic model. In the random
graph G(m, p), the expected number of k-cliques is ``λ_p(k) = C(m, k) p^C(k, 2)``, the
clique number concentrates where ``λ_p(k)`` crosses 1 (Matula 1976; Bollobás & Erdős 1976:
at about ``2 log_{1/p} m``), and by the union bound ``P(ω ≥ k) ≤ λ_p(k)``. Consistency
graphs are not Erdős-Rényi (their edges are correlated through shared points, which makes
cliques larger than the edge density alone predicts), so the model uses an *effective*
density: the smallest ``p`` for which G(m, p) would have the largest null clique seen,
``λ_p(max_b ω_b) = 1``, and never less than the null graphs' edge density. The p-value of
the registration is the first-moment bound

    ``p = min(1, C(m, k) p_eff^C(k, 2))``,

and the registration is accepted when ``p ≤ alpha`` (and the mirror check passes).

``alpha``, the one threshold, is the probability of accepting a registration of associations that
carry no alignment (default :data:`ALPHA` = 1e-3). Each further agreeing association
divides the bound by about ``m / k · p_eff^-k``, so the decision is not sensitive to ``alpha``:
at ``alpha = 1e-3`` the needed ``k`` is one or two above the largest null clique.

Assumptions, stated: (1) under H0 the clique number of the consistency graph behaves like
that of its target-permuted versions (this ignores the spatial coherence of feature
matches between similar-looking patches, which makes the *clique* of unrelated clouds a few
associations larger than the permuted one; the statistic is therefore the number of
associations a single rigid motion explains, which such patch cliques do not reach);
(2) the permuted clique number has the two-point concentration of G(m, p_eff) beyond the
largest resample. The benchmark ``python -m benchmarks.acceptance`` measures the result
on true and unrelated pairs of real scans.

The mirror check
----------------
Distances do not change under a reflection, so the consistency graph of a cloud against a
mirror image of the other (a left-handed frame, a flipped axis) has a large clique that no
rotation realizes. The clique is refitted by the best reflection (a consensus refit on the
clique). The clique members only the reflection explains are mutually consistent, so they
too are a clique of the graph; when they outnumber those only the transform explains and
the null tail gives them a p-value ``≤ alpha``, the registration is rejected: the data
prefer a model of the same number of parameters that cannot be a rigid motion. A planar
clique is its own mirror image, so the reflection explains the same members as the rotation
and the check stays silent. ``confidence = (1 - p) * p_mirror`` (``p_mirror = 1`` when the
reflection does not outnumber the transform).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .clique import max_clique
from .consistency import consistency_graph
from .errors import ArgumentError

__all__ = [
    "ALPHA",
    "NULL_RESAMPLES",
    "Acceptance",
    "assess",
    "clique_tail",
    "effective_density",
]

#: Default false-acceptance probability (alpha).
ALPHA = 1e-3
#: Default number of seeded target permutations of the null model.
NULL_RESAMPLES = 3
#: Seconds per null clique search (the null graphs are sparse; exact search ends early).
NULL_TIME_LIMIT = 0.5
#: Beyond this many associations the null model uses one resample.
NULL_LARGE = 2000


@dataclass(frozen=True)
class Acceptance:
    """The decision of :func:`assess` and the numbers behind it.

    Attributes
    ----------
    accepted : bool
        ``p_value <= alpha`` and the mirror check passed.
    confidence : float
        ``(1 - p_value) * mirror_p_value``.
    reason : str
        Why it was rejected, one line; empty when accepted.
    p_value : float
        The first-moment bound on the chance that unaligned associations agree as much.
    agreeing : int
        ``k``: the transform's inliers, counted once per source and per target point.
    needed : int
        The smallest ``k`` that would have been accepted at ``alpha``.
    null_cliques : tuple of int
        Clique numbers of the target-permuted consistency graphs (proven upper bounds where
        the search was cut short).
    effective_density : float
        ``p_eff`` of the random-graph model fitted to them.
    rotation_fit, reflection_fit : int
        Clique members within β of the transform and of the best reflection.
    mirror_p_value : float
        The null tail of the clique members only the reflection explains (1 when they do
        not outnumber those only the transform explains).
    alpha : float
    seconds : float
        Time spent in the assessment.
    """

    accepted: bool
    confidence: float
    reason: str
    p_value: float
    agreeing: int
    needed: int
    null_cliques: tuple[int, ...]
    effective_density: float
    rotation_fit: int
    reflection_fit: int
    mirror_p_value: float
    alpha: float
    seconds: float

    def to_dict(self) -> dict[str, Any]:
        """The numbers as JSON-ready values."""
        return {
            "accepted": self.accepted,
            "confidence": self.confidence,
            "reason": self.reason,
            "p_value": self.p_value,
            "agreeing": self.agreeing,
            "needed": self.needed,
            "null_cliques": list(self.null_cliques),
            "effective_density": self.effective_density,
            "rotation_fit": self.rotation_fit,
            "reflection_fit": self.reflection_fit,
            "mirror_p_value": self.mirror_p_value,
            "alpha": self.alpha,
            "seconds": self.seconds,
        }


def _log_comb(n: int, k: int) -> float:
    return math.lgamma(n + 1) - math.lgamma(k + 1) - math.lgamma(n - k + 1)


def clique_tail(m: int, k: int, p: float) -> float:
    """The first-moment bound ``min(1, C(m, k) p^C(k, 2))`` on ``P(ω(G(m, p)) ≥ k)``.

    Example
    -------
    >>> from accord.acceptance import clique_tail
    >>> clique_tail(1000, 5, 0.01) < 1e-6 < clique_tail(1000, 3, 0.01)
    True
    """
    if k > m:
        return 0.0
    if k <= 1 or p >= 1.0:
        return 1.0
    if p <= 0.0:
        return 0.0
    log_bound = _log_comb(m, k) + 0.5 * k * (k - 1) * math.log(p)
    return math.exp(min(0.0, log_bound))


def effective_density(m: int, omega: int) -> float:
    """The ``p`` for which the expected number of ``omega``-cliques of G(m, p) is 1.

    Example
    -------
    >>> from accord.acceptance import clique_tail, effective_density
    >>> round(clique_tail(500, 9, effective_density(500, 9)), 6)
    1.0
    """
    if omega < 2 or omega > m:
        return 0.0
    return math.exp(-_log_comb(m, omega) / (0.5 * omega * (omega - 1)))


def _agreeing(inliers: npt.NDArray[np.int64], endpoints: npt.NDArray[np.int64] | None) -> int:
    if endpoints is None or len(inliers) == 0:
        return len(inliers)
    e = endpoints[inliers]
    return int(min(len(np.unique(e[:, 0])), len(np.unique(e[:, 1]))))


def _orthogonal_fit(
    p: npt.NDArray[np.float64], q: npt.NDArray[np.float64], det: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The least-squares ``q ≈ R p + t`` with ``det R = det`` (+1 rotation, -1 reflection)."""
    cp, cq = p.mean(axis=0), q.mean(axis=0)
    u, _, vt = np.linalg.svd((p - cp).T @ (q - cq))
    d = np.ones(3)
    d[2] = det * np.sign(np.linalg.det(vt.T @ u.T) or 1.0)
    r = vt.T @ np.diag(d) @ u.T
    return r, cq - r @ cp


def _fit_members(
    p: npt.NDArray[np.float64], q: npt.NDArray[np.float64], det: float, bound: float
) -> npt.NDArray[np.bool_]:
    """Members within ``bound`` of the best fit of sign ``det``, refitted on them until stable."""
    use = np.ones(len(p), dtype=bool)
    best = np.zeros(len(p), dtype=bool)
    for _ in range(20):
        if use.sum() < 3:
            break
        r, t = _orthogonal_fit(p[use], q[use], det)
        within = np.linalg.norm(p @ r.T + t - q, axis=1) <= bound
        if within.sum() > best.sum():
            best = within
        if np.array_equal(within, use):
            break
        use = within
    return best


def _mirror_counts(
    src: npt.NDArray[np.float64],
    dst: npt.NDArray[np.float64],
    clique: npt.NDArray[np.int64],
    T: npt.NDArray[np.float64],
    bound: float,
) -> tuple[int, int, int, int]:
    """Clique members explained by ``T`` and by the best reflection: (both, each, only each)."""
    p, q = src[clique], dst[clique]
    rot = np.linalg.norm(p @ T[:3, :3].T + T[:3, 3] - q, axis=1) <= bound
    refl = _fit_members(p, q, -1.0, bound)
    return int(rot.sum()), int(refl.sum()), int((rot & ~refl).sum()), int((refl & ~rot).sum())


def assess(
    src: npt.NDArray[np.float64],
    dst: npt.NDArray[np.float64],
    T: npt.NDArray[np.float64],
    inliers: npt.NDArray[np.int64],
    clique: npt.NDArray[np.int64],
    noise_bound: float,
    *,
    endpoints: npt.NDArray[np.int64] | None = None,
    min_distance: float = 0.0,
    alpha: float = ALPHA,
    resamples: int = NULL_RESAMPLES,
    seed: int = 0,
) -> Acceptance:
    """Decide whether a registration's consensus is more than chance (see the module docs).

    Parameters
    ----------
    src, dst : numpy.ndarray of float64, shape (m, 3)
        The associated points, ``dst[i] ≈ T src[i]`` for the inliers.
    T : numpy.ndarray, shape (4, 4)
        The registration's transform.
    inliers : numpy.ndarray of int64
        Rows within ``noise_bound`` of ``T``.
    clique : numpy.ndarray of int64
        The maximum clique the transform came from.
    noise_bound : float
        β of the consistency graph.
    endpoints : numpy.ndarray of int64, shape (m, 2), optional
        The point indices of each association (as given to :func:`consistency_graph`).
    min_distance : float
        As given to :func:`consistency_graph`.
    alpha : float, default :data:`ALPHA`
        The false-acceptance probability, in (0, 1).
    resamples : int, default :data:`NULL_RESAMPLES`
        Target permutations of the null model (>= 1; 1 beyond :data:`NULL_LARGE`
        associations).
    seed : int
        Seed of the permutations; the same data and seed give the same decision.

    Returns
    -------
    Acceptance
    """
    if not (0.0 < alpha < 1.0):
        raise ArgumentError(f"alpha must be in (0, 1), got {alpha!r}")
    if resamples < 1:
        raise ArgumentError(f"resamples must be >= 1, got {resamples!r}")
    start = time.perf_counter()
    m = len(src)
    rng = np.random.default_rng(seed)
    null: list[int] = []
    p_eff = 0.0
    # the clique number of a large random graph concentrates more tightly, and its search
    # costs more: one resample suffices beyond NULL_LARGE associations
    for _ in range(resamples if m <= NULL_LARGE else 1):
        perm = rng.permutation(m)
        ends = None if endpoints is None else np.stack([endpoints[:, 0], endpoints[perm, 1]], 1)
        g = consistency_graph(
            src, dst[perm], noise_bound, min_distance=min_distance, endpoints=ends, threads=1
        )
        c = max_clique(g, "exact", time_limit=NULL_TIME_LIMIT, threads=1)
        # never underestimate the null: a search cut short counts by its proven upper bound
        omega = c.size if c.optimal else c.upper_bound
        null.append(omega)
        p_eff = max(p_eff, g.density, effective_density(m, omega))
    k = _agreeing(inliers, endpoints)
    p_value = clique_tail(m, k, p_eff)
    # log λ is concave in k and λ(max null) >= 1, so the tail first drops below alpha above it
    needed = max(max(null), 2)
    while needed <= m and clique_tail(m, needed, p_eff) > alpha:
        needed += 1
    rotation, reflection, rotation_only, reflection_only = _mirror_counts(
        src, dst, clique, T, noise_bound
    )
    # the associations only a reflection explains are mutually consistent too: a clique of
    # the same graph, judged by the same null tail
    mirror_tail = clique_tail(m, reflection_only, p_eff) if reflection_only > rotation_only else 1.0
    confidence = (1.0 - p_value) * mirror_tail
    reason = ""
    if mirror_tail <= alpha:
        reason = (
            f"a reflection explains {reflection} of the {len(clique)} consistent associations "
            f"({reflection_only} that the transform does not; p = {mirror_tail:.2g}) and the "
            f"transform only {rotation}: the clouds look like mirror images (a flipped axis or "
            "a left-handed frame?)"
        )
    elif p_value > alpha:
        reason = (
            f"only {k} associations agree on the transform; associations with their targets "
            f"shuffled reach {max(null)} (p = {p_value:.2g} > alpha = {alpha:g}, "
            f"{needed} needed): the clouds may not overlap"
        )
    return Acceptance(
        accepted=not reason,
        confidence=float(min(1.0, max(0.0, confidence))),
        reason=reason,
        p_value=float(p_value),
        agreeing=k,
        needed=needed,
        null_cliques=tuple(null),
        effective_density=float(p_eff),
        rotation_fit=rotation,
        reflection_fit=reflection,
        mirror_p_value=float(mirror_tail),
        alpha=alpha,
        seconds=time.perf_counter() - start,
    )
