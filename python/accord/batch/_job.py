"""The job model: one task of the public API with its parameters, and its input hash."""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from ..errors import AccordError

__all__ = ["TASKS", "Job", "JobError", "task_params"]

#: Bumped when the meaning of a stored result changes, so that old rows are recomputed.
HASH_SCHEMA = 1


class JobError(AccordError, ValueError):
    """A job is malformed: unknown task, unknown or missing parameter, a value of the wrong type."""


# --- parameter kinds ---------------------------------------------------------------------------
# Each check returns the value in canonical JSON form or raises JobError with a short reason.
# Value ranges are checked by the API when the job runs (the error is stored with the job).

Check = Callable[[Any], Any]


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _path(v: Any) -> str:
    if isinstance(v, os.PathLike):
        v = os.fspath(v)
    if not isinstance(v, str) or not v:
        raise JobError("expected a file path (a non-empty string)")
    return v


def _str(v: Any) -> str:
    if not isinstance(v, str) or not v:
        raise JobError("expected a non-empty string")
    return v


def _int(v: Any) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise JobError("expected an integer")
    return v


def _number(v: Any) -> float:
    if not _is_number(v):
        raise JobError("expected a finite number")
    return float(v)


def _bool(v: Any) -> bool:
    if not isinstance(v, bool):
        raise JobError("expected true or false")
    return v


def _optional(check: Check) -> Check:
    def inner(v: Any) -> Any:
        return None if v is None else check(v)

    return inner


def _settings(v: Any) -> dict[str, Any]:
    if not isinstance(v, Mapping):
        raise JobError("expected an object of settings")
    out: dict[str, Any] = {}
    for key, value in v.items():
        if not isinstance(key, str):
            raise JobError("setting names must be strings")
        if not (isinstance(value, (bool, str)) or _is_number(value)):
            raise JobError(f"setting {key!r}: expected true/false, a number or a name")
        out[key] = value
    return out


def _numbers(shape: tuple[int, ...]) -> Check:
    def inner(v: Any) -> Any:
        try:
            import numpy as np

            a = np.asarray(v, dtype=np.float64)
        except (TypeError, ValueError):
            raise JobError(f"expected a {'x'.join(map(str, shape))} array of numbers") from None
        if a.shape != shape or not np.isfinite(a).all():
            raise JobError(f"expected a {'x'.join(map(str, shape))} array of finite numbers")
        return a.tolist()

    return inner


def _int_list(v: Any) -> list[int]:
    if not isinstance(v, (list, tuple)) or not all(
        isinstance(x, int) and not isinstance(x, bool) for x in v
    ):
        raise JobError("expected a list of integers")
    return list(v)


def _solver(v: Any) -> str | list[str]:
    if isinstance(v, str) and v:
        return v
    if isinstance(v, (list, tuple)) and v and all(isinstance(x, str) and x for x in v):
        if len(set(v)) != len(v):
            raise JobError("a solver is listed twice")
        return list(v)
    raise JobError("expected a solver name or a non-empty list of names")


@dataclass(frozen=True)
class _Param:
    check: Check
    required: bool = False
    file: bool = False
    """The value names an input file: its contents (not its name) enter the input hash."""


_REG_COMMON = {
    "min_distance": _Param(_number),
    "solver": _Param(_str),
    "time_limit": _Param(_optional(_number)),
    "refine": _Param(_bool),
    "threads": _Param(_optional(_int)),
    "ground_truth": _Param(_numbers((4, 4))),
}

#: The parameters of each task: keyword arguments of the API call it makes (same names and
#: defaults), plus the input files and, for the metrics, an optional ground truth.
TASKS: dict[str, dict[str, _Param]] = {
    "register": {
        "source": _Param(_path, required=True, file=True),
        "target": _Param(_path, required=True, file=True),
        "voxel": _Param(_optional(_number)),
        "noise_bound": _Param(_optional(_number)),
        "k": _Param(_int),
        "mutual": _Param(_bool),
        "ratio": _Param(_optional(_number)),
        "normal_neighbors": _Param(_int),
        "feature_neighbors": _Param(_int),
        "viewpoint": _Param(_numbers((3,))),
        "icp": _Param(_bool),
        **_REG_COMMON,
    },
    "register_correspondences": {
        "correspondences": _Param(_path, required=True, file=True),
        "noise_bound": _Param(_number, required=True),
        **_REG_COMMON,
    },
    "maxclique": {
        "graph": _Param(_path, required=True, file=True),
        "format": _Param(_optional(_str)),
        "solver": _Param(_solver),
        "time_limit": _Param(_optional(_number)),
        "threads": _Param(_optional(_int)),
        "settings": _Param(_settings),
    },
    "match": {
        "points1": _Param(_path, required=True, file=True),
        "points2": _Param(_path, required=True, file=True),
        "method": _Param(_str),
        "sigma": _Param(_number),
        "settings": _Param(_settings),
        "two_opt": _Param(_bool),
        "truth": _Param(_int_list),
    },
}


def task_params(task: str) -> list[str]:
    """The parameter names of ``task`` (required ones first)."""
    spec = TASKS[task]
    return sorted(spec, key=lambda k: (not spec[k].required, k))


