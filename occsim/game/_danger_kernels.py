"""numba kernels of the closed-loop game: occupancy tables, manoeuvre rollouts, danger test.

Small helpers called in inner loops are inlined (``inline="always"``): numba passes every
array argument by value as a struct, which made a call with a dozen arrays cost ~200 ns.

Plain arrays in, plain arrays out (the scenario arrays travel as one StructRef). The slow
references live beside the public wrappers and tests check that both agree:
``occupancy.reference_interval`` (shapely) for the tables, ``manoeuvres.Manoeuvre.states``
(closed form) for the rollouts, ``safe_set.inv_safe_state_reference`` (shapely) for Ω and
``danger.box_danger_reference`` (plain Python) for the danger test. Every kernel compiles
lazily on first call (cache=True).
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit, types
from numba.experimental import structref

INF = np.inf

# Containers handed to the kernels. The scenario context and the workspace are StructRefs:
# a call then unboxes one pointer each instead of type-checking dozens of arrays (a tuple of
# ~40 arrays costs ~30 us per call in dispatch alone), and StructRef signatures can be cached.
CONTEXT_FIELDS = (
    "fp", "grid", "acc", "acc_floor", "rpx", "rpy", "rps",
    "n_band", "band_c", "band_h", "band_own", "road_lo", "road_hi",
    "om_valid", "om_run", "om_slot",
    "lpx", "lpy", "lps", "lvoff", "lane_slot", "lane_vmax",
    "mp_s", "mp_l", "mp_ok", "mp_off",
    "LO", "HI", "PRES", "CERT", "off", "i0", "nw",
    "path_lane", "path_off", "path_n", "path_vcap", "lane_path0")
WORK_FIELDS = (
    "S", "L", "VLON", "VLAT", "mi", "mf", "RF", "RI", "TG", "TGO", "TGH",
    "OS", "OL", "OK", "OX", "OY", "OH", "OC", "OSN",
    "OCC_LO", "OCC_HI", "OCC_PRES", "OCC_CERT", "WIN", "need", "STK", "EP", "last_good")
KernelArrays = namedtuple("KernelArrays", CONTEXT_FIELDS)
WorkArrays = namedtuple("WorkArrays", WORK_FIELDS)
KernelObserved = namedtuple("KernelObserved", ["lane", "s", "v", "length", "width", "x", "y", "yaw", "dt"])


@structref.register
class KernelContextType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


@structref.register
class KernelWorkType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class KernelContext(structref.StructRefProxy):
    """The scenario's arrays as one kernel argument (see CONTEXT_FIELDS)."""


class KernelWork(structref.StructRefProxy):
    """Preallocated kernel workspace as one kernel argument (see WORK_FIELDS)."""


structref.define_proxy(KernelContext, KernelContextType, list(CONTEXT_FIELDS))
structref.define_proxy(KernelWork, KernelWorkType, list(WORK_FIELDS))

# rollout status codes (mirrored by manoeuvres.RolloutStatus)
ST_FEASIBLE = 0
ST_OFF_ROAD = 1
ST_COLLISION = 2
ST_NO_OMEGA = 3
ST_HEADING = 4
ST_DUPLICATE = 5
ST_PENDING = -1   # not rolled out yet (rollout_prepare)


# ---------------------------------------------------------------- geometry helpers

# corner signs of a rectangle (front-left, rear-left, rear-right, front-right)
_SA = np.array([1.0, -1.0, -1.0, 1.0])
_SB = np.array([1.0, 1.0, -1.0, -1.0])


@njit(cache=True)
def _slab_u_range(u, w, h):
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
def _rect_in_frame(cx, cy, hd, hl, hw, ox, oy, tx, ty, u, w):
    """Corners of the rectangle (centre, heading, half sizes) in the frame (origin o, axis t)."""
    ch = math.cos(hd)
    sh = math.sin(hd)
    for k in range(4):
        px = cx + _SA[k] * hl * ch - _SB[k] * hw * sh - ox
        py = cy + _SA[k] * hl * sh + _SB[k] * hw * ch - oy
        u[k] = px * tx + py * ty
        w[k] = -px * ty + py * tx


@njit(cache=True)
def _point_rect_dist(px, py, cx, cy, hd, hl, hw):
    dx = px - cx
    dy = py - cy
    ch = math.cos(hd)
    sh = math.sin(hd)
    a = abs(dx * ch + dy * sh) - hl
    b = abs(-dx * sh + dy * ch) - hw
    a = max(a, 0.0)
    b = max(b, 0.0)
    return math.sqrt(a * a + b * b)


# ---------------------------------------------------------------- occupancy base tables

@njit(cache=True)
def occupancy_base_kernel(cx, cy, chd, r_cell, r_trans, psi_c, hl, hw,
                          seg_lane, seg_x, seg_y, seg_tx, seg_ty, seg_len, seg_s, seg_hw,
                          jv_lane, jv_x, jv_y, jv_s, jv_hw, pres_margin,
                          out_lo, out_hi, out_pres, out_cert):
    """Per (lane, s-cell, l-cell, heading bin): the lane arc-length interval that any ego pose
    in the cell may touch (inflated), whether the ego is certainly in the lane, and the
    smallest arc length it certainly covers.

    Soundness: every footprint of the cell lies within ``r_cell`` of the reference rectangle,
    so a cross-section meeting one also lies within ``r_cell`` of the reference, which
    bounds its arc length by the u-extent of the reference clipped to the slab widened by
    ``r_cell``, plus ``r_cell`` (see occupancy.py for the argument).
    """
    n_s, n_l = cx.shape
    n_psi = psi_c.shape[0]
    rho = math.sqrt(hl * hl + hw * hw)
    u = np.empty(4)
    w = np.empty(4)
    n_seg = seg_lane.shape[0]
    for i in range(n_s):
        for j in range(n_l):
            x = cx[i, j]
            y = cy[i, j]
            rmax = 0.0
            for kp in range(n_psi):
                rmax = max(rmax, r_cell[i, j, kp])
            rt = r_trans[i, j]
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
                for kp in range(n_psi):
                    r = r_cell[i, j, kp]
                    hd = chd[i] + psi_c[kp]
                    _rect_in_frame(x, y, hd, hl, hw, seg_x[q], seg_y[q], seg_tx[q], seg_ty[q], u, w)
                    umin, umax = _slab_u_range(u, w, seg_hw[q] + r)
                    if umin <= umax:
                        a = max(umin - r, 0.0)
                        b = min(umax + r, seg_len[q])
                        if a <= b:
                            out_lo[k, i, j, kp] = min(out_lo[k, i, j, kp], seg_s[q] + a)
                            out_hi[k, i, j, kp] = max(out_hi[k, i, j, kp], seg_s[q] + b)
                    ehl = hl - r
                    ehw = hw - r
                    if ehl > 0.0 and ehw > 0.0:
                        _rect_in_frame(x, y, hd, ehl, ehw, seg_x[q], seg_y[q], seg_tx[q], seg_ty[q], u, w)
                        umin, umax = _slab_u_range(u, w, seg_hw[q])
                        a = max(umin, 0.0)
                        b = min(umax, seg_len[q])
                        if a <= b:
                            out_cert[k, i, j, kp] = min(out_cert[k, i, j, kp], seg_s[q] + a)
            # round joins at turning vertices: a disc of the lane half-width at arc length jv_s
            for q in range(jv_lane.shape[0]):
                k = jv_lane[q]
                for kp in range(n_psi):
                    r = r_cell[i, j, kp]
                    d = _point_rect_dist(jv_x[q], jv_y[q], x, y, chd[i] + psi_c[kp], hl, hw)
                    if d <= jv_hw[q] + r:
                        out_lo[k, i, j, kp] = min(out_lo[k, i, j, kp], jv_s[q])
                        out_hi[k, i, j, kp] = max(out_hi[k, i, j, kp], jv_s[q])


