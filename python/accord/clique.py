"""Maximum-clique search: solver listing, settings and :func:`max_clique`."""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Union

from . import _core
from ._convert import int64_array, is_bool
from .errors import SolverSettingError
from .graph import ArrayLike, Graph, core_graph

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

__all__ = [
    "CliqueResult",
    "SettingValue",
    "is_clique",
    "max_clique",
    "solver_is_exact",
    "solver_setting_docs",
    "solver_settings",
    "solvers",
]

SettingValue = Union[bool, int, float]
"""The type of a solver setting's value."""


@dataclass(frozen=True, eq=False)
class CliqueResult:
    """A clique found by :func:`max_clique`.

    Attributes
    ----------
    vertices : numpy.ndarray of int64
        The clique's vertices, sorted increasingly (read-only).
    size : int
        ``len(vertices)``.
    optimal : bool
        Whether the clique is proven maximum.
    upper_bound : int
        A proven upper bound on the clique number (equals ``size`` when ``optimal``).
    seconds : float
        Wall-clock time spent in the solver.
    solver : str
        Name of the solver that produced it.
    nodes : int
        Branch-and-bound nodes (exact solvers) or iterations (continuous solvers); 0 when the
        solver does not count any.
    timed_out : bool
        Whether the time limit stopped the solver.
    """

    vertices: npt.NDArray[np.int64]
    size: int
    optimal: bool
    upper_bound: int
    seconds: float
    solver: str
    nodes: int
    timed_out: bool

    def to_dict(self) -> dict[str, Any]:
        """The result as JSON-ready Python values (``vertices`` as a list).

        Example
        -------
        >>> import accord
        >>> r = accord.max_clique(accord.Graph(3, [[0, 1]]), solver="greedy")
        >>> r.to_dict()["vertices"]
        [0, 1]
        """
        return {
            "solver": self.solver,
            "size": self.size,
            "vertices": self.vertices.tolist(),
            "optimal": self.optimal,
            "upper_bound": self.upper_bound,
            "seconds": self.seconds,
            "nodes": self.nodes,
            "timed_out": self.timed_out,
        }


def solvers() -> list[str]:
    """Names of the available maximum-clique solvers, in listing order.

    Example
    -------
    >>> import accord
    >>> "greedy" in accord.solvers()
    True
    """
    return list(_core.solvers())


def solver_is_exact(name: str) -> bool:
    """Whether solver ``name`` proves optimality when it finishes within its time limit.

    Raises
    ------
    SolverSettingError
        If there is no solver ``name`` (the message lists the valid names).

    Example
    -------
    >>> import accord
    >>> accord.solver_is_exact("greedy")
    False
    """
    return _core.solver_is_exact(name)


def solver_settings(name: str) -> dict[str, SettingValue]:
    """The settings of solver ``name`` with their defaults, in declaration order.

    These are the keyword arguments :func:`max_clique` accepts for that solver.

    Raises
    ------
    SolverSettingError
        If there is no solver ``name``.

    Example
    -------
    >>> import accord
    >>> accord.solver_settings("greedy")
    {}
    """
    return {key: value for key, value, _doc in _core.solver_settings(name)}


def solver_setting_docs(name: str) -> dict[str, str]:
    """One-line documentation of each setting of solver ``name``.

    Raises
    ------
    SolverSettingError
        If there is no solver ``name``.

    Example
    -------
    >>> import accord
    >>> accord.solver_setting_docs("greedy")
    {}
    """
    return {key: doc for key, _value, doc in _core.solver_settings(name)}


