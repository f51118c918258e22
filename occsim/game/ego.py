"""The ego vehicle's state and limits in the route's Frenet frame (docs/DESIGN.md §1.13)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class EgoState:
    """Frenet double-integrator state of the ego on its route's reference path.

    Attributes:
        s: arc length of the footprint centre along the reference path [m].
        l: lateral offset of the footprint centre, positive left [m].
        v_lon: longitudinal speed [m/s] (>= 0: the ego never reverses).
        v_lat: lateral speed, positive left [m/s].
        t: time of the state [s].
    """

    s: float
    l: float
    v_lon: float
    v_lat: float = 0.0
    t: float = 0.0


@dataclass(frozen=True)
class EgoLimits:
    """Ego actuation limits.

    Attributes:
        a_lon_min: strongest braking (negative) [m/s^2].
        a_lon_max: strongest acceleration [m/s^2].
        a_total: friction circle radius, sqrt(a_lon^2 + a_lat^2) <= a_total [m/s^2].
        length: footprint length [m].
        width: footprint width [m].
    """

    a_lon_min: float = -8.0
    a_lon_max: float = 4.0
    a_total: float = 8.0
    length: float = 4.5
    width: float = 1.8
