//! Point-cloud readers and writers: round trips in every format and byte order, hand-written
//! files of each format (so a reader is not only checked against its own writer), malformed
//! files with their file and line/offset, the real scans with their point counts, and voxel
//! down-sampling against a brute-force reference.

mod common;

use accord_core::pointcloud::{
    read_point_cloud, read_point_cloud_from_bytes, voxel_downsample, write_point_cloud,
    write_point_cloud_to_bytes, Location, NonFinite, PcdEncoding, PlyEncoding, PointCloud,
    PointCloudError, PointCloudFormat, ReadOptions,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("accord-pc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn random_cloud(seed: u64, n: usize, normals: bool) -> PointCloud {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let points: Vec<[f64; 3]> = (0..n)
        .map(|_| [0; 3].map(|_| rng.gen_range(-50.0..50.0)))
        .collect();
    if !normals {
        return PointCloud::new(points);
    }
    let normals = (0..n)
        .map(|_| {
            let v = [0; 3].map(|_| rng.gen_range(-1.0..1.0f64));
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            v.map(|x| x / l)
        })
        .collect();
    PointCloud::with_normals(points, normals).unwrap()
}

fn parse(bytes: &[u8], format: PointCloudFormat) -> Result<PointCloud, PointCloudError> {
    read_point_cloud_from_bytes(bytes, "mem", format, NonFinite::Error).map(|r| r.cloud)
}

fn read(path: &Path) -> Result<PointCloud, PointCloudError> {
    read_point_cloud(path, &ReadOptions::default()).map(|r| r.cloud)
}

#[test]
fn round_trips_in_every_format() {
    for format in PointCloudFormat::ALL {
        for normals in [false, true] {
            let cloud = random_cloud(1, 257, normals);
            let bytes = match write_point_cloud_to_bytes(&cloud, format) {
                Ok(b) => b,
                Err(PointCloudError::CannotStore { .. }) => {
                    assert!(
                        matches!(
                            format,
                            PointCloudFormat::Xyz
                                | PointCloudFormat::Npy
                                | PointCloudFormat::KittiBin
                        ) == normals
                    );
                    continue;
                }
                Err(e) => panic!("{format}: {e}"),
            };
            let read =
                read_point_cloud_from_bytes(&bytes, "mem", format, NonFinite::Error).unwrap();
            assert_eq!(read.format, format, "the encoding is read from the header");
            if format == PointCloudFormat::KittiBin {
                let f32s: Vec<[f64; 3]> = cloud
                    .points
                    .iter()
                    .map(|p| p.map(|x| x as f32 as f64))
                    .collect();
                assert_eq!(read.cloud.points, f32s);
            } else {
                assert_eq!(read.cloud, cloud, "{format} normals={normals}");
            }
        }
    }
    // Through files, the format from the extension, and an empty cloud.
    for name in [
        "a.ply", "a.pcd", "a.xyz", "a.txt", "a.npy", "a.bin", "a.PLY",
    ] {
        let path = tmp(name);
        let cloud = random_cloud(2, 10, false);
        write_point_cloud(&path, &cloud, None).unwrap();
        assert_eq!(read(&path).unwrap().len(), 10, "{name}");
        write_point_cloud(&path, &PointCloud::default(), None).unwrap();
        assert!(read(&path).unwrap().is_empty(), "{name}");
    }
}

#[test]
fn hand_written_ply_files() {
    // ascii, integer and float types, normals, a face list and an element before the vertices.
    let ascii = b"ply\r\nformat ascii 1.0\r\ncomment x\r\nelement camera 1\r\nproperty float f\r\nelement vertex 2\r\nproperty short x\r\nproperty uchar y\r\nproperty double z\r\nproperty list uchar int tags\r\nproperty float nx\r\nproperty float ny\r\nproperty float nz\r\nelement face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n7.5\r\n-3 200 0.25 2 9 9 0 0 1\r\n\r\n4 5 6 0 1 0 0\r\n3 0 1 1\r\n";
    let c = parse(ascii, PointCloudFormat::Ply(PlyEncoding::Ascii)).unwrap();
    assert_eq!(c.points, vec![[-3.0, 200.0, 0.25], [4.0, 5.0, 6.0]]);
    // A Latin-1 comment (not UTF-8) does not fail the header.
    let latin1 = b"ply\nformat ascii 1.0\ncomment caf\xe9\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n";
    assert_eq!(
        parse(latin1, PointCloudFormat::Ply(PlyEncoding::Ascii))
            .unwrap()
            .len(),
        1
    );
    assert_eq!(c.normals, Some(vec![[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]));
    // binary big endian: a list element before the vertices, int32/uint16/float x y z.
    let mut be = b"ply\nformat binary_big_endian 1.0\nelement meta 2\nproperty list uchar ushort ids\nproperty char c\nelement vertex 2\nproperty int x\nproperty ushort y\nproperty float z\nproperty uchar alpha\nend_header\n".to_vec();
    be.extend([2, 0, 1, 0, 2, b'a', 0, b'b']); // meta 0: 2 ids + char; meta 1: 0 ids + char
    for (x, y, z) in [(-5i32, 65535u16, 1.5f32), (7, 0, -2.25)] {
        be.extend(x.to_be_bytes());
        be.extend(y.to_be_bytes());
        be.extend(z.to_be_bytes());
        be.push(255);
    }
    let c = parse(&be, PointCloudFormat::Ply(PlyEncoding::Ascii)).unwrap();
    assert_eq!(c.points, vec![[-5.0, 65535.0, 1.5], [7.0, 0.0, -2.25]]);
    // little endian with a list inside the vertex element.
    let mut le = b"ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty list uchar float extra\nproperty float y\nproperty float z\nend_header\n".to_vec();
    for (k, p) in [[1.0f32, 2.0, 3.0], [4.0, 5.0, 6.0]].iter().enumerate() {
        le.extend(p[0].to_le_bytes());
        le.push(k as u8);
        for _ in 0..k {
            le.extend(9.0f32.to_le_bytes());
        }
        le.extend(p[1].to_le_bytes());
        le.extend(p[2].to_le_bytes());
    }
    let c = parse(&le, PointCloudFormat::Ply(PlyEncoding::Ascii)).unwrap();
    assert_eq!(c.points, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
}

#[test]
fn hand_written_pcd_xyz_npy_kitti() {
    let pcd = b"# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb normal_x normal_y normal_z curvature\nSIZE 4 4 4 4 4 4 4 4\nTYPE F F F U F F F F\nCOUNT 1 1 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3 4294967295 0 0 1 0.5\n-1 -2 -3.5 0 1 0 0 0\n";
    let c = parse(pcd, PointCloudFormat::Pcd(PcdEncoding::Binary)).unwrap();
    assert_eq!(c.points, vec![[1.0, 2.0, 3.0], [-1.0, -2.0, -3.5]]);
    assert_eq!(c.normals.unwrap()[1], [1.0, 0.0, 0.0]);
    // binary with COUNT 3 for a histogram field before x, double x y z, no POINTS line.
    let mut bin = b"VERSION .7\nFIELDS h x y z\nSIZE 2 8 8 8\nTYPE I F F F\nCOUNT 3 1 1 1\nWIDTH 2\nHEIGHT 1\nDATA binary\n".to_vec();
    for p in [[0.5f64, 1.5, 2.5], [3.0, 4.0, 5.0]] {
        bin.extend([1u8, 0, 2, 0, 3, 0]);
        p.iter().for_each(|x| bin.extend(x.to_le_bytes()));
    }
    assert_eq!(
        parse(&bin, PointCloudFormat::Pcd(PcdEncoding::Ascii))
            .unwrap()
            .points,
        vec![[0.5, 1.5, 2.5], [3.0, 4.0, 5.0]]
    );
    let xyz = b"# x y z r\n1,2,3,9\n  4 5 6 9  # trailing comment\n\n7.5e-1\t8,9 9\n";
    assert_eq!(
        parse(xyz, PointCloudFormat::Xyz).unwrap().points,
        vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [0.75, 8.0, 9.0]]
    );
    // NPY: Fortran order, big-endian float32, version 2 header.
    let header = "{'descr': '>f4', 'fortran_order': True, 'shape': (2, 3), }";
    let mut npy = b"\x93NUMPY\x02\x00".to_vec();
    npy.extend((header.len() as u32).to_le_bytes());
    npy.extend(header.as_bytes());
    for x in [1.0f32, 4.0, 2.0, 5.0, 3.0, 6.0] {
        npy.extend(x.to_be_bytes());
    }
    assert_eq!(
        parse(&npy, PointCloudFormat::Npy).unwrap().points,
        vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]
    );
    let mut kitti = vec![];
    for x in [1.0f32, 2.0, 3.0, 0.9, -1.0, -2.0, -3.0, 0.1] {
        kitti.extend(x.to_le_bytes());
    }
    assert_eq!(
        parse(&kitti, PointCloudFormat::KittiBin).unwrap().points,
        vec![[1.0, 2.0, 3.0], [-1.0, -2.0, -3.0]]
    );
}

/// The error of reading `bytes` as a file named `name` (through the file system).
fn error_of(name: &str, bytes: &[u8]) -> (PointCloudError, String) {
    let path = tmp(name);
    std::fs::write(&path, bytes).unwrap();
    let e = read(&path).unwrap_err();
    assert_eq!(e.file(), Some(path.display().to_string().as_str()));
    let message = e.to_string();
    assert!(
        message.starts_with(&path.display().to_string()),
        "{message}"
    );
    (e, message)
}

#[test]
fn malformed_files_name_the_file_and_line_or_offset() {
    let ply = write_point_cloud_to_bytes(
        &random_cloud(3, 5, false),
        PointCloudFormat::Ply(PlyEncoding::BinaryLittleEndian),
    )
    .unwrap();
    let (e, m) = error_of("trunc.ply", &ply[..ply.len() - 7]);
    // 5 records of 24 bytes after the header: the 5th starts 24 bytes before the end.
    assert_eq!(
        e.location(),
        Some(Location::Byte((ply.len() - 24) as u64)),
        "{m}"
    );
    assert!(
        m.contains("truncated") && m.contains("vertex 4 of 5"),
        "{m}"
    );
    let (e, m) = error_of(
        "hdr.ply",
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\nend_header\n1\n",
    );
    assert_eq!(e.location(), Some(Location::Line(4)), "{m}");
    assert!(m.contains(":4: unknown property type \"flaot\""), "{m}");
    let (e, _) = error_of("nohdr.ply", b"plyx\n");
    assert_eq!(e.location(), Some(Location::Line(1)));
    let (_, m) = error_of(
        "noxyz.ply",
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
    );
    assert!(m.contains(":3: the vertex element lacks x, y or z"), "{m}");
    let (e, m) = error_of("count.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5 6\n");
    assert!(m.contains("file ends after 2 of the 3 vertices"), "{m}");
    assert_eq!(e.location(), Some(Location::Line(10)));
    let (_, m) = error_of("short.ply", b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5\n");
    assert!(m.contains(":9: vertex line ends before property z"), "{m}");
    let (_, m) = error_of("tok.ply", b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 x3\n");
    assert!(
        m.contains(":8: property z: expected a number, found \"x3\""),
        "{m}"
    );
    let (e, m) = error_of("nan.ply", b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 nan 6\n");
    assert!(
        matches!(
            e,
            PointCloudError::NonFinite {
                index: 1,
                at: Location::Line(9),
                ..
            }
        ),
        "{m}"
    );
    // NaN in a binary file: the record's offset.
    let mut cloud = random_cloud(4, 3, false);
    cloud.points[2][0] = f64::INFINITY;
    let bytes =
        write_point_cloud_to_bytes(&cloud, PointCloudFormat::Pcd(PcdEncoding::Binary)).unwrap();
    let (e, m) = error_of("inf.pcd", &bytes);
    assert_eq!(
        e.location(),
        Some(Location::Byte((bytes.len() - 24) as u64)),
        "{m}"
    );
    // ... which the drop option skips.
    let path = tmp("inf.pcd");
    let r = read_point_cloud(
        &path,
        &ReadOptions {
            non_finite: NonFinite::Drop,
            format: None,
        },
    )
    .unwrap();
    assert_eq!((r.cloud.len(), r.dropped), (2, 1));
    let (e, m) = error_of("c.pcd", b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n");
    assert!(
        matches!(
            e,
            PointCloudError::Unsupported {
                at: Location::Line(8),
                ..
            }
        ) && m.contains("binary_compressed"),
        "{m}"
    );
    let (_, m) = error_of(
        "sz.pcd",
        b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n",
    );
    assert!(m.contains(":3: SIZE has 2 values but FIELDS has 3"), "{m}");
    let (_, m) = error_of("pts.pcd", b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n1 2\n");
    assert!(
        m.contains(":10: expected 3 values per point, found 2"),
        "{m}"
    );
    let (_, m) = error_of("pts2.pcd", b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\nPOINTS 2\nDATA ascii\n");
    assert!(m.contains("POINTS 2 differs from WIDTH x HEIGHT"), "{m}");
    let (_, m) = error_of("two.xyz", b"# header\n1 2 3\n4 5\n");
    assert!(
        m.contains(":3: expected at least 3 columns, found 2"),
        "{m}"
    );
    let (_, m) = error_of("rag.txt", b"1 2 3\n4 5 6 7\n");
    assert!(m.contains(":2: 4 columns, but line 1 has 3"), "{m}");
    let (_, m) = error_of("bad.xyz", b"1 2 3\n4 five 6\n");
    assert!(
        m.contains(":2: column 2: expected a number, found \"five\""),
        "{m}"
    );
    let (e, m) = error_of("k.bin", &[0u8; 35]);
    assert_eq!(e.location(), Some(Location::Byte(32)), "{m}");
    let (_, m) = error_of("shape.npy", &{
        let h = "{'descr': '<f8', 'fortran_order': False, 'shape': (4,), }";
        let mut b = b"\x93NUMPY\x01\x00".to_vec();
        b.extend((h.len() as u16).to_le_bytes());
        b.extend(h.as_bytes());
        b.extend([0u8; 32]);
        b
    });
    assert!(m.contains("expected (N, 3)"), "{m}");
    let (_, m) = error_of("dtype.npy", &{
        let h = "{'descr': '<i8', 'fortran_order': False, 'shape': (1, 3), }";
        let mut b = b"\x93NUMPY\x01\x00".to_vec();
        b.extend((h.len() as u16).to_le_bytes());
        b.extend(h.as_bytes());
        b
    });
    assert!(m.contains("unsupported: .npy dtype \"<i8\""), "{m}");
    let path = tmp("cloud.obj");
    std::fs::write(&path, b"v 1 2 3\n").unwrap();
    assert!(matches!(
        read(&path),
        Err(PointCloudError::UnknownFormat { .. })
    ));
    assert!(matches!(
        read(&tmp("missing.ply")),
        Err(PointCloudError::Io { .. })
    ));
    // Writers refuse what the format cannot hold.
    let e = write_point_cloud(&tmp("n.xyz"), &random_cloud(5, 2, true), None).unwrap_err();
    assert!(
        matches!(e, PointCloudError::CannotStore { .. }) && e.to_string().contains("n.xyz"),
        "{e}"
    );
}

#[test]
fn real_scans_have_their_documented_point_counts() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let reg = data.join("registration");
    let bun = read(&reg.join("clipper_bun10k/bun10k.ply")).unwrap();
    assert_eq!(bun.len(), 9992);
    assert!(bun.points.iter().all(|p| p.iter().all(|x| x.abs() < 1.0)));
    // Counts from each scan's header (ASCII PLY with a range_grid list element after the
    // vertices).
    for (scan, n) in [
        ("bun000", 40256),
        ("bun045", 40097),
        ("bun090", 30379),
        ("bun180", 40251),
        ("bun270", 31701),
        ("bun315", 35336),
        ("chin", 37738),
        ("ear_back", 32193),
        ("top2", 38298),
        ("top3", 36023),
    ] {
        let r = read_point_cloud(
            &reg.join(format!("stanford_bunny_scans/{scan}.ply")),
            &ReadOptions::default(),
        )
        .unwrap();
        assert_eq!(
            (r.cloud.len(), r.format),
            (n, PointCloudFormat::Ply(PlyEncoding::Ascii)),
            "{scan}"
        );
    }
    assert_eq!(
        read(&reg.join("lidar_small_gicp/source.ply"))
            .unwrap()
            .len(),
        69_792
    );
    assert_eq!(
        read(&reg.join("lidar_small_gicp/target.ply"))
            .unwrap()
            .len(),
        69_088
    );
    let target = read(&reg.join("3dmatch_mac_correspondences/target.ply")).unwrap();
    assert_eq!(target.len(), 251_544);
    // corr_data.txt: 6 columns; as XYZ its first three are the source points.
    let corr = read(&reg.join("3dmatch_mac_correspondences/corr_data.txt")).unwrap();
    assert_eq!(corr.len(), 5678);
}

#[test]
fn voxel_downsample_matches_a_brute_force_reference() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let n = 40_000; // above the parallel threshold
    let points: Vec<[f64; 3]> = (0..n)
        .map(|_| [0; 3].map(|_| rng.gen_range(-1.0..1.0)))
        .collect();
    let cloud = PointCloud::with_normals(points.clone(), vec![[0.0, 0.0, 1.0]; n]).unwrap();
    let voxel = 0.1;
    let down = voxel_downsample(&cloud, voxel).unwrap();
    let min = [0, 1, 2].map(|c| points.iter().map(|p| p[c]).fold(f64::INFINITY, f64::min));
    let mut cells: BTreeMap<[i64; 3], Vec<[f64; 3]>> = BTreeMap::new();
    for p in &points {
        cells
            .entry([0, 1, 2].map(|c| ((p[c] - min[c]) / voxel).floor() as i64))
            .or_default()
            .push(*p);
    }
    assert_eq!(down.len(), cells.len());
    for (got, members) in down.points.iter().zip(cells.values()) {
        let mean =
            [0, 1, 2].map(|c| members.iter().map(|p| p[c]).sum::<f64>() / members.len() as f64);
        assert_eq!(*got, mean);
    }
    assert!(down.normals.unwrap().iter().all(|n| *n == [0.0, 0.0, 1.0]));
    // Independent of the thread count.
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let again = pool.install(|| voxel_downsample(&cloud, voxel).unwrap());
        assert_eq!(again.points, down.points);
    }
    assert!(voxel_downsample(&cloud, 0.0).is_err());
    assert!(voxel_downsample(&cloud, f64::NAN).is_err());
    let mut bad = PointCloud::new(points);
    bad.points[7][1] = f64::NAN;
    let e = voxel_downsample(&bad, 0.1).unwrap_err();
    assert!(e.to_string().contains("point 7"), "{e}");
    assert!(voxel_downsample(&PointCloud::default(), 1.0)
        .unwrap()
        .is_empty());
}
