"""`shoal.evaluate`: the CLI's numbers bit for bit, failures flagged, the GIL released,
results and specs that travel (pickle, JSON)."""

import json
import pickle
import subprocess
import threading
import time

import numpy as np
import pytest

import shoal


def genomes_for(spec, n, seed):
    rng = np.random.default_rng(seed)
    lo, hi = spec.lower, spec.upper
    g = rng.uniform(lo, hi, size=(n, spec.genome_length))
    # Genes outside their bounds are clipped by decoding, the same on both paths.
    g[-1, 2] = hi[2] + 0.4
    return g


@pytest.mark.parametrize("which", ["drag_spec", "cloud_spec"])
def test_evaluate_equals_the_cli_bit_for_bit(which, request, tmp_path, shoal_cli):
    spec = request.getfixturevalue(which)
    g = genomes_for(spec, 3, seed=11)
    seeds = np.array([spec.seed, 5, 2**63 + 3], dtype=np.uint64)
    spec_file = tmp_path / "spec.ron"
    spec_file.write_text(spec.to_ron())
    lines = tmp_path / "genomes.jsonl"
    # json writes Python floats in their shortest round-trip form: the CLI reads the same f64.
    lines.write_text(
        "".join(json.dumps({"genes": row.tolist(), "seed": int(s)}) + "\n" for row, s in zip(g, seeds))
    )
    out = tmp_path / "results.jsonl"
    subprocess.run(
        [shoal_cli, "evaluate", lines, "--spec", spec_file, "--out", out, "--threads", "2", "--quiet"],
        check=True,
        capture_output=True,
    )
    cli = [json.loads(l)["evaluation"] for l in out.read_text().splitlines()]
    # A different thread count on this side: results must not depend on it.
    r = shoal.evaluate(g, spec, threads=1, seeds=seeds)
    assert len(cli) == len(r) == 3
    ours = r.records()
    for i in range(3):
        assert not r.failed[i], r.reasons[i]
        a, b = dict(cli[i]), dict(ours[i])
        a.pop("wall_s"), b.pop("wall_s")
        assert a == b, f"genome {i}: CLI {a} != Python {b}"
        # The arrays hold the same f64 bits as the records.
        assert np.float64(cli[i]["fitness"]).tobytes() == r.fitness[i].tobytes()
        assert r.per_start[i].tolist() == cli[i]["per_start"]
        assert r.seeds[i] == seeds[i]
        assert r.measure("forward")[i].tolist() == [m["forward"] for m in cli[i]["measures"]]


def test_results_shapes_and_failures(drag_spec):
    g = genomes_for(drag_spec, 4, seed=1)
    g[1, 0] = np.nan  # a non-finite gene: flagged, not raised
    r = shoal.evaluate(g, drag_spec)
    assert r.fitness.shape == (4,) and r.fitness.dtype == np.float64
    assert r.failed.dtype == np.bool_ and r.failed.tolist() == [False, True, False, False]
    assert r.fitness[1] == shoal.FAILED_FITNESS
    assert "genome[0]" in r.reasons[1] and "finite" in r.reasons[1]
    assert r.reasons[0] is None
    assert r.per_start.shape == (4, 2) and np.isnan(r.per_start[1]).all()
    assert r.measures.shape == (4, 2, len(r.measure_names))
    assert np.isfinite(r.fitness[~r.failed]).all() and (r.fitness[~r.failed] > shoal.FAILED_FITNESS).all()
    # A genome of the wrong length fails too (every row of a (P, 5) batch).
    r5 = shoal.evaluate(np.zeros((2, 5)), drag_spec)
    assert r5.failed.all() and "wrong length" in r5.reasons[0]
    # Results travel: plain arrays and strings.
    back = pickle.loads(pickle.dumps(r))
    assert back.fitness.tobytes() == r.fitness.tobytes() and back.reasons == r.reasons


