"""Keeping a lattice edge clear of observed vehicles (their constant-speed predictions) and on
the road, and the small costs for straddling lanes or using the oncoming lane."""

from __future__ import annotations

import math

import numpy as np

from occsim.game.ego import EgoState
from occsim.planning import _clearance_kernels as K
from occsim.planning.context import PlanningContext
from occsim.planning.lattice import rollout_edge
from occsim.planning.world import WorldView
from occsim.road.footprint import rectangle_corners

TICK_S = 0.1
CLEARANCE_M = 0.3   # margin kept around the ego footprint against observed vehicles [m]


class EdgeChecker:
    """Checks edges of one search against the obstacles predicted at every 0.1 s tick."""

    def __init__(self, ctx: PlanningContext, view: WorldView, include_adversaries: bool = False):
        self.ctx = ctx
        self.view = view
        self._boxes: dict[int, np.ndarray] = {}
        self.include_adversaries = include_adversaries

    def _obstacles_at(self, tick: int) -> np.ndarray:
        box = self._boxes.get(tick)
        if box is None:
            o = self.view.obstacles
            if len(o):
                p = o.predict(tick * TICK_S)
                box = rectangle_corners(p.x, p.y, p.yaw, p.length, p.width)
            else:
                box = np.zeros((0, 4, 2))
            self._boxes[tick] = box
        return box

    def clear(self, start: EgoState, action, end: EgoState) -> bool:
        ctx = self.ctx
        pts = rollout_edge(start, action[0], action[1], ctx.lattice.step_s, TICK_S)
        i = np.clip(((pts[:, 0] - ctx.grid_s0) / ctx.grid_ds).astype(np.int64), 0, len(ctx.l_lo) - 1)
        if np.any(pts[:, 1] < ctx.l_lo[i] - 1e-6) or np.any(pts[:, 1] > ctx.l_hi[i] + 1e-6):
            return False
        if len(self.view.obstacles) == 0:
            return True
        base = int(round((start.t - self.view.t) / TICK_S))
        boxes = [self._obstacles_at(base + j + 1) for j in range(len(pts))]
        box_off = np.concatenate([[0], np.cumsum([len(b) for b in boxes])]).astype(np.int64)
        path = ctx.route.path
        xy = path.position(pts[:, 0], pts[:, 1])
        moving = (pts[:, 2] > 1e-3) | (np.abs(pts[:, 3]) > 1e-3)
        yaw = path.heading(pts[:, 0]) + np.where(moving, np.arctan2(pts[:, 3], np.maximum(pts[:, 2], 1e-3)), 0.0)
        return not K.poses_hit_boxes(np.ascontiguousarray(xy[:, 0]), np.ascontiguousarray(xy[:, 1]), yaw,
                                     ctx.limits.length / 2 + CLEARANCE_M, ctx.limits.width / 2 + CLEARANCE_M,
                                     box_off, np.ascontiguousarray(np.concatenate(boxes)))


def lane_penalty(ctx: PlanningContext, state: EgoState, action) -> float:
    """Progress-equivalent cost [m] of one edge: off the lane centre, on the oncoming side,
    lateral acceleration."""
    lane_id, _ = ctx.route.lane_at(state.s)
    lane_w = ctx.net.lane(lane_id).width
    cost = 0.05 * abs(action[1]) + 0.02 * abs(action[0])
    half = ctx.limits.width / 2
    if state.l + half > lane_w / 2:       # over the centre line
        cost += 0.3
    cost += 0.05 * abs(state.l)
    return cost
