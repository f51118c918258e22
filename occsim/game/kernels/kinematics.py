"""The ego's motion in closed form: longitudinal profiles with a speed cap or a floor, the
cubic Hermite lateral move, and the heading deviation of a Frenet velocity."""

from __future__ import annotations

import math

from numba import njit

@njit(cache=True, inline="always")
def lon_floor(s0, v0, a, vcap, vf, t):
    """Like ``lon_const``, but braking stops at the floor speed vf, which is then held (a
    start below vf is held as it is)."""
    if a < 0.0 and vf > 0.0:
        if v0 <= vf:
            return s0 + v0 * t, v0
        t1 = (v0 - vf) / (-a)
        if t <= t1:
            return s0 + v0 * t + 0.5 * a * t * t, v0 + a * t
        return s0 + v0 * t1 + 0.5 * a * t1 * t1 + vf * (t - t1), vf
    return lon_const(s0, v0, a, vcap, t)


@njit(cache=True, inline="always")
def lon_const(s0, v0, a, vcap, t):
    """Constant acceleration ``a`` with the speed kept in [0, vcap] (a speed above vcap is held)."""
    if a > 0.0:
        if v0 >= vcap:
            return s0 + v0 * t, v0
        t1 = (vcap - v0) / a
        if t <= t1:
            return s0 + v0 * t + 0.5 * a * t * t, v0 + a * t
        return s0 + v0 * t1 + 0.5 * a * t1 * t1 + vcap * (t - t1), vcap
    if a < 0.0:
        t1 = v0 / (-a)
        if t <= t1:
            return s0 + v0 * t + 0.5 * a * t * t, v0 + a * t
        return s0 + v0 * v0 / (-2.0 * a), 0.0
    return s0 + v0 * t, v0


@njit(cache=True, inline="always")
def lat_hermite(l0, v0, lt, delay, T, t):
    """Cubic Hermite lateral move from (l0, v0) at t=delay to (lt, 0) at delay+T."""
    if T <= 0.0:
        return l0, 0.0
    if t <= delay:
        return l0, v0 if delay == 0.0 else 0.0
    u = (t - delay) / T
    if u >= 1.0:
        return lt, 0.0
    u2 = u * u
    u3 = u2 * u
    l = (2 * u3 - 3 * u2 + 1) * l0 + (u3 - 2 * u2 + u) * T * v0 + (-2 * u3 + 3 * u2) * lt
    v = ((6 * u2 - 6 * u) * l0 + (3 * u2 - 4 * u + 1) * T * v0 + (-6 * u2 + 6 * u) * lt) / T
    return l, v


@njit(cache=True)
def hermite_unit_inv(f):
    """u in [0, 1] with 3u^2 - 2u^3 = f (the inverse of the smoothstep cubic, closed form)."""
    return 0.5 - math.sin(math.asin(min(max(1.0 - 2.0 * f, -1.0), 1.0)) / 3.0)


@njit(cache=True, inline="always")
def psi_of(vl, v):
    """Heading deviation from the path of the Frenet velocity (v, vl) [rad]."""
    if vl == 0.0:
        return 0.0
    return math.atan2(vl, v)
