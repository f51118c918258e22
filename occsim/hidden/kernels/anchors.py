"""Keeping a shadow's observation anchors few and useful."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.hidden.kernels.bounds import speed_bound1
from occsim.hidden.kernels.columns import order
from occsim.hidden.kernels.layout import A0, HI, MAXA, NANC, T0


@njit(cache=True)
def store_anchors(S, i, ts, aa, n, now, a_max, l_min):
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
    idx = order(ts, n)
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
