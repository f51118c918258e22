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
from occsim.hidden.kernels import BOUND_NO


def ego_on_lanes(ego: EgoState, lanes, ctx: GameContext) -> EgoOnLanes:
    """The lanes among ``lanes`` (indices into ``ctx.graph``) in which the ego at ``ego`` is
    certainly present, with its rear and stopping point on each (lower bounds) [m]."""
    brake = abs(float(ctx.limits.a_lon_min))
    psi = math.atan2(ego.v_lat, ego.v_lon) if ego.v_lon > 0 or ego.v_lat != 0 else 0.0
    try:
        i, j, p = ctx.grid.cell(ego.s, ego.l, psi)
    except ValueError:
        return EgoOnLanes.nowhere(brake)
    tb = ctx.tables
    ks, rears = [], []
    for k in sorted(set(np.asarray(lanes, dtype=np.int64).tolist())):
        # the tables' cell lookups (OccupancyTables.present / interval) on the one cell
        if ctx.lane_slot[k] < 0 or tb.nw[k] == 0 or not tb.i0[k] <= i < tb.i0[k] + tb.nw[k]:
            continue
        row = int(tb.off[k] + i - tb.i0[k])
        lo = float(tb.LO[0, row, j, p])
        if not tb.PRES[0, row, j, p] or lo > tb.HI[0, row, j, p]:
            continue
        ks.append(k)
        rears.append(lo)
    v = max(float(ego.v_lon), 0.0)
    stop = [ego_stopping_point(e, v, brake) for e in rears]
    return EgoOnLanes(lane=np.array(ks, dtype=np.int64), rear=np.array(rears, dtype=float),
                      stop=np.array(stop, dtype=float), ego_brake=brake)


def bind_followers(hidden: HiddenSet, ego: EgoState, ctx: GameContext, between=()) -> HiddenSet:
    """``hidden`` with its follower flags set for the ego at ``ego`` (the tracker's update at
    the ego's true pose, a planner node's at its planned pose). ``between``: as for
    ``bound_row``."""
    return hidden if len(hidden) == 0 else hidden.with_bound_row(bound_row(hidden, ego, ctx, between))


def bound_row(hidden: HiddenSet, ego: EgoState, ctx: GameContext, between=()) -> np.ndarray:
    """The follower flags of ``hidden`` for the ego at ``ego`` as the set's kernel row
    (``HiddenSet.bound_row``), without building the set: a planner's node builds one set per
    distinct row. ``between``: the ego's poses since the flags were last set (a planning
    edge's 0.1 s states before its end, as ``EgoState``), or a function giving them (called
    only when a flag could survive); a flag survives only on a lane the ego is certainly
    present in at all of them (the duty ends when the ego leaves the lane)."""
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
                lanes &= set(ego_on_lanes(state, sorted(lanes), ctx).lane.tolist())
                if not lanes:
                    break
            held = np.array(sorted(lanes), dtype=np.int64)
    return hidden.bound_row(on, ctx.danger.follower_delay, held)
