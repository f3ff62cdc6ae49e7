"""The result of :func:`~accord.matching.joint` and :func:`~accord.matching.joint_match`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = ["JointResult"]


@dataclass(frozen=True, eq=False)
class JointResult:
    """A matching (and clustering) by :func:`joint` or :func:`joint_match`.

    Attributes
    ----------
    assignment : numpy.ndarray of int64, shape (n1,)
        Node of G2 matched to each node of G1, ``-1`` for a dummy.
    clusters1, clusters2 : numpy.ndarray of int64 or None
        0/1 cluster labels of the nodes of G1 and G2 (``None`` for :func:`joint_match`).
    objective : float
        ``vec(X)ᵀ K vec(X)`` of the assignment (the Lawler objective, Eq. 2).
    seconds : float
        Wall-clock time of the whole call (``K``, KPSVD, HOPE, SDP, rounding).
    sdp_seconds : float
        Time inside the SDP solver(s).
    sdp_value : float
        Optimum of the relaxation (in the normalised units described in the module docs).
    status : str
        The solver's status.
    dims : tuple of int
        Embedding dimension of each registered Kronecker term.
    coupling_active : int
        Coupling inequalities with a dual value above ``1e-6`` (0 without coupling): the
        number of constraints that bind at the optimum.
    X : numpy.ndarray, shape (n, n)
        The relaxed ``X`` (with dummy rows/columns when ``n1 ≠ n2``).
    stages : dict
        Seconds per stage.
    rounded : numpy.ndarray of int64
        The paper's rounding alone, before the IPFP + 2-opt polish (``refine``).
    pairs, rounds : int
        Size of the final support and number of SDP solves (see ``support`` in
        :func:`joint`).
    decomposed : bool
        Whether the coupled optimum came from the matching and the cuts solved apart
        (``decompose`` in :func:`joint`).
    """

    assignment: npt.NDArray[np.int64]
    clusters1: npt.NDArray[np.int64] | None
    clusters2: npt.NDArray[np.int64] | None
    objective: float
    seconds: float
    sdp_seconds: float
    sdp_value: float
    status: str
    dims: tuple[int, ...]
    coupling_active: int
    X: npt.NDArray[np.float64]
    stages: dict[str, float] = field(default_factory=dict)
    rounded: npt.NDArray[np.int64] | None = None
    """The paper's rounding before the IPFP + 2-opt polish (equal to ``assignment`` when
    ``refine=False``)."""
    pairs: int = 0
    """Pairs ``(i, j)`` in the SDP's final support (``n²`` without column generation)."""
    rounds: int = 1
    """SDP solves of the column generation (1 without it)."""
    decomposed: bool = False
    """Whether the coupled optimum came from the parts (``decompose`` in :func:`joint`)."""
    sdp_bound: float | None = None
    """A certified upper bound on the relaxation's optimum, from the first-order solver's
    dual (``solver="lowrank"``; ``sdp_value`` is then a primal feasible value, so the
    optimum lies in ``[sdp_value, sdp_bound]``). ``None`` for the interior-point solvers,
    whose status certifies their optimum."""

    def to_dict(self) -> dict[str, Any]:
        """The result as JSON-ready values (without ``X``)."""
        return {
            "method": "joint" if self.clusters1 is not None else "joint-match",
            "assignment": self.assignment.tolist(),
            "rounded": None if self.rounded is None else self.rounded.tolist(),
            "clusters1": None if self.clusters1 is None else self.clusters1.tolist(),
            "clusters2": None if self.clusters2 is None else self.clusters2.tolist(),
            "objective": self.objective,
            "seconds": self.seconds,
            "sdp_seconds": self.sdp_seconds,
            "sdp_value": self.sdp_value,
            "status": self.status,
            "dims": list(self.dims),
            "coupling_active": self.coupling_active,
            "pairs": self.pairs,
            "rounds": self.rounds,
            "decomposed": self.decomposed,
            "sdp_bound": self.sdp_bound,
            "stages": dict(self.stages),
        }


def _assignment(perm: npt.NDArray[np.int64], n1: int, n2: int) -> npt.NDArray[np.int64]:
    out: npt.NDArray[np.int64] = np.asarray(perm[:n1], dtype=np.int64).copy()
    out[out >= n2] = -1
    out.setflags(write=False)
    return out
