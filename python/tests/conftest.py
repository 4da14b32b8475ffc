"""Shared fixtures: the repository's paths and the command line, when built."""

import os
import pathlib
import shutil

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli():
    """The `gvdeploy` binary: $GVDEPLOY_CLI, else the workspace's build, else PATH."""
    env = os.environ.get("GVDEPLOY_CLI")
    if env:
        return env
    built = [ROOT / "target" / p / "gvdeploy" for p in ("release", "debug")]
    built = [b for b in built if b.is_file()]
    if built:
        # the most recent build
        return str(max(built, key=lambda b: b.stat().st_mtime))
    return shutil.which("gvdeploy")


@pytest.fixture
def gvdeploy_cli():
    path = cli()
    if path is None:
        pytest.skip("the gvdeploy command line is not built (cargo build -p gvdeploy-cli)")
    return path


@pytest.fixture
def root():
    return ROOT
