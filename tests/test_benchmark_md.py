"""BENCHMARK.md: assembled from bench-results/, one section per benchmark, provenance in each."""

from __future__ import annotations

import re
from pathlib import Path

from benchmarks import assemble

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench-results"
DATE = re.compile(r"\b20\d\d-\d\d-\d\d\b")


def _assembled() -> str:
    return assemble.assemble(RESULTS, "bench-results")


def test_benchmark_md_is_the_assembled_report() -> None:
    # regenerate with `python -m benchmarks.assemble` after changing a report
    assert (ROOT / "BENCHMARK.md").read_text(encoding="utf-8") == _assembled()


def test_every_report_has_a_section() -> None:
    listed = {part.file for section in assemble.SECTIONS for part in section.parts}
    assert {f.name for f in RESULTS.glob("*.md")} == listed


def test_no_duplicate_headings() -> None:
    titles = [t for _, t in assemble.headings(_assembled())]
    dupes = sorted({t for t in titles if titles.count(t) > 1})
    assert not dupes, dupes


def test_every_part_names_its_command_commit_machine_date_and_load() -> None:
    text = _assembled()
    for section in assemble.SECTIONS:
        for part in section.parts:
            report = (RESULTS / part.file).read_text(encoding="utf-8")
            assert f"`{part.command}`" in text, part.file
            missing = [
                what
                for what, pattern in (
                    ("command", r"[Cc]ommand"),
                    ("commit", r"commit"),
                    ("machine", r"CPU|cores|machine"),
                    ("date", DATE.pattern),
                    ("load", r"[Ll]oad"),
                )
                if not re.search(pattern, report)
            ]
            assert not missing, (part.file, missing)


def test_one_section_per_benchmark_after_a_summary() -> None:
    text = _assembled()
    sections = [t for level, t in assemble.headings(text) if level == 2]
    assert sections[:2] == ["Summary of the targets", "Contents"]
    assert sections[2:] == [f"{i}. {s.title}" for i, s in enumerate(assemble.SECTIONS, 1)]
    summary = text[text.index("## Summary of the targets") : text.index("## Contents")]
    rows = [ln for ln in summary.splitlines() if ln.startswith("| ") and "---" not in ln]
    assert len(rows) - 1 == len(assemble.TARGETS)  # every target table found, one row each
    # the exact table's verdicts are counted, not copied: its misses are named
    exact = next(r for r in rows if r.startswith("| `exact`, 1 thread"))
    assert "hamming8-4" in exact


def test_headings_are_shifted_under_their_section_and_made_unique(tmp_path: Path) -> None:
    (tmp_path / "matching.md").write_text("## Graph matching\n\nx\n\n### Table\n\ny\n")
    (tmp_path / "matching-fgm-variants.md").write_text(
        "## Variants\n\n```\n# not a heading\n```\n\n### Table\n\n"
        "| what | seconds | met? |\n|---|---|---|\n| a | 1 | yes |\n"
    )
    (tmp_path / "startup.md").write_text(
        "# Start-up\n\n## Measured\n\n| process | CPU s | target (CPU s) |\n|---|---|---|\n"
        "| `import accord` | 0.2 | ≤ 0.15 ✗ |\n| `accord` | 0.1 | |\n"
    )
    out = assemble.assemble(tmp_path)
    heads = assemble.headings(out)
    titles = [t for _, t in heads]
    assert len(titles) == len(set(titles))
    assert (2, "1. Start-up of the accord command") in heads
    assert (3, "Measured") in heads  # the report's own first heading gives way to the section's
    matching = next(s for s in assemble.SECTIONS if s.parts[0].file == "matching.md")
    assert (3, matching.parts[0].title) in heads and (4, "Table") in heads
    assert (4, f"Table ({matching.parts[1].short})") in heads
    assert "# not a heading" in out and (1, "not a heading") not in heads
    assert "| start-up, whole process | 0 of 1 | `import accord`: 0.2 (target ≤ 0.15 ✗) |" in out
    assert "`registration.md`: not generated" in out
    (tmp_path / "new.md").write_text("## New\n")
    assert "`new.md`: a report no section lists" in assemble.assemble(tmp_path)


def test_assemble_relinks_plots(tmp_path: Path) -> None:
    (tmp_path / "matching.md").write_text("## M\n\n![plot](m.png) ![w](http://x/y.png)\n")
    out = assemble.assemble(tmp_path, "bench-results")
    assert "![plot](bench-results/m.png)" in out and "![w](http://x/y.png)" in out
