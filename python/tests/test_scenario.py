"""Scenarios from Python: loading, errors with the CLI's location, round trips."""

import pickle
import subprocess

import pytest

import shoal
from conftest import REPO

SCENARIO = REPO / "scenarios" / "tank_swimmer_b.ron"


def test_load_and_round_trip():
    s = shoal.Scenario.load(SCENARIO)
    assert s.run_count >= 1 and s.duration > 0 and s.dt > 0
    assert shoal.Scenario.from_ron(s.to_ron()) == s
    assert pickle.loads(pickle.dumps(s)) == s
    s.validate()
    short = s.with_duration(0.5).with_runs(1)
    assert short.duration == 0.5 and short.run_count == 1
    assert short.steps == round(0.5 / s.dt)


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("duration: 90.0", "duration: -1.0", "duration"),
        ("duration: 90.0", "duration: 90.0, speed: 3", None),
        ("duration: 90.0", "duration: inf", "duration"),
    ],
)
def test_bad_scenario_raises_with_the_clis_location(tmp_path, shoal_cli, old, new, field):
    text = SCENARIO.read_text()
    assert old in text
    bad = tmp_path / "bad.ron"
    bad.write_text(text.replace(old, new))
    with pytest.raises(shoal.ScenarioError) as err:
        shoal.Scenario.load(bad)
    message = str(err.value)
    # FILE:LINE:COLUMN: ..., pointing at the line of the change.
    line = next(i + 1 for i, l in enumerate(bad.read_text().splitlines()) if new in l)
    assert message.startswith(f"{bad}:{line}:"), message
    if field:
        assert f"field `{field}`" in message, message
    # The same text `shoal validate` prints.
    cli = subprocess.run([shoal_cli, "validate", bad], capture_output=True, text=True)
    assert cli.returncode != 0
    assert cli.stderr.strip() == message
    # From a string, the origin names it.
    with pytest.raises(shoal.ScenarioError, match=rf"^here\.ron:{line}:"):
        shoal.Scenario.from_ron(bad.read_text(), "here.ron")


def test_missing_file_raises_scenario_error(tmp_path):
    with pytest.raises(shoal.ScenarioError, match="nothing.ron"):
        shoal.Scenario.load(tmp_path / "nothing.ron")
