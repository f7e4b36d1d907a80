"""Shared fixtures: small evaluation specs, and the `shoal` command line program to compare
against (``SHOAL_CLI``, or built here with cargo)."""

import json
import os
import pathlib
import subprocess

import pytest

import shoal

REPO = pathlib.Path(__file__).resolve().parents[2]

# Drag only (no particles): evaluations take a fraction of a second.
DRAG_SPEC = """(
    encoding: Gait(amplitude: (0.0, 0.7)),
    environment: Drag(density: 1.0),
    starts: Random(count: 2, side: 16.0),
    duration: 1.5,
    fitness: Forward,
    seed: 7,
)"""

# The reduced environment (the particle cloud around the swimmer), for short runs.
CLOUD_SPEC = """(
    encoding: Gait(amplitude: (0.0, 0.7)),
    starts: List([(center: (0.0, 0.0), heading: 0.3)]),
    duration: 1.0,
    fitness: Weighted([(1.0, Forward), (0.01, CostOfTransport)]),
    seed: 3,
)"""


@pytest.fixture
def drag_spec() -> shoal.EvaluationSpec:
    return shoal.EvaluationSpec.from_ron(DRAG_SPEC)


@pytest.fixture
def cloud_spec() -> shoal.EvaluationSpec:
    return shoal.EvaluationSpec.from_ron(CLOUD_SPEC)


@pytest.fixture(scope="session")
def shoal_cli() -> pathlib.Path:
    """The `shoal` program: ``$SHOAL_CLI`` if set (it must exist), else built with cargo."""
    given = os.environ.get("SHOAL_CLI")
    if given:
        path = pathlib.Path(given)
        assert path.is_file(), f"SHOAL_CLI={given} does not exist"
        return path
    out = subprocess.run(
        ["cargo", "build", "--release", "--bin", "shoal", "--message-format=json"],
        cwd=REPO,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg.get("executable"):
            if msg["target"]["name"] == "shoal":
                return pathlib.Path(msg["executable"])
    raise AssertionError("cargo built no `shoal` executable")
