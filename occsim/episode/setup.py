"""What stays fixed over one episode: the road, the ego's route and limits, and the contexts
the Sense and Plan steps read (built once, before the first tick)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from occsim.episode.sensing import SensingContext
from occsim.game.context import GameContext
from occsim.game.ego import EgoLimits
from occsim.planning.context import PlanningContext
from occsim.road.lane_graph import lanes_of_interest
from occsim.road.lanes import RoadNetwork
from occsim.road.route import Route, build_route
from occsim.scenarios.model import Scenario
from occsim.scenarios.network_check import cached_network


@lru_cache(maxsize=4)
def _game_context(net_file: Path, edges: tuple[str, ...], odd, limits) -> GameContext:
    """The closed-loop game's tables depend only on these; a worker process running many
    episodes of one scenario family builds them once."""
    net = cached_network(net_file)
    route = build_route(net, edges)
    return GameContext.build(net, route, lanes_of_interest(net, route), odd=odd, limits=limits)


@dataclass(frozen=True, eq=False)
class EpisodeContext:
    """Attributes:
        scenario: the scenario being run.
        net: its road network.  route: the ego's route on it.
        limits: the ego's footprint (length, width [m]) and actuation limits.
        sensing: the sensor and the lanes of interest it samples (the Sense step).
        planning: what the planner reads besides its observation, the game's tables included
            (``planning.game``; its lane graph is ``sensing.graph``).
    """

    scenario: Scenario
    net: RoadNetwork
    route: Route
    limits: EgoLimits
    sensing: SensingContext
    planning: PlanningContext

    @staticmethod
    def build(scenario: Scenario, net: RoadNetwork, route: Route,
              static_polygons: list[np.ndarray]) -> "EpisodeContext":
        """``static_polygons``: the buildings SUMO loaded, as (K, 2) outlines [m]."""
        limits = EgoLimits(length=scenario.ego.length_m, width=scenario.ego.width_m)
        game = _game_context(scenario.net_file, tuple(scenario.ego.route), scenario.odd, limits)
        # one lane graph for the game, the sensor and the planner (the game's, cached)
        sensing = SensingContext.build(scenario, net, route, static_polygons, graph=game.graph)
        planning = PlanningContext.build(net, route, sensing.graph, odd=scenario.odd, limits=limits,
                                         horizon_steps=scenario.planner.horizon_steps,
                                         step_s=scenario.planner.step_s, statics=sensing.statics,
                                         terrain=sensing.terrain, sensor_height=scenario.sensor.height_m,
                                         sensor_range=scenario.sensor.range_m, game=game,
                                         sensor_offset=scenario.sensor.offset_m)
        return EpisodeContext(scenario=scenario, net=net, route=route, limits=limits, sensing=sensing,
                              planning=planning)