@njit(cache=True, inline="always")
def step_occupancy(k, ia, ib, ja, jb, pa, pb, LO, HI, PRES, off, i0, nw):
    """Union over the s-cells [ia, ib] x l-cells [ja, jb] x heading bins [pa, pb] of lane k's
    occupancy (sparse-table range query), and whether the ego is in the lane in all of them."""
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


# ---------------------------------------------------------------- poses along polylines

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
def _obb_of_two(x0, y0, c0, s0, x1, y1, c1, s1, hl, hw, margin, out):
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


# ---------------------------------------------------------------- kernel context
# Parameter vector layout (GameKernelContext.fp).
P_DT = 0            # rollout step [s]
P_HORIZON = 1       # steps allowed before reaching Omega
P_A_MIN = 2         # ego strongest braking (negative) [m/s^2]
P_A_MAX = 3         # ego strongest acceleration [m/s^2]
P_A_TOT = 4         # friction circle [m/s^2]
P_A_LAT = 5         # lateral acceleration bound of lateral manoeuvres [m/s^2]
P_TAN_PSI = 6       # tan of the largest heading deviation
P_V_CAP = 7         # ego speed cap [m/s]
P_VLAT_EPS = 8      # lateral speed treated as zero [m/s]
P_HL = 9            # ego half length [m]
P_HW = 10           # ego half width [m]
P_D_LEAD = 11       # braking of an observed leader in the Omega test [m/s^2]
P_LEAD_MARGIN = 12  # extra gap to an observed leader [m]
P_LAT_MARGIN = 13   # lateral clearance used to time a merge [m]
P_LON_MARGIN = 14   # longitudinal clearance used to time a merge [m]
P_ROAD_TOL = 15     # tolerance of the road-edge test [m]
P_A_ODD = 16        # pursuer a_max [m/s^2]
P_D_ODD = 17        # pursuer d_max [m/s^2]
P_V_TOL = 18        # pursuer speed tolerance above the limit [m/s]
P_L_MIN = 19        # shortest pursuer [m]
P_SPLIT_P = 20      # position scale of box splitting [m]
P_SPLIT_V = 21      # speed scale of box splitting [m/s]
P_MIN_DP = 22       # smallest box width in position [m]
P_MIN_DV = 23       # smallest box width in speed [m/s]
P_MAX_BOXES = 24    # box budget per PlanSafe call
P_MAX_DEPTH = 25    # refinement depth
P_OPEN_REAR_T = 26  # how long vehicles entering at an open rear are considered [s]
P_FOLLOW_DELAY = 27  # how late a follower may start braking (rule applied at harness ticks) [s]
N_PARAMS = 28

# grid vector layout (GameKernelContext.grid)
G_S0 = 0
G_DS = 1
G_L0 = 2
G_DL = 3
G_PSI_MAX = 4
G_NS = 5
G_NL = 6
G_NPSI = 7


@njit(cache=True, inline="always")
def _cell(x, x0, dx, n):
    """Cell index of x, or -1 outside the grid."""
    c = math.floor((x - x0) / dx)
    if c < 0 or c >= n:
        return -1
    return int(c)


@njit(cache=True, inline="always")
def _cell_clip(x, x0, dx, n):
    c = math.floor((x - x0) / dx)
    return int(min(max(c, 0), n - 1))


@njit(cache=True, inline="always")
def _psi_bin(psi, psi_max, n_psi):
    c = math.floor((psi + psi_max) / (2.0 * psi_max / n_psi))
    return int(min(max(c, 0), n_psi - 1))


@njit(cache=True, inline="always")
def lon_floor(s0, v0, a, vcap, vf, t):
    """Like ``lon_const``, but braking stops at the floor speed vf, which is then held (a
    start below vf is held as it is)."""
    if a < 0.0 and vf > 0.0:
        if v0 <= vf:
            return s0 + v0 * t, v0
        t1 = (v0 - vf) / (-a)
        if t <= t1:
            return s0 + v0 * t + 0.5 * a * t * t, v0 + a * t
        return s0 + v0 * t1 + 0.5 * a * t1 * t1 + vf * (t - t1), vf
    return lon_const(s0, v0, a, vcap, t)


@njit(cache=True, inline="always")
def lon_const(s0, v0, a, vcap, t):
    """Constant acceleration ``a`` with the speed kept in [0, vcap] (a speed above vcap is held)."""
    if a > 0.0:
        if v0 >= vcap:
            return s0 + v0 * t, v0
        t1 = (vcap - v0) / a
        if t <= t1:
            return s0 + v0 * t + 0.5 * a * t * t, v0 + a * t
        return s0 + v0 * t1 + 0.5 * a * t1 * t1 + vcap * (t - t1), vcap
    if a < 0.0:
        t1 = v0 / (-a)
        if t <= t1:
            return s0 + v0 * t + 0.5 * a * t * t, v0 + a * t
        return s0 + v0 * v0 / (-2.0 * a), 0.0
    return s0 + v0 * t, v0


@njit(cache=True, inline="always")
def lat_hermite(l0, v0, lt, delay, T, t):
    """Cubic Hermite lateral move from (l0, v0) at t=delay to (lt, 0) at delay+T."""
    if T <= 0.0:
        return l0, 0.0
    if t <= delay:
        return l0, v0 if delay == 0.0 else 0.0
    u = (t - delay) / T
    if u >= 1.0:
        return lt, 0.0
    u2 = u * u
    u3 = u2 * u
    l = (2 * u3 - 3 * u2 + 1) * l0 + (u3 - 2 * u2 + u) * T * v0 + (-2 * u3 + 3 * u2) * lt
    v = ((6 * u2 - 6 * u) * l0 + (3 * u2 - 4 * u + 1) * T * v0 + (-6 * u2 + 6 * u) * lt) / T
    return l, v


@njit(cache=True)
def safe_follow_gap(ve, vl, de, dl):
    """Smallest bumper gap for which an ego braking at ``de`` behind a leader braking at ``dl``
    (both from now) never touches it [m]."""
    te = ve / de
    tl = vl / dl
    ts = te
    if abs(de - dl) > 1e-12 and (ve - vl) / (de - dl) > 0.0:
        ts = (ve - vl) / (de - dl)
    need = 0.0
    for q in range(3):
        t = te if q == 0 else (tl if q == 1 else ts)
        xe = ve * t - 0.5 * de * t * t if t < te else ve * ve / (2 * de)
        xl = vl * t - 0.5 * dl * t * t if t < tl else vl * vl / (2 * dl)
        need = max(need, xe - xl)
    return need


@njit(cache=True, inline="always")
def _route_coords(k, sig, mp_s, mp_l, mp_ok, mp_off):
    """Route Frenet (s, l) of arc length ``sig`` on lane k from the sampled map (1 m spacing)."""
    a = mp_off[k]
    n = mp_off[k + 1] - a
    q = int(math.floor(sig))
    s = 0.0
    l = 0.0
    ok = False
    if q >= 0 and q < n - 1 and mp_ok[a + q] == 1 and mp_ok[a + q + 1] == 1:
        f = sig - q
        s = mp_s[a + q] * (1 - f) + mp_s[a + q + 1] * f
        l = mp_l[a + q] * (1 - f) + mp_l[a + q + 1] * f
        ok = True
    return s, l, ok


