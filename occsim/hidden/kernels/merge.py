"""Sorting shadows by (lane, lo) and fusing the overlapping ones of a lane."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.hidden.kernels.anchors import store_anchors
from occsim.hidden.kernels.columns import head, order, put
from occsim.hidden.kernels.layout import (A0, BOUND, BOUND_ENTRANT, BOUND_NO, BOUND_YES, HI, LANE, LO, MAXA, NANC,
                                          NCOL, OPEN, T0, VHI)


@njit(cache=True)
def merge(S, now, g):
    """Sort by (lane, lo) and fuse overlapping shadows of a lane (model ``g``: ``ModelArrays``).
    A member's anchors say where its vehicles were at the anchor times (and, since nobody
    reverses, at any later time); the union gets, at every anchor time of any member, the
    rearmost of the members' positions then, and no anchor where some member knows nothing.
    The union is bound (BOUND) only if no member is unbound: entrant members are neutral
    (the tracker's entrant test decides for them), so a union of entrants stays one."""
    stride, a_max, l_min = g.stride, g.a_max, g.l_min
    n = S.shape[1]
    key = np.empty(n)
    for i in range(n):
        key[i] = S[LANE, i] * stride + S[LO, i]
    idx = order(key, n)
    out = np.empty((NCOL, n))
    ts = np.empty(MAXA * n + 1)
    aa = np.empty(MAXA * n + 1)
    m, c0 = np.int64(0), np.int64(0)
    while c0 < n:
        first = idx[c0]
        lane, hi = S[LANE, first], S[HI, first]
        c1 = c0 + 1
        while c1 < n and S[LANE, idx[c1]] == lane and S[LO, idx[c1]] <= hi:
            hi = max(hi, S[HI, idx[c1]])
            c1 += 1
        put(out, m, S, first)
        if c1 > c0 + 1:
            k = np.int64(0)
            flag = BOUND_ENTRANT
            for x in range(c0, c1):
                X = idx[x]
                if S[BOUND, X] == BOUND_NO:
                    flag = BOUND_NO
                elif S[BOUND, X] == BOUND_YES and flag == BOUND_ENTRANT:
                    flag = BOUND_YES
                out[LO, m] = min(out[LO, m], S[LO, X])
                out[VHI, m] = max(out[VHI, m], S[VHI, X])
                out[OPEN, m] = max(out[OPEN, m], S[OPEN, X])
            for x in range(c0, c1):
                for p in range(int(S[NANC, idx[x]])):
                    tau = S[T0 + p, idx[x]]
                    pos = np.inf
                    for y in range(c0, c1):
                        Y = idx[y]
                        best = -np.inf
                        for q in range(int(S[NANC, Y])):
                            if S[T0 + q, Y] <= tau:
                                best = max(best, S[A0 + q, Y])
                        pos = min(pos, best)
                    if pos > -np.inf:
                        ts[k], aa[k] = tau, pos
                        k += 1
            out[HI, m] = hi
            out[BOUND, m] = flag
            store_anchors(out, m, ts, aa, k, now, a_max, l_min)
        m += 1
        c0 = c1
    return head(out, m, m)
