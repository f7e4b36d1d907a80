"""``python -m shoal.evolve RUN.ron|RUN.toml [--ray ADDRESS] [--out DIR]``: pycma's ask/tell
over shoal's evaluations, resumable.

The run file is the ``shoal evolve`` run (``RUN.ron``: ``evaluation``, ``optimiser:
CmaEs(sigma, population)``, ``generations``, ``seed``, ``initial``, ``resample_starts``), or the
same fields in TOML (``RUN.toml``, with ``evaluation`` a RON string or ``spec = "FILE.ron"``,
and ``sigma``/``population`` at the top level). CMA-ES works in the unit box (gene = lo + u (hi −
lo)), minimising −fitness; a failed genome scores ``FAILED_FITNESS`` and ranks last.

After every generation ``DIR/checkpoint.pkl`` (the optimiser, numpy's generator, the best
genome and the history) is written to a temporary file and renamed over the old one, then
``DIR/generations.csv`` and ``DIR/best.json`` the same way. The same command run again resumes
after the last finished generation and ends identical to an uninterrupted run; a folder holding
another run's checkpoint is refused. ``--ray`` evaluates on a Ray cluster (``local`` starts one
on this machine); without it, ``shoal.evaluate`` runs here: both give the same numbers.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import pickle
import re
import sys
import time
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np

from ._evaluate import Results, evaluate
from ._shoal import FAILED_FITNESS, EvaluationSpec

CHECKPOINT_FORMAT = 1


# ---- RON, as much as a run file needs: values, with the source span of each struct field ----

_TOKEN = re.compile(
    r"""\s+|//[^\n]*|/\*.*?\*/
    |(?P<str>"(?:[^"\\]|\\.)*")
    |(?P<num>[-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|inf|NaN))
    |(?P<id>[A-Za-z_][A-Za-z0-9_]*)
    |(?P<p>[()\[\]{}:,])""",
    re.S | re.X,
)


class RunError(ValueError):
    """A run file that cannot be read, named with the field."""


def _tokens(text: str) -> List[Tuple[str, str, int, int]]:
    out, i = [], 0
    while i < len(text):
        m = _TOKEN.match(text, i)
        if not m:
            line = text.count("\n", 0, i) + 1
            raise RunError(f"line {line}: unexpected {text[i]!r}")
        kind = m.lastgroup
        if kind:
            out.append((kind, m.group(kind), m.start(), m.end()))
        i = m.end()
    return out


class _Ron:
    """Parses a RON value: structs (named or not) to dicts with ``__spans__``, tuples and lists
    to lists, ``Some(x)`` to ``x``, ``None`` to ``None``, enum variants to ``{"__variant__"}``."""

    def __init__(self, text: str):
        self.text, self.toks, self.i = text, _tokens(text), 0

    def peek(self, k: int = 0):
        j = self.i + k
        return self.toks[j] if j < len(self.toks) else ("eof", "", len(self.text), len(self.text))

    def take(self, want: Optional[str] = None):
        t = self.peek()
        if want is not None and t[1] != want:
            line = self.text.count("\n", 0, t[2]) + 1
            raise RunError(f"line {line}: expected {want!r}, found {t[1] or 'the end'!r}")
        self.i += 1
        return t

    def value(self) -> Any:
        kind, v, _, _ = self.peek()
        if kind == "str":
            self.take()
            return json.loads(v)
        if kind == "num":
            self.take()
            return float(v) if re.search(r"[.eEn]", v) else int(v)
        if v == "[":
            return self.seq("[", "]")
        if v == "(":
            return self.group(None)
        if kind == "id":
            self.take()
            if v in ("true", "false"):
                return v == "true"
            if v == "None":
                return None
            if self.peek()[1] == "(":
                if v == "Some":
                    self.take("(")
                    x = self.value()
                    self.take(")")
                    return x
                return self.group(v)
            return {"__variant__": v}
        raise RunError(f"line {self.text.count(chr(10), 0, self.peek()[2]) + 1}: unexpected {v!r}")

    def seq(self, open_: str, close: str) -> List[Any]:
        self.take(open_)
        out = []
        while self.peek()[1] != close:
            out.append(self.value())
            if self.peek()[1] != close:
                self.take(",")
        self.take(close)
        return out

    def group(self, name: Optional[str]) -> Any:
        if self.peek(1)[0] == "id" and self.peek(2)[1] == ":":
            self.take("(")
            out: Dict[str, Any] = {"__variant__": name, "__spans__": {}}
            while self.peek()[1] != ")":
                key = self.take()[1]
                self.take(":")
                start = self.peek()[2]
                out[key] = self.value()
                out["__spans__"][key] = (start, self.toks[self.i - 1][3])
                if self.peek()[1] != ")":
                    self.take(",")
            self.take(")")
            return out
        items = self.seq("(", ")")
        return {"__variant__": name, "__items__": items} if name else items


# ---- the run ----


@dataclass
class Run:
    spec: EvaluationSpec
    generations: int
    seed: int
    sigma: float
    population: Optional[int]
    initial: Optional[List[float]]
    resample_starts: bool

    def digest(self) -> str:
        d = {
            "spec": self.spec.to_json(),
            "generations": self.generations,
            "seed": self.seed,
            "sigma": self.sigma,
            "population": self.population,
            "initial": self.initial,
            "resample_starts": self.resample_starts,
        }
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()


def _check(fields: Dict[str, Any], origin: str) -> Run:
    def num(name, kind, default=None, lo=None):
        v = fields.get(name, default)
        if v is None:
            if default is None and name in ("generations",):
                raise RunError(f"{origin}: field `{name}` is missing")
            return v
        if kind is int and (isinstance(v, bool) or not isinstance(v, int)):
            raise RunError(f"{origin}: field `{name}` = {v!r}: must be an integer")
        if kind is float and (isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v)):
            raise RunError(f"{origin}: field `{name}` = {v!r}: must be a finite number")
        if lo is not None and v < lo:
            raise RunError(f"{origin}: field `{name}` = {v!r}: must be at least {lo}")
        return kind(v)

    spec = fields["__spec__"]
    generations = num("generations", int, lo=1)
    seed = num("seed", int, 0, lo=0)
    sigma = num("sigma", float, 0.25)
    if not sigma > 0:
        raise RunError(f"{origin}: field `sigma` = {sigma!r}: must be positive")
    population = num("population", int, None, lo=2)
    initial = fields.get("initial")
    if initial is not None:
        if not isinstance(initial, list) or len(initial) != spec.genome_length:
            raise RunError(f"{origin}: field `initial`: must be a list of {spec.genome_length} genes")
        initial = [float(x) for x in initial]
        if not np.isfinite(initial).all():
            raise RunError(f"{origin}: field `initial`: genes must be finite")
    resample = fields.get("resample_starts", False)
    if not isinstance(resample, bool):
        raise RunError(f"{origin}: field `resample_starts` = {resample!r}: must be true or false")
    return Run(spec, generations, seed, sigma, population, initial, resample)


def load_run(path: str) -> Run:
    """Reads ``RUN.ron`` (``shoal evolve``'s run file) or ``RUN.toml``."""
    text = open(path, encoding="utf-8").read()
    base = os.path.dirname(os.path.abspath(path))
    if path.endswith(".toml"):
        try:
            import tomllib
        except ImportError:  # Python < 3.11
            import tomli as tomllib  # type: ignore[no-redef]
        fields = tomllib.loads(text)
        if "spec" in fields:
            fields["__spec__"] = EvaluationSpec.load(os.path.join(base, fields["spec"]))
        elif "evaluation" in fields:
            fields["__spec__"] = EvaluationSpec.from_ron(fields["evaluation"], path + ": evaluation")
        else:
            raise RunError(f"{path}: field `spec` (a spec file) or `evaluation` (RON text) is missing")
        return _check(fields, path)
    parser = _Ron(text)
    top = parser.group(None) if parser.peek()[1] == "(" else parser.value()
    if not isinstance(top, dict) or "__spans__" not in top:
        raise RunError(f"{path}: a run is a struct `(evaluation: ..., optimiser: ..., generations: ...)`")
    if "evaluation" not in top:
        raise RunError(f"{path}: field `evaluation` is missing")
    a, b = top["__spans__"]["evaluation"]
    # The spec is read by shoal itself, from its own text.
    top["__spec__"] = EvaluationSpec.from_ron(text[a:b], path)
    opt = top.get("optimiser", {"__variant__": "CmaEs"})
    if opt.get("__variant__") != "CmaEs":
        raise RunError(f"{path}: field `optimiser` = {opt.get('__variant__')}: only CmaEs runs on pycma")
    for k in ("sigma", "population"):
        if k in opt:
            top[k] = opt[k]
    return _check(top, path)


# ---- files ----


def write_atomic(path: str, data: bytes) -> None:
    """Writes ``data`` to ``path`` so that a reader (or a restart) sees the old file or the new
    one, never a part: a temporary file beside it, flushed to disk, renamed over it."""
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _csv(history: List[Dict[str, Any]]) -> str:
    lines = ["generation,best,mean,median,worst,failed,evaluations"]
    for h in history:
        lines.append(
            f"{h['generation']},{h['best']!r},{h['mean']!r},{h['median']!r},{h['worst']!r},{h['failed']},{h['evaluations']}"
        )
    return "\n".join(lines) + "\n"


# ---- the loop ----


class Randn:
    """pycma's normal sampler on a generator of its own (``randn(lam, n)``), so that the
    optimiser's randomness is in its pickled state and nothing else in the process can draw
    from it."""

    def __init__(self, seed: int) -> None:
        self.rng = np.random.Generator(np.random.PCG64(seed))

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


def evolve(
    run: Run,
    out: str,
    evaluator: Callable[..., Results] = evaluate,
    log: Callable[[str], None] = print,
    on_generation: Optional[Callable[[int], None]] = None,
) -> Dict[str, Any]:
    """Runs (or resumes) ``run`` in folder ``out`` with ``evaluator`` (``shoal.evaluate`` or a
    ``RayEvaluator``); returns the final state (also in ``out/checkpoint.pkl``).
    ``on_generation(k)`` is called as generation ``k`` starts (tests use it)."""
    import cma

    os.makedirs(out, exist_ok=True)
    ckpt_path = os.path.join(out, "checkpoint.pkl")
    spec = run.spec
    lo, hi = spec.lower, spec.upper
    digest = run.digest()
    if os.path.exists(ckpt_path):
        with open(ckpt_path, "rb") as f:
            state = pickle.load(f)
        if state.get("format") != CHECKPOINT_FORMAT or state.get("run") != digest:
            raise RunError(f"{out} holds the checkpoint of another run: give another --out")
        np.random.set_state(state["np_random"])
        log(f"resuming after generation {state['generation'] - 1} from {ckpt_path}")
    else:
        x0 = (np.asarray(run.initial) - lo) / (hi - lo) if run.initial is not None else np.full(len(lo), 0.5)
        # numpy's global generator too, for any draw of pycma's outside its sampler.
        np.random.seed(run.seed)
        opts = {"verbose": -9, "randn": Randn(run.seed)}
        if run.population is not None:
            opts["popsize"] = run.population
        es = cma.CMAEvolutionStrategy(list(x0), run.sigma, opts)
        state = {
            "format": CHECKPOINT_FORMAT,
            "run": digest,
            "generation": 0,
            "es": es,
            "np_random": np.random.get_state(),
            "best": None,
            "history": [],
        }
    es = state["es"]
    while state["generation"] < run.generations:
        k = state["generation"]
        if on_generation is not None:
            on_generation(k)
        t0 = time.perf_counter()
        u = np.asarray(es.ask())
        genomes = lo + u * (hi - lo)
        seeds = None
        if run.resample_starts:
            seeds = np.full(len(genomes), spec.seed + k, dtype=np.uint64)
        t1 = time.perf_counter()
        r = evaluator(genomes, spec, seeds=seeds)
        t2 = time.perf_counter()
        es.tell(list(u), list(-r.fitness))
        t3 = time.perf_counter()
        i = int(np.argmax(r.fitness))
        if state["best"] is None or r.fitness[i] > state["best"]["fitness"]:
            state["best"] = {
                "generation": k,
                "fitness": float(r.fitness[i]),
                "genome": genomes[i].tolist(),
                "seed": int(r.seeds[i]),
                "evaluation": {key: v for key, v in r.records()[i].items() if key != "wall_s"},
            }
        f = r.fitness
        state["history"].append(
            {
                "generation": k,
                "best": float(f.max()),
                "mean": float(f.mean()),
                "median": float(np.median(f)),
                "worst": float(f.min()),
                "failed": int(r.failed.sum()),
                "evaluations": len(f),
            }
        )
        state["generation"] = k + 1
        state["np_random"] = np.random.get_state()
        write_atomic(ckpt_path, pickle.dumps(state))
        best = {k2: v for k2, v in state["best"].items()}
        best["gene_names"] = list(spec.gene_names)
        write_atomic(os.path.join(out, "generations.csv"), _csv(state["history"]).encode())
        write_atomic(os.path.join(out, "best.json"), (json.dumps(best, indent=1) + "\n").encode())
        t4 = time.perf_counter()
        h = state["history"][-1]
        log(
            f"generation {k} best {h['best']:.6g} mean {h['mean']:.6g} failed {h['failed']}"
            f" | ask {t1 - t0:.4f} s evaluate {t2 - t1:.3f} s tell {t3 - t2:.4f} s checkpoint {t4 - t3:.4f} s"
        )
    return state


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m shoal.evolve", description=__doc__.split("\n\n")[0])
    ap.add_argument("run", help="RUN.ron (shoal evolve's run file) or RUN.toml")
    ap.add_argument("--out", help="output folder (default: the run file's name without extension)")
    ap.add_argument("--ray", metavar="ADDRESS", help="evaluate on this Ray cluster; `local` starts one here")
    ap.add_argument("--actors", type=int, help="Ray actors (default: the cluster's CPUs / --cpus-per-actor)")
    ap.add_argument("--cpus-per-actor", type=int, default=1)
    ap.add_argument("--threads", type=int, help="threads without --ray (default: all cores)")
    a = ap.parse_args(argv)
    try:
        run = load_run(a.run)
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    out = a.out or os.path.splitext(a.run)[0]

    def log(s: str) -> None:
        print(s, flush=True)

    if a.ray is None:
        evolve(run, out, lambda g, s, seeds=None: evaluate(g, s, threads=a.threads, seeds=seeds), log)
        return 0
    from .distributed import RayEvaluator

    address = None if a.ray == "local" else a.ray
    with RayEvaluator(address=address, actors=a.actors, cpus_per_actor=a.cpus_per_actor) as ev:
        evolve(run, out, ev, log)
    return 0


if __name__ == "__main__":
    # Run as `shoal.evolve`, not `__main__`, so that the checkpoint's classes unpickle anywhere.
    from shoal.evolve import main as _main

    sys.exit(_main())