@njit(cache=True, inline="always")
def _omega_core(s, l, v, vl, fp, g, om_valid, om_run, om_slot, lane_slot, olane, olen, ov, OS, OK, n):
    """Ω at (s, l, v, vl) given the observed vehicles' route arc lengths OS[n] (valid where
    OK[n]): in a valid cell, stopping path inside the valid run, safe gap to every leader of
    the slot. Returns the own-lane slot, or -1 when not in Ω."""
    i = _cell(s, g[G_S0], g[G_DS], int(g[G_NS]))
    j = _cell(l, g[G_L0], g[G_DL], int(g[G_NL]))
    slot = -1
    if abs(vl) <= fp[P_VLAT_EPS] and i >= 0 and j >= 0 and om_valid[i, j] == 1:
        if s + v * v / (-2.0 * fp[P_A_MIN]) <= om_run[i, j]:
            slot = om_slot[i, j]
            hl = fp[P_HL]
            for q in range(olane.shape[0]):
                k = olane[q]
                if k < 0 or lane_slot[k] != slot or not OK[n, q]:
                    continue
                so = OS[n, q]
                if so + 0.5 * olen[q] <= s - hl:
                    continue  # behind: a follower
                gap = so - 0.5 * olen[q] - (s + hl)
                if gap < safe_follow_gap(v, ov[q], -fp[P_A_MIN], fp[P_D_LEAD]) + fp[P_LEAD_MARGIN]:
                    slot = -1
                    break
    return slot


@njit(cache=True)
def omega_ok(C, o, s, l, v, vl, t):
    """InvSafeState at Frenet state (s, l, v, vl), ``t`` seconds after the ego's snapshot.
    Returns (in Ω, own-lane slot)."""
    nq = o.lane.shape[0]
    os_t = np.zeros((1, nq))
    ok_t = np.zeros((1, nq), dtype=np.bool_)
    for q in range(nq):
        if o.lane[q] >= 0:
            s_, _, ok = _route_coords(o.lane[q], o.s[q] + o.v[q] * (t + o.dt), C.mp_s, C.mp_l, C.mp_ok, C.mp_off)
            os_t[0, q] = s_
            ok_t[0, q] = ok
    slot = _omega_core(s, l, v, vl, C.fp, C.grid, C.om_valid, C.om_run, C.om_slot, C.lane_slot,
                       o.lane, o.length, o.v, os_t, ok_t, 0)
    return slot >= 0, slot


@njit(cache=True)
def _hermite_unit_inv(f):
    """u in [0, 1] with 3u^2 - 2u^3 = f (the inverse of the smoothstep cubic, closed form)."""
    return 0.5 - math.sin(math.asin(min(max(1.0 - 2.0 * f, -1.0), 1.0)) / 3.0)


@njit(cache=True)
def _lat_duration(fp, s0, v0, a_eff, vf, l0, vlat0, lt, delay):
    """Shortest duration of the lateral move starting at ``delay`` that keeps |a_lat| within
    the bound and the heading deviation within tan(psi_max), or -1."""
    A = fp[P_A_LAT]
    dt = fp[P_DT]
    tanp = fp[P_TAN_PSI]
    vcap = fp[P_V_CAP]
    d = lt - l0
    # the accelerations at both ends of the cubic bound T from below (a quadratic in T each)
    T = 0.2
    for c4 in (4.0, 2.0):
        bv = c4 * abs(vlat0)
        T = max(T, (bv + math.sqrt(bv * bv + 24.0 * A * abs(d))) / (2 * A))
    t_stop = INF
    if a_eff < 0.0 and vf <= 0.0:
        t_stop = v0 / -a_eff
    tmax = fp[P_HORIZON] * dt
    result = -1.0
    while T <= tmax and delay + T <= t_stop + 1e-9:
        ok = True
        n0 = int(math.ceil(delay / dt - 1e-9))
        n1 = int(math.ceil((delay + T) / dt + 1e-9))
        for n in range(n0, n1 + 1):
            t = n * dt
            if n == n1:
                t = delay + T
            _, v = lon_floor(s0, v0, a_eff, vcap, vf, t)
            _, vy = lat_hermite(l0, vlat0, lt, delay, T, t)
            if abs(vy) > tanp * v + 1e-9:
                ok = False
                break
        if ok:
            result = T
            break
        T *= 1.08
    return result


@njit(cache=True)
def _delay_needed(fp, OS, OL, OK, olen, owid, s0, v0, a_eff, vf, l0, lt, T, band_half, tan_psi):
    """Earliest start of a lateral move to ``lt`` that keeps clear, in the Frenet frame, of the
    observed vehicles in the target lane (the rollout's exact collision check follows);
    ``tan_psi`` bounds the heading deviation during the move."""
    dt = fp[P_DT]
    hl = fp[P_HL]
    hw = fp[P_HW]
    sp = math.sqrt(tan_psi ** 2 / (1 + tan_psi ** 2))
    h_lon = hl + hw * sp
    h_lat = hl * sp + hw
    sign = 1.0 if lt > l0 else -1.0
    need = 0.0
    nq = olen.shape[0]
    H = int(fp[P_HORIZON])
    for n in range(H + 1):
        t = n * dt
        se, ve = lon_floor(s0, v0, a_eff, fp[P_V_CAP], vf, t)
        for q in range(nq):
            if not OK[n, q] or abs(OL[n, q] - lt) > band_half:
                continue
            # the exact check sweeps each box over a step: the one behind gains a step's travel
            vb = ve if se < OS[n, q] else (abs(OS[n + 1, q] - OS[n, q]) / dt if n < H and OK[n + 1, q] else 0.0)
            if abs(se - OS[n, q]) >= h_lon + 0.5 * olen[q] + fp[P_LON_MARGIN] + vb * dt + 0.1:
                continue
            if sign < 0:
                req = OL[n, q] + 0.5 * owid[q] + fp[P_LAT_MARGIN] + h_lat
                frac = (l0 - req) / (l0 - lt)
            else:
                req = OL[n, q] - 0.5 * owid[q] - fp[P_LAT_MARGIN] - h_lat
                frac = (req - l0) / (lt - l0)
            if frac >= 1.0:
                continue
            # frac < 0: the start offset itself is too close by the heading-inflated margins,
            # so the move may only start once the vehicle is passed
            need = max(need, t - T * _hermite_unit_inv(max(frac, 0.0)))
    return need


@njit(cache=True, inline="always")
def _psi(vl, v):
    if vl == 0.0:
        return 0.0
    return math.atan2(vl, v)


@njit(cache=True)
def rollout_kernel(C, o, s0, l0, vlon0, vlat0, W):
    """Roll out the manoeuvre family from the ego state into the workspace W.

    W.S/L/VLON/VLAT[m, n] hold the states at n*dt; W.mi[m] = (status, n_steps, omega_step,
    accel index, lateral flag, omega slot); W.mf[m] = (a_eff, l_target, delay, T_lat, v_floor).
    Returns the number of rollouts.
    """
    m = rollout_prepare(C, o, s0, l0, vlon0, vlat0, W)
    for r in range(m):
        rollout_one(C, o, W, r)
    return m


