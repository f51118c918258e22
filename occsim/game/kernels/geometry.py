"""Geometry of rectangles: corners in a lane's frame, clipping to a lane slab, distances,
poses along polylines and the separating-axis test of oriented boxes."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

INF = np.inf

# corner signs of a rectangle (front-left, rear-left, rear-right, front-right)
_SA = np.array([1.0, -1.0, -1.0, 1.0])
_SB = np.array([1.0, 1.0, -1.0, -1.0])


@njit(cache=True)
def slab_u_range(u, w, h):
    """u-extent of the convex quadrilateral (u[4], w[4]) clipped to |w| <= h; (inf, -inf) if empty."""
    umin = INF
    umax = -INF
    for c in range(4):
        if abs(w[c]) <= h:
            umin = min(umin, u[c])
            umax = max(umax, u[c])
    for c in range(4):
        d = (c + 1) % 4
        for side in range(2):
            bound = h if side == 0 else -h
            fa = w[c] - bound
            fb = w[d] - bound
            if fa * fb < 0.0:
                tt = fa / (fa - fb)
                uu = u[c] + tt * (u[d] - u[c])
                umin = min(umin, uu)
                umax = max(umax, uu)
    return umin, umax


@njit(cache=True)
def rect_in_frame(cx, cy, hd, hl, hw, ox, oy, tx, ty, u, w):
    """Corners of the rectangle (centre, heading, half sizes) in the frame (origin o, axis t)."""
    ch = math.cos(hd)
    sh = math.sin(hd)
    for k in range(4):
        px = cx + _SA[k] * hl * ch - _SB[k] * hw * sh - ox
        py = cy + _SA[k] * hl * sh + _SB[k] * hw * ch - oy
        u[k] = px * tx + py * ty
        w[k] = -px * ty + py * tx


@njit(cache=True)
def point_rect_dist(px, py, cx, cy, hd, hl, hw):
    dx = px - cx
    dy = py - cy
    ch = math.cos(hd)
    sh = math.sin(hd)
    a = abs(dx * ch + dy * sh) - hl
    b = abs(-dx * sh + dy * ch) - hw
    a = max(a, 0.0)
    b = max(b, 0.0)
    return math.sqrt(a * a + b * b)


@njit(cache=True, inline="always")
def poly_pose(sq, lq, px, py, ps, a, b):
    """(x, y, heading) of Frenet (sq, lq) on the polyline px/py/ps[a:b]; ends extend straight."""
    n = b - a
    k = a + np.searchsorted(ps[a:b], sq, side="right") - 1
    if k < a:
        k = a
    if k > a + n - 2:
        k = a + n - 2
    dx = px[k + 1] - px[k]
    dy = py[k + 1] - py[k]
    ln = math.sqrt(dx * dx + dy * dy)
    tx = dx / ln
    ty = dy / ln
    d = sq - ps[k]
    return px[k] + tx * d - ty * lq, py[k] + ty * d + tx * lq, math.atan2(ty, tx)


@njit(cache=True, inline="always")
def obb_of_two(x0, y0, c0, s0, x1, y1, c1, s1, hl, hw, margin, out):
    """Oriented box (axis of pose 0) covering the rectangles at two poses (centre, cos and
    sin of the heading), grown by ``margin``: out = (cx, cy, cos, sin, half_len, half_wid).
    Headings come as cos/sin because the rollout loop tests each pose against many others."""
    amin = INF
    amax = -INF
    bmin = INF
    bmax = -INF
    for pose in range(2):
        x = x0 if pose == 0 else x1
        y = y0 if pose == 0 else y1
        ch = c0 if pose == 0 else c1
        sh = s0 if pose == 0 else s1
        for q in range(4):
            px = x + _SA[q] * hl * ch - _SB[q] * hw * sh - x0
            py = y + _SA[q] * hl * sh + _SB[q] * hw * ch - y0
            pa = px * c0 + py * s0
            pb = -px * s0 + py * c0
            amin = min(amin, pa)
            amax = max(amax, pa)
            bmin = min(bmin, pb)
            bmax = max(bmax, pb)
    ca = 0.5 * (amin + amax)
    cb = 0.5 * (bmin + bmax)
    out[0] = x0 + ca * c0 - cb * s0
    out[1] = y0 + ca * s0 + cb * c0
    out[2] = c0
    out[3] = s0
    out[4] = 0.5 * (amax - amin) + margin
    out[5] = 0.5 * (bmax - bmin) + margin


@njit(cache=True, inline="always")
def obb_overlap(A, B):
    """Separating-axis test of two oriented boxes (cx, cy, cos, sin, half_len, half_wid)."""
    dx = B[0] - A[0]
    dy = B[1] - A[1]
    ca, sa, cb, sb = A[2], A[3], B[2], B[3]
    overlap = True
    for axis in range(4):
        if axis == 0:
            nx, ny = ca, sa
        elif axis == 1:
            nx, ny = -sa, ca
        elif axis == 2:
            nx, ny = cb, sb
        else:
            nx, ny = -sb, cb
        ra = (A[4] * abs(ca * nx + sa * ny) + A[5] * abs(-sa * nx + ca * ny)
              + B[4] * abs(cb * nx + sb * ny) + B[5] * abs(-sb * nx + cb * ny))
        if abs(dx * nx + dy * ny) > ra:
            overlap = False
    return overlap