def max_clique(
    g: Graph,
    solver: str = "exact",
    *,
    time_limit: float | None = None,
    threads: int | None = None,
    **settings: SettingValue,
) -> CliqueResult:
    """Find a maximum clique of ``g`` (a large one, for heuristic solvers).

    Parameters
    ----------
    g : Graph
    solver : str, default "exact"
        One of :func:`solvers`. Exact solvers (:func:`solver_is_exact`) prove optimality
        unless stopped by ``time_limit``; heuristics return a maximal clique.
    time_limit : float, optional
        Wall-clock limit in seconds (positive, finite). On expiry the best clique so far is
        returned with ``optimal=False`` and ``timed_out=True``. Default: no limit.
    threads : int, optional
        Number of worker threads, 1 to ``max(64, 4 * cores)`` (at most 1024; more is a
        :class:`SolverSettingError`). Default: all cores. Results do not depend on it.
    **settings : bool, int or float
        Solver settings by name; see :func:`solver_settings` for the names and defaults.

    Returns
    -------
    CliqueResult

    Raises
    ------
    SolverSettingError
        For an unknown solver or setting (the message lists the valid names), a setting out
        of its range, or an invalid ``time_limit``/``threads``.
    InternalError
        If worker threads cannot be started, or a solver returned a non-clique (a bug).

    Notes
    -----
    The GIL is released while the solver runs, so other Python threads keep working, and
    Ctrl-C stops the solver (``KeyboardInterrupt``; the clique found so far is dropped).

    Example
    -------
    >>> import accord
    >>> g = accord.Graph(5, [[0, 1], [0, 2], [1, 2], [2, 3], [3, 4]])
    >>> r = accord.max_clique(g, solver="greedy")
    >>> r.vertices.tolist(), r.size
    ([0, 1, 2], 3)
    """
    import numpy as np

    raw = solve_to_dict(g, solver, time_limit=time_limit, threads=threads, **settings)
    vertices = np.array(raw.pop("vertices"), dtype=np.int64)
    vertices.setflags(write=False)
    return CliqueResult(vertices=vertices, **raw)


def solve_to_dict(
    g: Graph,
    solver: str = "exact",
    *,
    time_limit: float | None = None,
    threads: int | None = None,
    **settings: SettingValue,
) -> dict[str, Any]:
    """:func:`max_clique` as :meth:`CliqueResult.to_dict` gives it, without importing numpy.

    The command line uses it so that ``accord maxclique`` starts in a few tens of
    milliseconds; arguments, errors and values are those of :func:`max_clique`.
    """
    inner = core_graph(g)
    if not isinstance(solver, str):
        raise SolverSettingError(f"solver must be a name (str), got {type(solver).__name__}")
    raw = _core.max_clique(
        inner,
        solver,
        _time_limit(time_limit),
        threads,
        {name: _setting(name, value) for name, value in settings.items()},
    )
    return raw


def is_clique(g: Graph, vertices: ArrayLike) -> bool:
    """Whether ``vertices`` form a clique of ``g``.

    Parameters
    ----------
    g : Graph
    vertices : array_like of int, shape (k,)
        Distinct vertex ids. The empty set and single vertices are cliques.

    Raises
    ------
    InvalidGraphError
        If a vertex is out of range or repeated.

    Example
    -------
    >>> import accord
    >>> g = accord.Graph(3, [[0, 1], [1, 2]])
    >>> accord.is_clique(g, [0, 1]), accord.is_clique(g, [0, 1, 2])
    (True, False)
    """
    return _core.is_clique(core_graph(g), int64_array(vertices, "vertices", 1))


def _time_limit(t: object) -> float | None:
    if t is None:
        return None
    if is_bool(t) or not isinstance(t, numbers.Real):
        raise SolverSettingError(
            f"time_limit must be a number of seconds or None, got {type(t).__name__}"
        )
    seconds = float(t)
    if not (math.isfinite(seconds) and seconds > 0):
        raise SolverSettingError(
            f"time_limit must be a positive finite number of seconds, got {seconds}"
        )
    return seconds


def _setting(name: str, value: object) -> SettingValue:
    """A setting value as a plain bool/int/float (numpy scalars are unwrapped)."""
    if is_bool(value):
        return bool(value)
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    raise SolverSettingError(
        f"setting {name} must be a bool, int or float, got {type(value).__name__}"
    )
