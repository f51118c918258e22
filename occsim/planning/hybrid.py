"""The hybrid-game planner (paper §IV-V): lattice A* whose every node predicts the field of
view it will have, updates its own copy of the hidden set with it, and survives only if the
Theorem 1 check (PlanSafe) holds at the next waypoint. Every node, and every verified tick,
updates the hidden set's follower flags along its planned poses (docs/DESIGN.md §1.2, duty
history), as the tracker does from the ego's true pose."""

from __future__ import annotations

from functools import partial


from occsim.game.closed_loop import PlanSafeQueries, plan_safe
from occsim.game.ego import EgoState
from occsim.game.follower_binding import bind_followers, bound_row
from occsim.hidden.hidden_set import HiddenSet
from occsim.planning.astar import Node, search
from occsim.planning.seeds import planning_seeds
from occsim.planning.base import Observation, PlannerKind
from occsim.planning.clearance import EdgeChecker, lane_penalties, leader_room, stop_line_room
from occsim.planning.compiled_search import CompiledSearch
from occsim.planning.context import PlanningContext
from occsim.planning.hybrid_compiled import hybrid_check, hybrid_fixed
from occsim.planning.mode_machine import ModeMachinePlanner
from occsim.planning.plan import Plan
from occsim.planning.threats import AdversaryReach, merge_shadows, observed_bodies


class _NodeSets:
    """A node's hidden set before the observation predicted at its pose (``prior``, its
    follower flags set along the node's edge), and, computed once on its first expansion, the
    set its children start from: the prior with that observation applied, propagated one
    planning step (``children``; each child sets the flags for its own edge)."""

    __slots__ = ("prior", "children", "shadows")

    def __init__(self, prior: HiddenSet, children: HiddenSet | None = None):
        self.prior = prior
        self.children = children
        # by the children's follower flags (the BOUND row's bytes): their prior and their
        # pursuers for PlanSafe (prepared: the prior's shadows and the adversaries)
        self.shadows: dict[bytes, tuple] = {}


class HybridPlanner(ModeMachinePlanner):
    kind = PlannerKind.HYBRID
    claims_safe = True  # Theorem 1 verifies every executed tick (docs/DESIGN.md §1.8)

    def __init__(self, ctx: PlanningContext, max_expansions: int = 2000, max_checks: int = 100,
                 compiled: bool = True):
        super().__init__(ctx)
        self.compiled = compiled   # False: the Python search loop (the compiled one's reference)
        self._kernel_data = None   # the compiled checks' HybridFixed, made at the first search
        self.max_expansions = max_expansions
        self.max_checks = max_checks

    def verify(self, obs: Observation, nxt: EgoState) -> bool:
        tau = nxt.t - obs.t
        hidden = obs.hidden.propagate(tau) if tau > 0 else obs.hidden
        hidden = bind_followers(hidden, nxt, self.ctx.game)
        return plan_safe(nxt, merge_shadows(hidden.as_arrays(), AdversaryReach(obs).at(tau)), obs.obstacles,
                         self.ctx.game)

    def _fixed(self, obs: Observation):
        if self._kernel_data is None:
            self._kernel_data = hybrid_fixed(self.ctx, obs.hidden.model)
        return self._kernel_data

    def play_open_loop(self, obs: Observation) -> Plan | None:
        ctx = self.ctx
        t0 = obs.t
        dt = ctx.lattice.step_s
        tick = self.ctx.game.manoeuvres.dt
        n_sub = int(round(dt / tick))   # 0.1 s states of a planning edge
        edges = EdgeChecker(ctx, obs)
        reach = AdversaryReach(obs)
        safe = PlanSafeQueries(obs.obstacles, ctx.game)

        def adversaries_at(k: int):
            return reach.at(k * dt)

        # what depends on the node's time only (planning step k), computed once per search
        occluders: dict[int, object] = {}
        bodies: dict[int, object] = {}

        def occluders_at(k: int, tau: float):
            # every depth-k node has the same time (t = parent t + dt, from one root)
            if k not in occluders:
                occluders[k] = ctx.predicted_occluders(tau, obs.obstacles)
            return occluders[k]

        def bodies_at(k: int):
            if k not in bodies:
                bodies[k] = observed_bodies(obs.obstacles, ctx.graph, k * dt)
            return bodies[k]

        def accept(parent: Node, child: EgoState, action) -> tuple[bool, object]:
            if not edges.clear(parent.state, action, child):
                return False, None
            sets: _NodeSets = parent.payload
            if sets.children is None:
                # the FOV up to the parent's waypoint only (Theorem 1): the child's own
                # observation is credited when the child is expanded; the children's prior
                # also knows the observed vehicles' predicted bodies free (one kernel call)
                if parent.k == 0:
                    sets.children = sets.prior.step(dt, bodies_at(1))
                else:
                    tau = parent.state.t - t0
                    cleared = ctx.predicted_cleared(parent.state.s, parent.state.l, tau, obs.obstacles,
                                                    occluders_at(parent.k, tau))
                    sets.children = sets.prior.observe_then_step(cleared, dt, bodies_at(parent.k + 1))
            # the follower flags along this edge (the duty needs the ego in the lane throughout:
            # its 0.1 s poses before the end)
            edge = (parent.state, float(action[0]), float(action[1]), n_sub - 1, tick)
            # most children of a node share their flags: one set and one PlanSafe input per row
            row = bound_row(sets.children, child, ctx.game, edge) if len(sets.children) else None
            key = b"" if row is None else row.tobytes()
            got = sets.shadows.get(key)
            if got is None:
                prior = sets.children if row is None else sets.children.with_bound_row(row)
                got = sets.shadows[key] = (prior, safe.prepare(merge_shadows(prior.as_arrays(),
                                                                             adversaries_at(parent.k + 1))))
            prior, shadows = got
            if not safe(child, shadows):
                return False, None
            return True, _NodeSets(prior)

        res = search(obs.ego, ctx.lattice, ctx.actions, ctx.speed_limit, ctx.limits.a_lon_max, accept,
                     partial(lane_penalties, ctx), root_payload=_NodeSets(obs.hidden),
                     max_expansions=self.max_expansions, max_checks=self.max_checks,
                     seeds=planning_seeds(ctx, obs, self._previous_actions(obs), slow_then_go=True),
                     tail_room=leader_room(ctx, obs), v_cap_many=ctx.speed_limits,
                     stop_line=stop_line_room(ctx),
                     compiled=CompiledSearch(ctx, obs, hybrid_check(ctx, obs, edges, reach, self._fixed(obs)))
                     if self.compiled else None)
        self.last_info = res.info()
        return Plan.from_search(res, dt)
