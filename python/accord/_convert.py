"""Validation of array-like arguments before they reach the compiled core (private)."""

from __future__ import annotations

import operator
import sys
from typing import TYPE_CHECKING, Any

from .errors import InvalidGraphError

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

# numpy is imported by the functions that need it, so that the numpy-free paths (reading a
# graph and solving it from the command line) do not pay its import time.
_I64_MAX = 2**63 - 1


def is_bool(value: object) -> bool:
    """Whether ``value`` is a Python or numpy bool (without importing numpy)."""
    if isinstance(value, bool):
        return True
    np_module = sys.modules.get("numpy")
    return np_module is not None and isinstance(value, np_module.bool_)


def as_index(value: object, what: str) -> int:
    """``value`` as a Python int (bools and floats are rejected)."""
    if is_bool(value):
        raise InvalidGraphError(f"{what} must be an integer, got a bool")
    try:
        return operator.index(value)  # type: ignore[arg-type]
    except TypeError:
        raise InvalidGraphError(f"{what} must be an integer, got {type(value).__name__}") from None


def as_array(data: object, what: str) -> npt.NDArray[Any]:
    """``np.asarray(data)``, reporting numpy's conversion failures as InvalidGraphError."""
    import numpy as np

    try:
        return np.asarray(data)
    except (ValueError, TypeError) as e:
        raise InvalidGraphError(f"{what} is not a rectangular array: {e}") from None


def int64_array(data: object, what: str, ndim: int) -> npt.NDArray[np.int64]:
    """An integer array-like as a C-contiguous int64 array with ``ndim`` dimensions.

    An empty input (``[]``) is accepted for any ``ndim`` and becomes an empty array of the
    right shape (``(0,)`` or ``(0, 2)``).
    """
    import numpy as np

    a = as_array(data, what)
    if a.size == 0 and a.ndim <= ndim:
        return np.empty((0,) if ndim == 1 else (0, 2), dtype=np.int64)
    if a.dtype == np.bool_ or not np.issubdtype(a.dtype, np.integer):
        raise InvalidGraphError(f"{what} must be integers, got dtype {a.dtype}")
    if a.ndim != ndim or (ndim == 2 and a.shape[1] != 2):
        want = "(m, 2)" if ndim == 2 else "(k,)"
        raise InvalidGraphError(f"{what} must have shape {want}, got {a.shape}")
    if a.dtype == np.uint64 and a.size and int(a.max()) > _I64_MAX:
        raise InvalidGraphError(f"{what} contains the vertex id {int(a.max())}, which is too large")
    return np.ascontiguousarray(a, dtype=np.int64)


def bool_matrix(data: object, what: str) -> npt.NDArray[np.bool_]:
    """A square bool or 0/1 numeric array-like as a C-contiguous bool array."""
    import numpy as np

    a = as_array(data, what)
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise InvalidGraphError(f"{what} must be a square (n, n) matrix, got shape {a.shape}")
    if a.dtype == np.bool_:
        return np.ascontiguousarray(a)
    if not (np.issubdtype(a.dtype, np.integer) or np.issubdtype(a.dtype, np.floating)):
        raise InvalidGraphError(f"{what} must be bool or 0/1 numbers, got dtype {a.dtype}")
    if np.issubdtype(a.dtype, np.floating) and np.isnan(a).any():
        i, j = np.argwhere(np.isnan(a))[0]
        raise InvalidGraphError(f"{what} has NaN at ({i}, {j})")
    bad = (a != 0) & (a != 1)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise InvalidGraphError(f"{what} must contain only 0 and 1, got {a[i, j]} at ({i}, {j})")
    return np.ascontiguousarray(a != 0)
