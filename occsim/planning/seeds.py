"""Whole-horizon seed plans for the search: they give A* an incumbent to beat from the
first millisecond, so a tight node budget still returns a good, fully checked plan.

A* with an optimistic heuristic spends a small budget near the root; long manoeuvres that
only pay off late (pulling out past an occluder, then overtaking) are found through seeds.

Each family is an (m, n, 2) action array (seeds, steps, (a_lon, a_lat) [m/s^2]) built by one
numba kernel (``_seed_kernels``); ``seeds_reference`` is the plain-Python twin they equal bit
for bit. The speed cap along the route is ``SpeedCaps``, the piecewise-constant
``PlanningContext.speed_limit`` as arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Sequence

import numpy as np

from occsim.game.ego import EgoState
from occsim.planning import _seed_kernels as SK
from occsim.planning.base import Observation
from occsim.planning.clearance import creep_room, leader_room
from occsim.planning.context import PlanningContext
from occsim.planning.lattice import LatticeSpec

Actions = list[tuple[float, float]]


@dataclass(frozen=True)
class SpeedCaps:
    """The speed cap along the route, constant from each start on (``PlanningContext.speed_limit``).

    Attributes:
        starts: (k,) arc length where each cap begins, increasing [m]; before the first the
            first applies, after the last the last.
        values: (k,) the caps [m/s].
    """

    starts: np.ndarray
    values: np.ndarray

    @staticmethod
    def of(ctx: PlanningContext) -> "SpeedCaps":
        """The route's speed limits of ``ctx``."""
        return SpeedCaps(np.ascontiguousarray(ctx.limit_starts, dtype=np.float64),
                         np.ascontiguousarray(ctx.limit_values, dtype=np.float64))

    @staticmethod
    def uniform(v_cap: float) -> "SpeedCaps":
        """One cap [m/s] everywhere."""
        return SpeedCaps(np.zeros(1), np.array([float(v_cap)]))


@lru_cache(maxsize=16)
def _lattice_arrays(spec: LatticeSpec) -> tuple[np.ndarray, np.ndarray]:
    return np.array(spec.a_lon, dtype=np.float64), np.array(spec.a_lat, dtype=np.float64)


def _empty(spec: LatticeSpec) -> np.ndarray:
    return np.zeros((0, spec.horizon_steps, 2))


def constant_seeds(spec: LatticeSpec, previous: Sequence[tuple[float, float]] | None = None) -> np.ndarray:
    """Hold each longitudinal acceleration of the lattice with no lateral motion, and (first)
    the previous plan's remaining actions continued by its last one or by full braking."""
    n = spec.horizon_steps
    order = sorted(spec.a_lon, reverse=True)
    has_prev = previous is not None and len(previous) > 0
    out = np.zeros((len(order) + 2 * has_prev, n, 2))
    if has_prev:
        prev = np.asarray(previous, dtype=np.float64).reshape(-1, 2)[:n]
        k = len(prev)
        out[:2, :k] = prev
        out[0, k:] = prev[-1]
        out[1, k:, 0] = spec.a_lon[0]
    for j, a in enumerate(order):
        out[2 * has_prev + j, :, 0] = a
    return out


def slow_then_go_seeds(root: EgoState, spec: LatticeSpec, caps: SpeedCaps,
                       firsts: tuple[float, ...] = (0.0, -2.0, -4.0), go: float = 4.0) -> np.ndarray:
    """Active perception along the road: hold or shed speed for the first m steps (each of
    ``firsts``, every m from 1 to the horizon less one), then accelerate at ``go`` as far as
    the speed cap allows, with no lateral motion. Before a blind crest the view opens only
    once the ego is near it: the plan that slows just enough and then drives on is two
    constant phases, which neither a constant seed nor a small A* budget spent near the root
    finds."""
    n = spec.horizon_steps
    a_lon, _ = _lattice_arrays(spec)
    out = np.empty((len(firsts) * max(n - 1, 0), n, 2))
    SK.slow_then_go_into(out, 0, float(root.s), float(root.v_lon), np.asarray(firsts, dtype=np.float64),
                         float(go), a_lon, float(spec.step_s), caps.starts, caps.values)
    return out


