"""Exact geometric predicates on IEEE doubles (numba), after Shewchuk (1997).

The visibility kernel must agree exactly with the shapely reference, including sight lines
that touch an occluder's edge or corner; that needs the sign of a 2x2 determinant to be
exact. ``orient`` evaluates it in floating point with a forward error bound and, when the
bound cannot certify the sign, recomputes it exactly as a sum of twelve doubles (six exact
products, each split into a rounded value and its error) accumulated as a nonoverlapping
expansion. Correctness needs round-to-nearest arithmetic without fused multiply-add
contraction, which is numba's default (no ``fastmath``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

_EPS = 2.0 ** -53
#: Shewchuk's ccwerrboundA: |det - fl(det)| <= bound * (|detleft| + |detright|).
_CCW_ERRBOUND = (3.0 + 16.0 * _EPS) * _EPS
_SPLITTER = 134217729.0  # 2**27 + 1, Dekker's splitter for 53-bit mantissas
_EXPANSION_CAP = 12  # components of the exact determinant: six products, two doubles each


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def _two_sum(a: float, b: float) -> tuple[float, float]:
    """x + y == a + b exactly, x = fl(a + b) (Knuth; no ordering precondition)."""
    x = a + b
    bv = x - a
    av = x - bv
    return x, (a - av) + (b - bv)


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def _split(a: float) -> tuple[float, float]:
    c = _SPLITTER * a
    hi = c - (c - a)
    return hi, a - hi


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def _two_product(a: float, b: float) -> tuple[float, float]:
    """x + y == a * b exactly, x = fl(a * b) (Dekker)."""
    x = a * b
    ahi, alo = _split(a)
    bhi, blo = _split(b)
    err = x - ahi * bhi
    err = err - alo * bhi
    err = err - ahi * blo
    return x, alo * blo - err


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def _grow(e: np.ndarray, n: int, b: float) -> int:
    """Add ``b`` to the nonoverlapping expansion ``e[:n]`` (increasing magnitude), dropping
    zero components; returns the new length (Shewchuk's grow-expansion-zeroelim)."""
    q = b
    k = 0
    for i in range(n):
        q, h = _two_sum(q, e[i])
        if h != 0.0:
            e[k] = h
            k += 1
    if q != 0.0:
        e[k] = q
        k += 1
    return k


@njit(cache=True, error_model="numpy")
def orient_exact(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> int:
    """Exact sign of (a - c) x (b - c), slow path.

    Expanding the products: ax*by - ax*cy - cx*by - ay*bx + ay*cx + cy*bx (the cx*cy terms
    cancel), each product represented exactly by two doubles.
    """
    e = np.empty(_EXPANSION_CAP)
    n = 0
    for u, v, sgn in ((ax, by, 1.0), (ax, cy, -1.0), (cx, by, -1.0),
                      (ay, bx, -1.0), (ay, cx, 1.0), (cy, bx, 1.0)):
        p, err = _two_product(u, v)
        n = _grow(e, n, sgn * p)
        n = _grow(e, n, sgn * err)
    if n == 0:
        return 0
    return 1 if e[n - 1] > 0.0 else -1


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def orient_filtered(acx: float, acy: float, bcx: float, bcy: float,
                    ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> int:
    """Sign of orient(a, b, c) given the rounded differences ``a - c`` and ``b - c``.

    Callers that reuse differences (the sensor is the same point for every sight line)
    pass them precomputed; they must be exactly ``fl(ax - cx)`` etc. for the bound to hold.
    Where the two products have opposite signs the bound is below |det| anyway, so one
    uniform test (few branches, the hot path) covers Shewchuk's cases.
    """
    detleft = acx * bcy
    detright = acy * bcx
    det = detleft - detright
    bound = _CCW_ERRBOUND * (abs(detleft) + abs(detright))
    if det > bound:
        return 1
    if -det > bound:
        return -1
    if bound == 0.0:
        return 0  # both products exactly zero: some difference is exactly zero
    return orient_exact(ax, ay, bx, by, cx, cy)


@njit(cache=True, error_model="numpy")
def orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> int:
    """Exact sign of the orientation of triangle (a, b, c): +1 counter-clockwise, -1
    clockwise, 0 collinear."""
    return orient_filtered(ax - cx, ay - cy, bx - cx, by - cy, ax, ay, bx, by, cx, cy)


@njit(cache=True, error_model="numpy")
def in_closed_polygon(qx, qy, xy, a, b) -> bool:
    """Exact: q inside polygon a..b-1 or on its boundary (crossing number, half-open rule)."""
    inside = False
    for i in range(a, b):
        j = i + 1 if i + 1 < b else a
        xi, yi, xj, yj = xy[i, 0], xy[i, 1], xy[j, 0], xy[j, 1]
        o = orient(xi, yi, xj, yj, qx, qy)
        if o == 0 and min(xi, xj) <= qx <= max(xi, xj) and min(yi, yj) <= qy <= max(yi, yj):
            return True
        if (yi <= qy) != (yj <= qy):
            # the edge crosses q's horizontal line to the right of q iff q is on its left
            # when it goes up, on its right when it goes down
            if (o > 0) == (yj > yi):
                inside = not inside
    return inside
