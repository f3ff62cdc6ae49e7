//! Mutation fuzzing of every reader, and the regression corpus of hostile inputs.
//!
//! Small valid files of every format are generated here (seeds), then mutated with a seeded
//! generator: byte-level mutants (bit flips, inserted/deleted/replaced bytes, inserted
//! numbers such as `4000000000`, truncation) and line-level mutants (lines duplicated,
//! deleted, swapped, repeated, numbers replaced, hostile lines inserted). For every mutant:
//! - no reader panics;
//! - a graph reader gives exactly the same result (graph and warnings, or the same error
//!   message) on its fast path as with the per-line rules alone, in a one-thread pool and in
//!   a two-thread pool (large seeds split into parallel pieces), plain or gzip-compressed;
//! - every accepted graph is well formed (CSR offsets, sorted rows, symmetric, loop-free);
//! - every accepted cloud is consistent (one normal per point, finite values).
//!
//! The mutant counts are fixed (no time-based loop), so the run is deterministic.

use accord_core::graph::io::{read_tuned, Tuning};
use accord_core::graph::{write_graph_to_writer, Graph, GraphFormat, ReadError, ReadGraph};
use accord_core::pointcloud::{
    read_point_cloud_from_bytes, write_point_cloud_to_bytes, NonFinite, PcdEncoding, PlyEncoding,
    PointCloud, PointCloudError, PointCloudFormat,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::io::Write;
use std::panic::{catch_unwind, AssertUnwindSafe};

const BYTE_MUTANTS: usize = 300;
const LINE_MUTANTS: usize = 300;

fn show(bytes: &[u8]) -> String {
    let s = String::from_utf8_lossy(&bytes[..bytes.len().min(300)]).into_owned();
    s.escape_debug().to_string()
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}

const TOKENS: [&[u8]; 14] = [
    b"4000000000",
    b"99999999999999999999",
    b"-1",
    b"0",
    b"1",
    b"+3",
    b"1e9",
    b"nan",
    b"inf",
    b"0007",
    b"\xff\xfe",
    b"\r",
    b"1.5",
    b"18446744073709551615",
];

const BYTES: [u8; 16] = [
    b'0', b'1', b'9', b' ', b'\n', b'\t', b'\r', b'-', b'+', b'.', b'e', b'%', b'#', b'c', 0, 0xff,
];

fn byte_mutant(rng: &mut ChaCha8Rng, seed: &[u8]) -> Vec<u8> {
    let mut m = seed.to_vec();
    for _ in 0..rng.gen_range(1..=3) {
        let at = if m.is_empty() {
            0
        } else {
            rng.gen_range(0..m.len())
        };
        match rng.gen_range(0..7) {
            0 if !m.is_empty() => m[at] ^= 1 << rng.gen_range(0..8),
            1 if !m.is_empty() => m[at] = BYTES[rng.gen_range(0..BYTES.len())],
            2 => m.insert(at, BYTES[rng.gen_range(0..BYTES.len())]),
            3 if !m.is_empty() => {
                m.remove(at);
            }
            4 => {
                let t = TOKENS[rng.gen_range(0..TOKENS.len())];
                m.splice(at..at, t.iter().copied());
            }
            5 => m.truncate(at),
            _ if !m.is_empty() => m[at] = rng.gen(),
            _ => {}
        }
    }
    m
}

fn line_mutant(rng: &mut ChaCha8Rng, seed: &[u8], extra: &[&[u8]]) -> Vec<u8> {
    let mut lines: Vec<Vec<u8>> = seed.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect();
    for _ in 0..rng.gen_range(1..=2) {
        let k = rng.gen_range(0..lines.len());
        match rng.gen_range(0..7) {
            0 => {
                let l = lines[k].clone();
                lines.insert(k, l);
            }
            1 if lines.len() > 1 => {
                lines.remove(k);
            }
            2 => {
                let j = rng.gen_range(0..lines.len());
                lines.swap(k, j);
            }
            3 => {
                let l = lines[k].clone();
                for _ in 0..rng.gen_range(2..60) {
                    lines.insert(k, l.clone());
                }
            }
            4 => {
                // one whitespace-separated token replaced
                let toks: Vec<Vec<u8>> =
                    lines[k].split(|&b| b == b' ').map(<[u8]>::to_vec).collect();
                if !toks.is_empty() {
                    let mut toks = toks;
                    let t = rng.gen_range(0..toks.len());
                    toks[t] = TOKENS[rng.gen_range(0..TOKENS.len())].to_vec();
                    lines[k] = toks.join(&b' ');
                }
            }
            _ => {
                let l = extra[rng.gen_range(0..extra.len())].to_vec();
                lines.insert(k, l);
            }
        }
    }
    lines.join(&b'\n')
}

/// The CSR invariants every graph must hold.
fn check_graph(g: &Graph, what: &str) {
    let (offsets, adj) = g.csr();
    let n = g.n();
    assert_eq!(offsets.len(), n + 1, "{what}");
    assert_eq!(offsets[0], 0, "{what}");
    assert_eq!(offsets[n], adj.len(), "{what}");
    assert_eq!(adj.len() % 2, 0, "{what}");
    for v in 0..n as u32 {
        let row = g.neighbors(v);
        assert!(row.windows(2).all(|w| w[0] < w[1]), "{what}: row {v}");
        for &w in row {
            assert!((w as usize) < n && w != v, "{what}: {v}-{w}");
            assert!(g.neighbors(w).binary_search(&v).is_ok(), "{what}: {v}-{w}");
        }
    }
}

/// A comparable outcome of a read: the graph and warnings, or the error's message.
fn outcome(r: Result<(ReadGraph, usize), ReadError>) -> Result<(Graph, Vec<String>), String> {
    r.map(|(g, _)| (g.graph, g.warnings))
        .map_err(|e| e.to_string())
}

/// Reads `bytes` four ways (fast path, per-line rules; one and two threads) and checks that
/// they agree, that nothing panics, and that an accepted graph is well formed.
fn check_graph_input(bytes: &[u8], format: Option<GraphFormat>, pools: &[rayon::ThreadPool]) {
    let read = |tuning: Tuning| {
        catch_unwind(AssertUnwindSafe(|| {
            outcome(read_tuned(bytes, format, "mutant", tuning))
        }))
        .unwrap_or_else(|_| panic!("reader panicked on {format:?} {:?}", show(bytes)))
    };
    let reference = read(Tuning {
        line_by_line: true,
        ..Tuning::default()
    });
    for pool in pools {
        let fast = pool.install(|| read(Tuning::default()));
        assert_eq!(
            fast,
            reference,
            "fast path differs ({} threads) on {format:?} {:?}",
            pool.current_num_threads(),
            show(bytes)
        );
    }
    if let Ok((g, _)) = &reference {
        check_graph(g, &show(bytes));
    }
}

fn pools() -> Vec<rayon::ThreadPool> {
    [1, 2]
        .map(|t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
        })
        .into()
}

