"""The manifest reader: JSON Lines, one job a line."""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from pathlib import Path

from ..errors import AccordError
from ._job import Job, JobError

__all__ = ["ManifestError", "read_manifest", "write_manifest"]


class ManifestError(AccordError, ValueError):
    """A manifest line is not a valid job; the message starts with ``file:line:``."""


def read_manifest(path: str | os.PathLike[str]) -> list[Job]:
    r"""The jobs of a JSON Lines manifest, one ``{"id", "task", "params"}`` object a line.

    Blank lines are skipped. Relative input paths are taken relative to the manifest's
    folder (and made absolute), so a manifest travels with its data.

    Raises
    ------
    OSError
        When the file cannot be read.
    ManifestError
        For invalid JSON, a malformed job (see :class:`Job`) or a duplicate id; the message
        names the file and the line (and, for a duplicate, the line of the first use).

    Example
    -------
    >>> import json, pathlib, tempfile
    >>> from accord.batch import read_manifest
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "jobs.jsonl").write_text(
    ...     json.dumps({"id": "a", "task": "maxclique", "params": {"graph": "a.mtx"}}) + "\n")
    >>> [job.id for job in read_manifest(d / "jobs.jsonl")]
    ['a']
    """
    path = Path(path)
    base = path.resolve().parent
    jobs: list[Job] = []
    first: dict[str, int] = {}
    with open(path, encoding="utf-8") as f:
        for lineno, line in enumerate(f, start=1):
            if not line.strip():
                continue
            where = f"{path}:{lineno}"
            try:
                obj = json.loads(line)
            except json.JSONDecodeError as e:
                raise ManifestError(f"{where}: invalid JSON: {e.msg} (column {e.colno})") from None
            try:
                job = Job.from_dict(obj).resolve(base)
            except JobError as e:
                name = f" job {obj['id']!r}:" if isinstance(obj, dict) and "id" in obj else ""
                raise ManifestError(f"{where}:{name} {e}") from None
            if job.id in first:
                raise ManifestError(
                    f"{where}: duplicate job id {job.id!r} (first on line {first[job.id]})"
                )
            first[job.id] = lineno
            jobs.append(job)
    return jobs


def write_manifest(jobs: Iterable[Job], path: str | os.PathLike[str]) -> None:
    """Write ``jobs`` as a JSON Lines manifest (the inverse of :func:`read_manifest`)."""
    with open(path, "w", encoding="utf-8") as f:
        for job in jobs:
            f.write(json.dumps(job.to_dict(), sort_keys=True) + "\n")
