"""Campaign files: the sampling space per scenario, validated up front (one-line errors).

A campaign TOML (``experiments/campaign*.toml``)::

    name = "campaign"
    episodes = 10                       # samples per scenario, each run by every planner
    planners = ["hybrid", "baseline", "naive"]
    seed = 0

    [falsify]                           # cross-entropy search (``iterations = 0``: none)
    iterations = 0
    population = 12

    [[scenario]]
    name = "summit"                     # built-in name or a path relative to this file
    duration_s = 16.0                   # optional episode length override [s]
    spawn_time_s = [0.0, 8.0]           # (low, high) ranges; these three are optional
    speed_frac = [0.0, 1.0]
    trigger_s = [0.0, 4.0]
    behaviours = ["stopped", "constant"]    # optional; default all five
    set = { "ego.start_s" = 200.0 }     # optional fixed overrides of every sample
    [[scenario.lane]]
    lane = "E0_0"
    route = ["E0"]
    pos_frac = [0.0, 0.15]              # optional; default [0, 1]
    weight = 3.0                        # optional; default 1
    spawn_time_s = [0.0, 1.5]           # optional; default the scenario's range

    [generated]                         # optional: drawn junctions (see ``generated.py``)
    count = 6
    seed = 0

A scenario given on the command line that the file does not describe gets a default space:
the lanes and routes of its own pursuers, spawn times over the first third of the episode.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from occsim.errors import OccsimInputError
from occsim.batch.grid import load_scenario_values
from occsim.campaign.generated import GeneratedFamily, parse_generated
from occsim.campaign.space import ALL_BEHAVIOURS, LaneOption, SampleSpace
from occsim.planning.base import PlannerKind
from occsim.planning.registry import parse_planner
from occsim.scenarios.loader import locate_scenario
from occsim.scenarios.model import Behaviour
from occsim.scenarios.validation import (Where, check_keys, choice_list, flatten, integer, interval, number,
                                         planner_list, read_toml, string)

_TOP = {"name", "description", "episodes", "planners", "seed", "falsify", "scenario", "generated"}
_ENTRY = {"name", "duration_s", "spawn_time_s", "speed_frac", "trigger_s", "behaviours", "lane", "set"}
_LANE = {"lane", "route", "pos_frac", "weight", "spawn_time_s"}
_FALSIFY = {"iterations", "population", "elite_frac", "min_std", "smoothing"}


@dataclass(frozen=True)
class FalsifySettings:
    """Cross-entropy search settings.

    Attributes:
        iterations: search iterations per scenario x planner (0: no search) [-].
        population: candidates per iteration [-].
        elite_frac: share of each population the next distribution is fitted to [-].
        min_std: floor of the search distribution's standard deviation, in units of each
            parameter's range, so that the search never collapses onto one point [-].
        smoothing: weight of the freshly fitted distribution against the previous one [-].
    """

    iterations: int = 0
    population: int = 12
    elite_frac: float = 0.25
    min_std: float = 0.05
    smoothing: float = 0.7


@dataclass(frozen=True)
class CampaignConfig:
    """A parsed, validated campaign.

    Attributes:
        name: campaign name.
        description: free text.
        episodes: samples per scenario (every planner runs each) [-].
        planners: planner names, in table order.
        seed: campaign seed (all samples and SUMO seeds derive from it).
        labels: the scenarios as named in the file or on the command line, in order.
        spaces: the sampling space of each label.
        falsify: search settings.
        source: the campaign file (None for a campaign built in code).
        generated: the generated-junction family still to be built into the output folder
            (``generated.materialise`` appends its scenarios to ``labels`` and ``spaces``).
    """

    name: str
    description: str
    episodes: int
    planners: tuple[str, ...]
    seed: int
    labels: tuple[str, ...]
    spaces: tuple[SampleSpace, ...]
    falsify: FalsifySettings = FalsifySettings()
    source: Path | None = None
    generated: GeneratedFamily | None = None

    def space(self, label: str) -> SampleSpace:
        return self.spaces[self.labels.index(label)]


def _lane(raw: Any, where: Where) -> LaneOption:
    raw = check_keys(raw, _LANE, where)
    lane, route = raw.get("lane"), raw.get("route")
    if not isinstance(lane, str) or not isinstance(route, list) or not route \
            or not all(isinstance(e, str) for e in route):
        raise OccsimInputError(f"{where} needs lane (a lane id) and route (a list of edge ids)")
    return LaneOption(lane, tuple(route), interval(raw.get("pos_frac", [0.0, 1.0]), where / "pos_frac", 0.0, 1.0),
                      number(raw.get("weight", 1.0), where / "weight", 0.0, open_lo=True),
                      interval(raw["spawn_time_s"], where / "spawn_time_s", 0.0) if "spawn_time_s" in raw else None)


def _fixed(raw: Any, where: Where) -> tuple[tuple[str, Any], ...]:
    if not isinstance(raw, dict):
        raise OccsimInputError(f"{where} must be a table of scenario keys")
    flat = flatten(raw)
    for key, value in flat.items():
        if key.split(".")[0] in ("pursuer", "duration_s"):
            raise OccsimInputError(f"{where}: {key!r} is set by the campaign itself")
        # replay files write these as TOML dotted keys, which can name tables but not list items
        if any(part.isdigit() for part in key.split(".")):
            raise OccsimInputError(f"{where}: {key!r} addresses a list item, which a campaign cannot set")
        scalars = (str, int, float, bool)
        if not (isinstance(value, scalars) or (isinstance(value, list) and all(isinstance(v, scalars) for v in value))):
            raise OccsimInputError(f"{where}: {key!r} must be a number, string, boolean or a list of them")
    return tuple(sorted(flat.items()))


def parse_entry(raw: dict, where: Where, resolve) -> tuple[str, SampleSpace]:
    """(label, space) of one ``[[scenario]]`` table; ``resolve(name)`` gives the scenario spec."""
    raw = check_keys(raw, _ENTRY, where)
    label = raw.get("name")
    if not isinstance(label, str) or not label:
        raise OccsimInputError(f"{where} needs a name (built-in name or path)")
    lanes = raw.get("lane", [])
    if not isinstance(lanes, list) or not lanes:
        raise OccsimInputError(f"{where} ({label}) needs at least one [[scenario.lane]] table")
    duration = raw.get("duration_s")
    space = SampleSpace(
        scenario=resolve(label), lanes=tuple(_lane(l, where / "lane" / i) for i, l in enumerate(lanes)),
        spawn_time_s=interval(raw.get("spawn_time_s", [0.0, 6.0]), where / "spawn_time_s", 0.0),
        speed_frac=interval(raw.get("speed_frac", [0.0, 1.0]), where / "speed_frac", 0.0, 1.0),
        trigger_s=interval(raw.get("trigger_s", [0.0, 4.0]), where / "trigger_s", 0.0),
        behaviours=choice_list(raw["behaviours"], where / "behaviours", Behaviour) if "behaviours" in raw
        else ALL_BEHAVIOURS,
        duration_s=None if duration is None else number(duration, where / "duration_s", 0.0, open_lo=True),
        fixed=_fixed(raw.get("set", {}), where / "set"))
    return label, space


def _falsify(raw: Any, where: Where) -> FalsifySettings:
    raw = check_keys(raw, _FALSIFY, where)
    d = FalsifySettings()
    return FalsifySettings(
        iterations=integer(raw.get("iterations", d.iterations), where / "iterations", 0),
        population=integer(raw.get("population", d.population), where / "population", 2),
        elite_frac=number(raw.get("elite_frac", d.elite_frac), where / "elite_frac", 0.0, 1.0, open_lo=True),
        min_std=number(raw.get("min_std", d.min_std), where / "min_std", 0.0, 1.0, open_lo=True),
        smoothing=number(raw.get("smoothing", d.smoothing), where / "smoothing", 0.0, 1.0, open_lo=True))


def parse_campaign(raw: dict, source: Path) -> CampaignConfig:
    """Validate the file's structure (the scenarios themselves are checked by
    :func:`occsim.campaign.runs.check_spaces`, which needs the networks)."""
    where = str(source)
    at = Where(where)
    raw = check_keys(raw, _TOP, at)

    def resolve(name: str) -> str:
        try:
            return locate_scenario(name, source.parent)
        except OccsimInputError as exc:
            raise OccsimInputError(f"{where}: {exc}") from None

    name = string(raw.get("name", source.stem), at / "name")
    description = string(raw.get("description", ""), at / "description")
    entries = raw.get("scenario", [])
    generated = parse_generated(raw["generated"], at / "generated") if "generated" in raw else None
    if not isinstance(entries, list) or (not entries and generated is None):
        raise OccsimInputError(f"{where}: no scenarios (add [[scenario]] tables or a [generated] family)")
    parsed = [parse_entry(e, at / "scenario" / i, resolve) for i, e in enumerate(entries)]
    labels = [label for label, _ in parsed]
    if len(set(labels)) != len(labels):
        raise OccsimInputError(f"{where}: a scenario is listed twice ({labels})")
    return CampaignConfig(
        name=name, description=description, episodes=integer(raw.get("episodes", 10), at / "episodes", 1),
        planners=planner_list(raw.get("planners", [k.value for k in PlannerKind]), where),
        seed=integer(raw.get("seed", 0), at / "seed", 0), labels=tuple(labels),
        spaces=tuple(s for _, s in parsed), falsify=_falsify(raw.get("falsify", {}), at / "falsify"),
        source=source, generated=generated)


def load_campaign(path: str | Path) -> CampaignConfig:
    """Read and validate a campaign TOML; raises :class:`OccsimInputError` (one line)."""
    path = Path(path)
    raw = read_toml(path, "campaign")
    return parse_campaign(raw, path)


def default_space(spec: str, label: str) -> SampleSpace:
    """The space of a scenario the campaign file does not describe: its own pursuers' lanes
    and routes, every behaviour, spawn times over the first third of the episode."""
    scenario = load_scenario_values(spec, ())
    options = tuple(dict.fromkeys(LaneOption(p.lane, p.route) for p in scenario.pursuers))
    if not options:
        raise OccsimInputError(f"scenario {label!r} has no pursuer to take lanes from and is not described "
                               "in the campaign file (add a [[scenario]] table with [[scenario.lane]] entries)")
    return SampleSpace(scenario=spec, lanes=options, spawn_time_s=(0.0, round(scenario.duration_s / 3, 3)))


def select(config: CampaignConfig, names: list[str] | None, *, episodes: int | None = None,
           planners: tuple[str, ...] | None = None, seed: int | None = None,
           falsify_iterations: int | None = None) -> CampaignConfig:
    """The campaign restricted to ``names`` (labels of the file, ``generated`` for its
    generated-junction family, or any built-in or path) with command-line settings layered
    over the file's."""
    labels, spaces = list(config.labels), list(config.spaces)
    generated = config.generated
    if names is not None:
        if not names:
            raise OccsimInputError("--scenarios: give at least one scenario")
        if "generated" in names and generated is None:
            raise OccsimInputError("--scenarios generated: the campaign file has no [generated] family")
        generated = generated if "generated" in names else None
        chosen = []
        for name in dict.fromkeys(n for n in names if n != "generated"):
            if name in config.labels:
                chosen.append((name, config.space(name)))
            else:
                chosen.append((name, default_space(locate_scenario(name, Path.cwd()), name)))
        labels, spaces = [c[0] for c in chosen], [c[1] for c in chosen]
    for flag, value in (("--episodes", episodes), ("--falsify-iterations", falsify_iterations)):
        if value is not None and value < (1 if flag == "--episodes" else 0):
            raise OccsimInputError(f"{flag} must be >= {1 if flag == '--episodes' else 0}, got {value}")
    if seed is not None and seed < 0:
        raise OccsimInputError(f"--seed must be >= 0, got {seed}")
    falsify = config.falsify if falsify_iterations is None else replace(config.falsify, iterations=falsify_iterations)
    return replace(config, labels=tuple(labels), spaces=tuple(spaces), generated=generated,
                   episodes=config.episodes if episodes is None else episodes,
                   planners=config.planners if planners is None else tuple(parse_planner(p) for p in planners),
                   seed=config.seed if seed is None else seed, falsify=falsify)
