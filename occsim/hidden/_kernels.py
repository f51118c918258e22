"""numba kernels of the hidden-set tracker, on plain arrays.

A hidden set is a float array ``S`` of shape ``(NCOL, N)``: one column per shadow, rows as
named below, columns sorted by (lane, lo), shadows of one lane disjoint. Anchor ``m`` of a
shadow is ``(S[T0 + m], S[A0 + m])``: every vehicle whose front is now in the shadow had its
rear beyond lane position ``a`` (this lane's coordinates, negative on a predecessor) at time
``t``. Anchors are kept sorted by time, at most ``MAXA`` of them.

The lane graph comes as arrays: ``length``, ``cap`` (top speed on the lane), ``capd`` (top
speed on the lane or anywhere downstream), ``src``/``sink`` (the lane's start / end touches
the outside of the graph), successors and predecessors in CSR form. Visible intervals come in
CSR form too (``vis_off`` of length K+1, sorted disjoint closed ``[vis_lo, vis_hi]``).

The slow, plain-Python reference of ``step_kernel`` (shadows as Python objects, chains
enumerated path by path) lives with the tests (``tests/hidden/conftest.py``), which check that
the two agree on random histories.
"""

from __future__ import annotations

import numpy as np
from numba import njit

LANE, LO, HI, VHI, OPEN, NANC = 0, 1, 2, 3, 4, 5
MAXA = 4
T0 = 6
A0 = T0 + MAXA
NCOL = A0 + MAXA
EPS = 1e-9  # [m] tolerance for "this piece touches the lane end"


@njit(cache=True)
def speed_bound1(D, T, a_max):
    """Scalar twin of ``speed_bound.speed_bound`` without cap."""
    if T <= 0.0:
        return np.inf
    if D <= 0.0:
        return 0.0
    if D >= 0.5 * a_max * T * T:
        return D / T + 0.5 * a_max * T
    return np.sqrt(2.0 * a_max * D)


@njit(cache=True)
def max_disp1(v0, T, a_max, v_cap):
    """Scalar twin of ``speed_bound.max_displacement``."""
    if T <= 0.0:
        return 0.0
    v0 = min(v0, v_cap)
    tc = min((v_cap - v0) / a_max, T)
    return v0 * tc + 0.5 * a_max * tc * tc + v_cap * (T - tc)


@njit(cache=True)
def _order(key, n):
    """Stable ascending order of ``key[:n]`` by insertion (inputs are short and nearly
    sorted, and this compiles far faster than numpy's sorts)."""
    idx = np.empty(n, np.int64)
    for i in range(n):
        j = i
        while j > 0 and key[idx[j - 1]] > key[i]:
            idx[j] = idx[j - 1]
            j -= 1
        idx[j] = i
    return idx


@njit(cache=True)
def _first_end_at_least(ends, a0, a1, x):
    """First index in ``[a0, a1)`` with ``ends[index] >= x`` (ends sorted), else ``a1``."""
    while a0 < a1:
        mid = (a0 + a1) // 2
        if ends[mid] < x:
            a0 = mid + 1
        else:
            a1 = mid
    return a0


@njit(cache=True)
def _head(S, m, size):
    """The first ``m`` columns of ``S`` in a new array of ``size`` columns. (Explicit loops
    here and below: they compile far faster than numpy's slicing machinery.)"""
    out = np.empty((NCOL, size))
    for q in range(m):
        for c in range(NCOL):
            out[c, q] = S[c, q]
    return out


@njit(cache=True)
def _first(x, m):
    out = np.empty(m)
    for i in range(m):
        out[i] = x[i]
    return out


@njit(cache=True)
def _grow(out, m):
    return _head(out, m, 2 * out.shape[1] + 8)


@njit(cache=True)
def _put(dst, j, src, i):
    for c in range(NCOL):
        dst[c, j] = src[c, i]


@njit(cache=True)
def _store_anchors(S, i, ts, aa, n, now, a_max, l_min):
    """Write the Pareto-optimal anchors among ``ts[:n], aa[:n]`` into column ``i``: an anchor
    is redundant if another is at least as old and at least as far forward (it implies it).
    Beyond MAXA, the loosest one now is dropped, but never the newest (it becomes the
    tightest later) nor the oldest (keeping it makes the tracked bound never looser than
    the no-observation propagation's, whose anchors all date from its start)."""
    keep = np.ones(n, np.bool_)
    for m in range(n):
        for q in range(n):
            if q != m and keep[q] and ts[q] <= ts[m] and aa[q] >= aa[m]:
                keep[m] = False
                break
    idx = _order(ts, n)
    sel = np.empty(n, np.int64)
    k = np.int64(0)
    for m in idx:
        if keep[m]:
            sel[k] = m
            k += 1
    hi = S[HI, i]
    while k > MAXA:
        worst, wb = -1, -1.0
        for q in range(1, k - 1):  # sel[0] is the oldest, sel[k-1] the newest
            b = speed_bound1(hi - aa[sel[q]] - l_min, now - ts[sel[q]], a_max)
            if b > wb:
                worst, wb = q, b
        for q in range(worst, k - 1):
            sel[q] = sel[q + 1]
        k -= 1
    for q in range(k):
        S[T0 + q, i] = ts[sel[q]]
        S[A0 + q, i] = aa[sel[q]]
    S[NANC, i] = k


