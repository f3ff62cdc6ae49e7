//! Measures how fast graph files are read.
//!
//! Generates a random graph with `N` vertices and `M` edge draws (self-loops and repeats
//! merged, so the final edge count is slightly below `M`), writes it to a temporary file and
//! times `read_graph` on it.
//!
//! ```text
//! cargo run --release -p accord-core --example read_bench -- [N] [M] [FORMAT] [--gz]
//! ```
//! `N` defaults to 1 000 000, `M` to 10 000 000, `FORMAT` (dimacs, mtx, edgelist) to edgelist.

use accord_core::graph::{read_graph, write_graph, Graph, GraphFormat};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let gz = args.iter().any(|a| a == "--gz");
    let positional: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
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

    let t = Instant::now();
    let read = read_graph(&path, None);
    let seconds = t.elapsed().as_secs_f64();
    let _ = std::fs::remove_file(&path);
    let read = read.unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(read.graph, graph, "the graph read back differs");
    println!(
        "read {} (n = {}, m = {}) in {seconds:.2} s",
        read.format,
        read.graph.n(),
        read.graph.m()
    );
}
