"""The hybrid planner's node check as kernel data (``_node_checks.HybridCheck``): what its
Python ``accept`` computes lazily per planning depth (the observed vehicles' bodies and
predicted occluders, the adversaries' reach, the observed vehicles as a node sees them), here
computed for every depth of one search up front, and the root's hidden set."""

from __future__ import annotations

import numpy as np
from numba.typed import List

from occsim.game.kernels.context import KernelObserved, KernelShadows
from occsim.perception.kernels.layout import OccluderArrays, SampleArrays, TerrainArrays
from occsim.perception.terrain import Terrain
from occsim.perception.visibility import BLOCK_SIZE, DEFAULT_BINS
from occsim.planning._node_checks import HybridCheck
from occsim.planning.base import Observation
from occsim.planning.clearance import EdgeChecker
from occsim.planning.context import PlanningContext
from occsim.planning.threats import AdversaryReach, observed_bodies

_FLAT = Terrain.flat()


def _own(a, dtype=None) -> np.ndarray:
    # writable contiguous copies: a typed list holds one array type, and read-only arrays
    # are a type of their own (empty arrays get the dtype they would have had)
    a = np.asarray(a)
    return np.array(a, dtype=dtype if dtype is not None else a.dtype, copy=True, order="C")


def hybrid_check(ctx: PlanningContext, obs: Observation, edges: EdgeChecker, reach: AdversaryReach,
                 n_between: int, tick: float) -> HybridCheck:
    """The check data of one search from ``obs`` (``edges``, ``reach``: the search's own)."""
    spec, game = ctx.lattice, ctx.game
    dt, n = spec.step_s, spec.horizon_steps
    times = [obs.ego.t]   # the nodes' times, accumulated as the search accumulates them
    for _ in range(n):
        times.append(times[-1] + dt)
    bodies, adv, ko, occ = List(), List(), List(), List()
    for j in range(n + 1):
        jj = max(j, 1)   # depth 0 is never read: a copy of depth 1 keeps the lists' types
        b = observed_bodies(obs.obstacles, ctx.graph, jj * dt)
        bodies.append((_own(b.off, np.int64), _own(b.lo, np.float64), _own(b.hi, np.float64)))
        a = reach.at(jj * dt)
        adv.append(KernelShadows(_own(a.lane, np.int64), _own(a.lo, np.float64), _own(a.hi, np.float64),
                                 _own(a.v_hi, np.float64), _own(a.open_rear, np.bool_), _own(a.bound, np.bool_)))
        o = game.kernel_observed(obs.obstacles, times[jj], as_seen_then=True)
        ko.append(KernelObserved(*(_own(x, np.int64 if f == "lane" else np.float64) for f, x in zip(o._fields[:-1], o[:-1])),
                                 float(o.dt)))
        c = ctx.predicted_occluders(times[jj] - obs.t, obs.obstacles).kernel_arrays()
        occ.append(OccluderArrays(_own(c.xy), _own(c.off), _own(c.veh), _own(c.convex), _own(c.box)))
    smp = ctx.samples
    ter = _FLAT if ctx.terrain is None else ctx.terrain
    path = ctx.route.path
    prow = np.column_stack([path.xy[:-1], path._tangent]).astype(np.float64)
    root = _own(obs.hidden.state)
    model = obs.hidden.model
    priors, children = List([root]), List([root])
    return HybridCheck(
        edges.kernel_check(), game.kernel, game.work, model.kernel, _own(model.cap),
        float(model.odd.a_max), float(model.odd.d_max), float(game.danger.follower_delay),
        abs(float(game.limits.a_lon_min)), int(n_between), float(tick), float(dt), float(obs.t),
        bodies, adv, ko, occ,
        SampleArrays(smp.xyz, smp.blocks, BLOCK_SIZE, smp.lane_of, len(smp.lane_ids), smp.s),
        TerrainArrays(ter.xy, ter.offsets, ter.plane), float(ctx.sensor_height), float(ctx.sensor_range),
        float(ctx.odd.h_min), int(DEFAULT_BINS), _own(ctx.sample_lane, np.int64), _own(smp.s), int(len(ctx.graph)),
        _own(path.s), np.ascontiguousarray(prow), _own(path.z), float(ctx.sensor_offset),
        priors, List([float(obs.hidden.t)]), children, List([False]))
