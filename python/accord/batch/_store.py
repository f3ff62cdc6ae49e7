"""The result store: one SQLite row per job, written as each job finishes.

SQLite runs in WAL mode with ``synchronous=NORMAL``: each result is one transaction, and a
committed transaction survives the death of the process that wrote it (it only waits for the
operating system to reach the disk), so a driver killed at any moment leaves every finished job
stored and no half-written row. Readers (an export, a progress monitor, ``sqlite3`` in a shell)
can read while a batch writes.
"""

from __future__ import annotations

import csv
import importlib
import json
import os
import sqlite3
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from ..errors import AccordError, ArgumentError

__all__ = ["SCHEMA_VERSION", "Store", "StoreError", "StoredRow", "export", "results"]

SCHEMA_VERSION = 1

_SCHEMA = """
CREATE TABLE IF NOT EXISTS results (
    job_id         TEXT PRIMARY KEY,
    input_hash     TEXT NOT NULL,
    task           TEXT NOT NULL,
    status         TEXT NOT NULL CHECK (status IN ('ok', 'failed')),
    params         TEXT NOT NULL,
    result         TEXT,
    metrics        TEXT NOT NULL,
    timings        TEXT NOT NULL,
    error          TEXT,
    worker         TEXT,
    host           TEXT,
    pid            INTEGER,
    started        REAL,
    finished       REAL,
    seconds        REAL,
    cpu_seconds    REAL,
    accord_version TEXT NOT NULL,
    run_id         TEXT NOT NULL,
    attempts       INTEGER NOT NULL DEFAULT 1
);
CREATE TABLE IF NOT EXISTS runs (
    run_id         TEXT PRIMARY KEY,
    started        REAL NOT NULL,
    finished       REAL,
    engine         TEXT NOT NULL,
    jobs           INTEGER NOT NULL,
    skipped        INTEGER NOT NULL,
    ran            INTEGER,
    failed         INTEGER,
    accord_version TEXT NOT NULL,
    host           TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
"""

_COLUMNS = (
    "job_id",
    "input_hash",
    "task",
    "status",
    "params",
    "result",
    "metrics",
    "timings",
    "error",
    "worker",
    "host",
    "pid",
    "started",
    "finished",
    "seconds",
    "cpu_seconds",
    "accord_version",
    "run_id",
)
_JSON = ("params", "result", "metrics", "timings")

StoredRow = dict[str, Any]


class StoreError(AccordError, ValueError):
    """A file given as the result store is not one (another SQLite file, or not SQLite)."""


