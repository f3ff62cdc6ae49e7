"""Reading and writing graph files: DIMACS, MatrixMarket and edge lists, optionally gzipped."""

from __future__ import annotations

import os
import warnings
from typing import Union

from . import _core
from .errors import GraphFormatWarning
from .graph import Graph, core_graph

__all__ = ["read_graph", "write_graph"]

PathLike = Union[str, "os.PathLike[str]"]


def read_graph(path: PathLike, format: str | None = None) -> Graph:
    r"""Read a graph file.

    Parameters
    ----------
    path : str or os.PathLike
        The file. Gzip-compressed content is detected by its magic bytes.
    format : {"dimacs", "mtx", "edgelist"}, optional
        The format (aliases: "clq", "matrixmarket", "txt", "edges"). Default: from the file
        extension (``.clq``/``.col``/``.dimacs``, ``.mtx``, ``.txt``/``.edges``, ignoring
        ``.gz``), else from the content.

    Returns
    -------
    Graph
        With 0-based vertex ids (DIMACS and MatrixMarket ids are 1-based in the file).

    Raises
    ------
    OSError
        If the file cannot be opened (e.g. ``FileNotFoundError``), with ``filename`` set.
    GraphFormatError
        If the file is malformed; the message starts with ``file:line:`` of the first bad
        token. Also for an unknown ``format``.
    ProblemTooLargeError
        If the graph does not fit in memory, or the file's vertex count (from a header, or
        its largest id) exceeds ``2 * edges + 4194304``: a header cannot claim gigabytes of
        isolated vertices that its data does not hold.

    Warns
    -----
    GraphFormatWarning
        For oddities that do not prevent reading, such as a header edge count that differs
        from the number of edge lines.

    Example
    -------
    >>> import os, tempfile, accord
    >>> path = os.path.join(tempfile.mkdtemp(), "triangle.clq")
    >>> _ = open(path, "w").write("p edge 3 3\ne 1 2\ne 2 3\ne 3 1\n")
    >>> accord.read_graph(path)
    Graph(n=3, m=3)
    """
    graph, messages, _format = _core.read_graph(os.fspath(path), format)
    for message in messages:
        warnings.warn(message, GraphFormatWarning, stacklevel=2)
    return Graph._wrap(graph)


def write_graph(g: Graph, path: PathLike, format: str | None = None) -> None:
    """Write a graph file that :func:`read_graph` reads back as the same graph.

    Parameters
    ----------
    g : Graph
    path : str or os.PathLike
        The file; gzip-compressed when the name ends in ``.gz``.
    format : {"dimacs", "mtx", "edgelist"}, optional
        Default: from the file extension, as for :func:`read_graph`.

    Raises
    ------
    OSError
        If the file cannot be created or written.
    GraphFormatError
        If ``format`` is unknown, or not given and the extension does not name a format.

    Example
    -------
    >>> import os, tempfile, accord
    >>> path = os.path.join(tempfile.mkdtemp(), "path.mtx.gz")
    >>> accord.write_graph(accord.Graph(3, [[0, 1], [1, 2]]), path)
    >>> accord.read_graph(path).edges().tolist()
    [[0, 1], [1, 2]]
    """
    _core.write_graph(core_graph(g), os.fspath(path), format)
