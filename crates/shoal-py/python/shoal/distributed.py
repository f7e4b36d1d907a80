"""``shoal.distributed``: ``shoal.evaluate`` sharded over the workers of a Ray cluster.

``RayEvaluator(...).evaluate(genomes, spec, threads=None, seeds=None)`` returns the same
``Results`` as ``shoal.evaluate`` on the same arguments, bit for bit (``wall_s`` aside): each
evaluation is a pure function of (genome, spec, seed), so where and in which chunk a genome is
evaluated, and how often, does not change its numbers.

- Long-lived actors, each holding a rayon pool of its ``cpus_per_actor`` threads and the specs
  it has seen (a spec crosses once per actor, as a reference to the object store; a chunk
  carries only its genomes, seeds and the spec's digest).
- A generation is split into chunks sized to the actors' cores; each actor has at most two
  chunks in flight, so the faster ones take more.
- Nothing is lost: a chunk whose actor (its worker process, or its node) died is put back in the
  queue and re-run by another actor; the dead actor is restarted by Ray (``max_restarts``) and
  rejoins once it answers. A chunk that raised inside its actor comes back with its genomes
  flagged as failed (``FAILED_FITNESS`` and the reason), as ``shoal.evaluate`` flags an invalid
  genome: a generation never dies of one evaluation.
- Only genomes (``(P, G)`` float64), seeds and the scalar results (fitness, per-start fitness,
  measures and their JSON records) cross the network; no trajectory.

Ray is imported when a ``RayEvaluator`` is made, so ``import shoal`` never needs it.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import time
from collections import OrderedDict, deque
from typing import Any, Callable, Dict, List, Optional, Sequence

import numpy as np

from . import _shoal
from ._evaluate import Results, evaluate
from ._shoal import EvaluationSpec

__all__ = ["RayEvaluator", "concat_results"]

# Specs an actor keeps, most recently used first: a run uses one, a sweep a few.
_SPEC_CACHE = 8


def _spec_key(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:32]


class _Worker:
    """The body of a Ray actor: evaluates chunks with ``shoal.evaluate`` on its own pool."""

    def __init__(self, threads: int) -> None:
        self.threads = int(threads)
        self.specs: "OrderedDict[str, EvaluationSpec]" = OrderedDict()
        self.loaded = 0  # how many specs this process has built (a restart starts at 0)

    def ping(self) -> Dict[str, Any]:
        import ray

        ctx = ray.get_runtime_context()
        return {"pid": os.getpid(), "node_id": ctx.get_node_id(), "threads": self.threads, "loaded": self.loaded}

    def evaluate(self, key: str, spec_box: list, genomes: np.ndarray, seeds: Optional[np.ndarray]):
        spec = self.specs.get(key)
        if spec is None:
            import ray

            # The reference is boxed in a list so that Ray does not resolve it for every task:
            # it is fetched only by an actor that has not built this spec yet.
            spec = EvaluationSpec.from_json(ray.get(spec_box[0]))
            self.loaded += 1
            self.specs[key] = spec
            while len(self.specs) > _SPEC_CACHE:
                self.specs.popitem(last=False)
        else:
            self.specs.move_to_end(key)
        return evaluate(genomes, spec, threads=self.threads, seeds=seeds)


def _failed_results(n: int, starts: int, seeds: np.ndarray, reason: str) -> Results:
    """Rows for ``n`` genomes whose chunk raised: flagged as ``shoal.evaluate`` flags a failure."""
    k = len(_shoal.measure_names())
    records = [
        {
            "fitness": _shoal.FAILED_FITNESS,
            "fitness_std": 0.0,
            "per_start": [],
            "measures": [],
            "status": {"Failed": {"reason": reason}},
            "seed": int(s),
            "wall_s": 0.0,
        }
        for s in seeds
    ]
    return Results(
        fitness=np.full(n, _shoal.FAILED_FITNESS, dtype=np.float64),
        fitness_std=np.zeros(n, dtype=np.float64),
        failed=np.ones(n, dtype=np.bool_),
        reasons=[reason] * n,
        seeds=np.asarray(seeds, dtype=np.uint64),
        wall_s=np.zeros(n, dtype=np.float64),
        per_start=np.full((n, starts), np.nan),
        measures=np.full((n, starts, k), np.nan),
        json=json.dumps(records),
    )


def concat_results(parts: Sequence[Results]) -> Results:
    """The rows of several ``Results`` one after another (their JSON records joined as text, so
    every number keeps the digits the evaluator wrote)."""
    if not parts:
        raise ValueError("concat_results needs at least one Results")
    bodies = [p.json.strip()[1:-1].strip() for p in parts]
    return Results(
        fitness=np.concatenate([p.fitness for p in parts]),
        fitness_std=np.concatenate([p.fitness_std for p in parts]),
        failed=np.concatenate([p.failed for p in parts]),
        reasons=[r for p in parts for r in p.reasons],
        seeds=np.concatenate([p.seeds for p in parts]),
        wall_s=np.concatenate([p.wall_s for p in parts]),
        per_start=np.concatenate([p.per_start for p in parts]),
        measures=np.concatenate([p.measures for p in parts]),
        measure_names=list(parts[0].measure_names),
        json="[" + ",".join(b for b in bodies if b) + "]",
    )


class RayEvaluator:
    """``shoal.evaluate`` on a Ray cluster, with the same call and the same results.

    Args:
        address: the cluster to join (``"auto"``, ``"ray://host:10001"``, ``"127.0.0.1:6379"``);
            ``None`` uses the Ray already initialised in this process, or starts a local one
            (bound to 127.0.0.1, no dashboard).
        actors: how many actors; ``None``: the cluster's CPUs // ``cpus_per_actor`` (at least 1).
        cpus_per_actor: CPUs each actor reserves and threads it evaluates with. 1 gives one
            process per core; a node's core count gives one process per node sharing its pool.
        chunks_per_actor: a generation is cut into about this many chunks per actor (more
            balance the load and lose less to a death; fewer cost less dispatch). Chunk sizes
            are multiples of ``cpus_per_actor``.
        max_restarts: how often Ray restarts a dead actor (``-1``: always).
        resources: extra Ray actor options (e.g. ``{"memory": ...}``).
        startup_timeout: seconds to wait for every actor to start (a cluster without the CPUs
            asked for would otherwise wait for ever); ``TimeoutError`` past it.
        on_chunk: called on the driver as ``on_chunk(done, total)`` each time a chunk of the
            current call comes back (for a progress bar over a long generation); the chunks
            still to run are already sent when it is called. Settable later as ``ev.on_chunk``.

    ``evaluate(genomes, spec, threads=None, seeds=None)``: as ``shoal.evaluate``; ``threads`` is
    accepted for the same call and ignored (each actor uses its ``cpus_per_actor``).
    ``stats`` holds the last call's dispatch figures (chunks, re-runs, seconds).
    """

    def __init__(
        self,
        address: Optional[str] = None,
        actors: Optional[int] = None,
        cpus_per_actor: int = 1,
        chunks_per_actor: int = 2,
        max_restarts: int = -1,
        resources: Optional[Dict[str, Any]] = None,
        startup_timeout: float = 300.0,
        on_chunk: Optional[Callable[[int, int], None]] = None,
    ) -> None:
        import ray  # an ImportError names the missing package: pip install ray

        if cpus_per_actor < 1:
            raise ValueError(f"cpus_per_actor = {cpus_per_actor}: must be at least 1")
        if chunks_per_actor < 1:
            raise ValueError(f"chunks_per_actor = {chunks_per_actor}: must be at least 1")
        if actors is not None and actors < 1:
            raise ValueError(f"actors = {actors}: must be at least 1")
        self._ray = ray
        self._started_ray = False
        if not ray.is_initialized():
            if address is None:
                os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
                ray.init(_node_ip_address="127.0.0.1", include_dashboard=False, log_to_driver=False)
            else:
                ray.init(address=address, log_to_driver=False)
            self._started_ray = True
        if actors is None:
            cpus = int(ray.cluster_resources().get("CPU", 1))
            actors = max(1, cpus // cpus_per_actor)
        self.cpus_per_actor = int(cpus_per_actor)
        self.on_chunk = on_chunk
        self.chunks_per_actor = int(chunks_per_actor)
        opts = dict(num_cpus=self.cpus_per_actor, max_restarts=max_restarts, max_task_retries=0)
        opts.update(resources or {})
        self._actor_cls = ray.remote(**opts)(_Worker)
        self._actors = [self._actor_cls.remote(self.cpus_per_actor) for _ in range(actors)]
        self._specs: Dict[str, Any] = {}  # digest -> object reference of the spec's JSON
        self._resting: Dict[Any, int] = {}  # ping ref -> actor index
        self.stats: Dict[str, Any] = {}
        # Every actor up before the first generation, so that its start is not counted there.
        try:
            ray.get([a.ping.remote() for a in self._actors], timeout=startup_timeout)
        except ray.exceptions.GetTimeoutError:
            self.shutdown()
            raise TimeoutError(
                f"{actors} actors of {cpus_per_actor} CPUs did not start within {startup_timeout} s:"
                f" the cluster has {ray.cluster_resources().get('CPU', 0)} CPUs"
            ) from None

    @property
    def actors(self) -> List[Any]:
        """The actor handles (for inspection; ``ping.remote()`` gives an actor's pid and node)."""
        return list(self._actors)

    def _spec_ref(self, spec: EvaluationSpec):
        text = spec.to_json()
        key = _spec_key(text)
        ref = self._specs.get(key)
        if ref is None:
            ref = self._ray.put(text)
            self._specs[key] = ref
        return key, ref

    def _chunk_size(self, p: int) -> int:
        c = self.cpus_per_actor
        size = math.ceil(p / (len(self._actors) * self.chunks_per_actor))
        return max(c, math.ceil(size / c) * c)

    def evaluate(
        self,
        genomes: Any,
        spec: EvaluationSpec,
        threads: Optional[int] = None,
        seeds: Optional[Sequence[int]] = None,
    ) -> Results:
        """Evaluates a batch under ``spec`` on the cluster: ``shoal.evaluate``'s results."""
        ray = self._ray
        t0 = time.perf_counter()
        g = np.ascontiguousarray(genomes, dtype=np.float64)
        if g.ndim != 2:
            raise ValueError(f"genomes must be a (P, G) array, got shape {g.shape}")
        p = g.shape[0]
        if seeds is not None:
            sa = np.ascontiguousarray(seeds, dtype=np.uint64)
            if sa.shape != (p,):
                raise ValueError(f"seeds must have shape ({p},), got {sa.shape}")
        else:
            sa = None
        if threads is not None and threads < 1:
            raise ValueError(f"threads = {threads}: must be at least 1")
        if p == 0:
            return evaluate(g, spec, seeds=sa)
        key, ref = self._spec_ref(spec)
        size = self._chunk_size(p)
        bounds = [(a, min(a + size, p)) for a in range(0, p, size)]
        queue = deque(range(len(bounds)))
        done: Dict[int, Results] = {}
        inflight: Dict[Any, tuple] = {}  # object ref -> (chunk, actor index)
        load = [0] * len(self._actors)
        # Actors that died, by the ping that tells when they are back: kept from call to call,
        # so that no chunk is sent to an actor still restarting (or waiting for a node).
        resting = self._resting
        reruns = 0
        chunk_failures = 0

        def submit() -> None:
            while queue:
                free = [i for i in range(len(self._actors)) if load[i] < 2 and i not in resting.values()]
                if not free:
                    return
                i = min(free, key=lambda j: load[j])
                c = queue.popleft()
                a, b = bounds[c]
                r = self._actors[i].evaluate.remote(key, [ref], g[a:b], None if sa is None else sa[a:b])
                inflight[r] = (c, i)
                load[i] += 1

        submit()
        t_submit = time.perf_counter() - t0
        while len(done) < len(bounds):
            # Every chunk is in flight or queued; a queued chunk waits for an actor to free up or
            # come back, so the pings of the resting actors are waited on too.
            waiting = list(inflight) + list(resting)
            ready, _ = ray.wait(waiting, num_returns=1, timeout=None)
            r = ready[0]
            if r in resting:
                i = resting.pop(r)
                try:
                    ray.get(r)
                except ray.exceptions.RayActorError:
                    # Out of restarts, or unreachable: a new actor takes its place (the old one
                    # is ended for good first, so that a late restart holds no CPU).
                    try:
                        ray.kill(self._actors[i], no_restart=True)
                    except Exception:  # already gone
                        pass
                    self._actors[i] = self._actor_cls.remote(self.cpus_per_actor)
                    resting[self._actors[i].ping.remote()] = i
                submit()
                continue
            c, i = inflight.pop(r)
            load[i] -= 1
            try:
                done[c] = ray.get(r)
            except (ray.exceptions.RayActorError, ray.exceptions.WorkerCrashedError, ray.exceptions.ObjectLostError):
                # The process (or node) died: the chunk goes back in the queue for another actor,
                # and this one rests until Ray has restarted it and it answers.
                queue.appendleft(c)
                reruns += 1
                if i not in resting.values():
                    resting[self._actors[i].ping.remote()] = i
            except ray.exceptions.RayTaskError as e:
                # Raised inside the evaluation (not a death): re-running would raise again.
                a, b = bounds[c]
                s = sa[a:b] if sa is not None else np.full(b - a, spec.seed, dtype=np.uint64)
                done[c] = _failed_results(b - a, spec.start_count, s, f"worker error: {e.cause!r}")
                chunk_failures += 1
            submit()
            if c in done and self.on_chunk is not None:
                self.on_chunk(len(done), len(bounds))
        t_gather = time.perf_counter()
        out = concat_results([done[c] for c in range(len(bounds))])
        self.stats = {
            "chunks": len(bounds),
            "chunk_size": size,
            "reruns": reruns,
            "chunk_failures": chunk_failures,
            "submit_s": t_submit,
            "concat_s": time.perf_counter() - t_gather,
            "total_s": time.perf_counter() - t0,
        }
        return out

    __call__ = evaluate

    def shutdown(self) -> None:
        """Kills the actors (and the local Ray this evaluator started, if it did)."""
        ray = self._ray
        for a in self._actors:
            try:
                ray.kill(a, no_restart=True)
            except Exception:  # already gone
                pass
        self._actors = []
        self._resting = {}
        if self._started_ray:
            ray.shutdown()
            self._started_ray = False

    def __enter__(self) -> "RayEvaluator":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.shutdown()
