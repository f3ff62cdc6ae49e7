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

Run ``python -m benchmarks.registration [--runs 5] [--out FILE]``.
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


def _end_to_end(p: dict[str, Any], runs: int) -> dict[str, Any]:
    src = accord.read_point_cloud(p["source"])
    dst = accord.read_point_cloud(p["target"])
    times: dict[str, list[float]] = {k: [] for k in (*STAGES, "total")}
    cpu: list[float] = []
    r = None
    for _ in range(runs):
        c0 = time.process_time()
        r = accord.register(p["source"], p["target"], voxel=p["voxel"])
        cpu.append(time.process_time() - c0)
        for k in times:
            times[k].append(r.timings.get(k, 0.0))
    assert r is not None
    one = accord.register(src, dst, voxel=p["voxel"], threads=1)
    T, G = r.T_target_source, p["gt"]
    return {
        "re": accord.rotation_error_deg(T, G),
        "te": accord.translation_error(T, G),
        "ok": accord.registration_success(T, G, p["preset"]),
        "clique": r.clique.size,
        "optimal": r.clique.optimal,
        "corr": len(r.correspondences),
        "inliers": len(r.inliers),
        "stages": {k: _median(v) for k, v in times.items()},
        "cpu": _median(cpu),
        "same_on_1_thread": bool(np.array_equal(one.T_target_source, T)),
    }


def _given_correspondences(p: dict[str, Any]) -> dict[str, Any]:
    rows = np.loadtxt(p["corr"])
    G = p["gt"]
    try:
        r = accord.register_correspondences(rows[:, :3], rows[:, 3:6], p["voxel"])
    except accord.RegistrationError as e:
        return {"n": len(rows), "inliers": int(rows[:, 6].sum()), "error": str(e)}
    T = r.T_target_source
    return {
        "n": len(rows),
        "inliers": int(rows[:, 6].sum()),
        "clique": r.clique.size,
        "clique_inliers": int(rows[r.clique.vertices, 6].sum()),
        "re": accord.rotation_error_deg(T, G),
        "te": accord.translation_error(T, G),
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


def _threedmatch(data: Path, runs: int) -> list[dict[str, Any]]:
    d = data / "registration" / "3dmatch_mac_correspondences"
    c = np.loadtxt(require(d / "corr_data.txt"))
    G = np.loadtxt(require(d / "GTmat.txt"))
    out = []
    for tau in TARGETS_3DMATCH:
        times: dict[str, list[float]] = {"graph": [], "clique": [], "estimate": [], "total": []}
        r = None
        for _ in range(runs):
            r = accord.register_correspondences(c[:, :3], c[:, 3:], tau)
            for k in times:
                times[k].append(r.timings[k])
        assert r is not None
        T = r.T_target_source
        out.append(
            {
                "tau": tau,
                "m": r.graph_edges,
                "clique": r.clique.size,
                "optimal": r.clique.optimal,
                "inliers": len(r.inliers),
                "re": accord.rotation_error_deg(T, G),
                "te": accord.translation_error(T, G),
                "ok": accord.registration_success(T, G, "3dmatch"),
                "stages": {k: _median(v) for k, v in times.items()},
            }
        )
    return out


def run(data: str | None = None, runs: int = 5, command: str = "") -> str:
    """Run every section and return the markdown report."""
    root = data_dir(data)
    pairs = _pairs(root)
    try:
        o3d: Any = importlib.import_module("open3d")
    except ImportError:
        o3d = None
    lines = ["## Registration: real pairs, end to end", ""]
    lines += [f"- {k}: {v}" for k, v in machine_info(command)]
    lines += [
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
        log(f"registration: {p['name']}")
        e = _end_to_end(p, runs)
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
        g = _given_correspondences(p)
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
                "total ms",
                "CPU ms",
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
    else:
        lines += ["Open3D is not installed: its reference rows are skipped.", ""]
    log("3DMatch correspondences")
    lines += [
        "### 3DMatch correspondence set (5,678 associations, 3.7 % inliers): "
        "`accord.register_correspondences`",
        "",
    ]
    tm = []
    for r3 in _threedmatch(root, runs):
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
    args = ap.parse_args(argv)
    if args.runs < 1:
        ap.error("--runs must be >= 1")
    command = shlex.join(["python", "-m", "benchmarks.registration", *(argv or sys.argv[1:])])
    try:
        report = run(args.data, args.runs, command)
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
