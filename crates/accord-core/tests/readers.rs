//! Graph readers and writers: round trips, malformed input, MatrixMarket triangles, warnings,
//! and the real benchmark files in `shared/data`.

mod common;

use accord_core::graph::{
    read_graph, read_graph_from_reader, write_graph, write_graph_to_writer, Graph, GraphFormat,
    ReadError, ReadGraph,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;
use std::io::Write;
use std::path::PathBuf;

const FORMATS: [(GraphFormat, &str); 3] = [
    (GraphFormat::Dimacs, "clq"),
    (GraphFormat::MatrixMarket, "mtx"),
    (GraphFormat::EdgeList, "txt"),
];

/// A fresh scratch directory for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("readers-{test}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A G(n, p)-like random graph with `m` edge draws (duplicates and loops are merged/dropped
/// by `from_edges`), so isolated vertices, including the last ones, occur.
fn random_graph(seed: u64, n: usize, draws: usize) -> Graph {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let edges: Vec<(u32, u32)> = (0..draws)
        .map(|_| (rng.gen_range(0..n as u32), rng.gen_range(0..n as u32)))
        .collect();
    Graph::from_edges(n, edges.iter().copied()).unwrap()
}

fn read_bytes(
    name: &str,
    format: Option<GraphFormat>,
    bytes: &[u8],
) -> Result<ReadGraph, ReadError> {
    read_graph_from_reader(bytes, format, name)
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    enc.write_all(bytes).unwrap();
    enc.finish().unwrap()
}

fn edges_of(g: &Graph) -> Vec<(u32, u32)> {
    g.edges().collect()
}

// ---------------------------------------------------------------------------------------
// Round trips

#[test]
fn round_trips_every_format_plain_and_gzip() {
    let dir = scratch("round-trip");
    let graphs = [
        Graph::empty(0).unwrap(),
        Graph::empty(5).unwrap(),
        Graph::from_edges(2, [(0, 1)]).unwrap(),
        random_graph(1, 30, 60),
        random_graph(2, 500, 4000),
        random_graph(3, 3000, 100),
    ];
    for (i, g) in graphs.iter().enumerate() {
        for (format, ext) in FORMATS {
            for gz in ["", ".gz"] {
                let path = dir.join(format!("g{i}.{ext}{gz}"));
                write_graph(&path, g, format).unwrap();
                let raw = std::fs::read(&path).unwrap();
                assert_eq!(raw.starts_with(&[0x1f, 0x8b]), !gz.is_empty(), "{path:?}");
                for given in [None, Some(format)] {
                    let read = read_graph(&path, given).unwrap();
                    assert_eq!(&read.graph, g, "{path:?}");
                    assert_eq!(read.format, format);
                    assert!(read.warnings.is_empty(), "{:?}", read.warnings);
                }
            }
        }
    }
}

#[test]
fn in_memory_round_trip_and_content_sniffing() {
    let g = random_graph(4, 200, 1500);
    for (format, _) in FORMATS {
        let mut bytes = Vec::new();
        write_graph_to_writer(&mut bytes, &g, format).unwrap();
        let read = read_bytes("mem", None, &bytes).unwrap();
        assert_eq!((read.graph == g, read.format), (true, format));
        let read = read_bytes("mem.gz", None, &gzip(&bytes)).unwrap();
        assert_eq!((read.graph == g, read.format), (true, format));
    }
}

#[test]
fn gzip_is_detected_by_magic_bytes_not_name() {
    let dir = scratch("magic");
    let g = random_graph(5, 100, 400);
    for (format, ext) in FORMATS {
        let gz = dir.join(format!("g.{ext}.gz"));
        write_graph(&gz, &g, format).unwrap();
        // compressed content under a plain name, and under a name with no extension at all
        for name in [format!("plain.{ext}"), "noext".to_owned()] {
            let path = dir.join(name);
            std::fs::copy(&gz, &path).unwrap();
            let read = read_graph(&path, None).unwrap();
            assert_eq!((read.graph == g, read.format), (true, format), "{path:?}");
        }
        // plain content under a .gz name
        let fake = dir.join(format!("fake.{ext}.gz"));
        let mut plain = Vec::new();
        write_graph_to_writer(&mut plain, &g, format).unwrap();
        std::fs::write(&fake, plain).unwrap();
        assert_eq!(read_graph(&fake, None).unwrap().graph, g);
    }
}

#[test]
fn extension_decides_over_content_and_explicit_format_over_both() {
    let dir = scratch("extension");
    // a DIMACS body behind an edge-list extension fails as an edge list...
    let path = dir.join("g.edges");
    std::fs::write(&path, "p edge 2 1\ne 1 2\n").unwrap();
    let err = read_graph(&path, None).unwrap_err();
    assert!(matches!(err, ReadError::BadLine { line: 1, .. }), "{err}");
    // ...and succeeds when the format is given
    let read = read_graph(&path, Some(GraphFormat::Dimacs)).unwrap();
    assert_eq!(edges_of(&read.graph), vec![(0, 1)]);
    for (name, format) in [
        ("a.dimacs", GraphFormat::Dimacs),
        ("a.COL", GraphFormat::Dimacs),
        ("a.mtx.GZ", GraphFormat::MatrixMarket),
        ("a.el", GraphFormat::EdgeList),
        ("a.tsv", GraphFormat::EdgeList),
        ("a.edgelist", GraphFormat::EdgeList),
    ] {
        assert_eq!(
            GraphFormat::from_path(name.as_ref()),
            Some(format),
            "{name}"
        );
    }
    for name in ["a.csv", "a", "a.gz", "clq"] {
        assert_eq!(GraphFormat::from_path(name.as_ref()), None, "{name}");
    }
    for format in GraphFormat::ALL {
        assert_eq!(format.name().parse::<GraphFormat>().unwrap(), format);
    }
    assert!("graphml".parse::<GraphFormat>().is_err());
}

// ---------------------------------------------------------------------------------------
// Format details

#[test]
fn dimacs_comments_tabs_crlf_and_col_header() {
    let text = "c hi\r\nc\r\np col  4\t3 \r\n\r\ne 1 2\r\ne 4\t3\r\nc mid\r\ne 2 3";
    let read = read_bytes("x.clq", None, text.as_bytes()).unwrap();
    assert_eq!(read.format, GraphFormat::Dimacs);
    assert_eq!(read.graph.n(), 4);
    assert_eq!(edges_of(&read.graph), vec![(0, 1), (1, 2), (2, 3)]);
    assert!(read.warnings.is_empty());
}

#[test]
fn mtx_upper_triangle_symmetric_file_is_read_whole() {
    // PMC stops at the first entry above the diagonal and would read no edges at all here.
    let text = "%%MatrixMarket matrix coordinate pattern symmetric\n% upper triangle only\n\
                4 4 4\n1 2\n1 3\n2 4\n3 4\n";
    let read = read_bytes("upper.mtx", None, text.as_bytes()).unwrap();
    assert_eq!(read.format, GraphFormat::MatrixMarket);
    assert_eq!(edges_of(&read.graph), vec![(0, 1), (0, 2), (1, 3), (2, 3)]);
    // mixed triangles, the diagonal dropped, real values ignored
    let text = "%%MatrixMarket matrix coordinate real symmetric\n4 4 5\n2 1 0.5\n1 3 -1e-3\n\
                4 4 2.0\n3 4 7\n4 2 0\n";
    let read = read_bytes("mixed.mtx", None, text.as_bytes()).unwrap();
    assert_eq!(edges_of(&read.graph), vec![(0, 1), (0, 2), (1, 3), (2, 3)]);
    assert!(read.warnings.is_empty());
}

#[test]
fn mtx_general_matrix_is_symmetrised() {
    // both triangles, one entry without its mirror, a diagonal entry, integer values
    let text = "%%MatrixMarket matrix coordinate integer general\n%c\n5 5 7\n1 2 3\n2 1 3\n\
                3 1 -2\n4 5 1\n5 4 1\n5 5 9\n2 3 0\n";
    let read = read_bytes("general.mtx", None, text.as_bytes()).unwrap();
    assert_eq!(read.graph.n(), 5);
    assert_eq!(edges_of(&read.graph), vec![(0, 1), (0, 2), (1, 2), (3, 4)]);
    assert!(read.warnings.is_empty());
    let skew = "%%MatrixMarket matrix coordinate real skew-symmetric\n3 3 1\n3 1 -1.5\n";
    let read = read_bytes("skew.mtx", None, skew.as_bytes()).unwrap();
    assert_eq!(edges_of(&read.graph), vec![(0, 2)]);
}

type Edges = Vec<(u32, u32)>;

#[test]
fn edge_list_header_rule() {
    let cases: [(&str, usize, Edges); 9] = [
        // SNAP layout: comments, header, exactly m lines
        ("# c\n# n m\n5 2\n0 1\n3 1\n", 5, vec![(0, 1), (1, 3)]),
        // header with isolated trailing vertices and % comments, tabs
        ("% x\n10\t1\n2\t3\n", 10, vec![(2, 3)]),
        // headerless: the first line names an id the rest exceed, so it is an edge
        ("0 1\n1 2\n2 3\n", 4, vec![(0, 1), (1, 2), (2, 3)]),
        // a single line is an edge...
        ("0 1\n", 2, vec![(0, 1)]),
        ("7 3", 8, vec![(3, 7)]),
        // ...unless it reads `n 0`
        ("3 0\n", 3, vec![]),
        ("0 0\n", 0, vec![]),
        // headerless with a self-loop-free first edge whose u exceeds later ids is ambiguous:
        // read as a header (with a warning, tested below)
        ("4 9\n0 1\n", 4, vec![(0, 1)]),
        // blank lines and CRLF
        ("\n1 2\r\n\r\n2 0\r\n", 3, vec![(0, 2), (1, 2)]),
    ];
    for (text, n, edges) in cases {
        let read = read_bytes("e.txt", Some(GraphFormat::EdgeList), text.as_bytes())
            .unwrap_or_else(|e| panic!("{text:?}: {e}"));
        assert_eq!(
            (read.graph.n(), edges_of(&read.graph)),
            (n, edges),
            "{text:?}"
        );
    }
}

#[test]
fn edge_count_disagreeing_with_header_is_a_warning() {
    let read = read_bytes("few.clq", None, b"p edge 4 5\ne 1 2\ne 2 3\ne 3 4\n").unwrap();
    assert_eq!(read.graph.m(), 3);
    assert_eq!(read.warnings.len(), 1);
    assert!(
        read.warnings[0].starts_with("few.clq: "),
        "{}",
        read.warnings[0]
    );
    assert!(
        read.warnings[0].contains("declares 5 edges but 3"),
        "{}",
        read.warnings[0]
    );

    let read = read_bytes("few.txt", None, b"# n m\n6 3\n0 1\n4 5\n").unwrap();
    assert_eq!((read.graph.n(), read.graph.m()), (6, 2));
    assert_eq!(read.warnings.len(), 1);
    assert!(read.warnings[0].starts_with("few.txt: "));
    assert!(
        read.warnings[0].contains("declares 3 edges but 2"),
        "{}",
        read.warnings[0]
    );

    // a would-be header (m matches the line count) contradicted by a later id
    let read = read_bytes("amb.txt", None, b"3 2\n0 1\n1 7\n").unwrap();
    assert_eq!((read.graph.n(), read.graph.m()), (8, 3));
    assert_eq!(read.warnings.len(), 1);
    assert!(
        read.warnings[0].contains("looks like an 'n m' header"),
        "{}",
        read.warnings[0]
    );
}

#[test]
fn duplicates_and_self_loops_are_merged_into_one_warning() {
    let read = read_bytes(
        "d.clq",
        None,
        b"p edge 3 5\ne 1 2\ne 2 1\ne 3 3\ne 1 2\ne 2 3\n",
    )
    .unwrap();
    assert_eq!(edges_of(&read.graph), vec![(0, 1), (1, 2)]);
    assert_eq!(
        read.warnings,
        vec!["d.clq: dropped 1 self-loop(s) and merged 2 duplicate edge(s)".to_owned()]
    );
    let read = read_bytes("d.txt", None, b"0 1\n1 0\n2 2\n").unwrap();
    assert_eq!((read.graph.n(), read.graph.m()), (3, 1));
    assert_eq!(read.warnings.len(), 1);
}

// ---------------------------------------------------------------------------------------
// Malformed input

/// The variant name of an error (for table-driven assertions).
fn variant(e: &ReadError) -> &'static str {
    match e {
        ReadError::Io { .. } => "Io",
        ReadError::Stream { .. } => "Stream",
        ReadError::Empty { .. } => "Empty",
        ReadError::Binary { .. } => "Binary",
        ReadError::MissingHeader { .. } => "MissingHeader",
        ReadError::BadHeader { .. } => "BadHeader",
        ReadError::NotNumber { .. } => "NotNumber",
        ReadError::VertexOutOfRange { .. } => "VertexOutOfRange",
        ReadError::TooManyVertices { .. } => "TooManyVertices",
        ReadError::PartialLine { .. } => "PartialLine",
        ReadError::BadLine { .. } => "BadLine",
        ReadError::Truncated { .. } => "Truncated",
        ReadError::TooManyEntries { .. } => "TooManyEntries",
        _ => "unknown",
    }
}

