"""Vehicle boxes appended to the occluder arrays (one kernel call per tick or planner node)."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.perception.kernels.layout import BOX_COLS, XMAX, XMIN, YMAX, YMIN

CORNERS = 4  # vertices of a vehicle box


@njit(cache=True, error_model="numpy")
def append_boxes(occ, x, y, yaw, length, width, min_size):
    """The arrays of occluders ``occ`` (``OccluderArrays``) with N centre-based boxes appended
    (corners counter-clockwise from the rear right, as ``occluders.vehicle_corners``
    computes them), as a tuple in ``OccluderArrays`` order."""
    xy, off, veh, convex, bbox = occ.xy, occ.off, occ.veh, occ.convex, occ.box
    n = x.shape[0]
    for k in range(n):
        if not (length[k] >= min_size and width[k] >= min_size):
            raise ValueError("vehicle length and width must be at least 1 mm")
    v0 = xy.shape[0]
    p0 = off.shape[0] - 1
    # explicit loops rather than slice assignment: the same speed, a fraction of the compile time
    nxy = np.empty((v0 + CORNERS * n, 2))
    for i in range(v0):
        nxy[i, 0] = xy[i, 0]
        nxy[i, 1] = xy[i, 1]
    noff = np.empty(p0 + n + 1, dtype=np.int64)
    for i in range(p0 + 1):
        noff[i] = off[i]
    nveh = np.ones(p0 + n, dtype=np.bool_)
    nconv = np.ones(p0 + n, dtype=np.bool_)
    nbox = np.empty((p0 + n, BOX_COLS))
    for i in range(p0):
        nveh[i] = veh[i]
        nconv[i] = convex[i]
        for j in range(BOX_COLS):
            nbox[i, j] = bbox[i, j]
    for k in range(n):
        c, s = np.cos(yaw[k]), np.sin(yaw[k])
        hl, hw = 0.5 * length[k], 0.5 * width[k]
        base = v0 + CORNERS * k
        for m in range(CORNERS):
            dx = hl if m == 1 or m == 2 else -hl
            dy = hw if m >= 2 else -hw
            nxy[base + m, 0] = x[k] + c * dx - s * dy
            nxy[base + m, 1] = y[k] + s * dx + c * dy
        noff[p0 + k + 1] = base + CORNERS
        nbox[p0 + k, XMIN] = min(nxy[base, 0], nxy[base + 1, 0], nxy[base + 2, 0], nxy[base + 3, 0])
        nbox[p0 + k, YMIN] = min(nxy[base, 1], nxy[base + 1, 1], nxy[base + 2, 1], nxy[base + 3, 1])
        nbox[p0 + k, XMAX] = max(nxy[base, 0], nxy[base + 1, 0], nxy[base + 2, 0], nxy[base + 3, 0])
        nbox[p0 + k, YMAX] = max(nxy[base, 1], nxy[base + 1, 1], nxy[base + 2, 1], nxy[base + 3, 1])
    return nxy, noff, nveh, nconv, nbox
