"""numba kernel: are ego poses clear of forward-reachable shadows? (The FRS baseline's inner
loop.) Reference: ``frs.poses_clear_reference`` with the occupancy tables' Python lookup."""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def poses_clear(gridv, LO, HI, off, i0, nw, ps, pl, ppsi, ptick, tick_off, sh_lane, sh_lo, sh_hi):
    """True iff no pose's lane occupancy meets a shadow of its own tick.

    A pose outside the route grid counts as not clear (it cannot be verified).
    """
    s0, ds, l0, dl, psi_max = gridv[0], gridv[1], gridv[2], gridv[3], gridv[4]
    n_s, n_l, n_psi = int(gridv[5]), int(gridv[6]), int(gridv[7])
    w = 2.0 * psi_max / n_psi
    for q in range(ps.shape[0]):
        i = int(math.floor((ps[q] - s0) / ds))
        j = int(math.floor((pl[q] - l0) / dl))
        if i < 0 or i >= n_s or j < 0 or j >= n_l or abs(ppsi[q]) > psi_max:
            return False
        k = min(int(math.floor((ppsi[q] + psi_max) / w)), n_psi - 1)
        t = ptick[q]
        for m in range(tick_off[t], tick_off[t + 1]):
            lane = sh_lane[m]
            if nw[lane] == 0 or i < i0[lane] or i >= i0[lane] + nw[lane]:
                continue
            row = off[lane] + i - i0[lane]
            lo = LO[0, row, j, k]
            hi = HI[0, row, j, k]
            if lo <= hi and lo <= sh_hi[m] and hi >= sh_lo[m]:
                return False
    return True
