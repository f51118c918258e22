"""A placeholder planner: keep the lane centre at the speed limit, seeing nothing.

It stands in for the naive planner until the lattice planners exist (issue 6).
"""

from __future__ import annotations

import numpy as np

from occsim.game.ego import EgoLimits
from occsim.planning.base import Decision, Mode, Observation, Planner, PlannerKind, integrate


class LaneKeepPlanner(Planner):
    """Accelerate at the limit towards the speed limit; steer back to l = 0 with a critically
    damped lateral law clipped to the friction circle."""

    kind = PlannerKind.NAIVE

    def __init__(self, limits: EgoLimits = EgoLimits()):
        super().__init__(limits)

    def tick(self, obs: Observation, dt: float) -> Decision:
        ego = obs.ego
        a_lon = float(np.clip((obs.speed_limit - ego.v_lon) / dt, self.limits.a_lon_min, self.limits.a_lon_max))
        a_lat = -2.0 * ego.l - 2.0 * np.sqrt(2.0) * ego.v_lat
        budget = np.sqrt(max(self.limits.a_total ** 2 - a_lon ** 2, 0.0))
        a_lat = float(np.clip(a_lat, -budget, budget))
        nxt = integrate(ego, a_lon, a_lat, dt, v_cap=obs.speed_limit)
        return Decision(next_state=nxt, a_lon=a_lon, a_lat=a_lat, mode=Mode.OPEN_LOOP)
