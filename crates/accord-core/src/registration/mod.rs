//! The registration pipeline: putative correspondences (or two clouds) to a rigid transform.
//!
//! [`solve_correspondences`] is the robust core of every registration: the pairwise-distance
//! consistency graph of the associations (an edge joins two associations whose distances
//! differ by at most 2β), its maximum clique, the closed-form transform of the clique,
//! optionally GNC-TLS on all associations started from it, then the consensus refit
//! ([`consensus_refit`]). [`register`] puts the front end before it: voxel down-sampling,
//! normals oriented towards a viewpoint, FPFH, mutual descriptor matching, and optionally
//! point-to-plane ICP after it. The Python `accord.register_correspondences` and
//! `accord.register` run these functions; what they add (the accept/reject test, progress
//! lines, file reading) is Python's.
//!
//! # Example
//! ```
//! use accord_core::geometry::Rigid;
//! use accord_core::monitor::Monitor;
//! use accord_core::registration::{solve_correspondences, SolveSettings};
//! let truth = Rigid::from_axis_angle([0.0, 0.0, 1.0], 0.3, [0.5, 0.0, 0.0]);
//! let src: Vec<[f64; 3]> = (0..40)
//!     .map(|i| [(i % 7) as f64, (i % 5) as f64 * 0.7, (i % 3) as f64 * 1.3 + i as f64 * 0.01])
//!     .collect();
//! let mut dst = truth.apply_all(&src);
//! for (k, d) in dst.iter_mut().enumerate().step_by(4) {
//!     *d = [10.0 + k as f64, -3.0 * k as f64, 0.5]; // a quarter are outliers
//! }
//! let r = solve_correspondences(&src, &dst, None, &SolveSettings::new(1e-6), &Monitor::new())
//!     .unwrap();
//! assert_eq!(r.inliers.len(), 30);
//! assert!((r.transform.rotation - truth.rotation).abs().max() < 1e-9);
//! ```

use crate::clique::{
    max_clique_monitored, Clique, CliqueError, SolveOptions, Solver, SolverConfig,
};
use crate::consistency::{
    build_graph_monitored, BuildSettings, ConsistencyError, DistanceSettings, Distinct, Invariant,
    PairwiseDistance,
};
use crate::features::{
    estimate_normals_monitored, fpfh_monitored, match_descriptors_monitored, FeatureError,
    FpfhSettings, MatchSettings, Neighborhood, NormalSettings, Orientation, FPFH_BINS,
};
use crate::geometry::{
    estimate_rigid, refine_gnc_monitored, refine_icp_monitored, GeometryError, GncSettings,
    IcpResult, IcpSettings, Rigid,
};
use crate::monitor::Monitor;
use crate::pointcloud::{voxel_downsample, PointCloud, PointCloudError};
use std::time::{Duration, Instant};
use thiserror::Error;

