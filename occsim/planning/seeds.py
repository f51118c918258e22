"""Whole-horizon seed plans for the search: they give A* an incumbent to beat from the
first millisecond, so a tight time budget still returns a good, fully checked plan."""

from __future__ import annotations

from occsim.planning.astar import constant_seeds, lateral_seeds
from occsim.planning.context import PlanningContext
from occsim.planning.world import WorldView


def lane_centres(ctx: PlanningContext, s: float) -> list[float]:
    """Lateral offsets of the lane centres across the road at path arc length ``s``."""
    cross = ctx.game.cross
    i = int(min(max((s - ctx.grid_s0) / ctx.grid_ds, 0), len(cross.n_band) - 1))
    return [float(cross.centre[i, b]) for b in range(int(cross.n_band[i]))]


def planning_seeds(ctx: PlanningContext, view: WorldView, previous) -> list:
    spec = ctx.lattice
    ego = view.ego
    centres = lane_centres(ctx, ego.s)
    # edge part of the way towards each other lane first (a look past what hides it), holding
    # speed for a few steps, then commit
    stages = [(ego.l + f * (c - ego.l), k, 0.0) for c in centres if abs(c - ego.l) > 1.0
              for f in (0.3, 0.45) for k in (2, 4, 6)]
    return (constant_seeds(spec, previous)
            + lateral_seeds(ego, spec, centres, (4.0, 0.0, -4.0), ctx.speed_limit, stages=stages))