const MTX: &str = "%%MatrixMarket matrix coordinate pattern symmetric\n";

/// (format, content, expected variant, expected line or 0 for none)
fn malformed_cases() -> Vec<(GraphFormat, Vec<u8>, &'static str, usize)> {
    use GraphFormat::{Dimacs as D, EdgeList as E, MatrixMarket as M};
    let garbage: Vec<u8> = {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        (0..4096).map(|_| rng.gen::<u8>()).collect()
    };
    let s = |t: &str| t.as_bytes().to_vec();
    vec![
        // DIMACS
        (D, s(""), "Empty", 0),
        (D, s("\n  \n\t\n"), "Empty", 0),
        (D, s("c only\nc comments\n"), "MissingHeader", 2),
        (D, s("c x\ne 1 2\n"), "MissingHeader", 2),
        (D, s("p edge x 3\n"), "BadHeader", 1),
        (D, s("p edge -3 3\n"), "BadHeader", 1),
        (D, s("p edge 3 -1\n"), "BadHeader", 1),
        (D, s("p edge 3\ne 1 2\n"), "BadHeader", 1),
        (D, s("p edge 3 1 extra\n"), "BadHeader", 1),
        (D, s("p graph 3 1\n"), "BadHeader", 1),
        (D, s("p edge 3 1\np edge 3 1\n"), "BadHeader", 2),
        (D, s("p edge 5000000000 1\n"), "TooManyVertices", 1),
        (
            D,
            s("p edge 99999999999999999999999 1\n"),
            "TooManyVertices",
            1,
        ),
        (D, s("p edge 3 2\ne 1 2\ne 1 4\n"), "VertexOutOfRange", 3),
        (D, s("p edge 3 1\ne 0 1\n"), "VertexOutOfRange", 2),
        (D, s("p edge 3 1\ne -1 2\n"), "VertexOutOfRange", 2),
        (D, s("p edge 3 1\ne 1 x\n"), "NotNumber", 2),
        (D, s("p edge 3 1\ne 1 2.0\n"), "NotNumber", 2),
        (D, s("p edge 3 2\ne 1 2\ne 2"), "PartialLine", 3),
        (D, s("p edge 3 2\ne 1 2\ne\n"), "PartialLine", 3),
        (D, s("p edge 3 1\ne 1 2 3\n"), "BadLine", 2),
        (D, s("p edge 3 1\na 1 2\n"), "BadLine", 2),
        (D, b"p edge 3 1\ne 1 \xff\xfe\n".to_vec(), "Binary", 2),
        (D, b"p edge 3 1\n\x00\x01\x02\n".to_vec(), "Binary", 2),
        (D, garbage.clone(), "Binary", 1),
        // MatrixMarket
        (M, s(""), "Empty", 0),
        (M, s("3 3 1\n1 2\n"), "MissingHeader", 1),
        (M, s(MTX), "MissingHeader", 2),
        (
            M,
            format!("{MTX}% only a comment\n").into_bytes(),
            "MissingHeader",
            3,
        ),
        (
            M,
            s("%%MatrixMarket matrix array real general\n2 2\n"),
            "BadHeader",
            1,
        ),
        (
            M,
            s("%%MatrixMarket matrix coordinate complex general\n"),
            "BadHeader",
            1,
        ),
        (
            M,
            s("%%MatrixMarket matrix coordinate real hermitian\n"),
            "BadHeader",
            1,
        ),
        (
            M,
            s("%%MatrixMarket vector coordinate real general\n"),
            "BadHeader",
            1,
        ),
        (
            M,
            s("%%MatrixMarket matrix coordinate pattern\n"),
            "BadHeader",
            1,
        ),
        (M, format!("{MTX}3 4 1\n1 2\n").into_bytes(), "BadHeader", 2),
        (M, format!("{MTX}3 3\n1 2\n").into_bytes(), "BadHeader", 2),
        (M, format!("{MTX}3 3 x\n").into_bytes(), "BadHeader", 2),
        (
            M,
            format!("{MTX}5000000000 5000000000 0\n").into_bytes(),
            "TooManyVertices",
            2,
        ),
        (
            M,
            format!("{MTX}3 3 3\n1 2\n2 3\n").into_bytes(),
            "Truncated",
            5,
        ),
        (
            M,
            format!("{MTX}3 3 1\n1 2\n2 3\n").into_bytes(),
            "TooManyEntries",
            4,
        ),
        (
            M,
            format!("{MTX}3 3 1\n1 4\n").into_bytes(),
            "VertexOutOfRange",
            3,
        ),
        (
            M,
            format!("{MTX}3 3 1\n0 1\n").into_bytes(),
            "VertexOutOfRange",
            3,
        ),
        (
            M,
            format!("{MTX}3 3 1\n1 -2\n").into_bytes(),
            "VertexOutOfRange",
            3,
        ),
        (
            M,
            format!("{MTX}3 3 1\n1 2 1.0\n").into_bytes(),
            "BadLine",
            3,
        ),
        (
            M,
            format!("{MTX}3 3 2\n1 2\n3").into_bytes(),
            "PartialLine",
            4,
        ),
        (
            M,
            s("%%MatrixMarket matrix coordinate real general\n3 3 1\n1 2\n"),
            "PartialLine",
            3,
        ),
        (
            M,
            s("%%MatrixMarket matrix coordinate real general\n3 3 1\n1 2 x\n"),
            "NotNumber",
            3,
        ),
        (
            M,
            s("%%MatrixMarket matrix coordinate real general\n3 3 1\n1 2 nan\n"),
            "NotNumber",
            3,
        ),
        (
            M,
            s("%%MatrixMarket matrix coordinate integer general\n3 3 1\n1 2 1.5\n"),
            "NotNumber",
            3,
        ),
        (
            M,
            format!("{MTX}3 3 1\n\x00\x00\x00\n").into_bytes(),
            "Binary",
            3,
        ),
        (M, garbage.clone(), "Binary", 1),
        // edge lists
        (E, s(""), "Empty", 0),
        (E, s("# just\n% comments\n\n"), "Empty", 0),
        (E, s("0 1\n1 x\n"), "NotNumber", 2),
        (E, s("source target\n0 1\n"), "NotNumber", 1),
        (E, s("0 1\n-1 2\n"), "VertexOutOfRange", 2),
        (E, s("-1 2\n0 1\n"), "VertexOutOfRange", 1),
        (E, s("0 1\n4294967295 2\n"), "VertexOutOfRange", 2),
        (
            E,
            s("0 1\n99999999999999999999999 2\n"),
            "VertexOutOfRange",
            2,
        ),
        (E, s("0 1\n1 2\n3"), "PartialLine", 3),
        (E, s("0 1 2\n"), "BadLine", 1),
        (E, s("5000000000 1\n0 1\n"), "TooManyVertices", 1),
        (E, s("0 1\n1 2.5\n"), "NotNumber", 2),
        (E, b"0 1\n\xc3\x28 1\n".to_vec(), "Binary", 2),
        (E, garbage, "Binary", 1),
    ]
}

