"""Real registration pairs, end to end (issue 3 §5 "Real pairs" and the 3DMatch targets).

* every scan pair of ``stanford_bunny_scans`` named in ``fpfh_correspondences/`` and the
  ``lidar_small_gicp`` pair: :func:`accord.register` from the raw scans (voxel 3 mm / 0.3 m,
  the voxel sizes of ``fpfh_correspondences``), success by the bunny / LiDAR rules, RE, TE,
  median time per stage, and whether the transform is identical on 1 and 2 threads;
* the same pairs from the Open3D mutual-FPFH correspondence sets shipped in
  ``fpfh_correspondences/`` (:func:`accord.register_correspondences`, β = voxel): it shows
  what the candidate generation changes;
* the 3DMatch correspondence set (5,678 associations, bring-your-own correspondences) at
  τ = 0.05 and 0.10 m: graph + exact clique + transform time against the targets;
* Open3D's FPFH + RANSAC on the same raw pairs in the same run, when ``open3d`` imports
  (optional; ``pip install open3d``).

Every registration is a job of :mod:`accord.batch` (``register`` from the scan files,
``register_correspondences`` from a correspondence file), stored in a result store as it
finishes: ``--db FILE`` keeps the store, so a rerun resumes and re-reports without recomputing,
and ``--scheduler ADDRESS`` runs the jobs on a Dask cluster. The times of a job are those its
worker measured; by default the jobs run one at a time (``--workers 1``), so that they do not
compete for the cores they are timed on.

Run ``python -m benchmarks.registration [--runs 5] [--out FILE] [--db FILE]
[--scheduler ADDRESS | --workers N] [--quick]``.
"""

from __future__ import annotations

import argparse
import importlib
import shlex
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

import accord
import accord.batch

from ._common import DataMissingError, data_dir, log, machine_info, md_table, require
from ._worker import run_child

__all__ = ["BUNNY_PAIRS", "main", "run"]

#: (source, target) scans of the bunny pairs, as named in ``fpfh_correspondences/``.
BUNNY_PAIRS = [
    ("bun045", "bun000"),
    ("bun315", "bun000"),
    ("bun090", "bun045"),
    ("bun270", "bun315"),
    ("bun090", "bun000"),
    ("bun180", "bun270"),
    ("top3", "bun000"),
    ("chin", "bun000"),
]
STAGES = ("read", "downsample", "normals", "features", "matching", "graph", "clique", "estimate")
TARGETS_3DMATCH = {0.05: 0.5, 0.10: 1.5}
#: Peer times on the 3DMatch set, quoted from issue 3 (not run by this benchmark).
PEERS_3DMATCH = {0.05: "TEASER++ 7.9 s, MAC 26 s", 0.10: "TEASER++ 25.7 s"}
#: Where the quoted peer figures come from; they are printed as quotations, never as measured.
PEERS_QUOTED = (
    "quoted, not measured in this run: issue 3 (filed before 2026-12-17) reports KISS-Matcher "
    "8/9, TEASER++ with ICP 7/9 and Open3D RANSAC 7/9 on these pairs; "
    "`shared/notes/peers-2026-12-17.md` (measured 2026-12-17 on this 2-core machine, Open3D "
    "0.20.0, KISS-Matcher 1.0.2) has Open3D RANSAC failing bun090→bun000 and bun180→bun270 and "
    "KISS-Matcher registering bun090→bun045 in 1 of 5 runs"
)


def _pairs(data: Path) -> list[dict[str, Any]]:
    reg = data / "registration"
    out = []
    for s, t in BUNNY_PAIRS:
        out.append(
            {
                "name": f"{s}→{t}",
                "source": require(reg / "stanford_bunny_scans" / f"{s}.ply"),
                "target": require(reg / "stanford_bunny_scans" / f"{t}.ply"),
                "gt": np.loadtxt(
                    require(reg / "fpfh_correspondences" / f"bunny_{s}_to_{t}.T_gt.txt")
                ),
                "corr": require(reg / "fpfh_correspondences" / f"bunny_{s}_to_{t}.txt"),
                "voxel": 0.003,
                "preset": "bunny",
            }
        )
    lidar = reg / "lidar_small_gicp"
    out.append(
        {
            "name": "LiDAR (small_gicp)",
            "source": require(lidar / "source.ply"),
            "target": require(lidar / "target.ply"),
            "gt": np.loadtxt(require(lidar / "T_target_source.txt")),
            "corr": require(reg / "fpfh_correspondences" / "small_gicp_LiDAR_pair.txt"),
            "voxel": 0.3,
            "preset": "lidar",
        }
    )
    return out


