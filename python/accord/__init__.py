"""accord: maximum-clique-based robust data association.

Build a :class:`Graph` (from edges, a dense or scipy.sparse matrix, or a file with
:func:`read_graph`), then find its maximum clique with :func:`max_clique`, choosing among the
exact and heuristic solvers listed by :func:`solvers`.

Example
-------
>>> import accord
>>> g, planted = accord.random_consistency_graph(300, inlier_ratio=0.1, seed=0)
>>> r = accord.max_clique(g, solver="greedy")
>>> bool(set(planted.tolist()) <= set(r.vertices.tolist()))
True
"""

from __future__ import annotations

from ._core import __version__
from .clique import (
    CliqueResult,
    SettingValue,
    is_clique,
    max_clique,
    solver_is_exact,
    solver_setting_docs,
    solver_settings,
    solvers,
)
from .cores import CoreDecomposition, core_decomposition, core_numbers, degeneracy_order
from .errors import (
    AccordError,
    GraphFormatError,
    GraphFormatWarning,
    InternalError,
    InvalidGraphError,
    MatchingInputError,
    ProblemTooLargeError,
    SolverSettingError,
)
from .generators import PlantedClique, random_consistency_graph
from .graph import Graph
from .io import read_graph, write_graph

__all__ = [
    "AccordError",
    "CliqueResult",
    "CoreDecomposition",
    "Graph",
    "GraphFormatError",
    "GraphFormatWarning",
    "InternalError",
    "InvalidGraphError",
    "MatchingInputError",
    "PlantedClique",
    "ProblemTooLargeError",
    "SettingValue",
    "SolverSettingError",
    "__version__",
    "core_decomposition",
    "core_numbers",
    "degeneracy_order",
    "is_clique",
    "max_clique",
    "random_consistency_graph",
    "read_graph",
    "solver_is_exact",
    "solver_setting_docs",
    "solver_settings",
    "solvers",
    "write_graph",
]
