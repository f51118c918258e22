"""Keeping a lattice edge clear of observed vehicles (their constant-speed predictions) and on
the road, and the small costs for straddling lanes or using the oncoming lane."""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from occsim.game.ego import EgoState
from occsim.planning import _clearance_kernels as K
from occsim.planning.context import PlanningContext
from occsim.planning.lattice import rollout_edge
from occsim.planning.base import Observation
from occsim.road.footprint import overlaps, rectangle_corners

TICK_S = 0.1
CLEARANCE_M = 0.3   # margin kept around the ego footprint against observed vehicles [m]


def stops_before(state: EgoState, stop_s: float, limits) -> bool:
    """Whether the ego's front, braking at ``limits.a_lon_min`` from ``state``, comes to rest
    at or before route arc length ``stop_s`` (always, for inf)."""
    if stop_s == math.inf:
        return True
    v = state.v_lon
    return state.s + limits.length / 2 + v * v / (-2.0 * limits.a_lon_min) <= stop_s


class EdgeChecker:
    """Checks edges of one search against the obstacles predicted at every 0.1 s tick
    (boxes for the whole horizon are predicted once per search)."""

    def __init__(self, ctx: PlanningContext, obs: Observation):
        self.ctx = ctx
        self.obs = obs
        n_ticks = int(round(ctx.lattice.horizon_steps * ctx.lattice.step_s / TICK_S)) + 2
        o = obs.obstacles
        self.boxes = np.zeros((n_ticks, max(len(o), 1), K.CORNERS, 2))
        self.n_boxes = np.zeros(n_ticks, dtype=np.int64)
        if len(o):
            # straight along each heading, anywhere from braking at d_obs to constant speed
            # (the game's prediction interval), for every tick at once
            x, y, length = o.straight_reach((np.arange(n_ticks) * TICK_S)[:, None], ctx.odd.d_obs)
            shape = x.shape
            self.boxes[:, :len(o)] = rectangle_corners(
                x.ravel(), y.ravel(), np.broadcast_to(o.yaw, shape).ravel(), length.ravel(),
                np.broadcast_to(o.width, shape).ravel()).reshape(shape + (K.CORNERS, 2))
            self.n_boxes[:] = len(o)
        path = ctx.route.path
        self._hl = ctx.limits.length / 2 + CLEARANCE_M
        self._hw = ctx.limits.width / 2 + CLEARANCE_M
        pxy, ps = np.ascontiguousarray(path.xy), np.ascontiguousarray(path.s)
        self._scene = K.EdgeScene(ctx.lattice.step_s, TICK_S, pxy, ps, ctx.l_lo, ctx.l_hi, ctx.grid_s0, ctx.grid_ds,
                                  self._hl, self._hw, self.boxes, self.n_boxes)

    def clear(self, start: EgoState, action, end: EgoState) -> bool:
        if not self.can_stop(end):
            return False
        base = int(round((start.t - self.obs.t) / TICK_S))
        return bool(K.edge_clear(start.s, start.l, start.v_lon, start.v_lat, float(action[0]), float(action[1]),
                                 base, self._scene))

    def kernel_check(self):
        """``clear`` as the compiled search's node check (``_node_checks.EdgeCheck``)."""
        from occsim.planning._node_checks import EdgeCheck

        return EdgeCheck(self._scene, float(self.obs.stop_s), float(self.ctx.limits.length / 2),
                         float(self.ctx.limits.a_lon_min), float(self.obs.t), float(TICK_S))

    def can_stop(self, end: EgoState) -> bool:
        """Whether the ego's front can still stop before the observation's ``stop_s`` (a red
        light) from ``end``. Along an edge of constant acceleration above the strongest
        braking the point where a full stop would end only moves forward, so the end state
        decides for the whole edge."""
        return stops_before(end, self.obs.stop_s, self.ctx.limits)

    def clear_reference(self, start: EgoState, action, end: EgoState) -> bool:
        """Slow numpy/SAT version of ``clear``."""
        if not self.can_stop(end):
            return False
        ctx = self.ctx
        pts = rollout_edge(start, action[0], action[1], ctx.lattice.step_s, TICK_S)
        i = np.clip(((pts[:, 0] - ctx.grid_s0) / ctx.grid_ds).astype(np.int64), 0, len(ctx.l_lo) - 1)
        if np.any(pts[:, 1] < ctx.l_lo[i] - 1e-6) or np.any(pts[:, 1] > ctx.l_hi[i] + 1e-6):
            return False
        base = int(round((start.t - self.obs.t) / TICK_S))
        path = ctx.route.path
        for j, (s, l, v, vl) in enumerate(pts):
            t = min(base + j + 1, len(self.n_boxes) - 1)
            if self.n_boxes[t] == 0:
                continue
            xy = path.position(s, l)
            yaw = float(path.heading(s)) + (math.atan2(vl, max(v, 1e-3)) if v > 1e-3 or abs(vl) > 1e-3 else 0.0)
            ego = rectangle_corners(xy[0], xy[1], yaw, 2 * self._hl, 2 * self._hw)[0]
            if overlaps(ego, self.boxes[t, :self.n_boxes[t]]).any():
                return False
        return True


