"""Shared fixtures: the repository root, the CLI binary to compare with, pandas' presence."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
SARA = "scenarios/sara.toml"
SARA_MC = "scenarios/sara-mc.toml"

try:
    import pandas  # noqa: F401

    HAVE_PANDAS = True
except ImportError:
    HAVE_PANDAS = False

needs_pandas = pytest.mark.skipif(not HAVE_PANDAS, reason="pandas is not installed")
without_pandas = pytest.mark.skipif(HAVE_PANDAS, reason="pandas is installed")


@pytest.fixture(autouse=True)
def _in_repo(monkeypatch):
    """Every test runs from the repository root, as the README's commands do."""
    monkeypatch.chdir(REPO)


@pytest.fixture(scope="session")
def cli():
    """Runs the `sarasim` binary (SARASIM_CLI, else target/debug or target/release) from the
    repository root and returns its CompletedProcess; fails if no binary was built."""
    candidates = [os.environ.get("SARASIM_CLI")] if os.environ.get("SARASIM_CLI") else [
        REPO / "target" / "debug" / "sarasim",
        REPO / "target" / "release" / "sarasim",
    ]
    binary = next((Path(c) for c in candidates if c and Path(c).is_file()), None)
    if binary is None:
        pytest.fail(
            "no sarasim binary to compare with: build it (cargo build -p sarasim-cli) or set "
            "SARASIM_CLI"
        )

    def run(*args):
        done = subprocess.run(
            [str(binary), *map(str, args)], cwd=REPO, capture_output=True, text=True
        )
        assert done.returncode == 0, done.stderr
        return done

    return run