def test_evaluation_is_a_pure_function_of_genome_spec_and_seed(drag_spec):
    g = genomes_for(drag_spec, 4, seed=2)
    a = shoal.evaluate(g, drag_spec, threads=2)
    # Reversed order, one thread, a spec rebuilt from JSON (as a remote worker would get it):
    spec2 = shoal.EvaluationSpec.from_json(drag_spec.to_json())
    assert spec2 == drag_spec and pickle.loads(pickle.dumps(drag_spec)) == drag_spec
    b = shoal.evaluate(g[::-1], spec2, threads=1)
    assert a.fitness.tobytes() == b.fitness[::-1].tobytes()
    assert a.measures.tobytes() == b.measures[::-1].tobytes()
    # Another seed draws other random starts.
    c = shoal.evaluate(g, drag_spec, seeds=[drag_spec.seed + 1] * 4)
    assert not np.array_equal(a.measure("start_x"), c.measure("start_x"))


def test_bad_calls_raise(drag_spec):
    with pytest.raises(ValueError, match="shape"):
        shoal.evaluate(np.zeros(6), drag_spec)
    with pytest.raises(ValueError, match="seeds"):
        shoal.evaluate(np.zeros((2, 6)), drag_spec, seeds=[1])
    with pytest.raises(ValueError, match="threads"):
        shoal.evaluate(np.zeros((2, 6)), drag_spec, threads=0)
    with pytest.raises(shoal.SpecError, match="duration"):
        drag_spec.with_duration(-1.0)
    with pytest.raises(shoal.SpecError):
        shoal.EvaluationSpec.from_ron("(encoding: Gait(), duration: 1.0, nonsense: 3)")


def test_the_gil_is_released_during_evaluate(drag_spec):
    g = genomes_for(drag_spec, 6, seed=3)
    spec = drag_spec.with_duration(3.0)
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    time.sleep(0.05)
    start = time.perf_counter()
    shoal.evaluate(g, spec, threads=1)
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    # Holding the GIL, the ticker could not run at all inside the call (a C call is never
    # preempted); released, it ticks about every millisecond. Ask for a tenth of that.
    assert end - start > 0.2, "the batch is too short to tell"
    assert len(during) > 0.1 * (end - start) / 0.001, (len(during), end - start)


def test_encoding_and_decode(drag_spec):
    enc = drag_spec.encoding
    assert len(enc) == drag_spec.genome_length == len(enc.gene_names)
    assert enc.gene_names == drag_spec.gene_names
    assert "amplitude[0]" in enc.gene_names
    assert (enc.lower <= enc.center()).all() and (enc.center() <= enc.upper).all()
    g = enc.center()
    text = drag_spec.decode(g)
    s = shoal.Scenario.from_ron(text)
    assert s.run_count == drag_spec.start_count and s.duration == drag_spec.duration
    assert "SoftBody" in enc.decode(g)
    assert pickle.loads(pickle.dumps(enc)) == enc
    with pytest.raises(shoal.SpecError, match="wrong length"):
        drag_spec.decode(g[:-1])
    # The decoded scenario runs what evaluation runs: its first run's displacement along the
    # start heading is the evaluation's `forward` measure.
    r = shoal.evaluate(g[None, :], drag_spec)
    sim = s.simulation(0)
    (x0, y0), h0 = s.starts()[0]
    p0 = sim.pose.center
    sim.step(s.steps)
    p1 = sim.pose.center
    forward = (p1[0] - p0[0]) * np.cos(h0) + (p1[1] - p0[1]) * np.sin(h0)
    # f32 arithmetic here against the evaluator's f32 dot product: a few ulps of 1 m.
    assert abs(forward - r.measure("forward")[0, 0]) < 1e-5


def test_a_spec_without_an_environment_resolves_it_per_swimmer():
    # Jets are scored in the stepped mobile tank (open water does not swim them like the tank),
    # every other swimmer in open water; the missing environment survives JSON.
    jet = shoal.EvaluationSpec.from_ron("(encoding: Jet(), duration: 0.1)")
    assert "the reduced default" in repr(jet)
    assert jet.scenario(jet.encoding.center()).environment == "mobile_tank"
    assert shoal.EvaluationSpec.from_json(jet.to_json()) == jet
    gait = shoal.EvaluationSpec.from_ron("(encoding: Gait(), duration: 0.1)")
    assert gait.scenario(gait.encoding.center()).environment == "open_water"
    drag = shoal.EvaluationSpec.from_ron("(encoding: Jet(), environment: Drag(), duration: 0.1)")
    assert drag.scenario(drag.encoding.center()).environment == "drag"
