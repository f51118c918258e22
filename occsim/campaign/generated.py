"""The campaign's generated-junction family (issue 17): ``[generated]`` in a campaign file
names ``count`` junctions drawn from seeds ``seed, seed + 1, ...`` by
``occsim/scenarios/junctions.py``. They are built into the campaign's output folder
(``DIR/generated/junction_<seed>/``) when the campaign runs, and each becomes one campaign
scenario, labelled ``junction_<seed>``, whose pursuers come from every lane of cross traffic
(each incoming lane but the ego's, with each route through the junction).

A campaign file::

    [generated]
    count = 6                     # junctions [-]
    seed = 0                      # the first junction's seed [-]
    duration_s = 30.0             # optional; episode length [s]
    spawn_time_s = [0.0, 10.0]    # optional ranges, as for a [[scenario]] table
    speed_frac = [0.3, 1.0]
    trigger_s = [0.0, 3.0]
    pos_frac = [0.6, 1.0]         # optional; of every lane option (high: near the junction)
    behaviours = ["constant"]     # optional; default all five

The same seed gives the same files byte for byte (netconvert's dated header is dropped), so
a rerun resumes instead of running everything again.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from occsim.campaign.space import ALL_BEHAVIOURS, LaneOption, SampleSpace
from occsim.errors import OccsimInputError
from occsim.scenarios.junctions import generate_junction
from occsim.scenarios.model import Behaviour
from occsim.scenarios.validation import Where, check_keys, choice_list, integer, interval, number

GENERATED_DIR = "generated"
_KEYS = {"count", "seed", "duration_s", "spawn_time_s", "speed_frac", "trigger_s", "pos_frac", "behaviours"}


@dataclass(frozen=True)
class GeneratedFamily:
    """Attributes:
        count: junctions drawn [-].
        seed: seed of the first junction; junction k has seed ``seed + k`` [-].
        duration_s: episode length [s].
        spawn_time_s: (low, high) pursuer spawn time [s].
        speed_frac: (low, high) spawn speed fraction of the shadow's speed bound [-].
        trigger_s: (low, high) switch time of two-phase behaviours, after spawn [s].
        pos_frac: (low, high) position fraction through each lane's admissible hidden fronts [-].
        behaviours: behaviours to draw from.
    """

    count: int
    seed: int = 0
    duration_s: float = 30.0
    spawn_time_s: tuple[float, float] = (0.0, 10.0)
    speed_frac: tuple[float, float] = (0.3, 1.0)
    trigger_s: tuple[float, float] = (0.0, 3.0)
    pos_frac: tuple[float, float] = (0.6, 1.0)
    behaviours: tuple[Behaviour, ...] = ALL_BEHAVIOURS

    def seeds(self) -> range:
        return range(self.seed, self.seed + self.count)

    @staticmethod
    def label(seed: int) -> str:
        return f"junction_{seed}"


def parse_generated(raw: Any, where: Where) -> GeneratedFamily:
    """The ``[generated]`` table (one-line errors naming the key)."""
    raw = check_keys(raw, _KEYS, where)
    if "count" not in raw:
        raise OccsimInputError(f"{where} needs count (how many junctions to draw)")
    d = GeneratedFamily(count=1)
    family = GeneratedFamily(
        count=integer(raw["count"], where / "count", 1), seed=integer(raw.get("seed", d.seed), where / "seed", 0),
        duration_s=number(raw.get("duration_s", d.duration_s), where / "duration_s", 0.0, open_lo=True),
        spawn_time_s=interval(raw.get("spawn_time_s", list(d.spawn_time_s)), where / "spawn_time_s", 0.0),
        speed_frac=interval(raw.get("speed_frac", list(d.speed_frac)), where / "speed_frac", 0.0, 1.0),
        trigger_s=interval(raw.get("trigger_s", list(d.trigger_s)), where / "trigger_s", 0.0),
        pos_frac=interval(raw.get("pos_frac", list(d.pos_frac)), where / "pos_frac", 0.0, 1.0),
        behaviours=choice_list(raw["behaviours"], where / "behaviours", Behaviour) if "behaviours" in raw
        else d.behaviours)
    if family.spawn_time_s[1] >= family.duration_s:
        raise OccsimInputError(f"{where}: spawn times up to {family.spawn_time_s[1]} s do not fit in the "
                               f"{family.duration_s} s episode")
    return family


def family_spaces(family: GeneratedFamily, out_dir: Path) -> list[tuple[str, SampleSpace]]:
    """Build the family's junctions into ``out_dir/generated/`` and return (label, space) of each."""
    out = []
    for seed in family.seeds():
        label = family.label(seed)
        try:
            junction = generate_junction(seed, Path(out_dir) / GENERATED_DIR / label, name=label)
        except RuntimeError as exc:
            raise OccsimInputError(f"generated junction {label}: {exc}") from None
        lanes = tuple(LaneOption(f.lane, f.route, family.pos_frac) for f in junction.foe_lanes)
        out.append((label, SampleSpace(scenario=str(junction.scenario_file.resolve()), lanes=lanes,
                                       spawn_time_s=family.spawn_time_s, speed_frac=family.speed_frac,
                                       trigger_s=family.trigger_s, behaviours=family.behaviours,
                                       duration_s=family.duration_s)))
    return out


def materialise(config, out_dir: Path):
    """``config`` (a CampaignConfig) with its generated family built into ``out_dir`` and
    appended to its scenarios; a config without one is returned unchanged."""
    family = config.generated
    if family is None:
        return config
    built = family_spaces(family, out_dir)
    clash = [label for label, _ in built if label in config.labels]
    if clash:
        raise OccsimInputError(f"campaign: generated junction {clash[0]!r} is also a [[scenario]] label")
    return replace(config, labels=config.labels + tuple(l for l, _ in built),
                   spaces=config.spaces + tuple(s for _, s in built), generated=None)
