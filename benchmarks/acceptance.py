"""Accept or reject as precision and recall (issue 13 §2): true pairs and unrelated pairs.

(a) Every true pair in the data folder, which must be accepted and correct:

* the 8 Stanford bunny scan pairs of ``fpfh_correspondences/`` (voxel 3 mm) and the
  ``lidar_small_gicp`` pair (voxel 0.3 m), as in ``benchmarks.registration``;
* the 30 FGR synthetic pairs and the 3 3DMatch fragment pairs, with default settings;
* the 3DMatch correspondence set (5,678 associations) at τ = 0.05 and 0.10 m.

(b) Unrelated pairs built from the same data, which must be rejected. A pair counts only
when it provably shares no surface: different 3DMatch scenes (different buildings), a
LiDAR street scan against an indoor fragment or an object scan, an object scan (bunny, FGR
model) against an indoor fragment or a street, each scaled about its sensor origin to the
bounding-box diagonal of the other; a scan against the mirror image of itself or of its
partner (no rigid motion maps a cloud onto its reflection, whatever planar parts they
share); uniform random clouds in the other cloud's bounding box; and correspondence sets
whose targets are shuffled (the 3DMatch set, Open3D's FPFH sets, and the association sets
of every true cloud pair above), mirrored or drawn at random. Two FGR pairs are never paired
with each other (they reuse models), nor an FGR model with the bunny (it may be one of them).

A pair whose registration raises :class:`accord.RegistrationError` (fewer than 3
consistent associations: no transform at all) counts as rejected, and is listed as such.

Run ``python -m benchmarks.acceptance [--out bench-results/acceptance.md]``; the PNG of the
confidence histograms is written beside the report.
"""

from __future__ import annotations

import argparse
import shlex
import statistics
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

import accord
from accord.acceptance import ALPHA

from ._common import DataMissingError, data_dir, log, machine_info, md_table, require
from .registration import BUNNY_PAIRS

__all__ = ["main", "run"]

Points = npt.NDArray[np.float64]
#: The group of true pairs registered from Open3D's correspondence sets (reported apart).
GIVEN = "Open3D FPFH sets (given)"


@dataclass
class Outcome:
    """One registration's decision and, for a true pair, whether its transform is right."""

    group: str
    name: str
    true_pair: bool
    accepted: bool
    confidence: float
    p_value: float
    agreeing: int
    needed: int
    correct: bool | None
    reason: str
    seconds: float
    accept_seconds: float


def _scene(name: str) -> str:
    """A short name of a 3DMatch scene folder: ``redkitchen``, ``home_at``, ``hotel_umd``."""
    parts = name.split("-")
    return parts[1] if parts[0] == "sun3d" and len(parts) > 1 else parts[-1]


def _extent(p: Points) -> float:
    return float(np.linalg.norm(p.max(axis=0) - p.min(axis=0)))


def _scaled(p: Points, ref: Points) -> Points:
    """``p`` scaled about its sensor origin to the bounding-box diagonal of ``ref``."""
    out: Points = p * (_extent(ref) / _extent(p))
    return out


def _mirror(p: Points) -> Points:
    out: Points = p * np.array([-1.0, 1.0, 1.0])
    return out


def _outcome(
    group: str,
    name: str,
    true_pair: bool,
    fn: Callable[[], accord.Registration],
    check: Callable[[npt.NDArray[np.float64]], bool] | None,
) -> Outcome:
    t0 = time.perf_counter()
    try:
        r = fn()
    except accord.RegistrationError as e:
        return Outcome(
            group, name, true_pair, False, 0.0, 1.0, 0, 0, False if true_pair else None,
            f"error: {e}", time.perf_counter() - t0, 0.0,
        )  # fmt: skip
    a = r.acceptance
    assert a is not None
    return Outcome(
        group,
        name,
        true_pair,
        r.accepted,
        r.confidence,
        a.p_value,
        a.agreeing,
        a.needed,
        None if check is None else check(r.T_target_source),
        r.reason,
        r.timings["total"],
        a.seconds,
    )


