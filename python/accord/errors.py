"""Exceptions and warnings raised by accord.

Every error accord raises is an :class:`AccordError`. Those caused by bad input also subclass
:class:`ValueError`, so ``except ValueError`` keeps working for callers that do not know accord.
The compiled core raises these very classes (it imports this module), so the hierarchy is the
same whether an error starts in Rust or in Python.

Example
-------
>>> import accord
>>> try:
...     accord.Graph.from_edges(2, [[0, 5]])
... except accord.InvalidGraphError as e:
...     print(isinstance(e, ValueError))
True
"""

from __future__ import annotations

__all__ = [
    "AccordError",
    "ArgumentError",
    "ConsistencyError",
    "FeatureError",
    "GeometryError",
    "GraphFormatError",
    "GraphFormatWarning",
    "InternalError",
    "InvalidGraphError",
    "MatchingInputError",
    "PointCloudFormatError",
    "ProblemTooLargeError",
    "RegistrationError",
    "SolverSettingError",
    "TimeLimitError",
]


class AccordError(Exception):
    """Base class of every error raised by accord."""


class ArgumentError(AccordError, ValueError):
    """An argument the call or command cannot use, where no module's own error applies.

    Command-line options that conflict or are out of range, an export file type, an
    acceptance threshold outside (0, 1). The ``accord`` command exits 2 on it.
    """


class GraphFormatError(AccordError, ValueError):
    """A graph file is malformed; the message names the file and the line."""


class InvalidGraphError(AccordError, ValueError):
    """In-memory graph data is invalid (bad shape, dtype, vertex id or vertex list)."""


class MatchingInputError(AccordError, ValueError):
    """Invalid graph-matching input (bad shape, non-finite value, asymmetric K, bad edge)."""


class SolverSettingError(AccordError, ValueError):
    """Unknown solver, unknown setting, or a setting/option outside its range."""


class ProblemTooLargeError(AccordError, ValueError):
    """The problem does not fit in memory or in a solver's limits.

    Raised for a solver's memory limit (``mcq`` on 10^5 vertices), a failed allocation, or a
    file whose header claims far more vertices than its data holds (the message names the
    file and line).
    """


class PointCloudFormatError(AccordError, ValueError):
    """A point-cloud file is malformed or unsupported, or its format is unknown.

    The message starts with ``file:line:`` (text) or ``file:byte N:`` (binary data).
    """


class GeometryError(AccordError, ValueError):
    """Geometric input is invalid or degenerate.

    Too few, collinear or non-finite points, mismatched lengths, non-positive weights, a
    matrix that is not rigid, or a setting out of range.
    """


class ConsistencyError(AccordError, ValueError):
    """Bad associations or invariant settings (shapes, NaN, fewer than 2 associations, ...)."""


class FeatureError(AccordError, ValueError):
    """Bad input to normal estimation, FPFH or descriptor matching (shapes, NaN, settings)."""


class RegistrationError(AccordError, ValueError):
    """No transform can be determined from the input of a registration.

    An empty cloud, NaN/infinite coordinates, a cloud too sparse for normals at the voxel
    size, fewer than 3 mutually consistent correspondences, or a degenerate consistent set.
    Never a transform that merely looks valid.
    """


class TimeLimitError(AccordError):
    """A time limit passed before a result that cannot be partial was complete.

    Raised by :func:`accord.consistency_graph` (a graph missing edges would give a wrong
    maximum clique), and by :func:`accord.register` when its graph stage runs out of time.
    The clique solvers do not raise it: at their limit they return the best clique found,
    with ``optimal = False``.
    """


class InternalError(AccordError):
    """A failure that is not the caller's fault (a bug in accord, or threads unavailable)."""


class GraphFormatWarning(UserWarning):
    """A graph file was read, but something in it was suspicious (e.g. a wrong edge count)."""
