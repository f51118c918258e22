"""The FRS-avoidance baseline (Orzechowski et al. 2018): the same lattice and dynamics, but the
hidden set is propagated over the horizon with no future observations and the ego footprint
must stay clear of that whole forward-reachable occupancy at every tick, ending in a fail-safe
state (in its own lane, braking to a standstill outside junctions, still clear of the FRS)."""

from __future__ import annotations

from functools import partial

import math

import numpy as np

from occsim.game.safe_set import inv_safe_state
from occsim.game.ego import EgoState
from occsim.game.observed import Observed
from occsim.hidden.shadows import ShadowArrays
from occsim.planning import _frs_kernels as K
from occsim.planning.astar import Node, search
from occsim.planning.seeds import planning_seeds
from occsim.planning.base import Observation, PlannerKind
from occsim.planning.clearance import EdgeChecker, TICK_S, lane_penalties, leader_room
from occsim.planning._node_checks import BaselineCheck
from occsim.planning.compiled_search import CompiledSearch
from occsim.planning.context import PlanningContext
from occsim.planning.lattice import rollout_edge
from occsim.planning.mode_machine import ModeMachinePlanner
from occsim.planning.plan import Plan
from occsim.planning.threats import AdversaryReach, threat_shadows


_NO_VEHICLES = Observed.empty()