class _Data:
    def __init__(self, root: Path) -> None:
        self.reg = root / "registration"
        self._cache: dict[Path, Points] = {}

    def cloud(self, path: Path) -> Points:
        if path not in self._cache:
            self._cache[path] = np.asarray(accord.read_point_cloud(require(path)).points)
        return self._cache[path]

    def bunny(self, scan: str) -> Points:
        return self.cloud(self.reg / "stanford_bunny_scans" / f"{scan}.ply")

    def lidar(self, which: str) -> Points:
        return self.cloud(self.reg / "lidar_small_gicp" / f"{which}.ply")

    def fgr(self, pair: str, k: int) -> Points:
        return self.cloud(self.reg / "fgr_synthetic" / pair / f"Depth_000{k}.ply")

    def fgr_pairs(self) -> list[str]:
        pairs = sorted(p.name for p in (self.reg / "fgr_synthetic").glob("noise*_*") if p.is_dir())
        if not pairs:
            raise DataMissingError(f"no FGR pairs in {self.reg / 'fgr_synthetic'}")
        return pairs

    def fragment_pairs(self) -> list[tuple[str, Path, Path, Path]]:
        """(scene, source = cloud_bin_j, target = cloud_bin_i, gt_i_j) per scene."""
        out = []
        for scene in sorted(p for p in (self.reg / "3dmatch_fragments").iterdir() if p.is_dir()):
            for gt in sorted(scene.glob("gt_*_*.txt")):
                i, j = gt.stem.split("_")[1:]
                out.append(
                    (scene.name, scene / f"cloud_bin_{j}.ply", scene / f"cloud_bin_{i}.ply", gt)
                )
        if not out:
            raise DataMissingError(f"no 3DMatch fragment pairs in {self.reg / '3dmatch_fragments'}")
        return out

    def fragments(self) -> list[tuple[str, Points]]:
        """Every fragment cloud as (scene, points), two per scene."""
        out = []
        for scene, s, t, _ in self.fragment_pairs():
            out += [(scene, self.cloud(s)), (scene, self.cloud(t))]
        return out

    def corr3dm(self) -> tuple[Points, Points, Points]:
        d = self.reg / "3dmatch_mac_correspondences"
        c = np.loadtxt(require(d / "corr_data.txt"))
        return c[:, :3], c[:, 3:6], np.loadtxt(require(d / "GTmat.txt"))

    def open3d_sets(self) -> Iterator[tuple[str, Points, Points, float]]:
        d = self.reg / "fpfh_correspondences"
        for s, t in BUNNY_PAIRS:
            rows = np.loadtxt(require(d / f"bunny_{s}_to_{t}.txt"))
            yield f"{s}→{t}", rows[:, :3], rows[:, 3:6], 0.003
        rows = np.loadtxt(require(d / "small_gicp_LiDAR_pair.txt"))
        yield "LiDAR", rows[:, :3], rows[:, 3:6], 0.3


def _fgr_check(gt: Points, target: Points) -> Callable[[Points], bool]:
    diag = _extent(target)

    def ok(T: Points) -> bool:
        return accord.registration_success(T, gt, max_rotation_deg=5.0, max_translation=0.05 * diag)

    return ok


def _preset(gt: Points, preset: str) -> Callable[[Points], bool]:
    return lambda T: accord.registration_success(T, gt, preset)


def _gt_name(name: str) -> str:
    if name == "LiDAR":
        return "small_gicp_LiDAR_pair.T_gt.txt"
    s, t = name.split("→")
    return f"bunny_{s}_to_{t}.T_gt.txt"


def _fgr_gt(path: Path) -> Points:
    lines = path.read_text(encoding="utf-8").split("\n")
    return np.array([[float(x) for x in ln.split()] for ln in lines[1:5]])