def creep_seeds(root: EgoState, spec: LatticeSpec, room: float, speeds: tuple[float, ...] = (1.0, 2.0, 3.0),
                brake: float = -2.0) -> np.ndarray:
    """Active perception at a blind junction: approach the creep stop line ``room`` metres
    ahead at a creep speed and stop short of it. For each of ``speeds``: change speed towards
    it (up at the smallest positive lattice acceleration, down at twice ``brake``), hold it
    for as many steps as still let braking at ``brake`` end at or before the line, then brake
    to rest. A* with a small budget spends it on the fast children that the safety check
    rejects near the line, and the slow plan that edges up to it is found from these. Each
    speed also gives the plans with one and two steps of holding less (stopping up to a
    metre earlier): the danger test's occupancy tables and Ω's foe areas are separate
    over-approximations, and the last fraction of a metre before the line may be in one and
    not in the other."""
    if not math.isfinite(room):
        return _empty(spec)
    up = min((a for a in spec.a_lon if a > 0), default=0.0)
    if up == 0.0 or brake not in spec.a_lon or 2 * brake not in spec.a_lon:
        return _empty(spec)
    a_lon, _ = _lattice_arrays(spec)
    out = np.empty((3 * len(speeds), spec.horizon_steps, 2))
    rows = SK.creep_into(out, 0, float(root.v_lon), float(room), np.asarray(speeds, dtype=np.float64),
                         float(brake), float(up), a_lon, float(spec.step_s))
    return out[:rows]


def lateral_seeds(root: EgoState, spec: LatticeSpec, targets: Sequence[float], a_lons: tuple[float, ...],
                  caps: SpeedCaps) -> np.ndarray:
    """Move to each lateral target (e.g. another lane's centre) and stay, accelerating at each
    of ``a_lons`` as far as the speed cap allows."""
    a_lon, a_lat = _lattice_arrays(spec)
    out = np.empty((len(targets) * len(a_lons), spec.horizon_steps, 2))
    SK.lateral_into(out, 0, float(root.s), float(root.l), float(root.v_lon), float(root.v_lat),
                    np.asarray(targets, dtype=np.float64), np.asarray(a_lons, dtype=np.float64), a_lon, a_lat,
                    float(spec.step_s), float(spec.v_lat_max), caps.starts, caps.values)
    return out


def edge_out_seeds(root: EgoState, spec: LatticeSpec, targets: Sequence[float], caps: SpeedCaps,
                   pairs: tuple[int, ...] = (1, 2, 3), holds: tuple[float, ...] = (0.0, -2.0),
                   commit: tuple[float, ...] = (4.0, 2.0)) -> np.ndarray:
    """Active perception: creep sideways towards a target lane in steps that each end at rest
    laterally (one step of the smallest lateral acceleration out, one back: a lattice-exact
    shift of a_small * dt^2), holding or shedding speed, to look past whatever hides that lane;
    then move over and accelerate. Each rest point is a state the game can certify on its
    own, where a continuous lateral drift towards a hidden lane would not be."""
    small = min((a for a in spec.a_lat if a > 0), default=0.0)
    if small == 0.0 or abs(root.v_lat) > 1e-6:
        return _empty(spec)
    pairs = [p for p in pairs if 2 * p < spec.horizon_steps]
    if not pairs:
        return _empty(spec)
    a_lon, a_lat = _lattice_arrays(spec)
    out = np.empty((len(targets) * len(holds) * len(pairs) * len(commit), spec.horizon_steps, 2))
    SK.edge_out_into(out, 0, float(root.s), float(root.l), float(root.v_lon), float(root.v_lat),
                     np.asarray(targets, dtype=np.float64), np.asarray(pairs, dtype=np.int64),
                     np.asarray(holds, dtype=np.float64), np.asarray(commit, dtype=np.float64), float(small),
                     a_lon, a_lat, float(spec.step_s), float(spec.v_lat_max), caps.starts, caps.values)
    return out


def lane_centres(ctx: PlanningContext, s: float) -> list[float]:
    """Lateral offsets of the lane centres across the road at path arc length ``s``."""
    cross = ctx.game.cross
    i = int(min(max((s - ctx.grid_s0) / ctx.grid_ds, 0), len(cross.n_band) - 1))
    return [float(cross.centre[i, b]) for b in range(int(cross.n_band[i]))]


def planning_seeds(ctx: PlanningContext, obs: Observation, previous: Actions | None,
                   slow_then_go: bool = False) -> np.ndarray:
    """Every seed family for a search from ``obs``, one (m, n, 2) array; ``slow_then_go``
    adds :func:`slow_then_go_seeds` (the hybrid's active perception along the road), except
    behind an observed vehicle ahead in the ego's lane, where accelerating phases are futile,
    and :func:`creep_seeds` towards the next creep stop line."""
    spec = ctx.lattice
    ego = obs.ego
    caps = SpeedCaps.of(ctx)
    centres = lane_centres(ctx, ego.s)
    others = [c for c in centres if abs(c - ego.l) > 1.0]
    go = slow_then_go and math.isinf(leader_room(ctx, obs)(ego))
    parts = [constant_seeds(spec, previous)]
    if go:
        parts.append(slow_then_go_seeds(ego, spec, caps))
    if slow_then_go:
        parts.append(creep_seeds(ego, spec, creep_room(ctx)(ego)))
    parts.append(lateral_seeds(ego, spec, centres, (4.0, 0.0, -4.0), caps))
    parts.append(edge_out_seeds(ego, spec, others, caps))
    return np.concatenate(parts)
