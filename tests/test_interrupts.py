"""Ctrl-C (SIGINT) stops long calls: ``KeyboardInterrupt`` in Python, exit 130 in the CLI.

Each test runs the long call in a child process and signals it once the call has started.
The calls would take many seconds to minutes uninterrupted (an exact maximum clique of a
dense random graph of 300 vertices, a consistency graph of 60,000 associations, normals and
FPFH of 400,000 points on one thread), so a child that reports the interrupt was stopped by
the signal, not by finishing.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest

import accord

pytestmark = pytest.mark.skipif(os.name != "posix", reason="sends SIGINT to a child process")

#: A graph no exact solver finishes in minutes: G(300, 0.9), seed 1 (ω is about 50).
HARD_GRAPH = """
import numpy as np, accord
rng = np.random.default_rng(1)
a = rng.random((300, 300)) < 0.9
a = np.triu(a, 1)
g = accord.Graph.from_dense(a | a.T)
"""

#: Runs ``call``, printing "ready" before and how it ended after (the parent signals on "ready").
ATTEMPT = """
def attempt(what, call):
    print("ready", what, flush=True)
    try:
        call()
        print("finished", what, flush=True)
    except KeyboardInterrupt:
        print("interrupted", what, flush=True)
"""

CHILD = (
    HARD_GRAPH
    + ATTEMPT
    + """
import sys, time

for solver in [s for s in accord.solvers() if accord.solver_is_exact(s)]:
    attempt(solver, lambda: accord.max_clique(g, solver=solver))
pts = np.random.default_rng(2).random((60000, 3))
attempt("graph", lambda: accord.consistency_graph(pts, pts[::-1], 1e-4, threads=1))
cloud = np.random.default_rng(3).random((400000, 3))
attempt("normals", lambda: accord.estimate_normals(cloud, k=30, threads=1))
up = np.tile([0.0, 0.0, 1.0], (len(cloud), 1))
attempt("fpfh", lambda: accord.fpfh(cloud, up, radius=0.03, threads=1))
print("done", flush=True)
"""
)


def _interrupt_each(p: subprocess.Popen[str], delay: float = 1.0) -> list[tuple[str, float]]:
    """Sends SIGINT ``delay`` s after each "ready" line of ``p``; returns each outcome line
    and the seconds from the signal to it."""
    assert p.stdout is not None
    outcomes = []
    for line in p.stdout:
        if line.startswith("ready"):
            time.sleep(delay)
            sent = time.perf_counter()
            p.send_signal(signal.SIGINT)
            outcome = p.stdout.readline().strip()
            outcomes.append((outcome, time.perf_counter() - sent))
        elif line.startswith("done"):
            break
    return outcomes


def test_ctrl_c_stops_every_exact_solver_the_graph_build_and_the_features() -> None:
    p = subprocess.Popen(
        [sys.executable, "-c", CHILD], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    # a child that ignores the signals would block the reads below for minutes
    watchdog = threading.Timer(120.0, p.kill)
    watchdog.start()
    try:
        outcomes = _interrupt_each(p)
        _, err = p.communicate(timeout=60)
    finally:
        watchdog.cancel()
        p.kill()
    assert p.returncode == 0, err
    assert "PanicException" not in err and "Traceback" not in err, err
    names = [s for s in accord.solvers() if accord.solver_is_exact(s)]
    names += ["graph", "normals", "fpfh"]
    assert [o for o, _ in outcomes] == [f"interrupted {n}" for n in names], outcomes
    # hang detection only: the uninterrupted calls take minutes (measured latency: ~50 ms)
    assert all(seconds < 10.0 for _, seconds in outcomes), outcomes


#: Reading, refining and matching, each on inputs that take many seconds uninterrupted on
#: one thread: a gzip "bomb" (300 members of 1 MiB of ``e 1 2`` lines, 2 MB on disk, 300 MiB
#: of text), a 150 MB xyz file, ICP of 3 M source points, RANSAC and GNC on 300,000 random
#: pairs, and brute-force matching of 20,000 by 20,000 FPFH-wide descriptors.
CHILD_IO = (
    ATTEMPT
    + """