def true_pairs(d: _Data) -> tuple[list[Outcome], list[tuple[str, Points, Points, float]]]:
    """Every true pair, and the association sets of the cloud pairs (for shuffled nulls)."""
    out: list[Outcome] = []
    assoc: list[tuple[str, Points, Points, float]] = []

    def cloud_pair(
        group: str, name: str, s: Points, t: Points, check: Any, voxel: float | None
    ) -> None:
        log(f"true: {name}")
        keep: list[accord.Registration] = []

        def fn() -> accord.Registration:
            r = accord.register(s, t, voxel=voxel)
            keep.append(r)
            return r

        out.append(_outcome(group, name, True, fn, check))
        if keep:
            r = keep[0]
            c = r.correspondences
            assoc.append((name, r.source_points[c[:, 0]], r.target_points[c[:, 1]], r.noise_bound))

    reg = d.reg
    for s, t in BUNNY_PAIRS:
        gt = np.loadtxt(require(reg / "fpfh_correspondences" / f"bunny_{s}_to_{t}.T_gt.txt"))
        cloud_pair("bunny scans", f"{s}→{t}", d.bunny(s), d.bunny(t), _preset(gt, "bunny"), 0.003)
    gt = np.loadtxt(require(reg / "lidar_small_gicp" / "T_target_source.txt"))
    cloud_pair(
        "LiDAR", "small_gicp pair", d.lidar("source"), d.lidar("target"), _preset(gt, "lidar"), 0.3
    )
    for scene, sp, tp, gtp in d.fragment_pairs():
        name = f"{_scene(scene)} {sp.stem[10:]}→{tp.stem[10:]}"
        cloud_pair(
            "3DMatch fragments",
            name,
            d.cloud(sp),
            d.cloud(tp),
            _preset(np.loadtxt(gtp), "3dmatch"),
            None,
        )
    for pair in d.fgr_pairs():
        gt = _fgr_gt(require(reg / "fgr_synthetic" / pair / "gt.log"))
        tgt = d.fgr(pair, 0)
        cloud_pair("FGR synthetic", pair, d.fgr(pair, 1), tgt, _fgr_check(gt, tgt), None)
    for name, sg, tg, beta in d.open3d_sets():
        gt = np.loadtxt(require(reg / "fpfh_correspondences" / _gt_name(name)))
        preset = "lidar" if name == "LiDAR" else "bunny"
        out.append(
            _outcome(
                GIVEN,
                name,
                True,
                lambda sg=sg, tg=tg, beta=beta: accord.register_correspondences(sg, tg, beta),  # type: ignore[misc]
                _preset(gt, preset),
            )
        )
    src, dst, gt = d.corr3dm()
    for tau in (0.05, 0.10):
        log(f"true: 3DMatch correspondences τ = {tau}")
        out.append(
            _outcome(
                "3DMatch correspondence set",
                f"τ = {tau:.2f}",
                True,
                lambda tau=tau: accord.register_correspondences(src, dst, tau),  # type: ignore[misc]
                _preset(gt, "3dmatch"),
            )
        )
    return out, assoc


