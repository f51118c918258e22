"""Scalar speed and displacement bounds (twins of ``occsim.hidden.speed_bound``)."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def speed_bound1(D, T, a_max):
    """Scalar twin of ``speed_bound.speed_bound`` without cap."""
    if T <= 0.0:
        return np.inf
    if D <= 0.0:
        return 0.0
    if D >= 0.5 * a_max * T * T:
        return D / T + 0.5 * a_max * T
    return np.sqrt(2.0 * a_max * D)


@njit(cache=True)
def max_disp1(v0, T, a_max, v_cap):
    """Scalar twin of ``speed_bound.max_displacement``."""
    if T <= 0.0:
        return 0.0
    v0 = min(v0, v_cap)
    tc = min((v_cap - v0) / a_max, T)
    return v0 * tc + 0.5 * a_max * tc * tc + v_cap * (T - tc)
