"""The invariant safe set Ω (InvSafeState): a valid cell of the Ω table, a stopping path
inside its valid run, and a safe gap to every observed leader of the own-lane slot."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.game.kernels.context import (G_DL, G_DS, G_L0, G_NL, G_NS, G_S0, P_A_MIN, P_D_LEAD, P_HL,
                                         P_LEAD_MARGIN, P_VLAT_EPS, cell, route_coords)


@njit(cache=True)
def safe_follow_gap(ve, vl, de, dl):
    """Smallest bumper gap for which an ego braking at ``de`` behind a leader braking at ``dl``
    (both from now) never touches it [m]. ``dl = 0``: a leader that never brakes (ODD
    d_obs = 0)."""
    te = ve / de
    tl = vl / dl if dl > 0.0 else np.inf
    ts = te
    if abs(de - dl) > 1e-12 and (ve - vl) / (de - dl) > 0.0:
        ts = (ve - vl) / (de - dl)
    need = 0.0
    for q in range(3):
        t = te if q == 0 else (tl if q == 1 else ts)
        if t == np.inf:
            continue
        xe = ve * t - 0.5 * de * t * t if t < te else ve * ve / (2 * de)
        xl = vl * t - 0.5 * dl * t * t if t < tl else vl * vl / (2 * dl)
        need = max(need, xe - xl)
    return need


@njit(cache=True, inline="always")
def omega_core(C, o, s, l, v, vl, OS, OK, n):
    """Ω at (s, l, v, vl) given the observed vehicles' route arc lengths OS[n] (valid where
    OK[n]): in a valid cell, stopping path inside the valid run, safe gap to every leader of
    the slot. Returns the own-lane slot, or -1 when not in Ω."""
    fp = C.fp
    g = C.grid
    i = cell(s, g[G_S0], g[G_DS], int(g[G_NS]))
    j = cell(l, g[G_L0], g[G_DL], int(g[G_NL]))
    slot = -1
    if abs(vl) <= fp[P_VLAT_EPS] and i >= 0 and j >= 0 and C.om_valid[i, j] == 1:
        if s + v * v / (-2.0 * fp[P_A_MIN]) <= C.om_run[i, j]:
            slot = C.om_slot[i, j]
            hl = fp[P_HL]
            for q in range(o.lane.shape[0]):
                k = o.lane[q]
                if k < 0 or C.lane_slot[k] != slot or not OK[n, q]:
                    continue
                so = OS[n, q]
                if so + 0.5 * o.length[q] <= s - hl:
                    continue  # behind: a follower
                gap = so - 0.5 * o.length[q] - (s + hl)
                if gap < safe_follow_gap(v, o.v[q], -fp[P_A_MIN], fp[P_D_LEAD]) + fp[P_LEAD_MARGIN]:
                    slot = -1
                    break
    return slot


@njit(cache=True)
def omega_ok(C, o, s, l, v, vl, t):
    """InvSafeState at Frenet state (s, l, v, vl), ``t`` seconds after the ego's snapshot.
    Returns (in Ω, own-lane slot)."""
    nq = o.lane.shape[0]
    os_t = np.zeros((1, nq))
    ok_t = np.zeros((1, nq), dtype=np.bool_)
    for q in range(nq):
        if o.lane[q] >= 0:
            s_, _, ok = route_coords(C, o.lane[q], o.s[q] + o.v[q] * (t + o.dt))
            os_t[0, q] = s_
            ok_t[0, q] = ok
    slot = omega_core(C, o, s, l, v, vl, os_t, ok_t, 0)
    return slot >= 0, slot
