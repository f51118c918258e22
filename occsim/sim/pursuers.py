"""Scripted pursuer speeds: the behaviours of docs/DESIGN.md §5.3 plus the follower rule (§1.2)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from occsim.odd import ODD
from occsim.road.footprint import rectangle_corners
from occsim.road.lanes import Lane, RoadNetwork
from occsim.scenarios.model import Behaviour, PursuerSpec


@dataclass(frozen=True)
class FollowerView:
    """Where the ego is relative to a pursuer that shares its lane and direction.

    Attributes:
        gap: ego rear minus pursuer front along the pursuer's lane [m].
        ego_speed: the ego's speed along the lane [m/s].
    """

    gap: float
    ego_speed: float


def behaviour_accel(spec: PursuerSpec, age_s: float, speed: float, v_max: float, odd: ODD) -> float:
    """Acceleration [m/s^2] the behaviour asks for ``age_s`` seconds after spawning."""
    b = spec.behaviour
    if b is Behaviour.STOPPED:
        return -odd.d_max
    if b is Behaviour.CONSTANT:
        return 0.0
    if b is Behaviour.MAX_SPEED:
        return odd.a_max
    if b is Behaviour.ACCELERATE_LATE:
        return odd.a_max if age_s >= spec.trigger_s else 0.0
    if b is Behaviour.BRAKE_THEN_ACCELERATE:
        return -odd.d_max if age_s < spec.trigger_s else odd.a_max
    raise ValueError(f"unhandled behaviour {b}")


def admissible_braking(speed: float, v_new: float, odd: ODD, dt: float, observed_behind: bool) -> float:
    """Admissibility (docs/DESIGN.md §1.1): with a vehicle other than the ego following it, a
    pursuer never brakes harder than d_obs, so that the vehicle behind can follow it braking at
    d_obs. (One placed closer in front of that vehicle than it can follow still forces it; the
    harness counts that as ``obs_decel_violations``.)"""
    if observed_behind:
        return max(v_new, speed - odd.d_obs * dt, 0.0) if v_new < speed else v_new
    return v_new


def next_speed(spec: PursuerSpec, age_s: float, speed: float, speed_limit: float, odd: ODD,
               dt: float, follower: FollowerView | None, observed_behind: bool = False) -> float:
    """Speed for the next step: the behaviour within the ODD, overridden by the follower rule.

    ``observed_behind``: a vehicle other than the ego follows the pursuer closely; its braking
    is then held to d_obs (``admissible_braking``).

    Follower rule: a pursuer behind the ego in its own lane and direction brakes at d_max as
    soon as continuing would leave it unable to stop behind the ego were both to brake at
    d_max from then on. This is the duty of a follower with no reaction delay, exactly the
    model the danger zone assumes.
    """
    v_max = odd.v_max(speed_limit)
    a = behaviour_accel(spec, age_s, speed, v_max, odd)
    v_new = admissible_braking(speed, min(max(speed + a * dt, 0.0), v_max), odd, dt, observed_behind)
    if follower is not None:
        # the ego may itself brake during the step, so no credit is taken for its motion:
        # brake when the follower's stopping point after the step would reach the ego's
        # current stopping point
        travelled = 0.5 * (speed + v_new) * dt
        gap_next = follower.gap - travelled
        d = odd.d_max
        if gap_next + follower.ego_speed ** 2 / (2 * d) <= v_new ** 2 / (2 * d) + 0.05:
            v_new = max(speed - d * dt, 0.0)
    return v_new


def follower_view(lane: Lane, lane_pos_3d: float, ego, ego_length: float, ego_width: float) -> FollowerView | None:
    """What a vehicle on ``lane`` whose front is at SUMO lane position ``lane_pos_3d`` sees of
    the ego (``snapshot.EgoPose``) ahead of it in that lane, or None when the ego is not in the
    lane (laterally, past its end, or heading another way) or not ahead of it. The gap runs to
    the ego's rearmost corner along the lane, which under yaw lies behind its centre less half
    its length."""
    s_e, l_e = lane.centre.project(np.array([ego.x, ego.y]))
    # in the lane: the centre beside it, not on its straight extension past the end (there the
    # ego is on a lane after it, where the rule holds only along a run: run_follower_view)
    if abs(float(l_e)) > lane.width / 2 + ego_width / 2 or float(s_e) > lane.length:
        return None
    heading = float(lane.centre.heading(s_e))
    if math.cos(ego.yaw - heading) < 0.5:
        return None
    s_front = float(lane.centre.from_3d_length(lane_pos_3d))
    corners = rectangle_corners(ego.x, ego.y, ego.yaw, ego_length, ego_width)[0]
    s_corners, _ = lane.centre.project(corners)
    gap = float(np.min(s_corners)) - s_front
    if gap < -0.5:
        return None
    return FollowerView(gap=gap, ego_speed=ego.speed * math.cos(ego.yaw - heading))


#: How far ahead along a run of lanes a pursuer looks for the ego [m]: beyond any stopping
#: distance in the ODD, so the duty is never missed where it could bind.
RUN_LOOKAHEAD_M = 250.0


def run_follower_view(net: RoadNetwork, lane_id: str, lane_pos_3d: float, ego, ego_length: float,
                      ego_width: float) -> FollowerView | None:
    """``follower_view`` along the unbranched run of lanes that ``lane_id`` continues into
    (``RoadNetwork.run_successor``): a vehicle behind the ego on such a run is its follower
    even where SUMO splits the road into edges (docs/DESIGN.md §1.2), which is what the danger
    zone assumes."""
    lane = net.lane(lane_id)
    view = follower_view(lane, lane_pos_3d, ego, ego_length, ego_width)
    if view is not None:
        return view
    ahead = lane.length - float(lane.centre.from_3d_length(lane_pos_3d))
    seen = {lane_id}
    nxt = net.run_successor(lane_id)
    while nxt is not None and nxt not in seen and ahead < RUN_LOOKAHEAD_M:
        seen.add(nxt)
        nxt_lane = net.lane(nxt)
        view = follower_view(nxt_lane, 0.0, ego, ego_length, ego_width)
        if view is not None:
            return FollowerView(gap=view.gap + ahead, ego_speed=view.ego_speed)
        ahead += nxt_lane.length
        nxt = net.run_successor(nxt)
    return None

