"""Table 1 of Parra Bustos et al. (2019) on the Stanford-bunny scan pairs.

Parra Bustos, Chin, Neumann, Friedrich & Katzmann, "A Practical Maximum Clique Algorithm
for Matching with Pairwise Constraints", 2019.

The paper registers two scans per object from its N best keypoint correspondences,
N in {1000, 3000, 5000}, and reports the consistency / inconsistency graph sizes, the optimum
``|I*|`` and the time of each exact method (MCQ, its own algorithm, MIP-MC, MIP-MVC under a
1-hour limit), the rotation and translation errors of the SVD fit on ``I*``, and the median
time of RANSAC (confidence 0.99). Here, per pair of ``stanford_bunny_scans`` (the eight
suggested in its README, ground truth from ``bun.conf`` with the convention verified there):

- both scans voxel-down-sampled (3 mm), normals (PCA, radius 6 mm, at most 30 neighbours; points
  without a defined normal dropped), FPFH (radius 15 mm, at most 100 neighbours), as the
  ``fpfh_correspondences`` folder does with Open3D;
- candidates: the 3 nearest target descriptors of every source point (:func:`accord.match_features`,
  not mutual), sorted by descriptor distance; the N best are kept (the paper's ISS3D keypoints
  and PFH are replaced by all down-sampled points and FPFH);
- ``eps`` = twice the average nearest-neighbour distance of the two down-sampled scans; edge
  iff ``| ||p_i - p_j|| - ||q_i - q_j|| | <= eps`` (``noise_bound = eps / 2``); outliers are the
  correspondences farther than ``eps / 2`` from the ground truth (the paper's rule);
- solvers: ``exact``, ``mcq``, ``parra_bustos`` (accord's implementation of the paper's
  algorithm), MIP-MC and MIP-MVC (HiGHS via scipy, :mod:`benchmarks.mip`), each with one
  thread and a time limit far below the paper's hour; RANSAC (:func:`accord.ransac`,
  threshold ``eps / 2``, confidence 0.99), median over several seeds;
- RE / TE: :func:`accord.estimate_rigid` on the clique of ``exact`` against the ground truth;
- times: CPU time of the process around each call (one thread; the machine is shared), while
  the time limits are the solvers' own wall-clock limits.

Run ``python -m benchmarks.table1_001 [--quick] [--out FILE]``.
"""

from __future__ import annotations

import argparse
import math
import shlex
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

import accord

from ._common import (
    DataMissingError,
    data_dir,
    fmt_seconds,
    log,
    machine_info,
    md_table,
    require,
)
from .mip import mip_max_clique

__all__ = ["PAIRS", "bunny_poses", "correspondences", "main", "scan_features"]

PAIRS = (
    ("bun045", "bun000"),
    ("bun315", "bun000"),
    ("bun090", "bun045"),
    ("bun270", "bun315"),
    ("bun090", "bun000"),
    ("bun180", "bun270"),
    ("top3", "bun000"),
    ("chin", "bun000"),
)
"""The suggested pairs (source, target) of ``stanford_bunny_scans/README.md``."""

SIZES = (1000, 3000, 5000)
VOXEL = 0.003
CANDIDATES_PER_POINT = 3


def bunny_poses(folder: Path) -> dict[str, npt.NDArray[np.float64]]:
    """The pose ``W_k`` of every scan in ``bun.conf``: ``[[R(q)^T, t], [0, 1]]``.

    ``q = (qx, qy, qz, qw)``; the transposed rotation is the convention the data README
    verified on the points (``p_world = R(q)^T p + t``).
    """
    from scipy.spatial.transform import Rotation

    poses = {}
    for line in require(folder / "bun.conf").read_text(encoding="utf-8").splitlines():
        f = line.split()
        if len(f) == 9 and f[0] == "bmesh":
            w = np.eye(4)
            w[:3, :3] = Rotation.from_quat([float(x) for x in f[5:9]]).as_matrix().T
            w[:3, 3] = [float(x) for x in f[2:5]]
            poses[Path(f[1]).stem] = w
    return poses


