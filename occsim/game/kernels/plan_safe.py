"""PlanSafe (Theorem 1) and the verdicts of PlayClosedLoop: every pursuer state of every
shadow, split into boxes of states, tested against the rolled-out family."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.game.kernels.box_danger import box_danger
from occsim.game.kernels.context import (P_D_OBS, P_L_MIN, P_MAX_BOXES, P_MAX_DEPTH, P_MIN_DP, P_MIN_DV, P_OPEN_REAR_T,
                                         P_SPLIT_P, P_SPLIT_V)
from occsim.game.kernels.occupancy import mark_needed_lanes, occupancy_of_rollout, rollout_occupancy_kernel
from occsim.game.kernels.reach import NO_SHIELD, shield_of, trim_box
from occsim.game.kernels.records import (BOX_P_HI, BOX_P_LO, BOX_V_HI, BOX_V_LO, MAX_SHADOW_BOXES, MI_STATUS,
                                         N_BOX, ST_FEASIBLE, STK_DEPTH)
from occsim.game.kernels.rollout import rollout_kernel, rollout_prepare, rollout_status


@njit(cache=True)
def shadow_boxes(C, shadows, i, out):
    """The pursuer boxes (rows of BOX_* columns) of shadow i into out; their count. A shadow
    shorter than l_min holds none; an open rear adds the vehicles that may still enter: fronts
    up to the open-rear window behind the lane start at any legal speed. Both carry the
    shadow's follower flag (``shadows.bound[i]``, read by the caller)."""
    lo = shadows.lo[i]
    hi = shadows.hi[i]
    plen = C.fp[P_L_MIN]
    vmax = C.lane_vmax[shadows.lane[i]]
    n = 0
    if hi - lo >= plen:
        out[n, BOX_P_LO] = lo
        out[n, BOX_P_HI] = hi - plen
        out[n, BOX_V_LO] = 0.0
        out[n, BOX_V_HI] = min(shadows.v_hi[i], vmax)
        n += 1
    if shadows.open_rear[i]:
        out[n, BOX_P_LO] = lo - plen - vmax * C.fp[P_OPEN_REAR_T]
        out[n, BOX_P_HI] = lo - plen
        out[n, BOX_V_LO] = 0.0
        out[n, BOX_V_HI] = vmax
        n += 1
    return n


@njit(cache=True, inline="always")
def escaped_by_some(C, o, W, occ_done, n_roll, k0, box, shield, bound):
    """Does some feasible rollout escape every pursuer of the box? The one that escaped the
    last box is tried first; a manoeuvre is rolled out (if pending) and its occupancy computed
    (``occ_done[r]``) the first time a box is tested against it."""
    last = W.last_good[0]
    if last >= 0 and last < n_roll and rollout_status(C, o, W, last) == ST_FEASIBLE:
        if occ_done[last] == 0:
            occupancy_of_rollout(C, W, last)
            occ_done[last] = 1
        if not box_danger(C, W, last, k0, box, shield, bound):
            return True
    for r in range(n_roll):
        if r == last or rollout_status(C, o, W, r) != ST_FEASIBLE:
            continue
        if occ_done[r] == 0:
            occupancy_of_rollout(C, W, r)
            occ_done[r] = 1
        if not box_danger(C, W, r, k0, box, shield, bound):
            W.last_good[0] = r
            return True
    return False


@njit(cache=True, inline="always")
def corner_unescaped(C, W, n_roll, k0, box, shield, bound):
    """Is some corner state of the box escaped by no rollout rolled out so far? If so, neither
    is any part of the box holding it (a box is dangerous when any state inside is)."""
    b0, b1, c0, c1, plen = box
    for q in range(4):
        pc = b0 if q < 2 else b1
        vc = c0 if q % 2 == 0 else c1
        escaped = False
        for r in range(n_roll):
            if W.mi[r, MI_STATUS] == ST_FEASIBLE and not box_danger(C, W, r, k0, (pc, pc, vc, vc, plen), shield,
                                                                         bound):
                escaped = True
                break
        if not escaped:
            return True
    return False


