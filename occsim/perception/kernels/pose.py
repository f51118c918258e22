"""Visibility of the targets from one sensor pose: culling by block and angular bin, then
the exact per-point tests (definition in ``occsim.perception.kernels``). The per-point tests
are written inline: helpers taking arrays would pay reference counting on every call."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.perception.kernels.culling import angle_bin, box_bins, candidate_bins, pseudo_angle
from occsim.perception.kernels.layout import PLANE_A, PLANE_B, PLANE_C, XMAX, XMIN, YMAX, YMIN
from occsim.perception.kernels.predicates import in_closed_polygon, orient, orient_filtered
from occsim.perception.kernels.prepare import prepare_occluders, prepare_terrain


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def one_pose(sx, sy, eye_z, r, h_min, smp, occ, ter, nbins, visible, occupied, active):
    """One sensor pose at (sx, sy) [m], eye elevation ``eye_z`` [m]: fills the rows
    ``visible``, ``occupied`` (N,) and ``active`` (B,) for the targets ``smp``
    (``SampleArrays``), occluders ``occ`` and terrain ``ter``."""
    pts, blocks, block_size = smp.pts, smp.blocks, smp.block_size
    oxy, ooff, oveh, obox = occ.xy, occ.off, occ.veh, occ.box
    txy, toff, tplane = ter.xy, ter.off, ter.plane
    n = pts.shape[0]
    n_occ = ooff.shape[0] - 1
    n_ter = toff.shape[0] - 1
    r2 = r * r
    r_cull = r * (1.0 + 1e-9) + 1e-9
    zmin = eye_z
    for blk in range(blocks.shape[0]):
        ddx = max(blocks[blk, XMIN] - sx, 0.0, sx - blocks[blk, XMAX])
        ddy = max(blocks[blk, YMIN] - sy, 0.0, sy - blocks[blk, YMAX])
        if ddx * ddx + ddy * ddy <= r_cull * r_cull:
            active[blk] = True
            for i in range(blk * block_size, min(n, (blk + 1) * block_size)):
                zmin = min(zmin, pts[i, 2] + h_min)
    b0 = np.zeros(n_occ + n_ter, dtype=np.int64)
    b1 = np.empty(n_occ + n_ter, dtype=np.int64)
    for k in range(n_occ + n_ter):
        b1[k] = -1  # no extent: culled
    dlim2 = np.zeros(n_occ + n_ter)
    ux, uy, esign, chain, coff, sensor_blocked = prepare_occluders(sx, sy, r_cull, occ, nbins, b0, b1, dlim2)
    m0, g0 = prepare_terrain(sx, sy, eye_z, zmin, r_cull, ter, nbins, b0, b1, dlim2, n_occ)
    boff, cand = candidate_bins(b0, b1, dlim2, nbins)

    for blk in range(blocks.shape[0]):
        if not active[blk]:
            continue
        i_end = min(n, (blk + 1) * block_size)
        q0, q1 = box_bins(sx, sy, blocks[blk, XMIN], blocks[blk, YMIN], blocks[blk, XMAX], blocks[blk, YMAX],
                          nbins)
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
                    mm1 = pts[i, 2] + h_min - (tplane[t, PLANE_A] + tplane[t, PLANE_B] * qx
                                               + tplane[t, PLANE_C] * qy)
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
                if oveh[k] and obox[k, XMIN] <= qx <= obox[k, XMAX] and obox[k, YMIN] <= qy <= obox[k, YMAX]:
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
