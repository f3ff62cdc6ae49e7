from __future__ import annotations

import inspect
from pathlib import Path

import numpy as np
import pytest

import accord

FORMATS_WITH_NORMALS = {"ply", "ply_big_endian", "ply_ascii", "pcd", "pcd_ascii", "xyzn"}


def cloud(n: int = 50, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    points = rng.uniform(-10, 10, (n, 3))
    normals = rng.normal(size=(n, 3))
    return points, normals / np.linalg.norm(normals, axis=1, keepdims=True)


@pytest.mark.parametrize("format", accord.point_cloud_formats())
def test_round_trip_every_format(tmp_path: Path, format: str) -> None:
    points, normals = cloud()
    path = tmp_path / f"c.{format}"
    if format == "xyzn":
        with pytest.raises(accord.PointCloudFormatError, match="no normals"):
            accord.write_point_cloud(path, points, format=format)
    else:
        accord.write_point_cloud(path, points, format=format)
        back = accord.read_point_cloud(path, format=format)
        expect = points.astype(np.float32) if format == "kitti" else points
        np.testing.assert_array_equal(back.points, expect)
        assert back.normals is None and len(back) == 50
    if format in FORMATS_WITH_NORMALS:
        accord.write_point_cloud(path, accord.PointCloud(points, normals), format=format)
        back = accord.read_point_cloud(path, format=format)
        np.testing.assert_array_equal(back.points, points)
        assert back.normals is not None
        np.testing.assert_array_equal(back.normals, normals)
    else:
        with pytest.raises(accord.PointCloudFormatError, match="cannot store normals"):
            accord.write_point_cloud(path, points, normals=normals, format=format)


def test_format_from_extension_and_errors(tmp_path: Path) -> None:
    points, _ = cloud(5)
    for ext in ["ply", "pcd", "xyz", "txt", "npy", "bin"]:
        accord.write_point_cloud(tmp_path / f"a.{ext}", points)
        assert len(accord.read_point_cloud(tmp_path / f"a.{ext}")) == 5
    with pytest.raises(accord.PointCloudFormatError, match="unknown point-cloud format"):
        accord.read_point_cloud(tmp_path / "a.obj")
    with pytest.raises(accord.PointCloudFormatError, match="pass format="):
        accord.write_point_cloud(tmp_path / "a.obj", points)
    with pytest.raises(accord.PointCloudFormatError, match="expected one of"):
        accord.write_point_cloud(tmp_path / "a.ply", points, format="stl")
    with pytest.raises(FileNotFoundError) as info:
        accord.read_point_cloud(tmp_path / "missing.ply")
    assert info.value.filename == str(tmp_path / "missing.ply")
    with pytest.raises(accord.GeometryError, match=r"shape \(n, 3\)"):
        accord.write_point_cloud(tmp_path / "a.ply", np.zeros((4, 2)))


def test_malformed_files_name_file_and_line_or_byte(tmp_path: Path) -> None:
    bad = tmp_path / "bad.ply"
    bad.write_text(
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n1 2 3\n4 5\n"
    )
    with pytest.raises(accord.PointCloudFormatError) as info:
        accord.read_point_cloud(bad)
    assert str(info.value).startswith(f"{bad}:9: ")
    assert isinstance(info.value, ValueError)
    good = tmp_path / "good.ply"
    accord.write_point_cloud(good, cloud(4)[0])
    trunc = tmp_path / "trunc.ply"
    trunc.write_bytes(good.read_bytes()[:-5])
    with pytest.raises(accord.PointCloudFormatError, match=rf"^{trunc}:byte \d+: file truncated"):
        accord.read_point_cloud(trunc)
    comp = tmp_path / "c.pcd"
    comp.write_text("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 0\nDATA binary_compressed\n")
    with pytest.raises(
        accord.PointCloudFormatError, match=":5: unsupported: PCD DATA binary_compressed"
    ):
        accord.read_point_cloud(comp)


def test_non_finite_points_raise_or_are_dropped(tmp_path: Path) -> None:
    path = tmp_path / "nan.xyz"
    path.write_text("1 2 3\nnan 0 0\n4 5 inf\n7 8 9\n")
    with pytest.raises(
        accord.PointCloudFormatError, match=r":2: point 1 has a non-finite coordinate"
    ):
        accord.read_point_cloud(path)
    c = accord.read_point_cloud(path, drop_non_finite=True)
    assert c.points.tolist() == [[1, 2, 3], [7, 8, 9]] and c.dropped == 2


def test_voxel_downsample() -> None:
    rng = np.random.default_rng(1)
    points = rng.uniform(0, 1, (30_000, 3))
    down = accord.voxel_downsample(points, 0.1)
    keys = np.floor((points - points.min(axis=0)) / 0.1).astype(np.int64)
    cells, inverse = np.unique(keys, axis=0, return_inverse=True)
    inverse = inverse.ravel()
    assert down.shape == (len(cells), 3)
    means = np.stack([np.bincount(inverse, points[:, c]) for c in range(3)], 1)
    means /= np.bincount(inverse)[:, None]
    np.testing.assert_allclose(down, means, rtol=0, atol=1e-12)  # same lexicographic order
    pc = accord.voxel_downsample(
        accord.PointCloud(points, np.tile([0.0, 0.0, 1.0], (30_000, 1))), 0.1
    )
    assert isinstance(pc, accord.PointCloud) and pc.normals is not None
    np.testing.assert_array_equal(pc.points, down)
    with pytest.raises(accord.GeometryError, match="voxel size must be finite and positive"):
        accord.voxel_downsample(points, 0.0)
    points[3, 1] = np.nan
    with pytest.raises(accord.GeometryError, match="point 3 is not finite"):
        accord.voxel_downsample(points, 0.1)


def test_signatures_are_keyword_only_where_documented() -> None:
    sig = inspect.signature(accord.read_point_cloud)
    assert sig.parameters["drop_non_finite"].kind is inspect.Parameter.KEYWORD_ONLY


def test_real_scans(data_dir: Path) -> None:
    reg = data_dir / "registration"
    assert len(accord.read_point_cloud(reg / "clipper_bun10k" / "bun10k.ply")) == 9992
    bunny = accord.read_point_cloud(reg / "stanford_bunny_scans" / "bun000.ply")
    assert len(bunny) == 40256 and bunny.normals is None
    assert len(accord.read_point_cloud(reg / "lidar_small_gicp" / "source.ply")) == 69792
    assert len(accord.read_point_cloud(reg / "lidar_small_gicp" / "target.ply")) == 69088


def test_strict_formats_name_file_and_line(tmp_path: Path) -> None:
    # issue 12 item 6: surplus rows, unknown versions and duplicated properties are errors
    head = (
        "ply\nformat ascii 1.0\nelement vertex 400\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n"
    )
    rows = "".join(f"{i} 1 2\n" for i in range(500))
    cases = {
        "extra.ply": (head + rows, ":408: more data than the header declares"),
        "version.ply": (head.replace("1.0", "2.0") + rows, ":2: unsupported PLY version"),
        "dup.ply": (
            head.replace("property float z\n", "property float z\nproperty float x\n") + rows,
            ':7: property "x" appears twice',
        ),
        "extra.pcd": (
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 400\nHEIGHT 1\n"
            "POINTS 400\nDATA ascii\n" + rows,
            ":409: more points than the 400 declared",
        ),
        "count.pcd": (
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 4000000000 1 1\nWIDTH 1\n"
            "HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
            ":5: a point has 4000000002 values",
        ),
    }
    for name, (text, expected) in cases.items():
        path = tmp_path / name
        path.write_text(text)
        with pytest.raises(accord.PointCloudFormatError) as info:
            accord.read_point_cloud(path)
        assert str(info.value).startswith(f"{path}{expected}"), info.value
