"""Dropping hidden pieces too short to hold a vehicle body."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.hidden.kernels.columns import head, put
from occsim.hidden.kernels.layout import EPS, HI, LANE, LO, NCOL


@njit(cache=True)
def drop(S, g):
    """Remove pieces no vehicle body fits in: the longest chain of hidden pieces through them
    (joined across lane joints, open to the outside at sources and sinks) is <= l_min.
    Longest chains come from a saturating relaxation, so lane-graph cycles are fine.
    ``g``: the model (``ModelArrays``)."""
    length, src, sink = g.length, g.src, g.sink
    succ_off, succ, pred_off, pred = g.succ_off, g.succ, g.pred_off, g.pred
    l_min = g.l_min
    n, K = S.shape[1], length.shape[0]
    first = -np.ones(K, np.int64)
    last = -np.ones(K, np.int64)
    L = np.empty(n)
    ts = np.empty(n, np.bool_)
    te = np.empty(n, np.bool_)
    sat = 2.0 * l_min + 1.0
    back = np.empty(n)
    fwd = np.empty(n)
    for i in range(n):
        j = int(S[LANE, i])
        if first[j] < 0:
            first[j] = i
        last[j] = i
        L[i] = S[HI, i] - S[LO, i]
        ts[i] = S[LO, i] <= EPS
        te[i] = S[HI, i] >= length[j] - EPS
        back[i] = sat if (ts[i] and src[j]) else min(L[i], sat)
        fwd[i] = sat if (te[i] and sink[j]) else min(L[i], sat)
    converged = False
    for _ in range(4 * n + 8):
        changed = False
        for i in range(n):
            j = int(S[LANE, i])
            if ts[i] and back[i] < sat:
                best = 0.0
                for e in range(pred_off[j], pred_off[j + 1]):
                    q = last[pred[e]]
                    if q >= 0 and te[q]:
                        best = max(best, back[q])
                nb = min(L[i] + best, sat)
                if nb > back[i]:
                    back[i], changed = nb, True
            if te[i] and fwd[i] < sat:
                best = 0.0
                for e in range(succ_off[j], succ_off[j + 1]):
                    q = first[succ[e]]
                    if q >= 0 and ts[q]:
                        best = max(best, fwd[q])
                nf = min(L[i] + best, sat)
                if nf > fwd[i]:
                    fwd[i], changed = nf, True
        if not changed:
            converged = True
            break
    keep = np.empty(n, np.bool_)
    for i in range(n):
        keep[i] = (not converged) or back[i] >= sat or fwd[i] >= sat or back[i] + fwd[i] - L[i] > l_min
    out = np.empty((NCOL, n))
    m = np.int64(0)
    for i in range(n):
        if keep[i]:
            put(out, m, S, i)
            m += 1
    return head(out, m, m)
