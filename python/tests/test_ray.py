"""``shoal.distributed.RayEvaluator`` and ``python -m shoal.evolve`` on Ray: the same numbers as
``shoal.evaluate``, a worker killed mid-generation and a driver killed between generations
losing nothing.

Ray on this machine: loopback only, no dashboard, no usage statistics, every process stopped.

``RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0`` makes Ray take 127.0.0.1 as this node's address when
a driver joins a cluster by a loopback address (otherwise it swaps in the machine's outward
address). Both variables are set before Ray is imported.
"""

import os

os.environ["RAY_USAGE_STATS_ENABLED"] = "0"
os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"

import pickle  # noqa: E402
import signal  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import shoal  # noqa: E402
from shoal import evolve as ev_mod  # noqa: E402
from shoal.distributed import RayEvaluator  # noqa: E402

ray = pytest.importorskip("ray", reason="Ray is not installed (pip install ray): the Ray tests cannot run")
from ray.cluster_utils import Cluster  # noqa: E402

LOOPBACK = "127.0.0.1"

@pytest.fixture
def local_ray():
    """``ray.init()`` on this machine, shut down even if the test fails."""
    assert not ray.is_initialized()
    ray.init(num_cpus=2, _node_ip_address=LOOPBACK, include_dashboard=False, log_to_driver=False)
    try:
        yield ray
    finally:
        ray.shutdown()


@pytest.fixture(scope="module")
def cluster():
    """A head and a second node, one CPU each, both on 127.0.0.1; this process is its driver."""
    assert not ray.is_initialized()
    c = Cluster(
        initialize_head=True,
        head_node_args=dict(num_cpus=1, node_ip_address=LOOPBACK, include_dashboard=False),
    )
    try:
        c.add_node(num_cpus=1, node_ip_address=LOOPBACK)
        c.wait_for_nodes()
        ray.init(address=c.address, _node_ip_address=LOOPBACK, log_to_driver=False)
        yield c
    finally:
        ray.shutdown()
        c.shutdown()


# A tiny gait problem in drag: a generation of 12 genomes takes about a second on 2 cores.
RUN_RON = """// a tiny gait problem
(
    evaluation: (
        encoding: Gait(amplitude: (0.0, 0.7)),
        environment: Drag(density: 1.0),
        starts: Random(count: 2, side: 16.0),
        duration: 1.5,
        fitness: Forward,
        seed: 7,
    ),
    optimiser: CmaEs(sigma: 0.3, population: Some(12)),
    generations: 4,
    seed: 3,
    resample_starts: true,
)
"""

# Each test bounded (pytest-timeout); the fixtures stop every Ray process even then.
pytestmark = pytest.mark.timeout(240)

SPEC = """(
    encoding: Gait(amplitude: (0.0, 0.7)),
    environment: Drag(density: 1.0),
    starts: Random(count: 2, side: 16.0),
    duration: 1.0,
    fitness: Forward,
    seed: 7,
)"""


def same(a: shoal.Results, b: shoal.Results) -> None:
    """Bit-identical results (every record field but the wall time)."""
    assert a.fitness.tobytes() == b.fitness.tobytes()
    assert a.failed.tolist() == b.failed.tolist() and a.reasons == b.reasons
    assert a.seeds.tobytes() == b.seeds.tobytes()
    assert a.per_start.tobytes() == b.per_start.tobytes()
    assert a.measures.tobytes() == b.measures.tobytes()
    ra, rb = a.records(), b.records()
    for x in ra + rb:
        x.pop("wall_s")
    assert ra == rb