def _median(xs: list[float]) -> float:
    return float(statistics.median(xs))


def _jobs(
    pairs: list[dict[str, Any]], corr_3dmatch: Path, runs: int, folder: Path
) -> list[accord.batch.Job]:
    """The registrations of the report as batch jobs.

    The Open3D sets carry a 7th (inlier) column: their 6-column copies go into ``folder``.
    """
    Job = accord.batch.Job
    jobs = []
    folder.mkdir(parents=True, exist_ok=True)
    for p in pairs:
        common = {
            "source": str(p["source"]),
            "target": str(p["target"]),
            "voxel": p["voxel"],
            "ground_truth": p["gt"].tolist(),
        }
        jobs += [Job(f"{p['name']}/run{k}", "register", common) for k in range(runs)]
        jobs.append(Job(f"{p['name']}/1 thread", "register", {**common, "threads": 1}))
        rows = np.loadtxt(p["corr"])
        six = folder / f"{Path(p['corr']).stem}.xyz6.txt"
        np.savetxt(six, rows[:, :6], fmt="%.17g")
        p["corr_inlier"] = rows[:, 6].astype(bool)
        given = {
            "correspondences": str(six),
            "noise_bound": p["voxel"],
            "ground_truth": p["gt"].tolist(),
        }
        jobs.append(Job(f"{p['name']}/given", "register_correspondences", given))
    gt = np.loadtxt(corr_3dmatch.with_name("GTmat.txt")).tolist()
    for tau in TARGETS_3DMATCH:
        params = {"correspondences": str(corr_3dmatch), "noise_bound": tau, "ground_truth": gt}
        jobs += [
            Job(f"3DMatch tau={tau}/run{k}", "register_correspondences", params)
            for k in range(runs)
        ]
    return jobs


def _ok(row: dict[str, Any], what: str) -> dict[str, Any]:
    if row["status"] != "ok":
        raise accord.InternalError(f"{what}: {row['error']}")
    return row


def _end_to_end(p: dict[str, Any], rows: dict[str, Any], runs: int) -> dict[str, Any]:
    done = [_ok(rows[f"{p['name']}/run{k}"], p["name"]) for k in range(runs)]
    one = _ok(rows[f"{p['name']}/1 thread"], p["name"])
    times = {k: [float(r["timings"].get(k, 0.0)) for r in done] for k in (*STAGES, "total")}
    last = done[-1]
    T, G = np.asarray(last["result"]["T_target_source"]), p["gt"]
    m = last["metrics"]
    return {
        "re": m["rotation_error_deg"],
        "te": m["translation_error"],
        "ok": accord.registration_success(T, G, p["preset"]),
        "clique": m["clique_size"],
        "optimal": m["clique_optimal"],
        "corr": m["correspondences"],
        "inliers": m["inliers"],
        "stages": {k: _median(v) for k, v in times.items()},
        "cpu": _median([r["cpu_seconds"] for r in done]),
        "same_on_1_thread": one["result"]["T_target_source"] == last["result"]["T_target_source"],
    }


def _given_correspondences(p: dict[str, Any], rows: dict[str, Any]) -> dict[str, Any]:
    row = rows[f"{p['name']}/given"]
    inlier = p["corr_inlier"]
    if row["status"] != "ok":
        if not row["error"].startswith("RegistrationError"):
            raise accord.InternalError(f"{p['name']} (given): {row['error']}")
        return {"n": len(inlier), "inliers": int(inlier.sum()), "error": row["error"]}
    T, G = np.asarray(row["result"]["T_target_source"]), p["gt"]
    m = row["metrics"]
    return {
        "n": len(inlier),
        "inliers": int(inlier.sum()),
        "clique": m["clique_size"],
        "clique_inliers": int(inlier[row["result"]["clique"]["vertices"]].sum()),
        "re": m["rotation_error_deg"],
        "te": m["translation_error"],
        "ok": accord.registration_success(T, G, p["preset"]),
    }