@dataclass(frozen=True)
class Job:
    """One unit of a batch: a task of the public API and its parameters.

    Parameters
    ----------
    id : str
        Unique within a batch; the key of the job's row in the result store.
    task : str
        ``"register"`` (:func:`accord.register`), ``"register_correspondences"``
        (:func:`accord.register_correspondences` on a file of rows ``xs ys zs xt yt zt``),
        ``"maxclique"`` (:func:`accord.read_graph` + :func:`accord.max_clique`; ``solver`` may
        be a list, run in turn on the graph) or ``"match"`` (:func:`accord.matching.solve` on the
        Delaunay affinity of two point files, or :func:`accord.matching.joint` /
        :func:`~accord.matching.joint_match` for ``method`` ``"joint"`` / ``"joint-match"``).
    params : dict
        The call's keyword arguments by name (same defaults as the API), input file paths
        (relative ones are relative to the working directory of the workers), and
        optional ground truth for the metrics: ``ground_truth`` (a 4x4 ``T_target_source``) for
        the registrations, ``truth`` (the true node of POINTS2 for each node of POINTS1) for
        ``match``.

    Raises
    ------
    JobError
        For an unknown task, an unknown or missing parameter, or a value of the wrong type.

    Example
    -------
    >>> from accord.batch import Job
    >>> job = Job("g1", "maxclique", {"graph": "g1.mtx", "solver": "exact"})
    >>> job.input_files()
    ['g1.mtx']
    """

    id: str
    task: str
    params: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.id, str) or not self.id:
            raise JobError("job id: expected a non-empty string")
        if self.task not in TASKS:
            raise JobError(f"unknown task {self.task!r} (known: {', '.join(TASKS)})")
        if not isinstance(self.params, Mapping):
            raise JobError("params: expected an object")
        spec = TASKS[self.task]
        clean: dict[str, Any] = {}
        for key, value in self.params.items():
            if key not in spec:
                known = ", ".join(task_params(self.task))
                raise JobError(f"params: {key!r} is not a parameter of {self.task} ({known})")
            try:
                clean[key] = spec[key].check(value)
            except JobError as e:
                raise JobError(f"params.{key}: {e}") from None
        missing = [k for k, p in spec.items() if p.required and k not in clean]
        if missing:
            raise JobError(f"params: {self.task} needs {', '.join(missing)}")
        object.__setattr__(self, "params", clean)

    @classmethod
    def from_dict(cls, obj: Any) -> Job:
        """A job from its JSON object ``{"id": ..., "task": ..., "params": {...}}``."""
        if not isinstance(obj, Mapping):
            raise JobError('expected a JSON object {"id": ..., "task": ..., "params": ...}')
        extra = set(obj) - {"id", "task", "params"}
        if extra:
            raise JobError(f"unknown key(s) {sorted(extra)} (a job has id, task and params)")
        for key in ("id", "task"):
            if key not in obj:
                raise JobError(f"missing {key!r}")
        if not isinstance(obj["task"], str):
            raise JobError("task: expected a name")
        return cls(obj["id"], obj["task"], obj.get("params", {}))

    def to_dict(self) -> dict[str, Any]:
        """The job as its JSON object (the manifest line)."""
        return {"id": self.id, "task": self.task, "params": dict(self.params)}

    def input_files(self) -> list[str]:
        """The paths of the job's input files, in parameter order."""
        spec = TASKS[self.task]
        return [v for k, v in self.params.items() if spec[k].file]

    def resolve(self, base: str | os.PathLike[str]) -> Job:
        """The same job with relative input paths made absolute against ``base``."""
        spec = TASKS[self.task]
        params = {
            k: str(Path(base, v)) if spec[k].file and not Path(v).is_absolute() else v
            for k, v in self.params.items()
        }
        return Job(self.id, self.task, params)

    def input_hash(self, version: str, files: FileHasher | None = None) -> str:
        """SHA-256 of the task, its settings, its input files' contents and ``version``.

        File *names* do not enter the hash, only their contents, so moving a data folder does
        not invalidate stored results while editing a file does.

        Raises
        ------
        OSError
            When an input file cannot be read.
        """
        files = files or FileHasher()
        spec = TASKS[self.task]
        canon = {
            k: ("file", files.digest(v)) if spec[k].file else v for k, v in self.params.items()
        }
        text = json.dumps(
            [HASH_SCHEMA, version, self.task, canon], sort_keys=True, separators=(",", ":")
        )
        return hashlib.sha256(text.encode()).hexdigest()


class FileHasher:
    """SHA-256 digests of files, cached by (path, size, modification time) within one batch."""

    def __init__(self) -> None:
        self._cache: dict[tuple[str, int, int], str] = {}

    def digest(self, path: str) -> str:
        """The hex digest of the file's bytes."""
        st = os.stat(path)
        key = (os.path.realpath(path), st.st_size, st.st_mtime_ns)
        found = self._cache.get(key)
        if found is None:
            h = hashlib.sha256()
            with open(path, "rb") as f:
                for chunk in iter(lambda: f.read(1 << 20), b""):
                    h.update(chunk)
            found = self._cache[key] = h.hexdigest()
        return found
