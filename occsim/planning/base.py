"""What every planner takes and returns each tick (the mode machine of Algorithm 1 sits
behind this interface)."""

from __future__ import annotations

import math

import abc
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from occsim.game.danger import Pursuer
from occsim.game.ego import EgoLimits, EgoState
from occsim.game.observed import Observed
from occsim.hidden.hidden_set import HiddenSet
from occsim.perception.visibility import LaneVisibility


class Mode(str, Enum):
    """Algorithm 1's two modes."""

    OPEN_LOOP = "open_loop"
    CLOSED_LOOP = "closed_loop"


class PlannerKind(str, Enum):
    HYBRID = "hybrid"
    BASELINE = "baseline"
    NAIVE = "naive"


@dataclass(frozen=True, eq=False)
class Observation:
    """Everything the ego knows at one tick: the one input of ``Planner.tick``.

    It is built by the episode loop after the Sense step and the hidden-set update, and it
    carries no simulator types: positions are on the lane graph of the planner's context
    (``PlanningContext.graph``) or in the map frame, in SI units.

    Attributes:
        t: time [s] since the start of the episode.
        ego: the ego's Frenet state along its route (s, l [m]; v_lon, v_lat [m/s]; t [s]).
        speed_limit: legal speed at the ego's position [m/s].
        obstacles: the detected vehicles that are not adversaries (seen from the start, or
            off the lanes of interest), each predicted at constant speed along its lane.
        adversaries: detected vehicles on lanes of interest that emerged from the hidden set
            after the start; the game treats each as a pursuer (any ODD motion from its
            current state), positions in lane arc length [m], speeds [m/s].
        hidden: the tracked hidden set at ``t`` (this tick's field of view applied): where an
            undetected vehicle can be, lane intervals [m] with speed bounds [m/s].
        detected: every detected vehicle (obstacles and adversaries) with constant-speed
            predictions, for planners that play against no one.
        visibility: this tick's lane-sample visibility, or None (kept for observers and
            figures; no planner reads it).
        stop_s: route arc length [m] that the ego's front must be able to stop before, at
            its strongest braking, at every state of a plan: a red or yellow light's stop
            line less the room kept to it (``game.signals``; its wall is also in
            ``obstacles`` and ``detected``); inf with none.
    """

    t: float
    ego: EgoState
    speed_limit: float
    obstacles: Observed
    adversaries: tuple[Pursuer, ...]
    hidden: HiddenSet
    detected: Observed
    visibility: LaneVisibility | None = None
    stop_s: float = math.inf


@dataclass(frozen=True, eq=False)
class Decision:
    """The planner's answer for the next tick.

    Attributes:
        next_state: the ego's state one tick later, following the plan's exact kinematics.
        a_lon, a_lat: the accelerations applied over the tick [m/s^2].
        mode: the mode machine's mode.
        plan: (K, 5) planned waypoints (t, s, l, v_lon, v_lat), possibly empty.
        info: planner-specific numbers for the trace (e.g. nodes expanded).
    """

    next_state: EgoState
    a_lon: float
    a_lat: float
    mode: Mode
    plan: np.ndarray = field(default_factory=lambda: np.zeros((0, 5)))
    info: dict = field(default_factory=dict)


def integrate(state: EgoState, a_lon: float, a_lat: float, dt: float, v_cap: float | None = None) -> EgoState:
    """Exact double-integrator step with v_lon kept in [0, v_cap] (braking to a stop mid-step
    stops there rather than reversing)."""
    v0 = state.v_lon
    if a_lon < 0 and v0 + a_lon * dt < 0:
        t_stop = v0 / -a_lon
        ds = v0 * t_stop / 2
        v1 = 0.0
    elif v_cap is not None and a_lon > 0 and v0 + a_lon * dt > v_cap:
        t_cap = max((v_cap - v0) / a_lon, 0.0)
        ds = v0 * t_cap + a_lon * t_cap ** 2 / 2 + v_cap * (dt - t_cap)
        v1 = v_cap
    else:
        ds = v0 * dt + a_lon * dt ** 2 / 2
        v1 = v0 + a_lon * dt
    l1 = state.l + state.v_lat * dt + a_lat * dt ** 2 / 2
    return EgoState(s=state.s + ds, l=l1, v_lon=v1, v_lat=state.v_lat + a_lat * dt, t=state.t + dt)


class Planner(abc.ABC):
    """What occsim drives the ego with; built-in and plugged-in planners alike.

    The episode builds one planner per episode as ``cls(context)`` with the episode's
    ``planning.context.PlanningContext`` (road, route, lanes of interest, the game's tables,
    the ego's ``limits``, the lattice) and then calls ``tick`` every simulation tick (0.1 s):
    ``obs`` is everything the ego knows at that tick (:class:`Observation`), and the returned
    :class:`Decision` says where the ego is one tick later. The harness moves the ego exactly
    there, so ``next_state`` must follow the ego's limits (``integrate`` does a correct step).
    A planner replans on its own schedule; it should count work in expansions or checks, not
    wall time, so that a run gives the same trace on any machine.

    ``claims_safe = True`` declares that the planner never collides with an admissible
    pursuer: the adversarial campaign then holds it to that (exit 1 when it does,
    docs/DESIGN.md §6.4). Plug-ins are named ``package.module:ClassName`` or registered as an
    entry point in the group ``occsim.planners`` (``planning.registry``).
    """

    kind: PlannerKind | None = None
    #: whether the campaign's safety verdict applies to this planner
    claims_safe: bool = False

    def __init__(self, limits: EgoLimits):
        self.limits = limits

    @abc.abstractmethod
    def tick(self, obs: Observation, dt: float) -> Decision:
        """Decide the motion over the next ``dt`` [s] from what the ego knows now."""
