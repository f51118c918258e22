"""Questions asked of a hidden set about one concrete vehicle: could it be hidden here, and
where inside the set could a vehicle of a given length be (used to spawn adversaries over the
hidden set and to check that a scripted one is admissible)."""

from __future__ import annotations

import numpy as np

from occsim.hidden.shadows import ShadowArrays


def admissible_fronts(shadows: ShadowArrays, lane: int, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Front positions at which a body of ``length`` [m] lies inside one shadow of ``lane``:
    ((K, 2) intervals [m], (K,) their speed bounds [m/s]), in lane order."""
    on = (shadows.lane == lane) & (shadows.hi - shadows.lo >= length)
    lo = shadows.lo[on] + length
    hi = shadows.hi[on]
    order = np.argsort(lo)
    return np.column_stack([lo[order], hi[order]]), shadows.v_hi[on][order]


def contains_vehicle(shadows: ShadowArrays, lane: int, front: float, length: float, speed: float,
                     tol: float = 1e-6) -> bool:
    """Whether a vehicle with its front at ``front`` [m] on ``lane``, ``length`` [m] long and at
    ``speed`` [m/s] is a state of the hidden set."""
    ivl, vhi = admissible_fronts(shadows, lane, length)
    inside = (ivl[:, 0] - tol <= front) & (front <= ivl[:, 1] + tol) & (speed <= vhi + tol)
    return bool(inside.any())


def draw_state(shadows: ShadowArrays, lane: int, length: float, pos_frac: float, speed_frac: float,
               v_cap: float) -> tuple[float, float] | None:
    """The state ``pos_frac`` of the way through the admissible front positions of ``lane``
    (measured along their total length) at ``speed_frac`` of that shadow's speed bound (capped
    at ``v_cap``), or None when no body of that length fits in any shadow of the lane."""
    ivl, vhi = admissible_fronts(shadows, lane, length)
    if len(ivl) == 0:
        return None
    widths = ivl[:, 1] - ivl[:, 0]
    total = float(widths.sum())
    if total <= 0:
        k = 0
        front = float(ivl[0, 0])
    else:
        target = float(np.clip(pos_frac, 0.0, 1.0)) * total
        cum = np.cumsum(widths)
        k = int(min(np.searchsorted(cum, target, side="left"), len(ivl) - 1))
        front = float(ivl[k, 0] + (target - (cum[k] - widths[k])))
        front = min(max(front, ivl[k, 0]), ivl[k, 1])
    speed = float(np.clip(speed_frac, 0.0, 1.0)) * min(float(vhi[k]), v_cap)
    return front, speed