import gzip, sys, numpy as np, accord
d = sys.argv[1]
member = gzip.compress(b"e 1 2\\n" * ((1 << 20) // 6), 1)
with open(d + "/bomb.clq.gz", "wb") as f:
    f.write(gzip.compress(b"p edge 2 1\\n") + member * 300)
with open(d + "/big.xyz", "wb") as f:
    f.write(b"0.125 0.25 0.5\\n" * 10_000_000)
rng = np.random.default_rng(0)
src, tgt = rng.random((3_000_000, 3)), rng.random((100_000, 3))
a, b = rng.random((300_000, 3)), rng.random((300_000, 3))
da, db = rng.random((20_000, 33)), rng.random((20_000, 33))

attempt("read_graph", lambda: accord.read_graph(d + "/bomb.clq.gz"))
attempt("read_point_cloud", lambda: accord.read_point_cloud(d + "/big.xyz"))
attempt("icp", lambda: accord.refine_icp(src, tgt, max_distance=1.0, threads=1, max_iterations=1000,
                                        rotation_tolerance=0.0, translation_tolerance=0.0))
attempt("ransac", lambda: accord.ransac(a, b, inlier_threshold=1e-4, precheck=False))
attempt("gnc", lambda: accord.refine_gnc(a, b, noise_bound=1e-3, max_iterations=100_000,
                                        gnc_factor=1.0001, cost_threshold=0.0))
attempt("match_features", lambda: accord.match_features(da, db, method="brute", threads=1))
print("done", flush=True)
"""
)


def test_ctrl_c_stops_the_readers_icp_ransac_gnc_and_descriptor_matching(tmp_path: Path) -> None:
    p = subprocess.Popen(
        [sys.executable, "-c", CHILD_IO, str(tmp_path)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    watchdog = threading.Timer(120.0, p.kill)
    watchdog.start()
    try:
        outcomes = _interrupt_each(p, delay=0.3)
        _, err = p.communicate(timeout=60)
    finally:
        watchdog.cancel()
        p.kill()
    assert p.returncode == 0, err
    assert "PanicException" not in err and "Traceback" not in err, err
    names = ["read_graph", "read_point_cloud", "icp", "ransac", "gnc", "match_features"]
    assert [o for o, _ in outcomes] == [f"interrupted {n}" for n in names], outcomes
    assert all(seconds < 10.0 for _, seconds in outcomes), outcomes  # hang detection only


def _wait_for_worker(pid: int, timeout: float = 60.0) -> None:
    """Waits until process ``pid`` runs a core call: the binding's worker thread exists."""
    tasks = Path(f"/proc/{pid}/task")
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        for comm in tasks.glob("*/comm"):
            try:
                if comm.read_text().strip() == "accord-call":
                    return
            except OSError:  # the thread ended meanwhile
                pass
        time.sleep(0.05)
    raise AssertionError(f"no core call started in process {pid} within {timeout} s")


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs Linux /proc")
def test_ctrl_c_in_the_cli_is_exit_130_and_one_line(tmp_path: Path) -> None:
    path = tmp_path / "hard.clq"
    subprocess.run(
        [sys.executable, "-c", HARD_GRAPH + f"accord.write_graph(g, {str(path)!r})"], check=True
    )
    p = subprocess.Popen(
        [sys.executable, "-m", "accord", "maxclique", str(path)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        _wait_for_worker(p.pid)
        time.sleep(0.5)
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=30)
    finally:
        p.kill()
    assert (p.returncode, out, err) == (130, "", "accord: interrupted\n")


START_UP = """
import importlib.abc, sys

class CtrlCOnImport(importlib.abc.MetaPathFinder):
    # A Ctrl-C that lands while the command imports what it needs (the slow part of the
    # start-up: the command's modules, numpy).
    def find_spec(self, name, path, target=None):
        if name in ("numpy", "accord.graph", "accord.io", "accord.clique"):
            raise KeyboardInterrupt
        return None

# what the `accord` console script does
from accord.cli import main
sys.meta_path.insert(0, CtrlCOnImport())
sys.exit(main(["maxclique", "no-such-file.clq"]))
"""


def test_ctrl_c_during_start_up_is_one_line() -> None:
    # The command imports its modules inside main (accord.cli itself imports no numpy), so a
    # Ctrl-C there is one line; `import accord.cli` itself is covered by accord._entry (below).
    p = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(START_UP)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert (p.returncode, p.stdout, p.stderr) == (130, "", "accord: interrupted\n")


ENTRY = """
import importlib.abc, sys, time

class SlowImport(importlib.abc.MetaPathFinder):
    # the command line's own modules take long to import (a cold disk, say)
    def find_spec(self, name, path, target=None):
        if name == "accord.cli":
            print("importing", flush=True)
            time.sleep(30)
        return None

sys.meta_path.insert(0, SlowImport())
sys.argv = ["accord", "solvers"]
from accord._entry import main  # what the `accord` console script runs
sys.exit(main())
"""


def test_ctrl_c_while_the_command_line_is_imported_is_one_line() -> None:
    # a real SIGINT while `accord.cli` is being imported, before its main() runs
    p = subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(ENTRY)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert p.stdout is not None
        assert p.stdout.readline() == "importing\n"
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=20)
    finally:
        p.kill()
    assert (p.returncode, out, err) == (130, "", "accord: interrupted\n")


def test_the_console_script_and_python_m_accord_go_through_the_entry_point() -> None:
    project = (Path(__file__).parents[1] / "pyproject.toml").read_text()
    assert '\naccord = "accord._entry:main"\n' in project
    main = (Path(__file__).parents[1] / "python" / "accord" / "__main__.py").read_text()
    assert "from accord._entry import main" in main


def _medium_graphs() -> list[accord.Graph]:
    import numpy as np

    out = []
    for seed in range(8):
        rng = np.random.default_rng(seed)
        a = np.triu(rng.random((60, 60)) < 0.5, 1)
        out.append(accord.Graph.from_dense(a | a.T))
    return out


def test_calls_from_several_python_threads_at_once() -> None:
    # each call runs on a worker thread of the binding; overlapping calls get their own
    graphs = _medium_graphs()
    serial = [accord.max_clique(g).vertices.tolist() for g in graphs]
    results: dict[int, list[int]] = {}

    def solve(i: int) -> None:
        results[i] = accord.max_clique(graphs[i]).vertices.tolist()

    threads = [threading.Thread(target=solve, args=(i,)) for i in range(len(graphs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert [results[i] for i in range(len(graphs))] == serial
