"""benchmarks.frontier: a measured row per graph, quoted columns kept apart, runs merged."""

from __future__ import annotations

from pathlib import Path

from benchmarks import frontier


def test_frontier_rows_and_combine(data_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "a.md"
    args = ["--data", str(data_dir), "--graphs", "C125.9,p_hat700-2,nonexistent"]
    assert frontier.main([*args, "--runs", "1", "--no-two-threads", "--out", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    assert "quoted: CliSAT s" in text and "CliSAT appendix Table 1" in text
    rows = {r[0]: r for _, rows in frontier._tables(text) for r in rows}
    assert set(rows) == {"C125.9", "p_hat700-2"}
    assert "Not in the data folder, not run: nonexistent." in text
    head = frontier.HEADERS
    c125 = dict(zip(head, rows["C125.9"]))
    assert c125["ω"] == "34" and "(1 run)" in c125["new t=1: CPU / wall s"]
    old, new = c125["nodes old / new"].split(" / ")
    assert old == new  # C125.9 finishes within the probe: the same search
    assert dict(zip(head, rows["p_hat700-2"]))["quoted: CliSAT s"] == "0.3"
    merged = frontier.combine([out], [out], "cmd")
    tables = frontier._tables(merged)
    assert [len(rows) for _, rows in tables] == [2, 2]
    assert tables[0][1][0][0] == "p_hat700-2"  # issue 18's order
    assert "Merged by `cmd`" in merged
