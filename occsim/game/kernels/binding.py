"""The follower flags of a hidden set at one pose of the ego, in one call: where the ego is
certainly present (the occupancy tables' cell of the pose), which flags survive a planning
edge's intermediate poses, and the duty rule per shadow.

The plain twin is ``game.follower_binding.bound_row_reference`` (with
``hidden.follower_duty.bound_flags``); the same arithmetic in the same order, so both give the
same row bit for bit (``tests/game/test_binding_kernel.py``). A planner's search calls it for
every checked node, where the Python version cost more than PlanSafe itself.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from occsim.game.kernels import context as KC
from occsim.hidden.kernels.layout import BOUND, BOUND_NO, BOUND_YES, HI, LANE, VHI


@njit(cache=True, inline="always")
def _pose_cell(C, s, l, v_lon, v_lat):
    """(i, j, p) of the pose in the route grid, or i = -1 when it is off the tables."""
    g = C.grid
    psi = math.atan2(v_lat, v_lon) if v_lon > 0 or v_lat != 0 else 0.0
    i = math.floor((s - g[KC.G_S0]) / g[KC.G_DS])
    j = math.floor((l - g[KC.G_L0]) / g[KC.G_DL])
    psi_max = g[KC.G_PSI_MAX]
    n_psi = int(g[KC.G_NPSI])
    if not (0 <= i < int(g[KC.G_NS]) and 0 <= j < int(g[KC.G_NL])) or abs(psi) > psi_max:
        return -1, 0, 0
    p = min(math.floor((psi + psi_max) / (2 * psi_max / n_psi)), n_psi - 1)
    return int(i), int(j), int(p)


@njit(cache=True, inline="always")
def _present_rear(C, k, i, j, p):
    """The ego's rear bound on own-direction lane k for cell (i, j, p) if it is certainly
    present there, else NaN (``follower_binding.present_lanes`` for one lane)."""
    if i < 0 or C.lane_slot[k] < 0 or C.nw[k] == 0 or not C.i0[k] <= i < C.i0[k] + C.nw[k]:
        return np.nan
    row = C.off[k] + i - C.i0[k]
    lo = C.LO[0, row, j, p]
    if C.PRES[0, row, j, p] and lo <= C.HI[0, row, j, p]:
        return lo
    return np.nan


@njit(cache=True, inline="always")
def _follower_stop(front, speed, a_max, d_max, delay, v_cap):
    # hidden.follower_duty.follower_stopping_point, term for term
    if speed >= v_cap:
        run = speed * delay
        u1 = speed
    else:
        t_cap = (v_cap - speed) / a_max
        if delay <= t_cap:
            run = speed * delay + 0.5 * a_max * delay * delay
            u1 = speed + a_max * delay
        else:
            run = speed * t_cap + 0.5 * a_max * t_cap * t_cap + v_cap * (delay - t_cap)
            u1 = v_cap
    return front + run + u1 * u1 / (2.0 * d_max)


@njit(cache=True)
def bound_row_kernel(C, S, cap, pose, edge, n_between, tick, a_max, d_max, delay, ego_brake):
    """The ``BOUND`` row of hidden-set state ``S`` (``hidden.kernels.layout``) for the ego at
    ``pose`` = (s, l, v_lon, v_lat) (route Frenet [m], [m/s]) on scenario context ``C``.

    ``edge`` = (s, l, v_lon, v_lat, a_lon, a_lat) is the state the flags were last set at and
    the edge's accelerations [m/s^2]; its poses ``q * tick`` [s] later for q = 1 ..
    ``n_between`` (0: none) are the ones a surviving flag needs the ego present at throughout.
    ``cap``: each lane's top speed [m/s]; ``a_max``, ``d_max`` [m/s^2]: the ODD's; ``delay``
    [s]: the follower's reaction delay; ``ego_brake`` [m/s^2]: the ego's hardest braking,
    positive."""
    n = S.shape[1]
    nk = C.lane_slot.shape[0]
    out = np.full(n, BOUND_NO)
    if n == 0:
        return out
    # own-direction lanes among the shadows', ascending (as present_lanes scans them)
    seen = np.zeros(nk, dtype=np.bool_)
    for m in range(n):
        k = int(S[LANE, m])
        if C.lane_slot[k] >= 0:
            seen[k] = True
    i, j, p = _pose_cell(C, pose[0], pose[1], pose[2], pose[3])
    rear = np.full(nk, np.nan)   # per lane: the ego's rear bound where certainly present
    any_on = False
    for k in range(nk):
        if seen[k]:
            rear[k] = _present_rear(C, k, i, j, p)
            if not math.isnan(rear[k]):
                any_on = True
    if not any_on:
        return out
    held = np.ones(nk, dtype=np.bool_)   # lanes a bound flag may survive on
    any_bound = False
    for m in range(n):
        if S[BOUND, m] == BOUND_YES:
            any_bound = True
    if any_bound:
        keep = np.zeros(nk, dtype=np.bool_)
        left = 0
        for m in range(n):
            k = int(S[LANE, m])
            if S[BOUND, m] == BOUND_YES and not math.isnan(rear[k]) and not keep[k]:
                keep[k] = True
                left += 1
        if left > 0 and n_between > 0:
            s0, l0, v0, vl0, a_lon, a_lat = edge
            for q in range(1, n_between + 1):
                t = q * tick
                # planning.lattice.lon_step / lat_step
                v1 = v0 + a_lon * t
                ds = v0 * t + 0.5 * a_lon * t * t
                if v1 < 0:
                    ds = v0 * v0 / (-2 * a_lon) if a_lon < 0 else 0.0
                    v1 = 0.0
                l1 = l0 + (vl0 * t + 0.5 * a_lat * t * t)
                vl1 = vl0 + a_lat * t
                qi, qj, qp = _pose_cell(C, s0 + ds, l1, v1, vl1)
                for k in range(nk):
                    if keep[k] and math.isnan(_present_rear(C, k, qi, qj, qp)):
                        keep[k] = False
                        left -= 1
                if left == 0:
                    break
            held = keep
    if d_max > ego_brake:
        return out
    v = max(pose[2], 0.0)
    entrants = np.zeros(nk, dtype=np.int8)   # 0: not yet known, 1: compliant, -1: not
    for m in range(n):
        k = int(S[LANE, m])
        lo = rear[k]
        if math.isnan(lo) or S[HI, m] > lo:
            continue
        stop = lo + v * v / (2.0 * ego_brake)
        v_cap = cap[k]
        if entrants[k] == 0:
            entrants[k] = 1 if _follower_stop(0.0, v_cap, a_max, d_max, delay, v_cap) <= stop else -1
        was = S[BOUND, m] == BOUND_YES and held[k]
        if entrants[k] == 1 and (was or _follower_stop(S[HI, m], S[VHI, m], a_max, d_max, delay, v_cap) <= stop):
            out[m] = BOUND_YES
    return out
