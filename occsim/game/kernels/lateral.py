"""Timing of a lateral move: its shortest duration within the lateral-acceleration and heading
bounds, and how long it must wait to keep clear of the observed vehicles in the target lane."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from occsim.game.kernels.context import (P_A_LAT, P_DT, P_HL, P_HORIZON, P_HW, P_LAT_MARGIN, P_LON_MARGIN,
                                         P_TAN_PSI, P_V_CAP, P_VLAT_EPS)
from occsim.game.kernels.kinematics import hermite_unit_inv, lat_hermite, lon_floor
from occsim.game.kernels.records import (MF_A_EFF, MF_DELAY, MF_L_TARGET, MF_T_LAT, MF_V_FLOOR, RF_L, RF_S,
                                         RF_VLAT, RF_VLON)

INF = np.inf


@njit(cache=True)
def lat_duration(C, W, a_eff, vf, vlat0, lt, delay):
    """Shortest duration of the lateral move from the ego state of ``rollout_prepare`` (with
    lateral speed vlat0) to ``lt`` starting at ``delay`` that keeps |a_lat| within the bound
    and the heading deviation within tan(psi_max), or -1."""
    fp = C.fp
    s0 = W.RF[RF_S]
    v0 = W.RF[RF_VLON]
    l0 = W.RF[RF_L]
    A = fp[P_A_LAT]
    dt = fp[P_DT]
    tanp = fp[P_TAN_PSI]
    vcap = fp[P_V_CAP]
    d = lt - l0
    # the accelerations at both ends of the cubic bound T from below (a quadratic in T each)
    T = 0.2
    for c4 in (4.0, 2.0):
        bv = c4 * abs(vlat0)
        T = max(T, (bv + math.sqrt(bv * bv + 24.0 * A * abs(d))) / (2 * A))
    t_stop = INF
    if a_eff < 0.0 and vf <= 0.0:
        t_stop = v0 / -a_eff
    tmax = fp[P_HORIZON] * dt
    result = -1.0
    while T <= tmax and delay + T <= t_stop + 1e-9:
        ok = True
        n0 = int(math.ceil(delay / dt - 1e-9))
        n1 = int(math.ceil((delay + T) / dt + 1e-9))
        for n in range(n0, n1 + 1):
            t = n * dt
            if n == n1:
                t = delay + T
            _, v = lon_floor(s0, v0, a_eff, vcap, vf, t)
            _, vy = lat_hermite(l0, vlat0, lt, delay, T, t)
            if abs(vy) > tanp * v + 1e-9:
                ok = False
                break
        if ok:
            result = T
            break
        T *= 1.08
    return result


@njit(cache=True)
def delay_needed(C, o, W, a_eff, vf, lt, T, band_half, tan_psi):
    """Earliest start of a lateral move to ``lt`` that keeps clear, in the Frenet frame, of the
    observed vehicles in the target lane (the rollout's exact collision check follows);
    ``tan_psi`` bounds the heading deviation during the move."""
    fp = C.fp
    OS = W.OS
    OL = W.OL
    OK = W.OK
    OSB = W.OSB
    OKB = W.OKB
    olen = o.length
    owid = o.width
    s0 = W.RF[RF_S]
    v0 = W.RF[RF_VLON]
    l0 = W.RF[RF_L]
    dt = fp[P_DT]
    hl = fp[P_HL]
    hw = fp[P_HW]
    sp = math.sqrt(tan_psi ** 2 / (1 + tan_psi ** 2))
    h_lon = hl + hw * sp
    h_lat = hl * sp + hw
    sign = 1.0 if lt > l0 else -1.0
    need = 0.0
    nq = olen.shape[0]
    H = int(fp[P_HORIZON])
    for n in range(H + 1):
        t = n * dt
        se, ve = lon_floor(s0, v0, a_eff, fp[P_V_CAP], vf, t)
        for q in range(nq):
            if not OK[n, q] or abs(OL[n, q] - lt) > band_half:
                continue
            # the vehicle may be anywhere from its nearest (braking at d_obs) to its furthest
            # (constant speed) position; the exact check sweeps each box over a step: the one
            # behind gains a step's travel
            s_near = OSB[n, q] if OKB[n, q] else OS[n, q]
            if se < s_near:
                gap, vb = s_near - se, ve
            elif se > OS[n, q]:
                gap = se - OS[n, q]
                vb = abs(OS[n + 1, q] - OS[n, q]) / dt if n < H and OK[n + 1, q] else 0.0
            else:
                gap, vb = 0.0, 0.0
            if gap >= h_lon + 0.5 * olen[q] + fp[P_LON_MARGIN] + vb * dt + 0.1:
                continue
            if sign < 0:
                req = OL[n, q] + 0.5 * owid[q] + fp[P_LAT_MARGIN] + h_lat
                frac = (l0 - req) / (l0 - lt)
            else:
                req = OL[n, q] - 0.5 * owid[q] - fp[P_LAT_MARGIN] - h_lat
                frac = (req - l0) / (lt - l0)
            if frac >= 1.0:
                continue
            # frac < 0: the start offset itself is too close by the heading-inflated margins,
            # so the move may only start once the vehicle is passed
            need = max(need, t - T * hermite_unit_inv(max(frac, 0.0)))
    return need


@njit(cache=True, inline="always")
def v_lat_start(C, W):
    """Lateral speed a move starts from: below eps it is taken as zero so that the move may
    wait [m/s]."""
    vlat0 = W.RF[RF_VLAT]
    return vlat0 if abs(vlat0) > C.fp[P_VLAT_EPS] else 0.0


@njit(cache=True, inline="always")
def time_lateral_move(C, o, W, r):
    """Duration and wait of manoeuvre r's lateral move into W.mf[r]: the shortest duration
    within the bounds, started late enough to keep clear of the observed vehicles in the
    target lane (a moving start cannot wait). False when no duration keeps the heading bound."""
    fp = C.fp
    dt = fp[P_DT]
    s0 = W.RF[RF_S]
    l0 = W.RF[RF_L]
    vlon0 = W.RF[RF_VLON]
    a_eff = W.mf[r, MF_A_EFF]
    lt = W.mf[r, MF_L_TARGET]
    vf = W.mf[r, MF_V_FLOOR]
    half = W.TGH[r // C.acc.shape[0]]
    vl0 = v_lat_start(C, W)
    delay = 0.0
    T = 0.0
    for _ in range(6):
        T = lat_duration(C, W, a_eff, vf, vl0, lt, delay)
        if T < 0.0 or abs(W.RF[RF_VLAT]) > fp[P_VLAT_EPS]:
            break
        # heading bound of this move: peak lateral speed 1.5|d|/T over the slowest speed
        _, va = lon_floor(s0, vlon0, a_eff, fp[P_V_CAP], vf, delay)
        _, vb = lon_floor(s0, vlon0, a_eff, fp[P_V_CAP], vf, delay + T)
        tpk = min(fp[P_TAN_PSI], 1.5 * abs(lt - l0) / T / max(min(va, vb), 1e-3))
        dn = delay_needed(C, o, W, a_eff, vf, lt, T, half, tpk)
        dn = math.ceil(dn / dt - 1e-9) * dt
        if dn <= delay + 1e-9:
            break
        delay = dn
    if T < 0.0:
        return False
    W.mf[r, MF_DELAY] = delay
    W.mf[r, MF_T_LAT] = T
    return True
