"""Benchmarks that regenerate ``BENCHMARK.md``: ``python -m benchmarks maxclique``.

One module per section of the report:

- :mod:`benchmarks.table1` — CLIPPER+ Table I (DIMACS accuracy and time of every solver);
- :mod:`benchmarks.exact` — exact solving on DIMACS, SNAP and 3DMatch consistency graphs,
  against the peer times of ``shared/notes/maxclique-algorithms.md`` and the targets;
- :mod:`benchmarks.scale` — random registration-like graphs up to 50k vertices, time and
  peak memory per solver, each in its own subprocess;
- :mod:`benchmarks.bigsparse` — read, k-cores and greedy on a 1 M-vertex, 10 M-edge graph;
- :mod:`benchmarks.matching` — graph matching on CMU House/Hotel
  (``python -m benchmarks.matching``).

:mod:`benchmarks.datasets` loads the benchmark graphs (``ACCORD_DATA``) and builds the
consistency graphs; :mod:`benchmarks.maxclique` assembles the report.
"""

from __future__ import annotations

from .cli import main

__all__ = ["main"]