#[test]
fn malformed_input_gives_typed_errors_with_lines() {
    for (i, (format, bytes, want, line)) in malformed_cases().into_iter().enumerate() {
        let name = format!("case{i}.{}", format.name());
        for given in [Some(format), None] {
            let got = read_bytes(&name, given, &bytes);
            if given.is_none() && GraphFormat::sniff(&bytes) != format {
                continue; // sniffing picks another format for some broken inputs
            }
            let err = match got {
                Ok(r) => panic!(
                    "{name} ({}): expected {want}, read {:?}",
                    show(&bytes),
                    r.graph
                ),
                Err(e) => e,
            };
            assert_eq!(variant(&err), want, "{name} ({}): {err}", show(&bytes));
            assert_eq!(err.line(), (line > 0).then_some(line), "{name}: {err}");
            assert_eq!(err.file(), name);
            let prefix = match line {
                0 => format!("{name}: "),
                l => format!("{name}:{l}: "),
            };
            assert!(err.to_string().starts_with(&prefix), "{err}");
            // the same bytes compressed fail the same way
            let gz = read_bytes(&name, given, &gzip(&bytes)).unwrap_err();
            assert_eq!(
                (variant(&gz), gz.line()),
                (want, err.line()),
                "{name}.gz: {gz}"
            );
        }
    }
}

