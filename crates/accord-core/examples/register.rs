//! The registration pipeline from Rust: two point-cloud files to `T_target_source`.
//!
//! ```text
//! cargo run --release -p accord-core --example register -- SOURCE TARGET VOXEL [GROUND_TRUTH]
//! ```
//! SOURCE and TARGET are point clouds in any format `accord_core::pointcloud` reads (PLY, PCD,
//! XYZ, NPY, KITTI bin); VOXEL is the down-sampling voxel size in the clouds' units (the
//! normal radius is 2 VOXEL, the FPFH radius 5 VOXEL, the noise bound VOXEL). GROUND_TRUTH,
//! optional, is a text file holding the true 4x4 `T_target_source` (16 numbers); then the
//! rotation and translation errors are printed too. For the Stanford bunny scans of the
//! shared data: `... -- $ACCORD_DATA/registration/stanford_bunny_scans/bun045.ply
//! $ACCORD_DATA/registration/stanford_bunny_scans/bun000.ply 0.003`.
use accord_core::geometry::{rotation_error_deg, translation_error, Rigid};
use accord_core::monitor::Monitor;
use accord_core::pointcloud::{read_point_cloud, ReadOptions};
use accord_core::registration::{register, RegisterSettings};
use std::path::Path;
use std::process::ExitCode;

fn run(args: &[String]) -> Result<(), String> {
    let [source, target, voxel, rest @ ..] = args else {
        return Err("usage: register SOURCE TARGET VOXEL [GROUND_TRUTH]".into());
    };
    let voxel: f64 = voxel.parse().map_err(|e| format!("VOXEL {voxel:?}: {e}"))?;
    let read = |path: &str| {
        read_point_cloud(Path::new(path), &ReadOptions::default())
            .map(|r| r.cloud.points)
            .map_err(|e| e.to_string())
    };
    let (p, q) = (read(source)?, read(target)?);
    let r = register(&p, &q, &RegisterSettings::new(voxel), &Monitor::new())
        .map_err(|e| e.to_string())?;
    let s = &r.solved;
    println!(
        "{} + {} points after the voxel grid, {} candidates, {} edges",
        r.source_points.len(),
        r.target_points.len(),
        r.correspondences.len(),
        s.graph_edges
    );
    println!(
        "clique {} ({}), {} inliers, refit {} rounds ({})",
        s.clique.vertices.len(),
        if s.clique.optimal {
            "optimal"
        } else {
            "not proven"
        },
        s.inliers.len(),
        s.refit_rounds,
        if s.refit_converged {
            "fixed point"
        } else {
            "no fixed point"
        }
    );
    let t = &r.seconds;
    println!(
        "seconds: downsample {:.3}, normals {:.3}, features {:.3}, matching {:.3}, graph {:.3}, \
         clique {:.3}, estimate {:.3}",
        t.downsample, t.normals, t.features, t.matching, t.graph, t.clique, t.estimate
    );
    println!("T_target_source:");
    for row in r.transform.to_matrix() {
        println!(
            "  {:12.6} {:12.6} {:12.6} {:12.6}",
            row[0], row[1], row[2], row[3]
        );
    }
    if let Some(gt) = rest.first() {
        let text = std::fs::read_to_string(gt).map_err(|e| format!("{gt}: {e}"))?;
        let v: Vec<f64> = text
            .split_whitespace()
            .map(|x| x.parse().map_err(|e| format!("{gt}: {x:?}: {e}")))
            .collect::<Result<_, _>>()?;
        if v.len() != 16 {
            return Err(format!("{gt}: expected 16 numbers, got {}", v.len()));
        }
        let m: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| v[4 * i + j]));
        let truth = Rigid::from_matrix(&m).map_err(|e| format!("{gt}: {e}"))?;
        println!(
            "rotation error {:.3} deg, translation error {:.4}",
            rotation_error_deg(&r.transform, &truth),
            translation_error(&r.transform, &truth)
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("register: {e}");
            ExitCode::from(2)
        }
    }
}