def lane_penalties(ctx: PlanningContext, s: np.ndarray, l: np.ndarray, a_lon: np.ndarray,
                   a_lat: np.ndarray) -> np.ndarray:
    """Progress-equivalent cost [m] of edges ending at (s, l) with these accelerations: off
    the lane centre, over the centre line (on the oncoming side), lateral acceleration."""
    f = np.ascontiguousarray
    return K.lane_penalties_kernel(f(s, dtype=np.float64), f(l, dtype=np.float64), f(a_lon, dtype=np.float64),
                                   f(a_lat, dtype=np.float64), ctx.route.lane_start_s, ctx.route_lane_widths,
                                   ctx.limits.width / 2)


def lane_penalties_reference(ctx: PlanningContext, s: np.ndarray, l: np.ndarray, a_lon: np.ndarray,
                             a_lat: np.ndarray) -> np.ndarray:
    """``lane_penalties`` in numpy."""
    half_lane = ctx.route_lane_widths[ctx.route.lane_index_at(s)] / 2
    over = l + ctx.limits.width / 2 > half_lane
    return 0.05 * np.abs(a_lat) + 0.02 * np.abs(a_lon) + 0.3 * over + 0.05 * np.abs(l)


def creep_room(ctx: PlanningContext) -> Callable[[EgoState], float]:
    """For a plan's final state: the room [m] to the creep stop line of the next conflict
    ahead along the route (where the ego's footprint, centred on the route's lane, would first
    touch a foe lane: ``SafeSetTable.creep_end``, the same at every lateral offset); inf when
    the state is on or past a foe lane, or no conflict follows. Whether the ego may cross
    there is decided by the safety checks when it gets there, not by this value."""
    return _room_to(ctx, ctx.game.safe.creep_end)


def _room_to(ctx: PlanningContext, line: np.ndarray) -> Callable[[EgoState], float]:
    """The room [m] from a state to ``line[i]`` of its route grid cell (inf off the grid)."""
    grid = ctx.game.grid

    def room(state: EgoState) -> float:
        i = int(math.floor((state.s - grid.s0) / grid.ds))
        if not 0 <= i < grid.n_s:
            return math.inf
        return max(float(line[i]) - state.s, 0.0)

    return room


def stop_line_room(ctx: PlanningContext) -> Callable[[EgoState], float]:
    """For a plan's final state: the room [m] to the next creep stop line the ego has still to
    reach, the search's ``stop_line``. As :func:`creep_room`, except on a foe lane: there it is
    the line of the next conflict after that lane (inf when none follows), not inf. A plan that
    ends its horizon on a junction's foe lane is as far from the next junction's line as one
    that has crossed it, and pays the same for the time it still needs to get there; with inf,
    a plan that waits and ends on the foe lane paid nothing and beat the plan that goes now
    and crosses it (the ego stood at the line of the second of two junctions for good)."""
    return _room_to(ctx, stop_lines(ctx))


def stop_lines(ctx: PlanningContext) -> np.ndarray:
    """Per route grid cell, the route arc length of the stop line :func:`stop_line_room`
    measures to [m] (inf: none ahead)."""
    end = ctx.game.safe.creep_end
    # an inf cell (on a foe lane, or clear up to the grid's end) takes the line of the first
    # finite cell ahead of it
    n = len(end)
    finite = np.where(np.isfinite(end), np.arange(n), n)
    first = np.minimum.accumulate(finite[::-1])[::-1]
    return np.where(first < n, np.asarray(end)[np.minimum(first, n - 1)], np.inf)


def leader_poses(ctx: PlanningContext, o, t: float) -> list:
    """Per observed vehicle of ``o``: its route (s, l, ok) predicted to time ``t`` and one
    second later (what :func:`leader_room` measures a plan's room to)."""
    return list(zip(ctx.game.observed_route_sl(o, t), ctx.game.observed_route_sl(o, t + 1.0)))


def leader_room(ctx: PlanningContext, obs: Observation) -> Callable[[EgoState], float]:
    """For a plan's final state: how far the ego can still get in ``LatticeSpec.tail_s`` before
    it reaches an observed vehicle ahead that it overlaps laterally (at that vehicle's
    predicted speed along the route) [m]; inf when none is ahead. A plan that closes up behind
    a slow truck at speed is worth no more than one that follows it."""
    o = obs.obstacles
    tail = ctx.lattice.tail_s
    half_len, half_w = ctx.limits.length / 2, ctx.limits.width / 2
    if len(o) == 0:
        return lambda state: math.inf

    # every complete plan ends at the same time: the vehicles' route poses once per time
    poses: dict[float, list] = {}

    def room(state: EgoState) -> float:
        if state.t not in poses:
            poses[state.t] = leader_poses(ctx, o, state.t)
        best = math.inf
        for q, ((s, l, ok), (s1, _, ok1)) in enumerate(poses[state.t]):
            if not (ok and ok1) or abs(l - state.l) >= half_w + o.width[q] / 2:
                continue
            gap = s - o.length[q] / 2 - (state.s + half_len) - CLEARANCE_M
            if gap < 0:
                continue  # alongside or behind
            best = min(best, max(gap + (s1 - s) * tail, 0.0))
        return best

    return room