def test_local_ray_gives_the_results_of_evaluate(local_ray):
    spec = shoal.EvaluationSpec.from_ron(SPEC)
    rng = np.random.default_rng(5)
    g = rng.uniform(spec.lower, spec.upper, size=(11, spec.genome_length))
    g[4, 1] = np.nan  # an invalid genome: flagged, the generation goes on
    seeds = rng.integers(0, 2**63, size=11, dtype=np.uint64)
    plain = shoal.evaluate(g, spec, seeds=seeds)
    seen = []
    with RayEvaluator(actors=2, chunks_per_actor=3, on_chunk=lambda d, t: seen.append((d, t))) as ev:
        r = ev.evaluate(g, spec, seeds=seeds)
        assert ev.stats["chunks"] == 6 and ev.stats["reruns"] == 0
        assert seen == [(k, 6) for k in range(1, 7)]
        ev.on_chunk = None
        same(r, plain)
        assert r.failed[4] and "finite" in r.reasons[4] and r.fitness[4] == shoal.FAILED_FITNESS
        # The spec's own seed for every genome, as shoal.evaluate without seeds.
        same(ev(g[:3], spec), shoal.evaluate(g[:3], spec))
        # The spec was built once per actor, not once per chunk.
        assert sum(ray.get(a.ping.remote())["loaded"] for a in ev.actors) <= 2
        with pytest.raises(ValueError, match="shape"):
            ev.evaluate(g[0], spec)


def _alive_worker_pids():
    """Pids of the evaluator's live actors, from the GCS actor table (Ray's state; the
    ``ray.util.state`` API needs the dashboard, which is off here)."""
    table = ray._private.state.actors()
    return [
        a["Pid"] for a in table.values() if a["ActorClassName"].endswith("_Worker") and a["State"] == "ALIVE"
    ]


def test_a_worker_killed_mid_generation_loses_nothing(cluster, tmp_path):
    run_file = tmp_path / "run.ron"
    run_file.write_text(RUN_RON)
    run = ev_mod.load_run(str(run_file))
    # The reference: no cluster, no kill.
    ref = ev_mod.evolve(run, str(tmp_path / "plain"), log=lambda s: None)

    killed = []
    stats = []

    with RayEvaluator(actors=2, chunks_per_actor=3) as ev:
        assert ev.stats == {}

        def evaluator(g, spec, seeds=None):
            ev.on_chunk = None
            if len(stats) == 1:  # generation 1
                pids = _alive_worker_pids()
                assert len(pids) == 2, pids

                # When its first chunk is back, both actors still hold chunks of this generation
                # (the queue refills them before on_chunk is called): kill one of them then.
                def kill(done, total):
                    if not killed:
                        os.kill(pids[0], signal.SIGKILL)
                        killed.append(pids[0])

                ev.on_chunk = kill
            r = ev.evaluate(g, spec, seeds=seeds)
            stats.append(dict(ev.stats))
            return r

        got = ev_mod.evolve(run, str(tmp_path / "ray"), evaluator, log=lambda s: None)
        assert killed, "no worker was killed"
        # The chunk(s) of the killed process were re-run, in that generation only.
        assert stats[1]["reruns"] >= 1, stats
        assert all(s["reruns"] == 0 for i, s in enumerate(stats) if i != 1), stats
        # Ray restarted the actor: two live workers again, one of them a new process.
        pids = _alive_worker_pids()
        assert len(pids) == 2 and killed[0] not in pids
    assert got["history"] == ref["history"]
    assert got["best"] == ref["best"]
    assert got["es"].mean.tobytes() == ref["es"].mean.tobytes()
    assert got["es"].sigma == ref["es"].sigma
    assert (tmp_path / "ray" / "generations.csv").read_text() == (tmp_path / "plain" / "generations.csv").read_text()


