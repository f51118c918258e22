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
    centres = lane_centres(ctx, view.ego.s)
    return (constant_seeds(spec, previous)
            + lateral_seeds(view.ego, spec, centres, (4.0, 0.0, -4.0), ctx.speed_limit))
