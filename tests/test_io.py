from __future__ import annotations

import json
import warnings
from pathlib import Path

import pytest

import accord
from conftest import random_graph
from test_cli import one_line_error, run


@pytest.mark.parametrize("name", ["g.clq", "g.mtx", "g.txt", "g.clq.gz", "g.mtx.gz", "g.txt.gz"])
def test_round_trip(tmp_path: Path, name: str) -> None:
    g = random_graph(25, 0.3, seed=4)
    path = tmp_path / name
    accord.write_graph(g, path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert accord.read_graph(path) == g
        assert accord.read_graph(str(path)) == g


def test_explicit_format(tmp_path: Path) -> None:
    g = random_graph(10, 0.5, seed=1)
    path = tmp_path / "graph.data"
    with pytest.raises(accord.GraphFormatError, match="pass format="):
        accord.write_graph(g, path)
    accord.write_graph(g, path, format="dimacs")
    assert accord.read_graph(path, format="dimacs") == g
    assert accord.read_graph(path) == g  # sniffed from the content
    with pytest.raises(accord.GraphFormatError, match="unknown graph format"):
        accord.read_graph(path, format="xml")


def test_malformed_file_names_file_and_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.clq"
    path.write_text("c comment\np edge 3 2\ne 1 2\ne 2 x\n")
    with pytest.raises(accord.GraphFormatError) as info:
        accord.read_graph(path)
    assert f"{path}:4:" in str(info.value)
    assert isinstance(info.value, ValueError)


def test_missing_file_is_an_oserror(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError) as info:
        accord.read_graph(tmp_path / "nope.clq")
    assert info.value.filename == str(tmp_path / "nope.clq")


def test_reader_warnings_use_graph_format_warning(tmp_path: Path) -> None:
    path = tmp_path / "count.clq"
    path.write_text("p edge 3 5\ne 1 2\ne 2 3\n")
    with pytest.warns(accord.GraphFormatWarning):
        g = accord.read_graph(path)
    assert g.m == 2


def test_cli_maxclique_json_matches_api(tmp_path: Path) -> None:
    g, _ = accord.random_consistency_graph(200, inlier_ratio=0.1, seed=5)
    path = tmp_path / "g.mtx"
    accord.write_graph(g, path)
    for solver in accord.solvers():
        p = run("maxclique", str(path), "--solver", solver, "--json", "--threads", "1")
        assert p.returncode == 0, p.stderr
        out = json.loads(p.stdout)
        r = accord.max_clique(g, solver)
        assert (out["n"], out["m"], out["solver"]) == (g.n, g.m, solver)
        assert out["vertices"] == r.vertices.tolist() and out["size"] == r.size
        assert out["optimal"] == r.optimal and out["upper_bound"] == r.upper_bound
        assert isinstance(out["seconds"], float)
    human = run("maxclique", str(path), "--solver", "greedy")
    assert human.returncode == 0 and "clique of size" in human.stdout
    cores = json.loads(run("cores", str(path), "--json").stdout)
    assert cores["degeneracy"] == accord.core_decomposition(g).degeneracy
    assert sum(cores["core_histogram"].values()) == g.n


def test_cli_settings(tmp_path: Path) -> None:
    path = tmp_path / "g.clq"
    accord.write_graph(random_graph(12, 0.5, seed=3), path)
    exact = [s for s in accord.solvers() if accord.solver_is_exact(s)]
    for solver in exact:
        for key, value in accord.solver_settings(solver).items():
            text = json.dumps(value)
            p = run("maxclique", str(path), "--solver", solver, "--set", f"{key}={text}", "--json")
            assert p.returncode == 0, p.stderr
    line = one_line_error(run("maxclique", str(path), "--solver", "greedy", "--set", "zz=1"))
    assert "no setting" in line


def test_cli_bad_inputs(tmp_path: Path) -> None:
    bad = tmp_path / "bad.clq"
    bad.write_text("p edge 3 2\ne 1 9\n")
    assert f"{bad}:2:" in one_line_error(run("maxclique", str(bad), "--json"))
    missing = tmp_path / "nope.clq"
    assert str(missing) in one_line_error(run("maxclique", str(missing)))
    good = tmp_path / "good.clq"
    good.write_text("p edge 2 1\ne 1 2\n")
    assert "unknown solver" in one_line_error(run("maxclique", str(good), "--solver", "nope"))
    assert "time_limit" in one_line_error(run("maxclique", str(good), "--time-limit", "-1"))
    assert "unknown graph format" in one_line_error(run("cores", str(good), "--format", "x"))


def test_keller4(data_dir: Path) -> None:
    g = accord.read_graph(data_dir / "dimacs" / "keller4.clq")
    assert (g.n, g.m) == (171, 9435)
    r = accord.max_clique(g, solver="greedy")
    assert accord.is_clique(g, r.vertices) and r.size >= 1


def test_hostile_headers_are_problem_too_large_errors(tmp_path: Path) -> None:
    # issue 12: a few bytes used to abort the interpreter (exit 134) or cost gigabytes
    cases = {
        "h.clq": "p edge 4000000000 1\ne 1 2\n",
        "big.clq": "p edge 100000000 1\ne 1 2\n",
        "h.mtx": (
            "%%MatrixMarket matrix coordinate pattern symmetric\n4000000000 4000000000 1\n1 2\n"
        ),
        "ids.txt": "0 1\n1 3999999999\n",
    }
    for name, text in cases.items():
        path = tmp_path / name
        path.write_text(text)
        with pytest.raises(accord.ProblemTooLargeError) as info:
            accord.read_graph(path)
        assert str(info.value).startswith(str(path)), info.value
        assert isinstance(info.value, ValueError)
    line = one_line_error(run("maxclique", str(tmp_path / "h.clq"), "--json"))
    assert "header declares 4000000000 vertices; the file holds 1 edge(s)" in line
    line = one_line_error(run("cores", str(tmp_path / "ids.txt")))
    assert "renumber" in line


def test_gzip_bomb_of_one_repeated_edge_reads_as_one_edge(tmp_path: Path) -> None:
    import gzip

    path = tmp_path / "bomb.clq.gz"
    copies = 200_000
    path.write_bytes(gzip.compress(f"p edge 2 {copies}\n".encode() + b"e 1 2\n" * copies))
    with pytest.warns(accord.GraphFormatWarning, match=f"merged {copies - 1} duplicate"):
        g = accord.read_graph(path)
    assert (g.n, g.m) == (2, 1)


def test_from_edges_with_an_absurd_vertex_count_raises() -> None:
    # 32 GB of offsets: refused by the allocator, raised as an exception (was an abort)
    with pytest.raises(accord.ProblemTooLargeError, match="not enough memory"):
        accord.Graph.from_edges(4_000_000_000, [])
