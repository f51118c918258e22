"""The invariant safe set Ω (InvSafeState): a valid cell of the Ω table, a stopping path
inside its valid run, and a safe gap to every observed leader of the own-lane slot."""

from __future__ import annotations

import numpy as np
from numba import njit

from occsim.game.kernels.context import (G_DL, G_DS, G_L0, G_NL, G_NS, G_S0, P_A_MIN, P_D_LEAD, P_HL,
                                         P_LEAD_MARGIN, P_VLAT_EPS, cell, route_coords)
from occsim.game.kernels.reach import dmin_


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
def omega_core(C, o, s, l, v, vl, OS, OK, OSB, OKB, n, tau):
    """Ω at (s, l, v, vl), ``tau`` after the observation of the observed vehicles, given the
    route arc lengths of both ends of their prediction at row n: OS (constant speed, the
    furthest they can be) and OSB (braking at d_obs since, the nearest), valid where OK / OKB:
    in a valid cell, stopping path inside the valid run, safe gap to every leader of the slot.
    A vehicle is a follower only if even its furthest position is behind the ego; a leader is
    taken at its nearest position and lowest speed, from which it stops soonest (the safe gap
    grows as either falls). Returns the own-lane slot, or -1 when not in Ω."""
    fp = C.fp
    g = C.grid
    i = cell(s, g[G_S0], g[G_DS], int(g[G_NS]))
    j = cell(l, g[G_L0], g[G_DL], int(g[G_NL]))
    slot = -1
    if abs(vl) <= fp[P_VLAT_EPS] and i >= 0 and j >= 0 and C.om_valid[i, j] == 1:
        if s + v * v / (-2.0 * fp[P_A_MIN]) <= C.om_run[i, j]:
            slot = C.om_slot[i, j]
            hl = fp[P_HL]
            d_lead = fp[P_D_LEAD]
            for q in range(o.lane.shape[0]):
                k = o.lane[q]
                if k < 0 or C.lane_slot[k] != slot or not (OK[n, q] or OKB[n, q]):
                    continue
                half = 0.5 * o.length[q]
                if OK[n, q] and OS[n, q] + half <= s - hl:
                    continue  # behind even at constant speed: a follower
                if not OKB[n, q]:
                    # its nearest position is not along the route (it may still be entering
                    # the slot's lane behind the ego's front): no gap can be proven
                    slot = -1
                    break
                gap = OSB[n, q] - half - (s + hl)
                v_low = max(o.v[q] - d_lead * tau, 0.0)
                if gap < safe_follow_gap(v, v_low, -fp[P_A_MIN], d_lead) + fp[P_LEAD_MARGIN]:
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
    osb_t = np.zeros((1, nq))
    okb_t = np.zeros((1, nq), dtype=np.bool_)
    tau = t + o.dt
    for q in range(nq):
        if o.lane[q] >= 0:
            s_, _, ok = route_coords(C, o.lane[q], o.s[q] + o.v[q] * tau)
            os_t[0, q] = s_
            ok_t[0, q] = ok
            s_, _, ok = route_coords(C, o.lane[q], o.s[q] + dmin_(o.v[q], tau, C.fp[P_D_LEAD]))
            osb_t[0, q] = s_
            okb_t[0, q] = ok
    slot = omega_core(C, o, s, l, v, vl, os_t, ok_t, osb_t, okb_t, 0, tau)
    return slot >= 0, slot
