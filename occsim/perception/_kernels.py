"""numba kernel of lane-sample visibility (reference: ``occsim.perception.reference``).

Definition (the reference implements the same one with shapely): a point ``q`` is visible
from the sensor ``s`` iff |q - s| <= r (horizontal), the closed segment [s, q] meets no
occluder polygon (closed sets: touching an edge or a corner blocks; a sensor inside or on an
occluder sees nothing), and the 3-D sight line clears the terrain (see ``terrain.py``).
``occupied`` marks in-range points in the closed footprint of a vehicle occluder.

Candidates come from ``_culling``; blocks of consecutive samples wholly out of range are
skipped at once. The exact tests use the exact orientation predicate: for a strictly convex
occluder, q must be in the closed cone of its front chain (the edges facing the sensor) and
not strictly on the sensor's side of the front edge its sight line passes; for any other
polygon every edge is intersected with the sight segment. The per-point tests are written
inline: helpers taking arrays would pay reference counting on every call.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.perception._culling import (angle_bin, box_bins, candidate_bins, extent, front_chain, near_limit2,
                                        pseudo_angle)
from occsim.perception._predicates import in_closed_polygon, orient, orient_filtered


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def _setup_occluders(sx, sy, r_cull, oxy, ooff, oconvex, nbins, b0, b1, dlim2):
    """Per-call data of the occluders; fills their rows of b0, b1, dlim2."""
    n_occ = ooff.shape[0] - 1
    esign = np.empty(oxy.shape[0], dtype=np.int64)
    chain = np.empty(oxy.shape[0] + n_occ, dtype=np.int64)
    coff = np.zeros(n_occ + 1, dtype=np.int64)
    ux = np.empty(oxy.shape[0])
    uy = np.empty(oxy.shape[0])
    for i in range(oxy.shape[0]):
        ux[i] = oxy[i, 0] - sx
        uy[i] = oxy[i, 1] - sy
    sensor_blocked = False
    c = 0
    for k in range(n_occ):
        a, b = ooff[k], ooff[k + 1]
        for i in range(a, b):
            j = i + 1 if i + 1 < b else a
            esign[i] = orient(oxy[i, 0], oxy[i, 1], oxy[j, 0], oxy[j, 1], sx, sy)
        if in_closed_polygon(sx, sy, oxy, a, b):
            sensor_blocked = True
        elif oconvex[k]:
            c = front_chain(esign, a, b, chain, c)
        coff[k + 1] = c
        lo, hi, dmin = extent(ux, uy, a, b, nbins)
        if dmin <= r_cull:
            b0[k], b1[k] = lo, hi
            dlim2[k] = near_limit2(dmin)
    return ux, uy, esign, chain, coff, sensor_blocked


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def _setup_terrain(sx, sy, eye_z, zmin, r_cull, txy, toff, tplane, nbins, b0, b1, dlim2, base):
    """Per-call data of the terrain primitives; fills rows base.. of b0, b1, dlim2.

    Returns m0 (sight-line height above each plane at the eye [m]) and g0 (per edge,
    cross(edge, s - start vertex), >= 0 when the sensor is on the primitive's side).
    """
    n_ter = toff.shape[0] - 1
    tux = np.empty(txy.shape[0])
    tuy = np.empty(txy.shape[0])
    for i in range(txy.shape[0]):
        tux[i] = txy[i, 0] - sx
        tuy[i] = txy[i, 1] - sy
    g0 = np.empty(txy.shape[0])
    m0 = np.zeros(n_ter)
    for k in range(n_ter):
        a, b = toff[k], toff[k + 1]
        if tplane[k, 3] < zmin:
            continue  # every sight line stays above it
        m0[k] = eye_z - (tplane[k, 0] + tplane[k, 1] * sx + tplane[k, 2] * sy)
        for i in range(a, b):
            j = i + 1 if i + 1 < b else a
            g0[i] = (txy[j, 0] - txy[i, 0]) * (sy - txy[i, 1]) - (txy[j, 1] - txy[i, 1]) * (sx - txy[i, 0])
        lo, hi, dmin = extent(tux, tuy, a, b, nbins)
        if dmin <= r_cull:
            b0[base + k], b1[base + k] = lo, hi
            dlim2[base + k] = near_limit2(dmin)
    return m0, g0


@njit(cache=True, error_model="numpy")
def visibility(poses, height, r, h_min, pts, blocks, block_size, oxy, ooff, oveh, oconvex, obox,
               txy, toff, tplane, lane_of, n_lanes, s, nbins):
    """Visibility of sample points from K sensor poses (definition in the module docstring).

    Args:
        poses: (K, 3) sensor x, y and road elevation z [m]; height: eye height above the
            road [m]; r: range [m]; h_min: target height above the road [m].
        pts: (N, 3) points on the road [m]; blocks: ``block_boxes(pts, block_size)``.
        oxy, ooff, oveh, oconvex, obox: occluder vertices (counter-clockwise), offsets,
            vehicle flags, strict-convexity flags, boxes (``Occluders``).
        txy, toff, tplane: terrain vertices, offsets, planes (``Terrain``).
        lane_of: (N,) lane index of each point (points grouped by lane, in order);
        n_lanes: number of lanes L; s: (N,) lane arc lengths [m].
        nbins: number of angular bins.

    Returns:
        visible (K, N), occupied (K, N), the visible intervals (M, 2) [m] pose by pose and
        lane by lane, and their offsets (K L + 1,): pose k, lane l owns rows
        ioff[k L + l]:ioff[k L + l + 1].
    """
    n = pts.shape[0]
    visible = np.zeros((poses.shape[0], n), dtype=np.bool_)
    occupied = np.zeros((poses.shape[0], n), dtype=np.bool_)
    active = np.zeros((poses.shape[0], blocks.shape[0]), dtype=np.bool_)
    for k in range(poses.shape[0]):
        _one_pose(poses[k, 0], poses[k, 1], poses[k, 2] + height, r, h_min, pts, blocks, block_size,
                  oxy, ooff, oveh, oconvex, obox, txy, toff, tplane, nbins, visible[k], occupied[k], active[k])
    ivl, ioff = _runs(visible, s, lane_of, n_lanes, active, block_size)
    return visible, occupied, ivl, ioff


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def _one_pose(sx, sy, eye_z, r, h_min, pts, blocks, block_size, oxy, ooff, oveh, oconvex, obox,
              txy, toff, tplane, nbins, visible, occupied, active):
    """One sensor pose: fills the rows ``visible``, ``occupied`` (N,) and ``active`` (B,)."""
    n = pts.shape[0]
    n_occ = ooff.shape[0] - 1
    n_ter = toff.shape[0] - 1
    r2 = r * r
    r_cull = r * (1.0 + 1e-9) + 1e-9
    zmin = eye_z
    for blk in range(blocks.shape[0]):
        ddx = max(blocks[blk, 0] - sx, 0.0, sx - blocks[blk, 2])
        ddy = max(blocks[blk, 1] - sy, 0.0, sy - blocks[blk, 3])
        if ddx * ddx + ddy * ddy <= r_cull * r_cull:
            active[blk] = True
            for i in range(blk * block_size, min(n, (blk + 1) * block_size)):
                zmin = min(zmin, pts[i, 2] + h_min)
    b0 = np.zeros(n_occ + n_ter, dtype=np.int64)
    b1 = np.empty(n_occ + n_ter, dtype=np.int64)
    for k in range(n_occ + n_ter):
        b1[k] = -1  # no extent: culled
    dlim2 = np.zeros(n_occ + n_ter)
    ux, uy, esign, chain, coff, sensor_blocked = _setup_occluders(sx, sy, r_cull, oxy, ooff, oconvex, nbins,
                                                                  b0, b1, dlim2)
    m0, g0 = _setup_terrain(sx, sy, eye_z, zmin, r_cull, txy, toff, tplane, nbins, b0, b1, dlim2, n_occ)
    boff, cand = candidate_bins(b0, b1, dlim2, nbins)

    for blk in range(blocks.shape[0]):
        if not active[blk]:
            continue
        i_end = min(n, (blk + 1) * block_size)
        q0, q1 = box_bins(sx, sy, blocks[blk, 0], blocks[blk, 1], blocks[blk, 2], blocks[blk, 3], nbins)
        if q0 <= q1:
            n_cand = boff[q1 + 1] - boff[q0]
        else:
            n_cand = boff[nbins] - boff[q0] + boff[q1 + 1]
        if n_cand == 0:
            # nothing can hide these points: only the range decides
            for i in range(blk * block_size, i_end):
                dqx = pts[i, 0] - sx
                dqy = pts[i, 1] - sy
                visible[i] = dqx * dqx + dqy * dqy <= r2 and not sensor_blocked
            continue
        for i in range(blk * block_size, i_end):
            qx, qy = pts[i, 0], pts[i, 1]
            dqx = qx - sx
            dqy = qy - sy
            d2 = dqx * dqx + dqy * dqy
            if d2 > r2:
                continue
            vis = not sensor_blocked
            occ = False
            if dqx == 0.0 and dqy == 0.0:
                # the point under the sensor: in a vehicle only if the sensor is
                for k in range(n_occ):
                    if oveh[k] and in_closed_polygon(qx, qy, oxy, ooff[k], ooff[k + 1]):
                        occ = True
                visible[i] = vis
                occupied[i] = occ
                continue
            q = angle_bin(pseudo_angle(dqx, dqy), nbins)
            for jj in range(boff[q], boff[q + 1]):
                k = cand[jj]
                if d2 < dlim2[k]:
                    continue
                if k >= n_occ:
                    if not vis:
                        continue
                    t = k - n_occ
                    mm0 = m0[t]
                    mm1 = pts[i, 2] + h_min - (tplane[t, 0] + tplane[t, 1] * qx + tplane[t, 2] * qy)
                    if mm0 > 0.0 and mm1 > 0.0:
                        continue  # linear along the sight line: above the plane all the way
                    t0 = 0.0
                    t1 = 1.0
                    a, b = toff[t], toff[t + 1]
                    for e in range(a, b):
                        f = e + 1 if e + 1 < b else a
                        g1 = (txy[f, 0] - txy[e, 0]) * dqy - (txy[f, 1] - txy[e, 1]) * dqx
                        if g1 == 0.0:
                            if g0[e] < 0.0:
                                t0 = 2.0
                        elif g1 > 0.0:
                            t0 = max(t0, -g0[e] / g1)
                        else:
                            t1 = min(t1, -g0[e] / g1)
                        if t0 > t1:
                            break
                    if t0 <= t1 and min(mm0 + t0 * (mm1 - mm0), mm0 + t1 * (mm1 - mm0)) <= 0.0:
                        vis = False
                    continue
                a, b = ooff[k], ooff[k + 1]
                if oveh[k] and obox[k, 0] <= qx <= obox[k, 2] and obox[k, 1] <= qy <= obox[k, 3]:
                    inside = False
                    for e in range(a, b):
                        f = e + 1 if e + 1 < b else a
                        xi, yi, xj, yj = oxy[e, 0], oxy[e, 1], oxy[f, 0], oxy[f, 1]
                        o = orient(xi, yi, xj, yj, qx, qy)
                        if o == 0 and min(xi, xj) <= qx <= max(xi, xj) and min(yi, yj) <= qy <= max(yi, yj):
                            inside = True
                            break
                        if (yi <= qy) != (yj <= qy) and (o > 0) == (yj > yi):
                            inside = not inside
                    if inside:
                        occ = True
                        vis = False
                        break
                if not vis:
                    continue
                c0, c1 = coff[k], coff[k + 1]
                if c1 > c0:
                    v = chain[c0]
                    if orient_filtered(dqx, dqy, ux[v], uy[v], qx, qy, oxy[v, 0], oxy[v, 1], sx, sy) < 0:
                        continue  # left of the cone
                    w = chain[c1 - 1]
                    side_w = orient_filtered(dqx, dqy, ux[w], uy[w], qx, qy, oxy[w, 0], oxy[w, 1], sx, sy)
                    if side_w > 0:
                        continue  # right of the cone
                    for jc in range(c0 + 1, c1):
                        cur = chain[jc]
                        side = side_w if jc == c1 - 1 else orient_filtered(
                            dqx, dqy, ux[cur], uy[cur], qx, qy, oxy[cur, 0], oxy[cur, 1], sx, sy)
                        if side <= 0:
                            p = chain[jc - 1]
                            if orient(oxy[p, 0], oxy[p, 1], oxy[cur, 0], oxy[cur, 1], qx, qy) >= 0:
                                vis = False
                            break
                    continue
                side_a = orient_filtered(dqx, dqy, ux[a], uy[a], qx, qy, oxy[a, 0], oxy[a, 1], sx, sy)
                prev = side_a
                for e in range(a, b):
                    f = e + 1 if e + 1 < b else a
                    cur = side_a if f == a else orient_filtered(dqx, dqy, ux[f], uy[f], qx, qy,
                                                                oxy[f, 0], oxy[f, 1], sx, sy)
                    if prev * cur <= 0:
                        xi, yi, xj, yj = oxy[e, 0], oxy[e, 1], oxy[f, 0], oxy[f, 1]
                        if prev == 0 and cur == 0:
                            # all four points collinear: the segments meet iff their boxes do
                            if (max(min(sx, qx), min(xi, xj)) <= min(max(sx, qx), max(xi, xj))
                                    and max(min(sy, qy), min(yi, yj)) <= min(max(sy, qy), max(yi, yj))):
                                vis = False
                                break
                        elif esign[e] * orient(xi, yi, xj, yj, qx, qy) <= 0:
                            vis = False
                            break
                    prev = cur
            visible[i] = vis
            occupied[i] = occ


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def _runs(visible, s, lane_of, n_lanes, active, block_size):
    """Per pose and lane, [s_i, s_j] of every maximal run of consecutive visible samples;
    inactive blocks hold no visible sample, so only active ones are scanned."""
    n_pose, n = visible.shape
    m_max = n_pose
    for k in range(n_pose):
        for blk in range(active.shape[1]):
            if active[k, blk]:
                m_max += block_size  # one-sample lanes can start a run at every sample
    buf = np.empty((m_max, 2))
    ioff = np.zeros(n_pose * n_lanes + 1, dtype=np.int64)
    m = 0
    for k in range(n_pose):
        v = visible[k]
        for blk in range(active.shape[1]):
            if not active[k, blk]:
                continue
            for i in range(blk * block_size, min(n, (blk + 1) * block_size)):
                if not v[i]:
                    continue
                if i == 0 or not v[i - 1] or lane_of[i - 1] != lane_of[i]:
                    buf[m, 0] = s[i]
                    ioff[k * n_lanes + lane_of[i] + 1] += 1
                if i + 1 == n or not v[i + 1] or lane_of[i + 1] != lane_of[i]:
                    buf[m, 1] = s[i]
                    m += 1
    for q in range(n_pose * n_lanes):
        ioff[q + 1] += ioff[q]
    out = np.empty((m, 2))
    for q in range(m):
        out[q, 0] = buf[q, 0]
        out[q, 1] = buf[q, 1]
    return out, ioff


@njit(cache=True, error_model="numpy")
def append_boxes(xy, off, veh, convex, bbox, x, y, yaw, length, width, min_size):
    """Occluder arrays with N centre-based boxes appended (corners counter-clockwise from
    the rear right, as ``occluders.vehicle_corners`` computes them)."""
    n = x.shape[0]
    for k in range(n):
        if not (length[k] >= min_size and width[k] >= min_size):
            raise ValueError("vehicle length and width must be at least 1 mm")
    v0 = xy.shape[0]
    p0 = off.shape[0] - 1
    # explicit loops rather than slice assignment: the same speed, a fraction of the compile time
    nxy = np.empty((v0 + 4 * n, 2))
    for i in range(v0):
        nxy[i, 0] = xy[i, 0]
        nxy[i, 1] = xy[i, 1]
    noff = np.empty(p0 + n + 1, dtype=np.int64)
    for i in range(p0 + 1):
        noff[i] = off[i]
    nveh = np.ones(p0 + n, dtype=np.bool_)
    nconv = np.ones(p0 + n, dtype=np.bool_)
    nbox = np.empty((p0 + n, 4))
    for i in range(p0):
        nveh[i] = veh[i]
        nconv[i] = convex[i]
        for j in range(4):
            nbox[i, j] = bbox[i, j]
    for k in range(n):
        c, s = np.cos(yaw[k]), np.sin(yaw[k])
        hl, hw = 0.5 * length[k], 0.5 * width[k]
        base = v0 + 4 * k
        for m in range(4):
            dx = hl if m == 1 or m == 2 else -hl
            dy = hw if m >= 2 else -hw
            nxy[base + m, 0] = x[k] + c * dx - s * dy
            nxy[base + m, 1] = y[k] + s * dx + c * dy
        noff[p0 + k + 1] = base + 4
        nbox[p0 + k, 0] = min(nxy[base, 0], nxy[base + 1, 0], nxy[base + 2, 0], nxy[base + 3, 0])
        nbox[p0 + k, 1] = min(nxy[base, 1], nxy[base + 1, 1], nxy[base + 2, 1], nxy[base + 3, 1])
        nbox[p0 + k, 2] = max(nxy[base, 0], nxy[base + 1, 0], nxy[base + 2, 0], nxy[base + 3, 0])
        nbox[p0 + k, 3] = max(nxy[base, 1], nxy[base + 1, 1], nxy[base + 2, 1], nxy[base + 3, 1])
    return nxy, noff, nveh, nconv, nbox
