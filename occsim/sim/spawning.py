"""Pursuers entering the simulation mid-episode, and whether each entered as a state the
ego's hidden set allowed (an adversary that appears where the ego could see that no vehicle
was is outside the game's assumptions: its episode says nothing about the planner's safety).

Pursuers whose scenario asks for it are spawned at a state drawn from the hidden set; the
others are placed where the scenario says, by ``Harness.step``, and only checked.
"""

from __future__ import annotations

from typing import Callable

from occsim.hidden.hidden_set import HiddenSet
from occsim.hidden.queries import contains_vehicle, draw_state
from occsim.road.lane_graph import LaneGraph
from occsim.sim.harness import Harness


def spawn_from_hidden_set(harness: Harness, t: float, ahead: Callable[[], HiddenSet],
                          graph: LaneGraph) -> list[int]:
    """Spawn the pursuers due by ``t`` [s] that draw their state from the hidden set, in
    SUMO's next step; returns the indices spawned (a pursuer whose body fits nowhere in its
    lane's shadows is skipped for good).

    ``ahead`` gives the hidden set at ``t`` (the current one propagated one step with no
    observation); it is called only when some pursuer is due.
    """
    scenario = harness.scenario
    spawned = []
    hidden = None
    for i in harness.due_pursuers(t, in_hidden_set=True):
        hidden = hidden or ahead()
        p = scenario.pursuers[i]
        v_cap = scenario.odd.v_max(harness.net.lane(p.lane).speed_limit)
        drawn = draw_state(hidden.as_arrays(), graph.index(p.lane), p.length_m, p.pos_frac,
                           p.speed_frac if p.speed_frac is not None else 1.0, v_cap)
        if drawn is None:
            harness.skip_pursuer(i)
        else:
            harness.spawn_pursuer(i, *drawn)
            spawned.append(i)
    return spawned


def placed_admissible(harness: Harness, i: int, before: HiddenSet, graph: LaneGraph) -> bool:
    """Whether pursuer ``i``, placed by the scenario, is a state of ``before`` (the hidden set
    at its spawn time before that step's observation): on a lane of interest, with its whole
    body inside one shadow and within that shadow's speed bound."""
    p = harness.scenario.pursuers[i]
    return p.lane in graph.lane_ids and contains_vehicle(before.as_arrays(), graph.index(p.lane), p.pos_m,
                                                         p.length_m, p.speed_mps)
