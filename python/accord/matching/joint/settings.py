"""The settings of :func:`~accord.matching.joint`, checked once into one record."""

from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np

from ...errors import SolverSettingError

__all__ = ["COUPLINGS", "RELAXATIONS"]

COUPLINGS = ("joint", "paper", "none")
"""Coupling variants of :func:`joint` (see the module docs)."""


RELAXATIONS = ("embedding", "schellewald")
"""Matching relaxations of :func:`joint`: the paper's embedding SDP, or Schellewald's lift."""


@dataclass(frozen=True)
class _Settings:
    k: int
    threshold: float
    max_dim: int | None
    dims: tuple[int, ...] | None
    band: int | None
    split: bool | None
    solver: str
    eps: float | None
    coupling: str
    cluster_weight: float
    tries: int
    seed: int
    support: int | None
    verbose: bool = False
    decompose: bool = True
    relaxation: str = "embedding"


def _check(
    k: object,
    threshold: object,
    max_dim: object,
    band: object,
    solver: object,
    coupling: object,
    cluster_weight: object,
    tries: object,
) -> None:
    def positive_int(v: object, what: str, allow_none: bool = False, zero: bool = False) -> None:
        if allow_none and v is None:
            return
        lo = 0 if zero else 1
        if isinstance(v, bool) or not isinstance(v, numbers.Integral) or int(v) < lo:
            raise SolverSettingError(f"{what} must be an integer >= {lo}, got {v!r}")

    positive_int(k, "k")
    positive_int(max_dim, "max_dim", allow_none=True)
    positive_int(band, "band", allow_none=True, zero=True)
    positive_int(tries, "tries")
    if isinstance(threshold, bool) or not isinstance(threshold, numbers.Real):
        raise SolverSettingError(f"threshold must be a number, got {threshold!r}")
    if not 0 < float(threshold) <= 1:
        raise SolverSettingError(f"threshold must be in (0, 1], got {threshold}")
    if not isinstance(solver, str):
        raise SolverSettingError(f"solver must be a name, got {type(solver).__name__}")
    if coupling not in COUPLINGS:
        raise SolverSettingError(f"coupling must be one of {COUPLINGS}, got {coupling!r}")
    if (
        isinstance(cluster_weight, bool)
        or not isinstance(cluster_weight, numbers.Real)
        or not np.isfinite(float(cluster_weight))
        or float(cluster_weight) < 0
    ):
        raise SolverSettingError(f"cluster_weight must be >= 0, got {cluster_weight!r}")


def _settings(
    k: int,
    threshold: float,
    max_dim: int | None,
    dims: tuple[int, ...] | None,
    band: int | None,
    split: bool | None,
    solver: str,
    eps: float | None,
    coupling: str,
    cluster_weight: float,
    tries: int,
    seed: int,
    support: int | None = None,
    verbose: bool = False,
    decompose: bool = True,
    relaxation: str = "embedding",
) -> _Settings:
    _check(k, threshold, max_dim, band, solver, coupling, cluster_weight, tries)
    if support is not None and (
        isinstance(support, bool) or not isinstance(support, numbers.Integral) or support < 1
    ):
        raise SolverSettingError(f"support must be an integer >= 1 or None, got {support!r}")
    if relaxation not in RELAXATIONS:
        raise SolverSettingError(f"relaxation must be one of {RELAXATIONS}, got {relaxation!r}")
    if relaxation == "schellewald" and support is not None:
        raise SolverSettingError("support (column generation) needs relaxation='embedding'")
    if dims is not None:
        dims = tuple(int(d) for d in dims)
        if not dims or min(dims) < 1:
            raise SolverSettingError(f"dims must be positive integers, got {dims!r}")
    return _Settings(
        int(k),
        float(threshold),
        max_dim,
        dims,
        band,
        None if split is None else bool(split),
        solver.lower(),
        eps,
        str(coupling),
        float(cluster_weight),
        int(tries),
        int(seed),
        None if support is None else int(support),
        bool(verbose),
        bool(decompose),
        str(relaxation),
    )
