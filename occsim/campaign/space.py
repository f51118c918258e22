"""What an adversarial campaign samples: per scenario, the pursuer's lane and route, spawn
time, position and speed over the tracked hidden set, behaviour and trigger time.

Every sample is drawn from its own generator, seeded by (campaign seed, scenario, index), so
sample ``k`` of a scenario is the same whatever else the campaign contains: a bigger campaign
extends a smaller one, and every planner runs exactly the same samples (a paired comparison).
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from typing import Any

import numpy as np

from occsim.scenarios.model import Behaviour

ALL_BEHAVIOURS: tuple[Behaviour, ...] = tuple(Behaviour)
# Sampled values are rounded so that saved scenario files stay readable; the rounded value is
# the one that runs, so nothing is lost by it.
DECIMALS = 3
SEED_LIMIT = 2**31 - 1  # SUMO takes a signed 32-bit seed


@dataclass(frozen=True)
class LaneOption:
    """A lane a pursuer may spawn on and the route it then drives.

    Attributes:
        lane: lane id at spawn (on the route's first edge).
        route: edge ids the pursuer drives, in order.
        pos_frac: (low, high) range of the position fraction through the lane's admissible
            hidden front positions, in lane order (0 = the most upstream hidden front) [-].
        weight: relative probability of drawing this option [-].
        spawn_time_s: (low, high) spawn time on this lane [s]; None: the space's range.
    """

    lane: str
    route: tuple[str, ...]
    pos_frac: tuple[float, float] = (0.0, 1.0)
    weight: float = 1.0
    spawn_time_s: tuple[float, float] | None = None


@dataclass(frozen=True)
class SampleSpace:
    """The sampling space of one scenario.

    Attributes:
        scenario: built-in scenario name or absolute path of a scenario TOML (the base the
            sampled pursuer replaces the pursuers of).
        lanes: the lane options (at least one).
        spawn_time_s: (low, high) spawn time [s].
        speed_frac: (low, high) spawn speed as a fraction of the hidden shadow's speed bound [-].
        trigger_s: (low, high) time after spawn at which two-phase behaviours switch [s].
        behaviours: behaviours to draw from (uniformly).
        duration_s: episode length override [s]; None keeps the scenario's own.
        fixed: further scenario overrides ``(key, value)`` applied to every sample (e.g. a
            closer ego start for short test episodes).
    """

    scenario: str
    lanes: tuple[LaneOption, ...]
    spawn_time_s: tuple[float, float] = (0.0, 6.0)
    speed_frac: tuple[float, float] = (0.0, 1.0)
    trigger_s: tuple[float, float] = (0.0, 4.0)
    behaviours: tuple[Behaviour, ...] = ALL_BEHAVIOURS
    duration_s: float | None = None
    fixed: tuple[tuple[str, Any], ...] = ()

    def lane_probabilities(self) -> np.ndarray:
        """(L,) probability of each lane option."""
        w = np.array([o.weight for o in self.lanes], dtype=float)
        return w / w.sum()

    def __post_init__(self) -> None:
        if not self.lanes:
            raise ValueError(f"{self.scenario}: a sample space needs at least one lane option")
        if not self.behaviours:
            raise ValueError(f"{self.scenario}: a sample space needs at least one behaviour")


@dataclass(frozen=True)
class PursuerSample:
    """One sampled adversary (and the SUMO seed of its episodes).

    Attributes:
        scenario: the base scenario (as in :class:`SampleSpace`).
        sample_id: stable label, e.g. ``summit#7`` (campaign) or ``summit#it2-3`` (search).
        seed: SUMO seed shared by every planner's episode of this sample.
        lane: lane id at spawn.  route: edge ids it drives.
        spawn_time_s: spawn time [s].
        pos_frac: position fraction through the admissible hidden fronts of ``lane`` [-].
        speed_frac: spawn speed fraction of the shadow's speed bound [-].
        behaviour: how it drives after spawning.
        trigger_s: switch time of two-phase behaviours, after spawn [s].
        duration_s: episode length override [s] (None: the scenario's own).
        fixed: further scenario overrides (key, value), from the space.
    """

    scenario: str
    sample_id: str
    seed: int
    lane: str
    route: tuple[str, ...]
    spawn_time_s: float
    pos_frac: float
    speed_frac: float
    behaviour: Behaviour
    trigger_s: float
    duration_s: float | None = None
    fixed: tuple[tuple[str, Any], ...] = ()

    def pursuer_table(self) -> dict[str, Any]:
        """The ``[[pursuer]]`` table (drawn from the hidden set: no pos_m / speed_mps)."""
        return {"route": list(self.route), "lane": self.lane, "spawn_time_s": self.spawn_time_s,
                "pos_frac": self.pos_frac, "speed_frac": self.speed_frac, "behaviour": self.behaviour.value,
                "trigger_s": self.trigger_s}

    def overrides(self) -> tuple[tuple[str, Any], ...]:
        """Scenario overrides (sorted by key): the pursuer list replaced by this one pursuer."""
        out: list[tuple[str, Any]] = [("pursuer", [self.pursuer_table()]), *self.fixed]
        if self.duration_s is not None:
            out.append(("duration_s", self.duration_s))
        return tuple(sorted(out))

    def columns(self) -> dict[str, Any]:
        """Flat table columns of the sampled parameters."""
        return {"sample_id": self.sample_id, "p_lane": self.lane, "p_route": " ".join(self.route),
                "p_spawn_time_s": self.spawn_time_s, "p_pos_frac": self.pos_frac, "p_speed_frac": self.speed_frac,
                "p_behaviour": self.behaviour.value, "p_trigger_s": self.trigger_s}


def stable_key(text: str) -> int:
    """A process-independent 32-bit hash (Python's ``hash`` is salted per process)."""
    return zlib.crc32(text.encode())


def sample_at(space: SampleSpace, lane_k: int, behaviour: Behaviour, unit: np.ndarray, seed: int,
              sample_id: str) -> PursuerSample:
    """The sample at ``unit`` = (spawn, pos, speed, trigger) in [0, 1]^4, each mapped linearly
    onto its range (used by the sampler and by the falsification search)."""
    opt = space.lanes[lane_k]
    u = np.clip(np.asarray(unit, dtype=float), 0.0, 1.0)

    def scale(x: float, bounds: tuple[float, float]) -> float:
        return round(bounds[0] + float(x) * (bounds[1] - bounds[0]), DECIMALS)

    return PursuerSample(scenario=space.scenario, sample_id=sample_id, seed=int(seed), lane=opt.lane,
                         route=opt.route, spawn_time_s=scale(u[0], opt.spawn_time_s or space.spawn_time_s),
                         pos_frac=scale(u[1], opt.pos_frac), speed_frac=scale(u[2], space.speed_frac),
                         behaviour=behaviour, trigger_s=scale(u[3], space.trigger_s), duration_s=space.duration_s,
                         fixed=space.fixed)


def draw_sample(space: SampleSpace, campaign_seed: int, index: int, label: str) -> PursuerSample:
    """Sample ``index`` of ``space``: lane option by weight, behaviour uniform, the rest uniform over
    their ranges. ``label`` names the scenario in ids and in the seed (the name the user gave)."""
    rng = np.random.default_rng([int(campaign_seed), stable_key(label), int(index)])
    lane_k = int(rng.choice(len(space.lanes), p=space.lane_probabilities()))
    behaviour = space.behaviours[int(rng.integers(len(space.behaviours)))]
    unit = rng.uniform(0.0, 1.0, size=4)
    seed = int(rng.integers(SEED_LIMIT))
    return sample_at(space, lane_k, behaviour, unit, seed, f"{label}#{index}")


def draw_samples(space: SampleSpace, campaign_seed: int, count: int, label: str) -> list[PursuerSample]:
    """Samples 0 .. count-1 of ``space``."""
    return [draw_sample(space, campaign_seed, k, label) for k in range(count)]