def _open3d(p: dict[str, Any], o3d: Any, runs: int) -> dict[str, Any]:
    reg = o3d.pipelines.registration
    v = p["voxel"]

    def prepare(path: Path) -> tuple[Any, Any]:
        pc = o3d.io.read_point_cloud(str(path)).voxel_down_sample(v)
        pc.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2 * v, max_nn=30))
        f = reg.compute_fpfh_feature(
            pc, o3d.geometry.KDTreeSearchParamHybrid(radius=5 * v, max_nn=100)
        )
        return pc, f

    secs = []
    result = None
    for _ in range(runs):
        t0 = time.perf_counter()
        s, fs = prepare(p["source"])
        t, ft = prepare(p["target"])
        result = reg.registration_ransac_based_on_feature_matching(
            s,
            t,
            fs,
            ft,
            True,
            1.5 * v,
            reg.TransformationEstimationPointToPoint(False),
            3,
            [
                reg.CorrespondenceCheckerBasedOnEdgeLength(0.9),
                reg.CorrespondenceCheckerBasedOnDistance(1.5 * v),
            ],
            reg.RANSACConvergenceCriteria(100000, 0.999),
        )
        secs.append(time.perf_counter() - t0)
    assert result is not None
    T = np.asarray(result.transformation)
    G = p["gt"]
    return {
        "re": accord.rotation_error_deg(T, G),
        "te": accord.translation_error(T, G),
        "ok": accord.registration_success(T, G, p["preset"]),
        "seconds": _median(secs),
    }


def _threedmatch(rows: dict[str, Any], runs: int) -> list[dict[str, Any]]:
    out = []
    for tau in TARGETS_3DMATCH:
        done = [_ok(rows[f"3DMatch tau={tau}/run{k}"], "3DMatch") for k in range(runs)]
        keys = ("graph", "clique", "estimate")
        times = {k: [float(r["timings"][k]) for r in done] for k in keys}
        # the registration's own stages: the job's total also reads the correspondence file
        times["total"] = [
            sum(float(v) for k, v in r["timings"].items() if k != "total") for r in done
        ]
        r = done[-1]
        T = np.asarray(r["result"]["T_target_source"])
        G = np.asarray(r["params"]["ground_truth"])
        m = r["metrics"]
        out.append(
            {
                "tau": tau,
                "m": m["graph_edges"],
                "clique": m["clique_size"],
                "optimal": m["clique_optimal"],
                "inliers": m["inliers"],
                "re": m["rotation_error_deg"],
                "te": m["translation_error"],
                "ok": accord.registration_success(T, G, "3dmatch"),
                "stages": {k: _median(v) for k, v in times.items()},
            }
        )
    return out


