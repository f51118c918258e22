"""numba kernel: does an oriented rectangle overlap any of a set of rectangles? (The edge
clearance test of the planners.) Reference: ``occsim.road.footprint.overlaps``."""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _corners(x, y, yaw, hl, hw, out):
    c, s = math.cos(yaw), math.sin(yaw)
    sx = (1.0, 1.0, -1.0, -1.0)
    sy = (-1.0, 1.0, 1.0, -1.0)
    for k in range(4):
        dx, dy = sx[k] * hl, sy[k] * hw
        out[k, 0] = x + dx * c - dy * s
        out[k, 1] = y + dx * s + dy * c


@njit(cache=True)
def _separated(a, b):
    """Separating-axis test of two convex quads given by 4 corners in order; touching is
    separated (matches ``footprint.overlaps``)."""
    for rect in (a, b):
        for k in range(2):
            ex = rect[k + 1, 0] - rect[k, 0]
            ey = rect[k + 1, 1] - rect[k, 1]
            ax, ay = -ey, ex
            amin, amax, bmin, bmax = np.inf, -np.inf, np.inf, -np.inf
            for q in range(4):
                pa = a[q, 0] * ax + a[q, 1] * ay
                pb = b[q, 0] * ax + b[q, 1] * ay
                amin, amax = min(amin, pa), max(amax, pa)
                bmin, bmax = min(bmin, pb), max(bmax, pb)
            if amax <= bmin or bmax <= amin:
                return True
    return False


@njit(cache=True)
def poses_hit_boxes(px, py, pyaw, hl, hw, box_off, boxes):
    """True if the rectangle at pose q (half length ``hl``, half width ``hw``) overlaps any
    box of its own tick: boxes ``box_off[q]:box_off[q+1]`` of the (M, 4, 2) array."""
    ego = np.empty((4, 2))
    for q in range(px.shape[0]):
        if box_off[q + 1] == box_off[q]:
            continue
        _corners(px[q], py[q], pyaw[q], hl, hw, ego)
        r = hl + hw
        for m in range(box_off[q], box_off[q + 1]):
            cx = 0.25 * (boxes[m, 0, 0] + boxes[m, 1, 0] + boxes[m, 2, 0] + boxes[m, 3, 0])
            cy = 0.25 * (boxes[m, 0, 1] + boxes[m, 1, 1] + boxes[m, 2, 1] + boxes[m, 3, 1])
            rb = 0.0
            for k in range(4):
                rb = max(rb, math.hypot(boxes[m, k, 0] - cx, boxes[m, k, 1] - cy))
            if math.hypot(px[q] - cx, py[q] - cy) > r + rb:
                continue
            if not _separated(ego, boxes[m]):
                return True
    return False
