"""The spatio-temporal lattice in the route's Frenet frame (docs/DESIGN.md §1.13).

An edge holds (a_lon, a_lat) constant for one planning step. With a_lon on a 2 m/s^2 grid,
a_lat on a 2 m/s^2 grid and a 0.5 s step, a node whose speeds sit on the 1 m/s grid moves to
positions on the 0.25 m grid, which is the lattice resolution of the paper; nodes are keyed by
their state rounded to that grid for duplicate pruning.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.game.ego import EgoLimits, EgoState


@dataclass(frozen=True)
class LatticeSpec:
    """Attributes:
        step_s: planning step [s].
        horizon_steps: number of steps in a plan.
        a_lon: longitudinal accelerations of the edges [m/s^2].
        a_lat: lateral accelerations of the edges [m/s^2].
        v_lat_max: largest lateral speed [m/s].
        resolution_s: longitudinal lattice resolution [m].
        resolution_l: lateral lattice resolution [m].
        resolution_v: speed resolution of the duplicate key [m/s].
        tail_s: how long past the horizon a plan's final speed still counts [s]: a plan's
            cost includes the progress it would forgo over ``tail_s`` accelerating flat out
            from its final speed, so that of two plans with equal progress at the horizon the
            one ending faster (e.g. out beside a truck rather than stuck behind it) wins.
    """

    step_s: float = 0.5
    horizon_steps: int = 10
    a_lon: tuple[float, ...] = (-8.0, -6.0, -4.0, -2.0, 0.0, 2.0, 4.0)
    a_lat: tuple[float, ...] = (-4.0, -2.0, 0.0, 2.0, 4.0)
    v_lat_max: float = 2.0
    resolution_s: float = 0.25
    resolution_l: float = 0.25
    resolution_v: float = 0.5
    tail_s: float = 4.0


def edge_actions(spec: LatticeSpec, limits: EgoLimits) -> np.ndarray:
    """(M, 2) admissible (a_lon, a_lat) pairs: inside the box limits and the friction circle."""
    acts = [(al, at) for al in spec.a_lon for at in spec.a_lat
            if limits.a_lon_min - 1e-9 <= al <= limits.a_lon_max + 1e-9 and al * al + at * at <= limits.a_total ** 2 + 1e-9]
    return np.array(acts, dtype=float)


def edge_ends(s, l, v, vl, a_lon, a_lat, dt: float):
    """(s, l, v_lon, v_lat) after one edge for arrays of starts and accelerations (numpy
    broadcasting); braking to a standstill mid-step stops there for the rest of it."""
    v1 = v + a_lon * dt
    ds = v * dt + 0.5 * a_lon * dt * dt
    stop = v1 < 0
    if np.any(stop):
        with np.errstate(divide="ignore", invalid="ignore"):
            ds = np.where(stop, np.where(a_lon < 0, v * v / (-2 * a_lon), 0.0), ds)
        v1 = np.where(stop, 0.0, v1)
    return s + ds, l + (vl * dt + 0.5 * a_lat * dt * dt), v1, vl + a_lat * dt


def expand(state: EgoState, actions: np.ndarray, dt: float, v_cap: float) -> np.ndarray:
    """States after ``dt`` for every action: (M, 5) columns s, l, v_lon, v_lat, feasible flag.

    The longitudinal speed may not leave [0, v_cap] within the step (a lattice edge is exact
    kinematics, so an edge that would need clipping is infeasible rather than bent), except
    that braking to a standstill mid-step is allowed and stops there. (The search uses the
    numba ``_search_kernels.expand_children``; this is its reference.)
    """
    out = np.empty((len(actions), 5))
    out[:, 0], out[:, 1], out[:, 2], out[:, 3] = edge_ends(state.s, state.l, state.v_lon, state.v_lat,
                                                           actions[:, 0], actions[:, 1], dt)
    out[:, 4] = out[:, 2] <= v_cap + 1e-9
    return out


def lon_step(s: float, v: float, a: float, dt: float) -> tuple[float, float]:
    """The longitudinal half of one edge in plain floats: (s, v_lon) after ``dt``; braking to
    a standstill mid-step stops there."""
    v1 = v + a * dt
    ds = v * dt + 0.5 * a * dt * dt
    if v1 < 0:
        ds = v * v / (-2 * a) if a < 0 else 0.0
        v1 = 0.0
    return s + ds, v1


def lat_step(l: float, vl: float, a: float, dt: float) -> tuple[float, float]:
    """The lateral half of one edge in plain floats: (l, v_lat) after ``dt`` (an edge's two
    motions are independent)."""
    return l + (vl * dt + 0.5 * a * dt * dt), vl + a * dt


def expand_one(state: EgoState, a_lon: float, a_lat: float, dt: float, v_cap: float
               ) -> tuple[float, float, float, float, bool]:
    """``expand`` for one action in plain floats (the per-child path of the search, where a
    one-row numpy call costs more than the arithmetic): s, l, v_lon, v_lat, feasible."""
    s1, v1 = lon_step(state.s, state.v_lon, a_lon, dt)
    l1, vl1 = lat_step(state.l, state.v_lat, a_lat, dt)
    return s1, l1, v1, vl1, v1 <= v_cap + 1e-9


def rollout_edge(state: EgoState, a_lon: float, a_lat: float, dt: float, tick: float) -> np.ndarray:
    """Intermediate states of one edge every ``tick`` seconds (excluding the start):
    (K, 4) s, l, v_lon, v_lat. The mode machine drives these exactly at the 0.1 s tick."""
    n = int(round(dt / tick))
    ts = tick * np.arange(1, n + 1)
    tt = np.minimum(ts, state.v_lon / -a_lon) if a_lon < 0 else ts
    out = np.empty((n, 4))
    out[:, 0] = state.s + state.v_lon * tt + 0.5 * a_lon * tt * tt
    out[:, 1] = state.l + state.v_lat * ts + 0.5 * a_lat * ts * ts
    out[:, 2] = np.maximum(state.v_lon + a_lon * tt, 0.0)
    out[:, 3] = state.v_lat + a_lat * ts
    return out


def node_key(k: int, s: float, l: float, v_lon: float, v_lat: float, spec: LatticeSpec) -> tuple:
    return (k, int(round(s / spec.resolution_s)), int(round(l / spec.resolution_l)),
            int(round(v_lon / spec.resolution_v)), int(round(v_lat / spec.resolution_v)))
