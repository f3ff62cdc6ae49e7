"""Loading point sets: the CMU House/Hotel landmarks and point files for the CLI."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ..errors import MatchingInputError

__all__ = ["load_cmu", "load_points"]

_CMU = {"house": (111, "cmu-house"), "hotel": (101, "cmu-hotel")}


def load_cmu(name: str, data_dir: str | os.PathLike[str] | None = None) -> npt.NDArray[np.float64]:
    """The CMU ``"house"`` (111 frames) or ``"hotel"`` (101 frames) landmarks.

    Parameters
    ----------
    name : {"house", "hotel"}
    data_dir : path, optional
        The benchmark data folder (the one holding ``graph-matching/``). Default:
        ``$ACCORD_DATA``.

    Returns
    -------
    numpy.ndarray, shape (frames, 30, 2)
        ``[frame, landmark, (x, y)]`` in pixels, float64 (Hotel is cast from its integer
        clicks). Landmark ``r`` is the same physical point in every frame, so the ground
        truth between any two frames is the identity: permute one side before matching.

    Raises
    ------
    MatchingInputError
        For an unknown name.
    FileNotFoundError
        When the data is not found.
    """
    if name not in _CMU:
        raise MatchingInputError(f"unknown CMU sequence {name!r}; choose 'house' or 'hotel'")
    if data_dir is None:
        env = os.environ.get("ACCORD_DATA")
        if env is None:
            raise FileNotFoundError("no data_dir given and ACCORD_DATA is not set")
        data_dir = env
    frames, folder = _CMU[name]
    path = Path(data_dir) / "graph-matching" / folder / f"{name}_landmarks.npy"
    if not path.is_file():
        raise FileNotFoundError(f"{path}: CMU {name} landmarks not found")
    P: npt.NDArray[np.float64] = np.load(path).astype(np.float64)
    if P.shape != (frames, 30, 2):
        raise MatchingInputError(f"{path}: expected shape ({frames}, 30, 2), got {P.shape}")
    return P


def load_points(
    path: str | os.PathLike[str], dims: tuple[int, ...] = (2,)
) -> npt.NDArray[np.float64]:
    """A point set from a ``.npy`` file or a text file of ``x y`` rows.

    ``dims`` lists the accepted numbers of columns (default: 2-D points only).

    Raises
    ------
    OSError
        When the file cannot be read.
    MatchingInputError
        When it does not hold an ``(n, d)`` array of numbers.
    """
    p = Path(path)
    try:
        if p.suffix == ".npy":
            a = np.load(p, allow_pickle=False)
        else:
            a = np.loadtxt(p, dtype=np.float64, ndmin=2)
    except ValueError as e:
        raise MatchingInputError(f"{p}: not a table of numbers: {e}") from None
    if a.ndim != 2 or a.shape[1] not in dims or not np.issubdtype(a.dtype, np.number):
        shapes = " or ".join(f"(n, {d})" for d in dims)
        raise MatchingInputError(f"{p}: expected an {shapes} array of points, got {a.shape}")
    return np.asarray(a, dtype=np.float64)
