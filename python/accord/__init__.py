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

import importlib
from typing import TYPE_CHECKING, Any

from ._core import __version__

if TYPE_CHECKING:
    from ._ransac import RansacResult, ransac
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
        ArgumentError,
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
    from .registration import Registration, auto_voxel, register, register_correspondences

# The public names and the module each lives in. They are imported on first use (PEP 562), so
# `import accord` and the `accord` command do not pay for numpy, scipy or the solvers' Python
# layers until a call needs them.
_EXPORTS: dict[str, str] = {
    "AccordError": "errors",
    "ArgumentError": "errors",
    "CliqueResult": "clique",
    "ConsistencyError": "errors",
    "CoreDecomposition": "cores",
    "FeatureError": "errors",
    "GeometryError": "errors",
    "GncResult": "geometry",
    "Graph": "graph",
    "GraphFormatError": "errors",
    "GraphFormatWarning": "errors",
    "IcpResult": "geometry",
    "InternalError": "errors",
    "InvalidGraphError": "errors",
    "MatchingInputError": "errors",
    "PlantedClique": "generators",
    "PointCloud": "pointcloud",
    "PointCloudFormatError": "errors",
    "ProblemTooLargeError": "errors",
    "RansacResult": "_ransac",
    "Registration": "registration",
    "RegistrationError": "errors",
    "SUCCESS_PRESETS": "geometry",
    "SettingValue": "clique",
    "SolverSettingError": "errors",
    "TimeLimitError": "errors",
    "SyntheticScene": "generators",
    "WeightedGraph": "consistency",
    "all_to_all": "consistency",
    "auto_voxel": "registration",
    "consistency_graph": "consistency",
    "consistency_graph_from_invariant": "consistency",
    "core_decomposition": "cores",
    "core_numbers": "cores",
    "degeneracy_order": "cores",
    "estimate_normals": "features",
    "estimate_rigid": "geometry",
    "fpfh": "features",
    "is_clique": "clique",
    "match_features": "features",
    "max_clique": "clique",
    "point_cloud_formats": "pointcloud",
    "point_normal_consistency_graph": "consistency",
    "random_consistency_graph": "generators",
    "ransac": "_ransac",
    "read_graph": "io",
    "read_point_cloud": "pointcloud",
    "refine_gnc": "geometry",
    "refine_icp": "geometry",
    "register": "registration",
    "register_correspondences": "registration",
    "registration_success": "geometry",
    "rotation_error_deg": "geometry",
    "solver_is_exact": "clique",
    "solver_setting_docs": "clique",
    "solver_settings": "clique",
    "solvers": "clique",
    "synthetic_scene": "generators",
    "transform_points": "geometry",
    "translation_error": "geometry",
    "voxel_downsample": "pointcloud",
    "write_graph": "io",
    "write_point_cloud": "pointcloud",
}

# Subpackages reachable as attributes of `accord` (`accord.matching`) after `import accord`.
_SUBMODULES = frozenset({"matching", "batch"})


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is not None:
        value = getattr(importlib.import_module(f".{module}", __name__), name)
    elif name in _SUBMODULES:
        value = importlib.import_module(f".{name}", __name__)
    else:
        raise AttributeError(f"module 'accord' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


__all__ = [
    "SUCCESS_PRESETS",
    "AccordError",
    "ArgumentError",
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
