"""accord: maximum-clique-based robust data association.

Build a :class:`Graph` (from edges, a dense or scipy.sparse matrix, or a file with
:func:`read_graph`), then find its maximum clique with :func:`max_clique`, choosing among the
exact and heuristic solvers listed by :func:`solvers`.

Example
-------
>>> import accord
>>> g, planted = accord.random_consistency_graph(300, inlier_ratio=0.1, seed=0)
>>> r = accord.max_clique(g, solver="greedy")
>>> bool(set(planted.tolist()) <= set(r.vertices.tolist()))
True
"""

from __future__ import annotations

from ._core import __version__
from .clique import (
    CliqueResult,
    SettingValue,
    is_clique,
    max_clique,
    solver_is_exact,
    solver_setting_docs,
    solver_settings,
    solvers,
)
from .consistency import (
    WeightedGraph,
    all_to_all,
    consistency_graph,
    consistency_graph_from_invariant,
    point_normal_consistency_graph,
)
from .cores import CoreDecomposition, core_decomposition, core_numbers, degeneracy_order
from .errors import (
    AccordError,
    ConsistencyError,
    FeatureError,
    GeometryError,
    GraphFormatError,
    GraphFormatWarning,
    InternalError,
    InvalidGraphError,
    MatchingInputError,
    PointCloudFormatError,
    ProblemTooLargeError,
    RegistrationError,
    SolverSettingError,
    TimeLimitError,
)
from .features import estimate_normals, fpfh, match_features
from .generators import PlantedClique, SyntheticScene, random_consistency_graph, synthetic_scene
from .geometry import (
    SUCCESS_PRESETS,
    GncResult,
    IcpResult,
    estimate_rigid,
    refine_gnc,
    refine_icp,
    registration_success,
    rotation_error_deg,
    transform_points,
    translation_error,
)
from .graph import Graph
from .io import read_graph, write_graph
from .pointcloud import (
    PointCloud,
    point_cloud_formats,
    read_point_cloud,
    voxel_downsample,
    write_point_cloud,
)
from .ransac import RansacResult, ransac
from .registration import Registration, auto_voxel, register, register_correspondences

__all__ = [
    "SUCCESS_PRESETS",
    "AccordError",
    "CliqueResult",
    "ConsistencyError",
    "CoreDecomposition",
    "FeatureError",
    "GeometryError",
    "GncResult",
    "Graph",
    "GraphFormatError",
    "GraphFormatWarning",
    "IcpResult",
    "InternalError",
    "InvalidGraphError",
    "MatchingInputError",
    "PlantedClique",
    "PointCloud",
    "PointCloudFormatError",
    "ProblemTooLargeError",
    "RansacResult",
    "Registration",
    "RegistrationError",
    "SettingValue",
    "SolverSettingError",
    "SyntheticScene",
    "TimeLimitError",
    "WeightedGraph",
    "__version__",
    "all_to_all",
    "auto_voxel",
    "consistency_graph",
    "consistency_graph_from_invariant",
    "core_decomposition",
    "core_numbers",
    "degeneracy_order",
    "estimate_normals",
    "estimate_rigid",
    "fpfh",
    "is_clique",
    "match_features",
    "max_clique",
    "point_cloud_formats",
    "point_normal_consistency_graph",
    "random_consistency_graph",
    "ransac",
    "read_graph",
    "read_point_cloud",
    "refine_gnc",
    "refine_icp",
    "register",
    "register_correspondences",
    "registration_success",
    "rotation_error_deg",
    "solver_is_exact",
    "solver_setting_docs",
    "solver_settings",
    "solvers",
    "synthetic_scene",
    "transform_points",
    "translation_error",
    "voxel_downsample",
    "write_graph",
    "write_point_cloud",
]
