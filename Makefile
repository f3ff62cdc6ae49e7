# One task runner; `make check` is exactly what CI runs (.ci/run).
PYTHON ?= python3
export ACCORD_DATA ?= $(abspath ../shared/data)

.PHONY: check test-deps fmt-check lint rust-test install py-test fmt bench

## The one test command (README, .ci/run): installs the package with every extra and the test
## tools, then runs the formatting checks, clippy, ruff, mypy, the Rust tests and pytest.
check: test-deps fmt-check lint rust-test py-test

## The package (release build) with every extra, pytest, ruff and mypy.
test-deps:
	$(PYTHON) -m pip install --quiet --disable-pip-version-check ".[test]"

fmt-check:
	cargo fmt --all --check
	$(PYTHON) -m ruff format --check python tests benchmarks

lint:
	cargo clippy --workspace --all-targets --locked -- -D warnings
	$(PYTHON) -m ruff check python tests benchmarks
	$(PYTHON) -m mypy

rust-test:
	cargo test -p accord-core --locked

## Builds the extension in release mode and installs the package (and the `accord` command).
install:
	$(PYTHON) -m pip install --no-build-isolation --quiet .

## Every optional package is installed by test-deps, so a test that needs one fails instead of
## skipping when it is missing (ACCORD_REQUIRE_EXTRAS, tests/conftest.py).
py-test:
	ACCORD_REQUIRE_EXTRAS=1 $(PYTHON) -m pytest -q

fmt:
	cargo fmt --all
	$(PYTHON) -m ruff format python tests benchmarks

## Regenerates the maximum-clique and registration reports in bench-results/ and assembles
## BENCHMARK.md from every report there (about 25 minutes on 2 cores). The slower benchmarks
## (bunny_sweep, table1_001, matching, joint) are run by their own commands (see BENCHMARK.md).
bench: install
	$(PYTHON) -m benchmarks maxclique --out bench-results/maxclique.md
	$(PYTHON) -m benchmarks.registration --out bench-results/registration.md
	$(PYTHON) -m benchmarks.assemble
