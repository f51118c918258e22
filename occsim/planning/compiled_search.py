"""The compiled A* loop (``_astar_kernel.search_loop``) from the Python search's side: what a
planner hands ``astar.search`` so that the loop after the seeds runs as one kernel call, and
the conversion of its result into search nodes.

A planner opts in with ``compiled=CompiledSearch(ctx, obs, check)``, where ``check`` is its
node check's kernel data (``_node_checks``), which must decide exactly as the Python ``accept``
it replaces (the reference, run when ``compiled`` is not given). The loop then needs the search's
speed limit, lane penalties and tail credit as arrays: those of ``PlanningContext.speed_limit``,
``clearance.lane_penalties``, ``leader_room(ctx, obs)`` and, with ``stop_line``,
``stop_line_room(ctx)``, the only ones the planners use.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.game.ego import EgoState
from occsim.planning import _astar_kernel as AK
from occsim.planning.astar import ARRIVAL_COST
from occsim.planning._node_store import F_ALAT, F_ALON, F_G, F_L, F_S, F_T, F_V, F_VL
from occsim.planning.base import Observation
from occsim.planning.clearance import CLEARANCE_M, leader_poses, stop_lines
from occsim.planning.context import PlanningContext


@dataclass(frozen=True, eq=False)
class CompiledSearch:
    """Attributes:
        ctx: the planning context.  obs: the observation whose obstacles are the leaders of
            the tail credit (``leader_room``).  check: the node check's kernel data.
        stop_line: whether the tail pays for the room to the next stop line.
    """

    ctx: PlanningContext
    obs: Observation
    check: object
    stop_line: bool = True

    def env(self, n_steps: int, t_end: float, max_expansions: int, max_checks: int) -> AK.SearchEnv:
        ctx = self.ctx
        spec = ctx.lattice
        o = self.obs.obstacles
        ld = np.zeros((len(o), 7))
        if len(o):
            for q, ((s, l, ok), (s1, _, ok1)) in enumerate(leader_poses(ctx, o, t_end)):
                ld[q] = (s, l, float(ok), s1, float(ok1), o.length[q], o.width[q])
        grid = ctx.game.grid
        line = stop_lines(ctx) if self.stop_line else np.zeros(1)
        return AK.SearchEnv(
            int(n_steps), int(max_expansions), int(max_checks),
            np.ascontiguousarray(ctx.limit_starts, dtype=np.float64),
            np.ascontiguousarray(ctx.limit_values, dtype=np.float64),
            np.ascontiguousarray(ctx.route.lane_start_s, dtype=np.float64),
            np.ascontiguousarray(ctx.route_lane_widths, dtype=np.float64), float(ctx.limits.width / 2),
            float(spec.tail_s), float(-min(spec.a_lon)), bool(len(o) > 0), ld, float(ctx.limits.length / 2),
            float(CLEARANCE_M), bool(self.stop_line), np.ascontiguousarray(line, dtype=np.float64),
            float(grid.s0), float(grid.ds), int(grid.n_s), float(ARRIVAL_COST))

    def run(self, search, seed_x: np.ndarray, seed_a: np.ndarray, seed_c: np.ndarray) -> tuple[list, bool]:
        """``search`` (an ``astar._Search``) with its seeds (``seed_rows``: states, actions and
        edge costs without the tail): the plan's nodes as (state, action, g) from the root and
        whether it is complete."""
        root, n = search.root, search.n_steps
        E = self.env(n, search.times[-1], search.max_expansions, search.max_checks)
        status, path, expanded, generated = AK.search_loop(
            (float(root.s), float(root.l), float(root.v_lon), float(root.v_lat), float(root.t)), search.step, E,
            self.check, np.ascontiguousarray(seed_x), seed_a, np.ascontiguousarray(seed_c))
        search.expanded, search.generated = int(expanded), int(generated)
        rows = [(root if q == 0 else EgoState(s=r[F_S], l=r[F_L], v_lon=r[F_V], v_lat=r[F_VL], t=r[F_T]),
                 (r[F_ALON], r[F_ALAT]), r[F_G]) for q, r in enumerate(path.tolist())]
        return rows, status in (AK.RES_INCUMBENT, AK.RES_POPPED)
