"""The benchmark graphs: DIMACS, SNAP and 3DMatch consistency graphs, with their known ω."""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

import numpy as np
import numpy.typing as npt

import accord

from ._common import DataMissingError, require

__all__ = [
    "REG_OMEGA",
    "REG_TAUS",
    "consistency_edges",
    "dimacs_graphs",
    "dimacs_optima",
    "load",
    "registration_graph",
    "sparse_graphs",
    "sparse_omega",
]

REG_TAUS = (0.025, 0.05, 0.10)
"""Inlier thresholds τ (metres) of the 3DMatch consistency graphs."""

REG_OMEGA = {0.025: 53, 0.05: 149, 0.10: 307}
"""ω of the 3DMatch consistency graphs, proven by the peer solvers of
``shared/notes/maxclique-algorithms.md`` section 3 (PMC, MC-BRB, LMC agree)."""


def reg_name(tau: float) -> str:
    """The table name of the 3DMatch consistency graph at threshold ``tau``."""
    return f"reg3dm-t{round(tau * 1000):03d}"


def dimacs_optima(data: Path) -> dict[str, int]:
    """ω of each DIMACS graph, from ``dimacs/OPTIMA.tsv``."""
    optima: dict[str, int] = {}
    with open(require(data / "dimacs" / "OPTIMA.tsv"), encoding="utf-8") as f:
        header = f.readline().split()
        col = header.index("omega")
        for line in f:
            fields = line.split()
            if fields:
                optima[fields[0]] = int(fields[col])
    return optima


def dimacs_graphs(data: Path) -> list[str]:
    """Names of the DIMACS graphs present, ordered by file size (small first)."""
    files = sorted((data / "dimacs").glob("*.clq"), key=lambda p: (p.stat().st_size, p.name))
    if not files:
        raise DataMissingError(f"no DIMACS .clq files in {data / 'dimacs'}")
    return [p.stem for p in files]


def sparse_omega(data: Path) -> dict[str, int]:
    """ω of each SNAP graph, from the table in ``sparse/README.md`` (file name -> ω)."""
    omega: dict[str, int] = {}
    readme = data / "sparse" / "README.md"
    if not readme.exists():
        return omega
    header: list[str] | None = None
    for line in readme.read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None and "file" in cells and "ω" in cells:
            header = cells
            continue
        if header and len(cells) == len(header) and cells[0].endswith(".txt"):
            value = cells[header.index("ω")]
            if re.fullmatch(r"\d+", value):
                omega[Path(cells[0]).stem] = int(value)
    return omega


def sparse_graphs(data: Path) -> list[str]:
    """Names of the SNAP graphs present, ordered by file size (small first)."""
    files = sorted((data / "sparse").glob("*.txt"), key=lambda p: (p.stat().st_size, p.name))
    return [p.stem for p in files]


def load(data: Path, name: str) -> accord.Graph:
    """The named graph: a DIMACS or SNAP file, or a ``reg3dm-tXXX`` consistency graph."""
    for tau in REG_TAUS:
        if name == reg_name(tau):
            return registration_graph(data, tau)
    clq = data / "dimacs" / f"{name}.clq"
    if clq.exists():
        return accord.read_graph(clq)
    return accord.read_graph(require(data / "sparse" / f"{name}.txt"))


def correspondences(data: Path) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Source and target points of the 3DMatch correspondences (two (N, 3) arrays, metres)."""
    path = data / "registration" / "3dmatch_mac_correspondences" / "corr_data.txt"
    rows = np.loadtxt(require(path), dtype=np.float64, ndmin=2)
    if rows.shape[1] != 6:
        raise DataMissingError(f"{path}: expected 6 columns (xs ys zs xt yt zt), got {rows.shape}")
    return rows[:, :3].copy(), rows[:, 3:].copy()


def consistency_edges(
    src: npt.NDArray[np.float64],
    dst: npt.NDArray[np.float64],
    thresholds: tuple[float, ...],
    block: int = 256,
) -> list[npt.NDArray[np.int32]]:
    """Edges of the pairwise-distance consistency graph, one (m, 2) array per threshold.

    Edge {i, j} (i < j) iff | ‖src_i - src_j‖ - ‖dst_i - dst_j‖ | ≤ threshold. Rows are processed
    ``block`` at a time against the columns after them, so memory is O(block · N), never the
    N x N x 3 difference tensor.
    """
    n = len(src)
    chunks: list[list[npt.NDArray[np.int32]]] = [[] for _ in thresholds]
    for i0 in range(0, n, block):
        i1 = min(i0 + block, n)
        ds = _distance_block(src[i0:i1], src[i0:])
        dd = _distance_block(dst[i0:i1], dst[i0:])
        diff = np.abs(ds - dd)
        # Keep j > i only: column c of the block is vertex i0 + c.
        rows = np.arange(i1 - i0)[:, None]
        cols = np.arange(n - i0)[None, :]
        diff[cols <= rows] = np.inf
        for t, threshold in enumerate(thresholds):
            r, c = np.nonzero(diff <= threshold)
            chunks[t].append(np.stack([r + i0, c + i0], axis=1).astype(np.int32))
    return [np.concatenate(c) if c else np.empty((0, 2), np.int32) for c in chunks]


def _distance_block(
    a: npt.NDArray[np.float64], b: npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]:
    """Euclidean distances between the rows of ``a`` and ``b``, one coordinate at a time."""
    d2 = np.zeros((len(a), len(b)))
    for k in range(a.shape[1]):
        d2 += np.subtract.outer(a[:, k], b[:, k]) ** 2
    return np.sqrt(d2)


@cache
def _registration_edges(data: Path) -> tuple[int, tuple[npt.NDArray[np.int32], ...]]:
    src, dst = correspondences(data)
    edges = consistency_edges(src, dst, tuple(2 * tau for tau in REG_TAUS))
    return len(src), tuple(edges)


def registration_graph(data: Path, tau: float) -> accord.Graph:
    """The consistency graph of the 3DMatch correspondences at inlier threshold ``tau``."""
    n, edges = _registration_edges(data)
    return accord.Graph.from_edges(n, edges[REG_TAUS.index(tau)])