def scan_features(
    path: Path, voxel: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Down-sampled points of a scan (with a defined normal) and their FPFH descriptors."""
    points = accord.voxel_downsample(accord.read_point_cloud(path).points, voxel)
    normals = accord.estimate_normals(points, radius=2 * voxel, k=30)
    keep = np.isfinite(normals).all(axis=1)
    points, normals = points[keep], normals[keep]
    return points, accord.fpfh(points, normals, radius=5 * voxel, max_neighbors=100)


def correspondences(
    desc_src: npt.NDArray[np.float64], desc_dst: npt.NDArray[np.float64], n: int
) -> npt.NDArray[np.int64]:
    """The ``n`` candidate pairs ``(s, t)`` of smallest descriptor distance (ties by order)."""
    pairs = accord.match_features(desc_src, desc_dst, mutual=False, k=CANDIDATES_PER_POINT)
    dist = np.linalg.norm(desc_src[pairs[:, 0]] - desc_dst[pairs[:, 1]], axis=1)
    return pairs[np.argsort(dist, kind="stable")[:n]]


def _mean_nn(points: npt.NDArray[np.float64]) -> float:
    from scipy.spatial import cKDTree

    d, _ = cKDTree(points).query(points, k=2)
    return float(d[:, 1].mean())


@dataclass
class Timed:
    """One method on one instance: the clique size it reached, time, proven or not."""

    size: int
    seconds: float
    optimal: bool
    note: str = ""

    def cell(self) -> str:
        """Time if proven optimal, else the paper's '-' with the size reached."""
        if self.note:
            return f"- ({self.note})"
        if self.optimal:
            return fmt_seconds(self.seconds)
        return f"- ({self.size} in {fmt_seconds(self.seconds)} s)"


def _clique(g: accord.Graph, solver: str, limit: float) -> tuple[Timed, npt.NDArray[np.int64]]:
    cpu = time.process_time()
    r = accord.max_clique(g, solver=solver, time_limit=limit, threads=1)
    return Timed(r.size, time.process_time() - cpu, r.optimal), r.vertices


def _mip(g: accord.Graph, formulation: str, limit: float, max_constraints: int) -> Timed:
    cpu = time.process_time()
    try:
        r = mip_max_clique(
            g,
            formulation,  # type: ignore[arg-type]
            time_limit=limit,
            max_constraints=max_constraints,
            presolve=False,
        )
    except accord.ProblemTooLargeError:
        k = g.n * (g.n - 1) // 2 - g.m
        return Timed(0, 0.0, False, f"not run: {k / 1e6:.1f} M constraints")
    return Timed(r.size, time.process_time() - cpu, r.optimal)


def _ransac(
    src: npt.NDArray[np.float64], dst: npt.NDArray[np.float64], threshold: float, seed: int
) -> tuple[accord.RansacResult, float]:
    cpu = time.process_time()
    r = accord.ransac(src, dst, threshold, seed=seed, max_iterations=10_000_000)
    return r, time.process_time() - cpu


def run(
    root: Path,
    *,
    pairs: tuple[tuple[str, str], ...],
    sizes: tuple[int, ...],
    exact_limit: float,
    baseline_limit: float,
    mip_limit: float,
    max_constraints: int,
    ransac_runs: int,
) -> tuple[list[list[object]], list[list[object]]]:
    """Rows of the main table and of the RANSAC table."""
    folder = root / "registration" / "stanford_bunny_scans"
    poses = bunny_poses(folder)
    rows: list[list[object]] = []
    ransac_rows: list[list[object]] = []
    for src_name, dst_name in pairs:
        t_gt = np.linalg.inv(poses[dst_name]) @ poses[src_name]
        ps, fs = scan_features(require(folder / f"{src_name}.ply"), VOXEL)
        pt, ft = scan_features(require(folder / f"{dst_name}.ply"), VOXEL)
        eps = 2 * (_mean_nn(ps) + _mean_nn(pt)) / 2
        best = correspondences(fs, ft, max(sizes))
        for n in sizes:
            if n > len(best):
                log(f"{src_name}->{dst_name}: only {len(best)} candidates, N = {n} skipped")
                continue
            c = best[:n]
            src, dst = ps[c[:, 0]], pt[c[:, 1]]
            residual = np.linalg.norm(accord.transform_points(t_gt, src) - dst, axis=1)
            outliers = float(np.mean(residual > eps / 2))
            g = accord.consistency_graph(src, dst, noise_bound=eps / 2, threads=1)
            exact, clique = _clique(g, "exact", exact_limit)
            mcq, _ = _clique(g, "mcq", baseline_limit)
            pb, _ = _clique(g, "parra_bustos", baseline_limit)
            mc = _mip(g, "mc", mip_limit, max_constraints)
            mvc = _mip(g, "mvc", mip_limit, max_constraints)
            t = accord.estimate_rigid(src[clique], dst[clique])
            re, te = accord.rotation_error_deg(t, t_gt), accord.translation_error(t, t_gt)
            timed = [_ransac(src, dst, eps / 2, s) for s in range(ransac_runs)]
            runs = [r for r, _ in timed]
            r_re = [accord.rotation_error_deg(r.T_target_source, t_gt) for r in runs]
            r_te = [accord.translation_error(r.T_target_source, t_gt) for r in runs]
            r_sec = statistics.median(cpu for _, cpu in timed)
            pair = f"{src_name}→{dst_name}"
            non_isolated = int(np.count_nonzero(g.degrees()))
            rows.append(
                [
                    pair,
                    f"{len(ps)}, {len(pt)}",
                    n,
                    f"{100 * outliers:.1f}",
                    f"{non_isolated}, {g.m}",
                    f"{n}, {n * (n - 1) // 2 - g.m}",
                    exact.size if exact.optimal else f">= {exact.size}",
                    exact.cell(),
                    mcq.cell(),
                    pb.cell(),
                    mc.cell(),
                    mvc.cell(),
                    f"{re:.2f}",
                    f"{1e3 * te:.2f}",
                    fmt_seconds(r_sec),
                ]
            )
            ransac_rows.append(
                [
                    pair,
                    n,
                    f"{statistics.median(len(r.inliers) for r in runs):.0f}",
                    f"{statistics.median(r.iterations for r in runs):.0f}",
                    sum(r.converged for r in runs),
                    fmt_seconds(r_sec),
                    f"{statistics.median(r_re):.2f}",
                    f"{1e3 * statistics.median(r_te):.2f}",
                    sum(
                        accord.registration_success(r.T_target_source, t_gt, "bunny") for r in runs
                    ),
                ]
            )
            log(
                f"{pair} N={n}: outliers {100 * outliers:.1f} %, m={g.m}, omega {exact.size} "
                f"({exact.seconds:.3f} s), mcq {mcq.cell()}, parra_bustos {pb.cell()}, "
                f"MIP-MC {mc.cell()}, MIP-MVC {mvc.cell()}, RE {re:.2f}, TE {1e3 * te:.2f} mm, "
                f"RANSAC {r_sec:.3f} s"
            )
    return rows, ransac_rows


HEADERS = [
    "pair",
    "points X, Y",
    "N",
    "outliers %",
    "consistency graph V, E",
    "inconsistency graph V, E",
    "omega = \\|I*\\|",
    "exact s",
    "mcq s",
    "parra_bustos s",
    "MIP-MC s",
    "MIP-MVC s",
    "angErr °",
    "trErr mm",
    "RANSAC s (median)",
]


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; returns the exit code."""
    p = argparse.ArgumentParser(
        prog="python -m benchmarks.table1_001",
        description="Table 1 of Parra Bustos et al. (2019) on the Stanford-bunny scan pairs.",
    )
    p.add_argument("--data", help="data folder (default $ACCORD_DATA or <repo>/../shared/data)")
    p.add_argument("--quick", action="store_true", help="first pair, N = 1000, short limits")
    p.add_argument("--pairs", type=int, help="the first PAIRS only (default: all 8)")
    p.add_argument(
        "--sizes", default=",".join(map(str, SIZES)), help="N values (default %(default)s)"
    )
    p.add_argument("--exact-limit", type=float, default=120.0, help="seconds (default %(default)s)")
    p.add_argument(
        "--baseline-limit",
        type=float,
        default=10.0,
        help="seconds per run of mcq and parra_bustos (default %(default)s)",
    )
    p.add_argument(
        "--mip-limit", type=float, default=10.0, help="seconds per MIP (default %(default)s)"
    )
    p.add_argument(
        "--max-constraints",
        type=int,
        default=1_000_000,
        help="skip MIPs with more constraints (default %(default)s)",
    )
    p.add_argument("--ransac-runs", type=int, default=10, help="seeds (default %(default)s)")
    p.add_argument("--out", default="-", help="markdown report ('-': stdout)")
    args = p.parse_args(argv)
    try:
        sizes = tuple(int(s) for s in args.sizes.split(","))
    except ValueError:
        p.error(f"--sizes must be comma-separated integers, got {args.sizes!r}")
    limits = (args.exact_limit, args.baseline_limit, args.mip_limit)
    if min(sizes) < 3 or not all(math.isfinite(x) and x > 0 for x in limits):
        p.error("sizes must be >= 3 and time limits finite and > 0")
    if args.ransac_runs < 1 or args.max_constraints < 0:
        p.error("--ransac-runs must be >= 1 and --max-constraints >= 0")
    pairs = PAIRS[: args.pairs] if args.pairs else PAIRS
    if args.quick:
        pairs, sizes = PAIRS[:1], (1000,)
        args.baseline_limit, args.mip_limit, args.ransac_runs = 2.0, 2.0, 3
    command = shlex.join(["python", "-m", "benchmarks.table1_001", *(argv or sys.argv[1:])])
    try:
        root = data_dir(args.data)
        header = machine_info(command)
        wall, cpu = time.perf_counter(), time.process_time()
        rows, ransac_rows = run(
            root,
            pairs=pairs,
            sizes=sizes,
            exact_limit=args.exact_limit,
            baseline_limit=args.baseline_limit,
            mip_limit=args.mip_limit,
            max_constraints=args.max_constraints,
            ransac_runs=args.ransac_runs,
        )
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    except DataMissingError as e:
        print(f"benchmarks.table1_001: {e}", file=sys.stderr)
        return 2
    lines = [
        "## Table 1 of Parra Bustos et al. (2019) on the Stanford-bunny scan pairs",
        "",
        *(f"- {k}: {v}" for k, v in header),
        f"- time limits: exact {args.exact_limit:g} s, mcq and parra_bustos "
        f"{args.baseline_limit:g} s, MIP-MC / MIP-MVC {args.mip_limit:g} s (HiGHS, presolve "
        f"off, programs with more than {args.max_constraints:,} constraints not built); the "
        "paper's limit was 1 hour (limits are wall-clock); every solver with one thread; times "
        "are CPU seconds "
        "(process time around the call: the machine is shared, wall-clock times are not "
        "comparable), graph construction excluded",
        f"- RANSAC: threshold eps/2, confidence 0.99, at most 10 M samples, median of "
        f"{args.ransac_runs} seeds",
        f"- wall time {fmt_seconds(wall)} s, CPU time of the process {fmt_seconds(cpu)} s",
        "- '-' marks a method that did not prove optimality within its limit (in brackets: the "
        "clique size it had reached)",
        "",
        md_table(HEADERS, rows),
        "",
        "### RANSAC per instance",
        "",
        md_table(
            [
                "pair",
                "N",
                "inliers (median)",
                "samples (median)",
                "stopped by confidence",
                "median CPU s",
                "median angErr °",
                "median trErr mm",
                "bunny successes",
            ],
            ransac_rows,
        ),
    ]
    text = "\n".join(lines) + "\n"
    if args.out == "-":
        print(text)
    else:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8")
        log(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
