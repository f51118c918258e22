"""What a planner knows at one tick: its own state, the observed vehicles split into
obstacles (constant-speed predictions) and adversaries (vehicles that emerged from the hidden
set and are played against as detected pursuers), and the tracked hidden set."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.game.danger import Pursuer
from occsim.game.ego import EgoState
from occsim.game.hidden import HiddenSet
from occsim.game.observed import Observed
from occsim.game.odd import ODD
from occsim.game.shadows import ShadowArrays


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


def adversary_shadows(adversaries: tuple[Pursuer, ...], tau: float, odd: ODD, lane_vmax: np.ndarray) -> ShadowArrays:
    """The states an adversary can be in ``tau`` [s] from now, as shadows: its body anywhere
    from where it is now (it may stop, never reverse) to where full acceleration takes it,
    at any speed up to what full acceleration reaches (capped by its lane's top speed)."""
    if not adversaries:
        return ShadowArrays.empty()
    lane = np.array([a.lane for a in adversaries], dtype=np.int64)
    rear = np.array([a.rear for a in adversaries])
    v = np.array([a.speed for a in adversaries])
    length = np.array([a.length for a in adversaries])
    cap = np.maximum(lane_vmax[lane], v)
    t_acc = np.clip((cap - v) / odd.a_max, 0.0, tau)
    reach = v * t_acc + 0.5 * odd.a_max * t_acc ** 2 + cap * (tau - t_acc)
    return ShadowArrays(lane=lane, lo=rear, hi=rear + length + reach,
                        v_hi=np.minimum(v + odd.a_max * tau, cap), open_rear=np.zeros(len(lane), dtype=bool))


def merge_shadows(a: ShadowArrays, b: ShadowArrays) -> ShadowArrays:
    if len(b) == 0:
        return a
    if len(a) == 0:
        return b
    return ShadowArrays(lane=np.concatenate([a.lane, b.lane]), lo=np.concatenate([a.lo, b.lo]),
                        hi=np.concatenate([a.hi, b.hi]), v_hi=np.concatenate([a.v_hi, b.v_hi]),
                        open_rear=np.concatenate([a.open_rear, b.open_rear]))