@njit(cache=True)
def rollout_prepare(C, o, s0, l0, vlon0, vlat0, W):
    """What every rollout from this ego state shares, into W: the lateral targets (the centre
    of the lane the ego is in, then every own-direction lane) and the observed vehicles' route
    coordinates at every step. Every rollout is left pending (``rollout_one`` computes it, so
    PlanSafe can roll out only the manoeuvres it tries). Returns the number of rollouts."""
    fp = C.fp
    g = C.grid
    n_band = C.n_band
    band_c = C.band_c
    band_h = C.band_h
    band_own = C.band_own
    mp_s = C.mp_s
    mp_l = C.mp_l
    mp_ok = C.mp_ok
    mp_off = C.mp_off
    olane = o.lane
    os_ = o.s
    ov = o.v
    dt = fp[P_DT]
    N = W.S.shape[1]
    nq = olane.shape[0]
    if W.OS.shape[1] < nq:
        # the pose tables grow to the most observed vehicles seen (reused across calls)
        W.OS = np.zeros((N, nq))
        W.OL = np.zeros((N, nq))
        W.OK = np.zeros((N, nq), dtype=np.bool_)
        W.OX = np.zeros((N, nq))
        W.OY = np.zeros((N, nq))
        W.OH = np.zeros((N, nq))
        W.OC = np.zeros((N, nq))
        W.OSN = np.zeros((N, nq))
    OS = W.OS
    OL = W.OL
    OK = W.OK
    # observed vehicles: route coordinates at every step, once per call (poses on demand)
    for n in range(N):
        tau = n * dt + o.dt
        for q in range(nq):
            k = olane[q]
            if k >= 0:
                sq, lq, okq = _route_coords(k, os_[q] + ov[q] * tau, mp_s, mp_l, mp_ok, mp_off)
                OS[n, q] = sq
                OL[n, q] = lq
                OK[n, q] = okq
            else:
                OS[n, q] = 0.0
                OL[n, q] = 0.0
                OK[n, q] = False
    ic = _cell(s0, g[G_S0], g[G_DS], int(g[G_NS]))
    targets = W.TG
    own_t = W.TGO
    half_t = W.TGH
    for q in range(targets.shape[0]):
        own_t[q] = False
        half_t[q] = 1.0
    nt = 0
    if ic >= 0:
        for b in range(n_band[ic]):
            if nt == 0 and abs(l0 - band_c[ic, b]) <= band_h[ic, b]:
                targets[0] = band_c[ic, b]
                own_t[0] = band_own[ic, b] == 1
                half_t[0] = band_h[ic, b]
                nt = 1
        for b in range(n_band[ic]):
            if band_own[ic, b] == 1:
                dup = False
                for q in range(nt):
                    if abs(targets[q] - band_c[ic, b]) < 1e-6:
                        dup = True
                if not dup and nt < 8:
                    targets[nt] = band_c[ic, b]
                    own_t[nt] = True
                    half_t[nt] = band_h[ic, b]
                    nt += 1
    if nt == 0:
        targets[0] = l0
        nt = 1
    m = nt * C.acc.shape[0]
    W.RF[0] = s0
    W.RF[1] = l0
    W.RF[2] = vlon0
    W.RF[3] = vlat0
    W.RI[0] = ic
    W.RI[1] = 0   # observed poses computed so far (steps)
    for r in range(m):
        W.mi[r, 0] = ST_PENDING
    return m


@njit(cache=True)
def rollout_one(C, o, W, r):
    """Roll out manoeuvre r (lateral target r // n_acc, acceleration r % n_acc) after
    ``rollout_prepare``. A manoeuvre already in Ω at its start is a duplicate of an earlier
    such manoeuvre already rolled out, if any (the same 'brake now in the lane' trajectory)."""
    fp = C.fp
    g = C.grid
    acc = C.acc
    acc_floor = C.acc_floor
    rpx = C.rpx
    rpy = C.rpy
    rps = C.rps
    road_lo = C.road_lo
    road_hi = C.road_hi
    om_valid = C.om_valid
    om_run = C.om_run
    om_slot = C.om_slot
    lpx = C.lpx
    lpy = C.lpy
    lps = C.lps
    lvoff = C.lvoff
    lane_slot = C.lane_slot
    S = W.S
    L = W.L
    VLON = W.VLON
    VLAT = W.VLAT
    MI = W.mi
    MF = W.mf
    OS = W.OS
    OL = W.OL
    OK = W.OK
    OX = W.OX
    OY = W.OY
    OH = W.OH
    OC = W.OC
    OSN = W.OSN
    olane = o.lane
    os_ = o.s
    ov = o.v
    olen = o.length
    owid = o.width
    odt = o.dt
    dt = fp[P_DT]
    H = int(fp[P_HORIZON])
    vcap = fp[P_V_CAP]
    eps = fp[P_VLAT_EPS]
    hl = fp[P_HL]
    hw = fp[P_HW]
    rho = math.sqrt(hl * hl + hw * hw)
    n_s = int(g[G_NS])
    n_l = int(g[G_NL])
    N = S.shape[1]
    nq = olane.shape[0]
    nr = rps.shape[0]
    s0 = W.RF[0]
    l0 = W.RF[1]
    vlon0 = W.RF[2]
    vlat0 = W.RF[3]
    ic = W.RI[0]
    it = r // acc.shape[0]
    ia = r % acc.shape[0]
    lt = W.TG[it]
    own = W.TGO[it]
    half = W.TGH[it]
    lim = math.sqrt(max(fp[P_A_TOT] ** 2 - fp[P_A_LAT] ** 2, 0.0))
    lateral = abs(lt - l0) > 1e-3 or abs(vlat0) > eps
    a_eff = acc[ia]
    if lateral:
        a_eff = min(max(a_eff, -lim), lim)
    a_eff = min(max(a_eff, fp[P_A_MIN]), fp[P_A_MAX])
    MI[r, 0] = ST_FEASIBLE
    MI[r, 1] = 0
    MI[r, 2] = -1
    MI[r, 3] = ia
    MI[r, 4] = 1 if lateral else 0
    MI[r, 5] = -1
    # a floor (merge braking) only applies while moving sideways
    vf = acc_floor[ia] if lateral else 0.0
    MF[r, 0] = a_eff
    MF[r, 1] = lt
    MF[r, 2] = 0.0
    MF[r, 3] = 0.0
    MF[r, 4] = vf
    if ic < 0:
        MI[r, 0] = ST_OFF_ROAD
        return
    if not own:
        MI[r, 0] = ST_NO_OMEGA  # a lane of the wrong direction never holds Omega
        return
    delay = 0.0
    T = 0.0
    # a lateral speed below eps is taken as zero so that the move may wait
    v_lat_start = vlat0 if abs(vlat0) > eps else 0.0
    if lateral:
        for _ in range(6):
            T = _lat_duration(fp, s0, vlon0, a_eff, vf, l0, v_lat_start, lt, delay)
            if T < 0.0 or abs(vlat0) > eps:
                break
            # heading bound of this move: peak lateral speed 1.5|d|/T over the slowest speed
            _, va = lon_floor(s0, vlon0, a_eff, vcap, vf, delay)
            _, vb = lon_floor(s0, vlon0, a_eff, vcap, vf, delay + T)
            tpk = min(fp[P_TAN_PSI], 1.5 * abs(lt - l0) / T / max(min(va, vb), 1e-3))
            dn = _delay_needed(fp, OS, OL, OK, olen, owid, s0, vlon0, a_eff, vf, l0, lt, T, half, tpk)
            dn = math.ceil(dn / dt - 1e-9) * dt
            if dn <= delay + 1e-9:
                break
            delay = dn
        if T < 0.0:
            MI[r, 0] = ST_HEADING
            return
        MF[r, 2] = delay
        MF[r, 3] = T
    # the manoeuvre until Omega
    n_om = -1
    status = ST_FEASIBLE
    slot = -1
    for n in range(H + 1):
        t = n * dt
        s, v = lon_floor(s0, vlon0, a_eff, vcap, vf, t)
        if lateral:
            l, vl = lat_hermite(l0, v_lat_start, lt, delay, T, t)
        else:
            l = l0
            vl = 0.0
        S[r, n] = s
        L[r, n] = l
        VLON[r, n] = v
        VLAT[r, n] = vl
        if abs(vl) > fp[P_TAN_PSI] * v + 1e-9:
            status = ST_HEADING
            MI[r, 1] = n + 1
            break
        i = _cell(s, g[G_S0], g[G_DS], n_s)
        j = _cell(l, g[G_L0], g[G_DL], n_l)
        psi = _psi(vl, v)
        hlat = hl * abs(math.sin(psi)) + hw * math.cos(psi)
        if (i < 0 or j < 0 or l - hlat < road_lo[i] - fp[P_ROAD_TOL]
                or l + hlat > road_hi[i] + fp[P_ROAD_TOL]):
            status = ST_OFF_ROAD
            MI[r, 1] = n + 1
            break
        if abs(vl) <= eps:
            sl = _omega_core(s, l, v, vl, fp, g, om_valid, om_run, om_slot, lane_slot,
                             olane, olen, ov, OS, OK, n)
            if sl >= 0:
                n_om = n
                slot = sl
                break
    if status != ST_FEASIBLE:
        MI[r, 0] = status
        return
    if n_om < 0:
        MI[r, 0] = ST_NO_OMEGA
        MI[r, 1] = H + 1
        return
    if n_om == 0:
        dup = False
        for q in range(r):
            if MI[q, 0] == ST_FEASIBLE and MI[q, 2] == 0:
                dup = True
        if dup:
            # already in Omega: every profile is 'brake now in the lane'
            for q in range(r):
                if MI[q, 0] == ST_FEASIBLE and MI[q, 2] == 0:
                    MI[r, 1] = MI[q, 1]
                    for n in range(MI[q, 1]):
                        S[r, n] = S[q, n]
                        L[r, n] = L[q, n]
                        VLON[r, n] = VLON[q, n]
                        VLAT[r, n] = VLAT[q, n]
                    break
            MI[r, 0] = ST_DUPLICATE
            MI[r, 2] = 0
            MI[r, 5] = slot
            return
    # the Omega policy: brake to a stop in the lane
    s_om = S[r, n_om]
    v_om = VLON[r, n_om]
    n = n_om
    while VLON[r, n] > 0.0 and n + 1 < N:
        s, v = lon_const(s_om, v_om, fp[P_A_MIN], vcap, (n + 1 - n_om) * dt)
        n += 1
        S[r, n] = s
        L[r, n] = L[r, n_om]
        VLON[r, n] = v
        VLAT[r, n] = 0.0
    n_steps = n + 1
    MI[r, 1] = n_steps
    MI[r, 2] = n_om
    MI[r, 5] = slot
    # collision with the observed vehicles' constant-speed predictions
    if nq == 0:
        return
    EX = np.empty(N)
    EY = np.empty(N)
    EH = np.empty(N)
    EC = np.empty(N)
    ESN = np.empty(N)
    box_a = np.empty(6)
    box_b = np.empty(6)
    n_pose = W.RI[1]
    while n_pose < n_steps:
        tau = n_pose * dt + odt
        for q in range(nq):
            k = olane[q]
            if k >= 0:
                x, y, h = poly_pose(os_[q] + ov[q] * tau, 0.0, lpx, lpy, lps, lvoff[k], lvoff[k + 1])
            else:
                x = o.x[q] + ov[q] * tau * math.cos(o.yaw[q])
                y = o.y[q] + ov[q] * tau * math.sin(o.yaw[q])
                h = o.yaw[q]
            OX[n_pose, q] = x
            OY[n_pose, q] = y
            OH[n_pose, q] = h
            OC[n_pose, q] = math.cos(h)
            OSN[n_pose, q] = math.sin(h)
        n_pose += 1
    W.RI[1] = n_pose
    for n in range(n_steps):
        x, y, h = poly_pose(S[r, n], L[r, n], rpx, rpy, rps, 0, nr)
        EX[n] = x
        EY[n] = y
        hd = h + _psi(VLAT[r, n], VLON[r, n])
        EH[n] = hd
        EC[n] = math.cos(hd)
        ESN[n] = math.sin(hd)
    hit = False
    for q in range(nq):
        follower = (olane[q] >= 0 and lane_slot[olane[q]] == slot and OK[n_om, q]
                    and OS[n_om, q] < s_om)
        rq = math.sqrt(0.25 * olen[q] ** 2 + 0.25 * owid[q] ** 2)
        for n in range(max(n_steps - 1, 1)):
            if follower and n >= n_om:
                break
            n1 = min(n + 1, n_steps - 1)
            de = math.hypot(EX[n1] - EX[n], EY[n1] - EY[n])
            do = math.hypot(OX[n1, q] - OX[n, q], OY[n1, q] - OY[n, q])
            dc = math.hypot(EX[n] - OX[n, q], EY[n] - OY[n, q])
            if dc > rho + rq + de + do + 0.2:
                continue
            dh = abs(EH[n1] - EH[n])
            _obb_of_two(EX[n], EY[n], EC[n], ESN[n], EX[n1], EY[n1], EC[n1], ESN[n1], hl, hw,
                        0.05 + rho * (1 - math.cos(0.5 * dh)) + 0.125 * de * dh, box_a)
            dh = abs(OH[n1, q] - OH[n, q])
            _obb_of_two(OX[n, q], OY[n, q], OC[n, q], OSN[n, q], OX[n1, q], OY[n1, q], OC[n1, q],
                        OSN[n1, q], 0.5 * olen[q], 0.5 * owid[q],
                        0.05 + rq * (1 - math.cos(0.5 * dh)) + 0.125 * do * dh, box_b)
            if obb_overlap(box_a, box_b):
                hit = True
                break
        if hit:
            break
    if hit:
        MI[r, 0] = ST_COLLISION


