//! Times the consistency-graph builder.
//!
//! 1. The 3DMatch correspondences shipped with MAC (`corr_data.txt`, N = 5,678) at
//!    τ = 0.025, 0.05, 0.1 (ε = 2τ), on 1 and 2 threads: m and the median of 7 runs;
//! 2. a synthetic set of `N` associations (default 30,000; 5 % inliers under a random rigid
//!    motion in a 4 m cube, outliers uniform), ε = 0.1: time, m and the peak resident memory.
//!
//! ```text
//! cargo run --release -p accord-core --example consistency_bench -- [N] [--weighted]
//! ```
//! The data folder is `$ACCORD_DATA` (default `../shared/data` from the repository root).

use accord_core::consistency::{build_graph, BuildSettings, DistanceSettings, PairwiseDistance};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

fn peak_rss_mib() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|kb| kb.parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time(inv: &PairwiseDistance, threads: usize, weighted: bool, reps: usize) -> (usize, f64, f64) {
    let settings = BuildSettings {
        threads: Some(threads),
        weighted,
        ..Default::default()
    };
    let (mut pairs, mut total, mut m) = (vec![], vec![], 0);
    for _ in 0..reps {
        let cg = build_graph(inv, &settings).expect("valid input");
        m = cg.graph.m();
        pairs.push(cg.seconds_pairs);
        total.push(cg.seconds_pairs + cg.seconds_graph);
    }
    (m, median(pairs) * 1e3, median(total) * 1e3)
}

fn settings(eps: f64, weighted: bool) -> DistanceSettings {
    if weighted {
        DistanceSettings::gaussian(eps, eps / 2.0)
    } else {
        DistanceSettings::binary(eps)
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let weighted = args.iter().any(|a| a == "--weighted");
    let n_big: usize = args
        .iter()
        .find(|a| !a.starts_with("--"))
        .map_or(30_000, |s| s.parse().expect("N must be a count"));
    let data = std::env::var_os("ACCORD_DATA").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"),
        PathBuf::from,
    );
    let path = data.join("registration/3dmatch_mac_correspondences/corr_data.txt");
    println!("weighted = {weighted}");
    match std::fs::read_to_string(&path) {
        Err(e) => println!("skipping 3DMatch ({}: {e})", path.display()),
        Ok(text) => {
            let (mut src, mut dst) = (vec![], vec![]);
            for line in text.lines().filter(|l| !l.trim().is_empty()) {
                let v: Vec<f64> = line
                    .split_whitespace()
                    .map(|t| t.parse().expect("a number"))
                    .collect();
                src.push([v[0], v[1], v[2]]);
                dst.push([v[3], v[4], v[5]]);
            }
            println!("3DMatch corr_data.txt, N = {}", src.len());
            println!("| tau | eps | m | threads | sweep ms | sweep + CSR ms |");
            println!("|---|---|---|---|---|---|");
            for tau in [0.025, 0.05, 0.1] {
                let inv = PairwiseDistance::new(&src, &dst, &settings(2.0 * tau, weighted))
                    .expect("valid input");
                for threads in [1, 2] {
                    let (m, sweep, total) = time(&inv, threads, weighted, 7);
                    println!(
                        "| {tau} | {} | {m} | {threads} | {sweep:.1} | {total:.1} |",
                        2.0 * tau
                    );
                }
            }
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (angle, axis) = (0.7f64, [0.0, 0.6, 0.8]);
    let (c, s) = (angle.cos(), angle.sin());
    let rot = |p: [f64; 3]| {
        // Rodrigues' formula
        let k = axis;
        let kxp = [
            k[1] * p[2] - k[2] * p[1],
            k[2] * p[0] - k[0] * p[2],
            k[0] * p[1] - k[1] * p[0],
        ];
        let kp = k[0] * p[0] + k[1] * p[1] + k[2] * p[2];
        [0, 1, 2].map(|a| p[a] * c + kxp[a] * s + k[a] * kp * (1.0 - c) + 0.5)
    };
    let (mut src, mut dst) = (vec![], vec![]);
    for i in 0..n_big {
        let p: [f64; 3] = [0, 1, 2].map(|_| rng.gen_range(0.0..4.0));
        let q = if i % 20 == 0 {
            let q = rot(p);
            q.map(|x| x + rng.gen_range(-0.02..0.02))
        } else {
            [0, 1, 2].map(|_| rng.gen_range(0.0..4.0))
        };
        src.push(p);
        dst.push(q);
    }
    let before = peak_rss_mib();
    let inv = PairwiseDistance::new(&src, &dst, &settings(0.1, weighted)).expect("valid input");
    let (m, sweep, total) = time(&inv, 2, weighted, 1);
    println!(
        "synthetic N = {n_big}, eps = 0.1, 2 threads: m = {m} (density {:.4}), sweep {sweep:.0} ms, \
         sweep + CSR {total:.0} ms, peak RSS {:.0} MiB (before building: {before:.0} MiB)",
        2.0 * m as f64 / (n_big as f64 * (n_big as f64 - 1.0)),
        peak_rss_mib()
    );
}
