//! Measures how fast graph files are read (`read_graph`, CSR construction included).
//!
//! Two modes:
//!
//! ```text
//! cargo run --release -p accord-core --example read_bench -- [N] [M] [FORMAT] [--gz] [OPTIONS]
//! cargo run --release -p accord-core --example read_bench -- --file PATH [--file PATH ...] [OPTIONS]
//! ```
//! The first generates a random graph with `N` vertices and `M` edge draws (self-loops and
//! repeats merged, so the final edge count is slightly below `M`), writes it to a temporary
//! file in `FORMAT` (dimacs, mtx, edgelist; default edgelist), optionally gzip-compressed, and
//! reads it back (checking that the same graph comes back). `N` defaults to 1 000 000, `M`
//! to 10 000 000. The second reads the given files.
//!
//! Options: `--runs R` (default 5) reads each file R times and reports medians;
//! `--threads T` runs the reads inside a rayon pool of T threads (default: rayon's global
//! pool, one thread per core).
//!
//! For each file it prints the median wall time, the median CPU time of the process (user +
//! system, all threads, from `CLOCK_PROCESS_CPUTIME_ID`), and the throughput in MB of
//! uncompressed text per CPU second ("per core") and per wall second.

use accord_core::graph::{read_graph, write_graph, Graph, GraphFormat};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// CPU seconds (user + system) of this process, all threads including finished ones
/// (nanosecond resolution, unlike the 10 ms ticks of /proc).
fn cpu_seconds() -> f64 {
    #[repr(C)]
    struct Timespec {
        sec: i64,
        nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
    }
    const CLOCK_PROCESS_CPUTIME_ID: i32 = 2;
    let mut t = Timespec { sec: 0, nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    let rc = unsafe { clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &mut t) };
    if rc != 0 {
        return f64::NAN;
    }
    t.sec as f64 + t.nsec as f64 * 1e-9
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Bytes of text in the file (decompressed if it is gzip).
fn text_bytes(path: &Path) -> u64 {
    use std::io::Read;
    let raw = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    if raw.starts_with(&[0x1f, 0x8b]) {
        let mut d = flate2::read::MultiGzDecoder::new(&raw[..]);
        let mut sink = [0u8; 1 << 16];
        let mut total = 0u64;
        loop {
            match d.read(&mut sink) {
                Ok(0) => break total,
                Ok(k) => total += k as u64,
                Err(e) => panic!("{}: {e}", path.display()),
            }
        }
    } else {
        raw.len() as u64
    }
}

/// Reads `path` `runs` times; prints and returns the medians (wall, CPU) and the last graph.
fn bench(path: &Path, runs: usize, pool: Option<&rayon::ThreadPool>) -> Graph {
    let bytes = text_bytes(path);
    let mut walls = Vec::new();
    let mut cpus = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let (c, t) = (cpu_seconds(), Instant::now());
        let read = match pool {
            Some(p) => p.install(|| read_graph(path, None)),
            None => read_graph(path, None),
        };
        let (wall, cpu) = (t.elapsed().as_secs_f64(), cpu_seconds() - c);
        let read = read.unwrap_or_else(|e| panic!("{e}"));
        walls.push(wall);
        cpus.push(cpu);
        // Dropping a graph is part of no read; keep it out of the next run's clock.
        last = Some(read);
    }
    let read = last.expect("runs >= 1");
    let (wall, cpu) = (median(walls), median(cpus));
    let mb = bytes as f64 / 1e6;
    println!(
        "{}: {} n = {} m = {}, {mb:.1} MB text: wall {wall:.4} s, cpu {cpu:.4} s \
         (median of {runs}); {:.0} MB/s per core, {:.0} MB/s wall",
        path.display(),
        read.format,
        read.graph.n(),
        read.graph.m(),
        mb / cpu,
        mb / wall,
    );
    read.graph
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut gz = false;
    let mut runs = 5usize;
    let mut threads: Option<usize> = None;
    let mut files: Vec<PathBuf> = Vec::new();
    let mut positional: Vec<String> = Vec::new();
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| it.next().unwrap_or_else(|| panic!("{name} needs a value"));
        match a.as_str() {
            "--gz" => gz = true,
            "--runs" => runs = value("--runs").parse().expect("--runs R"),
            "--threads" => threads = Some(value("--threads").parse().expect("--threads T")),
            "--file" => files.push(PathBuf::from(value("--file"))),
            _ if a.starts_with("--") => panic!("unknown option {a}"),
            _ => positional.push(a),
        }
    }
    assert!(runs >= 1, "--runs must be at least 1");
    let pool = threads.map(|t| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .expect("thread pool")
    });

    if !files.is_empty() {
        for f in &files {
            bench(f, runs, pool.as_ref());
        }
        return;
    }

    let number = |i: usize, default: usize| {
        positional.get(i).map_or(default, |s| {
            s.replace('_', "")
                .parse()
                .unwrap_or_else(|_| panic!("argument {s:?} is not a count"))
        })
    };
    let n = number(0, 1_000_000);
    let draws = number(1, 10_000_000);
    let format: GraphFormat = positional
        .get(2)
        .map_or(Ok(GraphFormat::EdgeList), |s| s.parse())
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(n >= 2, "need at least 2 vertices");

    let t = Instant::now();
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let edges: Vec<(u32, u32)> = (0..draws)
        .map(|_| (rng.gen_range(0..n as u32), rng.gen_range(0..n as u32)))
        .collect();
    let graph = Graph::from_edges(n, edges.iter().copied()).expect("ids are in range");
    drop(edges);
    println!(
        "generated n = {}, m = {} in {:.2} s",
        graph.n(),
        graph.m(),
        t.elapsed().as_secs_f64()
    );

    let ext = match format {
        GraphFormat::Dimacs => "clq",
        GraphFormat::MatrixMarket => "mtx",
        GraphFormat::EdgeList => "txt",
    };
    let path = std::env::temp_dir().join(format!(
        "accord-read-bench-{}.{ext}{}",
        std::process::id(),
        if gz { ".gz" } else { "" }
    ));
    let t = Instant::now();
    write_graph(&path, &graph, format).unwrap_or_else(|e| panic!("{e}"));
    let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    println!(
        "wrote {} ({:.1} MB) in {:.2} s",
        path.display(),
        bytes as f64 / 1e6,
        t.elapsed().as_secs_f64()
    );
    let read = bench(&path, runs, pool.as_ref());
    let _ = std::fs::remove_file(&path);
    assert_eq!(read, graph, "the graph read back differs");
}
