"""Experiment files: the grid of scenarios x planners x seeds x sweeps, validated up front.

An experiment TOML (``experiments/*.toml``)::

    name = "smoke"                      # default: the file's stem
    description = "what it is for"
    planners = ["naive", "hybrid"]      # default: all three
    seeds = 2                           # a count (0, 1) or a list [3, 7]
    traces = "first_seed"               # none | first_seed | all: keep DIR/traces/<run_id>.parquet
    scenarios = ["summit", "my/own.toml"]   # built-in names or paths relative to this file
    animate = ["summit"]                # keep the scene of these scenarios' first seed (GIFs)

    [set]                               # fixed overrides for every scenario
    duration_s = 5.0

    [sweep]                             # full grid over any scenario key
    "traffic.density_scale" = [0.5, 1.0, 2.0]

    [[scenario]]                        # an entry with its own settings
    name = "junction_pass_traffic"
    seeds = [0, 1, 2]                   # replaces the top-level seeds (also: planners, sweep)
    set = { "pursuer.0.spawn_time_s" = 1.5 }   # merged over the top-level [set]

Dotted keys may be quoted or not (``pursuer.0.spawn_time_s = 1`` nests in TOML; it is
flattened back). Precedence: top-level ``set`` < entry ``set`` < sweep value.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import hashlib
import itertools
import json
from dataclasses import dataclass, replace
from enum import Enum
from pathlib import Path
from typing import Any

from occsim.errors import OccsimInputError
from occsim.planning.base import PlannerKind
from occsim.planning.registry import planner_name
from occsim.scenarios.loader import build_scenario, locate_scenario, resolve_raw
from occsim.scenarios.validation import (Where, apply_override, check_keys, choice, flatten, planner_list,
                                         read_toml, string)
from occsim.scenarios.model import Scenario

_TOP_KEYS = {"name", "description", "planners", "seeds", "traces", "scenarios", "scenario", "set", "sweep",
             "animate"}
_ENTRY_KEYS = {"name", "planners", "seeds", "set", "sweep"}
_LISTED = "_listed_as"  # where an entry sits in the file (for messages); not a file key


class TracePolicy(str, Enum):
    """Which runs keep their per-tick trace (for figures)."""

    NONE = "none"
    FIRST_SEED = "first_seed"  # the first seed of every scenario x planner x sweep point
    ALL = "all"


@dataclass(frozen=True)
class RunSpec:
    """One episode of the grid.

    Attributes:
        scenario: the scenario as named in the experiment (built-in name or path as written).
        planner: planner name (a built-in kind, an entry point or ``module:Class``; a
            ``PlannerKind`` is stored as its value).
        seed: SUMO seed.
        overrides: (key, value) scenario overrides, sorted by key.
        scenario_path: what the worker loads: the built-in name or the absolute path.
        keep_trace: whether the worker returns the trace.
        scenario_name, variant: the loaded scenario's own name and variant label.
        keep_scene: whether the worker also returns every other vehicle's poses (animations).
        digest: fingerprint of what the run simulates (the loaded scenario and the contents of
            its SUMO files); a journalled row with another digest is stale.
    """

    scenario: str
    planner: str
    seed: int
    overrides: tuple[tuple[str, Any], ...]
    scenario_path: str
    keep_trace: bool = False
    scenario_name: str = ""
    variant: str = ""
    keep_scene: bool = False
    digest: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "planner", planner_name(self.planner))

    @property
    def run_id(self) -> str:
        """Stable 16-hex-digit hash of (scenario, planner, seed, sorted overrides)."""
        key = json.dumps([self.scenario, self.planner, self.seed, [list(kv) for kv in self.overrides]],
                         sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(key.encode()).hexdigest()[:16]

    def overrides_text(self) -> str:
        """``key=value; key=value`` with TOML-style literals (for tables and messages)."""
        return "; ".join(f"{k}={json.dumps(v)}" for k, v in self.overrides)


@dataclass(frozen=True)
class Experiment:
    """A parsed, validated experiment.

    Attributes:
        name: experiment name.
        description: free text.
        runs: every run of the grid, in grid order, without duplicates.
        sweep_keys: scenario keys that vary over the grid (sweep keys), sorted.
        source: the TOML file.
        animate: scenarios (as named in the grid) to draw as bird's-eye animations.
    """

    name: str
    description: str
    runs: tuple[RunSpec, ...]
    sweep_keys: tuple[str, ...]
    source: Path
    animate: tuple[str, ...] = ()


def load_scenario_values(spec: str, overrides: tuple[tuple[str, Any], ...] | list, base: Path | None = None) -> Scenario:
    """Like ``load_scenario`` but with typed override values (straight from TOML)."""
    from occsim.scenarios.network_check import check_against_network

    raw, source, name = resolve_raw(spec, base)
    raw = copy.deepcopy(raw)
    for key, value in overrides:
        apply_override(raw, key, copy.deepcopy(value))
    scenario = build_scenario(raw, source, name)
    check_against_network(scenario)
    return scenario


@functools.lru_cache(maxsize=64)
def _file_digest(path: Path, mtime_ns: int, size: int) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def scenario_digest(scenario: Scenario) -> str:
    """16 hex digits over the scenario's fields and its network, additional and route files'
    bytes: a changed network or scenario file changes it, a moved checkout does not."""
    fields = dataclasses.asdict(scenario)
    fields.pop("source", None)
    files = [Path(p) for p in (scenario.net_file, *scenario.additional_files, *scenario.route_files)]
    for key in ("net_file", "additional_files", "route_files"):
        fields.pop(key)
    contents = [_file_digest(p, p.stat().st_mtime_ns, p.stat().st_size) for p in files]
    text = json.dumps([fields, contents], sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


# SUMO's --seed is a C int: a larger seed would fail every run at SUMO's start-up
SEED_MAX = 2 ** 31 - 1


def _seeds(value: Any, where: str) -> tuple[int, ...]:
    if isinstance(value, int) and not isinstance(value, bool):
        if not 1 <= value <= SEED_MAX + 1:
            raise OccsimInputError(f"{where}: seeds must be a count >= 1 or a list of seeds, got {value}")
        return tuple(range(value))
    if isinstance(value, list) and value and all(isinstance(s, int) and not isinstance(s, bool) and 0 <= s <= SEED_MAX
                                                 for s in value):
        return tuple(dict.fromkeys(value))
    raise OccsimInputError(f"{where}: seeds must be a count >= 1 or a non-empty list of seeds from 0 to "
                           f"{SEED_MAX}, got {value!r}")


def _table(value: Any, where: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise OccsimInputError(f"{where} must be a table of scenario keys")
    return flatten(value)


def _sweep(value: Any, where: str) -> dict[str, list]:
    out = _table(value, where)
    for key, values in out.items():
        if not isinstance(values, list) or not values:
            raise OccsimInputError(f"{where}: {key!r} must be a non-empty list of values, got {values!r}")
    return out


def _entries(raw: dict, where: str) -> list[dict]:
    entries: list[dict] = []
    names = raw.get("scenarios", [])
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise OccsimInputError(f"{where}: scenarios must be a list of scenario names or paths")
    entries += [{"name": n, _LISTED: f"scenarios.{i}"} for i, n in enumerate(names)]
    tables = raw.get("scenario", [])
    if not isinstance(tables, list):
        raise OccsimInputError(f"{where}: [[scenario]] must be an array of tables")
    for i, entry in enumerate(tables):
        check_keys(entry, _ENTRY_KEYS, Where(where, f"scenario.{i}"))
        if not isinstance(entry.get("name"), str):
            raise OccsimInputError(f"{where}: scenario.{i} needs a name (built-in name or path)")
        entries.append({**entry, _LISTED: f"scenario.{i}"})
    if not entries:
        raise OccsimInputError(f"{where}: no scenarios (give scenarios = [...] or [[scenario]] tables)")
    return entries


def parse_experiment(raw: dict, source: Path) -> Experiment:
    """Expand and validate the grid; every scenario x sweep point is loaded once so a bad key
    fails here, before any run, with a one-line message."""
    where = str(source)
    at = Where(where)
    check_keys(raw, _TOP_KEYS, at)
    name = string(raw.get("name", source.stem), at / "name")
    description = string(raw.get("description", ""), at / "description")
    traces = choice(raw.get("traces", "none"), at / "traces", TracePolicy)
    planners = planner_list(raw.get("planners", [k.value for k in PlannerKind]), where)
    seeds = _seeds(raw.get("seeds", 1), where)
    common = _table(raw.get("set", {}), f"{where}: [set]")
    sweep = _sweep(raw.get("sweep", {}), f"{where}: [sweep]")
    runs: dict[str, RunSpec] = {}
    sweep_keys: set[str] = set()
    listed: dict[str, tuple[str, str]] = {}  # what a worker loads -> (where listed, name as written)
    for i, entry in enumerate(_entries(raw, where)):
        spec = entry["name"]
        ctx = f"{where}: scenario {spec!r}"
        e_planners = planner_list(entry["planners"], ctx) if "planners" in entry else planners
        e_seeds = _seeds(entry["seeds"], ctx) if "seeds" in entry else seeds
        e_sweep = _sweep(entry["sweep"], f"{ctx} sweep") if "sweep" in entry else sweep
        fixed = {**common, **(_table(entry["set"], f"{ctx} set") if "set" in entry else {})}
        sweep_keys.update(k for k, v in e_sweep.items() if len(v) > 1)
        try:
            path = locate_scenario(spec, source.parent)
        except OccsimInputError as exc:
            raise OccsimInputError(f"{where}: {exc}") from None
        # the report groups runs by scenario: one named twice would merge two entries' runs
        # (or run the same ones twice under two names, for two spellings of one file)
        earlier = listed.get(path)
        if earlier is not None:
            same = "is listed twice" if earlier[1] == spec else f"names the same scenario as {earlier[1]!r}"
            raise OccsimInputError(f"{where}: scenario {spec!r} ({entry[_LISTED]}) {same} ({earlier[0]}); "
                                   "list each scenario once (variants: a [sweep], or a scenario file that extends it)")
        listed[path] = (entry[_LISTED], spec)
        keys = sorted(e_sweep)
        for point in itertools.product(*(e_sweep[k] for k in keys)):
            values = {**fixed, **dict(zip(keys, point))}
            overrides = tuple(sorted(values.items()))
            try:
                loaded = load_scenario_values(path, overrides)
                digest = scenario_digest(loaded)
            except OccsimInputError as exc:
                shown = "; ".join(f"{k}={json.dumps(v)}" for k, v in overrides)
                raise OccsimInputError(f"{ctx}{' with ' + shown if shown else ''}: {exc}") from None
            for planner in e_planners:
                for k, seed in enumerate(e_seeds):
                    keep = traces is TracePolicy.ALL or (traces is TracePolicy.FIRST_SEED and k == 0)
                    run = RunSpec(spec, planner, int(seed), overrides, path, keep, loaded.name, loaded.variant,
                                  digest=digest)
                    runs.setdefault(run.run_id, run)
    animate = raw.get("animate", [])
    named = {r.scenario for r in runs.values()}
    if not isinstance(animate, list) or not all(isinstance(a, str) and a in named for a in animate):
        raise OccsimInputError(f"{where}: animate must list scenarios of the grid ({', '.join(sorted(named))}), "
                               f"got {animate!r}")
    first_seed = {}
    for run in runs.values():
        first_seed.setdefault((run.scenario, run.planner, run.overrides), run.seed)
    for key, run in runs.items():
        if run.scenario in animate and run.seed == first_seed[(run.scenario, run.planner, run.overrides)]:
            runs[key] = replace(run, keep_trace=True, keep_scene=True)
    return Experiment(name=name, description=description, runs=tuple(runs.values()),
                      sweep_keys=tuple(sorted(sweep_keys)), source=source, animate=tuple(animate))


def load_experiment(path: str | Path) -> Experiment:
    """Read and validate an experiment TOML; raises :class:`OccsimInputError` (one line)."""
    path = Path(path)
    raw = read_toml(path, "experiment")
    return parse_experiment(raw, path)
