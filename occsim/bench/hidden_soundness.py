"""``occsim soundness``: the hidden set's soundness at scale (docs/DESIGN.md §7.2), a benchmark-style
run of ``occsim.hidden.soundness.check_world`` over many worlds, across worker processes.

The trajectories come from four *sources*: ``random`` (random lane graphs with random occlusion
histories, ``occsim.hidden.random_worlds``) and the built-in scenes' FOV sequences ``summit``,
``junction``, ``overtake`` (``occsim.bench.hidden.builtin_scene``, at 0.1 s and 0.5 s ticks).
Each source is cut into *chunks* of a fixed number of vehicles; chunk ``i`` of a source is
fully determined by ``(seed, source, i)``, so a run's chunks are the same whatever the number
of workers, and a smaller run (the CI tests) checks a prefix of a larger one's chunks.

``run(N)`` gives each source its share of ``N`` (``WEIGHTS``) and adds chunks until at least
that many trajectories were checked while hidden (a vehicle seen before its first tick, or one
that never drives into the graph, is sampled but not checked, so this counts only the ones that
tested the set).
"""

from __future__ import annotations

import math
import multiprocessing as mp
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import asdict, dataclass, field
from typing import Callable, Sequence

import numpy as np

from occsim.hidden.hidden_set import HiddenModel
from occsim.hidden.random_worlds import KINDS, random_graph, random_history, ring_graph
from occsim.hidden.soundness import SoundnessTally, Tracker, check_world, kernel_tracker
from occsim.odd import ODD

SOURCES = ("random", "summit", "junction", "overtake")
#: Share of the trajectories per source.
WEIGHTS = {"random": 0.4, "summit": 0.2, "junction": 0.2, "overtake": 0.2}
#: Vehicles per chunk.
CHUNK = {"random": 2000, "summit": 5000, "junction": 5000, "overtake": 5000}
#: Expected share of a chunk's vehicles that get checked while hidden (sizes the first round).
EXPECTED_HIDDEN = {"random": 0.78, "summit": 0.88, "junction": 0.88, "overtake": 0.88}
#: Random worlds: ticks per history, and the tick lengths [s] they cycle through.
RANDOM_TICKS = 40
RANDOM_DTS = (0.1, 0.25, 0.5)
#: Built-in scenes: the tick lengths [s] their chunks alternate between.
SCENE_DTS = (0.1, 0.5)


@dataclass(frozen=True)
class Chunk:
    """One world and one fleet. Attributes: source (one of ``SOURCES``), index (its place in
    the source's sequence), seed (the run's seed)."""

    source: str
    index: int
    seed: int

    def seeds(self) -> tuple[np.random.SeedSequence, np.random.SeedSequence]:
        """(world seed, fleet seed), independent streams derived from (seed, source, index)."""
        root = np.random.SeedSequence(self.seed, spawn_key=(SOURCES.index(self.source), self.index))
        world, fleet = root.spawn(2)
        return world, fleet

    def describe(self) -> str:
        if self.source == "random":
            world = "ring" if self.index % 8 == 7 else "graph"
            return f"random {world}, {KINDS[self.index % 3]}, dt {RANDOM_DTS[(self.index // 3) % 3]} s"
        return f"{self.source}, dt {SCENE_DTS[self.index % 2]} s"


