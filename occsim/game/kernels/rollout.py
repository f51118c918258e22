"""The manoeuvre family rolled out into the workspace: longitudinal profile times lateral
target, until the first state in Ω, then the Ω policy (a full stop in the lane), rejected
when it leaves the road or the grid, exceeds the heading bound, touches an observed vehicle or
misses Ω within the horizon (see ``manoeuvres`` for the family)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from occsim.game.kernels.collision import hits_observed
from occsim.game.kernels.context import (G_DL, G_DS, G_L0, G_NL, G_NS, G_S0, P_A_LAT, P_A_MAX, P_A_MIN, P_A_TOT,
                                         P_D_OBS,
                                         P_DT, P_HL, P_HORIZON, P_HW, P_ROAD_TOL, P_TAN_PSI, P_V_CAP, P_VLAT_EPS,
                                         cell, route_coords)
from occsim.game.kernels.kinematics import lat_hermite, lon_const, lon_floor, psi_of
from occsim.game.kernels.lateral import time_lateral_move, v_lat_start
from occsim.game.kernels.omega import omega_core
from occsim.game.kernels.reach import dmin_
from occsim.game.kernels.records import (MAX_TARGETS, MF_A_EFF, MF_DELAY, MF_L_TARGET, MF_T_LAT, MF_V_FLOOR,
                                         MI_ACCEL, MI_LATERAL, MI_N_STEPS, MI_OMEGA_STEP, MI_SLOT, MI_STATUS,
                                         RF_L, RF_S, RF_VLAT, RF_VLON, RI_CELL, RI_POSES, ST_COLLISION,
                                         ST_DUPLICATE, ST_FEASIBLE, ST_HEADING, ST_NO_OMEGA, ST_OFF_ROAD,
                                         ST_PENDING)


@njit(cache=True)
def rollout_kernel(C, o, s0, l0, vlon0, vlat0, W):
    """Roll out the manoeuvre family from the ego state into the workspace W.

    W.S/L/VLON/VLAT[m, n] hold the states at n*dt; W.mi[m] (columns MI_*: status, n_steps,
    omega_step, accel index, lateral flag, omega slot); W.mf[m] (columns MF_*: a_eff,
    l_target, delay, T_lat, v_floor).
    Returns the number of rollouts.
    """
    m = rollout_prepare(C, o, s0, l0, vlon0, vlat0, W)
    for r in range(m):
        rollout_one(C, o, W, r)
    return m




@njit(cache=True)
def rollout_prepare(C, o, s0, l0, vlon0, vlat0, W):
    """What every rollout from this ego state shares, into W: the lateral targets (the centre
    of the lane the ego is in, then every own-direction lane) and the observed vehicles' route
    coordinates at every step. Every rollout is left pending (``rollout_one`` computes it, so
    PlanSafe can roll out only the manoeuvres it tries). Returns the number of rollouts."""
    N = W.S.shape[1]
    nq = o.lane.shape[0]
    if W.OS.shape[1] < nq:
        # the pose tables grow to the most observed vehicles seen (reused across calls)
        W.OS = np.zeros((N, nq))
        W.OL = np.zeros((N, nq))
        W.OK = np.zeros((N, nq), dtype=np.bool_)
        W.OX = np.zeros((N, nq))
        W.OY = np.zeros((N, nq))
        W.OH = np.zeros((N, nq))
        W.OC = np.zeros((N, nq))
        W.OSN = np.zeros((N, nq))
        W.OSB = np.zeros((N, nq))
        W.OKB = np.zeros((N, nq), dtype=np.bool_)
        W.OXB = np.zeros((N, nq))
        W.OYB = np.zeros((N, nq))
        W.OHB = np.zeros((N, nq))
        W.OCB = np.zeros((N, nq))
        W.OSNB = np.zeros((N, nq))
    # observed vehicles: route coordinates at every step of both ends of their prediction
    # (O*: constant speed, the furthest; O*B: braking at d_obs, the nearest), once per call
    # (poses on demand)
    dt = C.fp[P_DT]
    d_obs = C.fp[P_D_OBS]
    for n in range(N):
        tau = n * dt + o.dt
        for q in range(nq):
            k = o.lane[q]
            if k >= 0:
                sq, lq, okq = route_coords(C, k, o.s[q] + o.v[q] * tau)
                W.OS[n, q] = sq
                W.OL[n, q] = lq
                W.OK[n, q] = okq
                sq, _, okq = route_coords(C, k, o.s[q] + dmin_(o.v[q], tau, d_obs))
                W.OSB[n, q] = sq
                W.OKB[n, q] = okq
            else:
                W.OS[n, q] = 0.0
                W.OL[n, q] = 0.0
                W.OK[n, q] = False
                W.OSB[n, q] = 0.0
                W.OKB[n, q] = False
    g = C.grid
    ic = cell(s0, g[G_S0], g[G_DS], int(g[G_NS]))
    nt = lateral_targets(C, W, ic, l0)
    m = nt * C.acc.shape[0]
    W.RF[RF_S] = s0
    W.RF[RF_L] = l0
    W.RF[RF_VLON] = vlon0
    W.RF[RF_VLAT] = vlat0
    W.RI[RI_CELL] = ic
    W.RI[RI_POSES] = 0
    for r in range(m):
        W.mi[r, MI_STATUS] = ST_PENDING
    return m


@njit(cache=True, inline="always")
def lateral_targets(C, W, ic, l0):
    """The lateral targets at s-cell ic into W.TG (centre [m]), W.TGO (own direction) and
    W.TGH (band half width [m]): first the lane the ego is in (at offset l0), then every
    other own-direction lane, at most MAX_TARGETS; the offset itself off the grid. Returns
    their number."""
    for q in range(MAX_TARGETS):
        W.TGO[q] = False
        W.TGH[q] = 1.0
    nt = 0
    if ic >= 0:
        for b in range(C.n_band[ic]):
            if nt == 0 and abs(l0 - C.band_c[ic, b]) <= C.band_h[ic, b]:
                W.TG[0] = C.band_c[ic, b]
                W.TGO[0] = C.band_own[ic, b] == 1
                W.TGH[0] = C.band_h[ic, b]
                nt = 1
        for b in range(C.n_band[ic]):
            if C.band_own[ic, b] == 1:
                dup = False
                for q in range(nt):
                    if abs(W.TG[q] - C.band_c[ic, b]) < 1e-6:
                        dup = True
                if not dup and nt < MAX_TARGETS:
                    W.TG[nt] = C.band_c[ic, b]
                    W.TGO[nt] = True
                    W.TGH[nt] = C.band_h[ic, b]
                    nt += 1
    if nt == 0:
        W.TG[0] = l0
        nt = 1
    return nt


@njit(cache=True)
def rollout_one(C, o, W, r):
    """Roll out manoeuvre r (lateral target r // n_acc, acceleration r % n_acc) after
    ``rollout_prepare``. A manoeuvre already in Ω at its start is a duplicate of an earlier
    such manoeuvre already rolled out, if any (the same 'brake now in the lane' trajectory)."""
    own = start_record(C, W, r)
    if W.RI[RI_CELL] < 0:
        W.mi[r, MI_STATUS] = ST_OFF_ROAD
        return
    if not own:
        W.mi[r, MI_STATUS] = ST_NO_OMEGA  # a lane of the wrong direction never holds Omega
        return
    if W.mi[r, MI_LATERAL] == 1 and not time_lateral_move(C, o, W, r):
        W.mi[r, MI_STATUS] = ST_HEADING
        return
    n_om, slot = roll_to_omega(C, o, W, r)
    if n_om < 0:
        return
    if n_om == 0 and copy_duplicate(W, r, slot):
        return
    n_steps = append_omega_policy(C, W, r, n_om)
    W.mi[r, MI_N_STEPS] = n_steps
    W.mi[r, MI_OMEGA_STEP] = n_om
    W.mi[r, MI_SLOT] = slot
    if o.lane.shape[0] > 0 and hits_observed(C, o, W, r, n_om, n_steps, slot):
        W.mi[r, MI_STATUS] = ST_COLLISION


@njit(cache=True, inline="always")
def start_record(C, W, r):
    """Write manoeuvre r's records before it is rolled out: feasible so far, its profile (the
    acceleration within the friction circle while moving sideways, a floor speed only then)
    and target, no lateral timing yet. Returns whether its target lane has the ego's
    direction."""
    fp = C.fp
    n_acc = C.acc.shape[0]
    it = r // n_acc
    ia = r % n_acc
    lt = W.TG[it]
    lim = math.sqrt(max(fp[P_A_TOT] ** 2 - fp[P_A_LAT] ** 2, 0.0))
    lateral = abs(lt - W.RF[RF_L]) > 1e-3 or abs(W.RF[RF_VLAT]) > fp[P_VLAT_EPS]
    a_eff = C.acc[ia]
    if lateral:
        a_eff = min(max(a_eff, -lim), lim)
    a_eff = min(max(a_eff, fp[P_A_MIN]), fp[P_A_MAX])
    W.mi[r, MI_STATUS] = ST_FEASIBLE
    W.mi[r, MI_N_STEPS] = 0
    W.mi[r, MI_OMEGA_STEP] = -1
    W.mi[r, MI_ACCEL] = ia
    W.mi[r, MI_LATERAL] = 1 if lateral else 0
    W.mi[r, MI_SLOT] = -1
    # a floor (merge braking) only applies while moving sideways
    W.mf[r, MF_A_EFF] = a_eff
    W.mf[r, MF_L_TARGET] = lt
    W.mf[r, MF_DELAY] = 0.0
    W.mf[r, MF_T_LAT] = 0.0
    W.mf[r, MF_V_FLOOR] = C.acc_floor[ia] if lateral else 0.0
    return W.TGO[it]


@njit(cache=True, inline="always")
def roll_to_omega(C, o, W, r):
    """States of manoeuvre r (as recorded in W.mf[r]) at every step until the first one in Ω.
    Returns (that step, its own-lane slot); (-1, -1) with the status and step count recorded
    when the manoeuvre is rejected first (heading bound, off the road or grid, no Ω in time)."""
    fp = C.fp
    g = C.grid
    dt = fp[P_DT]
    H = int(fp[P_HORIZON])
    vcap = fp[P_V_CAP]
    eps = fp[P_VLAT_EPS]
    hl = fp[P_HL]
    hw = fp[P_HW]
    n_s = int(g[G_NS])
    n_l = int(g[G_NL])
    s0 = W.RF[RF_S]
    l0 = W.RF[RF_L]
    vlon0 = W.RF[RF_VLON]
    vl0 = v_lat_start(C, W)
    lateral = W.mi[r, MI_LATERAL] == 1
    a_eff = W.mf[r, MF_A_EFF]
    lt = W.mf[r, MF_L_TARGET]
    delay = W.mf[r, MF_DELAY]
    T = W.mf[r, MF_T_LAT]
    vf = W.mf[r, MF_V_FLOOR]
    for n in range(H + 1):
        t = n * dt
        s, v = lon_floor(s0, vlon0, a_eff, vcap, vf, t)
        if lateral:
            l, vl = lat_hermite(l0, vl0, lt, delay, T, t)
        else:
            l = l0
            vl = 0.0
        W.S[r, n] = s
        W.L[r, n] = l
        W.VLON[r, n] = v
        W.VLAT[r, n] = vl
        if abs(vl) > fp[P_TAN_PSI] * v + 1e-9:
            W.mi[r, MI_STATUS] = ST_HEADING
            W.mi[r, MI_N_STEPS] = n + 1
            return -1, -1
        i = cell(s, g[G_S0], g[G_DS], n_s)
        j = cell(l, g[G_L0], g[G_DL], n_l)
        psi = psi_of(vl, v)
        hlat = hl * abs(math.sin(psi)) + hw * math.cos(psi)
        if (i < 0 or j < 0 or l - hlat < C.road_lo[i] - fp[P_ROAD_TOL]
                or l + hlat > C.road_hi[i] + fp[P_ROAD_TOL]):
            W.mi[r, MI_STATUS] = ST_OFF_ROAD
            W.mi[r, MI_N_STEPS] = n + 1
            return -1, -1
        # a manoeuvre still moving switches to its stop only where Ω lies outside every
        # junction area (else driving on through the junction is the escape it stands for);
        # once at rest, any cell of Ω will do (the creep stop line inside a junction)
        if abs(vl) <= eps and (v <= 0.0 or C.om_enter[i, j] == 1):
            sl = omega_core(C, o, s, l, v, vl, W.OS, W.OK, W.OSB, W.OKB, n, n * dt + o.dt)
            if sl >= 0:
                return n, sl
    W.mi[r, MI_STATUS] = ST_NO_OMEGA
    W.mi[r, MI_N_STEPS] = H + 1
    return -1, -1


@njit(cache=True, inline="always")
def copy_duplicate(W, r, slot):
    """Manoeuvre r is in Ω at its start: if an earlier manoeuvre is too, every profile is
    'brake now in the lane', so r copies its trajectory and is marked a duplicate. Returns
    whether it was."""
    for q in range(r):
        if W.mi[q, MI_STATUS] == ST_FEASIBLE and W.mi[q, MI_OMEGA_STEP] == 0:
            W.mi[r, MI_N_STEPS] = W.mi[q, MI_N_STEPS]
            for n in range(W.mi[q, MI_N_STEPS]):
                W.S[r, n] = W.S[q, n]
                W.L[r, n] = W.L[q, n]
                W.VLON[r, n] = W.VLON[q, n]
                W.VLAT[r, n] = W.VLAT[q, n]
            W.mi[r, MI_STATUS] = ST_DUPLICATE
            W.mi[r, MI_OMEGA_STEP] = 0
            W.mi[r, MI_SLOT] = slot
            return True
    return False


@njit(cache=True, inline="always")
def append_omega_policy(C, W, r, n_om):
    """The Ω policy after step n_om: brake to a stop in the lane. Returns the number of
    states of rollout r."""
    fp = C.fp
    N = W.S.shape[1]
    s_om = W.S[r, n_om]
    v_om = W.VLON[r, n_om]
    n = n_om
    while W.VLON[r, n] > 0.0 and n + 1 < N:
        s, v = lon_const(s_om, v_om, fp[P_A_MIN], fp[P_V_CAP], (n + 1 - n_om) * fp[P_DT])
        n += 1
        W.S[r, n] = s
        W.L[r, n] = W.L[r, n_om]
        W.VLON[r, n] = v
        W.VLAT[r, n] = 0.0
    return n + 1


@njit(cache=True, inline="always")
def rollout_status(C, o, W, r):
    """Status of manoeuvre r after ``rollout_prepare``, rolling it out first if pending."""
    if W.mi[r, MI_STATUS] == ST_PENDING:
        rollout_one(C, o, W, r)
    return W.mi[r, MI_STATUS]
