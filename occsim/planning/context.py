"""Per-scenario data every planner shares, computed once per episode."""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from occsim.game.context import GameContext
from occsim.game.ego import EgoLimits
from occsim.hidden.hidden_set import VisibleIntervals
from occsim.road.lane_graph import LaneGraph
from occsim.game.observed import Observed
from occsim.odd import ODD
from occsim.perception.occluders import Occluders
from occsim.perception.terrain import Terrain
from occsim.perception.cleared import LaneClearing
from occsim.perception.visibility import LaneSamples, Sensor, lane_visibility
from occsim.planning.lattice import LatticeSpec, edge_actions
from occsim.road.lanes import RoadNetwork
from occsim.road.route import Route

#: Spacing of the lane samples used for *predicted* fields of view [m]: planning-only, the
#: tracker and every safety verification use the scenario's real sensor samples.
PREDICTION_SPACING_M = 1.0


@dataclass(frozen=True, eq=False)
class PlanningContext:
    """Attributes:
        net, route, graph: the road, the ego route and the lanes of interest.
        game: the closed-loop game's precomputed context.
        odd, limits: hidden vehicles' ODD and the ego's limits.
        lattice: lattice parameters.  actions: (M, 2) edge accelerations [m/s^2].
        statics: static occluders.  terrain: road surface (None when flat).
        samples: lane samples for predicted fields of view.  sample_lane: their graph index.
        sensor_height, sensor_range: [m].
        sensor_offset: sensor mounting point forward of the footprint centre [m].
        limit_starts, limit_values: speed limit along the route path as steps [m], [m/s].
        l_lo, l_hi: (n,) drivable band of the footprint centre per route grid cell [m].
        grid_s0, grid_ds: route grid origin and step [m].
    """

    net: RoadNetwork
    route: Route
    graph: LaneGraph
    game: GameContext
    odd: ODD
    limits: EgoLimits
    lattice: LatticeSpec
    actions: np.ndarray
    statics: Occluders
    terrain: Terrain | None
    samples: LaneSamples
    sample_lane: np.ndarray
    sensor_height: float
    sensor_range: float
    sensor_offset: float
    limit_starts: np.ndarray
    limit_values: np.ndarray
    l_lo: np.ndarray
    l_hi: np.ndarray
    grid_s0: float
    grid_ds: float

    @staticmethod
    def build(net: RoadNetwork, route: Route, graph: LaneGraph, *, odd: ODD, limits: EgoLimits,
              horizon_steps: int, step_s: float, statics: Occluders, terrain: Terrain | None,
              sensor_height: float, sensor_range: float, game: GameContext | None = None,
              sensor_offset: float = 0.0) -> "PlanningContext":
        """``game`` may be passed in when a GameContext for the same network, route, lanes,
        ODD and limits was already built (it takes seconds; batches reuse it)."""
        game = game if game is not None else GameContext.build(net, route, graph, odd=odd, limits=limits)
        lattice = LatticeSpec(step_s=step_s, horizon_steps=horizon_steps)
        samples = LaneSamples.from_network(net, graph.lane_ids, PREDICTION_SPACING_M)
        sample_lane = np.repeat(np.arange(len(graph)), np.diff(samples.offsets))
        limit_values = np.array([net.lane(l).speed_limit for l in route.lane_ids])
        cross = game.cross
        half_w = limits.width / 2
        return PlanningContext(
            net=net, route=route, graph=graph, game=game, odd=odd, limits=limits, lattice=lattice,
            actions=edge_actions(lattice, limits), statics=statics, terrain=terrain, samples=samples,
            sample_lane=sample_lane, sensor_height=sensor_height, sensor_range=sensor_range,
            sensor_offset=sensor_offset,
            limit_starts=np.asarray(route.lane_start_s), limit_values=limit_values,
            l_lo=cross.road_lo + half_w, l_hi=cross.road_hi - half_w,
            grid_s0=float(game.grid.s0), grid_ds=float(game.grid.ds))

    @cached_property
    def route_lane_widths(self) -> np.ndarray:
        """Width of each lane of ``route.lane_ids`` [m]."""
        return np.array([self.net.lane(l).width for l in self.route.lane_ids])

    @cached_property
    def _limits(self) -> tuple[list[float], list[float]]:
        return [float(x) for x in self.limit_starts], [float(x) for x in self.limit_values]

    # scalar paths (called per search node): plain Python beats numpy on one value
    def speed_limit(self, s: float) -> float:
        starts, values = self._limits
        return values[min(max(bisect.bisect_right(starts, s) - 1, 0), len(values) - 1)]

    def speed_limits(self, s: np.ndarray) -> np.ndarray:
        """``speed_limit`` of each arc length in ``s`` [m/s] (the limits are per route lane)."""
        return self.limit_values[self.route.lane_index_at(s)]

    def lateral_band(self, s: float) -> tuple[float, float]:
        i = int(min(max((s - self.grid_s0) / self.grid_ds, 0), len(self.l_lo) - 1))
        return float(self.l_lo[i]), float(self.l_hi[i])

    def predicted_occluders(self, tau: float, obstacles: Observed) -> Occluders:
        """The static occluders plus the observed vehicles at their positions predicted
        ``tau`` [s] from now (``obstacles.predict(tau)``: without a lane graph that is straight
        along each heading, so its positions are taken from ``straight_ahead`` directly, the
        same floats without building the predicted ``Observed``)."""
        if not len(obstacles):
            return self.statics
        k = obstacles.occludes
        if not k.any():
            return self.statics
        x, y = obstacles.straight_ahead(tau)
        if k.all():
            return self.statics.with_vehicles(x, y, obstacles.yaw, obstacles.length, obstacles.width)
        return self.statics.with_vehicles(x[k], y[k], obstacles.yaw[k], obstacles.length[k], obstacles.width[k])

    def predicted_occluders_reference(self, tau: float, obstacles: Observed) -> Occluders:
        """``predicted_occluders`` through ``Observed.predict`` (the reference path)."""
        if not len(obstacles):
            return self.statics
        p = obstacles.predict(tau)
        k = p.occludes
        if not k.any():
            return self.statics
        return self.statics.with_vehicles(p.x[k], p.y[k], p.yaw[k], p.length[k], p.width[k])

    @cached_property
    def clearing(self) -> LaneClearing:
        """The prediction samples, terrain and sensor packed for ``predicted_cleared``."""
        return LaneClearing.build(self.samples, self.terrain, self.sensor_height, self.sensor_range, self.odd.h_min)

    def sensor_pose(self, s: float, l: float) -> tuple[float, float, float]:
        """Sensor (x, y) [m] and road elevation z under it [m] at Frenet pose (s, l) of the
        route, the sensor ``sensor_offset`` ahead along the path's heading (a node's small
        heading deviation is not known here); plain floats (called per search node)."""
        path = self.route.path
        x, y = path.point(s, l)
        if self.sensor_offset:
            h = path.heading_at(s)
            x, y = x + self.sensor_offset * math.cos(h), y + self.sensor_offset * math.sin(h)
        return x, y, path.elevation_at(s)

    def predicted_cleared(self, s: float, l: float, tau: float, obstacles: Observed,
                          occluders: Occluders | None = None) -> VisibleIntervals:
        """What the ego would see (and know to be free) from Frenet pose (s, l) ``tau`` [s]
        from now, with the observed vehicles at their predicted positions (``occluders``: those
        of ``predicted_occluders(tau, obstacles)`` when the caller has them already). One
        kernel call from the pose to the intervals (``LaneClearing.runs``); the same intervals
        as ``predicted_cleared_reference``."""
        x, y, z = self.sensor_pose(s, l)
        occ = occluders if occluders is not None else self.predicted_occluders(tau, obstacles)
        off, lo, hi = self.clearing.runs(x, y, z, occ)
        return VisibleIntervals(off=off, lo=lo, hi=hi)

    def predicted_cleared_reference(self, s: float, l: float, tau: float, obstacles: Observed,
                                    occluders: Occluders | None = None) -> VisibleIntervals:
        """``predicted_cleared`` the long way (the reference path): the Sensor from numpy's
        path heading and elevation, ``lane_visibility``'s masks and ``VisibleIntervals.from_mask``
        of their union."""
        x, y = self.route.path.point(s, l)
        if self.sensor_offset:
            # along the path's heading: a node's small heading deviation is not known here
            h = float(self.route.path.heading(s))
            x, y = x + self.sensor_offset * math.cos(h), y + self.sensor_offset * math.sin(h)
        z = float(self.route.path.elevation(s))
        sensor = Sensor(x=x, y=y, z=z, height=self.sensor_height, range=self.sensor_range)
        occ = occluders if occluders is not None else self.predicted_occluders_reference(tau, obstacles)
        vis = lane_visibility(sensor, occ, self.samples, self.terrain, self.odd.h_min)
        return VisibleIntervals.from_mask(self.sample_lane, self.samples.s, vis.visible | vis.occupied, len(self.graph))
