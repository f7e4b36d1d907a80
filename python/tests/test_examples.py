"""The examples, in reduced forms: they run, write their PNG, and (cma_gait) improve."""

import importlib.util
import pathlib

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_cma_gait_improves_over_its_first_generation(tmp_path):
    # Drag stands in for the particle water to keep this to seconds; the optimiser, the
    # objective and the evaluation path are the example's own.
    rows = load("cma_gait").main(
        ["--generations", "6", "--population", "8", "--duration", "2", "--seed", "1",
         "--environment", "Drag(density: 1.0)", "--out", str(tmp_path)]
    )
    first, last = rows[0], rows[-1]
    assert last["best_so_far"] > first["best"], rows
    assert last["mean"] > first["mean"], rows
    assert (tmp_path / "fitness.png").stat().st_size > 1000
    assert "SoftBody" in (tmp_path / "best.ron").read_text()


def test_neat_chemotaxis_runs_and_times_the_callback(tmp_path):
    r = load("neat_chemotaxis").main(
        ["--generations", "2", "--population", "6", "--episode-steps", "10",
         "--environment", "Drag(density: 1.0)", "--out", str(tmp_path)]
    )
    assert len(r["best"]) == 2 and all(b >= m for b, m in zip(r["best"], r["mean"]))
    assert r["timing"]["network_per_env_step_s"] > 0 and r["timing"]["env_step_s"] > 0
    assert (tmp_path / "fitness.png").stat().st_size > 1000


def test_inspect_water_plots_the_tank(tmp_path):
    r = load("inspect_water").main(["--seconds", "0.05", "--out", str(tmp_path)])
    assert r["particles"] > 20000  # the paper's 20 m tank
    assert (tmp_path / "water.png").stat().st_size > 1000
