"""The reference twin of ``seeds`` and of ``astar._Search.seed_plans``: the seed families as
plain Python lists of (a_lon, a_lat) tuples, and the seeds' kinematics and costs in numpy,
step by step. ``seeds`` (numba, whole (m, n, 2) action arrays) and ``astar`` must agree with
these bit for bit (tests/planning/test_seeds_agreement.py).

Whole-horizon seed plans give A* an incumbent to beat from the first millisecond, so a tight
node budget still returns a good, fully checked plan: A* with an optimistic heuristic spends a
small budget near the root; long manoeuvres that only pay off late (pulling out past an
occluder, then overtaking) are found through seeds.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from occsim.game.ego import EgoState
from occsim.planning.astar import Node
from occsim.planning.clearance import creep_room, leader_room
from occsim.planning.context import PlanningContext
from occsim.planning.lattice import LatticeSpec, edge_ends, lat_step, lon_step
from occsim.planning.base import Observation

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


# An edge's longitudinal and lateral motions are independent (a box of accelerations per
# step), so a seed is a longitudinal profile zipped with a lateral one, each computed once.

def _lon_profile(s: float, v: float, want: float, n: int, spec: LatticeSpec,
                 v_cap: Callable[[float], float]) -> tuple[list[float], list[tuple[float, float]]]:
    """n accelerations towards ``want`` under the cap, and the (s, v_lon) after each."""
    acc, at = [], []
    for _ in range(n):
        a = _a_lon_towards(spec, v, want, v_cap(s))
        acc.append(a)
        s, v = lon_step(s, v, a, spec.step_s)
        at.append((s, v))
    return acc, at


def _lat_profile(l: float, vl: float, target: float, n: int, spec: LatticeSpec) -> list[float]:
    out = []
    for _ in range(n):
        a = _lateral_step(l, vl, target, spec)
        out.append(a)
        l, vl = lat_step(l, vl, a, spec.step_s)
    return out


def lateral_seeds(root: EgoState, spec: LatticeSpec, targets: list[float], a_lons: tuple[float, ...],
                  v_cap: Callable[[float], float]) -> list[Actions]:
    """Move to each lateral target (e.g. another lane's centre) and stay, accelerating at each
    of ``a_lons`` as far as the speed cap allows."""
    n = spec.horizon_steps
    lons = [_lon_profile(root.s, root.v_lon, want, n, spec, v_cap)[0] for want in a_lons]
    out = []
    for target in targets:
        lat = _lat_profile(root.l, root.v_lat, target, n, spec)
        out.extend(list(zip(lon, lat)) for lon in lons)
    return out


def slow_then_go_seeds(root: EgoState, spec: LatticeSpec, v_cap: Callable[[float], float],
                       firsts: tuple[float, ...] = (0.0, -2.0, -4.0), go: float = 4.0) -> list[Actions]:
    """Active perception along the road: hold or shed speed for the first m steps (each of
    ``firsts``, every m from 1 to the horizon less one), then accelerate at ``go`` as far as
    the speed cap allows, with no lateral motion. Before a blind crest the view opens only
    once the ego is near it: the plan that slows just enough and then drives on is two
    constant phases, which neither a constant seed nor a small A* budget spent near the root
    finds."""
    n = spec.horizon_steps
    out = []
    for first in firsts:
        acc, at = _lon_profile(root.s, root.v_lon, first, n - 1, spec, v_cap)
        for m in range(1, n):
            s, v = at[m - 1]
            rest = _lon_profile(s, v, go, n - m, spec, v_cap)[0]
            out.append([(a, 0.0) for a in acc[:m] + rest])
    return out


def creep_seeds(root: EgoState, spec: LatticeSpec, room: float, speeds: tuple[float, ...] = (1.0, 2.0, 3.0),
                brake: float = -2.0) -> list[Actions]:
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
        return []
    n, dt = spec.horizon_steps, spec.step_s
    up = min((a for a in spec.a_lon if a > 0), default=0.0)
    if up == 0.0 or brake not in spec.a_lon or 2 * brake not in spec.a_lon:
        return []
    out = []
    for c in speeds:
        fits = []
        for hold in range(n + 1):
            acts, s, v, held = [], 0.0, root.v_lon, 0
            for _ in range(n):
                if held < hold and abs(v - c) > 1e-9:
                    a = up if v < c else 2 * brake
                    if (v < c and v + a * dt > c + 1e-9) or (v > c and v + a * dt < c - 1e-9):
                        a = (c - v) / dt
                        if a not in spec.a_lon:
                            a = up if v < c else 2 * brake
                elif held < hold:
                    a, held = 0.0, held + 1
                else:
                    a = max(brake, -v / dt) + 0.0   # no -0.0 in a plan
                    if a not in spec.a_lon:
                        a = brake
                v1 = max(v + a * dt, 0.0)
                s += 0.5 * (v + v1) * dt
                v = v1
                acts.append((a, 0.0))
            if s + v * v / (-2 * brake) <= room + 1e-9:
                fits.append(acts)
            else:
                break
        for acts in fits[-1:-4:-1]:
            if acts not in out:
                out.append(acts)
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
    n_all = spec.horizon_steps
    pairs = [p for p in pairs if 2 * p < n_all]
    if not pairs:
        return []
    longest = 2 * max(pairs)
    # per hold: the creep's longitudinal profile and the (s, v) after each of its steps
    creeps = {hold: _lon_profile(root.s, root.v_lon, hold, longest, spec, v_cap) for hold in holds}
    out = []
    for target in targets:
        d = float(np.sign(target - root.l))
        # the creep's lateral half and the (l, v_lat) after each of its steps
        l, vl, lat_c, lat_at = root.l, root.v_lat, [], [(root.l, root.v_lat)]
        for k in range(longest):
            al = d * small if k % 2 == 0 else -d * small
            lat_c.append(al)
            l, vl = lat_step(l, vl, al, dt)
            lat_at.append((l, vl))
        for hold in holds:
            acc, at = creeps[hold]
            for n in pairs:
                m = 2 * n
                (s, v), (l, vl) = at[m - 1], lat_at[m]
                prefix = list(zip(acc[:m], lat_c[:m]))
                lat = _lat_profile(l, vl, target, n_all - m, spec)
                for want in commit:
                    out.append(prefix + list(zip(_lon_profile(s, v, want, n_all - m, spec, v_cap)[0], lat)))
    return out


def lane_centres(ctx: PlanningContext, s: float) -> list[float]:
    """Lateral offsets of the lane centres across the road at path arc length ``s``."""
    cross = ctx.game.cross
    i = int(min(max((s - ctx.grid_s0) / ctx.grid_ds, 0), len(cross.n_band) - 1))
    return [float(cross.centre[i, b]) for b in range(int(cross.n_band[i]))]


def planning_seeds(ctx: PlanningContext, obs: Observation, previous: Actions | None,
                   slow_then_go: bool = False) -> list[Actions]:
    """Every seed family for a search from ``obs``; ``slow_then_go`` adds
    :func:`slow_then_go_seeds` (the hybrid's active perception along the road), except behind
    an observed vehicle ahead in the ego's lane, where accelerating phases are futile, and
    :func:`creep_seeds` towards the next creep stop line."""
    spec = ctx.lattice
    ego = obs.ego
    centres = lane_centres(ctx, ego.s)
    others = [c for c in centres if abs(c - ego.l) > 1.0]
    go = slow_then_go and math.isinf(leader_room(ctx, obs)(ego))
    return (constant_seeds(spec, previous)
            + (slow_then_go_seeds(ego, spec, ctx.speed_limit) if go else [])
            + (creep_seeds(ego, spec, creep_room(ctx)(ego)) if slow_then_go else [])
            + lateral_seeds(ego, spec, centres, (4.0, 0.0, -4.0), ctx.speed_limit)
            + edge_out_seeds(ego, spec, others, ctx.speed_limit))


def seed_plans_reference(search, seqs: list
                         ) -> list[tuple[float, int, np.ndarray, list[tuple[float, float]], list[float]]]:
    """``astar._Search.seed_plans`` of the search ``search`` step by step in numpy: (cost,
    index, states (n, 4), actions, edge costs) of every seed whose kinematics stay inside the
    lattice's limits (what each plan would cost if it passed every check)."""
    if not len(seqs):
        return []
    n_steps, dt, root, v_cap, v_cap_many = search.n_steps, search.dt, search.root, search.v_cap, search.v_cap_many
    acts = np.array(seqs, dtype=np.float64).reshape(len(seqs), n_steps, 2)
    m = len(seqs)
    X = np.empty((m, n_steps, 4))
    cost = np.empty((m, n_steps))
    s, l, v, vl = (np.full(m, x) for x in (root.s, root.l, root.v_lon, root.v_lat))
    ok = np.ones(m, dtype=bool)
    for k in range(n_steps):
        cap = v_cap_many(s) if v_cap_many is not None else np.array([v_cap(x) for x in s.tolist()])
        s1, l, v, vl = edge_ends(s, l, v, vl, acts[:, k, 0], acts[:, k, 1], dt)
        ok &= (v <= cap + 1e-9) & (np.abs(vl) <= search.spec.v_lat_max + 1e-9)
        cost[:, k] = np.maximum(cap * dt - (s1 - s), 0.0)
        s = s1
        X[:, k] = np.column_stack((s, l, v, vl))
    cost += search.penalty(X[:, :, 0].ravel(), X[:, :, 1].ravel(), acts[:, :, 0].ravel(),
                           acts[:, :, 1].ravel()).reshape(m, n_steps)
    out = []
    for i in np.nonzero(ok)[0].tolist():
        costs = cost[i].tolist()
        fs, fl, fv, fvl = X[i, -1].tolist()
        costs[-1] += search.tail_cost(EgoState(s=fs, l=fl, v_lon=fv, v_lat=fvl, t=search.times[-1]))
        g = 0.0
        for c in costs:
            g += c
        out.append((g, i, X[i], [(float(x), float(y)) for x, y in acts[i].tolist()], costs))
    return out


def seed_incumbent_reference(search, seeds) -> None:
    """``astar._Search.seed_incumbent`` of the search ``search`` with the reference's seed
    plans: check the seeds cheapest first (each (node, action) once); the first that passes
    is the incumbent, and every seed that could not beat it costs no check."""
    n_steps, times, accept = search.n_steps, search.times, search.accept
    seen = {}   # nodes hash by identity
    order = sorted(seed_plans_reference(search, [q[:n_steps] for q in seeds or () if len(q) >= n_steps]),
                   key=lambda p: (p[0], p[1]))
    for cost, _, states, acts, costs in order:
        if (search.incumbent is not None and cost >= search.incumbent.g) or search.generated >= search.max_checks:
            break
        node = search.start
        for k, (a, c) in enumerate(zip(acts, costs)):
            key = (node, a[0], a[1])
            if key not in seen:
                if search.generated >= search.max_checks:
                    node = None
                    break
                search.generated += 1
                cs, cl, cv, cvl = states[k].tolist()
                child = EgoState(s=cs, l=cl, v_lon=cv, v_lat=cvl, t=times[k])
                ok, payload = accept(node, child, a)
                seen[key] = Node(k=node.k + 1, state=child, action=a, g=node.g + c, parent=node,
                                 payload=payload) if ok else None
            node = seen[key]
            if node is None:
                break
        if node is not None:
            search.incumbent = node
    search.bound = search.incumbent.g if search.incumbent is not None else np.inf
