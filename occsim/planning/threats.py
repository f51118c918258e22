"""What an observation implies ahead in time, for the planners' safety checks: where hidden
vehicles and adversaries can be ``tau`` seconds on (with no further observation), and the
road the observed vehicles' predicted bodies keep free of hidden ones."""

from __future__ import annotations

import numpy as np

from occsim.game.danger import Pursuer
from occsim.game.observed import Observed
from occsim.hidden.hidden_set import VisibleIntervals
from occsim.hidden.shadows import ShadowArrays
from occsim.planning.base import Observation
from occsim.road.lane_graph import LaneGraph


def adversaries_now(adversaries: tuple[Pursuer, ...]) -> ShadowArrays:
    """The adversaries' current bodies as shadows (speed bound: their current speed)."""
    if not adversaries:
        return ShadowArrays.empty()
    lane = np.array([a.lane for a in adversaries], dtype=np.int64)
    rear = np.array([a.rear for a in adversaries])
    return ShadowArrays(lane=lane, lo=rear, hi=rear + np.array([a.length for a in adversaries]),
                        v_hi=np.array([a.speed for a in adversaries]), open_rear=np.zeros(len(lane), dtype=bool))


class AdversaryReach:
    """The states the adversaries can be in ``tau`` seconds from now: their bodies as a hidden
    set of their own, propagated by the hidden-set kernel (so the reach flows into successor
    lanes through junctions like any hidden vehicle's; they may stop but never reverse)."""

    def __init__(self, obs: Observation):
        self._now = obs.hidden.emptied().insert(adversaries_now(obs.adversaries)) if obs.adversaries else None
        self._at: dict[int, ShadowArrays] = {}

    def at(self, tau: float) -> ShadowArrays:
        if self._now is None:
            return ShadowArrays.empty()
        key = int(round(tau * 1000))
        sh = self._at.get(key)
        if sh is None:
            sh = (self._now.propagate(tau) if tau > 0 else self._now).as_arrays()
            self._at[key] = sh
        return sh


def merge_shadows(a: ShadowArrays, b: ShadowArrays) -> ShadowArrays:
    """Both sets of shadows, follower flags included (``ShadowArrays.concat``)."""
    return a.concat(b)


def threat_shadows(obs: Observation, tau: float, reach: AdversaryReach | None = None) -> ShadowArrays:
    """Hidden set ``tau`` [s] ahead with no further observation, plus every adversary's reach."""
    hidden = obs.hidden.propagate(tau) if tau > 0 else obs.hidden
    reach = reach if reach is not None else AdversaryReach(obs)
    return merge_shadows(hidden.as_arrays(), reach.at(tau))


def observed_bodies(obstacles: Observed, graph: LaneGraph, tau: float) -> VisibleIntervals:
    """The lane intervals under the observed vehicles' bodies ``tau`` [s] ahead on their
    constant-speed predictions. No hidden vehicle can be there: it would overlap the observed
    one. This is the prediction the ego's collision checks already rely on; a planner's node
    credits it where the node's own field of view (Theorem 1: up to its parent) does not
    reach, e.g. an occluding truck that hides its own body and the road it is moving into."""
    spans: dict[str, list[tuple[float, float]]] = {}
    for k, c, v, length in zip(obstacles.lane, obstacles.lane_s, obstacles.speed, obstacles.length):
        if k < 0:
            continue
        lane = graph.lanes[int(k)]
        c = c + v * tau
        lo, hi = max(c - length / 2, 0.0), min(c + length / 2, lane.length)
        if lo < hi:
            spans.setdefault(lane.id, []).append((lo, hi))
    return VisibleIntervals.from_mapping(graph, {lid: np.array(iv) for lid, iv in spans.items()})