fn random_graph(seed: u64, n: usize, draws: usize) -> Graph {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let edges: Vec<(u32, u32)> = (0..draws)
        .map(|_| (rng.gen_range(0..n as u32), rng.gen_range(0..n as u32)))
        .collect();
    Graph::from_edges(n, edges).unwrap()
}

fn written(g: &Graph, format: GraphFormat) -> Vec<u8> {
    let mut out = Vec::new();
    write_graph_to_writer(&mut out, g, format).unwrap();
    out
}

fn graph_seeds() -> Vec<(GraphFormat, Vec<u8>)> {
    use GraphFormat::{Dimacs as D, EdgeList as E, MatrixMarket as M};
    let g = random_graph(1, 9, 20);
    let s = |t: &str| t.as_bytes().to_vec();
    vec![
        (D, written(&g, D)),
        (M, written(&g, M)),
        (E, written(&g, E)),
        (D, s("c x\r\np col 5 4\r\ne 1 2\r\ne\t2 3\r\nc mid\r\ne 3 3\r\ne 5 1\r\n")),
        (
            M,
            s("%%MatrixMarket matrix coordinate real general\n% c\n4 4 4\n1 2 0.5\n2 1 -1e3\n3 3 7\n4 2 2.\n"),
        ),
        (
            M,
            s("%%MatrixMarket matrix coordinate integer symmetric\n3 3 2\n2 1 -4\n3 2 12\n"),
        ),
        (E, s("# snap\n0 1\n1 2\n2 0\n\n% c\n3 1\n")),
        (E, s("6 3\n0 1\n1 5\n4 2")),
    ]
}