@njit(cache=True)
def shadow_covered(C, o, W, occ_done, n_roll, k0, box, budget, shield, corners, bound):
    """Is every pursuer state of the box (a row of BOX_* columns, on lane k0, behind
    ``shield``) escaped by some feasible rollout? Boxes no single rollout escapes are bisected
    (position or speed) down to a depth and size limit on the stack W.STK. Returns (covered,
    remaining box budget). Most boxes are escaped by the rollout that escaped the last one,
    so most manoeuvres are never rolled out (``escaped_by_some``). ``corners``: answer False
    at once when a corner state of the whole box is escaped by no rollout (the bisection
    could only end in False then). ``bound``: the box's vehicles are bound followers
    (``box_danger``)."""
    fp = C.fp
    plen = fp[P_L_MIN]
    stk = W.STK
    stk[0, BOX_P_LO] = box[BOX_P_LO]
    stk[0, BOX_P_HI] = box[BOX_P_HI]
    stk[0, BOX_V_LO] = box[BOX_V_LO]
    stk[0, BOX_V_HI] = box[BOX_V_HI]
    stk[0, STK_DEPTH] = 0.0
    top = 1
    while top > 0:
        top -= 1
        b0 = stk[top, BOX_P_LO]
        b1 = stk[top, BOX_P_HI]
        c0 = stk[top, BOX_V_LO]
        c1 = stk[top, BOX_V_HI]
        depth = stk[top, STK_DEPTH]
        budget -= 1
        if budget < 0:
            return False, budget
        if escaped_by_some(C, o, W, occ_done, n_roll, k0, (b0, b1, c0, c1, plen), shield, bound):
            continue
        # before bisecting the whole box: the bisection could only end in False
        if corners and depth == 0 and corner_unescaped(C, W, n_roll, k0, (b0, b1, c0, c1, plen), shield, bound):
            return False, budget
        dp = b1 - b0
        dv = c1 - c0
        if depth >= fp[P_MAX_DEPTH] or (dp <= fp[P_MIN_DP] and dv <= fp[P_MIN_DV]):
            return False, budget
        if top + 2 > stk.shape[0]:
            return False, budget
        split_p = dv <= fp[P_MIN_DV] or (dp > fp[P_MIN_DP] and dp / fp[P_SPLIT_P] >= dv / fp[P_SPLIT_V])
        # both halves keep the other axis; the lower half goes on the stack first
        for h in range(2):
            stk[top + h, BOX_P_LO] = b0
            stk[top + h, BOX_P_HI] = b1
            stk[top + h, BOX_V_LO] = c0
            stk[top + h, BOX_V_HI] = c1
            stk[top + h, STK_DEPTH] = depth + 1
        if split_p:
            m = 0.5 * (b0 + b1)
            stk[top, BOX_P_HI] = m
            stk[top + 1, BOX_P_LO] = m
        else:
            m = 0.5 * (c0 + c1)
            stk[top, BOX_V_HI] = m
            stk[top + 1, BOX_V_LO] = m
        top += 2
    return True, budget


@njit(cache=True)
def plan_safe_kernel(C, o, shadows, ego, W, reference):
    """Theorem 1 at the ego state ``ego`` = (s, l, v_lon, v_lat): some feasible manoeuvre escapes every pursuer state of
    every shadow (each state answered on its own). False when no manoeuvre is feasible.
    ``reference``: the plain algorithm, which the default must answer exactly like (agreement
    test): every manoeuvre rolled out and its occupancy computed up front, and every box
    bisected until escaped or at the size limit. The default rolls out a manoeuvre and
    computes its occupancy only when a test first needs it (whether a box is escaped by some
    rollout does not depend on the order they are tried in, and a manoeuvre the full family
    marks a duplicate has the trajectory of the one it duplicates), and answers False as
    soon as a box's corner state is escaped by no rollout (``shadow_covered``).
    ``shadows``: a ``KernelShadows``."""
    sh_lane = shadows.lane
    s, l, vlon, vlat = ego
    if reference:
        n_roll = rollout_kernel(C, o, s, l, vlon, vlat, W)
    else:
        n_roll = rollout_prepare(C, o, s, l, vlon, vlat, W)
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
    budget = int(C.fp[P_MAX_BOXES])
    boxes = np.empty((MAX_SHADOW_BOXES, N_BOX))
    for i in range(sh_lane.shape[0]):
        nb = shadow_boxes(C, shadows, i, boxes)
        for b in range(nb):
            if not trimmed(C, o, sh_lane[i], boxes[b]):
                continue
            shield = shield_of(C, o, sh_lane[i], boxes[b, BOX_P_LO], C.fp[P_D_OBS])
            ok, budget = shadow_covered(C, o, W, occ_done, n_roll, sh_lane[i], boxes[b], budget, shield,
                                        not reference, shadows.bound[i])
            if not ok:
                return False
    return True


