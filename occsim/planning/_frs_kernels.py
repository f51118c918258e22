"""numba kernel: are ego poses clear of forward-reachable shadows? (The FRS baseline's inner
loop.) Reference: ``frs.poses_clear_reference`` with the occupancy tables' Python lookup."""

from __future__ import annotations

import math

from numba import njit, types
from numba.experimental import structref

# One search's route grid, occupancy tables and per-tick shadows, as one StructRef argument
# (built once per search; a pose check then unboxes one pointer instead of fourteen arrays).
FRS_FIELDS = (
    "s0", "ds", "l0", "dl",  # route grid origin and cell size in s and l [m]
    "psi_max",  # [rad] heading half-range of the grid
    "n_s", "n_l", "n_psi",  # cell counts
    "LO", "HI", "off", "i0", "nw",  # occupancy tables (``OccupancyTables``)
    "tick_off",  # (T+2,) tick t owns shadows tick_off[t]:tick_off[t+1]
    "sh_lane", "sh_lo", "sh_hi",  # the shadows: lane index, rear and front [m]
)


@structref.register
class FrsSceneType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class FrsScene(structref.StructRefProxy):
    """The FRS pose check's per-search data as one kernel argument (fields: ``FRS_FIELDS``)."""


structref.define_proxy(FrsScene, FrsSceneType, list(FRS_FIELDS))


@njit(cache=True)
def poses_clear(ps, pl, ppsi, ptick, frs):
    """True iff no pose (s ``ps``, l ``pl`` [m], heading ``ppsi`` [rad] at tick ``ptick``)
    has a lane occupancy that meets a shadow of its own tick (``frs``: ``FrsScene``).

    A pose outside the route grid counts as not clear (it cannot be verified).
    """
    s0, ds, l0, dl, psi_max = frs.s0, frs.ds, frs.l0, frs.dl, frs.psi_max
    n_s, n_l, n_psi = int(frs.n_s), int(frs.n_l), int(frs.n_psi)
    LO, HI, off, i0, nw = frs.LO, frs.HI, frs.off, frs.i0, frs.nw
    tick_off, sh_lane, sh_lo, sh_hi = frs.tick_off, frs.sh_lane, frs.sh_lo, frs.sh_hi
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
