"""What a campaign runs: one :class:`LabelInfo` per campaign scenario (checked before any run)
and the batch runs of its samples, one per sample and planner."""

from __future__ import annotations

from dataclasses import dataclass

from occsim.batch.grid import RunSpec, load_scenario_values, scenario_digest
from occsim.campaign.config import CampaignConfig
from occsim.campaign.space import PursuerSample, SampleSpace, sample_at
from occsim.errors import OccsimInputError
from occsim.road.lane_graph import lanes_of_interest
from occsim.road.route import build_route
from occsim.scenarios.network_check import cached_network


@dataclass(frozen=True)
class LabelInfo:
    """What every run of one campaign scenario shares.

    Attributes:
        name: the loaded scenario's name.  variant: its variant label.
        digest: fingerprint of the base scenario with the space's fixed overrides and of its
            SUMO files (the sampled pursuer is in each run's id): journalled rows with another
            digest are stale and run again.
    """

    name: str
    variant: str
    digest: str


def run_spec(label: str, space: SampleSpace, sample: PursuerSample, planner, info: LabelInfo) -> RunSpec:
    return RunSpec(label, planner, sample.seed, sample.overrides(), space.scenario, False, info.name, info.variant,
                   digest=info.digest)


def check_spaces(config: CampaignConfig) -> dict[str, LabelInfo]:
    """Load every label's scenario with a pursuer on each lane option, so that a bad lane,
    route or range fails before any run with a one-line message."""
    infos: dict[str, LabelInfo] = {}
    for label, space in zip(config.labels, config.spaces):
        for k, option in enumerate(space.lanes):
            probe = sample_at(space, k, space.behaviours[0], [0.5] * 4, 0, f"{label}#check")
            try:
                scenario = load_scenario_values(space.scenario, probe.overrides())
            except OccsimInputError as exc:
                raise OccsimInputError(f"campaign scenario {label!r}, lane {option.lane!r}: {exc}") from None
            net = cached_network(scenario.net_file)
            lanes = lanes_of_interest(net, build_route(net, scenario.ego.route)).lane_ids
            if option.lane not in lanes:
                raise OccsimInputError(f"campaign scenario {label!r}: lane {option.lane!r} is not a lane of interest "
                                       f"of the ego's route (hidden pursuers live there: {', '.join(lanes)})")
            latest = (option.spawn_time_s or space.spawn_time_s)[1]
            if latest >= scenario.duration_s:
                raise OccsimInputError(f"campaign scenario {label!r}: spawn times up to {latest} s "
                                       f"do not fit in the {scenario.duration_s} s episode")
        base = space.fixed + ((("duration_s", space.duration_s),) if space.duration_s is not None else ())
        digest = scenario_digest(load_scenario_values(space.scenario, base))
        infos[label] = LabelInfo(scenario.name, scenario.variant, digest)
    return infos


def run_specs(label: str, space: SampleSpace, samples: list[PursuerSample], planners, info: LabelInfo) \
        -> dict[str, tuple[RunSpec, PursuerSample]]:
    """run_id -> (run, its sample), every sample once per planner, planners adjacent (so an
    interrupted campaign leaves complete pairs behind)."""
    out: dict[str, tuple[RunSpec, PursuerSample]] = {}
    for sample in samples:
        for planner in planners:
            run = run_spec(label, space, sample, planner, info)
            out.setdefault(run.run_id, (run, sample))
    return out