@njit(cache=True, inline="always")
def trimmed(C, o, k0, box):
    """Trim the box's rears in place by the observed vehicles' bodies (``reach.trim_box``);
    False when nothing is left of it."""
    lo, hi = trim_box(o, k0, box[BOX_P_LO], box[BOX_P_HI], C.fp[P_L_MIN], C.fp[P_D_OBS])
    if lo > hi:
        return False
    box[BOX_P_LO] = lo
    box[BOX_P_HI] = hi
    return True


@njit(cache=True)
def closed_loop_kernel(C, o, shadows, ego, pursuer, W, escapes, covers):
    """Per rollout: does it escape the detected pursuer, and how many of the shadows' pursuer
    boxes does it escape on its own. ``shadows``: a ``KernelShadows``,
    ``ego`` = (s, l, v_lon, v_lat), ``pursuer`` = (lane (< 0: none), rear, length, speed).
    Returns the number of rollouts."""
    sh_lane = shadows.lane
    pk, p_rear, p_len, p_v = pursuer
    n_roll = rollout_kernel(C, o, ego[0], ego[1], ego[2], ego[3], W)
    n_sh = sh_lane.shape[0]
    lanes = np.empty(n_sh + 1, dtype=np.int64)
    for i in range(n_sh):
        lanes[i] = sh_lane[i]
    lanes[n_sh] = pk if pk >= 0 else (sh_lane[0] if n_sh > 0 else 0)
    mark_needed_lanes(C, W, lanes)
    rollout_occupancy_kernel(C, W, n_roll)
    plen = C.fp[P_L_MIN]
    boxes = np.empty((MAX_SHADOW_BOXES, N_BOX))
    for r in range(n_roll):
        escapes[r] = 0
        covers[r] = 0
        if W.mi[r, MI_STATUS] != ST_FEASIBLE:
            continue
        if pk < 0 or not box_danger(C, W, r, pk, (p_rear, p_rear, p_v, p_v, p_len), NO_SHIELD, False):
            escapes[r] = 1
        for i in range(n_sh):
            nb = shadow_boxes(C, shadows, i, boxes)
            for b in range(nb):
                if not trimmed(C, o, sh_lane[i], boxes[b]):
                    covers[r] += 1   # no pursuer state is left in it
                    continue
                shield = shield_of(C, o, sh_lane[i], boxes[b, BOX_P_LO], C.fp[P_D_OBS])
                box = (boxes[b, BOX_P_LO], boxes[b, BOX_P_HI], boxes[b, BOX_V_LO], boxes[b, BOX_V_HI], plen)
                if not box_danger(C, W, r, sh_lane[i], box, shield, shadows.bound[i]):
                    covers[r] += 1
    return n_roll


@njit(cache=True)
def point_danger_kernel(C, o, W, n_roll, k, rear, speed, plen, out):
    """Per rollout r and point pursuer state i: out[r, i] = rollout r can be caught."""
    for r in range(n_roll):
        for i in range(rear.shape[0]):
            shield = shield_of(C, o, k, rear[i], C.fp[P_D_OBS])
            if W.mi[r, MI_STATUS] != ST_FEASIBLE:
                out[r, i] = 1
            else:
                caught = box_danger(C, W, r, k, (rear[i], rear[i], speed[i], speed[i], plen), shield, False)
                out[r, i] = 1 if caught else 0
