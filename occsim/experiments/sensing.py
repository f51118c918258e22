"""The Sense step of Algorithm 1: from a simulation snapshot to what the ego perceives.

Detection rule (shared with the hidden-set tracker): a vehicle is detected when a point on its
longitudinal axis (every 0.5 m, at ``h_min`` above the road) is visible with every *other*
vehicle and static polygon as an occluder. The field of view used by the tracker is computed
with all vehicles as occluders — an undetected vehicle therefore never clears its own body —
and only detected vehicles' footprints count as occupied (cleared) space.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.game.hidden import VisibleIntervals
from occsim.game.lane_graph import LaneGraph, lanes_of_interest
from occsim.perception.occluders import Occluders
from occsim.perception.terrain import Terrain
from occsim.perception.visibility import LaneSamples, LaneVisibility, Sensor, lane_visibility, visible_points
from occsim.road.lanes import RoadNetwork
from occsim.road.route import Route
from occsim.scenarios.model import Scenario
from occsim.sim.snapshot import Snapshot, VehicleKind


@dataclass(frozen=True, eq=False)
class SensingContext:
    """Per-scenario static data for sensing.

    Attributes:
        graph: lanes of interest.  samples: their lane samples, in graph order.
        sample_lane: (N,) graph index of each sample.  statics: static occluders.
        terrain: road surface (None on flat networks).  height_m: sensor height [m].
        range_m: sensor range [m].  h_min: detection height [m].
    """

    graph: LaneGraph
    samples: LaneSamples
    sample_lane: np.ndarray
    statics: Occluders
    terrain: Terrain | None
    height_m: float
    range_m: float
    h_min: float

    @staticmethod
    def build(scenario: Scenario, net: RoadNetwork, route: Route, static_polygons: list[np.ndarray]) -> "SensingContext":
        graph = lanes_of_interest(net, route)
        samples = LaneSamples.from_network(net, graph.lane_ids, scenario.sensor.sample_spacing_m)
        sample_lane = np.repeat(np.arange(len(graph)), np.diff(samples.offsets))
        terrain = Terrain.from_network(net) if net.has_elevation else None
        return SensingContext(graph=graph, samples=samples, sample_lane=sample_lane,
                              statics=Occluders.from_polygons(static_polygons) if static_polygons else Occluders.empty(),
                              terrain=terrain, height_m=scenario.sensor.height_m,
                              range_m=scenario.sensor.range_m, h_min=scenario.odd.h_min)

    def sensor(self, x: float, y: float, z: float) -> Sensor:
        return Sensor(x=x, y=y, z=z, height=self.height_m, range=self.range_m)

    def road_z(self, xy: np.ndarray, fallback: float) -> np.ndarray:
        if self.terrain is None:
            return np.full(len(xy), fallback)
        z = self.terrain.height_at(xy)
        return np.where(np.isfinite(z), z, fallback)


@dataclass(frozen=True, eq=False)
class Perception:
    """What the ego perceives at one tick.

    Attributes:
        visibility: lane-sample visibility with every vehicle as an occluder.
        detected: (N,) per snapshot vehicle, whether it is detected.
        cleared: visible or detected-occupied parts of the lanes of interest (for the tracker).
    """

    visibility: LaneVisibility
    detected: np.ndarray
    cleared: VisibleIntervals


def _axis_points(x, y, yaw, length, spacing=0.5) -> np.ndarray:
    n = max(int(np.ceil(length / spacing)) + 1, 2)
    u = np.linspace(-length / 2, length / 2, n)
    return np.column_stack([x + u * np.cos(yaw), y + u * np.sin(yaw)])


def sense(ctx: SensingContext, snap: Snapshot) -> Perception:
    e = snap.ego
    sensor_z = float(ctx.road_z(np.array([[e.x, e.y]]), e.z)[0])
    sensor = ctx.sensor(e.x, e.y, sensor_z)
    o = snap.others
    n = len(o)
    detected = np.zeros(n, dtype=bool)
    if n:
        corners = Occluders.from_vehicles(o.x, o.y, o.yaw, o.length, o.width)
        near = np.hypot(o.x - e.x, o.y - e.y) <= ctx.range_m + o.length
        for k in np.flatnonzero(near):
            others = np.delete(np.arange(n), k)
            occ = ctx.statics.with_vehicles(o.x[others], o.y[others], o.yaw[others], o.length[others], o.width[others])
            xy = _axis_points(o.x[k], o.y[k], o.yaw[k], o.length[k])
            pts = np.column_stack([xy, ctx.road_z(xy, o.z[k])])
            vis, _ = visible_points(sensor, occ, pts, ctx.terrain, ctx.h_min)
            detected[k] = bool(vis.any())
        del corners
    # detected vehicles are vehicle occluders (their footprints are known free of hidden
    # vehicles); undetected ones still block the view but clear nothing
    occ = ctx.statics
    if n and (~detected).any():
        hidden = ~detected
        from occsim.perception.occluders import vehicle_corners
        occ = Occluders.from_polygons(list(ctx.statics.polygons()) + list(vehicle_corners(
            o.x[hidden], o.y[hidden], o.yaw[hidden], o.length[hidden], o.width[hidden])))
    if n and detected.any():
        occ = occ.with_vehicles(o.x[detected], o.y[detected], o.yaw[detected], o.length[detected], o.width[detected])
    vis = lane_visibility(sensor, occ, ctx.samples, ctx.terrain, ctx.h_min)
    cleared = VisibleIntervals.from_mask(ctx.sample_lane, ctx.samples.s, vis.visible | vis.occupied, len(ctx.graph))
    return Perception(visibility=vis, detected=detected, cleared=cleared)


def pursuer_mask(snap: Snapshot) -> np.ndarray:
    return np.array([k is VehicleKind.PURSUER for k in snap.others.kind], dtype=bool)