@njit(cache=True)
def _propagate(S, dt, length, cap, capd, src, succ_off, succ, a_max):
    n0, K = S.shape[1], length.shape[0]
    out = np.empty((NCOL, 2 * (n0 + K) + 8))
    m = np.int64(0)
    st_lane = np.empty(4096, np.int64)
    st_off = np.empty(4096)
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
        lane = int(row[LANE])
        v0 = row[VHI]
        nh = row[HI] + max_disp1(v0, dt, a_max, capd[lane])
        v1 = v0 + a_max * dt
        if m == out.shape[1]:
            out = _grow(out, m)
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
                out = _grow(out, m)
            for c in range(NCOL):
                out[c, m] = row[c]
            out[LANE, m], out[LO, m], out[HI, m] = j, 0.0, min(reach, length[j])
            out[VHI, m], out[OPEN, m] = min(v1, cap[j]), 0.0
            for q in range(int(row[NANC])):
                out[A0 + q, m] = row[A0 + q] - off
            m += 1
            if reach > length[j]:
                if sp + succ_off[j + 1] - succ_off[j] > st_lane.shape[0]:
                    raise ValueError("hidden-set overflow search too deep (a cycle of tiny lanes?)")
                for e in range(succ_off[j], succ_off[j + 1]):
                    st_lane[sp], st_off[sp] = succ[e], off + length[j]
                    sp += 1
    return _head(out, m, m)


@njit(cache=True)
def _merge(S, now, stride, a_max, l_min):
    """Sort by (lane, lo) and fuse overlapping shadows of a lane. A member's anchors say
    where its vehicles were at the anchor times (and, since nobody reverses, at any later
    time); the union gets, at every anchor time of any member, the rearmost of the members'
    positions then, and no anchor where some member knows nothing."""
    n = S.shape[1]
    key = np.empty(n)
    for i in range(n):
        key[i] = S[LANE, i] * stride + S[LO, i]
    order = _order(key, n)
    out = np.empty((NCOL, n))
    ts = np.empty(MAXA * n + 1)
    aa = np.empty(MAXA * n + 1)
    m, c0 = np.int64(0), np.int64(0)
    while c0 < n:
        first = order[c0]
        lane, hi = S[LANE, first], S[HI, first]
        c1 = c0 + 1
        while c1 < n and S[LANE, order[c1]] == lane and S[LO, order[c1]] <= hi:
            hi = max(hi, S[HI, order[c1]])
            c1 += 1
        _put(out, m, S, first)
        if c1 > c0 + 1:
            k = np.int64(0)
            for x in range(c0, c1):
                X = order[x]
                out[LO, m] = min(out[LO, m], S[LO, X])
                out[VHI, m] = max(out[VHI, m], S[VHI, X])
                out[OPEN, m] = max(out[OPEN, m], S[OPEN, X])
            for x in range(c0, c1):
                for p in range(int(S[NANC, order[x]])):
                    tau = S[T0 + p, order[x]]
                    pos = np.inf
                    for y in range(c0, c1):
                        Y = order[y]
                        best = -np.inf
                        for q in range(int(S[NANC, Y])):
                            if S[T0 + q, Y] <= tau:
                                best = max(best, S[A0 + q, Y])
                        pos = min(pos, best)
                    if pos > -np.inf:
                        ts[k], aa[k] = tau, pos
                        k += 1
            out[HI, m] = hi
            _store_anchors(out, m, ts, aa, k, now, a_max, l_min)
        m += 1
        c0 = c1
    return _head(out, m, m)


@njit(cache=True)
def _emit_piece(out, m, S, i, lo, hi, cut, now, a_max, l_min):
    if m == out.shape[1]:
        out = _grow(out, m)
    _put(out, m, S, i)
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
        _store_anchors(out, m, ts, aa, n + 1, now, a_max, l_min)
    return out, m + 1


@njit(cache=True)
def _subtract(S, now, vis_off, vis_lo, vis_hi, a_max, l_min):
    n = S.shape[1]
    out = np.empty((NCOL, n + vis_lo.shape[0] + 8))
    m = np.int64(0)
    for i in range(n):
        j = int(S[LANE, i])
        lo, hi = S[LO, i], S[HI, i]
        a0, a1 = vis_off[j], vis_off[j + 1]
        k = _first_end_at_least(vis_hi, a0, a1, lo)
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
    return _head(out, m, m)


