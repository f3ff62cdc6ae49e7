//! Clique size and median time of the heuristic solvers on the DIMACS graphs of CLIPPER+
//! Table I, and CLIPPER+ on a large sparse graph with a planted clique.
//!
//! ```text
//! cargo run -p accord-core --release --example heuristics_bench            # Table I graphs
//! cargo run -p accord-core --release --example heuristics_bench -- planted # n = 8000 graph
//! cargo run -p accord-core --release --example heuristics_bench -- cplus   # CLIPPER+ only
//! ```
//! `cplus` runs CLIPPER+ alone on the Table I graphs plus hamming8-4, in the calling thread,
//! and reports the median *CPU* time of the thread (`CLOCK_THREAD_CPUTIME_ID`), which
//! is stable on a loaded machine where wall-clock time is not, with the relaxation counters.
//! Data: `$ACCORD_DATA/dimacs` (default `../shared/data/dimacs` from the workspace root).

use accord_core::clique::clipperplus::{clipper_plus, ClipperPlusSettings};
use accord_core::clique::greedy::greedy_clique;
use accord_core::clique::{max_clique, Control, SettingValue, SolveOptions, Solver, SolverConfig};
use accord_core::cores::core_decomposition;
use accord_core::graph::Graph;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;
use std::time::Instant;

const TABLE_I: [(&str, usize); 9] = [
    ("C125.9", 34),
    ("C250.9", 42),
    ("brock200_2", 10),
    ("brock200_4", 16),
    ("gen200_p0.9_44", 39),
    ("gen200_p0.9_55", 55),
    ("keller4", 9),
    ("p_hat300-1", 8),
    ("p_hat300-2", 25),
];

fn read_clq(path: &PathBuf) -> Graph {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let mut n = 0;
    let mut edges = vec![];
    for line in text.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        match t.first() {
            Some(&"p") => n = t[2].parse().unwrap(),
            Some(&"e") => {
                let u: u32 = t[1].parse().unwrap();
                let v: u32 = t[2].parse().unwrap();
                edges.push((u - 1, v - 1));
            }
            _ => {}
        }
    }
    Graph::from_edges(n, edges).unwrap()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn peak_rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn run(g: &Graph, solver: Solver, reps: usize) -> (usize, f64, bool) {
    let cfg = SolverConfig::default_for(solver);
    let opts = SolveOptions {
        threads: Some(1),
        ..Default::default()
    };
    let mut times = vec![];
    let mut size = 0;
    let mut optimal = false;
    for _ in 0..reps {
        let t = Instant::now();
        let r = max_clique(g, &cfg, &opts).expect("solver failed");
        times.push(t.elapsed().as_secs_f64() * 1e3);
        size = r.size();
        optimal = r.optimal;
    }
    (size, median(times), optimal)
}

#[repr(C)]
struct Timespec {
    sec: i64,
    nsec: i64,
}

extern "C" {
    fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
}

/// CPU time of the calling thread in ms (`CLOCK_THREAD_CPUTIME_ID`, Linux x86-64/aarch64
/// layout; `/proc` counters only advance at scheduler ticks, too coarse for a 2 ms run).
fn thread_cpu_ms() -> f64 {
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec { sec: 0, nsec: 0 };
    // SAFETY: `ts` is a valid, writable timespec; the libc symbol is linked by std.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return f64::NAN;
    }
    ts.sec as f64 * 1e3 + ts.nsec as f64 / 1e6
}