def test_a_driver_killed_after_a_generation_resumes_to_the_same_end(cluster, tmp_path):
    run_file = tmp_path / "run.ron"
    run_file.write_text(RUN_RON)
    # Uninterrupted, without Ray.
    plain = tmp_path / "plain"
    ev_mod.evolve(ev_mod.load_run(str(run_file)), str(plain), log=lambda s: None)

    out = tmp_path / "ray"
    cmd = [sys.executable, "-m", "shoal.evolve", str(run_file), "--ray", cluster.address, "--out", str(out)]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        for line in p.stdout:
            if line.startswith("generation 1 "):
                break
        else:
            raise AssertionError(f"the driver ended before generation 1 (exit {p.wait()})")
        p.send_signal(signal.SIGKILL)  # in generation 2, or writing its files
        p.wait(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    with open(out / "checkpoint.pkl", "rb") as f:
        k = pickle.load(f)["generation"]
    assert 2 <= k < 4, k  # it stopped part way, after generation 1
    again = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    assert again.returncode == 0, again.stderr[-2000:]
    assert f"resuming after generation {k - 1}" in again.stdout
    assert (out / "generations.csv").read_text() == (plain / "generations.csv").read_text()
    assert (out / "best.json").read_text() == (plain / "best.json").read_text()
    with open(out / "checkpoint.pkl", "rb") as f:
        a = pickle.load(f)
    with open(plain / "checkpoint.pkl", "rb") as f:
        b = pickle.load(f)
    assert a["generation"] == b["generation"] == 4
    assert a["es"].mean.tobytes() == b["es"].mean.tobytes()
    assert a["es"].sm.C.tobytes() == b["es"].sm.C.tobytes()
    # The optimiser's own generator is where the uninterrupted one's is.
    assert a["es"].opts["randn"].rng.bit_generator.state == b["es"].opts["randn"].rng.bit_generator.state


def test_a_node_removed_mid_generation_loses_nothing(cluster, tmp_path):
    """The second node stops (its raylet and workers) while chunks run on it: they are re-run on
    the head, the next generation runs on the head alone, and a node added later takes the lost
    actor back. Runs after the other cluster tests (it changes the cluster)."""
    spec = shoal.EvaluationSpec.from_ron(SPEC.replace("duration: 1.0", "duration: 2.0"))
    rng = np.random.default_rng(9)
    g = rng.uniform(spec.lower, spec.upper, size=(12, spec.genome_length))
    plain = shoal.evaluate(g, spec)
    with RayEvaluator(actors=2, chunks_per_actor=3) as ev:
        nodes = {ray.get(a.ping.remote())["node_id"] for a in ev.actors}
        assert len(nodes) == 2, "the actors should be on both nodes"
        second = [n for n in cluster.list_all_nodes() if n is not cluster.head_node][0]
        removed = []

        # When the first chunk is back, both nodes' actors still hold chunks (the queue refills
        # them before on_chunk is called): the second node stops then.
        def remove(done, total):
            if not removed:
                cluster.remove_node(second)
                removed.append(second)

        ev.on_chunk = remove
        r = ev.evaluate(g, spec)
        ev.on_chunk = None
        assert removed
        assert ev.stats["reruns"] >= 1, ev.stats
        same(r, plain)
        # One actor left (the other waits for a node): the next batch still completes.
        same(ev.evaluate(g, spec), plain)
        cluster.add_node(num_cpus=1, node_ip_address=LOOPBACK)
        same(ev.evaluate(g, spec), plain)


def test_a_checkpoint_of_another_run_is_refused(tmp_path):
    run_file = tmp_path / "run.ron"
    run_file.write_text(RUN_RON.replace("generations: 4", "generations: 1"))
    ev_mod.evolve(ev_mod.load_run(str(run_file)), str(tmp_path / "o"), log=lambda s: None)
    run_file.write_text(RUN_RON.replace("generations: 4", "generations: 1").replace("seed: 3", "seed: 4"))
    with pytest.raises(ev_mod.RunError, match="another run"):
        ev_mod.evolve(ev_mod.load_run(str(run_file)), str(tmp_path / "o"), log=lambda s: None)


def test_run_files_ron_and_toml_agree(tmp_path):
    (tmp_path / "run.ron").write_text(RUN_RON)
    (tmp_path / "spec.ron").write_text(RUN_RON.split("evaluation: ")[1].split("    optimiser")[0].rstrip().rstrip(","))
    (tmp_path / "run.toml").write_text(
        'spec = "spec.ron"\nsigma = 0.3\npopulation = 12\ngenerations = 4\nseed = 3\nresample_starts = true\n'
    )
    a = ev_mod.load_run(str(tmp_path / "run.ron"))
    b = ev_mod.load_run(str(tmp_path / "run.toml"))
    assert a.digest() == b.digest()
    (tmp_path / "bad.toml").write_text('spec = "spec.ron"\nsigma = -1.0\ngenerations = 4\n')
    with pytest.raises(ev_mod.RunError, match="sigma"):
        ev_mod.load_run(str(tmp_path / "bad.toml"))
