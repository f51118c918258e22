"""Where the ego's follower duty can hold, at one pose of the ego: the game's side of the
hidden set's duty history (docs/DESIGN.md §1.2).

The hidden set decides which shadows are bound (``HiddenSet.bind_followers``,
``hidden/follower_duty.py: bound_flags``); it needs to know on which lanes the ego is
certainly present and where its rear and stopping point are there. Both come from the same
occupancy tables the danger test reads (``game/occupancy.py``), so the tracker, the planner's
nodes and the danger test agree on presence:

- *presence*: the table cell of the pose says the ego is certainly in the lane (own-direction
  lanes only: the duty binds followers in the ego's own direction);
- *rear*: the lowest lane arc length the cell's footprints may touch, at most the ego's true
  rear (the cell's inflation is its only cost);
- *stopping point*: that rear plus ``v_lon^2 / (2 |a_lon_min|)``, the ego's braking distance
  along the route (exact on lanes parallel to the route, which own-direction lanes are).
"""

from __future__ import annotations

import math

import numpy as np

from occsim.game.context import GameContext
from occsim.game.ego import EgoState
from occsim.hidden.follower_duty import EgoOnLanes, ego_stopping_point
from occsim.hidden.hidden_set import HiddenSet
from occsim.game.kernels.binding import bound_row_kernel
from occsim.hidden.kernels import BOUND_NO


def present_lanes(ctx: GameContext, s: float, l: float, v_lon: float, v_lat: float, lanes) -> list[tuple[int, float]]:
    """(lane, rear bound [m]) for each own-direction lane among ``lanes`` (indices into
    ``ctx.graph``) in which the ego at route pose (``s``, ``l`` [m]) moving at (``v_lon``,
    ``v_lat`` [m/s]) is certainly present: the tables' cell lookups (``OccupancyTables.present``
    and ``interval``, whose lowest touched arc length is the rear bound) on the pose's one cell.
    Plain floats: a planner calls it for every search node and its edge's poses."""
    psi = math.atan2(v_lat, v_lon) if v_lon > 0 or v_lat != 0 else 0.0
    g = ctx.grid   # RouteGrid.cell in plain floats (it costs more than the rest with numpy's floor)
    i = math.floor((s - g.s0) / g.ds)
    j = math.floor((l - g.l0) / g.dl)
    if not (0 <= i < g.n_s and 0 <= j < g.n_l) or abs(psi) > g.psi_max:
        return []
    p = min(math.floor((psi + g.psi_max) / (2 * g.psi_max / g.n_psi)), g.n_psi - 1)
    tb = ctx.tables
    out = []
    for k in lanes:
        if ctx.lane_slot[k] < 0 or tb.nw[k] == 0 or not tb.i0[k] <= i < tb.i0[k] + tb.nw[k]:
            continue
        row = int(tb.off[k] + i - tb.i0[k])
        lo = float(tb.LO[0, row, j, p])
        if tb.PRES[0, row, j, p] and lo <= tb.HI[0, row, j, p]:
            out.append((k, lo))
    return out


def ego_on_lanes(ego: EgoState, lanes, ctx: GameContext) -> EgoOnLanes:
    """The lanes among ``lanes`` (indices into ``ctx.graph``) in which the ego at ``ego`` is
    certainly present, with its rear and stopping point on each (lower bounds) [m]."""
    brake = abs(float(ctx.limits.a_lon_min))
    found = present_lanes(ctx, float(ego.s), float(ego.l), float(ego.v_lon), float(ego.v_lat),
                          sorted(set(np.asarray(lanes, dtype=np.int64).tolist())))
    v = max(float(ego.v_lon), 0.0)
    return EgoOnLanes(lane=np.array([k for k, _ in found], dtype=np.int64),
                      rear=np.array([e for _, e in found], dtype=float),
                      stop=np.array([ego_stopping_point(e, v, brake) for _, e in found], dtype=float), ego_brake=brake)


def bind_followers(hidden: HiddenSet, ego: EgoState, ctx: GameContext, edge=None) -> HiddenSet:
    """``hidden`` with its follower flags set for the ego at ``ego`` (the tracker's update at
    the ego's true pose, a planner node's at its planned pose). ``edge``: as for
    ``bound_row``."""
    return hidden if len(hidden) == 0 else hidden.with_bound_row(bound_row(hidden, ego, ctx, edge))


def bound_row(hidden: HiddenSet, ego: EgoState, ctx: GameContext, edge=None) -> np.ndarray:
    """The follower flags of ``hidden`` for the ego at ``ego`` as the set's kernel row
    (``HiddenSet.bound_row``), without building the set: a planner's node builds one set per
    distinct row. ``edge``: ``(start, a_lon, a_lat, n_between, tick)``, the state the flags
    were last set at (``EgoState``), the edge's accelerations [m/s^2] and its ``n_between``
    poses ``tick`` [s] apart after ``start`` and before ``ego``; a flag survives only on a
    lane the ego is certainly present in at all of them (the duty ends when the ego leaves
    the lane). One kernel call (``kernels.binding``); ``bound_row_reference`` is its plain
    twin."""
    if edge is None:
        start, a_lon, a_lat, n_between, tick = ego, 0.0, 0.0, 0, 0.0
    else:
        start, a_lon, a_lat, n_between, tick = edge
    model = hidden.model
    return ctx.call(bound_row_kernel, ctx.kernel, hidden.state, model.cap,
                    (float(ego.s), float(ego.l), float(ego.v_lon), float(ego.v_lat)),
                    (float(start.s), float(start.l), float(start.v_lon), float(start.v_lat), float(a_lon),
                     float(a_lat)), int(n_between), float(tick), float(model.odd.a_max), float(model.odd.d_max),
                    float(ctx.danger.follower_delay), abs(float(ctx.limits.a_lon_min)))


def bound_row_reference(hidden: HiddenSet, ego: EgoState, ctx: GameContext, between=()) -> np.ndarray:
    """Plain twin of ``bound_row`` (``between``: the edge's poses as ``EgoState`` or (s, l,
    v_lon, v_lat) in plain floats, or a function giving them)."""
    sh = hidden.as_arrays()
    own = sh.lane[ctx.lane_slot[sh.lane] >= 0]   # the duty binds in the ego's own direction only
    on = ego_on_lanes(ego, own, ctx) if len(own) else EgoOnLanes.nowhere(abs(float(ctx.limits.a_lon_min)))
    if len(on.lane) == 0:
        return np.full(len(hidden), BOUND_NO)
    held = None
    if sh.bound.any():
        lanes = set(sh.lane[sh.bound].tolist()) & set(on.lane.tolist())
        states = between() if callable(between) else between
        if lanes and len(states):
            for state in states:
                if isinstance(state, EgoState):
                    state = (state.s, state.l, state.v_lon, state.v_lat)
                lanes &= {k for k, _ in present_lanes(ctx, *state, sorted(lanes))}
                if not lanes:
                    break
            held = np.array(sorted(lanes), dtype=np.int64)
    return hidden.bound_row(on, ctx.danger.follower_delay, held)
