"""Lanes of interest: the part of the lane graph from which a hidden vehicle can reach the
ego's route corridor, as flat arrays for the hidden-set and danger-zone kernels."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.road.lanes import Lane, RoadNetwork
from occsim.road.route import Route


@dataclass(frozen=True, eq=False)
class LaneGraph:
    """A directed graph of lanes of interest, indexed 0..K-1.

    Attributes:
        lanes: the lanes, in index order.
        lane_ids: their ids.
        length: (K,) lane lengths [m].
        speed_limit: (K,) legal speeds [m/s].
        successors: per lane, indices of successor lanes inside the graph.
        predecessors: per lane, indices of predecessor lanes inside the graph.
        is_source: (K,) True where vehicles may enter the lane's upstream end from outside the
            graph at any time (the network boundary, or where the upstream search was cut).
    """

    lanes: tuple[Lane, ...]
    lane_ids: tuple[str, ...]
    length: np.ndarray
    speed_limit: np.ndarray
    successors: tuple[tuple[int, ...], ...]
    predecessors: tuple[tuple[int, ...], ...]
    is_source: np.ndarray

    def index(self, lane_id: str) -> int:
        try:
            return self.lane_ids.index(lane_id)
        except ValueError:
            raise KeyError(f"lane {lane_id!r} is not a lane of interest") from None

    def __len__(self) -> int:
        return len(self.lane_ids)

    def downstream(self, i: int, max_dist: float) -> list[tuple[int, float]]:
        """Lanes reachable from lane ``i`` with the offset of their start in lane-``i``
        arc length (lane ``i`` itself at offset 0), following successors while the offset is
        below ``max_dist`` [m]. A lane reached along several paths appears once per path."""
        out: list[tuple[int, float]] = [(i, 0.0)]
        stack = [(i, 0.0, (i,))]
        while stack:
            j, off, seen = stack.pop()
            nxt_off = off + float(self.length[j])
            if nxt_off >= max_dist:
                continue
            for k in self.successors[j]:
                if k in seen:
                    continue
                out.append((k, nxt_off))
                stack.append((k, nxt_off, seen + (k,)))
        return out

    @staticmethod
    def from_lanes(net: RoadNetwork, lane_ids: list[str] | tuple[str, ...],
                   closed_sources: frozenset[str] = frozenset()) -> "LaneGraph":
        """A graph over the given lanes. A lane is a source when some predecessor (or, for a
        lane with none, the network boundary) lies outside the set, unless it is named in
        ``closed_sources``."""
        ids = tuple(dict.fromkeys(lane_ids))
        pos = {lid: k for k, lid in enumerate(ids)}
        lanes = tuple(net.lane(l) for l in ids)
        succ = tuple(tuple(pos[s] for s in ln.successors if s in pos) for ln in lanes)
        pred = tuple(tuple(pos[p] for p in ln.predecessors if p in pos) for ln in lanes)
        source = np.array([
            (ln.id not in closed_sources)
            and (not ln.predecessors or any(p not in pos for p in ln.predecessors))
            for ln in lanes], dtype=bool)
        arrays = [np.array([ln.length for ln in lanes]), np.array([ln.speed_limit for ln in lanes]), source]
        for a in arrays:
            a.setflags(write=False)
        return LaneGraph(lanes=lanes, lane_ids=ids, length=arrays[0], speed_limit=arrays[1],
                         successors=succ, predecessors=pred, is_source=arrays[2])


def lanes_of_interest(net: RoadNetwork, route: Route, *, corridor_halfwidth: float | None = None,
                      upstream_m: float = 200.0) -> LaneGraph:
    """Lanes a hidden vehicle could use to reach the ego's route corridor.

    The corridor is the route's reference path buffered by ``corridor_halfwidth`` (default:
    1.6 x the widest route lane, which covers the ego's lane and the adjacent or oncoming
    lane). Every lane whose centreline enters the corridor is of interest (own lanes ahead,
    the oncoming lane, crossing and merging lanes, junction internal lanes), and so is every
    lane the ego may move into beside a route lane however far out (the same-direction lanes
    to its left and the opposite edge's lanes: the game's lateral targets, on a multi-lane
    road beyond the corridor), and their predecessors up to ``upstream_m`` upstream. The ego's
    own lanes behind its route are included like any other.
    """
    from shapely.geometry import LineString

    if corridor_halfwidth is None:
        corridor_halfwidth = 1.6 * max(net.lane(l).width for l in route.lane_ids)
    corridor = LineString(route.path.xy).buffer(corridor_halfwidth, cap_style="flat")
    # hidden vehicles are cars: lanes that forbid them (sidewalks, bike lanes) carry none
    core = [lid for lid, ln in net.lanes.items() if ln.allows_cars and LineString(ln.centre.xy).intersects(corridor)]
    core += [lid for lid in _beside_route(net, route) if lid not in set(core) and net.lane(lid).allows_cars]
    chosen = dict.fromkeys(core)
    # upstream: breadth-first over predecessors, accumulating distance to the core lane
    frontier = [(lid, 0.0) for lid in core]
    best = {lid: 0.0 for lid in core}
    while frontier:
        lid, dist = frontier.pop(0)
        for p in net.lane(lid).predecessors:
            if not net.lane(p).allows_cars:
                continue
            d = dist + net.lane(p).length
            if p in best and best[p] <= d:
                continue
            if dist >= upstream_m:
                continue
            best[p] = d
            chosen[p] = None
            frontier.append((p, d))
    return LaneGraph.from_lanes(net, list(chosen))


def _beside_route(net: RoadNetwork, route: Route) -> list[str]:
    """The lanes beside the route's lanes, leftwards: same-direction neighbours, then the lanes
    of the opposite edge (as the game's cross-section bands them)."""
    out: list[str] = []
    for rid in route.lane_ids:
        lane = net.lane(rid)
        while lane.left_neighbour is not None:
            lane = net.lane(lane.left_neighbour)
            out.append(lane.id)
        if lane.opposite is not None and lane.opposite in net.lanes:
            out.extend(net.edge_lanes[net.lane(lane.opposite).edge_id])
    return list(dict.fromkeys(out))
