"""How far a pursuer can get: displacements under full braking and full acceleration, the
reach of a follower that brakes late, and the shield of an observed vehicle behind a box of
pursuer states (a pursuer cannot drive through it)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

INF = np.inf

# no observed vehicle behind the box: (front, speed, lane end) as ``shield_front`` reads them
NO_SHIELD = (-INF, 0.0, INF)


@njit(cache=True, inline="always")
def dmin_(v, t, d):
    """Displacement after t under full braking at d from speed v [m] (d = 0: no braking, as
    an observed vehicle under the ODD's d_obs = 0)."""
    if d <= 0.0:
        return v * t
    if t < v / d:
        return v * t - 0.5 * d * t * t
    return v * v / (2.0 * d)


@njit(cache=True, inline="always")
def dmax_(v, t, a, V):
    """Displacement after t under full acceleration from v up to the cap V [m]."""
    if v >= V:
        return v * t
    t1 = (V - v) / a
    if t <= t1:
        return v * t + 0.5 * a * t * t
    return v * t1 + 0.5 * a * t1 * t1 + V * (t - t1)


@njit(cache=True)
def time_to_cover(dist, v, a, V):
    """Earliest time full acceleration from v (capped at V) covers dist [s]."""
    if dist <= 0.0:
        return 0.0
    vv = min(v, V)
    t1 = (V - vv) / a
    d1 = vv * t1 + 0.5 * a * t1 * t1
    if dist <= d1:
        return (-vv + math.sqrt(vv * vv + 2.0 * a * dist)) / a
    return t1 + (dist - d1) / V


@njit(cache=True, inline="always")
def follow_reach(u, tau, a, d, V, delay):
    """Displacement after tau of a follower at speed u that may go on accelerating for
    ``delay`` before it brakes at d (tau = inf: its stopping distance) [m]."""
    if tau <= delay:
        return dmax_(u, tau, a, V)
    x1 = dmax_(u, delay, a, V)
    u1 = min(V, u + a * delay)
    if tau == INF:
        return x1 + u1 * u1 / (2.0 * d)
    return x1 + dmin_(u1, tau - delay, d)


@njit(cache=True, inline="always")
def shield_front(shield, t, d, plen):
    """Lowest front [m] at t of a pursuer whose rear starts ahead of an observed vehicle's
    front (shield = (sx at t = 0, speed sv, lane end scap)) in the same lane: the vehicle
    cannot drive through it and brakes at most d (it may brake for the pursuer: its
    constant-speed prediction is not relied on here), and once the vehicle is at the lane's
    end the pursuer is past it for good (it never reverses). -inf without a shield
    (sx = -inf)."""
    sx, sv, scap = shield
    if sx == -INF:
        return -INF
    return min(sx + dmin_(sv, t, d), scap) + plen


@njit(cache=True, inline="always")
def observed_body(o, q, d_obs):
    """(lowest front, highest rear, lowest speed) of observed vehicle q at the check time, o.dt
    after its observation: it brakes at most d_obs and otherwise keeps its speed (its
    prediction), so its front is at least where braking at d_obs puts it and its rear at most
    where its constant speed does [m, m, m/s]."""
    half = 0.5 * o.length[q]
    front = o.s[q] + dmin_(o.v[q], o.dt, d_obs) + half
    rear = o.s[q] + o.v[q] * o.dt - half
    return front, rear, max(o.v[q] - d_obs * o.dt, 0.0)


@njit(cache=True, inline="always")
def trim_box(o, k0, p_lo, p_hi, plen, d_obs):
    """A box of pursuer rears [p_lo, p_hi] on lane k0 without the rears whose body would
    overlap an observed vehicle's on that lane at the check time (such a pursuer cannot
    exist): a rear in (highest rear - plen, lowest front) of a vehicle (``observed_body``) is
    cut off at the box's ends. Returns the trimmed (p_lo, p_hi); p_lo > p_hi when nothing is
    left. A vehicle strictly inside the box leaves it whole (a sound over-approximation)."""
    changed = True
    while changed:
        changed = False
        for q in range(o.lane.shape[0]):
            if o.lane[q] != k0:
                continue
            front, rear, _ = observed_body(o, q, d_obs)
            lo_gap = rear - plen
            if lo_gap < p_lo < front:
                p_lo = front
                changed = True
            if lo_gap < p_hi < front:
                p_hi = lo_gap
                changed = True
            if p_lo > p_hi:
                return p_lo, p_hi
    return p_lo, p_hi


@njit(cache=True, inline="always")
def shield_of(C, o, k0, p_lo, d_obs):
    """The shield (sx, sv, scap) of the foremost observed vehicle on lane k0 whose body lies
    behind p_lo at the check time (its lowest front at most p_lo, ``observed_body``): every
    pursuer with rear >= p_lo stays ahead of its front, which from the check time on also
    brakes at most d_obs (``shield_front``); sx, sv are that front and speed at their lowest.
    sx = -inf when there is none."""
    sx = -INF
    sv = 0.0
    for q in range(o.lane.shape[0]):
        if o.lane[q] != k0:
            continue
        f, _, v = observed_body(o, q, d_obs)
        if f > p_lo + 1e-9:
            continue
        if f > sx:
            sx = f
            sv = v
    return sx, sv, C.lps[C.lvoff[k0 + 1] - 1]