@njit(cache=True, inline="always")
def rollout_status(C, o, W, r):
    """Status of manoeuvre r after ``rollout_prepare``, rolling it out first if pending."""
    if W.mi[r, 0] == ST_PENDING:
        rollout_one(C, o, W, r)
    return W.mi[r, 0]


# ---------------------------------------------------------------- occupancy of the rollouts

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
    LO = C.LO
    HI = C.HI
    PRES = C.PRES
    CERT = C.CERT
    off = C.off
    i0 = C.i0
    nw = C.nw
    S = W.S
    L = W.L
    VLON = W.VLON
    VLAT = W.VLAT
    mi = W.mi
    need = W.need
    OLO = W.OCC_LO
    OHI = W.OCC_HI
    OPR = W.OCC_PRES
    OCE = W.OCC_CERT
    WIN = W.WIN
    s0g = g[G_S0]
    ds = g[G_DS]
    l0g = g[G_L0]
    dl = g[G_DL]
    pmax = g[G_PSI_MAX]
    n_s = int(g[G_NS])
    n_l = int(g[G_NL])
    n_psi = int(g[G_NPSI])
    K = need.shape[0]
    for k in range(K):
        WIN[r, k, 0] = 1 << 30
        WIN[r, k, 1] = -1
    if mi[r, 0] != ST_FEASIBLE:
        return
    nst = mi[r, 1]
    for n in range(nst):
        n1 = n + 1 if n + 1 < nst else n
        sa = S[r, n]
        sb = S[r, n1]
        la = L[r, n]
        lb = L[r, n1]
        p0 = _psi(VLAT[r, n], VLON[r, n])
        p1 = _psi(VLAT[r, n1], VLON[r, n1])
        ia = _cell_clip(min(sa, sb), s0g, ds, n_s)
        ib = _cell_clip(max(sa, sb), s0g, ds, n_s)
        ja = _cell_clip(min(la, lb) - 0.01, l0g, dl, n_l)
        jb = _cell_clip(max(la, lb) + 0.01, l0g, dl, n_l)
        pa = _psi_bin(min(p0, p1), pmax, n_psi)
        pb = _psi_bin(max(p0, p1), pmax, n_psi)
        ip = _cell_clip(sa, s0g, ds, n_s)
        jp = _cell_clip(la, l0g, dl, n_l)
        pp = _psi_bin(p0, pmax, n_psi)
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
            lo, hi, pres = step_occupancy(k, ia, ib, ja, jb, pa, pb, LO, HI, PRES, off, i0, nw)
            OLO[r, k, n] = lo
            OHI[r, k, n] = hi
            OPR[r, k, n] = 1 if pres else 0
            c = INF
            if nw[k] > 0 and ip >= i0[k] and ip < i0[k] + nw[k]:
                c = CERT[off[k] + ip - i0[k], jp, pp]
            OCE[r, k, n] = c
            if lo <= hi:
                if n < WIN[r, k, 0]:
                    WIN[r, k, 0] = n
                if n > WIN[r, k, 1]:
                    WIN[r, k, 1] = n


# ---------------------------------------------------------------- reach of a pursuer

