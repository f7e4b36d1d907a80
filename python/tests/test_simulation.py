"""`shoal.Simulation`: stepping, pose, sensors and the water as numpy arrays."""

import csv

import numpy as np
import pytest

import shoal
from conftest import REPO


@pytest.fixture
def reduced():
    s = shoal.Scenario.load(REPO / "scenarios" / "gait_forward_reduced.ron")
    return s.with_duration(0.3)


def test_state_arrays_shapes_dtypes_and_copies(reduced):
    sim = reduced.simulation()
    n = sim.particle_count
    assert n > 0
    p, v = sim.positions(), sim.velocities()
    assert p.shape == (n, 2) and p.dtype == np.float32
    assert v.shape == (n, 2) and v.dtype == np.float32
    sim.step(20)
    assert sim.steps == 20 and sim.time == pytest.approx(20 * sim.dt)
    p2 = sim.positions()
    # A copy: taken before the steps, it keeps the state of then.
    assert not np.array_equal(p, p2[: len(p)]) or len(p2) != len(p)
    p2[:] = 0.0  # writable, and writing does not reach the simulation
    assert np.abs(sim.positions()).max() > 0


def test_pose_sensors_and_edges(reduced):
    sim = reduced.simulation()
    pose = sim.pose
    assert len(pose.center) == 2 and len(pose.front) == 2
    assert pose.heading == pytest.approx(0.0, abs=1e-6)
    src = np.array(sim.source)
    # The triangle's sensors are its back-left and back-right nodes (vertices 1 and 2).
    expected = [float(np.linalg.norm(sim.node_positions()[i] - src)) for i in (1, 2)]
    assert sim.sensors == pytest.approx(expected, rel=1e-6)
    lengths = sim.edge_lengths()
    assert lengths.dtype == np.float32 and lengths.shape == (len(sim.edges),)
    # The paper's triangle: 2 m sides.
    assert lengths == pytest.approx(2.0, abs=0.01)
    assert sim.actuated_edges == [0, 1]


def test_run_recorded_writes_the_trajectory(reduced, tmp_path):
    sim = reduced.simulation()
    out = tmp_path / "t.csv"
    summary = sim.run_recorded(out)
    assert summary["steps"] == reduced.steps
    rows = list(csv.DictReader(out.open()))
    assert rows[0].keys() >= {"time", "center_x", "center_y", "heading"}
    assert float(rows[-1]["time"]) == pytest.approx(reduced.duration, abs=1e-3)
    assert float(rows[-1]["center_x"]) == pytest.approx(summary["final_center"][0], abs=1e-5)


def test_frame_is_an_rgb_array(reduced):
    sim = reduced.simulation()
    img = sim.frame(width=160, height=120, view=6.0)
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    # Something is drawn: not one flat colour.
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 3


def test_a_run_is_reproducible(reduced):
    a, b = reduced.simulation(), reduced.simulation()
    a.step(50)
    for _ in range(50):
        b.step()
    assert a.positions().tobytes() == b.positions().tobytes()
    assert a.pose.center == b.pose.center
