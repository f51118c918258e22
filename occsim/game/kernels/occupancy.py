"""Occupancy of the lanes by the ego: the base tables over the route grid (per cell and
heading bin), their sparse-table range query, and the occupancy of each rollout step."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from occsim.game.kernels.context import G_DL, G_DS, G_L0, G_NL, G_NPSI, G_NS, G_PSI_MAX, G_S0, cell_clip, psi_bin
from occsim.game.kernels.geometry import point_rect_dist, rect_in_frame, slab_u_range
from occsim.game.kernels.kinematics import psi_of
from occsim.game.kernels.records import (MI_N_STEPS, MI_STATUS, ST_FEASIBLE, WIN_FIRST, WIN_LAST)

INF = np.inf


@njit(cache=True)
def occupancy_base_kernel(cells, body, segments, joins, run_ends, out):
    """Per (lane, s-cell, l-cell, heading bin): the lane arc-length interval that any ego pose
    in the cell may touch (inflated), whether the ego is certainly in the lane, and the
    smallest arc length it certainly covers.

    ``cells`` = (cx, cy, heading, r_cell, r_trans, psi_centres): the cells' reference poses
    and radii [m, rad]; ``body`` = (half length, half width, presence margin) [m];
    ``segments`` = (lane, x, y, tx, ty, length, s, half width): the lanes' centre-line
    segments; ``joins`` = (lane, x, y, s, half width): their turning vertices; ``run_ends`` =
    (open start, open end) per lane: 1 where the lane is joined there to the lane it continues
    from or into as one physical lane (``RoadNetwork.run_successor``), whose end cap then does
    not end the ego's presence (a centre just past it is still in the same lane, and the
    follower duty with it); ``out`` = (lo, hi, present, cert), written in place.

    Soundness: every footprint of the cell lies within ``r_cell`` of the reference rectangle,
    so a cross-section meeting one also lies within ``r_cell`` of the reference, which
    bounds its arc length by the u-extent of the reference clipped to the slab widened by
    ``r_cell``, plus ``r_cell`` (see occupancy.py for the argument).
    """
    cx, cy, chd, r_cell, r_trans, psi_c = cells
    hl, hw, pres_margin = body
    seg_lane, seg_x, seg_y, seg_tx, seg_ty, seg_len, seg_s, seg_hw = segments
    jv_lane, jv_x, jv_y, jv_s, jv_hw = joins
    open_start, open_end = run_ends
    out_lo, out_hi, out_pres, out_cert = out
    n_s, n_l = cx.shape
    n_psi = psi_c.shape[0]
    rho = math.sqrt(hl * hl + hw * hw)
    u = np.empty(4)
    w = np.empty(4)
    n_seg = seg_lane.shape[0]
    n_k = out_pres.shape[0]
    # per lane, for the cell being filled: the centre's distance to the lane's centreline
    # and whether its disc may reach past one of the lane's flat end caps
    dist = np.empty(n_k)
    lim = np.empty(n_k)
    capped = np.zeros(n_k, dtype=np.bool_)
    for i in range(n_s):
        for j in range(n_l):
            x = cx[i, j]
            y = cy[i, j]
            rmax = 0.0
            for kp in range(n_psi):
                rmax = max(rmax, r_cell[i, j, kp])
            rt = r_trans[i, j]
            dist[:] = INF
            lim[:] = -INF
            capped[:] = False
            for q in range(n_seg):
                k = seg_lane[q]
                mx = seg_x[q] + 0.5 * seg_len[q] * seg_tx[q]
                my = seg_y[q] + 0.5 * seg_len[q] * seg_ty[q]
                reach = 0.5 * seg_len[q] + seg_hw[q] + rho + rmax + 1e-6
                if (x - mx) ** 2 + (y - my) ** 2 > reach * reach:
                    continue
                # centre-based certain presence (independent of the heading bin)
                px = x - seg_x[q]
                py = y - seg_y[q]
                uc = px * seg_tx[q] + py * seg_ty[q]
                wc = -px * seg_ty[q] + py * seg_tx[q]
                if (uc >= rt and uc <= seg_len[q] - rt
                        and abs(wc) <= seg_hw[q] + hw - rt - pres_margin):
                    for kp in range(n_psi):
                        out_pres[k, i, j, kp] = 1
                # the same across the lane's joints: every centre of the cell lies within rt
                # of (x, y), so it is in the lane when (x, y) is within the limit less rt of
                # the centreline (the distance is 1-Lipschitz) and the cell stays clear of
                # the lane's two flat end caps (segments are stored per lane, in order)
                ue = min(max(uc, 0.0), seg_len[q])
                dist[k] = min(dist[k], math.sqrt((uc - ue) ** 2 + wc * wc))
                if (q == 0 or seg_lane[q - 1] != k) and uc < rt and open_start[k] == 0:
                    capped[k] = True
                if (q == n_seg - 1 or seg_lane[q + 1] != k) and uc > seg_len[q] - rt and open_end[k] == 0:
                    capped[k] = True
                lim[k] = seg_hw[q] + hw - rt - pres_margin
                for kp in range(n_psi):
                    r = r_cell[i, j, kp]
                    hd = chd[i] + psi_c[kp]
                    rect_in_frame(x, y, hd, hl, hw, seg_x[q], seg_y[q], seg_tx[q], seg_ty[q], u, w)
                    umin, umax = slab_u_range(u, w, seg_hw[q] + r)
                    if umin <= umax:
                        a = max(umin - r, 0.0)
                        b = min(umax + r, seg_len[q])
                        if a <= b:
                            out_lo[k, i, j, kp] = min(out_lo[k, i, j, kp], seg_s[q] + a)
                            out_hi[k, i, j, kp] = max(out_hi[k, i, j, kp], seg_s[q] + b)
                    ehl = hl - r
                    ehw = hw - r
                    if ehl > 0.0 and ehw > 0.0:
                        rect_in_frame(x, y, hd, ehl, ehw, seg_x[q], seg_y[q], seg_tx[q], seg_ty[q], u, w)
                        umin, umax = slab_u_range(u, w, seg_hw[q])
                        a = max(umin, 0.0)
                        b = min(umax, seg_len[q])
                        if a <= b:
                            out_cert[k, i, j, kp] = min(out_cert[k, i, j, kp], seg_s[q] + a)
            for k in range(n_k):
                if not capped[k] and dist[k] <= lim[k]:
                    for kp in range(n_psi):
                        out_pres[k, i, j, kp] = 1
            # round joins at turning vertices: a disc of the lane half-width at arc length jv_s
            for q in range(jv_lane.shape[0]):
                k = jv_lane[q]
                for kp in range(n_psi):
                    r = r_cell[i, j, kp]
                    d = point_rect_dist(jv_x[q], jv_y[q], x, y, chd[i] + psi_c[kp], hl, hw)
                    if d <= jv_hw[q] + r:
                        out_lo[k, i, j, kp] = min(out_lo[k, i, j, kp], jv_s[q])
                        out_hi[k, i, j, kp] = max(out_hi[k, i, j, kp], jv_s[q])


@njit(cache=True, inline="always")
def step_occupancy(k, cells, LO, HI, PRES, off, i0, nw):
    """Union over the s-cells [ia, ib] x l-cells [ja, jb] x heading bins [pa, pb] of lane k's
    occupancy (sparse-table range query), and whether the ego is in the lane in all of them;
    ``cells`` = (ia, ib, ja, jb, pa, pb). The tables come as arrays, not as the context:
    this runs for every rollout step and lane, where the caller holds them in locals."""
    ia, ib, ja, jb, pa, pb = cells
    # written branch-light with a single exit: numba made early-return variants ~10x slower
    lo = INF
    hi = -INF
    first = i0[k]
    last = i0[k] + nw[k] - 1
    a = max(ia, first)
    b = min(ib, last)
    inside = 1 if (ia >= first) & (ib <= last) & (a <= b) else 0
    n = b - a + 1
    p = 0
    while (2 << p) <= n and p + 1 < LO.shape[0]:
        p += 1
    width = 1 << p
    r1 = off[k] + a - first
    r2 = max(off[k] + b - width + 1 - first, r1)
    nblocks = 0
    if a <= b:
        nblocks = (r2 - r1 + width - 1) // width + 1
    for blk in range(nblocks):
        rr = min(r1 + blk * width, r2)
        for j in range(ja, jb + 1):
            for kp in range(pa, pb + 1):
                x = np.float64(LO[p, rr, j, kp])
                y = np.float64(HI[p, rr, j, kp])
                if x < lo:
                    lo = x
                if y > hi:
                    hi = y
                if PRES[p, rr, j, kp] == 0:
                    inside = 0
    return lo, hi, inside == 1


@njit(cache=True)
def rollout_occupancy_kernel(C, W, n_roll):
    """Per feasible rollout r, needed lane k and step n: the lane interval the ego may touch
    during [t_n, t_n+1] (the last index: the final, stopped pose), whether it is certainly in
    the lane throughout, and the smallest arc length it certainly covers at t_n."""
    for r in range(n_roll):
        occupancy_of_rollout(C, W, r)


@njit(cache=True)
def occupancy_of_rollout(C, W, r):
    """``rollout_occupancy_kernel`` for rollout r alone (PlanSafe asks for it only when a box
    test first needs it)."""
    g = C.grid
    s0g = g[G_S0]
    ds = g[G_DS]
    l0g = g[G_L0]
    dl = g[G_DL]
    pmax = g[G_PSI_MAX]
    n_s = int(g[G_NS])
    n_l = int(g[G_NL])
    n_psi = int(g[G_NPSI])
    WIN = W.WIN
    K = W.need.shape[0]
    for k in range(K):
        WIN[r, k, WIN_FIRST] = 1 << 30
        WIN[r, k, WIN_LAST] = -1
    if W.mi[r, MI_STATUS] != ST_FEASIBLE:
        return
    # read for every step and lane below: held in locals
    LO, HI, PRES, CERT, off, i0, nw = C.LO, C.HI, C.PRES, C.CERT, C.off, C.i0, C.nw
    S, L, VLON, VLAT, need = W.S, W.L, W.VLON, W.VLAT, W.need
    OLO, OHI, OPR, OCE = W.OCC_LO, W.OCC_HI, W.OCC_PRES, W.OCC_CERT
    nst = W.mi[r, MI_N_STEPS]
    for n in range(nst):
        n1 = n + 1 if n + 1 < nst else n
        sa = S[r, n]
        sb = S[r, n1]
        la = L[r, n]
        lb = L[r, n1]
        p0 = psi_of(VLAT[r, n], VLON[r, n])
        p1 = psi_of(VLAT[r, n1], VLON[r, n1])
        ia = cell_clip(min(sa, sb), s0g, ds, n_s)
        ib = cell_clip(max(sa, sb), s0g, ds, n_s)
        ja = cell_clip(min(la, lb) - 0.01, l0g, dl, n_l)
        jb = cell_clip(max(la, lb) + 0.01, l0g, dl, n_l)
        pa = psi_bin(min(p0, p1), pmax, n_psi)
        pb = psi_bin(max(p0, p1), pmax, n_psi)
        ip = cell_clip(sa, s0g, ds, n_s)
        jp = cell_clip(la, l0g, dl, n_l)
        pp = psi_bin(p0, pmax, n_psi)
        for k in range(K):
            if need[k] == 0:
                continue
            if ib < i0[k] or ia >= i0[k] + nw[k]:
                # outside the lane's window of s-cells: untouched, skip the range query
                OLO[r, k, n] = INF
                OHI[r, k, n] = -INF
                OPR[r, k, n] = 0
                OCE[r, k, n] = INF
                continue
            lo, hi, pres = step_occupancy(k, (ia, ib, ja, jb, pa, pb), LO, HI, PRES, off, i0, nw)
            OLO[r, k, n] = lo
            OHI[r, k, n] = hi
            OPR[r, k, n] = 1 if pres else 0
            c = INF
            if nw[k] > 0 and ip >= i0[k] and ip < i0[k] + nw[k]:
                c = CERT[off[k] + ip - i0[k], jp, pp]
            OCE[r, k, n] = c
            if lo <= hi:
                if n < WIN[r, k, WIN_FIRST]:
                    WIN[r, k, WIN_FIRST] = n
                if n > WIN[r, k, WIN_LAST]:
                    WIN[r, k, WIN_LAST] = n


@njit(cache=True)
def mark_needed_lanes(C, W, lanes):
    """W.need[k] = 1 for every lane on a path from one of ``lanes`` (the occupancy of the
    rollouts is computed for these only)."""
    W.need[:] = 0
    for i in range(lanes.shape[0]):
        k0 = lanes[i]
        for pth in range(C.lane_path0[k0], C.lane_path0[k0 + 1]):
            for q in range(C.path_n[pth]):
                W.need[C.path_lane[pth, q]] = 1
