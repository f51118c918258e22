"""The naive planner: the same lattice against observed vehicles only (their constant-speed
predictions), treating unseen space as empty. It exists to show that the safety tests can
fail: it must be caught colliding by adversarial pursuers."""

from __future__ import annotations

from dataclasses import replace
from functools import partial

import numpy as np

from occsim.game.ego import EgoState
from occsim.planning.astar import Node, search
from occsim.planning.seeds import planning_seeds
from occsim.planning.base import Decision, Mode, Observation, Planner, PlannerKind, integrate
from occsim.planning.clearance import EdgeChecker, lane_penalties, leader_room, stop_line_room
from occsim.planning.compiled_search import CompiledSearch
from occsim.planning.context import PlanningContext
from occsim.planning.plan import Plan, follow


class NaivePlanner(Planner):
    kind = PlannerKind.NAIVE

    def __init__(self, ctx: PlanningContext, max_expansions: int = 600, max_checks: int = 400,
                 compiled: bool = True):
        super().__init__(ctx.limits)
        self.compiled = compiled   # False: the Python search loop (the compiled one's reference)
        self.ctx = ctx
        self.plan: Plan | None = None
        self.t_replan = -np.inf
        self.max_expansions = max_expansions
        self.max_checks = max_checks
        self.last_info: dict = {}

    def _previous_actions(self, obs: Observation):
        from occsim.planning.plan import remaining_actions
        return remaining_actions(self.plan, obs.t)

    def _search(self, obs: Observation) -> Plan | None:
        ctx = self.ctx
        # every detected vehicle is an obstacle to it: it plays against no one
        edges = EdgeChecker(ctx, replace(obs, obstacles=obs.detected, adversaries=()))

        def accept(parent: Node, child: EgoState, action) -> tuple[bool, object]:
            return edges.clear(parent.state, action, child), None

        res = search(obs.ego, ctx.lattice, ctx.actions, ctx.speed_limit, ctx.limits.a_lon_max, accept,
                     partial(lane_penalties, ctx), max_expansions=self.max_expansions,
                     max_checks=self.max_checks,
                     seeds=planning_seeds(ctx, obs, self._previous_actions(obs)),
                     tail_room=leader_room(ctx, edges.obs), v_cap_many=ctx.speed_limits,
                     stop_line=stop_line_room(ctx),
                     compiled=CompiledSearch(ctx, edges.obs, edges.kernel_check()) if self.compiled else None)
        self.last_info = res.info()
        return Plan.from_search(res, ctx.lattice.step_s)

    def tick(self, obs: Observation, dt: float) -> Decision:
        info: dict = {}
        if obs.t >= self.t_replan - 1e-9 or self.plan is None:
            self.plan = self._search(obs)
            info = dict(self.last_info)
            self.t_replan = obs.t + self.ctx.lattice.step_s
        step = follow(self.plan, obs.ego, dt, self.ctx.speed_limit(obs.ego.s)) if self.plan else None
        if step is None:
            # nothing found: brake in place, damping lateral motion
            ego = obs.ego
            a_lat = float(np.clip(-ego.v_lat / dt, -4.0, 4.0))
            nxt = integrate(ego, self.limits.a_lon_min, a_lat, dt)
            return Decision(next_state=nxt, a_lon=self.limits.a_lon_min, a_lat=a_lat, mode=Mode.OPEN_LOOP, info=info)
        nxt, a_lon, a_lat = step
        return Decision(next_state=nxt, a_lon=a_lon, a_lat=a_lat, mode=Mode.OPEN_LOOP, plan=self.plan.waypoints(),
                        info=info)