def run(
    data: str | None = None,
    runs: int = 5,
    command: str = "",
    *,
    db: Path | None = None,
    client: Any = None,
    workers: int | None = 1,
    quick: bool = False,
    progress: bool = True,
) -> str:
    """Run every section and return the markdown report.

    The registrations run as :mod:`accord.batch` jobs (``workers`` local processes, or the
    Dask cluster ``client``) stored in ``db`` (default: a temporary store), so a rerun with
    the same ``db`` only runs what is missing. ``quick``: the first bunny pair and the 3DMatch
    set only, no Open3D and no consistency-graph section (a smoke test).
    """
    import tempfile

    root = data_dir(data)
    pairs = _pairs(root)[:1] if quick else _pairs(root)
    o3d: Any = None
    if not quick:
        try:
            o3d = importlib.import_module("open3d")
        except ImportError:
            pass
    corr_3dmatch = require(root / "registration" / "3dmatch_mac_correspondences" / "corr_data.txt")
    with tempfile.TemporaryDirectory(prefix="accord-registration-") as tmp:
        store = Path(tmp, "registration.sqlite") if db is None else db
        jobs = _jobs(pairs, corr_3dmatch, runs, store.with_name(store.name + ".inputs"))
        log(f"{len(jobs)} registration jobs through accord.batch")
        batch = accord.batch.run(jobs, store, client=client, workers=workers, progress=progress)
        stored = {r["job_id"]: r for r in accord.batch.results(store, [j.id for j in jobs])}
    where = "(temporary)" if db is None else str(db)
    lines = ["## Registration: real pairs, end to end", ""]
    lines += [f"- {k}: {v}" for k, v in machine_info(command)]
    lines += [
        f"- jobs: {batch.jobs} registrations as `accord.batch` jobs on {batch.engine} "
        f"({batch.ran} run now, {batch.skipped} found in the store {where}); "
        "each job's times are those its worker measured",
        f"- runs: median of {runs} (wall-clock per stage, default threads = all cores)",
        "- success: bunny RE < 5° and TE < 1 cm; LiDAR RE < 5° and TE < 60 cm; "
        "3DMatch RE < 15° and TE < 30 cm",
        "",
        "### From raw scans: `accord.register` (voxel 3 mm bunny, 0.3 m LiDAR)",
        "",
    ]
    rows = []
    o3d_rows = []
    given_rows = []
    wins = 0
    for p in pairs:
        e = _end_to_end(p, stored, runs)
        wins += e["ok"]
        st = e["stages"]
        rows.append(
            [
                p["name"],
                "yes" if e["ok"] else "**no**",
                f"{e['re']:.2f}",
                f"{e['te'] * 100:.2f}",
                e["corr"],
                f"{e['clique']}{'' if e['optimal'] else ' (not proven)'}",
                e["inliers"],
                *(f"{1e3 * st[k]:.0f}" for k in STAGES),
                f"**{1e3 * st['total']:.0f}**",
                f"{1e3 * e['cpu']:.0f}",
                "yes" if e["same_on_1_thread"] else "no",
            ]
        )
        g = _given_correspondences(p, stored)
        if "error" in g:
            given_rows.append([p["name"], g["n"], g["inliers"], "-", "-", "-", "-", g["error"]])
        else:
            given_rows.append(
                [
                    p["name"],
                    g["n"],
                    g["inliers"],
                    g["clique"],
                    g["clique_inliers"],
                    f"{g['re']:.2f}",
                    f"{g['te'] * 100:.2f}",
                    "yes" if g["ok"] else "**no**",
                ]
            )
        if o3d is not None:
            log(f"open3d RANSAC: {p['name']}")
            r = _open3d(p, o3d, max(1, min(runs, 3)))
            o3d_rows.append(
                [
                    p["name"],
                    "yes" if r["ok"] else "**no**",
                    f"{r['re']:.2f}",
                    f"{r['te'] * 100:.2f}",
                    f"{1e3 * r['seconds']:.0f}",
                ]
            )
    lines.append(
        md_table(
            [
                "pair",
                "success",
                "RE °",
                "TE cm",
                "candidates",
                "clique",
                "inliers",
                *(f"{k} ms" for k in STAGES),
                "job total ms",
                "job CPU ms",
                "same T on 1 thread",
            ],
            rows,
        )
    )
    lines += [
        "",
        f"**{wins}/{len(pairs)} successes** (peers {PEERS_QUOTED}).",
        "",
        "Candidate generation: mutual nearest neighbours of our FPFH, computed on normals "
        "oriented towards each scan's sensor (the origin of its frame). Open3D leaves the "
        "normal signs as its eigen solver gives them, and FPFH depends on them; its mutual "
        "sets for bun090→bun000 and bun180→bun270 hold 6 and 7 inliers. The same solver on "
        "those sets:",
        "",
        md_table(
            [
                "pair",
                "Open3D mutual set",
                "inliers in it",
                "clique",
                "inliers in clique",
                "RE °",
                "TE cm",
                "success",
            ],
            given_rows,
        ),
        "",
    ]
    if o3d is not None:
        lines += [
            f"### Open3D {o3d.__version__} FPFH + RANSAC on the same raw pairs (same run)",
            "",
            "Voxel down-sampling, normals (2v, 30), FPFH (5v, 100), mutual filter, "
            "RANSAC with edge-length 0.9 and distance 1.5v checkers, 100,000 iterations, "
            "confidence 0.999 (its tutorial settings).",
            "",
            md_table(["pair", "success", "RE °", "TE cm", "total ms"], o3d_rows),
            "",
        ]
    elif quick:
        lines += ["Quick mode: the Open3D reference rows are skipped.", ""]
    else:
        lines += ["Open3D is not installed: its reference rows are skipped.", ""]
    lines += [
        "### 3DMatch correspondence set (5,678 associations, 3.7 % inliers): "
        "`accord.register_correspondences`",
        "",
    ]
    tm = []
    for r3 in _threedmatch(stored, runs):
        st = r3["stages"]
        tau = r3["tau"]
        tm.append(
            [
                f"{tau:.2f}",
                f"{r3['m']:,}",
                f"{r3['clique']}{'' if r3['optimal'] else ' (not proven)'}",
                r3["inliers"],
                f"{r3['re']:.2f}",
                f"{r3['te'] * 100:.1f}",
                "yes" if r3["ok"] else "**no**",
                f"{1e3 * st['graph']:.0f}",
                f"{1e3 * st['clique']:.0f}",
                f"{1e3 * st['estimate']:.1f}",
                f"**{st['total']:.3f}**",
                f"≤ {TARGETS_3DMATCH[tau]}",
                PEERS_3DMATCH[tau],
            ]
        )
    lines.append(
        md_table(
            [
                "τ m",
                "edges",
                "clique",
                "inliers",
                "RE °",
                "TE cm",
                "success",
                "graph ms",
                "clique ms",
                "estimate ms",
                "total s (file read excluded)",
                "target s",
                "peers, quoted: issue 3 (filed before 2026-12-17; reading included?: "
                "not recorded), not run here",
            ],
            tm,
        )
    )
    lines.append("")
    if not quick:
        lines += _consistency_section(root, runs)
    return "\n".join(lines)


