"""The line-of-sight stopping bound of a road with vertical curvature (a blind summit).

Computed from the road's own 3-D shape, independently of the terrain test and the hidden set
(``terrain.py``, ``occsim/hidden``), to measure planners against: along a road that is
straight in plan, the sight distance ``D(s)`` of a sensor ``sensor_height`` above the road at
``s`` is the horizontal distance to the nearest road point ahead at which a point
``target_height`` above the road is out of sight (the segment between them touches or dips
below the road profile), at most ``range_m``. A vehicle that must be able to stop short of
anything it cannot see, reacting one planning step late and then braking at ``decel``, keeps
its front ``front_m`` ahead of the sensor within that distance:

    front_m + v * reaction_s + v^2 / (2 decel) <= D(s).

Between the vertices of a piecewise-linear profile the sight line and the road are both
linear, so the road is checked at its vertices only: the test is exact for the profile.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class SightBound:
    """Attributes:
        s: (N,) sensor positions along the road [m] (horizontal arc length).
        sight_m: (N,) sight distance to a target ``target_height`` above the road [m].
        speed_mps: (N,) the highest speed that still stops within it [m/s].
    """

    s: np.ndarray
    sight_m: np.ndarray
    speed_mps: np.ndarray

    def at(self, s: np.ndarray) -> np.ndarray:
        """The bound's speed at arc lengths ``s`` [m/s] (linear between its samples)."""
        return np.interp(np.asarray(s, dtype=float), self.s, self.speed_mps)


def sight_distances(profile_s: np.ndarray, profile_z: np.ndarray, s0: np.ndarray, *, sensor_height: float,
                    target_height: float, range_m: float, step_m: float = 0.05) -> np.ndarray:
    """Sight distance [m] from each sensor position of ``s0`` along the road profile
    (``profile_s`` increasing horizontal arc lengths [m], ``profile_z`` elevations [m]), to
    within ``step_m`` (never longer than the true one: the first target found hidden on a
    ``step_m`` grid, less one step). Past the profile's end the road is taken as level."""
    ps = np.asarray(profile_s, dtype=float)
    pz = np.asarray(profile_z, dtype=float)
    ahead = np.arange(step_m, range_m + step_m / 2, step_m)
    out = np.empty(len(s0))
    for q, s in enumerate(np.asarray(s0, dtype=float)):
        s1 = s + ahead
        h0 = float(np.interp(s, ps, pz)) + sensor_height
        h1 = np.interp(s1, ps, pz) + target_height
        blocked = np.zeros(len(s1), dtype=bool)
        for sv, zv in zip(ps, pz):
            if sv <= s:
                continue
            beyond = s1 > sv
            line = h0 + (h1 - h0) * (sv - s) / (s1 - s)
            blocked |= beyond & (line <= zv)
        first = np.flatnonzero(blocked)
        out[q] = range_m if not len(first) else max(ahead[first[0]] - step_m, 0.0)
    return out


def stopping_speed(distance: np.ndarray, *, reaction_s: float, decel: float, front_m: float) -> np.ndarray:
    """The highest speed [m/s] with ``front_m + v reaction_s + v^2 / (2 decel) <= distance``
    (0 where even standing still the front is past it)."""
    room = np.maximum(np.asarray(distance, dtype=float) - front_m, 0.0)
    a = decel * reaction_s
    return -a + np.sqrt(a * a + 2.0 * decel * room)


def sight_bound(profile_s: np.ndarray, profile_z: np.ndarray, *, sensor_height: float, target_height: float,
                range_m: float, reaction_s: float, decel: float, front_m: float, spacing_m: float = 0.5,
                speed_cap: float = math.inf) -> SightBound:
    """The bound every ``spacing_m`` along the profile, capped at ``speed_cap`` [m/s] (the
    speed limit: where the view is long the bound is the law's)."""
    ps = np.asarray(profile_s, dtype=float)
    s = np.arange(ps[0], ps[-1] + 1e-9, spacing_m)
    d = sight_distances(ps, profile_z, s, sensor_height=sensor_height, target_height=target_height,
                        range_m=range_m)
    v = np.minimum(stopping_speed(d, reaction_s=reaction_s, decel=decel, front_m=front_m), speed_cap)
    return SightBound(s=s, sight_m=d, speed_mps=v)
