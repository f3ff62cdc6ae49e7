"""The engines (a local process pool, a Dask cluster) and the driver loop of :func:`run`."""

from __future__ import annotations

import concurrent.futures as cf
import importlib
import multiprocessing
import os
import socket
import time
import uuid
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ._job import FileHasher, Job, JobError
from ._progress import Progress
from ._store import Store
from ._tasks import execute

__all__ = ["BatchResult", "run"]

#: A job whose worker process died this many times is stored as failed (Dask's own default).
MAX_CRASHES = 3

DASK_MISSING = "this needs Dask's distributed: pip install 'accord[dask]'"


@dataclass(frozen=True)
class BatchResult:
    """What one call of :func:`run` did.

    Attributes
    ----------
    jobs : int
        Jobs given.
    skipped : int
        Jobs whose result was already stored with the same input hash (not run again).
    ran : int
        Jobs run now (``ran = jobs - skipped`` unless interrupted).
    failed : int
        Jobs run now that failed (their error text is stored).
    failed_stored : int
        Skipped jobs whose stored row is a failure (``retry_failed=True`` reruns them).
    seconds : float
        Wall-clock time of the call.
    engine : str
        Where the jobs ran.
    run_id : str
        The id of this run in the store's ``runs`` table (and of the rows it wrote).
    db : pathlib.Path
        The store.
    """

    jobs: int
    skipped: int
    ran: int
    failed: int
    failed_stored: int
    seconds: float
    engine: str
    run_id: str
    db: Path

    @property
    def ok(self) -> bool:
        """Whether every job has a successful stored result."""
        return self.failed == 0 and self.failed_stored == 0 and self.ran + self.skipped == self.jobs


class _Lost(Exception):
    """The engine lost a job (its process died); the job may be resubmitted."""


class _LocalEngine:
    """A ``concurrent.futures`` process pool on this machine."""

    def __init__(self, workers: int | None) -> None:
        self.workers = workers or _cpu_count()
        self.name = f"a local pool of {self.workers} processes"
        # Not fork: the driver's own thread pools (rayon, BLAS) do not survive a fork, and a
        # forked worker can deadlock in its first parallel call. The fork server starts with
        # accord imported, so a new worker costs a fork, not an interpreter start.
        methods = multiprocessing.get_all_start_methods()
        self._context = multiprocessing.get_context(
            "forkserver" if "forkserver" in methods else "spawn"
        )
        if self._context.get_start_method() == "forkserver":
            self._context.set_forkserver_preload(["accord.batch._tasks"])
        self._pool = self._new_pool()
        self._cancelled = False

    def _new_pool(self) -> cf.ProcessPoolExecutor:
        return cf.ProcessPoolExecutor(max_workers=self.workers, mp_context=self._context)

    def capacity(self) -> int:
        return 2 * self.workers

    def submit(self, job: Job, h: str) -> Any:
        return self._pool.submit(execute, job, h)

    def wait(self, futures: Iterable[Any], timeout: float) -> set[Any]:
        done, _ = cf.wait(list(futures), timeout=timeout, return_when=cf.FIRST_COMPLETED)
        return done

    def outcome(self, future: Any) -> dict[str, Any]:
        try:
            record: dict[str, Any] = future.result()
        except cf.process.BrokenProcessPool as e:
            raise _Lost(f"a worker process died ({e})") from None
        return record

    def recover(self) -> None:
        """Replace a broken pool (a worker died; every job in flight is lost)."""
        self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = self._new_pool()

    def cancel(self, futures: Iterable[Any]) -> None:
        """Stop at once (Ctrl-C): drop the queued jobs and end the workers."""
        for f in futures:
            f.cancel()
        # the running jobs cannot be cancelled through the executor's API
        processes = list((getattr(self._pool, "_processes", None) or {}).values())
        self._pool.shutdown(wait=False, cancel_futures=True)
        for p in processes:
            p.terminate()
        self._cancelled = True

    def close(self) -> None:
        if not self._cancelled:
            self._pool.shutdown(wait=True, cancel_futures=True)