class FrsOccupancy:
    """The forward-reachable occupancy of every hidden vehicle and adversary at each tick of
    one search (no observation after the current one), packed per tick for the kernel."""

    def __init__(self, ctx: PlanningContext, obs: Observation, n_ticks: int):
        self.ctx = ctx
        self.obs = obs
        reach = AdversaryReach(obs)
        parts = [self._ahead(threat_shadows(obs, k * TICK_S, reach)) for k in range(n_ticks + 1)]
        self.n_ticks = n_ticks
        self.tick_off = np.concatenate([[0], np.cumsum([len(p) for p in parts])]).astype(np.int64)
        self.lane = np.concatenate([p.lane for p in parts]).astype(np.int64)
        self.lo = np.concatenate([p.lo for p in parts]).astype(float)
        self.hi = np.concatenate([p.hi for p in parts]).astype(float)
        t, grid = ctx.game.tables, ctx.game.grid
        self._scene = K.FrsScene(float(grid.s0), float(grid.ds), float(grid.l0), float(grid.dl), float(grid.psi_max),
                                 int(grid.n_s), int(grid.n_l), int(grid.n_psi),
                                 t.LO, t.HI, t.off.astype(np.int64), t.i0.astype(np.int64), t.nw.astype(np.int64),
                                 self.tick_off, self.lane, self.lo, self.hi)
        self.psi_max = grid.psi_max

    def _ahead(self, sh: ShadowArrays) -> ShadowArrays:
        """Drop the shadows behind the ego on its own route lanes: vehicles there are its
        followers, bound by the follower rule to brake for it (docs/DESIGN.md §1.2)."""
        if len(sh) == 0:
            return sh
        route, graph = self.ctx.route, self.ctx.graph
        rear = self.obs.ego.s - self.ctx.limits.length / 2
        keep = np.ones(len(sh), dtype=bool)
        for m, (k, lo) in enumerate(zip(sh.lane, sh.lo)):
            lane_id = graph.lane_ids[int(k)]
            if lane_id in route.lane_ids and route.path_s(lane_id, float(lo)) < rear:
                keep[m] = False
        return ShadowArrays(lane=sh.lane[keep], lo=sh.lo[keep], hi=sh.hi[keep], v_hi=sh.v_hi[keep],
                            open_rear=sh.open_rear[keep])

    def clear(self, s, l, v, vl, ticks) -> bool:
        """Whether the ego footprints at Frenet poses (s, l) moving at (v, vl) avoid the
        occupancy of their ticks (arrays of equal length)."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        l = np.atleast_1d(np.asarray(l, dtype=float))
        v = np.atleast_1d(np.asarray(v, dtype=float))
        vl = np.atleast_1d(np.asarray(vl, dtype=float))
        ticks = np.minimum(np.atleast_1d(np.asarray(ticks, dtype=np.int64)), self.n_ticks)
        psi = np.where((v > 1e-3) | (np.abs(vl) > 1e-3), np.arctan2(vl, np.maximum(v, 1e-3)), 0.0)
        psi = np.clip(psi, -self.psi_max, self.psi_max)
        return bool(K.poses_clear(s, l, psi, ticks, self._scene))


def own_lane_centred(ctx: PlanningContext, st: EgoState) -> bool:
    lane_id, _ = ctx.route.lane_at(st.s)
    lane = ctx.net.lane(lane_id)
    return abs(st.l) <= (lane.width - ctx.limits.width) / 2 and abs(st.v_lat) < 1e-6


class BaselinePlanner(ModeMachinePlanner):
    kind = PlannerKind.BASELINE
    claims_safe = True  # FRS avoidance verifies every executed tick (docs/DESIGN.md §1.11)

    def __init__(self, ctx: PlanningContext, max_expansions: int = 1500, max_checks: int = 600,
                 compiled: bool = True):
        super().__init__(ctx)
        self.compiled = compiled   # False: the Python search loop (the compiled one's reference)
        self.max_expansions = max_expansions
        self.max_checks = max_checks

    def _braking_clear(self, frs: FrsOccupancy, st: EgoState, tick: int) -> tuple[bool, float]:
        """Full braking straight on from ``st`` stays clear of the FRS; also the stop point."""
        a = self.ctx.limits.a_lon_min
        t_stop = st.v_lon / -a
        n = int(math.ceil(t_stop / TICK_S - 1e-9))
        tt = np.minimum(TICK_S * np.arange(1, n + 1), t_stop)
        s = st.s + st.v_lon * tt + 0.5 * a * tt * tt
        ok = frs.clear(s, np.full(n, st.l), np.maximum(st.v_lon + a * tt, 0.0), np.zeros(n),
                       tick + np.arange(1, n + 1)) if n else True
        return ok, st.s + st.v_lon * t_stop / 2

    def _fail_safe(self, frs: FrsOccupancy, st: EgoState, tick: int) -> bool:
        """Full braking in the ego's own lane from ``st`` stays clear of the FRS and comes to
        rest where Ω's lanes allow (clear of every foe lane: possibly inside a junction, short
        of its first conflicting lane)."""
        ctx = self.ctx
        if not own_lane_centred(ctx, st):
            return False
        ok, s_stop = self._braking_clear(frs, st, tick)
        if not ok:
            return False
        return inv_safe_state(EgoState(s=s_stop, l=st.l, v_lon=0.0, v_lat=0.0, t=st.t), None, ctx.game)

    def verify(self, obs: Observation, nxt: EgoState) -> bool:
        """The next tick and full braking from it stay clear of the latest FRS."""
        frs = FrsOccupancy(self.ctx, obs, self._n_ticks(1))
        if not frs.clear(nxt.s, nxt.l, nxt.v_lon, nxt.v_lat, 1):
            return False
        return self._braking_clear(frs, nxt, 1)[0]

    def _n_ticks(self, steps: int) -> int:
        brake = int(math.ceil(self.ctx.game.v_cap / -self.ctx.limits.a_lon_min / TICK_S)) + 1
        return int(round(steps * self.ctx.lattice.step_s / TICK_S)) + brake

    def _kernel_check(self, frs: FrsOccupancy, edges: EdgeChecker) -> BaselineCheck:
        """``accept`` below as the compiled search's node check."""
        ctx = self.ctx
        return BaselineCheck(edges.kernel_check(), frs._scene, float(frs.psi_max), int(frs.n_ticks),
                             int(round(ctx.lattice.step_s / TICK_S)), int(ctx.lattice.horizon_steps),
                             float(ctx.lattice.step_s), float(TICK_S), float(ctx.limits.a_lon_min),
                             np.ascontiguousarray(ctx.route.lane_start_s, dtype=np.float64),
                             np.ascontiguousarray(ctx.route_lane_widths, dtype=np.float64), float(ctx.limits.width),
                             ctx.game.kernel, ctx.game.kernel_observed(None, _NO_VEHICLES.t), float(_NO_VEHICLES.t))

    def play_open_loop(self, obs: Observation) -> Plan | None:
        ctx = self.ctx
        dt = ctx.lattice.step_s
        n_steps = ctx.lattice.horizon_steps
        frs = FrsOccupancy(ctx, obs, self._n_ticks(n_steps))
        edges = EdgeChecker(ctx, obs)
        per_edge = int(round(dt / TICK_S))

        def accept(parent: Node, child: EgoState, action) -> tuple[bool, object]:
            if not edges.clear(parent.state, action, child):
                return False, None
            base = parent.k * per_edge
            pts = rollout_edge(parent.state, action[0], action[1], dt, TICK_S)
            if not frs.clear(pts[:, 0], pts[:, 1], pts[:, 2], pts[:, 3], base + np.arange(1, len(pts) + 1)):
                return False, None
            tick = (parent.k + 1) * per_edge
            if parent.k + 1 == n_steps:
                return self._fail_safe(frs, child, tick), None
            # every node must keep a braking escape; without it no continuation is fail-safe
            return self._braking_clear(frs, child, tick)[0], None

        res = search(obs.ego, ctx.lattice, ctx.actions, ctx.speed_limit, ctx.limits.a_lon_max, accept,
                     partial(lane_penalties, ctx), max_expansions=self.max_expansions,
                     max_checks=self.max_checks,
                     seeds=planning_seeds(ctx, obs, self._previous_actions(obs)),
                     tail_room=leader_room(ctx, obs), v_cap_many=ctx.speed_limits,
                     compiled=CompiledSearch(ctx, obs, self._kernel_check(frs, edges), stop_line=False)
                     if self.compiled else None)
        self.last_info = res.info()
        # without a fail-safe ending a partial plan is not a baseline plan
        return Plan.from_search(res, dt) if res.complete else None
