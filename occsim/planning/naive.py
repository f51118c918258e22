"""The naive planner: the same lattice against observed vehicles only (their constant-speed
predictions), treating unseen space as empty. It exists to show that the safety tests can
fail: it must be caught colliding by adversarial pursuers."""

from __future__ import annotations

from functools import partial

import numpy as np

from occsim.game.ego import EgoState
from occsim.planning.astar import Node, search
from occsim.planning.seeds import planning_seeds
from occsim.planning.base import Decision, Mode, Observation, Planner, PlannerKind, integrate
from occsim.planning.clearance import EdgeChecker, lane_penalties, leader_room
from occsim.planning.context import PlanningContext
from occsim.planning.plan import Plan, follow
from occsim.planning.world import WorldView


class NaivePlanner(Planner):
    kind = PlannerKind.NAIVE

    def __init__(self, ctx: PlanningContext, max_expansions: int = 600, max_checks: int = 400):
        super().__init__(ctx.limits)
        self.ctx = ctx
        self.plan: Plan | None = None
        self.t_replan = -np.inf
        self.max_expansions = max_expansions
        self.max_checks = max_checks
        self.last_info: dict = {}

    def _previous_actions(self, view: WorldView):
        from occsim.planning.plan import remaining_actions
        return remaining_actions(self.plan, view.t)

    def _search(self, view: WorldView) -> Plan | None:
        ctx = self.ctx
        edges = EdgeChecker(ctx, WorldView(t=view.t, ego=view.ego, speed_limit=view.speed_limit,
                                           obstacles=view.detected, adversaries=(), hidden=view.hidden,
                                           detected=view.detected))

        def accept(parent: Node, child: EgoState, action) -> tuple[bool, object]:
            return edges.clear(parent.state, action, child), None

        res = search(view.ego, ctx.lattice, ctx.actions, ctx.speed_limit, ctx.limits.a_lon_max, accept,
                     partial(lane_penalties, ctx), max_expansions=self.max_expansions,
                     max_checks=self.max_checks,
                     seeds=planning_seeds(ctx, view, self._previous_actions(view)),
                     tail_room=leader_room(ctx, edges.view), v_cap_many=ctx.speed_limits)
        self.last_info = res.info()
        return Plan.from_search(res, ctx.lattice.step_s)

    def tick(self, obs: Observation, dt: float) -> Decision:
        view: WorldView = obs.world
        info: dict = {}
        if view.t >= self.t_replan - 1e-9 or self.plan is None:
            self.plan = self._search(view)
            info = dict(self.last_info)
            self.t_replan = view.t + self.ctx.lattice.step_s
        step = follow(self.plan, view.ego, dt, self.ctx.speed_limit(view.ego.s)) if self.plan else None
        if step is None:
            # nothing found: brake in place, damping lateral motion
            ego = view.ego
            a_lat = float(np.clip(-ego.v_lat / dt, -4.0, 4.0))
            nxt = integrate(ego, self.limits.a_lon_min, a_lat, dt)
            return Decision(next_state=nxt, a_lon=self.limits.a_lon_min, a_lat=a_lat, mode=Mode.OPEN_LOOP, info=info)
        nxt, a_lon, a_lat = step
        return Decision(next_state=nxt, a_lon=a_lon, a_lat=a_lat, mode=Mode.OPEN_LOOP, plan=self.plan.waypoints(),
                        info=info)
