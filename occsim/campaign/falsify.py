"""Falsification search: per scenario and planner, a cross-entropy method over the pursuer's
spawn parameters that drives the closest approach (``min_gap_to_pursuer_m``, 0 at contact)
toward zero.

The search distribution is a clipped Gaussian over (spawn time, position fraction, speed
fraction, trigger time), each scaled to [0, 1] over its range, times two categoricals (lane
option, behaviour). Iteration 0 samples uniformly; each later iteration refits to the best
``elite_frac`` of the previous population. Every iteration (all scenario x planner pairs
together) is one batch, so the search is durable and resumable: its random draws depend only
on the seed and on earlier results, which the journals replay. Layout::

    DIR/falsify/it<k>/        the batch of iteration k (journal, runs.parquet)
    DIR/falsify/search.parquet   one row per candidate: parameters, score, replay file if it collided
    DIR/falsify/best/*.toml   the closest approach of each scenario x planner, replayable
    DIR/falsify/failures/*.toml  every collision of the search, replayable
    DIR/falsify/summary.md    the best table
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from occsim.batch.runner import run_batch
from occsim.campaign.config import CampaignConfig, FalsifySettings
from occsim.campaign.space import SEED_LIMIT, PursuerSample, SampleSpace, sample_at, stable_key
from occsim.campaign.replay import prune, write_replay
from occsim.campaign.runs import run_spec
from occsim.batch.grid import Experiment, RunSpec
from occsim.batch.outputs import atomic_write_bytes
from occsim.reporting.report import to_markdown
from occsim.batch.runs_table import write_runs_table

FALSIFY = "falsify"
SEARCH_TABLE = "search.parquet"
BEST = "best"
FAILURES = "failures"
SUMMARY_MD = "summary.md"
# share of each categorical spread uniformly, so that no lane or behaviour is ever ruled out
CATEGORY_FLOOR = 0.1


@dataclass(frozen=True, eq=False)
class SearchState:
    """The search distribution of one scenario x planner.

    Attributes:
        mean: (4,) mean of (spawn, pos, speed, trigger), each scaled to [0, 1] [-].
        std: (4,) their standard deviations, same units [-].
        lane_p: (L,) probability of each lane option.
        behaviour_p: (B,) probability of each of the space's behaviours.
    """

    mean: np.ndarray
    std: np.ndarray
    lane_p: np.ndarray
    behaviour_p: np.ndarray


@dataclass(frozen=True)
class Candidate:
    """One point the search evaluates.

    Attributes:
        sample: the pursuer and seed.
        lane_k: index of its lane option.  behaviour_k: index of its behaviour in the space.
        unit: (spawn, pos, speed, trigger) scaled to [0, 1] [-].
        iteration: search iteration.
    """

    sample: PursuerSample
    lane_k: int
    behaviour_k: int
    unit: tuple[float, float, float, float]
    iteration: int


def initial_state(space: SampleSpace) -> SearchState:
    n_b = len(space.behaviours)
    return SearchState(np.full(4, 0.5), np.full(4, 0.5), space.lane_probabilities(), np.full(n_b, 1.0 / n_b))


def propose(space: SampleSpace, state: SearchState, rng: np.random.Generator, n: int, label: str,
            iteration: int) -> list[Candidate]:
    """``n`` candidates: uniform at iteration 0, else from ``state``."""
    out = []
    for j in range(n):
        lane_k = int(rng.choice(len(space.lanes), p=state.lane_p))
        behaviour_k = int(rng.choice(len(space.behaviours), p=state.behaviour_p))
        unit = rng.uniform(0.0, 1.0, 4) if iteration == 0 else np.clip(rng.normal(state.mean, state.std), 0.0, 1.0)
        seed = int(rng.integers(SEED_LIMIT))
        sample = sample_at(space, lane_k, space.behaviours[behaviour_k], unit, seed, f"{label}#it{iteration}-{j}")
        out.append(Candidate(sample, lane_k, behaviour_k, tuple(float(u) for u in unit), iteration))
    return out


def _blend(old: np.ndarray, new: np.ndarray, weight: float) -> np.ndarray:
    return weight * new + (1.0 - weight) * old


def refit(state: SearchState, candidates: list[Candidate], scores: list[float], settings: FalsifySettings) \
        -> SearchState:
    """The distribution refitted to the elite (lowest-score) candidates; a population with no
    finite score (the pursuer never appeared) leaves it unchanged."""
    finite = [k for k, s in enumerate(scores) if math.isfinite(s)]
    if not finite:
        return state
    n_elite = max(1, math.ceil(settings.elite_frac * len(candidates)))
    elite = sorted(finite, key=lambda k: (scores[k], k))[:n_elite]
    units = np.array([candidates[k].unit for k in elite])
    mean = _blend(state.mean, units.mean(axis=0), settings.smoothing)
    std = np.maximum(_blend(state.std, units.std(axis=0), settings.smoothing), settings.min_std)

    def categorical(old: np.ndarray, picks: list[int]) -> np.ndarray:
        freq = np.bincount(picks, minlength=len(old)) / len(picks)
        p = _blend(old, freq, settings.smoothing)
        p = (1.0 - CATEGORY_FLOOR) * p + CATEGORY_FLOOR / len(p)
        return p / p.sum()

    return SearchState(mean, std, categorical(state.lane_p, [candidates[k].lane_k for k in elite]),
                       categorical(state.behaviour_p, [candidates[k].behaviour_k for k in elite]))


def score(row: dict) -> float:
    """The objective of one episode row: the closest approach [m] (0 at contact with the
    pursuer); +inf when it failed or no pursuer ever appeared (nothing to minimise)."""
    if row.get("status") != "ok":
        return math.inf
    if row.get("collided") and str(row.get("collision_with", "")).startswith("pursuer"):
        return 0.0
    gap = row.get("min_gap_to_pursuer_m")
    return float(gap) if gap is not None and math.isfinite(float(gap)) else math.inf


@dataclass(frozen=True, eq=False)
class SearchResult:
    """Attributes:
        table: one row per evaluated candidate (``DIR/falsify/search.parquet``).
        best: one row per scenario x planner: the closest approach found and its parameters.
        markdown: ``best`` as Markdown.
        files: the replay file of each best candidate, in ``best`` order.
    """

    table: pd.DataFrame
    best: pd.DataFrame
    markdown: str
    files: tuple[Path, ...]


def _rng(seed: int, label: str, planner: str, iteration: int) -> np.random.Generator:
    return np.random.default_rng([int(seed), stable_key(label), stable_key(planner), int(iteration)])


def run_search(config: CampaignConfig, labels: dict, out_dir: Path, runner, *, progress: bool = True,
               fresh: bool = False) -> SearchResult:
    """Run (or resume; ``fresh``: run again) the search for every scenario x planner of
    ``config`` (``labels``: label -> ``campaign.LabelInfo``); a pair stops as soon as it has
    found a contact (no approach can be closer)."""
    settings = config.falsify
    folder = Path(out_dir) / FALSIFY
    pairs = [(label, planner) for label in config.labels for planner in config.planners]
    states = {pair: initial_state(config.space(pair[0])) for pair in pairs}
    best: dict[tuple, tuple[float, Candidate]] = {}
    records = []
    for k in range(settings.iterations):
        active = [p for p in pairs if p not in best or best[p][0] > 0.0]
        if not active:
            break
        batch: dict[str, tuple[tuple, Candidate, RunSpec]] = {}
        for label, planner in active:
            space = config.space(label)
            rng = _rng(config.seed, label, planner, k)
            for cand in propose(space, states[(label, planner)], rng, settings.population, label, k):
                run = run_spec(label, space, cand.sample, planner, labels[label])
                batch.setdefault(run.run_id, ((label, planner), cand, run))
        # the campaign file is copied beside each iteration's journal, as a batch does
        source = config.source if config.source is not None else folder / "no-source"
        experiment = Experiment(f"{config.name}-falsify-it{k}", "falsification search",
                                tuple(run for _, _, run in batch.values()), (), source)
        result = run_batch(experiment, folder / f"it{k}", runner, progress=progress, fresh=fresh)
        rows = {r["run_id"]: r for r in result.table.to_dict("records")}
        by_pair: dict[tuple, tuple[list, list]] = {p: ([], []) for p in active}
        for run_id, (pair, cand, _) in batch.items():
            row = rows[run_id]
            value = score(row)
            by_pair[pair][0].append(cand)
            by_pair[pair][1].append(value)
            replay = ""
            if row.get("status") == "ok" and row.get("collided"):
                # every collision of the search is kept, not only the best candidate's
                note = (f"falsification search: {pair[1]} collided with {row.get('collision_with')} at "
                        f"t = {row.get('first_collision_time_s'):.1f} s")
                replay = str(write_replay(folder / FAILURES, cand.sample, pair[1], note))
            records.append({"scenario": pair[0], "planner": pair[1], "iteration": k, "score_m": value,
                            "run_id": run_id, "status": row.get("status"), "collided": row.get("collided"),
                            "collision_with": row.get("collision_with"), **cand.sample.columns(),
                            "seed": cand.sample.seed, "replay_file": replay})
            if value < best.get(pair, (math.inf, None))[0]:
                best[pair] = (value, cand)
        for pair, (cands, values) in by_pair.items():
            states[pair] = refit(states[pair], cands, values, settings)
    return _write(folder, config, pairs, best, records)


def _write(folder: Path, config: CampaignConfig, pairs, best, records) -> SearchResult:
    table = pd.DataFrame(records)
    if len(table):
        write_runs_table(folder / SEARCH_TABLE, table)
    prune(folder / FAILURES, [Path(r["replay_file"]) for r in records if r["replay_file"]])
    rows, files = [], []
    for label, planner in pairs:
        if (label, planner) not in best:
            rows.append({"scenario": label, "planner": planner, "closest_m": float("nan")})
            continue
        value, cand = best[(label, planner)]
        note = (f"falsification search: closest approach {value:.3f} m for {planner} "
                f"(iteration {cand.iteration})")
        path = write_replay(folder / BEST, cand.sample, planner, note)
        files.append(path)
        s = cand.sample
        rows.append({"scenario": label, "planner": planner, "closest_m": value, "contact": value == 0.0,
                     "iteration": cand.iteration, "lane": s.lane, "route": " ".join(s.route),
                     "behaviour": s.behaviour.value, "spawn_time_s": s.spawn_time_s, "pos_frac": s.pos_frac,
                     "speed_frac": s.speed_frac, "trigger_s": s.trigger_s, "seed": s.seed, "file": str(path)})
    prune(folder / BEST, files)
    frame = pd.DataFrame(rows)
    shown = frame.assign(file=[Path(f).name if isinstance(f, str) else f for f in frame.get("file", [])]) \
        if "file" in frame else frame
    markdown = to_markdown(shown)
    atomic_write_bytes(folder / SUMMARY_MD, markdown.encode())
    return SearchResult(table, frame, markdown, tuple(files))
