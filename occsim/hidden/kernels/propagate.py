"""Propagation with no observation: every shadow grows by the ODD's reach and flows into
its successor lanes; the outside of the graph feeds the sources."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.hidden.kernels.bounds import max_disp1
from occsim.hidden.kernels.columns import grow, head
from occsim.hidden.kernels.layout import (A0, BOUND, BOUND_ENTRANT, HI, LANE, LO, NANC, NCOL, OPEN, SLACK, STACK_CAP,
                                          VHI)


@njit(cache=True)
def propagate(S, dt, g):
    """``S`` ``dt`` [s] later on the model ``g`` (``ModelArrays``), unsorted and unfused. A
    shadow keeps its follower flag (BOUND); the pieces it sends into successor lanes and the
    outside's pieces at the sources are entrants (BOUND_ENTRANT)."""
    length, cap, capd, src, succ_off, succ = g.length, g.cap, g.capd, g.src, g.succ_off, g.succ
    a_max = g.a_max
    n0, K = S.shape[1], length.shape[0]
    out = np.empty((NCOL, 2 * (n0 + K) + SLACK))
    m = np.int64(0)
    st_lane = np.empty(STACK_CAP, np.int64)
    st_off = np.empty(STACK_CAP)
    row = np.zeros(NCOL)
    for r in range(n0 + K):
        if r < n0:
            for c in range(NCOL):
                row[c] = S[c, r]
        else:
            j = r - n0
            if not src[j]:
                continue
            # the outside of the graph is a permanent shadow ending at the source's start
            for c in range(NCOL):
                row[c] = 0.0
            row[LANE], row[VHI], row[OPEN] = j, cap[j], 1.0
            row[BOUND] = BOUND_ENTRANT   # what comes in from outside is made of entrants
        lane = int(row[LANE])
        v0 = row[VHI]
        nh = row[HI] + max_disp1(v0, dt, a_max, capd[lane])
        v1 = v0 + a_max * dt
        if m == out.shape[1]:
            out = grow(out, m)
        for c in range(NCOL):
            out[c, m] = row[c]
        out[HI, m] = min(nh, length[lane])
        out[VHI, m] = min(v1, cap[lane])
        m += 1
        if nh <= length[lane]:
            continue
        sp = np.int64(0)
        for e in range(succ_off[lane], succ_off[lane + 1]):
            st_lane[sp], st_off[sp] = succ[e], length[lane]
            sp += 1
        while sp > 0:
            sp -= 1
            j, off = st_lane[sp], st_off[sp]
            reach = nh - off
            if m == out.shape[1]:
                out = grow(out, m)
            for c in range(NCOL):
                out[c, m] = row[c]
            out[LANE, m], out[LO, m], out[HI, m] = j, 0.0, min(reach, length[j])
            out[VHI, m], out[OPEN, m] = min(v1, cap[j]), 0.0
            out[BOUND, m] = BOUND_ENTRANT   # vehicles that have just entered lane j
            for q in range(int(row[NANC])):
                out[A0 + q, m] = row[A0 + q] - off
            m += 1
            if reach > length[j]:
                if sp + succ_off[j + 1] - succ_off[j] > st_lane.shape[0]:
                    raise ValueError("hidden-set overflow search too deep (a cycle of tiny lanes?)")
                for e in range(succ_off[j], succ_off[j + 1]):
                    st_lane[sp], st_off[sp] = succ[e], off + length[j]
                    sp += 1
    return head(out, m, m)
