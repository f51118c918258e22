"""Can some pursuer of a box of states catch a rollout?

A box is (rear lo, rear hi, speed lo, speed hi, body length) on a lane, optionally with the
shield of an observed vehicle behind it (``reach.shield_of``). Interval arithmetic per step:
the pursuers' fronts lie in [x_lo, X_up]; a lane interval [A, B - plen] of the ego is touched
when the two overlap. On an own-direction lane where the ego is certainly present with every
pursuer of the box behind it, the follower rule applies: contact there needs the front of the
fastest, foremost follower braking from the start of the episode (or of a later entrant
braking from the lane start) to reach the ego's rear. The rule's state per path lane is the
record W.EP (rows EP_*); a lane that continues the one behind it as one physical lane
(``C.path_run``) takes over that lane's record, so the rule does not start afresh at every
SUMO lane boundary of an unbranched road.

A *bound* box (its vehicles, and the later entrants into its lane, have been bound by the
follower duty since an earlier tick: docs/DESIGN.md §1.2, duty history) cannot catch a rollout
that keeps the ego certainly present in the box's lane at every step and in its final pose:
its followers stay behind the ego's true rear, so no lane beyond it is reachable either.
Every other rollout is tested as an unbound box would be.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from occsim.game.kernels.context import P_A_ODD, P_D_OBS, P_D_ODD, P_DT, P_FOLLOW_DELAY
from occsim.game.kernels.reach import dmax_, dmin_, follow_reach, shield_front, time_to_cover
from occsim.game.kernels.records import (EP_ACTIVE, EP_ENTRANT_SPEED, EP_ENTRANT_T, EP_ENTRANTS, EP_ENTRY,
                                         EP_FRONT, EP_SPEED, EP_T, MI_N_STEPS, N_EP, WIN_FIRST, WIN_LAST)

INF = np.inf


@njit(cache=True)
def box_danger(C, W, r, k0, box, shield, bound):
    """Some pursuer of the box on lane k0 can touch rollout r along some path. ``bound``: the
    box's vehicles are bound followers (``held_in_lane`` then decides first)."""
    if bound and held_in_lane(C, W, r, k0):
        return False
    for pth in range(C.lane_path0[k0], C.lane_path0[k0 + 1]):
        if box_danger_path(C, W, r, pth, box, shield):
            return True
    return False


@njit(cache=True)
def box_danger_path(C, W, r, pth, box, shield):
    """Can some pursuer of the box, driving along path ``pth`` (its first lane is the box's),
    touch rollout r? While the ego moves, then in its final, stopped pose."""
    n_first, n_last = path_window(C, W, r, pth)
    if n_last < 0:
        return False
    V = max(C.path_vcap[pth], box[3])
    # with a shield the pursuer's front is held ahead of the vehicle's: bounds that state is
    # pushed along at the vehicle's speed (an over-approximation that keeps the test monotone
    # in the box, also for states the vehicle would otherwise overlap)
    if shield[0] > -INF:
        V = max(V, shield[1])
    nf = W.mi[r, MI_N_STEPS] - 1
    if caught_while_moving(C, W, r, pth, box, shield, V, n_first, min(n_last, nf - 1)):
        return True
    if n_last < nf:
        return False
    return caught_when_stopped(C, W, r, pth, box, shield, V, nf)


@njit(cache=True, inline="always")
def held_in_lane(C, W, r, k):
    """Is the ego certainly present in own-direction lane k at every step of rollout r and in
    its final pose (where it then stays)?"""
    if C.lane_slot[k] < 0:
        return False
    ns = W.mi[r, MI_N_STEPS]
    if ns < 1:
        return False
    for n in range(ns):
        if W.OCC_PRES[r, k, n] != 1:
            return False
    return True


@njit(cache=True, inline="always")
def run_start(C, pth, q):
    """The first lane of path pth's run of lanes that ends at path lane q (q itself when its
    lane does not continue the one before): where vehicles enter the run from elsewhere."""
    while q > 0 and C.path_run[pth, q] == 1:
        q -= 1
    return q