class _DaskEngine:
    """A Dask ``distributed`` cluster: a given Client, a scheduler address or a LocalCluster."""

    def __init__(self, client: Any, workers: int | None) -> None:
        try:
            distributed: Any = importlib.import_module("distributed")
        except ImportError:
            raise ImportError(f"accord.batch on Dask: {DASK_MISSING}") from None
        self._distributed = distributed
        self._own: list[Any] = []
        if client is None:
            cluster = distributed.LocalCluster(
                n_workers=workers or _cpu_count(),
                threads_per_worker=1,
                processes=True,
                dashboard_address=":0",  # any free port: never clash with a running cluster
            )
            self._own.append(cluster)
            client = distributed.Client(cluster)
            self._own.insert(0, client)
        elif isinstance(client, (str, os.PathLike)):
            client = distributed.Client(os.fspath(client))
            self._own.append(client)
        self.client = client
        self.name = f"Dask at {client.scheduler.address}"
        self._threads = 1
        self._checked = 0.0
        self._completed = distributed.as_completed(with_results=True, raise_errors=False)
        self._results: dict[Any, Any] = {}

    def capacity(self) -> int:
        # clusters grow and shrink (adaptive SLURM / Kubernetes clusters): look every few seconds
        now = time.monotonic()
        if now - self._checked > 2.0:
            self._checked = now
            self._threads = max(1, sum(self.client.nthreads().values()))
        # a few jobs queued per thread hide the scheduler's round trip
        return 4 * self._threads + 4

    def submit(self, job: Job, h: str) -> Any:
        # pure=False: a rerun must run again; the key names the job on the dashboard
        key = f"accord-batch-{job.id}-{uuid.uuid4().hex[:8]}"
        future = self.client.submit(execute, job, h, key=key, pure=False)
        self._completed.add(future)
        return future

    def wait(self, futures: Iterable[Any], timeout: float) -> set[Any]:
        # as_completed fetches the results in the background, a batch at a time
        done = set()
        for future, result in self._completed.next_batch(block=True):
            self._results[future] = result
            done.add(future)
        return done

    def outcome(self, future: Any) -> dict[str, Any]:
        result = self._results.pop(future)
        if isinstance(result, BaseException):  # raise_errors=False hands errors over
            raise result
        record: dict[str, Any] = result
        return record

    def recover(self) -> None:
        pass

    def cancel(self, futures: Iterable[Any]) -> None:
        """Stop at once (Ctrl-C): cancel the jobs in flight on the cluster."""
        self.client.cancel(list(futures))

    def close(self) -> None:
        for obj in self._own:
            obj.close()


def _cpu_count() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def _failed(job: Job, h: str, error: str, worker: str | None = None) -> dict[str, Any]:
    """The record of a job that failed outside its task (unreadable input, dead worker)."""
    from .. import __version__

    now = time.time()
    return {
        "job_id": job.id,
        "task": job.task,
        "input_hash": h,
        "params": job.params,
        "status": "failed",
        "result": None,
        "metrics": {},
        "timings": {},
        "error": error,
        "worker": worker,
        "host": socket.gethostname(),
        "accord_version": __version__,
        "started": now,
        "finished": now,
    }


