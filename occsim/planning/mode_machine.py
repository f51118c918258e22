"""Algorithm 1 of the paper: OpenLoop replans every planning step and verifies the next
waypoint with the latest observation; a failed verification switches to ClosedLoop, which
plays the evasive manoeuvre until the ego is in the invariant safe set Ω."""

from __future__ import annotations

import abc

import numpy as np

from occsim.game.closed_loop import closed_loop_verdicts
from occsim.game.danger import Pursuer
from occsim.game.ego import EgoState
from occsim.game.manoeuvres import Manoeuvre
from occsim.game.safe_set import inv_safe_state
from occsim.planning.base import Decision, Mode, Observation, Planner
from occsim.planning.context import PlanningContext
from occsim.planning.plan import Plan, follow, remaining_actions
from occsim.planning.threats import threat_shadows


def nearest_adversary(obs: Observation) -> Pursuer | None:
    if not obs.adversaries:
        return None
    return obs.adversaries[0]


class ModeMachinePlanner(Planner):
    """Shared OpenLoop/ClosedLoop logic; subclasses provide the open-loop search and the
    verification of a next state."""

    def __init__(self, ctx: PlanningContext):
        super().__init__(ctx.limits)
        self.ctx = ctx
        self.mode = Mode.OPEN_LOOP
        self.plan: Plan | None = None
        self.t_replan = -np.inf
        self.last_info: dict = {}
        # the escape manoeuvre committed to in ClosedLoop and the state it started from
        self.escape: tuple[Manoeuvre, EgoState] | None = None
        # when the plan in force (or, in ClosedLoop, the plan given up) was made [s]
        self.plan_t0 = float("nan")

    def _previous_actions(self, obs: Observation) -> list[tuple[float, float]] | None:
        return remaining_actions(self.plan, obs.t)

    @abc.abstractmethod
    def play_open_loop(self, obs: Observation) -> Plan | None:
        """A new plan from the current state, or None when the search finds none."""

    @abc.abstractmethod
    def verify(self, obs: Observation, nxt: EgoState) -> bool:
        """Whether moving to ``nxt`` (one tick ahead) keeps the planner's safety guarantee."""

    def _closed_loop(self, obs: Observation, dt: float) -> tuple[EgoState, float, float, bool]:
        """PlayClosedLoop for one tick. A manoeuvre proven to escape is committed to: the
        family is not closed under time shifts (from a state part-way along a manoeuvre its
        own continuation may no longer be a member, e.g. a hard stop still re-centring hits
        the heading bound), so re-choosing from scratch every tick could drop the only
        escape. A fresh choice replaces the committed one only when it is itself proven;
        staying committed is sound because new observations only remove pursuer states."""
        ctx = self.ctx
        shadows = threat_shadows(obs, 0.0)
        verdict = closed_loop_verdicts(obs.ego, nearest_adversary(obs), shadows, obs.obstacles, ctx.game)
        if verdict.safe or self.escape is None:
            m, start = verdict.manoeuvre, obs.ego
            if verdict.safe:
                self.escape = (m, start)
            safe = verdict.safe
        else:
            m, start = self.escape
            safe = True
        s, l, v, vl = m.states(start, np.array([obs.t + dt - start.t]))
        nxt = EgoState(s=float(s[0]), l=float(l[0]), v_lon=float(v[0]), v_lat=float(vl[0]), t=obs.ego.t + dt)
        a_lon = (nxt.v_lon - obs.ego.v_lon) / dt
        a_lat = (nxt.v_lat - obs.ego.v_lat) / dt
        return nxt, a_lon, a_lat, safe

    def tick(self, obs: Observation, dt: float) -> Decision:
        """One tick of Algorithm 1. ``info`` carries ``plan_t0`` (when the plan in force was
        made; in ClosedLoop, the plan it gave up; NaN before any) and ``verify_failed``
        (OpenLoop had to give its plan up this tick: the next state failed verification or
        the plan had no next state), for the plan-consistency figures (DESIGN §6.1)."""
        info: dict = {"verify_failed": False}
        if self.mode is Mode.OPEN_LOOP:
            if obs.t >= self.t_replan - 1e-9 or self.plan is None:
                new = self.play_open_loop(obs)
                info.update(self.last_info)
                if new is not None and len(new) > 0:
                    self.plan = new
                self.t_replan = obs.t + self.ctx.lattice.step_s
            if self.plan is not None:
                self.plan_t0 = self.plan.t0
            step = follow(self.plan, obs.ego, dt, self.ctx.speed_limit(obs.ego.s)) if self.plan else None
            if step is not None and self.verify(obs, step[0]):
                nxt, a_lon, a_lat = step
                info["plan_t0"] = self.plan_t0
                return Decision(next_state=nxt, a_lon=a_lon, a_lat=a_lat, mode=Mode.OPEN_LOOP,
                                plan=self.plan.waypoints(), info=info)
            info["verify_failed"] = True
            self.mode = Mode.CLOSED_LOOP
            self.plan = None
            self.escape = None
        info["plan_t0"] = self.plan_t0
        nxt, a_lon, a_lat, safe = self._closed_loop(obs, dt)
        info["closed_loop_safe"] = safe
        if inv_safe_state(nxt, obs.obstacles, self.ctx.game):
            self.mode = Mode.OPEN_LOOP
            self.t_replan = -np.inf
            self.escape = None
        return Decision(next_state=nxt, a_lon=a_lon, a_lat=a_lat, mode=Mode.CLOSED_LOOP, info=info)
