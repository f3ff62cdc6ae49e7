"""Shared fixtures: the real-data folder and small random graphs."""

from __future__ import annotations

import importlib
import os
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

import accord

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """The benchmark data folder: ``$ACCORD_DATA``, default ``<repo>/../shared/data``.

    Tests that use it are skipped when it is absent, unless ``ACCORD_REQUIRE_DATA=1`` (CI),
    where a missing folder fails them.
    """
    path = Path(os.environ.get("ACCORD_DATA", REPO.parent / "shared" / "data"))
    if not path.is_dir():
        message = f"benchmark data not found at {path} (set ACCORD_DATA)"
        if os.environ.get("ACCORD_REQUIRE_DATA") == "1":
            pytest.fail(message + "; ACCORD_REQUIRE_DATA=1 requires it")
        pytest.skip(message)
    return path


# The extra of pyproject.toml that installs each optional package the tests use.
EXTRAS = {"cvxpy": "sdp", "clarabel": "sdp", "scs": "sdp", "matplotlib": "plot", "mypy": "test"}
EXTRAS.update(
    {"distributed": "dask", "tqdm": "dask", "pyarrow": "parquet", "pyarrow.parquet": "parquet"}
)


def needs(module: str) -> ModuleType:
    """Import an optional package a test needs, or skip the test with the extra to install.

    The README's test command (``make check``) installs every extra and sets
    ``ACCORD_REQUIRE_EXTRAS=1``, under which a missing package fails the test instead: no test
    is silently skipped there.
    """
    try:
        return importlib.import_module(module)
    except ImportError:
        message = f"{module} is not installed (pip install 'accord[{EXTRAS.get(module, 'all')}]')"
        if os.environ.get("ACCORD_REQUIRE_EXTRAS") == "1":
            pytest.fail(message + "; ACCORD_REQUIRE_EXTRAS=1 requires it", pytrace=False)
        pytest.skip(message)


def random_graph(n: int, p: float, seed: int) -> accord.Graph:
    """An Erdős-Rényi G(n, p) graph."""
    rng = np.random.default_rng(seed)
    iu, ju = np.triu_indices(n, 1)
    keep = rng.random(len(iu)) < p
    return accord.Graph.from_edges(n, np.stack([iu[keep], ju[keep]], axis=1))