def run(
    jobs: Iterable[Job],
    db: str | os.PathLike[str] = "results.sqlite",
    *,
    client: Any = None,
    workers: int | None = None,
    engine: str | None = None,
    progress: bool = True,
    retry_failed: bool = False,
) -> BatchResult:
    """Run ``jobs`` and store each result in the SQLite store ``db`` as it finishes.

    Jobs whose result is already stored with the same input hash (their files' contents,
    settings and the accord version) are skipped, so a rerun after any interruption does only
    what is left. A job that raises is stored with its error text and the batch goes on.

    Parameters
    ----------
    jobs : iterable of Job
        Ids must be unique.
    db : str or os.PathLike, default "results.sqlite"
        The result store (created if absent).
    client : distributed.Client or str, optional
        Run on this Dask cluster (a Client, or a scheduler address such as
        ``"tcp://host:8786"``).
    workers : int, optional
        Worker processes of the local pool, or of the LocalCluster when ``engine="dask"``
        and no client is given. Default: the usable cores.
    engine : {"local", "dask"}, optional
        Default: ``"dask"`` when a client is given, else ``"local"`` (a
        ``concurrent.futures`` process pool, which needs nothing beyond accord).
    progress : bool, default True
        A bar on stderr with done / failed / running jobs and an ETA.
    retry_failed : bool, default False
        Also rerun jobs whose stored result is a failure.

    Returns
    -------
    BatchResult

    Raises
    ------
    JobError
        For duplicate job ids or a bad ``engine`` / ``workers``.
    ImportError
        For the Dask engine without ``distributed`` (the message says what to install).
    KeyboardInterrupt
        On Ctrl-C, after cancelling the jobs in flight (every finished job stays stored).

    Notes
    -----
    Worker deaths: Dask reruns a job whose worker died on another worker (up to its
    ``distributed.scheduler.allowed-failures``, 3 by default, then the job is stored as failed
    with ``KilledWorker``); the local pool does the same by replacing its broken pool and
    resubmitting the jobs in flight (a job in flight at :data:`MAX_CRASHES` deaths is stored as
    failed). Either way each job gets exactly one row.

    Example
    -------
    >>> import os, tempfile, accord
    >>> from accord.batch import Job, run
    >>> d = tempfile.mkdtemp()
    >>> g, _ = accord.random_consistency_graph(30, inlier_ratio=0.3, seed=1)
    >>> accord.write_graph(g, os.path.join(d, "g.mtx"))
    >>> job = Job("g", "maxclique", {"graph": os.path.join(d, "g.mtx"), "threads": 1})
    >>> r = run([job], os.path.join(d, "r.sqlite"), workers=1, progress=False)
    >>> r.ran, r.failed
    (1, 0)
    >>> run([job], os.path.join(d, "r.sqlite"), workers=1, progress=False).skipped
    1
    """
    import accord

    start = time.perf_counter()
    jobs = list(jobs)
    seen: set[str] = set()
    for job in jobs:
        if not isinstance(job, Job):
            raise JobError(f"expected accord.batch.Job objects, got {type(job).__name__}")
        if job.id in seen:
            raise JobError(f"duplicate job id {job.id!r}")
        seen.add(job.id)
    if engine is None:
        engine = "local" if client is None else "dask"
    if engine not in ("local", "dask"):
        raise JobError(f"engine must be 'local' or 'dask', got {engine!r}")
    if engine == "local" and client is not None:
        raise JobError("a Dask client needs engine='dask'")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)):
        raise JobError(f"workers must be a positive integer, got {workers!r}")
    if workers is not None and workers < 1:
        raise JobError(f"workers must be a positive integer, got {workers}")

    version = accord.__version__
    hasher = FileHasher()
    store = Store(db)
    try:
        stored = store.status()
        todo: deque[tuple[Job, str]] = deque()
        unreadable: list[dict[str, Any]] = []
        skipped = failed_stored = 0
        for job in jobs:
            try:
                h = job.input_hash(version, hasher)
            except OSError as e:
                # stored as a failure keyed by the missing file: skipped until it appears
                h = job.input_hash(version, _Unreadable(hasher))
                what = f"{e.filename}: {e.strerror}" if e.filename else str(e)
                rec = _failed(job, h, f"{type(e).__name__}: {what}")
                old = stored.get(job.id)
                if old is not None and old[0] == h and not retry_failed:
                    skipped += 1
                    failed_stored += 1
                else:
                    unreadable.append(rec)
                continue
            old = stored.get(job.id)
            if old is not None and old[0] == h and (old[1] == "ok" or not retry_failed):
                skipped += 1
                failed_stored += old[1] != "ok"
            else:
                todo.append((job, h))
        eng: _LocalEngine | _DaskEngine | None = None
        run_id = uuid.uuid4().hex
        done = failed = 0
        bar: Progress | None = None
        try:
            if todo:
                eng = _LocalEngine(workers) if engine == "local" else _DaskEngine(client, workers)
            name = eng.name if eng is not None else "nothing (all stored)"
            store.begin_run(run_id, name, len(jobs), skipped, version, socket.gethostname())
            total = len(todo) + len(unreadable)
            bar = Progress(total, skipped, enabled=progress, engine=name)
            for rec in unreadable:
                store.put(rec, run_id)
                done += 1
                failed += 1
                bar.update(done, failed, 0)
            if eng is not None:
                done, failed = _drive(eng, todo, store, run_id, bar, done, failed)
        finally:
            if bar is not None:
                bar.close()
            if eng is not None:
                eng.close()
            if bar is not None:  # its counts are current also after an interruption
                done, failed = max(done, bar.done), max(failed, bar.failed)
            store.end_run(run_id, done, failed)
    finally:
        store.close()
    return BatchResult(
        jobs=len(jobs),
        skipped=skipped,
        ran=done,
        failed=failed,
        failed_stored=failed_stored,
        seconds=time.perf_counter() - start,
        engine=name,
        run_id=run_id,
        db=Path(db),
    )


