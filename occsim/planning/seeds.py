"""Whole-horizon seed plans for the search: they give A* an incumbent to beat from the
first millisecond, so a tight node budget still returns a good, fully checked plan.

A* with an optimistic heuristic spends a small budget near the root; long manoeuvres that
only pay off late (pulling out past an occluder, then overtaking) are found through seeds.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Callable

import numpy as np

from occsim.game.ego import EgoState
from occsim.planning.context import PlanningContext
from occsim.planning.lattice import LatticeSpec, expand_one
from occsim.planning.world import WorldView

Actions = list[tuple[float, float]]


def constant_seeds(spec: LatticeSpec, previous: Actions | None = None) -> list[Actions]:
    """Hold each longitudinal acceleration of the lattice with no lateral motion, and (first)
    the previous plan's remaining actions continued by its last one or by full braking."""
    n = spec.horizon_steps
    out = []
    if previous:
        out.append((list(previous) + [previous[-1]] * n)[:n])
        out.append((list(previous) + [(spec.a_lon[0], 0.0)] * n)[:n])
    out.extend([[(a, 0.0)] * n for a in sorted(spec.a_lon, reverse=True)])
    return out


def _advance(st: EgoState, a: float, al: float, dt: float) -> EgoState:
    """One lattice edge (the search's own kinematics; the speed cap is the caller's concern)."""
    s, l, v, vl, _ = expand_one(st, a, al, dt, np.inf)
    return EgoState(s=s, l=l, v_lon=v, v_lat=vl, t=st.t + dt)


def _a_lon_towards(spec: LatticeSpec, v: float, want: float, cap: float) -> float:
    """The largest lattice acceleration not above ``want`` that keeps the speed under ``cap``."""
    ok = [a for a in spec.a_lon if a <= want + 1e-9 and v + a * spec.step_s <= cap + 1e-9 and v + a * spec.step_s >= -1e-9]
    return max(ok) if ok else min(spec.a_lon, key=lambda a: abs(v + a * spec.step_s))


def _lateral_step(l: float, v: float, target: float, spec: LatticeSpec) -> float:
    """The lattice lateral acceleration that heads for ``target`` fastest without overshoot:
    brake laterally once the stopping distance reaches the remaining offset."""
    dt = spec.step_s
    a_stop = max(abs(x) for x in spec.a_lat) or 1.0
    best, best_err = 0.0, math.inf
    for a in spec.a_lat:
        v1 = v + a * dt
        if abs(v1) > spec.v_lat_max + 1e-9:
            continue
        l1 = l + v * dt + 0.5 * a * dt * dt
        # plain floats: this runs for every step of every lateral seed
        stop = l1 + (1.0 if v1 > 0 else -1.0 if v1 < 0 else 0.0) * v1 * v1 / (2 * a_stop)
        err = abs(stop - target) + 1e-3 * abs(a)
        if err < best_err - 1e-12:
            best, best_err = a, err
    return best


def lateral_seeds(root: EgoState, spec: LatticeSpec, targets: list[float], a_lons: tuple[float, ...],
                  v_cap: Callable[[float], float]) -> list[Actions]:
    """Move to each lateral target (e.g. another lane's centre) and stay, accelerating at each
    of ``a_lons`` as far as the speed cap allows."""
    out = []
    for target in targets:
        for want in a_lons:
            st, seq = root, []
            for _ in range(spec.horizon_steps):
                a = _a_lon_towards(spec, st.v_lon, want, v_cap(st.s))
                al = _lateral_step(st.l, st.v_lat, target, spec)
                seq.append((a, al))
                st = _advance(st, a, al, spec.step_s)
            out.append(seq)
    return out


def edge_out_seeds(root: EgoState, spec: LatticeSpec, targets: list[float], v_cap: Callable[[float], float],
                   pairs: tuple[int, ...] = (1, 2, 3), holds: tuple[float, ...] = (0.0, -2.0),
                   commit: tuple[float, ...] = (4.0, 2.0)) -> list[Actions]:
    """Active perception: creep sideways towards a target lane in steps that each end at rest
    laterally (one step of the smallest lateral acceleration out, one back: a lattice-exact
    shift of a_small * dt^2), holding or shedding speed, to look past whatever hides that lane;
    then move over and accelerate. Each rest point is a state the game can certify on its
    own, where a continuous lateral drift towards a hidden lane would not be."""
    small = min((a for a in spec.a_lat if a > 0), default=0.0)
    if small == 0.0 or abs(root.v_lat) > 1e-6:
        return []
    dt = spec.step_s
    out = []
    for target in targets:
        d = float(np.sign(target - root.l))
        for hold in holds:
            for n in pairs:
                if 2 * n >= spec.horizon_steps:
                    continue
                st, seq = root, []
                for k in range(2 * n):
                    a = _a_lon_towards(spec, st.v_lon, hold, v_cap(st.s))
                    al = d * small if k % 2 == 0 else -d * small
                    seq.append((a, al))
                    st = _advance(st, a, al, dt)
                rest = dataclasses.replace(spec, horizon_steps=spec.horizon_steps - 2 * n)
                out.extend(seq + tail for tail in lateral_seeds(st, rest, [target], commit, v_cap))
    return out


def lane_centres(ctx: PlanningContext, s: float) -> list[float]:
    """Lateral offsets of the lane centres across the road at path arc length ``s``."""
    cross = ctx.game.cross
    i = int(min(max((s - ctx.grid_s0) / ctx.grid_ds, 0), len(cross.n_band) - 1))
    return [float(cross.centre[i, b]) for b in range(int(cross.n_band[i]))]


def planning_seeds(ctx: PlanningContext, view: WorldView, previous: Actions | None) -> list[Actions]:
    spec = ctx.lattice
    ego = view.ego
    centres = lane_centres(ctx, ego.s)
    others = [c for c in centres if abs(c - ego.l) > 1.0]
    return (constant_seeds(spec, previous)
            + lateral_seeds(ego, spec, centres, (4.0, 0.0, -4.0), ctx.speed_limit)
            + edge_out_seeds(ego, spec, others, ctx.speed_limit))
