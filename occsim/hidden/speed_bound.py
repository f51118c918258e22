"""Kinematic bounds of a hidden vehicle along its lane: the farthest it can get in a given
time, and the fastest it can be after a bounded displacement (the history-based speed bound
of the hidden set; the idea of Neel et al. 2020, made tight).

The vehicle model is the ODD's longitudinal one: speed in ``[0, v_cap]``, acceleration at most
``a_max`` (braking is unbounded here: a stronger brake never helps a vehicle go farther or end
up faster, so ``d_max`` plays no part in either bound).

All functions are vectorised over numpy broadcasting and return float arrays.
"""

from __future__ import annotations

import numpy as np


def max_displacement(v0, T, a_max: float, v_cap) -> np.ndarray:
    """Largest distance a vehicle starting at speed ``v0`` [m/s] can cover in ``T`` [s].

    The extremal trajectory accelerates at ``a_max`` [m/s^2] until ``v_cap`` [m/s], then holds
    it; any other admissible speed profile is pointwise slower, hence covers less.
    ``T <= 0`` gives 0.
    """
    v0, T, v_cap = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (v0, T, v_cap)))
    T = np.maximum(T, 0.0)
    v0 = np.minimum(v0, v_cap)
    t_cap = np.minimum((v_cap - v0) / a_max, T)
    return v0 * t_cap + 0.5 * a_max * t_cap ** 2 + v_cap * (T - t_cap)


def min_displacement(v, T, a_max: float) -> np.ndarray:
    """Smallest distance a vehicle can have covered over the last ``T`` [s] if its speed is
    ``v`` [m/s] now: its speed ``tau`` seconds ago was at least ``max(v - a_max*tau, 0)``."""
    v, T = np.broadcast_arrays(np.asarray(v, dtype=float), np.asarray(T, dtype=float))
    T = np.maximum(T, 0.0)
    t_run = np.minimum(v / a_max, T)  # how long ago the slowest history was still moving
    return v * t_run - 0.5 * a_max * t_run ** 2


def speed_bound(D, T, a_max: float, v_cap=np.inf) -> np.ndarray:
    """Tight upper bound on the current speed of a vehicle that covered at most ``D`` [m] in
    the last ``T`` [s], capped at ``v_cap`` [m/s]:

        v <= D/T + a_max*T/2        if D >= a_max*T^2/2,
        v <= sqrt(2*a_max*D)        otherwise,

    with ``T <= 0`` (no history) giving ``v_cap`` and otherwise ``D <= 0`` giving 0.

    Proof. Let the speed now be ``v``. Integrating backwards, with acceleration at most
    ``a_max`` the speed ``tau`` seconds ago was at least ``v - a_max*tau``, and never below 0,
    so the distance covered over the last ``T`` seconds is at least
    ``m(v) = min_displacement(v, T) = v*T - a_max*T^2/2`` if ``v >= a_max*T`` and
    ``v^2 / (2*a_max)`` otherwise. ``m`` is continuous and strictly increasing in ``v``, so
    ``m(v) <= D`` means ``v <= m^{-1}(D)``. Inverting the first branch gives
    ``D/T + a_max*T/2`` and is consistent (``v >= a_max*T``) exactly when ``D >= a_max*T^2/2``;
    the second gives ``sqrt(2*a_max*D)``, consistent exactly when ``D < a_max*T^2/2``. The bound
    is attained (hence tight): accelerate at ``a_max`` for the whole ``T`` from speed
    ``v - a_max*T`` (first case), or wait at rest and then accelerate for ``v/a_max`` seconds
    (second case); either covers exactly ``D``. The cap holds independently (ODD), and the
    bound never exceeds the looser ``sqrt((D/T)^2 + 2*a_max*D)`` (docs/DESIGN.md §1.4): squaring the
    first case gives ``(D/T)^2 + a_max*D + a_max^2*T^2/4`` which is at most
    ``(D/T)^2 + 2*a_max*D`` because ``D >= a_max*T^2/4`` there.

    The bound is nondecreasing in ``D`` and nonincreasing in ``T``, which is why an older
    observation at a forward position makes a newer one at a position behind it redundant.
    """
    D, T, v_cap = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (D, T, v_cap)))
    Dp = np.maximum(D, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        first = Dp / T + 0.5 * a_max * T
    out = np.where(Dp >= 0.5 * a_max * T * T, first, np.sqrt(2.0 * a_max * Dp))
    out = np.where(D > 0.0, out, 0.0)
    out = np.where(T > 0.0, out, np.inf)
    return np.minimum(out, v_cap)
