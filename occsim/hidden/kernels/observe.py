"""Observation: what is visible now leaves the shadows, and the history tightens the speed
bounds of the closed ones."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.hidden.kernels.anchors import store_anchors
from occsim.hidden.kernels.bounds import speed_bound1
from occsim.hidden.kernels.columns import first_end_at_least, grow, head, put
from occsim.hidden.kernels.layout import A0, HI, LANE, LO, NANC, NCOL, OPEN, SLACK, T0, VHI


@njit(cache=True)
def _emit_piece(out, m, S, i, lo, hi, cut, now, a_max, l_min):
    if m == out.shape[1]:
        out = grow(out, m)
    put(out, m, S, i)
    out[LO, m], out[HI, m] = lo, hi
    if cut:
        # the visible interval ending at `lo` holds no body point: every rear is beyond it
        out[OPEN, m] = 0.0
        n = int(S[NANC, i])
        ts = np.empty(n + 1)
        aa = np.empty(n + 1)
        for q in range(n):
            ts[q], aa[q] = S[T0 + q, i], S[A0 + q, i]
        ts[n], aa[n] = now, lo
        store_anchors(out, m, ts, aa, n + 1, now, a_max, l_min)
    return out, m + 1


@njit(cache=True)
def subtract(S, now, vis_off, vis_lo, vis_hi, a_max, l_min):
    """``S`` minus the visible intervals (CSR: lane ``j`` owns ``vis_off[j]:vis_off[j+1]``);
    a piece whose rear end is a visible interval's end gets that as an anchor at ``now``."""
    n = S.shape[1]
    out = np.empty((NCOL, n + vis_lo.shape[0] + SLACK))
    m = np.int64(0)
    for i in range(n):
        j = int(S[LANE, i])
        lo, hi = S[LO, i], S[HI, i]
        a0, a1 = vis_off[j], vis_off[j + 1]
        k = first_end_at_least(vis_hi, a0, a1, lo)
        plo, cut = lo, np.bool_(False)
        while k < a1 and vis_lo[k] <= hi:
            if vis_lo[k] > plo:
                out, m = _emit_piece(out, m, S, i, plo, vis_lo[k], cut, now, a_max, l_min)
            plo = max(plo, vis_hi[k])
            cut = True
            k += 1
        if not cut:  # (flags passed as variables: numba compiles one version per literal)
            out, m = _emit_piece(out, m, S, i, lo, hi, cut, now, a_max, l_min)
        elif plo < hi:
            out, m = _emit_piece(out, m, S, i, plo, hi, cut, now, a_max, l_min)
    return head(out, m, m)


@njit(cache=True)
def tighten(S, now, a_max, l_min):
    """Lower each closed shadow's speed bound to what its anchors allow (in place)."""
    for i in range(S.shape[1]):
        if S[OPEN, i] > 0.5:
            continue
        v = S[VHI, i]
        for q in range(int(S[NANC, i])):
            v = min(v, speed_bound1(S[HI, i] - S[A0 + q, i] - l_min, now - S[T0 + q, i], a_max))
        S[VHI, i] = v
