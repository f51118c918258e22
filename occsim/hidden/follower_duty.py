"""The follower duty as a state predicate: when is a hidden vehicle behind the ego *bound*?

docs/DESIGN.md §1.2 (duty history). A vehicle behind the ego in the ego's lane and direction,
with the ego certainly present there, keeps the duty of a follower. The duty can bind it only
from a moment at which it could still honour it: its front behind the ego's rear, and its
stopping point, if it goes on accelerating for the reaction delay and then brakes at
``d_max``, no farther than the ego's own stopping point at its hardest braking. From such a
state that braking avoids the ego whatever the ego does, provided the ego can brake at least
as hard as ``d_max`` (the proof is in §1.2; the simulation test is
``tests/hidden/test_follower_duty.py``), so a vehicle that obeys the rule never touches the
ego as long as the ego stays in the lane.

The predicate on plain floats, its elementwise form, and the flag rule that the hidden set's
duty history is built on (``bound_flags``; ``HiddenSet.bind_followers`` applies it, the game
layer supplies where the ego is: ``game/follower_binding.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from occsim.odd import ODD


def ego_stopping_point(rear: float, speed: float, ego_brake: float) -> float:
    """Where the ego's rear comes to rest at its hardest braking ``ego_brake`` (``|a_lon_min|``,
    a positive number [m/s^2]) from now [m of lane arc length]: the nearest place it can stop.

    It never moves back, since the ego never brakes harder than that nor reverses: its rate is
    ``v (1 + a / ego_brake) >= 0``."""
    return rear + speed * speed / (2.0 * ego_brake)


def follower_stopping_point(front: float, speed: float, odd: ODD, delay: float, v_cap: float) -> float:
    """Where a follower's front comes to rest if it accelerates at ``a_max`` (to at most
    ``v_cap``) for ``delay`` seconds and then brakes at ``d_max`` [m]."""
    if speed >= v_cap:
        run = speed * delay
        u1 = speed
    else:
        t_cap = (v_cap - speed) / odd.a_max
        if delay <= t_cap:
            run = speed * delay + 0.5 * odd.a_max * delay * delay
            u1 = speed + odd.a_max * delay
        else:
            run = speed * t_cap + 0.5 * odd.a_max * t_cap * t_cap + v_cap * (delay - t_cap)
            u1 = v_cap
    return front + run + u1 * u1 / (2.0 * odd.d_max)


def duty_compliant(front: float, speed: float, ego_rear: float, ego_speed: float, odd: ODD,
                   delay: float, v_cap: float, ego_brake: float) -> bool:
    """Can a follower at (``front`` [m], ``speed`` [m/s]) still honour the duty towards an ego
    with its rear at ``ego_rear`` [m] moving at ``ego_speed`` [m/s] on the same lane?

    Its front must be behind the ego's rear and its stopping point (accelerating for ``delay``
    [s] to at most ``v_cap`` [m/s], then braking at ``d_max``) no farther than the ego's
    stopping point at ``ego_brake`` [m/s^2]. Never True when ``d_max > ego_brake``: a follower
    braking harder than the ego can still close in on it mid-way (§1.2). A vehicle the ego has
    just cut in ahead of is usually not compliant: that is the ego's fault, and it is not
    bound."""
    if not (math.isfinite(front) and math.isfinite(speed)) or speed < 0.0:
        raise ValueError(f"follower state must be finite with speed >= 0, got ({front}, {speed})")
    if front > ego_rear or odd.d_max > ego_brake:
        return False
    stop = follower_stopping_point(front, speed, odd, delay, v_cap)
    return stop <= ego_stopping_point(ego_rear, ego_speed, ego_brake)


@dataclass(frozen=True)
class EgoOnLanes:
    """Where the ego's follower duty can hold at one pose: the lanes it is certainly present
    in, with a lower bound of its rear and of its stopping point on each.

    Attributes:
        lane: (m,) lane indices (into the hidden set's lane graph).
        rear: (m,) the ego's rear on each lane, or less [m of that lane's arc length].
        stop: (m,) where that rear comes to rest at the ego's hardest braking, or less [m]
            (``ego_stopping_point``).
        ego_brake: the ego's hardest braking, a positive number [m/s^2].
    """

    lane: np.ndarray
    rear: np.ndarray
    stop: np.ndarray
    ego_brake: float

    @staticmethod
    def nowhere(ego_brake: float) -> "EgoOnLanes":
        z = np.zeros(0)
        return EgoOnLanes(lane=np.zeros(0, dtype=np.int64), rear=z, stop=z.copy(), ego_brake=float(ego_brake))


def bound_flags(lane: np.ndarray, hi: np.ndarray, v_hi: np.ndarray, was_bound: np.ndarray, ego: EgoOnLanes,
                cap: np.ndarray, odd: ODD, delay: float) -> np.ndarray:
    """The follower flag of each shadow at a pose of the ego (docs/DESIGN.md §1.2, duty
    history): True for a shadow on a lane where the ego is certainly present (``ego``) that
    lies wholly behind the ego's rear there (``hi`` [m], the front of its foremost vehicle),
    whose lane's entrants are compliant (a front at the lane start at the lane's top speed
    ``cap[lane]`` [m/s]) and which was bound already (``was_bound``) or whose corner state
    (``hi``, ``v_hi`` [m/s]) is compliant (``duty_compliant``: stops no farther than the ego's
    stopping point after the reaction ``delay`` [s]). False for every other shadow, and for
    all of them when ``d_max`` exceeds the ego's braking (the duty could not protect it).
    (A loop over plain floats: a planner calls it for every search node, on a few shadows.)"""
    n = len(lane)
    out = np.zeros(n, dtype=bool)
    if n == 0 or len(ego.lane) == 0 or odd.d_max > ego.ego_brake:
        return out
    where = {k: m for m, k in enumerate(np.asarray(ego.lane).tolist())}
    rears, stops = np.asarray(ego.rear, float).tolist(), np.asarray(ego.stop, float).tolist()
    lanes, his, vs = np.asarray(lane).tolist(), np.asarray(hi, float).tolist(), np.asarray(v_hi, float).tolist()
    was = np.asarray(was_bound, dtype=bool).tolist()
    entrants: dict[int, bool] = {}
    for i in range(n):
        m = where.get(lanes[i])
        if m is None or his[i] > rears[m]:
            continue
        stop = stops[m]
        v_cap = float(cap[lanes[i]])
        ok = entrants.get(m)
        if ok is None:
            ok = entrants[m] = follower_stopping_point(0.0, v_cap, odd, delay, v_cap) <= stop
        if ok and (was[i] or follower_stopping_point(his[i], vs[i], odd, delay, v_cap) <= stop):
            out[i] = True
    return out