@njit(cache=True, inline="always")
def path_window(C, W, r, pth):
    """First and last step at which rollout r touches a lane of path pth (last -1: none)."""
    n_first = 1 << 30
    n_last = -1
    for q in range(C.path_n[pth]):
        j = C.path_lane[pth, q]
        if W.WIN[r, j, WIN_FIRST] < n_first:
            n_first = W.WIN[r, j, WIN_FIRST]
        if W.WIN[r, j, WIN_LAST] > n_last:
            n_last = W.WIN[r, j, WIN_LAST]
    return n_first, n_last


@njit(cache=True, inline="always")
def caught_while_moving(C, W, r, pth, box, shield, V, n_first, n_last):
    """Contact during a step n_first..n_last of rollout r (V: the pursuers' speed cap [m/s]).
    Starts the follower-rule record W.EP afresh and leaves it as at the last step."""
    p_lo, p_hi, v_lo, v_hi, plen = box
    sx = shield[0]
    sv = shield[1]
    shielded = sx > -INF
    fp = C.fp
    dt = fp[P_DT]
    a = fp[P_A_ODD]
    d = fp[P_D_ODD]
    dob = fp[P_D_OBS]   # the shielding vehicle brakes at most d_obs (docs/DESIGN.md §1.7)
    delay = fp[P_FOLLOW_DELAY]
    x0lo = p_lo + plen
    x0hi = p_hi + plen
    npl = C.path_n[pth]
    # read for every step and path lane below: held in locals
    path_lane, path_off, path_run, lane_slot = C.path_lane, C.path_off, C.path_run, C.lane_slot
    OLO, OHI, OPR, OCE, EP = W.OCC_LO, W.OCC_HI, W.OCC_PRES, W.OCC_CERT, W.EP
    for q in range(npl):
        EP[EP_ACTIVE, q] = 0.0
    for n in range(n_first, n_last + 1):
        t0 = n * dt
        t1 = t0 + dt
        xlo0 = max(x0lo + dmin_(v_lo, t0, d), shield_front(shield, t0, dob, plen))
        xhi0 = max(x0hi + dmax_(v_hi, t0, a, V), shield_front(shield, t0, dob, plen))
        xhi1 = max(x0hi + dmax_(v_hi, t1, a, V), shield_front(shield, t1, dob, plen))
        uhi0 = min(V, v_hi + a * t0)
        if shielded:
            uhi0 = max(uhi0, sv)
        Xup0 = xhi0
        for q in range(npl):
            if EP[EP_ACTIVE, q] > 0.0:
                Xup0 = min(Xup0, OCE[r, path_lane[pth, q], n] + path_off[pth, q])
        # the records start where the ego is now certainly present, then lapse where it is
        # not: in that order, so that a lane the ego has just left still hands its record on
        for q in range(npl):
            j = path_lane[pth, q]
            if lane_slot[j] < 0 or OPR[r, j, n] != 1 or EP[EP_ACTIVE, q] > 0.0:
                continue
            off = path_off[pth, q]
            # the lane continues the ones behind it as one physical lane: the pursuers bound on
            # the nearest of them with a record stay bound by it (docs/DESIGN.md §1.2); lanes
            # too short for the ego ever to be certainly in them hold none and are passed over
            src = q - 1
            while src >= 0 and path_run[pth, src + 1] == 1 and EP[EP_ACTIVE, src] == 0.0:
                src -= 1
            if src >= 0 and path_run[pth, src + 1] == 1:
                for e in range(N_EP):
                    EP[e, q] = EP[e, src]
                continue
            lo = OLO[r, j, n]
            if lo <= OHI[r, j, n] and Xup0 < lo + off:
                # later entrants come in where the lane's run begins on this path; when the run
                # goes back to the box's own lane, every pursuer of the box is a follower now
                entry = path_off[pth, run_start(C, pth, q)]
                EP[EP_ACTIVE, q] = 1.0
                EP[EP_T, q] = t0
                EP[EP_FRONT, q] = Xup0
                EP[EP_SPEED, q] = uhi0
                EP[EP_ENTRANTS, q] = 1.0 if xlo0 < entry else 0.0
                EP[EP_ENTRANT_SPEED, q] = min(V, math.sqrt(v_hi * v_hi + 2 * a * max(0.0, entry - x0lo)))
                # entrants cannot enter before the box's foremost state gets there
                EP[EP_ENTRANT_T, q] = max(t0, time_to_cover(entry - x0hi, v_hi, a, V))
                EP[EP_ENTRY, q] = entry
                if shielded:
                    EP[EP_ENTRANT_SPEED, q] = max(EP[EP_ENTRANT_SPEED, q], sv)
                    if sv > 0.0:
                        EP[EP_ENTRANT_T, q] = min(EP[EP_ENTRANT_T, q], max(t0, (entry - plen - sx) / sv))
        for q in range(npl):
            if OPR[r, path_lane[pth, q], n] != 1:
                EP[EP_ACTIVE, q] = 0.0
        Xup1 = xhi1
        for q in range(npl):
            if EP[EP_ACTIVE, q] > 0.0:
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
            if EP[EP_ACTIVE, q] > 0.0:
                F = EP[EP_FRONT, q] + follow_reach(EP[EP_SPEED, q], t1 - EP[EP_T, q], a, d, V, delay)
                if EP[EP_ENTRANTS, q] > 0.0 and t1 > EP[EP_ENTRANT_T, q]:
                    F = max(F, EP[EP_ENTRY, q] + follow_reach(EP[EP_ENTRANT_SPEED, q], t1 - EP[EP_ENTRANT_T, q],
                                                              a, d, V, delay))
                if F >= A:
                    return True
            elif xlo0 <= B and Xup1 >= A:
                return True
    return False


