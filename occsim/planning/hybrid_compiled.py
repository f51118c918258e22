"""The hybrid planner's node check as kernel data (``_node_checks.HybridCheck``): what its
Python ``accept`` computes lazily per planning depth (the observed vehicles' bodies and
predicted occluders, the adversaries' reach, the observed vehicles as a node sees them), here
computed for every depth of one search up front and packed as arrays, one row (or one run of
rows) per depth."""

from __future__ import annotations

import numpy as np
from numba.typed import List

from occsim.hidden import kernels as HK
from occsim.planning._node_checks import HybridCheck, HybridFixed, reset_payloads
from occsim.planning.base import Observation
from occsim.planning.clearance import EdgeChecker
from occsim.planning.context import PlanningContext
from occsim.planning.threats import AdversaryReach, observed_bodies

_KO_FLOATS = ("s", "v", "length", "width", "x", "y", "yaw")
_ADV = (("lane", np.int64), ("lo", np.float64), ("hi", np.float64), ("v_hi", np.float64),
        ("open_rear", np.bool_), ("bound", np.bool_))


def hybrid_fixed(ctx: PlanningContext, model) -> HybridFixed:
    """What a planner's compiled checks keep over an episode (``model``: the hidden set's),
    with the typed lists its searches keep their node payloads in."""
    game, spec = ctx.game, ctx.lattice
    tick = game.manoeuvres.dt
    path = ctx.route.path
    prow = np.ascontiguousarray(np.column_stack([path.xy[:-1], path._tangent]).astype(np.float64))
    empty = np.zeros((HK.NCOL, 0))
    return HybridFixed(
        game.kernel, game.work, model.kernel, model.cap, float(model.odd.a_max), float(model.odd.d_max),
        float(game.danger.follower_delay), abs(float(game.limits.a_lon_min)),
        int(round(spec.step_s / tick)) - 1, float(tick), float(spec.step_s),
        ctx.clearing.kernel, path.s, prow, path.z, float(ctx.sensor_offset),
        List([empty]), List([0.0]), List([empty]), List([False]))


def _runs(parts: list, dtype) -> tuple[np.ndarray, np.ndarray]:
    """Arrays of one field per depth, concatenated, with the first row of each depth."""
    base = np.zeros(len(parts) + 1, dtype=np.int64)
    base[1:] = np.cumsum([len(p) for p in parts])
    return np.ascontiguousarray(np.concatenate(parts).astype(dtype, copy=False)) if parts else np.zeros(0, dtype), base


def hybrid_check(ctx: PlanningContext, obs: Observation, edges: EdgeChecker, reach: AdversaryReach,
                 fixed: HybridFixed) -> HybridCheck:
    """The check data of one search from ``obs`` (``edges``, ``reach``: the search's own;
    ``fixed``: the planner's ``hybrid_fixed``)."""
    spec, game = ctx.lattice, ctx.game
    dt, n = spec.step_s, spec.horizon_steps
    times = [obs.ego.t]   # the nodes' times, accumulated as the search accumulates them
    for _ in range(n):
        times.append(times[-1] + dt)
    depths = [max(j, 1) for j in range(n + 1)]   # row 0 is never read: a copy of depth 1
    bodies = [observed_bodies(obs.obstacles, ctx.graph, j * dt) for j in depths]
    b_lo, b_base = _runs([b.lo for b in bodies], np.float64)
    b_hi, _ = _runs([b.hi for b in bodies], np.float64)
    b_off = np.ascontiguousarray(np.stack([b.off for b in bodies]).astype(np.int64))
    advs = [reach.at(j * dt) for j in depths]
    adv = [_runs([getattr(a, f) for a in advs], dt_)[0] for f, dt_ in _ADV]
    _, a_base = _runs([a.lane for a in advs], np.int64)
    kos = [game.kernel_observed(obs.obstacles, times[j], as_seen_then=True) for j in depths]
    ko_lane = np.ascontiguousarray(np.stack([np.asarray(k.lane, dtype=np.int64) for k in kos]))
    ko = [np.ascontiguousarray(np.stack([np.asarray(getattr(k, f), dtype=np.float64) for k in kos]))
          for f in _KO_FLOATS]
    ko_dt = np.array([float(k.dt) for k in kos])
    occs = [ctx.predicted_occluders(times[j] - obs.t, obs.obstacles).kernel_arrays() for j in depths]
    occ = [np.ascontiguousarray(np.stack([getattr(c, f) for c in occs])) for f in ("xy", "off", "veh", "convex", "box")]
    D = HybridCheck(fixed, edges.kernel_check(), float(obs.t), b_off, b_base, b_lo, b_hi, a_base, *adv, ko_lane, *ko,
                    ko_dt, *occ)
    reset_payloads(D, np.array(obs.hidden.state, dtype=np.float64, order="C"), float(obs.hidden.t))
    return D