/// Why a registration has no answer.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum RegistrationError {
    /// The largest consistent set has fewer than 3 associations.
    #[error(
        "the largest consistent set has {size} association(s); at least 3 are needed for a \
         rigid transform (too few or too noisy correspondences, or a noise bound that is too \
         small)"
    )]
    TooFewConsistent {
        /// Associations in the maximum clique.
        size: usize,
    },
    /// Fewer than 3 points of a cloud have a normal at this voxel size.
    #[error("{cloud}: {points} points have a normal at voxel {voxel} (radius {radius}); the cloud is too sparse for this voxel size")]
    TooSparse {
        /// `"source"` or `"target"`.
        cloud: &'static str,
        /// Points with a normal.
        points: usize,
        /// The voxel size.
        voxel: f64,
        /// The normal radius (2 × voxel).
        radius: f64,
    },
    /// Fewer than 3 candidate associations to start from.
    #[error("only {found} candidate associations (need 3): try a larger k, mutual=false, or another voxel size")]
    TooFewCandidates {
        /// Candidates found.
        found: usize,
    },
    /// The consistent set does not determine a rotation (collinear points).
    #[error("the consistent set does not determine a rotation: {0}")]
    Degenerate(GeometryError),
    /// A setting or input is invalid.
    #[error("{0}")]
    InvalidInput(String),
    /// The consistency graph failed (bad input, or its time limit expired).
    #[error(transparent)]
    Consistency(#[from] ConsistencyError),
    /// The clique search failed (bad solver settings, threads).
    #[error(transparent)]
    Clique(#[from] CliqueError),
    /// A geometric stage failed (bad input, GNC/ICP settings, threads).
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// Normals, features or matching failed.
    #[error(transparent)]
    Features(#[from] FeatureError),
    /// Down-sampling failed (a bad voxel size).
    #[error(transparent)]
    PointCloud(#[from] PointCloudError),
    /// Stopped through the [`Monitor`] (e.g. on Ctrl-C).
    #[error("stopped before the end")]
    Stopped,
}

/// Settings of [`solve_correspondences`].
#[derive(Clone, Debug, PartialEq)]
pub struct SolveSettings {
    /// β: an inlier's residual `|R p + t - q|` is at most β (the graph's threshold is 2β).
    pub noise_bound: f64,
    /// Pairs closer than this in either cloud are not edges.
    pub min_distance: f64,
    /// The clique solver and its settings.
    pub solver: SolverConfig,
    /// Wall-clock limit of the graph and the clique search together: the graph must be
    /// complete within it (else [`ConsistencyError::TimeLimit`]); the clique search gets
    /// the rest (at least 1 ms) and returns its best clique when it runs out.
    pub time_limit: Option<Duration>,
    /// GNC-TLS on all associations, started from the clique's transform, before the refit.
    pub refine: bool,
    /// Rounds of the consensus refit at most.
    pub max_refit_rounds: usize,
    /// Worker threads (`None`: all cores). The answer does not depend on it.
    pub threads: Option<usize>,
}

impl SolveSettings {
    /// The defaults of `accord.register_correspondences` for noise bound β: no minimum
    /// distance, the exact solver, a 10 s limit, GNC on, 30 refit rounds, all cores.
    pub fn new(noise_bound: f64) -> SolveSettings {
        SolveSettings {
            noise_bound,
            min_distance: 0.0,
            solver: SolverConfig::default_for(Solver::Exact),
            time_limit: Some(Duration::from_secs(10)),
            refine: true,
            max_refit_rounds: 30,
            threads: None,
        }
    }
}

/// The consensus refit's outcome (see [`consensus_refit`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Refit {
    /// The refitted transform.
    pub transform: Rigid,
    /// The associations within the bound of it, increasing.
    pub inliers: Vec<u32>,
    /// Rounds run.
    pub rounds: usize,
    /// Whether a round selected the set it was fitted on (a fixed point).
    pub converged: bool,
}

/// Wall-clock seconds of each stage of a registration (0 for a stage that did not run).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StageSeconds {
    /// Voxel down-sampling of both clouds.
    pub downsample: f64,
    /// Normals of both clouds.
    pub normals: f64,
    /// FPFH of both clouds.
    pub features: f64,
    /// Descriptor matching.
    pub matching: f64,
    /// The consistency graph.
    pub graph: f64,
    /// The clique search.
    pub clique: f64,
    /// The transform: closed form, GNC and the consensus refit.
    pub estimate: f64,
    /// ICP.
    pub icp: f64,
}

/// The answer of [`solve_correspondences`].
#[derive(Clone, Debug)]
pub struct Solved {
    /// `T_target_source` after the refit.
    pub transform: Rigid,
    /// Associations within β of it (indices into the association lists), increasing.
    pub inliers: Vec<u32>,
    /// Refit rounds run.
    pub refit_rounds: usize,
    /// Whether the refit reached a fixed point.
    pub refit_converged: bool,
    /// The maximum clique (or the best found within the time limit: `optimal` says).
    pub clique: Clique,
    /// Edges of the consistency graph.
    pub graph_edges: usize,
    /// Seconds of the graph, clique and estimate stages.
    pub seconds: StageSeconds,
}

/// Refits on the associations within `bound` of `t` until that set is stable.
///
/// Each round selects the inliers of the current transform and refits on them (closed form);
/// the refit has converged when a round selects the set it was fitted on. A sequence that
/// returns to an earlier set (a cycle) or runs out of rounds has not: then the largest set
/// met (the first of equal size) and its fit are returned, with `converged = false`.
///
/// # Complexity
/// O(n) per round, at most `max_rounds` rounds, and O(rounds × inliers) memory.
pub fn consensus_refit(
    src: &[[f64; 3]],
    dst: &[[f64; 3]],
    t: &Rigid,
    bound: f64,
    max_rounds: usize,
) -> Refit {
    let within = |t: &Rigid| -> Vec<u32> {
        (0..src.len())
            .filter(|&i| {
                let p = t.apply(src[i]);
                let d = [p[0] - dst[i][0], p[1] - dst[i][1], p[2] - dst[i][2]];
                (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() <= bound
            })
            .map(|i| i as u32)
            .collect()
    };
    let mut t = *t;
    let mut seen: Vec<(Vec<u32>, Rigid)> = Vec::new();
    let mut inliers = Vec::new();
    let mut rounds = 0;
    while rounds < max_rounds {
        rounds += 1;
        inliers = within(&t);
        if seen.last().is_some_and(|(prev, _)| *prev == inliers) {
            return Refit {
                transform: t,
                inliers,
                rounds,
                converged: true,
            };
        }
        if inliers.len() < 3 || seen.iter().any(|(s, _)| *s == inliers) {
            break;
        }
        let (a, b): (Vec<[f64; 3]>, Vec<[f64; 3]>) = inliers
            .iter()
            .map(|&i| (src[i as usize], dst[i as usize]))
            .unzip();
        let Ok(next) = estimate_rigid(&a, &b, None) else {
            break;
        };
        seen.push((inliers.clone(), next));
        t = next;
    }
    // the largest set met, the first of equal size
    match seen.iter().rev().max_by_key(|(s, _)| s.len()) {
        None => Refit {
            transform: t,
            inliers,
            rounds,
            converged: false,
        },
        Some((set, fit)) => Refit {
            transform: *fit,
            inliers: set.clone(),
            rounds,
            converged: false,
        },
    }
}

/// The consistency graph, maximum clique, transform and refit of the associations
/// `src[i] <-> dst[i]` (see the [module docs](self)).
///
/// `endpoints`, when given, names each association's source and target point
/// (`(s, t)` per association): two associations that share a point are never consistent.
///
/// # Errors
/// [`RegistrationError::TooFewConsistent`] below 3 consistent associations,
/// [`RegistrationError::Degenerate`] for a collinear consistent set,
/// [`RegistrationError::Consistency`] for bad input or an expired time limit,
/// [`RegistrationError::Clique`] for bad solver settings, [`RegistrationError::Stopped`].
pub fn solve_correspondences(
    src: &[[f64; 3]],
    dst: &[[f64; 3]],
    endpoints: Option<&[(u32, u32)]>,
    settings: &SolveSettings,
    monitor: &Monitor,
) -> Result<Solved, RegistrationError> {
    let beta = settings.noise_bound;
    if !(beta.is_finite() && beta > 0.0) {
        return Err(RegistrationError::InvalidInput(format!(
            "noise_bound must be a positive finite number, got {beta}"
        )));
    }
    let start = Instant::now();
    let distance = DistanceSettings {
        min_distance: settings.min_distance,
        ..DistanceSettings::binary(2.0 * beta)
    };
    let inv = PairwiseDistance::new(src, dst, &distance)?;
    let build = BuildSettings {
        threads: settings.threads,
        ..Default::default()
    };
    let graph = match endpoints {
        None => build_graph_monitored(&inv, &build, settings.time_limit, monitor),
        Some(e) => {
            let (s, t): (Vec<u32>, Vec<u32>) = e.iter().copied().unzip();
            let d = Distinct::new(inv, s, t)?;
            build_graph_monitored(&d as &dyn Invariant, &build, settings.time_limit, monitor)
        }
    };
    let graph = match graph {
        Err(ConsistencyError::Stopped) => return Err(RegistrationError::Stopped),
        other => other?.graph,
    };
    let mut seconds = StageSeconds {
        graph: start.elapsed().as_secs_f64(),
        ..Default::default()
    };
    // one budget for both stages: the clique search gets what the graph left
    let time_limit = settings.time_limit.map(|l| {
        l.saturating_sub(start.elapsed())
            .max(Duration::from_millis(1))
    });
    let options = SolveOptions {
        time_limit,
        threads: settings.threads,
    };
    let t_clique = Instant::now();
    let clique = max_clique_monitored(&graph, &settings.solver, &options, monitor)?;
    if monitor.is_stopped() {
        return Err(RegistrationError::Stopped);
    }
    seconds.clique = t_clique.elapsed().as_secs_f64();
    if clique.vertices.len() < 3 {
        return Err(RegistrationError::TooFewConsistent {
            size: clique.vertices.len(),
        });
    }
    let t_estimate = Instant::now();
    let (a, b): (Vec<[f64; 3]>, Vec<[f64; 3]>) = clique
        .vertices
        .iter()
        .map(|&i| (src[i as usize], dst[i as usize]))
        .unzip();
    let mut t = estimate_rigid(&a, &b, None).map_err(RegistrationError::Degenerate)?;
    if settings.refine {
        match refine_gnc_monitored(src, dst, Some(&t), &GncSettings::new(beta), monitor) {
            Ok(r) => t = r.transform,
            Err(GeometryError::Stopped) => return Err(RegistrationError::Stopped),
            // GNC dropped all but two associations: the clique's transform stands
            Err(_) => {}
        }
    }
    let refit = consensus_refit(src, dst, &t, beta, settings.max_refit_rounds);
    seconds.estimate = t_estimate.elapsed().as_secs_f64();
    Ok(Solved {
        transform: refit.transform,
        inliers: refit.inliers,
        refit_rounds: refit.rounds,
        refit_converged: refit.converged,
        clique,
        graph_edges: graph.m(),
        seconds,
    })
}

/// Points and their unit normals.
type PointsWithNormals = (Vec<[f64; 3]>, Vec<[f64; 3]>);

/// Settings of [`register`] (the defaults of `accord.register`).
#[derive(Clone, Debug, PartialEq)]
pub struct RegisterSettings {
    /// Voxel size v of the down-sampling; the normal radius is 2v, the FPFH radius 5v, the
    /// ICP distance 2v.
    pub voxel: f64,
    /// β of the consistency graph; `None`: v.
    pub noise_bound: Option<f64>,
    /// Neighbours for the normals at most.
    pub normal_neighbors: usize,
    /// Neighbours for FPFH at most.
    pub feature_neighbors: usize,
    /// Candidate matches per source point.
    pub k: usize,
    /// Keep only mutual nearest descriptors.
    pub mutual: bool,
    /// Lowe's ratio test, if given.
    pub ratio: Option<f64>,
    /// Where the source and the target were seen from (normals are flipped towards it);
    /// `None`: unoriented normals. Default: each cloud's origin.
    pub viewpoints: (Option<[f64; 3]>, Option<[f64; 3]>),
    /// Point-to-plane ICP on the down-sampled clouds after the solve (max distance 2v).
    pub icp: bool,
    /// The robust solve (its `noise_bound` is replaced by `noise_bound` above or v).
    pub solve: SolveSettings,
}

impl RegisterSettings {
    /// The defaults of `accord.register` for voxel size `voxel`.
    pub fn new(voxel: f64) -> RegisterSettings {
        RegisterSettings {
            voxel,
            noise_bound: None,
            normal_neighbors: 30,
            feature_neighbors: 100,
            k: 1,
            mutual: true,
            ratio: None,
            viewpoints: (Some([0.0; 3]), Some([0.0; 3])),
            icp: false,
            solve: SolveSettings::new(voxel),
        }
    }
}

/// The answer of [`register`].
#[derive(Clone, Debug)]
pub struct Registration {
    /// `T_target_source`: after the refit, and after ICP when it ran.
    pub transform: Rigid,
    /// Points of the source and the target after the voxel grid (before the points
    /// without a normal are dropped).
    pub downsampled: (usize, usize),
    /// The down-sampled source and target points that have a normal.
    pub source_points: Vec<[f64; 3]>,
    /// See `source_points`.
    pub target_points: Vec<[f64; 3]>,
    /// The target points' normals (oriented as the settings say).
    pub target_normals: Vec<[f64; 3]>,
    /// The candidate associations `(source index, target index)` into the down-sampled points.
    pub correspondences: Vec<(u32, u32)>,
    /// The robust solve on the candidates (its inliers index `correspondences`).
    pub solved: Solved,
    /// ICP's result, when it ran.
    pub icp: Option<IcpResult>,
    /// Seconds of every stage.
    pub seconds: StageSeconds,
}

/// Registers two raw clouds: down-sampling, normals, FPFH, matching, the robust solve and
/// ICP (see the [module docs](self)).
///
/// # Errors
/// [`RegistrationError::TooFewCandidates`] below 3 matches, those of
/// [`solve_correspondences`], and the stages' own errors (bad voxel size, settings).
pub fn register(
    source: &[[f64; 3]],
    target: &[[f64; 3]],
    settings: &RegisterSettings,
    monitor: &Monitor,
) -> Result<Registration, RegistrationError> {
    let v = settings.voxel;
    let threads = settings.solve.threads;
    let stopped = |e: FeatureError| match e {
        FeatureError::Stopped => RegistrationError::Stopped,
        e => RegistrationError::Features(e),
    };
    let mut seconds = StageSeconds::default();
    let clock = Instant::now();
    let ps = voxel_downsample(&PointCloud::new(source.to_vec()), v)?.points;
    let pt = voxel_downsample(&PointCloud::new(target.to_vec()), v)?.points;
    seconds.downsample = clock.elapsed().as_secs_f64();
    let downsampled = (ps.len(), pt.len());
    let clock = Instant::now();
    // normals within 2v (at most `normal_neighbors`); points without one are dropped
    let with_normals = |points: Vec<[f64; 3]>,
                        viewpoint: Option<[f64; 3]>,
                        cloud: &'static str|
     -> Result<PointsWithNormals, RegistrationError> {
        let s = NormalSettings {
            neighborhood: Neighborhood::Radius {
                radius: 2.0 * v,
                max_neighbors: Some(settings.normal_neighbors),
            },
            orientation: viewpoint.map_or(Orientation::Unoriented, Orientation::TowardsViewpoint),
            threads,
        };
        let normals = estimate_normals_monitored(&points, &s, monitor).map_err(stopped)?;
        let (p, n): (Vec<[f64; 3]>, Vec<[f64; 3]>) = points
            .into_iter()
            .zip(normals)
            .filter(|(_, n)| n.iter().all(|x| x.is_finite()))
            .unzip();
        if p.len() < 3 {
            return Err(RegistrationError::TooSparse {
                cloud,
                points: p.len(),
                voxel: v,
                radius: 2.0 * v,
            });
        }
        Ok((p, n))
    };
    let (ps, ns) = with_normals(ps, settings.viewpoints.0, "source")?;
    let (pt, nt) = with_normals(pt, settings.viewpoints.1, "target")?;
    seconds.normals = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let features = FpfhSettings {
        max_neighbors: Some(settings.feature_neighbors),
        threads,
        ..FpfhSettings::with_radius(5.0 * v)
    };
    let fs = fpfh_monitored(&ps, &ns, &features, monitor).map_err(stopped)?;
    let ft = fpfh_monitored(&pt, &nt, &features, monitor).map_err(stopped)?;
    seconds.features = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let matching = MatchSettings {
        k: settings.k,
        mutual: settings.mutual,
        ratio: settings.ratio,
        threads,
        ..Default::default()
    };
    let flat = |f: &[[f64; FPFH_BINS]]| -> Vec<f64> { f.iter().flatten().copied().collect() };
    let pairs = match_descriptors_monitored(&flat(&fs), &flat(&ft), FPFH_BINS, &matching, monitor)
        .map_err(stopped)?
        .pairs;
    seconds.matching = clock.elapsed().as_secs_f64();
    if pairs.len() < 3 {
        return Err(RegistrationError::TooFewCandidates { found: pairs.len() });
    }
    let (src, dst): (Vec<[f64; 3]>, Vec<[f64; 3]>) = pairs
        .iter()
        .map(|&(s, t)| (ps[s as usize], pt[t as usize]))
        .unzip();
    let solve = SolveSettings {
        noise_bound: settings.noise_bound.unwrap_or(v),
        ..settings.solve.clone()
    };
    let solved = solve_correspondences(&src, &dst, Some(&pairs), &solve, monitor)?;
    seconds.graph = solved.seconds.graph;
    seconds.clique = solved.seconds.clique;
    seconds.estimate = solved.seconds.estimate;
    let mut transform = solved.transform;
    let icp = if settings.icp {
        let clock = Instant::now();
        let s = IcpSettings {
            threads,
            ..IcpSettings::new(2.0 * v)
        };
        let r = match refine_icp_monitored(&ps, &pt, Some(&nt), &transform, &s, monitor) {
            Err(GeometryError::Stopped) => return Err(RegistrationError::Stopped),
            other => other?,
        };
        transform = r.transform;
        seconds.icp = clock.elapsed().as_secs_f64();
        Some(r)
    } else {
        None
    };
    Ok(Registration {
        transform,
        downsampled,
        source_points: ps,
        target_points: pt,
        target_normals: nt,
        correspondences: pairs,
        solved,
        icp,
        seconds,
    })
}
