"""Visible intervals in CSR form: lane ``j`` owns ``lo[off[j]:off[j+1]]``, ``hi[...]``,
sorted disjoint closed intervals."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.hidden.kernels.columns import first, order


@njit(cache=True)
def _offsets(owner, m, K):
    """CSR offsets (K+1,) of ``m`` intervals owned by lanes ``owner[:m]`` (grouped by lane)."""
    off = np.zeros(K + 1, np.int64)
    for q in range(m):
        off[owner[q] + 1] += 1
    for k in range(K):
        off[k + 1] += off[k]
    return off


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
    return _offsets(owner, m, K), first(lo, m), first(hi, m)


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
    idx = order(key, n)
    olo = np.empty(n)
    ohi = np.empty(n)
    own = np.empty(n, np.int64)
    m = np.int64(0)
    for i in idx:
        if m > 0 and own[m - 1] == owner[i] and iv[i, 0] <= ohi[m - 1]:
            ohi[m - 1] = max(ohi[m - 1], iv[i, 1])
        else:
            olo[m], ohi[m], own[m] = iv[i, 0], iv[i, 1], owner[i]
            m += 1
    return _offsets(own, m, K), first(olo, m), first(ohi, m)