class Store:
    """The SQLite result store of a batch (created on first use).

    Parameters
    ----------
    path : str or os.PathLike
        The database file (``results.sqlite``).

    Raises
    ------
    OSError
        When the file cannot be opened or created.
    StoreError
        When it is not an SQLite database with accord's tables, or was written by a newer
        version.

    Example
    -------
    >>> import tempfile, os
    >>> from accord.batch import Store
    >>> with Store(os.path.join(tempfile.mkdtemp(), "r.sqlite")) as s:
    ...     len(s)
    0
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        try:
            # isolation_level=None: autocommit; every write below is an explicit transaction
            self._db = sqlite3.connect(self.path, timeout=60.0, isolation_level=None)
        except sqlite3.OperationalError as e:  # a missing folder, no permission
            raise OSError(f"{self.path}: cannot open the result store ({e})") from None
        try:
            self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute("PRAGMA synchronous=NORMAL")
            self._db.executescript(_SCHEMA)
            row = self._db.execute("SELECT value FROM meta WHERE key = 'schema'").fetchone()
            if row is None:
                self._db.execute("INSERT INTO meta VALUES ('schema', ?)", (str(SCHEMA_VERSION),))
            have = {r[1] for r in self._db.execute("PRAGMA table_info(results)")}
            if not {*_COLUMNS, "attempts"} <= have:
                raise sqlite3.DatabaseError(
                    f"its results table lacks {sorted(set(_COLUMNS) - have)}"
                )
        except sqlite3.DatabaseError as e:  # not an SQLite file, or not one of ours
            self._db.close()
            raise StoreError(f"{self.path}: not an accord result store ({e})") from None
        if int(row[0] if row is not None else SCHEMA_VERSION) > SCHEMA_VERSION:
            self._db.close()
            raise StoreError(
                f"{self.path}: result store schema {row[0]} is newer than this accord's "
                f"({SCHEMA_VERSION})"
            )

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the database."""
        self._db.close()

    def __len__(self) -> int:
        return int(self._db.execute("SELECT count(*) FROM results").fetchone()[0])

    def status(self) -> dict[str, tuple[str, str]]:
        """``{job_id: (input_hash, status)}`` of every stored row."""
        cur = self._db.execute("SELECT job_id, input_hash, status FROM results")
        return {job_id: (h, s) for job_id, h, s in cur}

    def put(self, record: dict[str, Any], run_id: str) -> None:
        """Store one job's record (one transaction), replacing an older row of the same job."""
        values: list[Any] = []
        for col in _COLUMNS:
            if col == "run_id":
                values.append(run_id)
            elif col == "seconds":
                values.append(record["timings"].get("total"))
            elif col in _JSON:
                values.append(_dumps(record.get(col)))
            else:
                values.append(record.get(col))
        updates = ", ".join(f"{c} = excluded.{c}" for c in _COLUMNS if c != "job_id")
        self._db.execute(
            f"INSERT INTO results ({', '.join(_COLUMNS)}) "
            f"VALUES ({', '.join('?' * len(_COLUMNS))}) "
            f"ON CONFLICT (job_id) DO UPDATE SET {updates}, attempts = attempts + 1",
            values,
        )

    def begin_run(
        self, run_id: str, engine: str, jobs: int, skipped: int, version: str, host: str
    ) -> None:
        """Record the start of a batch run."""
        self._db.execute(
            "INSERT INTO runs (run_id, started, engine, jobs, skipped, accord_version, host) "
            "VALUES (?, ?, ?, ?, ?, ?, ?)",
            (run_id, time.time(), engine, jobs, skipped, version, host),
        )

    def end_run(self, run_id: str, ran: int, failed: int) -> None:
        """Record the end of a batch run."""
        self._db.execute(
            "UPDATE runs SET finished = ?, ran = ?, failed = ? WHERE run_id = ?",
            (time.time(), ran, failed, run_id),
        )

    def rows(self, job_ids: list[str] | None = None) -> Iterator[StoredRow]:
        """The stored rows (JSON columns decoded), in job-id order, or those of ``job_ids``."""
        cols = (*_COLUMNS, "attempts")
        query = f"SELECT {', '.join(cols)} FROM results"
        if job_ids is None:
            cur = self._db.execute(query + " ORDER BY job_id")
        else:
            self._db.execute("CREATE TEMP TABLE IF NOT EXISTS wanted (id TEXT PRIMARY KEY)")
            self._db.execute("DELETE FROM wanted")
            self._db.executemany("INSERT OR IGNORE INTO wanted VALUES (?)", ((i,) for i in job_ids))
            cur = self._db.execute(query + " WHERE job_id IN (SELECT id FROM wanted)")
        for values in cur:
            row = dict(zip(cols, values))
            for col in _JSON:
                if row[col] is not None:
                    row[col] = json.loads(row[col])
            yield row

    def get(self, job_id: str) -> StoredRow | None:
        """The stored row of ``job_id``, or None."""
        return next(iter(self.rows([job_id])), None)

    def export(self, path: str | os.PathLike[str]) -> int:
        """Write every row as a table (``.csv`` or ``.parquet``); return the number of rows.

        Columns: the scalar columns of the store; ``metrics.NAME`` and ``timings.NAME`` for
        every metric and stage seen; ``params`` and ``result`` as JSON text. Parquet needs
        pyarrow.

        Raises
        ------
        ValueError
            For another suffix.
        ImportError
            For ``.parquet`` without pyarrow (the message says what to install).
        """
        path = Path(path)
        suffix = path.suffix.lower()
        if suffix not in (".csv", ".parquet"):
            raise ArgumentError(f"{path}: export format must be .csv or .parquet")
        if suffix == ".parquet":
            try:
                pa: Any = importlib.import_module("pyarrow")
                pq: Any = importlib.import_module("pyarrow.parquet")
            except ImportError:
                raise ImportError(
                    f"{path}: writing parquet needs pyarrow: pip install 'accord[parquet]'"
                ) from None
        names, columns = _table(list(self.rows()))
        if suffix == ".csv":
            with open(path, "w", newline="", encoding="utf-8") as f:
                w = csv.writer(f)
                w.writerow(names)
                n = len(columns[0]) if columns else 0
                for i in range(n):
                    w.writerow(["" if c[i] is None else c[i] for c in columns])
            return n
        arrays = [pa.array(c, type=_arrow_type(pa, c)) for c in columns]
        table = pa.Table.from_arrays(arrays, names=names)
        pq.write_table(table, path)
        return int(table.num_rows)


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


def _dumps(value: Any) -> str | None:
    if value is None:
        return None
    return json.dumps(value, allow_nan=True, default=_json_default)


def _json_default(value: Any) -> Any:
    # numpy scalars and arrays that a task left in its result
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def _table(rows: list[StoredRow]) -> tuple[list[str], list[list[Any]]]:
    """Column names and columns: scalars, flattened metrics and timings, JSON text."""
    fixed = [c for c in (*_COLUMNS, "attempts") if c not in ("metrics", "timings")]
    metric_names: dict[str, None] = {}
    timing_names: dict[str, None] = {}
    for row in rows:
        metric_names.update(dict.fromkeys(row["metrics"]))
        timing_names.update(dict.fromkeys(row["timings"]))
    names = [
        *fixed,
        *(f"metrics.{k}" for k in metric_names),
        *(f"timings.{k}" for k in timing_names),
    ]
    columns: list[list[Any]] = [[] for _ in names]
    for row in rows:
        values: list[Any] = []
        for c in fixed:
            v = row[c]
            values.append(json.dumps(v) if c in ("params", "result") and v is not None else v)
        values += [_scalar(row["metrics"].get(k)) for k in metric_names]
        values += [row["timings"].get(k) for k in timing_names]
        for col, v in zip(columns, values):
            col.append(v)
    return names, columns


def _scalar(v: Any) -> Any:
    return v if v is None or isinstance(v, (bool, int, float, str)) else json.dumps(v)


def _arrow_type(pa: Any, column: list[Any]) -> Any:
    """One arrow type per column: bool, int64, float64 or string (mixed values as text)."""
    present = [v for v in column if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return pa.bool_()
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return pa.int64()
    if present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return pa.float64()
    for i, v in enumerate(column):
        if v is not None and not isinstance(v, str):
            column[i] = json.dumps(v)
    return pa.string()