@njit(cache=True, inline="always")
def dmin_(v, t, d):
    """Displacement after t under full braking from speed v [m]."""
    if t < v / d:
        return v * t - 0.5 * d * t * t
    return v * v / (2.0 * d)


@njit(cache=True, inline="always")
def dmax_(v, t, a, V):
    """Displacement after t under full acceleration from v up to the cap V [m]."""
    if v >= V:
        return v * t
    t1 = (V - v) / a
    if t <= t1:
        return v * t + 0.5 * a * t * t
    return v * t1 + 0.5 * a * t1 * t1 + V * (t - t1)


@njit(cache=True)
def time_to_cover(dist, v, a, V):
    """Earliest time full acceleration from v (capped at V) covers dist [s]."""
    if dist <= 0.0:
        return 0.0
    vv = min(v, V)
    t1 = (V - vv) / a
    d1 = vv * t1 + 0.5 * a * t1 * t1
    if dist <= d1:
        return (-vv + math.sqrt(vv * vv + 2.0 * a * dist)) / a
    return t1 + (dist - d1) / V


@njit(cache=True, inline="always")
def follow_reach(u, tau, a, d, V, delay):
    """Displacement after tau of a follower at speed u that may go on accelerating for
    ``delay`` before it brakes at d (tau = inf: its stopping distance) [m]."""
    if tau <= delay:
        return dmax_(u, tau, a, V)
    x1 = dmax_(u, delay, a, V)
    u1 = min(V, u + a * delay)
    if tau == INF:
        return x1 + u1 * u1 / (2.0 * d)
    return x1 + dmin_(u1, tau - delay, d)


@njit(cache=True, inline="always")
def shield_front(sx, sv, scap, t, d, plen):
    """Lowest front [m] at t of a pursuer whose rear starts ahead of an observed vehicle's
    front (sx at t = 0, speed sv) in the same lane: the vehicle cannot drive through it and
    brakes at most d (it may brake for the pursuer: its constant-speed prediction is not
    relied on here), and once the vehicle is at the lane's end (scap) the pursuer is past it
    for good (it never reverses). -inf without a shield (sx = -inf)."""
    if sx == -INF:
        return -INF
    return min(sx + dmin_(sv, t, d), scap) + plen


@njit(cache=True, inline="always")
def shield_of(o, lps, lvoff, k0, p_lo):
    """(sx, sv, scap) of the foremost observed vehicle on lane k0 whose centre is behind p_lo
    at the observation's time: every pursuer with rear >= p_lo is ahead of its front (one
    overlapping its body cannot exist). sx = -inf when there is none."""
    sx = -INF
    sv = 0.0
    for q in range(o.lane.shape[0]):
        if o.lane[q] != k0:
            continue
        c = o.s[q] + o.v[q] * o.dt
        if c > p_lo + 1e-9:
            continue
        f = c + 0.5 * o.length[q]
        if f > sx:
            sx = f
            sv = o.v[q]
    return sx, sv, lps[lvoff[k0 + 1] - 1]


@njit(cache=True)
def box_danger_path(dt, a, d, delay, path_lane, path_off, path_n, path_vcap, lane_slot,
                    mi, WIN, OLO, OHI, OPR, OCE, EP, r, pth, p_lo, p_hi, v_lo, v_hi, plen, sx, sv, scap):
    """Can some pursuer with rear in [p_lo, p_hi] on the path's first lane, speed in
    [v_lo, v_hi], body length plen, driving along path ``pth``, touch rollout r?
    (sx, sv, scap): the shield of an observed vehicle behind the box (``shield_front``).

    Interval arithmetic per step: the fronts lie in [x_lo, X_up]; a lane interval [A, B - plen]
    of the ego is touched when the two overlap. On an own-direction lane where the ego is
    certainly present with every pursuer of the box behind it, the follower rule applies:
    contact there needs the front of the fastest, foremost follower braking from the start of
    the episode (or of a later entrant braking from the lane start) to reach the ego's rear.
    """
    npl = path_n[pth]
    nst = mi[r, 1]
    nf = nst - 1
    nfirst = 1 << 30
    nlast = -1
    for q in range(npl):
        j = path_lane[pth, q]
        if WIN[r, j, 0] < nfirst:
            nfirst = WIN[r, j, 0]
        if WIN[r, j, 1] > nlast:
            nlast = WIN[r, j, 1]
    if nlast < 0:
        return False
    V = max(path_vcap[pth], v_hi)
    # with a shield the pursuer's front is held ahead of the vehicle's: bounds that state is
    # pushed along at the vehicle's speed (an over-approximation that keeps the test monotone
    # in the box, also for states the vehicle would otherwise overlap)
    shielded = sx > -INF
    if shielded:
        V = max(V, sv)
    x0lo = p_lo + plen
    x0hi = p_hi + plen
    for q in range(npl):
        EP[0, q] = 0.0
    for n in range(nfirst, min(nlast, nf - 1) + 1):
        t0 = n * dt
        t1 = t0 + dt
        xlo0 = max(x0lo + dmin_(v_lo, t0, d), shield_front(sx, sv, scap, t0, d, plen))
        xhi0 = max(x0hi + dmax_(v_hi, t0, a, V), shield_front(sx, sv, scap, t0, d, plen))
        xhi1 = max(x0hi + dmax_(v_hi, t1, a, V), shield_front(sx, sv, scap, t1, d, plen))
        uhi0 = min(V, v_hi + a * t0)
        if shielded:
            uhi0 = max(uhi0, sv)
        Xup0 = xhi0
        for q in range(npl):
            if EP[0, q] > 0.0:
                Xup0 = min(Xup0, OCE[r, path_lane[pth, q], n] + path_off[pth, q])
        for q in range(npl):
            j = path_lane[pth, q]
            if lane_slot[j] < 0:
                continue
            off = path_off[pth, q]
            if OPR[r, j, n] == 1:
                if EP[0, q] == 0.0:
                    lo = OLO[r, j, n]
                    if lo <= OHI[r, j, n] and Xup0 < lo + off:
                        EP[0, q] = 1.0
                        EP[1, q] = t0
                        EP[2, q] = Xup0
                        EP[3, q] = uhi0
                        EP[4, q] = 1.0 if xlo0 < off else 0.0
                        EP[5, q] = min(V, math.sqrt(v_hi * v_hi + 2 * a * max(0.0, off - x0lo)))
                        # entrants cannot enter before the box's foremost state gets there
                        EP[6, q] = max(t0, time_to_cover(off - x0hi, v_hi, a, V))
                        if shielded:
                            EP[5, q] = max(EP[5, q], sv)
                            if sv > 0.0:
                                EP[6, q] = min(EP[6, q], max(t0, (off - plen - sx) / sv))
            else:
                EP[0, q] = 0.0
        Xup1 = xhi1
        for q in range(npl):
            if EP[0, q] > 0.0:
                Xup1 = min(Xup1, OCE[r, path_lane[pth, q], n + 1] + path_off[pth, q])
        for q in range(npl):
            j = path_lane[pth, q]
            lo = OLO[r, j, n]
            hi = OHI[r, j, n]
            if lo > hi:
                continue
            off = path_off[pth, q]
            A = lo + off
            B = hi + off + plen
            if EP[0, q] > 0.0:
                F = EP[2, q] + follow_reach(EP[3, q], t1 - EP[1, q], a, d, V, delay)
                if EP[4, q] > 0.0 and t1 > EP[6, q]:
                    F = max(F, off + follow_reach(EP[5, q], t1 - EP[6, q], a, d, V, delay))
                if F >= A:
                    return True
            elif xlo0 <= B and Xup1 >= A:
                return True
    if nlast < nf:
        return False
    # the final, stopped pose is held for ever: a pursuer not yet past it can still drive in
    tf = nf * dt
    xlo_f = max(x0lo + dmin_(v_lo, tf, d), shield_front(sx, sv, scap, tf, d, plen))
    Xupf = max(x0hi + dmax_(v_hi, tf, a, V), shield_front(sx, sv, scap, tf, d, plen))
    uf = min(V, v_hi + a * tf)
    if shielded:
        uf = max(uf, sv)
    # a pursuer held behind the ego by the follower rule never gets past the ego's body, even
    # given for ever: that bounds its reach into the lanes beyond (e.g. a junction's lanes
    # that the stopped ego's footprint brushes)
    Xcap = INF
    for q in range(npl):
        if EP[0, q] > 0.0:
            Xcap = min(Xcap, OCE[r, path_lane[pth, q], nf] + path_off[pth, q])
    Xupf = min(Xupf, Xcap)
    for q in range(npl):
        j = path_lane[pth, q]
        lo = OLO[r, j, nf]
        hi = OHI[r, j, nf]
        if lo > hi:
            continue
        off = path_off[pth, q]
        A = lo + off
        B = hi + off + plen
        if lane_slot[j] >= 0 and OPR[r, j, nf] == 1:
            if EP[0, q] > 0.0:
                F = EP[2, q] + follow_reach(EP[3, q], INF, a, d, V, delay)
                if EP[4, q] > 0.0:
                    F = max(F, off + follow_reach(EP[5, q], INF, a, d, V, delay))
                if F >= A:
                    return True
                continue
            if Xupf < A:
                F = Xupf + follow_reach(uf, INF, a, d, V, delay)
                if xlo_f < off:
                    u2 = min(V, math.sqrt(v_hi * v_hi + 2 * a * max(0.0, off - x0lo)))
                    if shielded:
                        u2 = max(u2, sv)
                    F = max(F, off + follow_reach(u2, INF, a, d, V, delay))
                if F >= A:
                    return True
                continue
        if xlo_f <= B and Xcap >= A:
            return True
    return False


