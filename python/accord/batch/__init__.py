"""Batches of accord jobs on a local process pool or a Dask cluster, stored in SQLite.

A batch is a list of :class:`Job` objects (built in Python, or read from a JSON Lines manifest
by :func:`read_manifest`), each a call of the public API: ``register``,
``register_correspondences``, ``maxclique`` or ``match``. :func:`run` runs them on a local
process pool (the default; needs nothing beyond accord) or on a Dask ``distributed`` cluster
(``pip install 'accord[dask]'``) and writes each result into a :class:`Store` (SQLite, WAL)
the moment it arrives. A rerun skips every job whose row has the same input hash, so killing
the driver loses only the jobs in flight. See ``docs/batch.md`` for the manifest format, the
store's columns, and running on SLURM or Kubernetes.

Example
-------
>>> import os, tempfile, accord
>>> from accord import batch
>>> d = tempfile.mkdtemp()
>>> jobs = []
>>> for seed in range(3):
...     g, _ = accord.random_consistency_graph(40, inlier_ratio=0.3, seed=seed)
...     accord.write_graph(g, os.path.join(d, f"g{seed}.mtx"))
...     jobs.append(batch.Job(f"g{seed}", "maxclique",
...                           {"graph": os.path.join(d, f"g{seed}.mtx"), "threads": 1}))
>>> r = batch.run(jobs, db=os.path.join(d, "results.sqlite"), workers=2, progress=False)
>>> r.ran, r.failed
(3, 0)
>>> rows = batch.results(os.path.join(d, "results.sqlite"))
>>> [row["status"] for row in rows]
['ok', 'ok', 'ok']
"""

from __future__ import annotations

import os

from ._engine import MAX_CRASHES, BatchResult, run
from ._job import TASKS, FileHasher, Job, JobError, task_params
from ._manifest import ManifestError, read_manifest, write_manifest
from ._store import Store, StoredRow

__all__ = [
    "MAX_CRASHES",
    "TASKS",
    "BatchResult",
    "FileHasher",
    "Job",
    "JobError",
    "ManifestError",
    "Store",
    "StoredRow",
    "export",
    "read_manifest",
    "results",
    "run",
    "task_params",
    "write_manifest",
]


def results(db: str | os.PathLike[str], job_ids: list[str] | None = None) -> list[StoredRow]:
    """The stored rows of ``db`` (all, in job-id order, or those of ``job_ids``).

    Each row is a dict of the store's columns, with ``params``, ``result``, ``metrics`` and
    ``timings`` decoded from JSON.
    """
    with Store(db) as s:
        return list(s.rows(job_ids))


def export(db: str | os.PathLike[str], path: str | os.PathLike[str]) -> int:
    """Write the store ``db`` as a ``.csv`` or ``.parquet`` table; return the number of rows.

    See :meth:`Store.export` for the columns.
    """
    with Store(db) as s:
        return s.export(path)
