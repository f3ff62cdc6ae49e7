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

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ._engine import MAX_CRASHES, BatchResult, run
    from ._job import TASKS, FileHasher, Job, JobError, task_params
    from ._manifest import ManifestError, read_manifest, write_manifest
    from ._store import Store, StoredRow, StoreError, export, results

# The names load on first use, so that the `accord` command (which hooks `accord batch` in
# through accord.batch._cli) starts without the engines, SQLite or multiprocessing.
_EXPORTS = {
    "MAX_CRASHES": "_engine",
    "BatchResult": "_engine",
    "run": "_engine",
    "TASKS": "_job",
    "FileHasher": "_job",
    "Job": "_job",
    "JobError": "_job",
    "task_params": "_job",
    "ManifestError": "_manifest",
    "read_manifest": "_manifest",
    "write_manifest": "_manifest",
    "Store": "_store",
    "StoreError": "_store",
    "StoredRow": "_store",
    "export": "_store",
    "results": "_store",
}


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'accord.batch' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


__all__ = [
    "MAX_CRASHES",
    "TASKS",
    "BatchResult",
    "FileHasher",
    "Job",
    "JobError",
    "ManifestError",
    "Store",
    "StoreError",
    "StoredRow",
    "export",
    "read_manifest",
    "results",
    "run",
    "task_params",
    "write_manifest",
]