@njit(cache=True)
def box_danger(dt, a, d, delay, path_lane, path_off, path_n, path_vcap, lane_path0, lane_slot,
               mi, WIN, OLO, OHI, OPR, OCE, EP, r, k0, p_lo, p_hi, v_lo, v_hi, plen, sx, sv, scap):
    """Some pursuer of the box on lane k0 can touch rollout r along some path."""
    for pth in range(lane_path0[k0], lane_path0[k0 + 1]):
        if box_danger_path(dt, a, d, delay, path_lane, path_off, path_n, path_vcap, lane_slot,
                           mi, WIN, OLO, OHI, OPR, OCE, EP, r, pth, p_lo, p_hi, v_lo, v_hi, plen, sx, sv, scap):
            return True
    return False


@njit(cache=True)
def mark_needed_lanes(C, W, lanes):
    need = W.need
    lane_path0 = C.lane_path0
    path_n = C.path_n
    path_lane = C.path_lane
    need[:] = 0
    for i in range(lanes.shape[0]):
        k0 = lanes[i]
        for pth in range(lane_path0[k0], lane_path0[k0 + 1]):
            for q in range(path_n[pth]):
                need[path_lane[pth, q]] = 1


@njit(cache=True)
def shadow_covered(C, o, W, fp, path_lane, path_off, path_n, path_vcap, lane_path0, lane_slot,
                   mi, WIN, OLO, OHI, OPR, OCE, EP, stk, last_good, occ_done,
                   n_roll, k0, p_lo, p_hi, v_lo, v_hi, plen, budget, sx, sv, scap, corners):
    """Is every pursuer state of the box escaped by some feasible rollout? Boxes no single
    rollout escapes are bisected (position or speed) down to a depth and size limit.
    Returns (covered, remaining box budget). A manoeuvre is rolled out (if pending) and its
    occupancy computed (``occ_done[r]``) the first time a box is tested against it: most boxes
    are escaped by the rollout that escaped the last one, so most manoeuvres are never needed.
    ``corners``: answer False at once when a corner state of the whole box is escaped by no
    rollout (the bisection could only end in False then)."""
    dt = fp[P_DT]
    a = fp[P_A_ODD]
    d = fp[P_D_ODD]
    delay = fp[P_FOLLOW_DELAY]
    stk[0, 0] = p_lo
    stk[0, 1] = p_hi
    stk[0, 2] = v_lo
    stk[0, 3] = v_hi
    stk[0, 4] = 0.0
    top = 1
    while top > 0:
        top -= 1
        b0 = stk[top, 0]
        b1 = stk[top, 1]
        c0 = stk[top, 2]
        c1 = stk[top, 3]
        depth = stk[top, 4]
        budget -= 1
        if budget < 0:
            return False, budget
        covered = False
        last = last_good[0]
        if last >= 0 and last < n_roll and rollout_status(C, o, W, last) == ST_FEASIBLE:
            if occ_done[last] == 0:
                occupancy_of_rollout(C, W, last)
                occ_done[last] = 1
            if not box_danger(dt, a, d, delay, path_lane, path_off, path_n, path_vcap, lane_path0, lane_slot,
                              mi, WIN, OLO, OHI, OPR, OCE, EP, last, k0, b0, b1, c0, c1, plen, sx, sv, scap):
                covered = True
        if not covered:
            for r in range(n_roll):
                if r == last or rollout_status(C, o, W, r) != ST_FEASIBLE:
                    continue
                if occ_done[r] == 0:
                    occupancy_of_rollout(C, W, r)
                    occ_done[r] = 1
                if not box_danger(dt, a, d, delay, path_lane, path_off, path_n, path_vcap, lane_path0, lane_slot,
                                  mi, WIN, OLO, OHI, OPR, OCE, EP, r, k0, b0, b1, c0, c1, plen, sx, sv, scap):
                    covered = True
                    last_good[0] = r
                    break
        if covered:
            continue
        if corners and depth == 0:
            # before bisecting the whole box: if one of its corner states is escaped by no
            # rollout, neither is any part of the box holding it (a box is dangerous when any
            # state inside is), so the bisection could only end in False; answer it now
            for q in range(4):
                pc = b0 if q < 2 else b1
                vc = c0 if q % 2 == 0 else c1
                escaped = False
                for r in range(n_roll):
                    if mi[r, 0] == ST_FEASIBLE and not box_danger(
                            dt, a, d, delay, path_lane, path_off, path_n, path_vcap, lane_path0, lane_slot,
                            mi, WIN, OLO, OHI, OPR, OCE, EP, r, k0, pc, pc, vc, vc, plen, sx, sv, scap):
                        escaped = True
                        break
                if not escaped:
                    return False, budget
        dp = b1 - b0
        dv = c1 - c0
        if depth >= fp[P_MAX_DEPTH] or (dp <= fp[P_MIN_DP] and dv <= fp[P_MIN_DV]):
            return False, budget
        if top + 2 > stk.shape[0]:
            return False, budget
        split_p = dv <= fp[P_MIN_DV] or (dp > fp[P_MIN_DP] and dp / fp[P_SPLIT_P] >= dv / fp[P_SPLIT_V])
        if split_p:
            m = 0.5 * (b0 + b1)
            stk[top, 0] = b0
            stk[top, 1] = m
            stk[top, 2] = c0
            stk[top, 3] = c1
            stk[top + 1, 0] = m
            stk[top + 1, 1] = b1
            stk[top + 1, 2] = c0
            stk[top + 1, 3] = c1
        else:
            m = 0.5 * (c0 + c1)
            stk[top, 0] = b0
            stk[top, 1] = b1
            stk[top, 2] = c0
            stk[top, 3] = m
            stk[top + 1, 0] = b0
            stk[top + 1, 1] = b1
            stk[top + 1, 2] = m
            stk[top + 1, 3] = c1
        stk[top, 4] = depth + 1
        stk[top + 1, 4] = depth + 1
        top += 2
    return True, budget