def chunk_world(chunk: Chunk, odd: ODD):
    """(model, history, dt) of a chunk."""
    from occsim.bench.hidden import builtin_scene

    world_seed, _ = chunk.seeds()
    if chunk.source == "random":
        rng = np.random.default_rng(world_seed)
        graph = ring_graph() if chunk.index % 8 == 7 else random_graph(rng)
        kind = KINDS[chunk.index % 3]
        dt = RANDOM_DTS[(chunk.index // 3) % 3]
        history = random_history(rng, graph, RANDOM_TICKS, kind)
    else:
        scene = builtin_scene(chunk.source, dt=SCENE_DTS[chunk.index % 2])
        graph, history, dt = scene.graph, list(scene.visible), scene.dt
    return HiddenModel.of(graph, odd), history, dt


def run_chunk(chunk: Chunk, odd: ODD = ODD(),
              tracker: Callable[[HiddenModel], Tracker] = kernel_tracker) -> SoundnessTally:
    """Check one chunk: ``CHUNK[source]`` vehicles through its world."""
    model, history, dt = chunk_world(chunk, odd)
    _, fleet_seed = chunk.seeds()
    return check_world(model, history, dt, CHUNK[chunk.source], fleet_seed, tracker(model))


def _job(chunk: Chunk) -> tuple[Chunk, SoundnessTally, float]:
    t0 = time.perf_counter()
    tally = run_chunk(chunk)
    return chunk, tally, time.perf_counter() - t0


@dataclass(frozen=True)
class SourceResult:
    """One source's tally. Attributes: tally (summed over its chunks), chunks (how many),
    compute_s (the chunks' summed wall time in their workers [s])."""

    tally: SoundnessTally
    chunks: int
    compute_s: float


@dataclass(frozen=True)
class SoundnessRun:
    """A whole run. Attributes: target (trajectories to check while hidden, over all
    sources), seed, workers, sources (name -> SourceResult, in ``SOURCES`` order), wall_s
    (the run's wall time [s])."""

    target: int
    seed: int
    workers: int
    sources: dict[str, SourceResult] = field(default_factory=dict)
    wall_s: float = 0.0

    @property
    def total(self) -> SoundnessTally:
        return SoundnessTally.total([s.tally for s in self.sources.values()])

    def as_dict(self) -> dict:
        """The run as JSON-ready numbers (with the machine it ran on)."""
        from occsim.bench.suite import machine

        return {"target_hidden_trajectories": self.target, "seed": self.seed, "workers": self.workers,
                "wall_s": round(self.wall_s, 3), **machine(), "odd": asdict(ODD()),
                "sources": {name: {**s.tally.as_dict(), "chunks": s.chunks, "chunk_size": CHUNK[name],
                                   "compute_s": round(s.compute_s, 3)} for name, s in self.sources.items()},
                "total": self.total.as_dict()}


def targets(trajectories: int, sources: Sequence[str]) -> dict[str, int]:
    """Each source's share of ``trajectories`` (shares of the sources given, renormalised;
    rounded up, at least 1 each)."""
    w = sum(WEIGHTS[s] for s in sources)
    return {s: max(1, math.ceil(trajectories * WEIGHTS[s] / w)) for s in sources}


def run(trajectories: int, seed: int = 0, workers: int = 1, sources: Sequence[str] = SOURCES,
        progress: Callable[[int, int, int, float], None] | None = None) -> SoundnessRun:
    """Check at least ``trajectories`` hidden trajectories over ``sources`` (their shares of
    it), in ``workers`` processes (1: in this process). ``progress(checked, target, escapes,
    elapsed_s)`` is called after every chunk."""
    unknown = [s for s in sources if s not in SOURCES]
    if unknown:
        raise ValueError(f"unknown source {unknown[0]!r}; expected some of {', '.join(SOURCES)}")
    goal = targets(trajectories, sources)
    want = sum(goal.values())
    tallies = {s: SoundnessTally() for s in sources}
    counts = {s: 0 for s in sources}
    compute = {s: 0.0 for s in sources}
    t0 = time.perf_counter()
    pool = None
    if workers > 1:
        pool = ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"))
    try:
        while True:
            batch = []
            for s in sources:
                missing = goal[s] - tallies[s].hidden
                if missing <= 0:
                    continue
                done = tallies[s].trajectories
                share = tallies[s].hidden / done if done else EXPECTED_HIDDEN[s]
                n_new = max(1, math.ceil(missing / (max(share, 0.05) * CHUNK[s])))
                batch += [Chunk(s, counts[s] + k, seed) for k in range(n_new)]
                counts[s] += n_new
            if not batch:
                break
            for chunk, tally, secs in _execute(batch, pool):
                tallies[chunk.source] = tallies[chunk.source] + tally
                compute[chunk.source] += secs
                if progress is not None:
                    checked = sum(min(t.hidden, goal[s]) for s, t in tallies.items())
                    escapes = sum(t.escapes for t in tallies.values())
                    progress(checked, want, escapes, time.perf_counter() - t0)
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
    results = {s: SourceResult(tallies[s], counts[s], compute[s]) for s in sources}
    return SoundnessRun(target=trajectories, seed=seed, workers=workers, sources=results,
                        wall_s=time.perf_counter() - t0)


def _execute(batch: list[Chunk], pool):
    """Yield ``(chunk, tally, seconds)`` for every chunk of ``batch``, as they finish."""
    if pool is None:
        for chunk in batch:
            yield _job(chunk)
        return
    # the heavy chunks (0.1 s scenes: 121 ticks) first, so the workers finish together
    order = sorted(batch, key=lambda c: c.source == "random" or SCENE_DTS[c.index % 2] > 0.1)
    pending = {pool.submit(_job, c) for c in order}
    while pending:
        finished, pending = wait(pending, return_when=FIRST_COMPLETED)
        for fut in finished:
            yield fut.result()


def format_table(result: SoundnessRun) -> str:
    """The per-source table (plain text, aligned) with the totals and the wall time: sampled
    trajectories, those checked while hidden, those never seen, the containment checks, the
    escapes, the closest approaches (``SoundnessTally``) and the chunks' compute time."""
    head = ("source", "sampled", "checked", "never seen", "checks", "escapes",
            "closest front [m]", "closest rear [m]", "closest speed [m/s]", "compute [s]")

    def row(name, t: SoundnessTally, secs):
        return (name, f"{t.trajectories:,}", f"{t.hidden:,}", f"{t.never_seen:,}", f"{t.checks:,}",
                f"{t.escapes:,}", _gap(t.closest_front_m), _gap(t.closest_rear_m), _gap(t.closest_speed_mps),
                f"{secs:.1f}")
    rows = [row(n, s.tally, s.compute_s) for n, s in result.sources.items()]
    rows.append(row("total", result.total, sum(s.compute_s for s in result.sources.values())))
    width = [max(len(r[i]) for r in [head, *rows]) for i in range(len(head))]
    lines = ["  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(r, width)))
             for r in [head, *rows]]
    lines.append(f"wall time {result.wall_s:.1f} s on {result.workers} worker{'s' * (result.workers > 1)}, "
                 f"seed {result.seed}")
    return "\n".join(lines)


def _gap(x: float) -> str:
    return "-" if math.isinf(x) else f"{x:.2e}"