class _Unreadable(FileHasher):
    """A hasher that stands a marker in for files that cannot be read."""

    def __init__(self, inner: FileHasher) -> None:
        super().__init__()
        self._inner = inner

    def digest(self, path: str) -> str:
        try:
            return self._inner.digest(path)
        except OSError as e:
            return f"unreadable:{type(e).__name__}"


def _drive(
    eng: _LocalEngine | _DaskEngine,
    todo: deque[tuple[Job, str]],
    store: Store,
    run_id: str,
    bar: Progress,
    done: int,
    failed: int,
) -> tuple[int, int]:
    """Keep the engine busy with a bounded window of jobs; store each outcome as it arrives."""
    inflight: dict[Any, tuple[Job, str]] = {}
    crashes: dict[str, int] = {}
    try:
        return _loop(eng, todo, store, run_id, bar, done, failed, inflight, crashes)
    except BaseException:  # Ctrl-C, or a failing store: do not wait for the jobs in flight
        eng.cancel(list(inflight))
        raise


def _loop(
    eng: _LocalEngine | _DaskEngine,
    todo: deque[tuple[Job, str]],
    store: Store,
    run_id: str,
    bar: Progress,
    done: int,
    failed: int,
    inflight: dict[Any, tuple[Job, str]],
    crashes: dict[str, int],
) -> tuple[int, int]:
    rec: dict[str, Any] | None
    while todo or inflight:
        while todo and len(inflight) < eng.capacity():
            job, h = todo.popleft()
            inflight[eng.submit(job, h)] = (job, h)
        finished = eng.wait(inflight, timeout=0.5)
        lost = False
        for fut in finished:
            job, h = inflight.pop(fut)
            try:
                rec = eng.outcome(fut)
            except _Lost:
                lost = True
                rec = _crashed(job, h, crashes, todo)
                if rec is None:
                    continue
            except Exception as e:  # the engine's own failure (e.g. Dask's KilledWorker)
                rec = _failed(job, h, f"{type(e).__name__}: {' '.join(str(e).split())}")
            store.put(rec, run_id)
            done += 1
            failed += rec["status"] != "ok"
        if lost:
            # a broken local pool fails every job it holds: keep those that finished before the
            # break, resubmit the others on a new pool
            cf.wait(list(inflight), timeout=10.0)
            for fut, (job, h) in list(inflight.items()):
                try:
                    rec = eng.outcome(fut) if fut.done() else None
                except _Lost:
                    rec = None
                if rec is None:
                    rec = _crashed(job, h, crashes, todo)
                if rec is not None:
                    store.put(rec, run_id)
                    done += 1
                    failed += rec["status"] != "ok"
            inflight.clear()
            eng.recover()
        bar.update(done, failed, len(inflight))
    return done, failed


def _crashed(
    job: Job, h: str, crashes: dict[str, int], todo: deque[tuple[Job, str]]
) -> dict[str, Any] | None:
    """Requeue a job lost with its worker, or its failed record after too many deaths."""
    crashes[job.id] = crashes.get(job.id, 0) + 1
    if crashes[job.id] < MAX_CRASHES:
        todo.appendleft((job, h))
        return None
    return _failed(
        job,
        h,
        f"WorkerDied: a worker process died {MAX_CRASHES} times while this job was running",
    )
