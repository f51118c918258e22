"""Plan consistency: did anything unforeseen happen since a plan was made?

A plan is made against what the ego knows at its time ``t0``: the detected vehicles and the
constant-speed predictions of the obstacles among them (adversaries are played as pursuers
with any ODD motion, so they cannot surprise it). Something unforeseen is a vehicle detected
for the first time, a detected vehicle going out of sight, or an obstacle off its
constant-speed prediction (by more than ``POSITION_TOL_M`` or ``SPEED_TOL_MPS``). A ClosedLoop
tick with none of these since its plan was made is one the plan should have held through
(``closed_loop_unforeseen_ticks``, docs/DESIGN.md §6.1).
"""

from __future__ import annotations

import math

from occsim.game.observed import Observed

#: how far an obstacle may be from its constant-speed prediction before it counts as having
#: departed from it [m], and how far its speed may differ [m/s] (SUMO reports rounded poses)
POSITION_TOL_M = 0.5
SPEED_TOL_MPS = 0.5


class SurpriseLog:
    """Per tick, what the ego knew: when each vehicle was first detected and last lost, and
    every obstacle's state, so that ``surprised(t0, t)`` can be asked of any earlier t0."""

    def __init__(self):
        self._events: list[float] = []          # times of first detections and losses [s]
        self._seen: set[str] = set()            # every id ever detected
        self._now: set[str] = set()             # ids detected at the last tick
        self._obstacles: dict[float, Observed] = {}

    @staticmethod
    def _key(t: float) -> float:
        return round(t, 6)

    def record(self, t: float, detected: Observed, obstacles: Observed) -> None:
        """This tick's detected vehicles and obstacles (call once per tick, in time order)."""
        ids = set(detected.ids)
        if (ids - self._seen and t > 0.0) or self._now - ids:
            self._events.append(t)
        self._seen |= ids
        self._now = ids
        self._obstacles[self._key(t)] = obstacles

    def surprised(self, t0: float, t: float) -> bool:
        """Whether something unforeseen happened after ``t0`` up to ``t`` [s]. With no plan
        ever made (``t0`` NaN) the question is asked since the first tick recorded: a
        planner that never had a plan has nothing new to blame in a static scene."""
        if not math.isfinite(t0):
            if not self._obstacles:
                return False
            t0 = min(self._obstacles)
        if any(t0 + 1e-9 < e <= t + 1e-9 for e in self._events):
            return True
        then = self._obstacles.get(self._key(t0))
        now = self._obstacles.get(self._key(t))
        if then is None or now is None:
            return True
        return departed(then, now)


def departed(then: Observed, now: Observed) -> bool:
    """Whether some obstacle of ``then`` is, in ``now``, off the constant-speed prediction
    made from ``then``: along its lane while it stays on it (speed only once it has moved to
    another lane), along its heading off the lane graph. An obstacle of ``then`` missing from
    ``now`` has departed too (it went out of sight or became an adversary)."""
    tau = now.t - then.t
    at = {vid: k for k, vid in enumerate(now.ids)}
    for k, vid in enumerate(then.ids):
        j = at.get(vid)
        if j is None:
            return True
        v = float(then.speed[k])
        if abs(float(now.speed[j]) - v) > SPEED_TOL_MPS:
            return True
        if then.lane[k] >= 0:
            if now.lane[j] == then.lane[k] and abs(float(now.lane_s[j]) - (float(then.lane_s[k]) + v * tau)) > POSITION_TOL_M:
                return True
        else:
            px = float(then.x[k]) + v * tau * math.cos(float(then.yaw[k]))
            py = float(then.y[k]) + v * tau * math.sin(float(then.yaw[k]))
            if math.hypot(float(now.x[j]) - px, float(now.y[j]) - py) > POSITION_TOL_M:
                return True
    return False