def unrelated_pairs(
    d: _Data, assoc: list[tuple[str, Points, Points, float]], seed: int = 2026
) -> list[Outcome]:
    """At least 200 pairs that share no surface (see the module docs)."""
    rng = np.random.default_rng(seed)
    out: list[Outcome] = []

    def cloud(group: str, name: str, s: Points, t: Points, voxel: float | None = None) -> None:
        log(f"unrelated: {group}: {name}")
        out.append(_outcome(group, name, False, lambda: accord.register(s, t, voxel=voxel), None))

    def corr(group: str, name: str, s: Points, t: Points, beta: float) -> None:
        out.append(
            _outcome(group, name, False, lambda: accord.register_correspondences(s, t, beta), None)
        )

    frags = d.fragments()
    short = [f"{_scene(sc)}{i % 2}" for i, (sc, _) in enumerate(frags)]
    # different 3DMatch scenes: every ordered pair of fragments from different buildings
    for i, (si, pi) in enumerate(frags):
        for j, (sj, pj) in enumerate(frags):
            if si != sj:
                cloud("3DMatch, different scenes", f"{short[i]}→{short[j]}", pi, pj)
    lidars = [("LiDAR src", d.lidar("source")), ("LiDAR tgt", d.lidar("target"))]
    # a street against an indoor fragment, scaled to the fragment (and the other way)
    for i, (fname, f) in enumerate(zip(short, (p for _, p in frags))):
        for j, (lname, lp) in enumerate(lidars):
            if (i + j) % 2 == 0:
                cloud("LiDAR vs 3DMatch (scaled)", f"{lname}→{fname}", _scaled(lp, f), f)
            else:
                cloud("LiDAR vs 3DMatch (scaled)", f"{fname}→{lname}", _scaled(f, lp), lp)
    scans = ["bun000", "bun045", "bun090", "bun180", "bun270", "bun315", "chin", "top3"]
    for i, scan in enumerate(scans):
        b = d.bunny(scan)
        fname, f = short[i % len(frags)], frags[i % len(frags)][1]
        if i % 2 == 0:
            cloud("bunny vs 3DMatch (scaled)", f"{scan}→{fname}", _scaled(b, f), f)
        else:
            cloud("bunny vs 3DMatch (scaled)", f"{fname}→{scan}", _scaled(f, b), b)
        lname, lp = lidars[i % 2]
        if i % 2 == 0:
            cloud("bunny vs LiDAR (scaled)", f"{lname}→{scan}", _scaled(lp, b), b)
        else:
            cloud("bunny vs LiDAR (scaled)", f"{scan}→{lname}", _scaled(b, lp), lp)
    fgr = [p for p in d.fgr_pairs() if p.startswith("noise1")]
    for i, pair in enumerate(fgr):
        m = d.fgr(pair, i % 2)
        fname, f = short[i % len(frags)], frags[i % len(frags)][1]
        if i % 2 == 0:
            cloud("FGR model vs 3DMatch (scaled)", f"{pair}→{fname}", _scaled(m, f), f)
        else:
            cloud("FGR model vs 3DMatch (scaled)", f"{fname}→{pair}", _scaled(f, m), m)
    # mirror images: of the scan itself and of the partner of a true pair
    for scan in scans:
        b = d.bunny(scan)
        cloud("mirror image", f"mirrored {scan}→{scan}", _mirror(b), b, 0.003)
    for sa, ta in BUNNY_PAIRS[:4]:
        cloud("mirror image", f"mirrored {sa}→{ta}", _mirror(d.bunny(sa)), d.bunny(ta), 0.003)
    for pair in fgr[:5]:
        cloud("mirror image", f"mirrored FGR {pair}", _mirror(d.fgr(pair, 1)), d.fgr(pair, 0))
    for fname, (_, f) in zip(short[::2], frags[::2]):
        cloud("mirror image", f"mirrored {fname}→{fname}", _mirror(f), f)
    cloud("mirror image", "mirrored LiDAR src→tgt", _mirror(lidars[0][1]), lidars[1][1], 0.3)
    # random clouds in the other cloud's bounding box
    refs = [("bun000", d.bunny("bun000")), (short[0], frags[0][1]), ("LiDAR tgt", lidars[1][1])]
    for rname, ref in refs:
        for k in range(2):
            u = rng.uniform(ref.min(axis=0), ref.max(axis=0), (20000, 3))
            if k == 0:
                cloud("random cloud", f"random→{rname}", u, ref)
            else:
                cloud("random cloud", f"{rname}→random", ref, u)
    log("unrelated: correspondence sets")
    src, dst, _ = d.corr3dm()
    for k in range(10):
        perm = rng.permutation(len(dst))
        tau = 0.05 if k % 2 == 0 else 0.10
        corr("3DMatch set, targets shuffled", f"seed {k}, τ = {tau:.2f}", src, dst[perm], tau)
    for tau in (0.05, 0.10):
        corr("3DMatch set, mirrored", f"τ = {tau:.2f}", _mirror(src), dst, tau)
    for name, s, t, beta in d.open3d_sets():
        for k in range(2):
            corr(
                "Open3D FPFH sets, targets shuffled",
                f"{name} #{k}",
                s,
                t[rng.permutation(len(t))],
                beta,
            )
    for k in range(2):
        for name, s, t, beta in assoc:
            perm = rng.permutation(len(t))
            corr("true pairs' associations, targets shuffled", f"{name} #{k}", s, t[perm], beta)
    for k in range(5):
        lo, hi = src.min(axis=0), src.max(axis=0)
        s = rng.uniform(lo, hi, (2000, 3))
        t = rng.uniform(lo, hi, (2000, 3))
        corr("random correspondences", f"seed {k}", s, t, 0.05)
    return out


