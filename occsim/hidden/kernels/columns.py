"""Small helpers on shadow-column arrays. (Explicit loops: they compile far faster than
numpy's slicing and sorting machinery, and the inputs are short.)"""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.hidden.kernels.layout import NCOL, SLACK


@njit(cache=True)
def order(key, n):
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
def first_end_at_least(ends, a0, a1, x):
    """First index in ``[a0, a1)`` with ``ends[index] >= x`` (ends sorted), else ``a1``."""
    while a0 < a1:
        mid = (a0 + a1) // 2
        if ends[mid] < x:
            a0 = mid + 1
        else:
            a1 = mid
    return a0


@njit(cache=True)
def head(S, m, size):
    """The first ``m`` columns of ``S`` in a new array of ``size`` columns."""
    out = np.empty((NCOL, size))
    for q in range(m):
        for c in range(NCOL):
            out[c, q] = S[c, q]
    return out


@njit(cache=True)
def first(x, m):
    """The first ``m`` entries of ``x`` in a new array."""
    out = np.empty(m)
    for i in range(m):
        out[i] = x[i]
    return out


@njit(cache=True)
def grow(out, m):
    """``out`` (``m`` columns used) with room for about as many again."""
    return head(out, m, 2 * out.shape[1] + SLACK)


@njit(cache=True)
def put(dst, j, src, i):
    """Copy column ``i`` of ``src`` into column ``j`` of ``dst``."""
    for c in range(NCOL):
        dst[c, j] = src[c, i]