fn show(bytes: &[u8]) -> String {
    let s = String::from_utf8_lossy(&bytes[..bytes.len().min(60)]).into_owned();
    s.escape_debug().to_string()
}

#[test]
fn error_messages_name_file_line_and_problem() {
    let mut text = String::from("c generated\n");
    for _ in 0..14 {
        text.push_str("c padding\n");
    }
    text.push_str("p edge 300 2\ne 1 2\ne 301 2\n");
    let err = read_bytes("graph.clq", None, text.as_bytes()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "graph.clq:18: vertex 301 out of range 1..=300"
    );
    match err {
        ReadError::VertexOutOfRange {
            line,
            vertex,
            lo,
            hi,
            ..
        } => {
            assert_eq!((line, vertex.as_str(), lo, hi), (18, "301", 1, 300));
        }
        other => panic!("{other}"),
    }
    let err = read_bytes("g.txt", None, b"0 1\n2 -7\n").unwrap_err();
    assert_eq!(
        err.to_string(),
        "g.txt:2: vertex -7 out of range 0..=4294967294"
    );
    let err = read_bytes("g.mtx", None, format!("{MTX}3 3 2\n1 2\n").as_bytes()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "g.mtx:4: file ends after 1 of the 2 entries declared in the size line"
    );
}

#[test]
fn missing_file_is_an_io_error_naming_the_path() {
    let dir = scratch("missing");
    let path = dir.join("nope.clq");
    let err = read_graph(&path, None).unwrap_err();
    assert!(
        matches!(&err, ReadError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound)
    );
    assert_eq!(err.file(), path.display().to_string());
    assert!(err.to_string().contains("nope.clq"));
    assert_eq!(err.line(), None);
    // a directory cannot be read either
    let err = read_graph(&dir, Some(GraphFormat::Dimacs)).unwrap_err();
    assert!(
        matches!(err, ReadError::Io { .. } | ReadError::Stream { .. }),
        "{err}"
    );
}

