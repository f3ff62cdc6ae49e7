//! Development timing tool:
//! `cargo run --release --example solve -- GRAPH SOLVER [RUNS] [THREADS] [KEY=VALUE ...]`.
//!
//! GRAPH is a DIMACS `.clq` file, a 0-based edge list, `corr:TAU:FILE` for the consistency
//! graph of a correspondence file (`xs ys zs xt yt zt` rows; edge iff the pairwise distances
//! differ by at most 2 TAU), or `random:N:M` for N vertices and M uniform edge draws (the
//! generator of `read_bench`, seed 42; e.g. `random:1000000:10000000` for the time-limit
//! check of issue 12). Prints n, m, the clique size, optimality and the median time.
//! `time_limit=SECONDS` among the settings replaces the default limit of 60 s.
use accord_core::clique::{max_clique, SettingValue, SolveOptions, Solver, SolverConfig};
use accord_core::consistency::{build_graph, BuildSettings, DistanceSettings, PairwiseDistance};
use accord_core::graph::Graph;
use std::time::Instant;

fn load(spec: &str) -> Graph {
    if let Some(rest) = spec.strip_prefix("random:") {
        use rand::{Rng, SeedableRng};
        let (n, m) = rest.split_once(':').expect("random:N:M");
        let (n, m): (usize, usize) = (n.parse().unwrap(), m.parse().unwrap());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
        let edges: Vec<(u32, u32)> = (0..m)
            .map(|_| (rng.gen_range(0..n as u32), rng.gen_range(0..n as u32)))
            .collect();
        return Graph::from_edges(n, edges).unwrap();
    }
    if let Some(rest) = spec.strip_prefix("corr:") {
        let (tau, path) = rest.split_once(':').expect("corr:TAU:FILE");
        let tau: f64 = tau.parse().unwrap();
        let text = std::fs::read_to_string(path).unwrap();
        let (src, dst): (Vec<[f64; 3]>, Vec<[f64; 3]>) = text
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
                ([v[0], v[1], v[2]], [v[3], v[4], v[5]])
            })
            .unzip();
        // The library's builder: edge iff the pairwise distances differ by at most 2 TAU.
        let inv = PairwiseDistance::new(&src, &dst, &DistanceSettings::binary(2.0 * tau)).unwrap();
        return build_graph(&inv, &BuildSettings::default()).unwrap().graph;
    }
    let text = std::fs::read_to_string(spec).unwrap();
    let mut n = 0usize;
    let mut edges = vec![];
    let dimacs = spec.ends_with(".clq");
    let mut header_seen = false;
    for line in text.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        if t.is_empty() || t[0] == "c" || t[0].starts_with('#') || t[0].starts_with('%') {
            continue;
        }
        if dimacs {
            if t[0] == "p" {
                n = t[2].parse().unwrap();
            } else if t[0] == "e" {
                let u: u32 = t[1].parse().unwrap();
                let v: u32 = t[2].parse().unwrap();
                edges.push((u - 1, v - 1));
            }
        } else if !header_seen {
            header_seen = true;
            n = t[0].parse().unwrap();
        } else {
            edges.push((t[0].parse().unwrap(), t[1].parse().unwrap()));
        }
    }
    Graph::from_edges(n, edges).unwrap()
}

/// CPU seconds (user + system) of this process, all threads including finished ones
/// (`CLOCK_PROCESS_CPUTIME_ID`; nanosecond resolution, unlike the 10 ms ticks of /proc).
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

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let g = load(&args[1]);
    let solver: Solver = args[2].parse().unwrap();
    let runs: usize = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(3);
    let threads: Option<usize> = args.get(4).map(|s| s.parse().unwrap());
    let mut opts = SolveOptions {
        time_limit: Some(std::time::Duration::from_secs(60)),
        threads,
    };
    let mut config = SolverConfig::default_for(solver);
    for kv in args.iter().skip(5) {
        let (k, v) = kv.split_once('=').expect("KEY=VALUE");
        if k == "time_limit" {
            opts.time_limit = Some(std::time::Duration::from_secs_f64(v.parse().unwrap()));
            continue;
        }
        let value = match v {
            "true" => SettingValue::Bool(true),
            "false" => SettingValue::Bool(false),
            _ => v
                .parse::<i64>()
                .map(SettingValue::Int)
                .unwrap_or_else(|_| SettingValue::Float(v.parse().unwrap())),
        };
        config.settings_mut().set(k, value).unwrap();
    }
    let mut times = vec![];
    let mut cpu = vec![];
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let c = cpu_seconds();
        let r = match max_clique(&g, &config, &opts) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("solve: {e}");
                std::process::exit(2);
            }
        };
        times.push(t.elapsed().as_secs_f64());
        cpu.push(cpu_seconds() - c);
        last = Some(r);
    }
    times.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    let r = last.unwrap();
    println!(
        "{} n={} m={} solver={} size={} optimal={} ub={} nodes={} timed_out={} median={:.4}s cpu={:.4}s",
        args[1],
        g.n(),
        g.m(),
        solver,
        r.size(),
        r.optimal,
        r.upper_bound,
        r.stats.nodes,
        r.stats.timed_out,
        times[times.len() / 2],
        cpu[cpu.len() / 2]
    );
}