@njit(cache=True)
def _tighten(S, now, a_max, l_min):
    for i in range(S.shape[1]):
        if S[OPEN, i] > 0.5:
            continue
        v = S[VHI, i]
        for q in range(int(S[NANC, i])):
            v = min(v, speed_bound1(S[HI, i] - S[A0 + q, i] - l_min, now - S[T0 + q, i], a_max))
        S[VHI, i] = v


@njit(cache=True)
def _drop(S, length, src, sink, succ_off, succ, pred_off, pred, l_min):
    """Remove pieces no vehicle body fits in: the longest chain of hidden pieces through them
    (joined across lane joints, open to the outside at sources and sinks) is <= l_min.
    Longest chains come from a saturating relaxation, so lane-graph cycles are fine."""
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
            _put(out, m, S, i)
            m += 1
    return _head(out, m, m)


@njit(cache=True)
def step_kernel(S, now, dt, observe, vis_off, vis_lo, vis_hi, length, cap, capd, src, sink,
                succ_off, succ, pred_off, pred, stride, a_max, l_min):
    """Propagate by ``dt`` (if > 0) to time ``now``, then (if ``observe``) subtract the
    visible intervals, tighten speed bounds and drop pieces that cannot hold a vehicle."""
    if dt > 0.0:
        W = _merge(_propagate(S, dt, length, cap, capd, src, succ_off, succ, a_max), now, stride, a_max, l_min)
    else:
        W = _head(S, S.shape[1], S.shape[1])  # the caller's array is read-only
    if observe:
        W = _subtract(W, now, vis_off, vis_lo, vis_hi, a_max, l_min)
    _tighten(W, now, a_max, l_min)
    return _drop(W, length, src, sink, succ_off, succ, pred_off, pred, l_min)


@njit(cache=True)
def observe_step_kernel(S, t, dt, a_off, a_lo, a_hi, b_off, b_lo, b_hi, length, cap, capd, src, sink,
                        succ_off, succ, pred_off, pred, stride, a_max, l_min):
    """``step_kernel`` twice: observe intervals a at time t, then propagate by dt and observe
    intervals b (one call where a planner node needs both)."""
    W = step_kernel(S, t, 0.0, True, a_off, a_lo, a_hi, length, cap, capd, src, sink,
                    succ_off, succ, pred_off, pred, stride, a_max, l_min)
    return step_kernel(W, t + dt, dt, True, b_off, b_lo, b_hi, length, cap, capd, src, sink,
                       succ_off, succ, pred_off, pred, stride, a_max, l_min)


@njit(cache=True)
def intervals_from_mask(lane, s, mask, K):
    """Runs of visible samples -> CSR closed intervals. Samples sorted by (lane, s)."""
    n = lane.shape[0]
    lo = np.empty(n)
    hi = np.empty(n)
    owner = np.empty(n, np.int64)
    m = np.int64(0)
    i = 0
    while i < n:
        if not mask[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and mask[j + 1] and lane[j + 1] == lane[i]:
            j += 1
        lo[m], hi[m], owner[m] = s[i], s[j], lane[i]
        m += 1
        i = j + 1
    off = np.zeros(K + 1, np.int64)
    for q in range(m):
        off[owner[q] + 1] += 1
    for k in range(K):
        off[k + 1] += off[k]
    return off, _first(lo, m), _first(hi, m)


@njit(cache=True)
def pack_intervals(lanes, counts, iv, K):
    """Closed intervals ``iv`` (M, 2), the first ``counts[0]`` of lane ``lanes[0]`` and so
    on, in any order -> CSR, sorted and fused per lane. A non-finite or reversed interval
    of lane ``j`` is reported as ``off[0] = -(j + 1)``."""
    n = iv.shape[0]
    owner = np.empty(n, np.int64)
    p = 0
    for q in range(lanes.shape[0]):
        for _ in range(counts[q]):
            owner[p] = lanes[q]
            p += 1
    big = 1.0
    for i in range(n):
        if not (np.isfinite(iv[i, 0]) and np.isfinite(iv[i, 1]) and iv[i, 0] <= iv[i, 1]):
            bad = np.zeros(K + 1, np.int64)
            bad[0] = -(owner[i] + 1)
            return bad, np.zeros(0), np.zeros(0)
        big = max(big, 2.0 * abs(iv[i, 0]) + 1.0)
    key = np.empty(n)
    for i in range(n):
        key[i] = owner[i] * big + iv[i, 0]
    order = _order(key, n)
    olo = np.empty(n)
    ohi = np.empty(n)
    own = np.empty(n, np.int64)
    m = np.int64(0)
    for i in order:
        if m > 0 and own[m - 1] == owner[i] and iv[i, 0] <= ohi[m - 1]:
            ohi[m - 1] = max(ohi[m - 1], iv[i, 1])
        else:
            olo[m], ohi[m], own[m] = iv[i, 0], iv[i, 1], owner[i]
            m += 1
    off = np.zeros(K + 1, np.int64)
    for q in range(m):
        off[own[q] + 1] += 1
    for k in range(K):
        off[k + 1] += off[k]
    return off, _first(olo, m), _first(ohi, m)