@njit(cache=True, inline="always")
def caught_when_stopped(C, W, r, pth, box, shield, V, nf):
    """Contact with the final, stopped pose of rollout r (step nf), held for ever: a pursuer
    not yet past it can still drive in. Reads the follower-rule record the moving steps left."""
    p_lo, p_hi, v_lo, v_hi, plen = box
    sv = shield[1]
    shielded = shield[0] > -INF
    fp = C.fp
    dt = fp[P_DT]
    a = fp[P_A_ODD]
    d = fp[P_D_ODD]
    dob = fp[P_D_OBS]   # the shielding vehicle brakes at most d_obs (docs/DESIGN.md §1.7)
    delay = fp[P_FOLLOW_DELAY]
    x0lo = p_lo + plen
    x0hi = p_hi + plen
    npl = C.path_n[pth]
    path_lane, path_off = C.path_lane, C.path_off
    OLO, OHI, OPR, OCE, EP = W.OCC_LO, W.OCC_HI, W.OCC_PRES, W.OCC_CERT, W.EP
    tf = nf * dt
    xlo_f = max(x0lo + dmin_(v_lo, tf, d), shield_front(shield, tf, dob, plen))
    Xupf = max(x0hi + dmax_(v_hi, tf, a, V), shield_front(shield, tf, dob, plen))
    uf = min(V, v_hi + a * tf)
    if shielded:
        uf = max(uf, sv)
    # a pursuer held behind the ego by the follower rule never gets past the ego's body, even
    # given for ever: that bounds its reach into the lanes beyond (e.g. a junction's lanes
    # that the stopped ego's footprint brushes)
    Xcap = INF
    for q in range(npl):
        if EP[EP_ACTIVE, q] > 0.0:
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
        if C.lane_slot[j] >= 0 and OPR[r, j, nf] == 1:
            if EP[EP_ACTIVE, q] > 0.0:
                F = EP[EP_FRONT, q] + follow_reach(EP[EP_SPEED, q], INF, a, d, V, delay)
                if EP[EP_ENTRANTS, q] > 0.0:
                    F = max(F, EP[EP_ENTRY, q] + follow_reach(EP[EP_ENTRANT_SPEED, q], INF, a, d, V, delay))
                if F >= A:
                    return True
                continue
            if Xupf < A:
                F = Xupf + follow_reach(uf, INF, a, d, V, delay)
                entry = path_off[pth, run_start(C, pth, q)]
                if xlo_f < entry:
                    u2 = min(V, math.sqrt(v_hi * v_hi + 2 * a * max(0.0, entry - x0lo)))
                    if shielded:
                        u2 = max(u2, sv)
                    F = max(F, entry + follow_reach(u2, INF, a, d, V, delay))
                if F >= A:
                    return True
                continue
        if xlo_f <= B and Xcap >= A:
            return True
    return False