def _ms(xs: list[float]) -> str:
    return f"{1e3 * statistics.median(xs):.1f}" if xs else "-"


def _plot(outcomes: list[Outcome], path: Path) -> bool:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    bins = np.linspace(0.0, 1.0, 21)
    for true_pair, label, colour in (
        (True, "true pairs", "tab:green"),
        (False, "unrelated", "tab:red"),
    ):
        c = [o.confidence for o in outcomes if o.true_pair == true_pair]
        axes[0].hist(c, bins=bins, alpha=0.6, label=f"{label} ({len(c)})", color=colour)
        ratio = [o.agreeing / o.needed for o in outcomes if o.true_pair == true_pair and o.needed]
        axes[1].hist(
            np.log2(np.maximum(ratio, 1 / 64)), bins=30, alpha=0.6, label=label, color=colour
        )
    axes[0].set_xlabel("confidence = (1 - p) · p_mirror")
    axes[0].set_ylabel("pairs")
    axes[0].set_yscale("log")
    axes[0].legend()
    axes[1].axvline(0.0, color="k", lw=1)
    axes[1].set_xlabel("log2(agreeing / needed at alpha)")
    axes[1].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def run(data: str | None = None, command: str = "", png: Path | None = None) -> str:
    """Run both sets and return the markdown report."""
    root = data_dir(data)
    d = _Data(root)
    info = machine_info(command)
    t0, c0 = time.perf_counter(), time.process_time()
    every_true, assoc = true_pairs(d)
    unrelated = unrelated_pairs(d, assoc)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    everything = every_true + unrelated
    true = [o for o in every_true if o.group != GIVEN]
    given = [o for o in every_true if o.group == GIVEN]
    false_rej = [o for o in true if not o.accepted]
    wrong = [o for o in every_true if o.accepted and not o.correct]
    false_acc = [o for o in unrelated if o.accepted]
    lines = ["## Registration: accept or reject (precision and recall)", ""]
    lines += [f"- {k}: {v}" for k, v in info]
    lines += [
        f"- run: {wall:.0f} s wall, {cpu:.0f} s CPU (user + sys of this process) for "
        f"{len(everything)} registrations",
        "- model (`accord.acceptance`): the inliers of the transform against the clique "
        "number of the target-permuted consistency graphs (3 seeded permutations, exact "
        "search), extrapolated by the G(m, p_eff) first-moment bound; a mirror check; "
        f"alpha = {ALPHA:g}",
        "",
        f"**True pairs: {len(true) - len(false_rej)}/{len(true)} accepted "
        f"({len(false_rej)} false rejections, rate {len(false_rej) / len(true):.3f}), "
        f"{sum(bool(o.correct) for o in true)}/{len(true)} correct, {len(wrong)} accepted "
        f"but wrong. Unrelated pairs: {len(unrelated) - len(false_acc)}/{len(unrelated)} "
        f"rejected ({len(false_acc)} false acceptances, rate "
        f"{len(false_acc) / len(unrelated):.3f}).**",
        "",
        f"Open3D's mutual-FPFH sets (given correspondences, not required to register: two of "
        f"them hold 6-7 inliers among ~500): {sum(o.accepted for o in given)}/{len(given)} "
        f"accepted ({sum(o.accepted and not o.correct for o in given)} of them wrong); "
        f"{sum(not o.correct and not o.accepted for o in given)} wrong transforms rejected, "
        f"{sum(bool(o.correct) and not o.accepted for o in given)} right ones rejected.",
        "",
    ]
    if png is not None and _plot(everything, png):
        lines += [f"![confidence histograms]({png.name})", ""]
    rows = []
    for group in dict.fromkeys(o.group for o in everything):
        g = [o for o in everything if o.group == group]
        kind = ("true, given" if group == GIVEN else "true") if g[0].true_pair else "unrelated"
        if group == GIVEN:  # the right decision: accept a right transform, reject a wrong one
            good = [o for o in g if o.accepted == bool(o.correct)]
        else:
            good = [o for o in g if o.accepted == o.true_pair and (not o.true_pair or o.correct)]
        errors = sum(o.reason.startswith("error:") for o in g)
        rows.append(
            [
                group,
                kind,
                len(g),
                f"{len(good)}/{len(g)}",
                errors,
                f"{min(o.agreeing for o in g)}-{max(o.agreeing for o in g)}",
                f"{min(o.needed for o in g)}-{max(o.needed for o in g)}",
                f"{min(o.confidence for o in g):.3g}-{max(o.confidence for o in g):.3g}",
                _ms([o.accept_seconds for o in g if o.accept_seconds]),
                _ms([o.seconds for o in g if o.accept_seconds]),
            ]
        )
    lines += [
        "Per group: *as expected* is accepted and correct for true pairs, rejected for "
        "unrelated ones; *no transform* counts pairs whose registration raised "
        "`RegistrationError` (fewer than 3 consistent associations), counted as rejected; "
        "*agreeing* is the statistic k, *needed* the k that alpha requires.",
        "",
        md_table(
            [
                "group",
                "kind",
                "pairs",
                "as expected",
                "no transform",
                "agreeing",
                "needed",
                "confidence",
                "accept ms (median)",
                "registration ms (median)",
            ],
            rows,
        ),
        "",
    ]
    acc = [o.accept_seconds for o in everything if o.accept_seconds]
    tot = [o.seconds for o in everything if o.accept_seconds]
    lines += [
        f"Cost of the accept step: median {_ms(acc)} ms per pair, "
        f"{100 * statistics.median(a / t for a, t in zip(acc, tot)):.1f} % of the "
        "registration's wall time (median over the pairs; under the load above).",
        "",
    ]
    bad = false_rej + wrong + false_acc + [o for o in given if o.correct and not o.accepted]
    if bad:
        lines += ["Failures:", ""]
        lines += [
            f"- {o.group}: {o.name}: {'accepted' if o.accepted else 'rejected'}"
            f"{'' if o.correct is None else (', correct' if o.correct else ', wrong')}"
            f" (k = {o.agreeing}, needed {o.needed}) {o.reason}"
            for o in bad
        ]
        lines.append("")
    closest = sorted(unrelated, key=lambda o: -o.agreeing / max(o.needed, 1))[:5]
    weakest = sorted(true, key=lambda o: o.agreeing / max(o.needed, 1))[:5]
    lines += [
        "Closest calls (k / needed): unrelated "
        + ", ".join(f"{o.name} {o.agreeing}/{o.needed}" for o in closest)
        + "; true "
        + ", ".join(f"{o.name} {o.agreeing}/{o.needed}" for o in weakest)
        + ".",
        "",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Command line: ``python -m benchmarks.acceptance``."""
    ap = argparse.ArgumentParser(prog="python -m benchmarks.acceptance", description=__doc__)
    ap.add_argument("--data", help="data folder (default $ACCORD_DATA or ../shared/data)")
    ap.add_argument("--out", default="-", help="markdown file to write ('-' = stdout)")
    args = ap.parse_args(argv)
    command = shlex.join(["python", "-m", "benchmarks.acceptance", *(argv or sys.argv[1:])])
    png = None if args.out == "-" else Path(args.out).with_name("acceptance.png")
    try:
        report = run(args.data, command, png)
    except DataMissingError as e:
        print(f"benchmarks.acceptance: {e}", file=sys.stderr)
        return 2
    if args.out == "-":
        sys.stdout.write(report)
    else:
        Path(args.out).write_text(report, encoding="utf-8")
        log(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