@njit(cache=True)
def shadow_boxes(fp, lane_vmax, k, lo, hi, v_hi, open_rear, out):
    """The pursuer boxes (rear lo, rear hi, v lo, v hi) of one shadow into out; their count.
    A shadow shorter than l_min holds none; an open rear adds the vehicles that may still
    enter: fronts up to the open-rear window behind the lane start at any legal speed."""
    plen = fp[P_L_MIN]
    vmax = lane_vmax[k]
    n = 0
    if hi - lo >= plen:
        out[n, 0] = lo
        out[n, 1] = hi - plen
        out[n, 2] = 0.0
        out[n, 3] = min(v_hi, vmax)
        n += 1
    if open_rear:
        out[n, 0] = lo - plen - vmax * fp[P_OPEN_REAR_T]
        out[n, 1] = lo - plen
        out[n, 2] = 0.0
        out[n, 3] = vmax
        n += 1
    return n


@njit(cache=True)
def plan_safe_kernel(C, o, sh_lane, sh_lo, sh_hi, sh_vhi, sh_open, s, l, vlon, vlat, W, reference):
    """Theorem 1 at one ego state: some feasible manoeuvre escapes every pursuer state of
    every shadow (each state answered on its own). False when no manoeuvre is feasible.
    ``reference``: the plain algorithm, which the default must answer exactly like (agreement
    test): every manoeuvre rolled out and its occupancy computed up front, and every box
    bisected until escaped or at the size limit. The default rolls out a manoeuvre and
    computes its occupancy only when a test first needs it (whether a box is escaped by some
    rollout does not depend on the order they are tried in, and a manoeuvre the full family
    marks a duplicate has the trajectory of the one it duplicates), and answers False as
    soon as a box's corner state is escaped by no rollout (``shadow_covered``)."""
    if reference:
        n_roll = rollout_kernel(C, o, s, l, vlon, vlat, W)
    else:
        n_roll = rollout_prepare(C, o, s, l, vlon, vlat, W)
    mi = W.mi
    # is any manoeuvre feasible? The one that escaped the last box tested first: it is the
    # first a box will be tested against, so on demand it often is the only one rolled out
    feasible = False
    last = W.last_good[0]
    if last >= 0 and last < n_roll:
        feasible = rollout_status(C, o, W, last) == ST_FEASIBLE
    r = 0
    while not feasible and r < n_roll:
        feasible = rollout_status(C, o, W, r) == ST_FEASIBLE
        r += 1
    if not feasible:
        return False
    if sh_lane.shape[0] == 0:
        return True
    mark_needed_lanes(C, W, sh_lane)
    occ_done = np.zeros(n_roll, dtype=np.uint8)
    if reference:
        rollout_occupancy_kernel(C, W, n_roll)
        occ_done[:] = 1
    fp = C.fp
    path_lane = C.path_lane
    path_off = C.path_off
    path_n = C.path_n
    path_vcap = C.path_vcap
    lane_path0 = C.lane_path0
    lane_slot = C.lane_slot
    lane_vmax = C.lane_vmax
    WIN = W.WIN
    OLO = W.OCC_LO
    OHI = W.OCC_HI
    OPR = W.OCC_PRES
    OCE = W.OCC_CERT
    EP = W.EP
    stk = W.STK
    last_good = W.last_good
    budget = int(fp[P_MAX_BOXES])
    boxes = np.empty((2, 4))
    for i in range(sh_lane.shape[0]):
        nb = shadow_boxes(fp, lane_vmax, sh_lane[i], sh_lo[i], sh_hi[i], sh_vhi[i], sh_open[i], boxes)
        for b in range(nb):
            sx, sv, scap = shield_of(o, C.lps, C.lvoff, sh_lane[i], boxes[b, 0])
            ok, budget = shadow_covered(C, o, W, fp, path_lane, path_off, path_n, path_vcap, lane_path0, lane_slot,
                                        mi, WIN, OLO, OHI, OPR, OCE, EP, stk, last_good, occ_done, n_roll,
                                        sh_lane[i], boxes[b, 0], boxes[b, 1], boxes[b, 2], boxes[b, 3],
                                        fp[P_L_MIN], budget, sx, sv, scap, not reference)
            if not ok:
                return False
    return True


@njit(cache=True)
def closed_loop_kernel(C, o, sh_lane, sh_lo, sh_hi, sh_vhi, sh_open, s, l, vlon, vlat,
                       pk, p_rear, p_len, p_v, W, escapes, covers):
    """Per rollout: does it escape the detected pursuer (pk < 0: none), and how many of the
    shadows' pursuer boxes does it escape on its own. Returns the number of rollouts."""
    n_roll = rollout_kernel(C, o, s, l, vlon, vlat, W)
    n_sh = sh_lane.shape[0]
    lanes = np.empty(n_sh + 1, dtype=np.int64)
    for i in range(n_sh):
        lanes[i] = sh_lane[i]
    lanes[n_sh] = pk if pk >= 0 else (sh_lane[0] if n_sh > 0 else 0)
    mark_needed_lanes(C, W, lanes)
    rollout_occupancy_kernel(C, W, n_roll)
    fp = C.fp
    dt = fp[P_DT]
    a = fp[P_A_ODD]
    d = fp[P_D_ODD]
    delay = fp[P_FOLLOW_DELAY]
    path_lane = C.path_lane
    path_off = C.path_off
    path_n = C.path_n
    path_vcap = C.path_vcap
    lane_path0 = C.lane_path0
    lane_slot = C.lane_slot
    lane_vmax = C.lane_vmax
    mi = W.mi
    WIN = W.WIN
    OLO = W.OCC_LO
    OHI = W.OCC_HI
    OPR = W.OCC_PRES
    OCE = W.OCC_CERT
    EP = W.EP
    boxes = np.empty((2, 4))
    for r in range(n_roll):
        escapes[r] = 0
        covers[r] = 0
        if mi[r, 0] != ST_FEASIBLE:
            continue
        if pk < 0 or not box_danger(dt, a, d, delay, path_lane, path_off, path_n, path_vcap, lane_path0, lane_slot,
                                    mi, WIN, OLO, OHI, OPR, OCE, EP, r, pk, p_rear, p_rear, p_v, p_v, p_len,
                                    -INF, 0.0, INF):
            escapes[r] = 1
        for i in range(n_sh):
            nb = shadow_boxes(fp, lane_vmax, sh_lane[i], sh_lo[i], sh_hi[i], sh_vhi[i], sh_open[i], boxes)
            for b in range(nb):
                sx, sv, scap = shield_of(o, C.lps, C.lvoff, sh_lane[i], boxes[b, 0])
                if not box_danger(dt, a, d, delay, path_lane, path_off, path_n, path_vcap, lane_path0, lane_slot,
                                  mi, WIN, OLO, OHI, OPR, OCE, EP, r, sh_lane[i], boxes[b, 0], boxes[b, 1],
                                  boxes[b, 2], boxes[b, 3], fp[P_L_MIN], sx, sv, scap):
                    covers[r] += 1
    return n_roll


@njit(cache=True)
def point_danger_kernel(C, o, W, n_roll, k, rear, speed, plen, out):
    """Per rollout r and point pursuer state i: out[r, i] = rollout r can be caught."""
    fp = C.fp
    mi = W.mi
    for r in range(n_roll):
        for i in range(rear.shape[0]):
            sx, sv, scap = shield_of(o, C.lps, C.lvoff, k, rear[i])
            if mi[r, 0] != ST_FEASIBLE:
                out[r, i] = 1
            else:
                out[r, i] = 1 if box_danger(fp[P_DT], fp[P_A_ODD], fp[P_D_ODD], fp[P_FOLLOW_DELAY], C.path_lane, C.path_off,
                                            C.path_n, C.path_vcap, C.lane_path0, C.lane_slot, mi, W.WIN,
                                            W.OCC_LO, W.OCC_HI, W.OCC_PRES, W.OCC_CERT, W.EP, r, k,
                                            rear[i], rear[i], speed[i], speed[i], plen, sx, sv, scap) else 0
