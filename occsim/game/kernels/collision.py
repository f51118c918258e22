"""A rollout against the observed vehicles' predictions: the ego swept over each step as an
oriented box, each observed vehicle over the interval its prediction allows in the step (from
where braking at d_obs since the observation puts it at the step's start to where its constant
speed puts it at the step's end), both grown for the heading change within the step, tested by
separating axes. Vehicles behind the ego in the lane where it stops are followers and are not tested once
the ego is in Ω (the follower rule holds them back)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from occsim.game.kernels.context import P_D_OBS, P_DT, P_HL, P_HW
from occsim.game.kernels.geometry import obb_of_two, obb_overlap, poly_pose
from occsim.game.kernels.kinematics import psi_of
from occsim.game.kernels.reach import dmin_
from occsim.game.kernels.records import RI_POSES


@njit(cache=True, inline="always")
def observed_poses(C, o, W, n_steps):
    """Poses of the observed vehicles at steps up to n_steps, from the first step not computed
    yet (shared by every rollout from the same ego state), at both ends of their prediction:
    constant speed into W.OX/OY/OH/OC/OSN, braking at d_obs into W.OXB/OYB/OHB/OCB/OSNB.
    Along their lane, or straight on at their heading when off the lanes of interest."""
    dt = C.fp[P_DT]
    d_obs = C.fp[P_D_OBS]
    nq = o.lane.shape[0]
    n_pose = W.RI[RI_POSES]
    while n_pose < n_steps:
        tau = n_pose * dt + o.dt
        for q in range(nq):
            k = o.lane[q]
            d_hi = o.v[q] * tau
            d_lo = dmin_(o.v[q], tau, d_obs)
            if k >= 0:
                x, y, h = poly_pose(o.s[q] + d_hi, 0.0, C.lpx, C.lpy, C.lps, C.lvoff[k], C.lvoff[k + 1])
                xb, yb, hb = poly_pose(o.s[q] + d_lo, 0.0, C.lpx, C.lpy, C.lps, C.lvoff[k], C.lvoff[k + 1])
            else:
                c, sn = math.cos(o.yaw[q]), math.sin(o.yaw[q])
                x, y, h = o.x[q] + d_hi * c, o.y[q] + d_hi * sn, o.yaw[q]
                xb, yb, hb = o.x[q] + d_lo * c, o.y[q] + d_lo * sn, o.yaw[q]
            W.OX[n_pose, q] = x
            W.OY[n_pose, q] = y
            W.OH[n_pose, q] = h
            W.OC[n_pose, q] = math.cos(h)
            W.OSN[n_pose, q] = math.sin(h)
            W.OXB[n_pose, q] = xb
            W.OYB[n_pose, q] = yb
            W.OHB[n_pose, q] = hb
            W.OCB[n_pose, q] = math.cos(hb)
            W.OSNB[n_pose, q] = math.sin(hb)
        n_pose += 1
    W.RI[RI_POSES] = n_pose


@njit(cache=True, inline="always")
def ego_poses(C, W, r, n_steps):
    """(x, y, heading, cos, sin) of the ego's footprint centre at each step of rollout r."""
    N = W.S.shape[1]
    EX = np.empty(N)
    EY = np.empty(N)
    EH = np.empty(N)
    EC = np.empty(N)
    ESN = np.empty(N)
    nr = C.rps.shape[0]
    for n in range(n_steps):
        x, y, h = poly_pose(W.S[r, n], W.L[r, n], C.rpx, C.rpy, C.rps, 0, nr)
        EX[n] = x
        EY[n] = y
        hd = h + psi_of(W.VLAT[r, n], W.VLON[r, n])
        EH[n] = hd
        EC[n] = math.cos(hd)
        ESN[n] = math.sin(hd)
    return EX, EY, EH, EC, ESN


@njit(cache=True, inline="always")
def hits_observed(C, o, W, r, n_om, n_steps, slot):
    """Does rollout r (in Ω from step n_om, stopping in own-lane ``slot``) touch an observed
    vehicle's prediction? A vehicle is a follower (not tested from n_om on, the follower rule
    holds it back) only if even its constant-speed position is behind the ego then."""
    observed_poses(C, o, W, n_steps)
    EX, EY, EH, EC, ESN = ego_poses(C, W, r, n_steps)
    hl = C.fp[P_HL]
    hw = C.fp[P_HW]
    rho = math.sqrt(hl * hl + hw * hw)
    s_om = W.S[r, n_om]
    # read for every step and vehicle below: held in locals
    OS, OK, OX, OY, OH, OC, OSN = W.OS, W.OK, W.OX, W.OY, W.OH, W.OC, W.OSN
    OXB, OYB, OHB, OCB, OSNB = W.OXB, W.OYB, W.OHB, W.OCB, W.OSNB
    olen, owid = o.length, o.width
    box_a = np.empty(6)
    box_b = np.empty(6)
    hit = False
    for q in range(o.lane.shape[0]):
        follower = (o.lane[q] >= 0 and C.lane_slot[o.lane[q]] == slot and OK[n_om, q]
                    and OS[n_om, q] < s_om)
        rq = math.sqrt(0.25 * olen[q] ** 2 + 0.25 * owid[q] ** 2)
        for n in range(max(n_steps - 1, 1)):
            if follower and n >= n_om:
                break
            n1 = min(n + 1, n_steps - 1)
            de = math.hypot(EX[n1] - EX[n], EY[n1] - EY[n])
            # the vehicle's interval over the step: from its nearest start to its furthest end
            do = math.hypot(OX[n1, q] - OXB[n, q], OY[n1, q] - OYB[n, q])
            dc = math.hypot(EX[n] - OXB[n, q], EY[n] - OYB[n, q])
            if dc > rho + rq + de + do + 0.2:
                continue
            dh = abs(EH[n1] - EH[n])
            obb_of_two(EX[n], EY[n], EC[n], ESN[n], EX[n1], EY[n1], EC[n1], ESN[n1], hl, hw,
                       0.05 + rho * (1 - math.cos(0.5 * dh)) + 0.125 * de * dh, box_a)
            dh = abs(OH[n1, q] - OHB[n, q])
            obb_of_two(OXB[n, q], OYB[n, q], OCB[n, q], OSNB[n, q], OX[n1, q], OY[n1, q], OC[n1, q],
                       OSN[n1, q], 0.5 * olen[q], 0.5 * owid[q],
                       0.05 + rq * (1 - math.cos(0.5 * dh)) + 0.125 * do * dh, box_b)
            if obb_overlap(box_a, box_b):
                hit = True
                break
        if hit:
            break
    return hit