#[test]
fn truncated_or_corrupt_gzip_is_a_stream_error() {
    let g = random_graph(6, 400, 3000);
    let mut bytes = Vec::new();
    write_graph_to_writer(&mut bytes, &g, GraphFormat::EdgeList).unwrap();
    let gz = gzip(&bytes);
    let err = read_bytes("cut.txt.gz", None, &gz[..gz.len() / 2]).unwrap_err();
    assert!(matches!(err, ReadError::Stream { .. }), "{err}");
    assert!(err.line().unwrap() > 1 && err.to_string().starts_with("cut.txt.gz:"));
    let mut bad = gz.clone();
    let k = bad.len() - 6;
    bad[k] ^= 0xff; // the CRC-32 trailer
    let err = read_bytes("crc.txt.gz", None, &bad).unwrap_err();
    assert!(matches!(err, ReadError::Stream { .. }), "{err}");
}

#[test]
fn writers_fail_with_the_path() {
    let dir = scratch("write-fail");
    let path = dir.join("no/such/dir/g.clq");
    let err = write_graph(&path, &Graph::empty(1).unwrap(), GraphFormat::Dimacs).unwrap_err();
    assert_eq!(err.file, path.display().to_string());
    assert!(err.to_string().contains("g.clq"));
}

// ---------------------------------------------------------------------------------------
// Real data