def _consistency_section(root: Path, runs: int) -> list[str]:
    """Consistency-graph build time and memory (the issue's N = 5,678 and N = 30,000 rows)."""
    log("consistency graphs")
    src, dst = (
        np.loadtxt(require(root / "registration" / "3dmatch_mac_correspondences" / "corr_data.txt"))
        .reshape(-1, 2, 3)
        .transpose(1, 0, 2)
    )
    rows = []
    for tau in (0.05, 0.10):
        for threads in (1, 2):
            secs = []
            m = 0
            for _ in range(max(3, runs)):
                t0 = time.perf_counter()
                g = accord.consistency_graph(src, dst, tau, threads=threads)
                secs.append(time.perf_counter() - t0)
                m = g.m
            rows.append(
                [
                    f"3DMatch N = {len(src):,}, τ = {tau}",
                    threads,
                    f"{m:,}",
                    f"{1e3 * _median(secs):.0f}",
                    "-",
                ]
            )
    for threads in (2,):
        r = run_child(
            {"job": "consistency", "n": 30000, "noise_bound": 0.01, "threads": threads, "runs": 3},
            timeout=600,
        )
        rows.append(
            [
                "synthetic N = 30,000 (5 % inliers)",
                threads,
                f"{r['m']:,}",
                f"{1e3 * r['seconds']:.0f}",
                f"{r['build_mib']:.0f}"
                if r["build_mib"] is not None
                else f"peak {r['peak_mib']:.0f}",
            ]
        )
    return [
        "### Consistency graphs: build time and memory",
        "",
        "Target: N = 5,678 in ≤ 100 ms on 2 threads; N = 30,000 without running out of memory "
        "(quoted from issue 3, filed before 2026-12-17, not measured here: TEASER++ stores all "
        "N(N-1)/2 pairwise vectors, a user reports ~50 GB at 30 k; MAC a dense N x N matrix). "
        "Memory is the build's peak above the process's resident set, measured "
        "in a fresh process (VmHWM).",
        "",
        md_table(["associations", "threads", "edges", "median ms", "build MiB"], rows),
        "",
    ]


def main(argv: list[str] | None = None) -> int:
    """Command line: ``python -m benchmarks.registration``."""
    ap = argparse.ArgumentParser(prog="python -m benchmarks.registration", description=__doc__)
    ap.add_argument("--runs", type=int, default=5, help="repetitions per measurement (default 5)")
    ap.add_argument("--data", help="data folder (default $ACCORD_DATA or ../shared/data)")
    ap.add_argument("--out", default="-", help="markdown file to write ('-' = stdout)")
    ap.add_argument("--db", type=Path, help="accord.batch result store (a rerun resumes from it)")
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS", help="run the jobs on this Dask cluster")
    where.add_argument(
        "--workers",
        type=int,
        default=1,
        help="local worker processes (default 1: jobs do not compete for the cores they are "
        "timed on)",
    )
    ap.add_argument("--quick", action="store_true", help="one bunny pair and the 3DMatch set")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)
    if args.runs < 1 or args.workers < 1:
        ap.error("--runs and --workers must be >= 1")
    command = shlex.join(["python", "-m", "benchmarks.registration", *(argv or sys.argv[1:])])
    try:
        report = run(
            args.data,
            args.runs,
            command,
            db=args.db,
            client=args.scheduler,
            workers=None if args.scheduler else args.workers,
            quick=args.quick,
            progress=not args.quiet,
        )
    except DataMissingError as e:
        print(f"benchmarks.registration: {e}", file=sys.stderr)
        return 2
    if args.out == "-":
        sys.stdout.write(report)
    else:
        Path(args.out).write_text(report, encoding="utf-8")
        log(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
