"""Regenerates ``open3d_reference.npz``: Open3D's normals and FPFH on a small synthetic cloud.

Not run by the tests (Open3D is not a dependency); run by hand with Open3D installed
(``pip install open3d-cpu``; made with Open3D 0.20.0) after changing the cloud below. The
tests compare ``accord.estimate_normals`` and ``accord.fpfh`` against the stored arrays.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import open3d as o3d


def main() -> None:
    rng = np.random.default_rng(2024)
    xy = rng.uniform(-1.0, 1.0, (400, 2))
    z = 0.3 * np.sin(2 * xy[:, 0]) * np.cos(3 * xy[:, 1]) + 0.1 * xy[:, 0] ** 2
    points = np.c_[xy, z]
    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    pcd.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=0.3, max_nn=30))
    normals = np.asarray(pcd.normals).copy()
    feature = o3d.pipelines.registration.compute_fpfh_feature(
        pcd, o3d.geometry.KDTreeSearchParamHybrid(radius=0.4, max_nn=100)
    )
    fpfh = np.asarray(feature.data).T.copy()
    np.savez_compressed(
        Path(__file__).with_name("open3d_reference.npz"),
        points=points,
        normals=normals,
        fpfh=fpfh,
        open3d_version=o3d.__version__,
    )


if __name__ == "__main__":
    main()