const GRAPH_LINES: [&[u8]; 12] = [
    b"p edge 4000000000 1",
    b"p edge 3 1",
    b"e 1 1",
    b"e 1 2",
    b"e 4000000000 1",
    b"c comment",
    b"% comment",
    b"# comment",
    b"",
    b"0 0",
    b"1 2 3",
    b"3 3 1",
];

#[test]
fn graph_readers_survive_mutants_and_the_fast_path_matches_the_line_rules() {
    let pools = pools();
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    for (format, seed) in graph_seeds() {
        check_graph_input(&seed, Some(format), &pools);
        for k in 0..BYTE_MUTANTS + LINE_MUTANTS {
            let m = if k < BYTE_MUTANTS {
                byte_mutant(&mut rng, &seed)
            } else {
                line_mutant(&mut rng, &seed, &GRAPH_LINES)
            };
            let given = if k % 2 == 0 { Some(format) } else { None };
            check_graph_input(&m, given, &pools);
        }
        // gzip: the compressed stream mutated (corrupt streams must fail cleanly), and the
        // mutants of the text compressed (same outcome as plain).
        let gz = gzip(&seed);
        for _ in 0..BYTE_MUTANTS / 3 {
            let m = byte_mutant(&mut rng, &gz);
            check_graph_input(&m, Some(format), &pools);
        }
        for _ in 0..LINE_MUTANTS / 3 {
            let m = line_mutant(&mut rng, &seed, &GRAPH_LINES);
            let plain = outcome(read_tuned(
                &m[..],
                Some(format),
                "mutant",
                Tuning::default(),
            ));
            let packed = outcome(read_tuned(
                &gzip(&m)[..],
                Some(format),
                "mutant",
                Tuning::default(),
            ));
            assert_eq!(plain, packed, "gzip differs on {:?}", show(&m));
        }
    }
}

