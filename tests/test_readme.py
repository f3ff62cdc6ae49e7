"""The README's Python snippets run as written, so they cannot drift from the API."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_blocks_run() -> None:
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "README has no python block"
    for block in blocks:
        exec(compile(block, str(README), "exec"), {})


def _first_block(section: str) -> list[str]:
    """The lines of the first fenced block under the README heading ``## section``."""
    text = README.read_text()
    start = text.index(f"\n## {section}\n")
    block = re.search(r"```\n(.*?)```", text[start:], flags=re.S)
    assert block, f"README section {section} has no command block"
    return [line for line in block.group(1).splitlines() if line.strip()]


def test_ci_runs_the_readme_commands_as_written() -> None:
    # .ci/run is a newcomer: the install command, `accord demo`, then the test command
    ci = (README.parent / ".ci" / "run").read_text().splitlines()
    commands = [line for line in ci if line.strip() and not line.lstrip().startswith("#")]
    install, tests = _first_block("Install"), _first_block("Tests")
    assert install == ["pip install ."] and tests == ["make check"]
    expected = [*install, "accord demo", *tests]
    assert commands[-len(expected) :] == expected, commands
    # and it installs nothing else: the only other commands set up the venv and the data path
    others = commands[: -len(expected)]
    installers = re.compile(r"\b(pip|pip3|apt|apt-get|cargo|rustup|conda)\b")
    assert not [c for c in others if installers.search(c)], others


def test_docs_python_blocks_run() -> None:
    # the guides that left the README run as written too (docs/batch.md needs a cluster)
    for name in ("registration.md", "matching.md"):
        doc = README.parent / "docs" / name
        for block in re.findall(r"```python\n(.*?)```", doc.read_text(), flags=re.S):
            exec(compile(block, str(doc), "exec"), {})


def test_readme_solver_table_lists_every_solver() -> None:
    import accord

    text = README.read_text()
    section = text[text.index("\n## Solvers\n") :].split("\n## ", 2)[1]
    rows = [ln.split("|")[1] for ln in section.splitlines() if ln.startswith("| `")]
    listed = set(re.findall(r"`([a-z_]+)`", " ".join(rows)))
    assert set(accord.solvers()) <= listed, set(accord.solvers()) - listed
    assert len(README.read_text().splitlines()) <= 160  # a guide; numbers live in BENCHMARK.md