#[test]
fn every_dimacs_benchmark_has_the_listed_size() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = data.join("dimacs");
    let table = std::fs::read_to_string(dir.join("OPTIMA.tsv")).expect("dimacs/OPTIMA.tsv");
    let expected: HashMap<String, (usize, usize)> = table
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            (
                f[0].to_owned(),
                (f[1].parse().unwrap(), f[2].parse().unwrap()),
            )
        })
        .collect();
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "clq") {
            continue;
        }
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let &(n, m) = expected
            .get(&stem)
            .unwrap_or_else(|| panic!("{stem} is not listed in OPTIMA.tsv"));
        let read = read_graph(&path, None).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(read.format, GraphFormat::Dimacs);
        assert_eq!((read.graph.n(), read.graph.m()), (n, m), "{stem}");
        assert!(read.warnings.is_empty(), "{:?}", read.warnings);
        seen += 1;
    }
    assert_eq!(
        seen,
        expected.len(),
        "OPTIMA.tsv lists files that are missing"
    );
}

#[test]
fn every_sparse_benchmark_has_the_listed_size() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = data.join("sparse");
    let readme = std::fs::read_to_string(dir.join("README.md")).expect("sparse/README.md");
    // table rows: | file | original | n | m | ω | source |
    let expected: HashMap<String, (usize, usize)> = readme
        .lines()
        .filter_map(|l| {
            let f: Vec<&str> = l.split('|').map(str::trim).collect();
            let name = f.get(1)?;
            if !name.ends_with(".txt") {
                return None;
            }
            Some((name.to_string(), (f[3].parse().ok()?, f[4].parse().ok()?)))
        })
        .collect();
    assert!(!expected.is_empty(), "no table rows in sparse/README.md");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "txt") {
            continue;
        }
        let name = path.file_name().unwrap().to_str().unwrap().to_owned();
        let &(n, m) = expected
            .get(&name)
            .unwrap_or_else(|| panic!("{name} is not in sparse/README.md"));
        let read = read_graph(&path, None).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(read.format, GraphFormat::EdgeList);
        assert_eq!((read.graph.n(), read.graph.m()), (n, m), "{name}");
        assert!(read.warnings.is_empty(), "{:?}", read.warnings);
        seen += 1;
    }
    assert_eq!(
        seen,
        expected.len(),
        "sparse/README.md lists files that are missing"
    );
}
