"""How far and how soon the ego can get: the kinematic bounds the search's heuristic and its
tail credit are made of (the compiled search has numba twins of them, ``_astar_kernel``)."""

from __future__ import annotations

import numpy as np


def max_progress(v0: float, v_cap: float, a_max: float, t: float) -> float:
    """Largest distance in ``t`` seconds from speed v0 accelerating at a_max up to v_cap."""
    if v0 >= v_cap:
        return v_cap * t
    t_acc = min((v_cap - v0) / a_max, t)
    return v0 * t_acc + 0.5 * a_max * t_acc ** 2 + v_cap * (t - t_acc)


def max_progress_many(v0: np.ndarray, v_cap: float, a_max: float, t: float) -> np.ndarray:
    """``max_progress`` for an array of start speeds (the reference of the heuristic in
    ``_search_kernels.expand_children``)."""
    t_acc = np.minimum(np.maximum(v_cap - v0, 0.0) / a_max, t)
    return np.where(v0 >= v_cap, v_cap * t, v0 * t_acc + 0.5 * a_max * t_acc ** 2 + v_cap * (t - t_acc))


def time_to_stop_at(d: float, v0: float, v_cap: float, a: float, b: float) -> float:
    """Least time [s] to come to rest exactly ``d`` metres ahead from speed v0, accelerating at
    ``a`` up to v_cap and braking at ``b`` (both positive); v0 / b when braking now already
    takes more than d. Arriving *at rest* is what counts at a stop line: there the ego looks,
    and a plan still moving fast far from the line gets there no sooner than one that crept
    up to it."""
    v0 = min(v0, v_cap)
    if d <= 0.0 or v0 * v0 / (2.0 * b) >= d:
        return v0 / b
    vp = ((2.0 * a * b * d + b * v0 * v0) / (a + b)) ** 0.5
    if vp <= v_cap:
        return (vp - v0) / a + vp / b
    d_acc = (v_cap * v_cap - v0 * v0) / (2.0 * a)
    d_brk = v_cap * v_cap / (2.0 * b)
    return (v_cap - v0) / a + (d - d_acc - d_brk) / v_cap + v_cap / b
