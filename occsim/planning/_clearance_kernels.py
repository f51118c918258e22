"""numba kernel: does an oriented rectangle overlap any of a set of rectangles? (The edge
clearance test of the planners.) Reference: ``occsim.road.footprint.overlaps``."""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types
from numba.experimental import structref

CORNERS = 4  # corners of a footprint rectangle, in order ((M, 4, 2) box arrays)

# One search's road and predicted obstacles, as one StructRef argument (built once per
# search; an edge check then unboxes one pointer instead of a dozen arrays and scalars).
EDGE_FIELDS = (
    "dt",  # [s] edge duration
    "tick",  # [s] spacing of the checked poses along an edge (and of the obstacle predictions)
    "pxy", "ps",  # the route path: (n, 2) vertices [m] and their arc lengths (n,) [m]
    "l_lo", "l_hi",  # (n_cells,) drivable band of the footprint centre per route grid cell [m]
    "g_s0", "g_ds",  # route grid origin and step [m]
    "hl", "hw",  # [m] half length and half width of the ego footprint, margins included
    "boxes",  # (T, M, 4, 2) obstacle corners predicted at each tick [m]
    "n_boxes",  # (T,) how many of each tick's rows are in use
)


@structref.register
class EdgeSceneType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class EdgeScene(structref.StructRefProxy):
    """The edge check's per-search data as one kernel argument (fields: ``EDGE_FIELDS``)."""


structref.define_proxy(EdgeScene, EdgeSceneType, list(EDGE_FIELDS))


@njit(cache=True)
def _corners(x, y, yaw, hl, hw, out):
    c, s = math.cos(yaw), math.sin(yaw)
    sx = (1.0, 1.0, -1.0, -1.0)
    sy = (-1.0, 1.0, 1.0, -1.0)
    for k in range(CORNERS):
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
            for q in range(CORNERS):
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
    ego = np.empty((CORNERS, 2))
    for q in range(px.shape[0]):
        if box_off[q + 1] == box_off[q]:
            continue
        _corners(px[q], py[q], pyaw[q], hl, hw, ego)
        r = hl + hw
        for m in range(box_off[q], box_off[q + 1]):
            cx = 0.25 * (boxes[m, 0, 0] + boxes[m, 1, 0] + boxes[m, 2, 0] + boxes[m, 3, 0])
            cy = 0.25 * (boxes[m, 0, 1] + boxes[m, 1, 1] + boxes[m, 2, 1] + boxes[m, 3, 1])
            rb = 0.0
            for k in range(CORNERS):
                rb = max(rb, math.hypot(boxes[m, k, 0] - cx, boxes[m, k, 1] - cy))
            if math.hypot(px[q] - cx, py[q] - cy) > r + rb:
                continue
            if not _separated(ego, boxes[m]):
                return True
    return False


@njit(cache=True)
def _path_pose(pxy, ps, s, l):
    """Cartesian point and heading of Frenet (s, l) on a polyline (ends extended)."""
    n = ps.shape[0]
    lo, hi = 0, n - 2
    while lo < hi:  # last segment whose start is <= s
        mid = (lo + hi + 1) // 2
        if ps[mid] <= s:
            lo = mid
        else:
            hi = mid - 1
    k = lo
    dx = pxy[k + 1, 0] - pxy[k, 0]
    dy = pxy[k + 1, 1] - pxy[k, 1]
    seg = math.hypot(dx, dy)
    tx, ty = dx / seg, dy / seg
    u = s - ps[k]
    return pxy[k, 0] + tx * u - ty * l, pxy[k, 1] + ty * u + tx * l, math.atan2(ty, tx)


@njit(cache=True)
def edge_clear(s0, l0, v0, vl0, a_lon, a_lat, base_tick, scene):
    """Whether the lattice edge from (s0, l0) [m] at (v0, vl0) [m/s] with accelerations
    (a_lon, a_lat) [m/s^2], starting ``base_tick`` ticks into the search, stays inside the
    drivable band and clear of the obstacle boxes predicted at each of its ticks
    (``scene``: ``EdgeScene``; ``boxes[t, :n_boxes[t]]``): the numba twin of
    ``clearance.EdgeChecker.clear_reference``."""
    dt, tick, pxy, ps, l_lo, l_hi = scene.dt, scene.tick, scene.pxy, scene.ps, scene.l_lo, scene.l_hi
    g_s0, g_ds, hl, hw, boxes, n_boxes = scene.g_s0, scene.g_ds, scene.hl, scene.hw, scene.boxes, scene.n_boxes
    n = int(round(dt / tick))
    ego = np.empty((CORNERS, 2))
    t_stop = v0 / -a_lon if a_lon < 0 else np.inf
    n_cells = l_lo.shape[0]
    for j in range(1, n + 1):
        ts = j * tick
        tt = min(ts, t_stop)
        s = s0 + v0 * tt + 0.5 * a_lon * tt * tt
        l = l0 + vl0 * ts + 0.5 * a_lat * ts * ts
        v = max(v0 + a_lon * tt, 0.0)
        vl = vl0 + a_lat * ts
        i = min(max(int((s - g_s0) / g_ds), 0), n_cells - 1)
        if l < l_lo[i] - 1e-6 or l > l_hi[i] + 1e-6:
            return False
        t = base_tick + j
        if t >= boxes.shape[0]:
            t = boxes.shape[0] - 1
        m = n_boxes[t]
        if m == 0:
            continue
        x, y, head = _path_pose(pxy, ps, s, l)
        yaw = head + (math.atan2(vl, max(v, 1e-3)) if (v > 1e-3 or abs(vl) > 1e-3) else 0.0)
        _corners(x, y, yaw, hl, hw, ego)
        r = hl + hw
        for b in range(m):
            bx = boxes[t, b]
            cx = 0.25 * (bx[0, 0] + bx[1, 0] + bx[2, 0] + bx[3, 0])
            cy = 0.25 * (bx[0, 1] + bx[1, 1] + bx[2, 1] + bx[3, 1])
            rb = 0.0
            for k in range(CORNERS):
                rb = max(rb, math.hypot(bx[k, 0] - cx, bx[k, 1] - cy))
            if math.hypot(x - cx, y - cy) > r + rb:
                continue
            if not _separated(ego, bx):
                return False
    return True


@njit(cache=True)
def lane_penalties_kernel(s, l, a_lon, a_lat, lane_start_s, lane_width, ego_half_width):
    """``clearance.lane_penalties_reference`` (the same arithmetic in the same order, so the
    costs are bit-identical): a search node's children cost one call instead of a dozen numpy
    operations on a few elements each."""
    n = s.shape[0]
    out = np.empty(n)
    last = lane_start_s.shape[0] - 1
    for i in range(n):
        k = np.searchsorted(lane_start_s, s[i], side="right") - 1
        k = min(max(k, 0), last)
        over = 0.3 if l[i] + ego_half_width > lane_width[k] / 2 else 0.0
        out[i] = 0.05 * abs(a_lat[i]) + 0.02 * abs(a_lon[i]) + over + 0.05 * abs(l[i])
    return out
