"""Angular and distance culling for the visibility kernel (numba, plain arrays).

Every polygon (occluder or terrain primitive) is reduced, per sensor position, to the
range of angular bins its bearings cover and its distance from the sensor; a sight line
can only meet polygons listed in its own bin and nearer than its target. Bins are uniform
in a pseudo-angle (monotone in the bearing, no trigonometry per point). Extents are padded
by 1e-9 rad so that rounding can only add candidates, never drop one.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from occsim.perception.kernels.layout import XMAX, XMIN, YMAX, YMIN

_PAD_RAD = 1e-9
_FULL_SPAN = math.pi - 1e-6  # a polygon spanning more may surround the sensor: all bins


@njit(cache=True, error_model="numpy")
def pseudo_angle(dx: float, dy: float) -> float:
    """A value in [0, 4] increasing with atan2(dy, dx) taken in [0, 2 pi); (dx, dy) != 0."""
    if dy >= 0.0:
        if dx >= 0.0:
            return dy / (dx + dy)
        return 1.0 - dx / (dy - dx)
    if dx < 0.0:
        return 2.0 - dy / (-dx - dy)
    return 3.0 + dx / (dx - dy)


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def angle_bin(pa: float, nbins: int) -> int:
    b = int(pa * (nbins * 0.25))
    return nbins - 1 if b >= nbins else b


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def extent(ux, uy, a, b, nbins):
    """Bins b0..b1 (wrapping past nbins-1) holding every bearing of polygon a..b-1 seen
    from the sensor (vertex offsets ux, uy), and the distance from the sensor to the
    polygon's boundary [m] (0 when the polygon may surround the sensor)."""
    full = False
    d2min = np.inf
    phi = math.atan2(uy[a], ux[a])
    lo = phi
    hi = phi
    for i in range(a, b):
        j = i + 1 if i + 1 < b else a
        if (ux[i] == 0.0 and uy[i] == 0.0) or (ux[j] == 0.0 and uy[j] == 0.0):
            full = True
        # an edge not through the sensor sweeps its bearings monotonically over less than
        # pi, so the cumulative angles bound all bearings of the polygon
        phi += math.atan2(ux[i] * uy[j] - uy[i] * ux[j], ux[i] * ux[j] + uy[i] * uy[j])
        lo = min(lo, phi)
        hi = max(hi, phi)
        ex = ux[j] - ux[i]
        ey = uy[j] - uy[i]
        ee = ex * ex + ey * ey
        t = 0.0 if ee == 0.0 else min(1.0, max(0.0, -(ux[i] * ex + uy[i] * ey) / ee))
        px = ux[i] + t * ex
        py = uy[i] + t * ey
        d2min = min(d2min, px * px + py * py)
    if full or hi - lo >= _FULL_SPAN:
        return 0, nbins - 1, 0.0
    lo -= _PAD_RAD
    hi += _PAD_RAD
    b0 = angle_bin(pseudo_angle(math.cos(lo), math.sin(lo)), nbins)
    b1 = angle_bin(pseudo_angle(math.cos(hi), math.sin(hi)), nbins)
    return b0, b1, math.sqrt(d2min)


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def near_limit2(dmin: float) -> float:
    """Squared distance below which a target cannot be behind or inside the polygon,
    shrunk so that rounding in ``dmin`` cannot cull a real candidate."""
    dl = max(dmin * (1.0 - 1e-9) - 1e-9, 0.0)
    return dl * dl


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def candidate_bins(b0, b1, dlim2, nbins):
    """Compressed rows: for each bin, the polygons whose extent covers it (b1 < 0: none),
    nearest first (a point hidden by a near polygon then skips the others cheaply)."""
    boff = np.zeros(nbins + 1, dtype=np.int64)
    for k in range(b0.shape[0]):
        if b1[k] < 0:
            continue
        last = b1[k] if b1[k] >= b0[k] else b1[k] + nbins
        for bb in range(b0[k], last + 1):
            boff[bb % nbins + 1] += 1
    for q in range(nbins):
        boff[q + 1] += boff[q]
    fill = np.empty(nbins, dtype=np.int64)
    for q in range(nbins):
        fill[q] = boff[q]
    cand = np.empty(boff[nbins], dtype=np.int64)
    for k in np.argsort(dlim2):
        if b1[k] < 0:
            continue
        last = b1[k] if b1[k] >= b0[k] else b1[k] + nbins
        for bb in range(b0[k], last + 1):
            q = bb % nbins
            cand[fill[q]] = k
            fill[q] += 1
    return boff, cand


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def box_bins(sx, sy, x0, y0, x1, y1, nbins):
    """Bins b0..b1 (wrapping) covering every bearing of the box [x0, x1] x [y0, y1], or
    (0, nbins - 1) when the sensor is in or next to the box. Scalars only: called per block
    in the hot loop, where array arguments would cost reference counting."""
    if x0 - 1e-6 <= sx <= x1 + 1e-6 and y0 - 1e-6 <= sy <= y1 + 1e-6:
        return 0, nbins - 1
    # a box seen from outside spans less than pi (2 pseudo-angle units): unwrap the
    # corners' pseudo-angles around the first one
    ref = pseudo_angle(x0 - sx, y0 - sy)
    lo = 0.0
    hi = 0.0
    for cx, cy in ((x1, y0), (x1, y1), (x0, y1)):
        d = pseudo_angle(cx - sx, cy - sy) - ref
        if d > 2.0:
            d -= 4.0
        elif d < -2.0:
            d += 4.0
        lo = min(lo, d)
        hi = max(hi, d)
    a = ref + lo - 1e-9
    b = ref + hi + 1e-9
    if a < 0.0:
        a += 4.0
    if b >= 4.0:
        b -= 4.0
    return angle_bin(a, nbins), angle_bin(b, nbins)


@njit(cache=True, error_model="numpy")
def block_boxes(pts, block_size):
    """(B, 4) xmin, ymin, xmax, ymax of each run of ``block_size`` consecutive points."""
    n = pts.shape[0]
    nbk = (n + block_size - 1) // block_size
    out = np.empty((nbk, 4))
    for k in range(nbk):
        i0 = k * block_size
        i1 = min(n, i0 + block_size)
        out[k, XMIN] = pts[i0:i1, 0].min()
        out[k, YMIN] = pts[i0:i1, 1].min()
        out[k, XMAX] = pts[i0:i1, 0].max()
        out[k, YMAX] = pts[i0:i1, 1].max()
    return out


@njit(cache=True, error_model="numpy", no_cpython_wrapper=True)
def front_chain(esign, a, b, chain, c0) -> int:
    """Write the vertex indices of the run of edges facing the sensor (esign < 0) of a
    strictly convex counter-clockwise polygon a..b-1 into chain[c0:], in polygon order
    (bearings decreasing); return the end of what was written (c0 if the sensor is not
    outside)."""
    start = -1
    for i in range(a, b):
        prev = i - 1 if i > a else b - 1
        if esign[i] < 0 and esign[prev] >= 0:
            start = i
            break
    if start < 0:
        return c0
    chain[c0] = start
    c = c0 + 1
    e = start
    for _ in range(b - a):
        if esign[e] >= 0:
            break
        e = e + 1 if e + 1 < b else a
        chain[c] = e
        c += 1
    return c
