"""A worked example of a plugged-in occsim planner: a cautious gap keeper.

It stays on its lane centre, drives at most ``cruise_mps`` (below the speed limit), and keeps
a time gap to the nearest detected vehicle ahead of it in its lane, braking so that it could
stop behind that vehicle's current position. That is all it does: it reasons about nothing it
cannot see (no hidden set, no game), so it is **not** safe against a vehicle emerging from
behind an occluder, and it says so (``claims_safe = False``). It exists to show the interface.

Try it (from a checkout; the module must be importable, here through PYTHONPATH):

    PYTHONPATH=examples occsim run junction_pass --planner gap_keeper:GapKeeper

or register it in your own package's ``pyproject.toml``::

    [project.entry-points."occsim.planners"]
    gap_keeper = "gap_keeper:GapKeeper"

and name it ``--planner gap_keeper``.
"""

from __future__ import annotations

import math

import numpy as np

from occsim.planning import Decision, Mode, Observation, Planner, integrate


class GapKeeper(Planner):
    """Constant cruise speed with a time gap to the detected vehicle ahead in its lane.

    Attributes:
        cruise_mps: highest speed it drives at [m/s] (never above the legal limit).
        time_gap_s: time gap kept to the vehicle ahead [s].
        margin_m: distance kept to the vehicle ahead when stopped [m].
        brake_mps2: braking it plans its stops with [m/s^2] (positive, below the ego's limit).
        gain: speed-tracking gain [1/s].
    """

    claims_safe = False  # it ignores the hidden set: adversarial pursuers will catch it
    cruise_mps = 10.0
    time_gap_s = 2.0
    margin_m = 4.0
    brake_mps2 = 4.0
    gain = 1.5

    def __init__(self, context):
        super().__init__(context.limits)
        self.ctx = context

    def _gap_ahead(self, obs: Observation) -> float:
        """Bumper-to-bumper distance [m] to the nearest detected vehicle ahead whose centre is
        within half a lane of the ego's lateral offset; inf when there is none."""
        det = obs.detected
        if not len(det):
            return math.inf
        s, l = self.ctx.route.path.project(np.column_stack([det.x, det.y]))
        s, l = np.atleast_1d(s), np.atleast_1d(l)
        ahead = (s > obs.ego.s) & (np.abs(l - obs.ego.l) < 1.75)
        if not ahead.any():
            return math.inf
        gaps = s[ahead] - obs.ego.s - (det.length[ahead] + self.limits.length) / 2
        return float(np.min(gaps))

    def target_speed(self, obs: Observation) -> float:
        """The speed it wants now [m/s]: the cruise speed, the limit, and the highest speed
        from which it keeps its time gap and can still stop ``margin_m`` short of the gap."""
        v = min(self.cruise_mps, obs.speed_limit)
        room = self._gap_ahead(obs) - self.margin_m
        if math.isfinite(room):
            b, T = self.brake_mps2, self.time_gap_s
            # largest v with v T + v^2 / (2 b) <= room
            v = min(v, max(-b * T + math.sqrt((b * T) ** 2 + 2 * b * max(room, 0.0)), 0.0))
        return v

    def tick(self, obs: Observation, dt: float) -> Decision:
        ego, lim = obs.ego, self.limits
        a_lon = float(np.clip(self.gain * (self.target_speed(obs) - ego.v_lon), lim.a_lon_min, lim.a_lon_max))
        # back to the lane centre, critically damped, inside the friction circle
        a_lat = -1.0 * ego.l - 2.0 * ego.v_lat
        a_lat = float(np.clip(a_lat, -math.sqrt(max(lim.a_total ** 2 - a_lon ** 2, 0.0)),
                              math.sqrt(max(lim.a_total ** 2 - a_lon ** 2, 0.0))))
        nxt = integrate(ego, a_lon, a_lat, dt, v_cap=obs.speed_limit)
        return Decision(next_state=nxt, a_lon=a_lon, a_lat=a_lat, mode=Mode.OPEN_LOOP)
