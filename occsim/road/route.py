"""The ego route's reference path: Frenet frame along the lanes the ego drives."""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from occsim.road.lanes import RoadNetwork
from occsim.road.polyline import Polyline, concatenate


@dataclass(frozen=True, eq=False)
class Route:
    """The reference path of an ego route.

    ``l = 0`` is the centreline of the route's rightmost lanes (junction internal lanes
    included); ``l > 0`` is to the left, so on an undivided road the oncoming lane's
    centre is at ``l = +lane width``.

    Attributes:
        edges: the route's edge ids in driving order.
        lane_ids: lanes along the path in order (internal lanes included).
        lane_start_s: (K,) path arc length where each lane begins [m].
        path: the reference polyline (horizontal arc length ``s``) with elevation.
    """

    edges: tuple[str, ...]
    lane_ids: tuple[str, ...]
    lane_start_s: np.ndarray
    path: Polyline

    @property
    def length(self) -> float:
        return self.path.length

    @cached_property
    def _starts(self) -> list[float]:
        return [float(x) for x in self.lane_start_s]

    def lane_index_at(self, s) -> np.ndarray:
        """Index into ``lane_ids`` of the route lane at path arc length ``s``."""
        # minimum/maximum: np.clip's overhead dominates on the search's short arrays
        k = np.searchsorted(self.lane_start_s, s, side="right") - 1
        return np.minimum(np.maximum(k, 0), len(self.lane_ids) - 1)

    def lane_at(self, s: float) -> tuple[str, float]:
        """(lane id, arc length along that lane) at path arc length ``s``."""
        # scalar path (called per search node): bisect on a list beats numpy on one value
        k = min(max(bisect.bisect_right(self._starts, float(s)) - 1, 0), len(self.lane_ids) - 1)
        return self.lane_ids[k], float(s - self.lane_start_s[k])

    def path_s(self, lane_id: str, lane_s: float) -> float:
        """Path arc length of a point ``lane_s`` along route lane ``lane_id``."""
        try:
            k = self.lane_ids.index(lane_id)
        except ValueError:
            raise KeyError(f"lane {lane_id!r} is not on the route") from None
        return float(self.lane_start_s[k] + lane_s)


def build_route(net: RoadNetwork, edges: tuple[str, ...] | list[str], *, lane_changes: bool = False) -> Route:
    """Chain the rightmost car lane of each edge through the junction lanes joining them.

    On the first edge the chain starts on its rightmost car lane that leads on; on a later
    edge it stays on the lane it entered by, so that the path is one continuous chain of
    lanes (an acceleration lane that merges into the right lane is followed through the merge).
    An edge left only from another lane than the one entered by (the ego would have to change
    lanes on it) is refused, unless ``lane_changes`` (a SUMO-driven vehicle's route, for which
    connectivity is all that matters; its path is then not continuous there).

    Raises ValueError naming the first edge that is unknown or not reachable from its
    predecessor.
    """
    edges = tuple(edges)
    if not edges:
        raise ValueError("ego.route is empty")
    for e in edges:
        if not net.has_edge(e):
            raise ValueError(f"route edge {e!r} is not in the network")
    # only lanes cars may use (a sidewalk or bike lane is often an edge's lane 0)
    cars = {e: [l for l in net.edge_lanes[e] if net.lane(l).allows_cars] for e in edges}
    for e in edges:
        if not cars[e]:
            raise ValueError(f"route edge {e!r} has no lane that allows passenger cars")
    lane_ids = [cars[edges[0]][0]]
    for k, (prev, nxt) in enumerate(zip(edges, edges[1:])):
        entered = lane_ids[-1]
        chain, via = net.connecting_lane(entered, nxt), entered
        if not chain:
            for cand in cars[prev]:
                chain, via = net.connecting_lane(cand, nxt), cand
                if chain:
                    break
        if not chain:
            raise ValueError(f"route edge {nxt!r} is not reachable from edge {prev!r}")
        if via != entered:
            if k > 0 and not lane_changes:
                raise ValueError(f"route edge {nxt!r} is reachable from edge {prev!r} only by changing lanes on it "
                                 f"(from {entered!r}, where the route enters it, to {via!r}): an ego route must be "
                                 "one chain of connected lanes")
            lane_ids[-1] = via
        lane_ids.extend(chain)
    lines = [net.lane(l).centre for l in lane_ids]
    starts = np.concatenate([[0.0], np.cumsum([ln.length for ln in lines])[:-1]])
    path = concatenate(lines)
    starts.setflags(write=False)
    return Route(edges=edges, lane_ids=tuple(lane_ids), lane_start_s=starts, path=path)
