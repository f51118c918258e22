"""Lanes and the lane graph of a road network, independent of how they were loaded."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from occsim.road.polyline import Polyline


@dataclass(frozen=True, eq=False)
class Lane:
    """One lane (including SUMO's internal junction lanes), in its direction of travel.

    Attributes:
        id: SUMO lane id, e.g. ``"E0_0"`` or ``":J_3_0"``.
        edge_id: id of the edge the lane belongs to.
        index: lane index within the edge (0 = rightmost).
        centre: centreline in the direction of travel, with elevation.
        width: lane width [m].
        speed_limit: legal speed [m/s].
        successors: ids of lanes reachable directly from the end of this lane.
        predecessors: ids of lanes that lead directly into this lane.
        is_internal: True for a lane inside a junction.
        left_neighbour: id of the lane to the left in the same direction, if any.
        opposite: id of the opposite-direction lane sharing this lane's left edge, if any.
        allows_cars: SUMO lets passenger cars use it (False for sidewalks, bike lanes, rail):
            neither the ego's lanes nor lanes of hidden cars.
    """

    id: str
    edge_id: str
    index: int
    centre: Polyline
    width: float
    speed_limit: float
    successors: tuple[str, ...]
    predecessors: tuple[str, ...]
    is_internal: bool
    left_neighbour: str | None = None
    opposite: str | None = None
    allows_cars: bool = True

    @property
    def length(self) -> float:
        """Horizontal centreline length [m]."""
        return self.centre.length


def runs_on(a: Lane, b: Lane) -> bool:
    """Does lane ``a`` continue into lane ``b`` as one physical lane: ``b`` its only successor,
    and ``a`` the only predecessor of ``b`` (no branch, no merge between them)?"""
    return a.successors == (b.id,) and b.predecessors == (a.id,) and a.id != b.id


@dataclass(frozen=True, eq=False)
class RoadNetwork:
    """All lanes of a network plus the junction areas.

    Attributes:
        lanes: lane id -> Lane.
        junction_shapes: junction id -> (M, 2) outline [m] (non-internal, non-dead-end junctions).
        edge_lanes: edge id -> lane ids ordered by index (rightmost first).
        signal_links: (lane id, the next lane id along the connection: its internal lane, or
            the target lane where there is none) -> (traffic light id, link index) for every
            signalised connection; its stop line is the end of the first lane.
    """

    lanes: Mapping[str, Lane]
    junction_shapes: Mapping[str, np.ndarray]
    edge_lanes: Mapping[str, tuple[str, ...]]
    signal_links: Mapping[tuple[str, str], tuple[str, int]] = field(default_factory=dict)

    def lane(self, lane_id: str) -> Lane:
        try:
            return self.lanes[lane_id]
        except KeyError:
            raise KeyError(f"lane {lane_id!r} is not in the network") from None

    def has_edge(self, edge_id: str) -> bool:
        return edge_id in self.edge_lanes

    @property
    def has_elevation(self) -> bool:
        """True when any lane's centreline is not flat (terrain occlusion is then computed)."""
        zs = np.concatenate([ln.centre.z for ln in self.lanes.values()])
        return bool(np.ptp(zs) > 1e-6)

    def first_car_lane(self, edge_id: str) -> str:
        """The rightmost lane of the edge that passenger cars may use (lane 0 is often a
        sidewalk or a bike lane); lane 0 when none does."""
        lanes = self.edge_lanes[edge_id]
        return next((l for l in lanes if self.lanes[l].allows_cars), lanes[0])

    def run_successor(self, lane_id: str) -> str | None:
        """The lane that ``lane_id`` continues into as one physical lane: its only successor,
        when that lane has it as its only predecessor (no branch, no merge), as where SUMO splits
        a road into edges at plain nodes. The follower duty holds along such a run
        (docs/DESIGN.md §1.2): a vehicle on the lane can only drive on into the next one, and no
        other vehicle can enter between them. None otherwise."""
        succ = self.lanes[lane_id].successors
        if len(succ) != 1 or succ[0] not in self.lanes:
            return None
        return succ[0] if runs_on(self.lanes[lane_id], self.lanes[succ[0]]) else None

    def run_predecessor(self, lane_id: str) -> str | None:
        """The lane ``lane_id`` continues as one physical lane (``run_successor``'s inverse)."""
        pred = self.lanes[lane_id].predecessors
        if len(pred) != 1 or pred[0] not in self.lanes:
            return None
        return pred[0] if self.run_successor(pred[0]) == lane_id else None

    def run_head(self, lane_id: str) -> tuple[str, float]:
        """(first lane of the run that ``lane_id`` belongs to, the run's length [m] before
        ``lane_id`` starts): where vehicles can enter the run from elsewhere."""
        head, back, seen = lane_id, 0.0, {lane_id}
        while True:
            prev = self.run_predecessor(head)
            if prev is None or prev in seen:   # a ring of runs has no entry: stop anywhere
                return head, back
            seen.add(prev)
            head = prev
            back += self.lanes[prev].length

    def connecting_lane(self, from_lane: str, to_edge: str) -> list[str]:
        """The chain of internal lanes leading from ``from_lane`` onto ``to_edge``, plus the
        first lane of ``to_edge`` reached: e.g. ``[":J_3_0", "J2W_0"]``. Empty if none."""
        frontier: list[list[str]] = [[s] for s in self.lanes[from_lane].successors]
        while frontier:
            path = frontier.pop(0)
            last = self.lanes[path[-1]]
            if last.edge_id == to_edge:
                return path
            if last.is_internal and len(path) < 6:
                frontier.extend(path + [s] for s in last.successors)
        return []
