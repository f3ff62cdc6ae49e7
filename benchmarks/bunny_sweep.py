"""CLIPPER+ Figs. 3-5: the Stanford-bunny outlier sweep of its Sec. V-B.

CLIPPER+ is Fathian & Summers, "CLIPPER+: A Fast Maximal Clique Algorithm for Robust
Global Registration", IEEE RA-L 2024.

Protocol (the paper's text, with the choices it leaves open stated):

- The bunny is ``clipper_bun10k/bun10k.ply`` (9,992 points, fits in a 0.2 m cube), down-sampled
  once to 1,000 points by a seeded random subset. ``eps`` is the mean distance of those points
  to their nearest neighbour (3.7 mm with the default seed).
- Each Monte Carlo run: a random rigid motion (uniform rotation, translation uniform in
  [-1, 1]^3 m) of the bunny, uniform noise in ``[-eps/2, eps/2]`` on every coordinate, and 1,000
  clutter points uniform in the ball of radius 1 m centred on the moved bunny's centroid.
- 200 associations: ``round(200 (1 - o))`` inliers ``(i, i)`` with distinct bunny points
  ``i``, and ``round(200 o)`` outliers ``(i, j)``, ``i`` a random bunny point and ``j`` a random
  point of the second cloud (bunny or clutter) other than ``i``'s image.
- Consistency graph: ``| ||p_i - p_j|| - ||q_i - q_j|| | <= eps`` (``accord.consistency_graph``
  with ``noise_bound = eps / 2``).
- Outlier ratio ``o`` from 0 % to 98 % in 2 % steps, 50 runs each. Every solver of
  :func:`accord.solvers` runs on every graph with one thread; ``exact`` gives the ground truth
  ``omega``, and each solver's accuracy ratio is ``r = omega_hat / omega``. Times are the CPU
  time of the process around each solve (one solver thread; graph construction excluded), as
  the machine is shared; the wall-clock ``CliqueResult.seconds`` is kept too.

Run ``python -m benchmarks.bunny_sweep [--quick] [--out FILE] [--plots DIR] [--db FILE]
[--scheduler ADDRESS | --dask] [--workers N]``. The graphs are jobs of :mod:`accord.batch` (one
per graph, every solver in turn): they run on a local process pool by default or on a Dask
cluster, and with ``--db`` a rerun (after an interruption, or with more runs) only computes the
graphs missing from the store.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

import accord
import accord.batch

from ._common import DataMissingError, data_dir, fmt_seconds, log, machine_info, md_table, require

__all__ = ["SweepResult", "bunny_problem", "main", "run_sweep", "sweep_jobs"]

ASSOCIATIONS = 200
CLUTTER = 1000
POINTS = 1000
CLUTTER_RADIUS = 1.0


@dataclass
class SweepResult:
    """Sizes and times of every solver on every graph of the sweep."""

    ratios: list[float]
    runs: int
    solvers: list[str]
    eps: float
    omega: npt.NDArray[np.int64]
    """``omega[k, run]``: the clique number (``exact``) of run ``run`` at ratio ``k``."""
    inliers: npt.NDArray[np.int64]
    density: npt.NDArray[np.float64]
    sizes: dict[str, npt.NDArray[np.int64]] = field(default_factory=dict)
    seconds: dict[str, npt.NDArray[np.float64]] = field(default_factory=dict)
    """Wall-clock seconds of each solve (``CliqueResult.seconds``)."""
    cpu: dict[str, npt.NDArray[np.float64]] = field(default_factory=dict)
    """CPU seconds of the process during each solve (one solver thread, so the solver's own)."""
    timeouts: dict[str, int] = field(default_factory=dict)
    wall: float = 0.0
    cpu_total: float = 0.0

    def accuracy(self, solver: str) -> npt.NDArray[np.float64]:
        """``r = omega_hat / omega`` of every run, shape (ratios, runs)."""
        return self.sizes[solver] / self.omega

    def to_json(self) -> dict[str, Any]:
        """Plain-Python values for ``json.dump``."""
        return {
            "ratios": self.ratios,
            "runs": self.runs,
            "eps": self.eps,
            "omega": self.omega.tolist(),
            "inliers": self.inliers.tolist(),
            "density": self.density.tolist(),
            "sizes": {k: v.tolist() for k, v in self.sizes.items()},
            "seconds": {k: v.tolist() for k, v in self.seconds.items()},
            "cpu": {k: v.tolist() for k, v in self.cpu.items()},
            "cpu_total": self.cpu_total,
            "timeouts": self.timeouts,
            "wall": self.wall,
        }


def load_bunny(root: Path, seed: int) -> tuple[npt.NDArray[np.float64], float]:
    """The 1,000-point bunny and its mean nearest-neighbour distance ``eps``."""
    from scipy.spatial import cKDTree

    path = require(root / "registration" / "clipper_bun10k" / "bun10k.ply")
    points = accord.read_point_cloud(path).points
    rng = np.random.default_rng(seed)
    bunny = points[rng.choice(len(points), POINTS, replace=False)]
    d, _ = cKDTree(bunny).query(bunny, k=2)
    return bunny, float(d[:, 1].mean())


def _rotation(rng: np.random.Generator) -> npt.NDArray[np.float64]:
    """A uniformly random rotation (normalised Gaussian quaternion)."""
    w, x, y, z = (q := rng.normal(size=4)) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def bunny_problem(
    bunny: npt.NDArray[np.float64], eps: float, outlier_ratio: float, rng: np.random.Generator
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], int]:
    """One Monte Carlo instance: associated source and target points, and the inlier count."""
    n = len(bunny)
    R, t = _rotation(rng), rng.uniform(-1, 1, 3)
    moved = bunny @ R.T + t + rng.uniform(-eps / 2, eps / 2, bunny.shape)
    direction = rng.normal(size=(CLUTTER, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    radius = CLUTTER_RADIUS * rng.random(CLUTTER) ** (1 / 3)
    clutter = moved.mean(axis=0) + direction * radius[:, None]
    target = np.vstack([moved, clutter])
    n_out = round(ASSOCIATIONS * outlier_ratio)
    n_in = ASSOCIATIONS - n_out
    inl = rng.choice(n, n_in, replace=False)
    out_src = rng.integers(0, n, n_out)
    out_dst = rng.integers(0, len(target) - 1, n_out)
    out_dst += out_dst >= out_src  # never the inlier image of out_src
    src_idx = np.concatenate([inl, out_src])
    dst_idx = np.concatenate([inl, out_dst])
    return bunny[src_idx], target[dst_idx], n_in


def sweep_jobs(
    bunny: npt.NDArray[np.float64],
    eps: float,
    folder: Path,
    *,
    ratios: list[float],
    runs: int,
    solvers: list[str],
    time_limit: float,
    seed: int,
) -> tuple[list[accord.batch.Job], npt.NDArray[np.int64], npt.NDArray[np.float64]]:
    """One :mod:`accord.batch` job per graph of the sweep: every solver in turn, one thread.

    The graphs are generated here, instance ``(ratio, run)`` from the seed ``(seed, percent,
    run)``, so a rerun writes the same files and the store recognises the finished jobs (also
    when ``runs`` or ``ratios`` grow), and written to ``folder``. Returns the
    jobs, and the inlier counts and densities of the graphs, shape (ratios, runs).
    """
    folder.mkdir(parents=True, exist_ok=True)
    shape = (len(ratios), runs)
    inliers = np.zeros(shape, dtype=np.int64)
    density = np.zeros(shape)
    jobs = []
    for k, ratio in enumerate(ratios):
        for run in range(runs):
            # one generator per instance, so that more runs or ratios extend a stored sweep
            rng = np.random.default_rng([seed, round(100 * ratio), run])
            src, dst, n_in = bunny_problem(bunny, eps, ratio, rng)
            g = accord.consistency_graph(src, dst, noise_bound=eps / 2, threads=1)
            inliers[k, run] = n_in
            density[k, run] = g.density
            name = f"bunny-o{round(100 * ratio):02d}-r{run:03d}"
            path = folder / f"{name}.mtx"
            accord.write_graph(g, path)
            params = {"graph": str(path), "solver": solvers, "time_limit": time_limit}
            jobs.append(accord.batch.Job(name, "maxclique", {**params, "threads": 1}))
    return jobs, inliers, density


def run_sweep(
    bunny: npt.NDArray[np.float64],
    eps: float,
    *,
    ratios: list[float],
    runs: int,
    solvers: list[str],
    time_limit: float,
    seed: int,
    db: Path | None = None,
    client: Any = None,
    workers: int | None = None,
    engine: str | None = None,
    progress: bool = True,
) -> tuple[SweepResult, accord.batch.BatchResult]:
    """Run every solver on ``runs`` graphs per outlier ratio, as a batch of :mod:`accord.batch`.

    The jobs run on the local pool (``workers`` processes) or a Dask cluster (``client``, or
    ``engine="dask"`` for a LocalCluster); their results go into the store ``db`` (default: a
    temporary one), so a rerun with the same ``db`` and settings only runs what is missing.
    """
    import tempfile

    if "exact" not in solvers:
        solvers = ["exact", *solvers]
    with tempfile.TemporaryDirectory(prefix="accord-bunny-") as tmp:
        store = Path(tmp, "bunny.sqlite") if db is None else db
        folder = store.with_name(store.name + ".graphs")
        jobs, inliers, density = sweep_jobs(
            bunny,
            eps,
            folder,
            ratios=ratios,
            runs=runs,
            solvers=solvers,
            time_limit=time_limit,
            seed=seed,
        )
        cpu_start = time.process_time()
        batch = accord.batch.run(
            jobs, store, client=client, workers=workers, engine=engine, progress=progress
        )
        driver_cpu = time.process_time() - cpu_start
        rows = {r["job_id"]: r for r in accord.batch.results(store, [j.id for j in jobs])}
    shape = (len(ratios), runs)
    res = SweepResult(
        ratios=ratios,
        runs=runs,
        solvers=solvers,
        eps=eps,
        omega=np.zeros(shape, dtype=np.int64),
        inliers=inliers,
        density=density,
        sizes={s: np.zeros(shape, dtype=np.int64) for s in solvers},
        seconds={s: np.zeros(shape) for s in solvers},
        cpu={s: np.zeros(shape) for s in solvers},
        timeouts=dict.fromkeys(solvers, 0),
    )
    cpu_jobs = 0.0
    for i, job in enumerate(jobs):
        k, run = divmod(i, runs)
        row = rows[job.id]
        if row["status"] != "ok":
            raise accord.InternalError(f"{job.id}: {row['error']}")
        cpu_jobs += row["cpu_seconds"]
        for s, clique in zip(solvers, row["result"]["cliques"]):
            res.sizes[s][k, run] = clique["size"]
            res.seconds[s][k, run] = clique["seconds"]
            res.cpu[s][k, run] = row["timings"][f"{s}.cpu"]
            res.timeouts[s] += int(clique["timed_out"])
        if not row["metrics"]["exact.optimal"]:
            raise accord.InternalError(
                f"exact did not prove optimality within {time_limit} s ({job.id})"
            )
        res.omega[k, run] = row["metrics"]["exact.size"]
    for k, ratio in enumerate(ratios):
        exact = res.sizes["exact"][k]
        log(
            f"outliers {100 * ratio:4.0f} %: omega {exact.mean():6.1f}, density "
            f"{res.density[k].mean():.3f}, "
            + ", ".join(f"{s} r={np.mean(res.sizes[s][k] / exact):.3f}" for s in solvers)
        )
    res.wall = batch.seconds
    res.cpu_total = cpu_jobs + driver_cpu
    return res, batch


def plot(res: SweepResult, folder: Path, stem: str = "bunny") -> list[Path]:
    """Figs. 3, 4, 5 of the paper as PNGs in ``folder``; returns their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    pct = 100 * np.asarray(res.ratios)
    others = [s for s in res.solvers if s != "exact"]
    paths = []

    fig, ax = plt.subplots(figsize=(9, 4))
    rng = np.random.default_rng(0)
    for i, s in enumerate(others):
        r = res.accuracy(s).ravel()
        ax.scatter(i + rng.uniform(-0.3, 0.3, len(r)), r, s=2, alpha=0.25)
        ax.plot([i - 0.35, i + 0.35], [r.mean()] * 2, color="k", lw=1.5)
    ax.set_xticks(range(len(others)), others, rotation=30, ha="right")
    ax.set_ylabel("accuracy ratio r = ω̂ / ω")
    ax.set_title(
        f"Fig. 3: r of every trial ({res.runs} runs x {len(pct)} outlier ratios; bar: mean)"
    )
    ax.set_ylim(-0.02, 1.05)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    paths.append(folder / f"{stem}_fig3_accuracy_all.png")
    fig.savefig(paths[-1], dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for s in others:
        ax.plot(pct, res.accuracy(s).mean(axis=1), marker=".", label=s)
    ax.set_xlabel("outlier associations (%)")
    ax.set_ylabel("mean accuracy ratio r")
    ax.set_title(f"Fig. 4: mean r over {res.runs} runs")
    ax.set_ylim(min(0.0, ax.get_ylim()[0]), 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    paths.append(folder / f"{stem}_fig4_mean_accuracy.png")
    fig.savefig(paths[-1], dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for s in res.solvers:
        ax.semilogy(pct, 1e3 * res.cpu[s].mean(axis=1), marker=".", label=s)
    ax.set_xlabel("outlier associations (%)")
    ax.set_ylabel("mean CPU time (ms, one thread)")
    ax.set_title(f"Fig. 5: mean runtime over {res.runs} runs")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    paths.append(folder / f"{stem}_fig5_mean_runtime.png")
    fig.savefig(paths[-1], dpi=120)
    plt.close(fig)
    return paths


def report(
    res: SweepResult, header: list[tuple[str, str]], plots: list[Path], out: Path | None
) -> str:
    """The markdown section."""
    pct = [round(100 * r) for r in res.ratios]
    others = [s for s in res.solvers if s != "exact"]
    lines = [
        "## CLIPPER+ Figs. 3-5: Stanford-bunny outlier sweep",
        "",
        *(f"- {k}: {v}" for k, v in header),
        "- protocol: CLIPPER+ (Fathian & Summers 2024) Sec. V-B; "
        f"{POINTS} bunny points (eps = mean NN distance = "
        f"{1e3 * res.eps:.2f} mm), noise U[-eps/2, eps/2] per coordinate, {CLUTTER} clutter "
        f"points in a {CLUTTER_RADIUS:g} m ball, {ASSOCIATIONS} associations, outlier ratio "
        f"{pct[0]}-{pct[-1]} % ({len(pct)} ratios), {res.runs} Monte Carlo runs each; "
        "consistency threshold eps; ground truth omega from `exact`; every solver with one "
        "thread; times are CPU time of the process around each solve (the machine is shared, "
        "so wall-clock times are inflated unevenly; both are given), graph construction "
        "excluded",
        f"- the sweep took {fmt_seconds(res.wall)} s wall-clock (this run; jobs found in the "
        f"store excluded), {fmt_seconds(res.cpu_total)} s CPU (every job's worker CPU as "
        f"stored, plus the driver's; graph construction excluded) ({len(pct) * res.runs} graphs "
        f"x {len(res.solvers)} solvers)",
        "",
        "### Accuracy ratio r = omega_hat / omega and runtime, over all runs and ratios",
        "",
    ]
    rows = []
    for s in res.solvers:
        r = res.accuracy(s)
        t = res.cpu[s]
        rows.append(
            [
                s,
                f"{r.mean():.3f}",
                f"{r.min():.3f}",
                f"{100 * np.mean(r == 1):.1f} %",
                f"{1e3 * t.mean():.3g}",
                f"{1e3 * np.median(t):.3g}",
                f"{1e3 * t.max():.3g}",
                f"{1e3 * res.seconds[s].mean():.3g}",
                res.timeouts[s],
            ]
        )
    lines.append(
        md_table(
            [
                "solver",
                "mean r",
                "min r",
                "runs with r = 1",
                "mean CPU ms",
                "median CPU ms",
                "max CPU ms",
                "mean wall ms",
                "timeouts",
            ],
            rows,
        )
    )
    picks = [p for p in (0, 20, 40, 60, 70, 80, 90, 94, 96, 98) if p in pct]
    cols = [pct.index(p) for p in picks]
    lines += ["", "### Mean r at selected outlier ratios (Fig. 4)", ""]
    rows = [
        ["inliers (mean)", *(f"{res.inliers[c].mean():.0f}" for c in cols)],
        ["omega (mean)", *(f"{res.omega[c].mean():.1f}" for c in cols)],
        ["graph density", *(f"{res.density[c].mean():.3f}" for c in cols)],
    ]
    rows += [[s, *(f"{res.accuracy(s)[c].mean():.3f}" for c in cols)] for s in others]
    lines.append(md_table(["outliers", *(f"{p} %" for p in picks)], rows))
    lines += ["", "### Mean CPU time (ms) at selected outlier ratios (Fig. 5)", ""]
    rows = [[s, *(f"{1e3 * res.cpu[s][c].mean():.3g}" for c in cols)] for s in res.solvers]
    lines.append(md_table(["outliers", *(f"{p} %" for p in picks)], rows))
    if plots:
        lines.append("")
        base = out.parent if out is not None else Path.cwd()
        for p in plots:
            try:
                rel = p.resolve().relative_to(base.resolve())
            except ValueError:
                rel = p
            lines.append(f"![{p.stem}]({rel.as_posix()})")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; returns the exit code."""
    p = argparse.ArgumentParser(
        prog="python -m benchmarks.bunny_sweep",
        description="CLIPPER+ Figs. 3-5: the Stanford-bunny outlier sweep "
        "(Fathian & Summers 2024, Sec. V-B).",
    )
    p.add_argument("--data", help="data folder (default $ACCORD_DATA or <repo>/../shared/data)")
    p.add_argument("--quick", action="store_true", help="5 runs, outlier ratios in 10 %% steps")
    p.add_argument("--runs", type=int, help="Monte Carlo runs per ratio (default 50)")
    p.add_argument("--step", type=int, help="outlier-ratio step in %% (default 2)")
    p.add_argument("--solvers", help="comma-separated subset of accord.solvers() (default: all)")
    p.add_argument(
        "--time-limit", type=float, default=10.0, help="seconds per solve (default %(default)s)"
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="-", help="markdown report ('-': stdout)")
    p.add_argument("--plots", help="folder for the PNG figures (default: beside --out)")
    p.add_argument("--no-plots", action="store_true", help="skip the figures (no matplotlib)")
    p.add_argument("--json", type=Path, help="also write the raw sizes and times here")
    p.add_argument(
        "--db",
        type=Path,
        help="accord.batch result store (a rerun resumes from it; default: a temporary one); "
        "the graphs go beside it in DB.graphs/",
    )
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS", help="run the jobs on this Dask cluster")
    where.add_argument("--dask", action="store_true", help="run them on a Dask LocalCluster")
    p.add_argument(
        "--workers", type=int, help="processes of the local pool / LocalCluster (default: cores)"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    args = p.parse_args(argv)
    runs = args.runs if args.runs is not None else (5 if args.quick else 50)
    step = args.step if args.step is not None else (10 if args.quick else 2)
    if runs < 1 or not 1 <= step <= 98 or args.time_limit <= 0:
        p.error("--runs must be >= 1, --step in 1..98 and --time-limit > 0")
    if args.workers is not None and (args.workers < 1 or args.scheduler):
        p.error("--workers must be >= 1 and sizes a local pool or LocalCluster (not --scheduler)")
    available = accord.solvers()
    solvers = available if args.solvers is None else args.solvers.split(",")
    unknown = [s for s in solvers if s not in available]
    if unknown:
        p.error(f"unknown solver(s) {unknown}; choose from {available}")
    ratios = [k / 100 for k in range(0, 99, step)]
    command = shlex.join(["python", "-m", "benchmarks.bunny_sweep", *(argv or sys.argv[1:])])
    try:
        root = data_dir(args.data)
        bunny, eps = load_bunny(root, args.seed)
    except DataMissingError as e:
        print(f"benchmarks.bunny_sweep: {e}", file=sys.stderr)
        return 2
    header = machine_info(command)
    log(f"bunny sweep: {len(ratios)} ratios x {runs} runs x {solvers}, eps {1e3 * eps:.2f} mm")
    res, batch = run_sweep(
        bunny,
        eps,
        ratios=ratios,
        runs=runs,
        solvers=list(solvers),
        time_limit=args.time_limit,
        seed=args.seed,
        db=args.db,
        client=args.scheduler,
        workers=args.workers,
        engine="dask" if args.dask or args.scheduler else "local",
        progress=not args.quiet,
    )
    header.append(
        (
            "settings",
            f"outlier ratios {ratios[0]:.2f}-{ratios[-1]:.2f} step {step} %, {runs} runs, "
            f"solvers {', '.join(res.solvers)}, time limit {args.time_limit:g} s, seed "
            f"{args.seed}, one solver thread",
        )
    )
    if args.dask or args.scheduler:
        header.append(
            (
                "note",
                "on a Dask worker the CPU time around a solve also counts the worker's own "
                "threads (event loop, heartbeats), which inflates the smallest times",
            )
        )
    store = f"`{args.db}`" if args.db is not None else "a temporary store (no resume)"
    header.append(
        (
            "run through accord.batch",
            f"{batch.jobs} jobs (one per graph) on {batch.engine}, {batch.ran} run now, "
            f"{batch.skipped} found in {store}",
        )
    )
    out = None if args.out == "-" else Path(args.out)
    plots: list[Path] = []
    if not args.no_plots:
        folder = Path(args.plots) if args.plots else (out.parent if out else Path.cwd())
        plots = plot(res, folder)
    text = report(res, header, plots, out)
    if out is None:
        print(text)
    else:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8")
        log(f"wrote {out}")
    if args.json:
        args.json.write_text(json.dumps(res.to_json()), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
