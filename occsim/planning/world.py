"""What a planner knows at one tick: its own state, the observed vehicles split into
obstacles (constant-speed predictions) and adversaries (vehicles that emerged from the hidden
set and are played against as detected pursuers), and the tracked hidden set."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.game.danger import Pursuer
from occsim.game.ego import EgoState
from occsim.hidden.hidden_set import HiddenSet, VisibleIntervals
from occsim.road.lane_graph import LaneGraph
from occsim.game.observed import Observed
from occsim.hidden.shadows import ShadowArrays


@dataclass(frozen=True, eq=False)
class WorldView:
    """Attributes:
        t: time [s].
        ego: the ego's Frenet state.
        speed_limit: legal speed at the ego [m/s].
        obstacles: observed vehicles with constant-speed predictions.
        adversaries: detected vehicles on lanes of interest that emerged from the hidden set;
            the game treats each as a pursuer (any ODD motion from its current state).
        hidden: the tracked hidden set at ``t`` (this tick's observation applied).
        detected: every detected vehicle (obstacles and adversaries) with constant-speed
            predictions, for planners that play against no one.
        visibility: this tick's lane-sample visibility (for traces and figures).
    """

    t: float
    ego: EgoState
    speed_limit: float
    obstacles: Observed
    adversaries: tuple[Pursuer, ...]
    hidden: HiddenSet
    detected: Observed
    visibility: object = None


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

    def __init__(self, view: WorldView):
        self._now = view.hidden.emptied().insert(adversaries_now(view.adversaries)) if view.adversaries else None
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
    if len(b) == 0:
        return a
    if len(a) == 0:
        return b
    return ShadowArrays(lane=np.concatenate([a.lane, b.lane]), lo=np.concatenate([a.lo, b.lo]),
                        hi=np.concatenate([a.hi, b.hi]), v_hi=np.concatenate([a.v_hi, b.v_hi]),
                        open_rear=np.concatenate([a.open_rear, b.open_rear]))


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
