"""Type stubs of the compiled module ``accord._core`` (private; use ``accord``)."""

from os import PathLike
from typing import final

import numpy as np
import numpy.typing as npt

__all__ = [
    "Graph",
    "__version__",
    "all_to_all",
    "core_decomposition",
    "distance_graph",
    "estimate_normals",
    "estimate_rigid",
    "fpfh",
    "gnc_defaults",
    "icp_defaults",
    "is_clique",
    "match_features",
    "max_clique",
    "point_cloud_formats",
    "point_normal_graph",
    "read_graph",
    "read_point_cloud",
    "refine_gnc",
    "refine_icp",
    "registration_success",
    "solver_is_exact",
    "solver_settings",
    "solvers",
    "success_presets",
    "transform_errors",
    "voxel_downsample",
    "write_graph",
    "write_point_cloud",
]
__version__: str

@final
class Graph:
    """An undirected simple graph (immutable)."""

    @staticmethod
    def from_edges(n: int, edges: npt.NDArray[np.int64]) -> Graph: ...
    @staticmethod
    def from_dense(adj: npt.NDArray[np.bool_]) -> Graph: ...
    @property
    def n(self) -> int: ...
    @property
    def m(self) -> int: ...
    @property
    def density(self) -> float: ...
    def degrees(self) -> npt.NDArray[np.int64]: ...
    def neighbors(self, v: int) -> npt.NDArray[np.int64]: ...
    def has_edge(self, u: int, v: int) -> bool: ...
    def edges(self) -> npt.NDArray[np.int64]: ...
    def csr(self) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]: ...
    def induced_subgraph(self, vertices: npt.NDArray[np.int64]) -> Graph: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    __hash__: None  # type: ignore[assignment]

def core_decomposition(
    g: Graph,
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.int64], int, int]: ...
def solvers() -> list[str]: ...
def solver_is_exact(name: str) -> bool: ...
def solver_settings(name: str) -> list[tuple[str, bool | int | float, str]]: ...
def max_clique(
    g: Graph,
    solver: str,
    time_limit: float | None,
    threads: int | None,
    settings: dict[str, bool | int | float],
) -> tuple[npt.NDArray[np.int64], bool, int, str, float, int, bool]: ...
def is_clique(g: Graph, vertices: npt.NDArray[np.int64]) -> bool: ...
def read_graph(path: str | PathLike[str], format: str | None) -> tuple[Graph, list[str], str]: ...
def write_graph(g: Graph, path: str | PathLike[str], format: str | None) -> str: ...

_F64 = npt.NDArray[np.float64]

def estimate_rigid(src: _F64, dst: _F64, weights: _F64 | None) -> _F64: ...
def gnc_defaults() -> list[tuple[str, float]]: ...
def icp_defaults() -> list[tuple[str, float]]: ...
def refine_gnc(
    src: _F64,
    dst: _F64,
    t0: _F64 | None,
    noise_bound: float,
    gnc_factor: float,
    max_iterations: int,
    cost_threshold: float,
    warm_start_bound: float,
) -> tuple[_F64, npt.NDArray[np.int64], _F64, int, bool, float, float]: ...
def refine_icp(
    source: _F64,
    target: _F64,
    t0: _F64,
    target_normals: _F64 | None,
    max_distance: float,
    max_iterations: int,
    rotation_tolerance: float,
    translation_tolerance: float,
    threads: int | None,
) -> tuple[_F64, str, int, bool, int, float, float, float]: ...
def transform_errors(t_est: _F64, t_gt: _F64) -> tuple[float, float]: ...
def registration_success(
    t_est: _F64, t_gt: _F64, max_rotation_deg: float, max_translation: float
) -> bool: ...
def success_presets() -> list[tuple[str, float, float]]: ...
def point_cloud_formats() -> list[str]: ...
def read_point_cloud(
    path: str | PathLike[str], format: str | None, drop_non_finite: bool
) -> tuple[_F64, _F64 | None, str, int]: ...
def write_point_cloud(
    path: str | PathLike[str], points: _F64, normals: _F64 | None, format: str | None
) -> str: ...
def voxel_downsample(
    points: _F64, normals: _F64 | None, voxel: float
) -> tuple[_F64, _F64 | None]: ...
def distance_graph(
    src: npt.NDArray[np.float64],
    dst: npt.NDArray[np.float64],
    epsilon: float,
    min_distance: float,
    sigma: float | None,
    endpoints: npt.NDArray[np.int64] | None,
    threads: int | None,
) -> tuple[Graph, npt.NDArray[np.float64] | None, float, float]: ...
def point_normal_graph(
    src: npt.NDArray[np.float64],
    src_normals: npt.NDArray[np.float64],
    dst: npt.NDArray[np.float64],
    dst_normals: npt.NDArray[np.float64],
    epsilon: float,
    max_angle: float,
    min_distance: float,
    oriented: bool,
    sigmas: tuple[float, float] | None,
    endpoints: npt.NDArray[np.int64] | None,
    threads: int | None,
) -> tuple[Graph, npt.NDArray[np.float64] | None, float, float]: ...
def all_to_all(n_src: int, n_dst: int) -> npt.NDArray[np.int64]: ...
def estimate_normals(
    points: npt.NDArray[np.float64],
    k: int | None,
    radius: float | None,
    viewpoint: tuple[float, float, float] | None,
    threads: int | None,
) -> npt.NDArray[np.float64]: ...
def fpfh(
    points: npt.NDArray[np.float64],
    normals: npt.NDArray[np.float64],
    radius: float,
    max_neighbors: int | None,
    squared_weights: bool,
    threads: int | None,
) -> npt.NDArray[np.float64]: ...
def match_features(
    src: npt.NDArray[np.float64],
    dst: npt.NDArray[np.float64],
    k: int,
    mutual: bool,
    ratio: float | None,
    method: str,
    threads: int | None,
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.float64]]: ...
