"""Shared fixtures: the repository's paths and the rmures command line.

The CLI is the reference the Python package must match: tests find it as
``$RMURES_BIN``, else ``$CARGO_TARGET_DIR/release/rmures`` or
``target/release/rmures`` (``cargo build --release`` makes it; the
project's scripts/python-test makes sure it exists).
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
QUICKSTART = ROOT / "experiments" / "quickstart.yaml"


def cli_path() -> Path | None:
    """The rmures binary, if it has been built."""
    if os.environ.get("RMURES_BIN"):
        return Path(os.environ["RMURES_BIN"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    p = target / "release" / "rmures"
    return p if p.exists() else None


@pytest.fixture(scope="session")
def cli():
    """Runs the rmures CLI; returns the completed process (never raises on failure)."""
    path = cli_path()
    if path is None or not path.exists():
        if os.environ.get("RMURES_REQUIRE_CLI"):
            pytest.fail("the rmures binary is missing (cargo build --release)")
        pytest.skip("the rmures binary is not built (cargo build --release)")

    def call(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
        return subprocess.run([str(path), *args], cwd=cwd, capture_output=True, text=True)

    return call


@pytest.fixture()
def quickstart() -> Path:
    """experiments/quickstart.yaml: 3 robots on MUSEUM, 3 pre-deployment rates, fixed paths."""
    return QUICKSTART