#[test]
fn large_files_split_into_parallel_pieces_keep_exact_lines() {
    // Files of a few MB, so that blocks split into pieces; a mutation near the end of a
    // piece must still be reported on its exact line.
    let pools = pools();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let g = random_graph(3, 30_000, 150_000);
    for format in GraphFormat::ALL {
        let seed = written(&g, format);
        assert!(seed.len() > 1 << 20);
        check_graph_input(&seed, Some(format), &pools);
        for _ in 0..6 {
            let mut m = seed.clone();
            let at = rng.gen_range(seed.len() / 2..seed.len());
            let t = TOKENS[rng.gen_range(0..TOKENS.len())];
            m.splice(at..at, t.iter().copied());
            check_graph_input(&m, Some(format), &pools);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Point clouds

fn cloud_seeds() -> Vec<(PointCloudFormat, Vec<u8>)> {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let points: Vec<[f64; 3]> = (0..6)
        .map(|_| [0; 3].map(|_| rng.gen_range(-9.0..9.0)))
        .collect();
    let normals: Vec<[f64; 3]> = (0..6).map(|k| [0.0, (k % 2) as f64, 1.0]).collect();
    let plain = PointCloud::new(points.clone());
    let with_normals = PointCloud::with_normals(points, normals).unwrap();
    let mut seeds = Vec::new();
    for format in PointCloudFormat::ALL {
        for cloud in [&plain, &with_normals] {
            if let Ok(bytes) = write_point_cloud_to_bytes(cloud, format) {
                seeds.push((format, bytes));
            }
        }
    }
    // A PLY with a face element and an element before the vertices; a PCD with COUNT.
    seeds.push((
        PointCloudFormat::Ply(PlyEncoding::Ascii),
        b"ply\nformat ascii 1.0\nelement cam 1\nproperty float f\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nproperty list uchar int l\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n1\n1 2 3 2 4 5\n4 5 6 0\n3 0 1 1\n".to_vec(),
    ));
    seeds.push((
        PointCloudFormat::Pcd(PcdEncoding::Ascii),
        b"VERSION 0.7\nFIELDS h x y z\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 2 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 4 5\n6 7 8 9 0\n".to_vec(),
    ));
    seeds
}

const CLOUD_LINES: [&[u8]; 10] = [
    b"element vertex 4000000000",
    b"property float x",
    b"format ascii 2.0",
    b"COUNT 4000000000 1 1",
    b"POINTS 4000000000",
    b"WIDTH 4000000000",
    b"1 2 3",
    b"nan nan nan",
    b"",
    b"end_header",
];

fn check_cloud_input(bytes: &[u8], format: PointCloudFormat) {
    for policy in [NonFinite::Error, NonFinite::Drop] {
        let r = catch_unwind(AssertUnwindSafe(|| {
            read_point_cloud_from_bytes(bytes, "mutant", format, policy)
        }))
        .unwrap_or_else(|_| panic!("{format} reader panicked on {:?}", show(bytes)));
        match r {
            Ok(read) => {
                let c = &read.cloud;
                if let Some(n) = &c.normals {
                    assert_eq!(n.len(), c.points.len(), "{:?}", show(bytes));
                }
                let values = c.points.iter().chain(c.normals.iter().flatten());
                assert!(values.flatten().all(|x| x.is_finite()), "{:?}", show(bytes));
                assert!(c.len() + read.dropped <= bytes.len(), "{:?}", show(bytes));
                if policy == NonFinite::Error {
                    assert_eq!(read.dropped, 0);
                }
            }
            Err(e) => {
                let m = e.to_string();
                assert!(m.starts_with("mutant"), "{m}");
                assert!(!m.contains('\n'), "one line: {m}");
            }
        }
    }
}

#[test]
fn point_cloud_readers_survive_mutants() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for (format, seed) in cloud_seeds() {
        check_cloud_input(&seed, format);
        assert!(read_point_cloud_from_bytes(&seed, "seed", format, NonFinite::Error).is_ok());
        for k in 0..BYTE_MUTANTS + LINE_MUTANTS {
            let m = if k < BYTE_MUTANTS {
                byte_mutant(&mut rng, &seed)
            } else {
                line_mutant(&mut rng, &seed, &CLOUD_LINES)
            };
            check_cloud_input(&m, format);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Regression corpus: the hostile inputs of issue 12 (items 1 and 6), each a typed error.

fn graph_err(bytes: &[u8], format: Option<GraphFormat>) -> ReadError {
    read_tuned(bytes, format, "h", Tuning::default())
        .map(|(g, _)| g.graph)
        .unwrap_err()
}

#[test]
fn header_claims_beyond_the_data_are_typed_errors() {
    let e = graph_err(b"p edge 4000000000 1\ne 1 2\n", None);
    assert!(
        matches!(
            e,
            ReadError::HeaderExceedsData {
                line: 1,
                declared: 4_000_000_000,
                edges: 1,
                ..
            }
        ),
        "{e}"
    );
    assert!(
        e.to_string()
            .starts_with("h:1: header declares 4000000000 vertices; the file holds 1 edge(s)"),
        "{e}"
    );
    // 25 bytes must not cost gigabytes: an error, at once.
    let e = graph_err(b"p edge 100000000 1\ne 1 2\n", None);
    assert!(matches!(e, ReadError::HeaderExceedsData { .. }), "{e}");
    let e = graph_err(
        b"%%MatrixMarket matrix coordinate pattern symmetric\n4000000000 4000000000 1\n1 2\n",
        None,
    );
    assert!(
        matches!(e, ReadError::HeaderExceedsData { line: 2, .. }),
        "{e}"
    );
    let e = graph_err(b"4000000000 1\n0 1\n", Some(GraphFormat::EdgeList));
    assert!(
        matches!(e, ReadError::HeaderExceedsData { line: 1, .. }),
        "{e}"
    );
    for text in [&b"0 3999999999\n"[..], b"0 1\n1 3999999999\n"] {
        let e = graph_err(text, Some(GraphFormat::EdgeList));
        assert!(
            matches!(
                e,
                ReadError::IdsExceedData {
                    needed: 4_000_000_000,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("renumber"), "{e}");
    }
    // What the rule still accepts: isolated vertices within the allowance, ids of the data.
    let ok = read_tuned(
        &b"p edge 1000000 1\ne 1 1000000\n"[..],
        None,
        "ok",
        Tuning::default(),
    )
    .unwrap()
    .0;
    assert_eq!((ok.graph.n(), ok.graph.m()), (1_000_000, 1));
}

#[test]
fn duplicate_edges_are_merged_while_streaming() {
    // The gzip bomb of issue 12, scaled down: 3 M copies of one edge (18 MB of text, 18 kB
    // compressed). With compaction at 64 k pairs the reader never holds more than that plus
    // one block; without it, all 3 M pairs.
    let copies = 3_000_000;
    let mut text = b"p edge 2 3000000\n".to_vec();
    for _ in 0..copies {
        text.extend_from_slice(b"e 1 2\n");
    }
    let gz = gzip(&text);
    let tuning = Tuning {
        compact_at: 1 << 16,
        ..Tuning::default()
    };
    let (read, peak) = read_tuned(&gz[..], None, "bomb.clq.gz", tuning).unwrap();
    assert_eq!((read.graph.n(), read.graph.m()), (2, 1));
    let block_pairs = (4 << 20) / 6 + 1;
    assert!(peak <= (1 << 16) + block_pairs, "held {peak} pairs");
    assert!(peak < copies / 2, "held {peak} pairs");
    assert_eq!(
        read.warnings,
        vec![format!(
            "bomb.clq.gz: dropped 0 self-loop(s) and merged {} duplicate edge(s)",
            copies - 1
        )]
    );
}

fn cloud_err(bytes: &[u8], format: PointCloudFormat) -> String {
    match read_point_cloud_from_bytes(bytes, "c", format, NonFinite::Error) {
        Ok(r) => panic!("accepted {} points from {:?}", r.cloud.len(), show(bytes)),
        Err(e @ (PointCloudError::Malformed { .. } | PointCloudError::Unsupported { .. })) => {
            e.to_string()
        }
        Err(e) => panic!("unexpected error {e}"),
    }
}

#[test]
fn strict_point_cloud_formats() {
    let ply_ascii = PointCloudFormat::Ply(PlyEncoding::Ascii);
    let pcd = PointCloudFormat::Pcd(PcdEncoding::Ascii);
    let head = "ply\nformat ascii 1.0\nelement vertex 400\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    let rows = |k: usize| (0..k).map(|i| format!("{i} 1 2\n")).collect::<String>();
    // 400 declared, 500 rows: the first surplus row (line 8 + 400) is named.
    let m = cloud_err(format!("{head}{}", rows(500)).as_bytes(), ply_ascii);
    assert!(
        m.starts_with("c:408: more data than the header declares"),
        "{m}"
    );
    assert!(read_point_cloud_from_bytes(
        format!("{head}{}", rows(400)).as_bytes(),
        "c",
        ply_ascii,
        NonFinite::Error
    )
    .is_ok());
    let m = cloud_err(
        format!("{}{}", head.replace("1.0", "2.0"), rows(400)).as_bytes(),
        ply_ascii,
    );
    assert!(m.starts_with("c:2: unsupported PLY version \"2.0\""), "{m}");
    let m = cloud_err(
        format!(
            "{}{}",
            head.replace("property float z\n", "property float z\nproperty float x\n"),
            rows(400)
        )
        .as_bytes(),
        ply_ascii,
    );
    assert!(
        m.starts_with("c:7: property \"x\" appears twice in element \"vertex\""),
        "{m}"
    );
    // binary PLY with bytes beyond its elements
    let cloud = PointCloud::new(vec![[1.0, 2.0, 3.0]; 4]);
    let mut bin =
        write_point_cloud_to_bytes(&cloud, PointCloudFormat::Ply(PlyEncoding::BinaryBigEndian))
            .unwrap();
    bin.extend([0u8; 24]);
    let m = cloud_err(&bin, ply_ascii);
    assert!(m.contains("24 bytes after the last element"), "{m}");
    // PCD: POINTS 400 and 500 rows; binary with extra bytes
    let pcd_head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 400\nHEIGHT 1\nPOINTS 400\nDATA ascii\n";
    let m = cloud_err(format!("{pcd_head}{}", rows(500)).as_bytes(), pcd);
    assert!(
        m.starts_with("c:409: more points than the 400 declared"),
        "{m}"
    );
    let mut bin =
        write_point_cloud_to_bytes(&cloud, PointCloudFormat::Pcd(PcdEncoding::Binary)).unwrap();
    bin.extend([0u8; 8]);
    let m = cloud_err(&bin, pcd);
    assert!(m.contains("8 bytes after the 4 points"), "{m}");
    let m = cloud_err(
        format!(
            "{}{}",
            pcd_head.replace("FIELDS x y z", "FIELDS x y x"),
            rows(400)
        )
        .as_bytes(),
        pcd,
    );
    assert!(m.contains("field x appears twice"), "{m}");
    // NPY with bytes beyond its shape
    let mut npy = write_point_cloud_to_bytes(&cloud, PointCloudFormat::Npy).unwrap();
    npy.push(0);
    let m = cloud_err(&npy, PointCloudFormat::Npy);
    assert!(m.contains("1 extra bytes after the data"), "{m}");
}

#[test]
fn point_cloud_header_sizes_cannot_allocate_beyond_the_data() {
    let pcd = |count: &str, data: &str, body: &[u8]| {
        let mut b = format!("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT {count}\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA {data}\n").into_bytes();
        b.extend_from_slice(body);
        b
    };
    let f = PointCloudFormat::Pcd(PcdEncoding::Binary);
    for count in [
        "4000000000 1 1",
        "1 4000000000 1",
        "1 1 18446744073709551615",
        "4611686018427387904 4611686018427387904 1",
    ] {
        for data in ["ascii", "binary"] {
            let m = cloud_err(&pcd(count, data, b"1 2 3\n4 5 6\n"), f);
            assert!(m.starts_with("c:"), "{m}");
        }
    }
    let m = cloud_err(&pcd("1 0 1", "ascii", b"1 2\n3 4\n"), f);
    assert!(m.contains("COUNT 0"), "{m}");
    let ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0\0\0\0\0\0\0\0\0";
    let m = cloud_err(ply, PointCloudFormat::Ply(PlyEncoding::Ascii));
    assert!(m.contains("truncated"), "{m}");
    let ascii = b"ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n";
    let m = cloud_err(ascii, PointCloudFormat::Ply(PlyEncoding::Ascii));
    assert!(
        m.contains("file ends after 1 of the 4000000000 vertices"),
        "{m}"
    );
    let header = "{'descr': '<f4', 'fortran_order': False, 'shape': (4000000000, 3), }";
    let mut npy = b"\x93NUMPY\x01\x00".to_vec();
    npy.extend((header.len() as u16).to_le_bytes());
    npy.extend(header.as_bytes());
    npy.extend([0u8; 12]);
    let m = cloud_err(&npy, PointCloudFormat::Npy);
    assert!(m.contains("truncated"), "{m}");
}