fn cplus(dir: &std::path::Path) {
    let reps: usize = std::env::var("REPS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(21);
    println!("| graph | target | size | optimal | CPU median ms | of which cores+greedy | wall median ms | runs | inner | evals | products | outer |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut graphs: Vec<(&str, usize)> = TABLE_I.to_vec();
    graphs.push(("hamming8-4", 16));
    // TOL_U / TOL_F override the inner-loop tolerances (ablation of the reference defaults)
    let mut settings = ClipperPlusSettings::default();
    let env_f64 = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    if let Some(t) = env_f64("TOL_U") {
        settings.relax.tol_u = t;
    }
    if let Some(t) = env_f64("TOL_F") {
        settings.relax.tol_f = t;
    }
    for (name, target) in graphs {
        let g = read_clq(&dir.join(format!("{name}.clq")));
        let mut cpu = vec![];
        let mut wall = vec![];
        let mut last = None;
        for _ in 0..reps {
            let (c0, t) = (thread_cpu_ms(), Instant::now());
            let r = clipper_plus(&g, &settings, &Control::unlimited());
            wall.push(t.elapsed().as_secs_f64() * 1e3);
            cpu.push(thread_cpu_ms() - c0);
            last = Some(r);
        }
        let mut greedy = vec![];
        for _ in 0..reps {
            let c0 = thread_cpu_ms();
            let cores = core_decomposition(&g);
            std::hint::black_box(greedy_clique(&g, &cores, &Control::unlimited()));
            greedy.push(thread_cpu_ms() - c0);
        }
        let (c, optimal, _, st) = last.unwrap();
        println!(
            "| {name} | {target} | {}{} | {optimal} | {:.2} | {:.2} | {:.2} | {} | {} | {} | {} | {} |",
            c.len(),
            if c.len() < target { " (BELOW)" } else { "" },
            median(cpu),
            median(greedy),
            median(wall),
            st.relax.len(),
            st.relax.iter().map(|r| r.inner_iterations).sum::<u64>(),
            st.relax.iter().map(|r| r.evaluations).sum::<u64>(),
            st.relax.iter().map(|r| r.products).sum::<u64>(),
            st.relax.iter().map(|r| r.outer_iterations).sum::<u64>(),
        );
    }
}

fn planted() {
    let (n, p, k) = (8000usize, 0.02f64, 30usize);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut edges = vec![];
    for u in 0..n as u32 {
        for v in u + 1..n as u32 {
            if rng.gen_bool(p) {
                edges.push((u, v));
            }
        }
    }
    let mut ids: Vec<u32> = (0..n as u32).collect();
    for i in 0..k {
        let j = rng.gen_range(i..n);
        ids.swap(i, j);
    }
    let planted = &ids[..k];
    for (i, &a) in planted.iter().enumerate() {
        for &b in &planted[i + 1..] {
            edges.push((a, b));
        }
    }
    let g = Graph::from_edges(n, edges).unwrap();
    let before = peak_rss_mb();
    let cfg = SolverConfig::default_for(Solver::ClipperPlus);
    let mut times = vec![];
    let mut cpu = vec![];
    let mut last = None;
    for _ in 0..5 {
        let (c0, t) = (thread_cpu_ms(), Instant::now());
        let r = max_clique(&g, &cfg, &SolveOptions::default()).unwrap();
        times.push(t.elapsed().as_secs_f64());
        cpu.push((thread_cpu_ms() - c0) / 1e3);
        last = Some(r);
    }
    let r = last.unwrap();
    let (_, _, _, st) = clipper_plus(&g, &ClipperPlusSettings::default(), &Control::unlimited());
    for (i, rs) in st.relax.iter().enumerate() {
        println!(
            "relaxation {i} on n = {}: outer {}, inner {}, evaluations {}, products {}, support {}",
            st.pruned_n,
            rs.outer_iterations,
            rs.inner_iterations,
            rs.evaluations,
            rs.products,
            rs.support_size
        );
    }
    let mut pl = planted.to_vec();
    pl.sort_unstable();
    println!(
        "planted n={n} m={} p={p} k={k}: clipperplus size {} (planted found: {}), optimal {}, ub {}, median {:.3} s (CPU {:.3} s), relax iterations {}, peak RSS {:.1} MB (before solving {:.1} MB, graph {:.1} MB)",
        g.m(),
        r.size(),
        pl.iter().all(|v| r.vertices.binary_search(v).is_ok()),
        r.optimal,
        r.upper_bound,
        median(times),
        median(cpu),
        r.stats.nodes,
        peak_rss_mb(),
        before,
        g.memory_bytes() as f64 / 1048576.0,
    );
}

fn main() {
    if std::env::args().any(|a| a == "planted") {
        planted();
        return;
    }
    let stats_mode = std::env::args().any(|a| a == "stats");
    let dir = std::env::var_os("ACCORD_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"))
        .join("dimacs");
    if std::env::args().any(|a| a == "cplus") {
        cplus(&dir);
        return;
    }
    let solvers = [
        Solver::Greedy,
        Solver::Relax,
        Solver::ClipperPlus,
        Solver::Pelillo,
        Solver::Ding,
        Solver::BelachewGillis,
        Solver::Clipper,
    ];
    print!("| graph | paper C+ |");
    for s in &solvers {
        print!(" {s} |");
    }
    println!();
    println!("|---|---|{}", "---|".repeat(solvers.len()));
    for (name, paper) in TABLE_I {
        let g = read_clq(&dir.join(format!("{name}.clq")));
        if stats_mode {
            // ablation: CLIPPER+ restarts and inner-loop tolerances
            for (restarts, tol_u, tol_f) in [
                (0, 1e-8, 1e-9),
                (2, 1e-8, 1e-9),
                (0, 1e-6, 1e-7),
                (2, 1e-6, 1e-7),
            ] {
                let mut cfg = SolverConfig::default_for(Solver::ClipperPlus);
                let st = cfg.settings_mut();
                st.set("restarts", SettingValue::Int(restarts)).unwrap();
                st.set("tol_u", SettingValue::Float(tol_u)).unwrap();
                st.set("tol_f", SettingValue::Float(tol_f)).unwrap();
                let mut times = vec![];
                let mut size = 0;
                for _ in 0..11 {
                    let t = Instant::now();
                    size = max_clique(&g, &cfg, &SolveOptions::default())
                        .unwrap()
                        .size();
                    times.push(t.elapsed().as_secs_f64() * 1e3);
                }
                println!("{name} restarts {restarts} tol_u {tol_u:e} tol_f {tol_f:e}: {size} in {:.2} ms", median(times));
            }
            continue;
        }
        print!("| {name} | {paper} |");
        for &s in &solvers {
            let reps = if matches!(s, Solver::Greedy | Solver::ClipperPlus | Solver::Relax) {
                21
            } else {
                5
            };
            let (size, ms, opt) = run(&g, s, reps);
            print!(" {size}{} / {ms:.2} ms |", if opt { "*" } else { "" });
        }
        println!();
    }
}
