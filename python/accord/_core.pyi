"""Type stubs of the compiled module ``accord._core`` (private; use ``accord``)."""

from os import PathLike
from typing import Any, Callable, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "Affinity",
    "Graph",
    "__version__",
    "all_to_all",
    "check_threads",
    "consensus_refit",
    "core_decomposition",
    "core_summary",
    "delaunay_edges",
    "distance_graph",
    "estimate_normals",
    "estimate_rigid",
    "fpfh",
    "gnc_defaults",
    "icp_defaults",
    "is_clique",
    "linear_assignment",
    "match_features",
    "match_methods",
    "match_settings",
    "match_solve",
    "match_two_opt",
    "max_clique",
    "point_cloud_formats",
    "point_normal_graph",
    "ransac",
    "ransac_defaults",
    "read_graph",
    "read_point_cloud",
    "refine_gnc",
    "refine_icp",
    "register_clouds",
    "registration_success",
    "sinkhorn_normalize",
    "solve_correspondences",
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
def solve_correspondences(
    src: npt.NDArray[np.float64],
    dst: npt.NDArray[np.float64],
    endpoints: npt.NDArray[np.int64] | None,
    noise_bound: float,
    min_distance: float,
    solver: str,
    settings: dict[str, bool | int | float],
    time_limit: float | None,
    refine: bool,
    threads: int | None,
    progress: Callable[[float], object] | None = None,
) -> dict[str, Any]: ...
def register_clouds(
    source: npt.NDArray[np.float64],
    target: npt.NDArray[np.float64],
    voxel: float,
    noise_bound: float,
    k: int,
    mutual: bool,
    ratio: float | None,
    normal_neighbors: int,
    feature_neighbors: int,
    viewpoints: tuple[tuple[float, float, float] | None, tuple[float, float, float] | None],
    min_distance: float,
    solver: str,
    settings: dict[str, bool | int | float],
    time_limit: float | None,
    refine: bool,
    icp: bool,
    threads: int | None,
    progress: Callable[[float], object] | None = None,
) -> dict[str, Any]: ...
def consensus_refit(
    src: npt.NDArray[np.float64],
    dst: npt.NDArray[np.float64],
    t0: npt.NDArray[np.float64],
    bound: float,
    max_rounds: int,
) -> dict[str, Any]: ...
def core_summary(g: Graph) -> tuple[int, int, list[tuple[int, int]]]: ...
def solvers() -> list[str]: ...
def solver_is_exact(name: str) -> bool: ...
def solver_settings(name: str) -> list[tuple[str, bool | int | float, str]]: ...
def max_clique(
    g: Graph,
    solver: str,
    time_limit: float | None,
    threads: int | None,
    settings: dict[str, bool | int | float],
) -> dict[str, Any]: ...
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
) -> dict[str, Any]: ...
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
) -> dict[str, Any]: ...
def ransac_defaults() -> list[tuple[str, float]]: ...
def ransac(
    src: _F64,
    dst: _F64,
    inlier_threshold: float,
    confidence: float,
    max_iterations: int,
    seed: int,
    precheck: bool,
) -> dict[str, Any]: ...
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
def check_threads(threads: int | None) -> int | None: ...
def distance_graph(
    src: npt.NDArray[np.float64],
    dst: npt.NDArray[np.float64],
    epsilon: float,
    min_distance: float,
    sigma: float | None,
    endpoints: npt.NDArray[np.int64] | None,
    threads: int | None,
    time_limit: float | None = None,
    progress: Callable[[float], object] | None = None,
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
    time_limit: float | None = None,
    progress: Callable[[float], object] | None = None,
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

@final
class Affinity:
    """A Lawler affinity matrix held in Rust (dense, CSR, Koopmans-Beckmann or FGM factors)."""

    @staticmethod
    def from_dense(k: npt.NDArray[np.float64], n1: int, n2: int) -> Affinity: ...
    @staticmethod
    def from_csr(
        n1: int,
        n2: int,
        indptr: npt.NDArray[np.int64],
        indices: npt.NDArray[np.int64],
        data: npt.NDArray[np.float64],
    ) -> Affinity: ...
    @staticmethod
    def from_edges(
        n1: int,
        edges1: npt.NDArray[np.int64],
        n2: int,
        edges2: npt.NDArray[np.int64],
        node_aff: npt.NDArray[np.float64] | None,
        edge_aff: npt.NDArray[np.float64] | None,
        directed: bool,
        sparse: bool,
    ) -> Affinity: ...
    @staticmethod
    def factorized(
        n1: int,
        edges1: npt.NDArray[np.int64],
        n2: int,
        edges2: npt.NDArray[np.int64],
        node_aff: npt.NDArray[np.float64] | None,
        edge_aff: npt.NDArray[np.float64] | None,
        directed: bool,
    ) -> Affinity: ...
    @staticmethod
    def delaunay_factorized(
        p1: npt.NDArray[np.float64], p2: npt.NDArray[np.float64], scale: float
    ) -> Affinity: ...
    @staticmethod
    def delaunay(
        p1: npt.NDArray[np.float64], p2: npt.NDArray[np.float64], scale: float
    ) -> Affinity: ...
    @staticmethod
    def koopmans_beckmann(
        a1: npt.NDArray[np.float64],
        a2: npt.NDArray[np.float64],
        node_aff: npt.NDArray[np.float64] | None,
    ) -> Affinity: ...
    @property
    def n1(self) -> int: ...
    @property
    def n2(self) -> int: ...
    @property
    def kind(self) -> str: ...
    def nnz(self) -> int: ...
    def to_dense(self) -> npt.NDArray[np.float64]: ...
    def to_csr(
        self,
    ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.float64]]: ...
    def matvec(self, x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def objective(self, assignment: npt.NDArray[np.int64]) -> float: ...
    def padded(self, p1: int, p2: int) -> Affinity: ...

def match_methods() -> list[str]: ...
def match_settings(name: str) -> list[tuple[str, float, bool, str]]: ...
def match_solve(
    k: Affinity, method: str, settings: dict[str, float]
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.float64], float, int, bool, float, str]: ...
def match_two_opt(
    k: Affinity, assignment: npt.NDArray[np.int64], max_swaps: int | None = None
) -> tuple[npt.NDArray[np.int64], float, int, bool]: ...
def linear_assignment(
    cost: npt.NDArray[np.float64], maximize: bool
) -> tuple[npt.NDArray[np.int64], float]: ...
def sinkhorn_normalize(
    x: npt.NDArray[np.float64], max_iter: int, tol: float
) -> tuple[npt.NDArray[np.float64], int]: ...
def delaunay_edges(points_: npt.NDArray[np.float64]) -> npt.NDArray[np.int64]: ...
