"""The Sense step of Algorithm 1: from a simulation snapshot to what the ego perceives.

Detection rule (shared with the hidden-set tracker): a vehicle is detected when a point on its
longitudinal axis (every 0.5 m, at ``h_min`` above the road) is visible with every *other*
vehicle and static polygon as an occluder. The field of view used by the tracker is computed
with all vehicles as occluders — an undetected vehicle therefore never clears its own body —
and only detected vehicles' footprints count as occupied (cleared) space.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from occsim.episode.timing import StageClock
from occsim.hidden.hidden_set import VisibleIntervals
from occsim.road.lane_graph import LaneGraph, lanes_of_interest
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
        offset_m: sensor mounting point forward of the footprint centre [m].
    """

    graph: LaneGraph
    samples: LaneSamples
    sample_lane: np.ndarray
    statics: Occluders
    terrain: Terrain | None
    height_m: float
    range_m: float
    h_min: float
    offset_m: float = 0.0

    @staticmethod
    def build(scenario: Scenario, net: RoadNetwork, route: Route, static_polygons: list[np.ndarray],
              graph: LaneGraph | None = None) -> "SensingContext":
        graph = graph if graph is not None else lanes_of_interest(net, route)
        samples = LaneSamples.from_network(net, graph.lane_ids, scenario.sensor.sample_spacing_m)
        sample_lane = np.repeat(np.arange(len(graph)), np.diff(samples.offsets))
        terrain = Terrain.from_network(net) if net.has_elevation else None
        return SensingContext(graph=graph, samples=samples, sample_lane=sample_lane,
                              statics=Occluders.from_polygons(static_polygons) if static_polygons else Occluders.empty(),
                              terrain=terrain, height_m=scenario.sensor.height_m,
                              range_m=scenario.sensor.range_m, h_min=scenario.odd.h_min,
                              offset_m=scenario.sensor.offset_m)

    def sensor(self, x: float, y: float, z: float) -> Sensor:
        return Sensor(x=x, y=y, z=z, height=self.height_m, range=self.range_m)

    def road_z(self, xy: np.ndarray, fallback: float) -> np.ndarray:
        if self.terrain is None:
            return np.full(len(xy), fallback)
        z = self.terrain.height_at(xy)
        return np.where(np.isfinite(z), z, fallback)


@dataclass(frozen=True, eq=False)
class SensorFrame:
    """The Sense step's raw output at one tick, indexed like the snapshot's vehicles. The
    episode loop feeds it to the vehicle tracker and the hidden set; planners never see it
    (they receive an ``occsim.planning.base.Observation``).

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


def sense(ctx: SensingContext, snap: Snapshot, clock: StageClock | None = None) -> SensorFrame:
    """The detections and the field of view at ``snap``; with ``clock``, the time of each goes
    to its ``detection`` and ``fov`` stages."""
    t = time.perf_counter() if clock is not None else 0.0
    e = snap.ego
    sx, sy = e.x + ctx.offset_m * np.cos(e.yaw), e.y + ctx.offset_m * np.sin(e.yaw)
    sensor_z = float(ctx.road_z(np.array([[sx, sy]]), e.z)[0])
    sensor = ctx.sensor(sx, sy, sensor_z)
    o = snap.others
    n = len(o)
    detected = np.zeros(n, dtype=bool)
    if n:
        near = np.hypot(o.x - e.x, o.y - e.y) <= ctx.range_m + o.length
        for k in np.flatnonzero(near):
            others = np.delete(np.arange(n), k)
            occ = ctx.statics.with_vehicles(o.x[others], o.y[others], o.yaw[others], o.length[others], o.width[others])
            xy = _axis_points(o.x[k], o.y[k], o.yaw[k], o.length[k])
            pts = np.column_stack([xy, ctx.road_z(xy, o.z[k])])
            vis, _ = visible_points(sensor, occ, pts, ctx.terrain, ctx.h_min)
            detected[k] = bool(vis.any())
    if clock is not None:
        t = clock.lap("detection", t)
    # detected vehicles are vehicle occluders (their footprints are known free of hidden
    # vehicles); undetected ones still block the view but clear nothing
    occ = ctx.statics
    if n and (~detected).any():
        hidden = ~detected
        occ = occ.with_vehicles(o.x[hidden], o.y[hidden], o.yaw[hidden], o.length[hidden], o.width[hidden],
                                observed=False)
    if n and detected.any():
        occ = occ.with_vehicles(o.x[detected], o.y[detected], o.yaw[detected], o.length[detected], o.width[detected])
    vis = lane_visibility(sensor, occ, ctx.samples, ctx.terrain, ctx.h_min)
    cleared = VisibleIntervals.from_mask(ctx.sample_lane, ctx.samples.s, vis.visible | vis.occupied, len(ctx.graph))
    if clock is not None:
        clock.lap("fov", t)
    return SensorFrame(visibility=vis, detected=detected, cleared=cleared)


def pursuer_mask(snap: Snapshot) -> np.ndarray:
    return np.array([k is VehicleKind.PURSUER for k in snap.others.kind], dtype=bool)


class ObservationTracker:
    """Splits detected vehicles into obstacles and adversaries over an episode.

    A vehicle first detected after the start emerged from the hidden set: on a lane of
    interest it is an adversary (a detected pursuer) for the rest of the episode. Vehicles
    seen from the start, and vehicles off the lanes (parked at the roadside), are obstacles
    with constant-speed predictions.
    """

    def __init__(self, ctx: SensingContext, net: RoadNetwork):
        self.ctx = ctx
        self.net = net
        self.first_seen: dict[str, float] = {}
        # last on-lane state of every vehicle detected at the previous tick:
        # id -> (lane index, rear [m], front [m], speed [m/s])
        self._last: dict[str, tuple[int, float, float, float]] = {}

    def lost(self, detected_ids: set[str], dt: float, odd, lane_vmax: np.ndarray):
        """Shadows for the vehicles seen last tick and not now: wherever they can have got to
        in ``dt`` [s]. (A vehicle going out of sight is not in the hidden set otherwise,
        because the tracker treats newly occluded space as empty.)"""
        from occsim.hidden.shadows import ShadowArrays
        from occsim.hidden.speed_bound import max_displacement

        gone = [v for k, v in self._last.items() if k not in detected_ids]
        if not gone:
            return ShadowArrays.empty()
        lane = np.array([g[0] for g in gone], dtype=np.int64)
        rear = np.array([g[1] for g in gone])
        front = np.array([g[2] for g in gone])
        v = np.array([g[3] for g in gone])
        cap = np.maximum(lane_vmax[lane], v)
        reach = max_displacement(v, dt, odd.a_max, cap)
        return ShadowArrays(lane=lane, lo=rear, hi=front + reach, v_hi=np.minimum(v + odd.a_max * dt, cap),
                            open_rear=np.zeros(len(lane), dtype=bool))

    def _lane_index(self, lane_id: str, x: float, y: float) -> int:
        graph = self.ctx.graph
        if lane_id not in graph.lane_ids:
            return -1
        lane = self.net.lane(lane_id)
        _, l = lane.centre.project(np.array([x, y]))
        return graph.index(lane_id) if abs(float(l)) <= lane.width / 2 else -1

    def update(self, snap: Snapshot, detected: np.ndarray):
        """(all detected as Observed, obstacles as Observed, adversaries as Pursuers)."""
        from occsim.game.danger import Pursuer
        from occsim.game.observed import Observed

        o = snap.others
        idx = np.flatnonzero(detected)
        for k in idx:
            self.first_seen.setdefault(o.ids[k], snap.t)
        lanes = np.array([self._lane_index(o.lane[k], o.x[k], o.y[k]) for k in idx], dtype=np.int64)
        lane_s = np.where(lanes >= 0, np.nan_to_num(o.lane_s[idx]), 0.0)
        ids = tuple(o.ids[k] for k in idx)
        everyone = Observed(ids=ids, lane=lanes, lane_s=lane_s, speed=o.speed[idx], length=o.length[idx],
                            width=o.width[idx], x=o.x[idx], y=o.y[idx], yaw=o.yaw[idx], t=snap.t)
        adversary = np.array([self.first_seen[i] > 1e-9 and lanes[j] >= 0 for j, i in enumerate(ids)], dtype=bool)
        adversaries = tuple(Pursuer(lane=int(lanes[j]), lane_s=float(lane_s[j]), length=float(o.length[k]),
                                    speed=float(o.speed[k]), id=ids[j])
                            for j, k in enumerate(idx) if adversary[j])
        self._last = {ids[j]: (int(lanes[j]), float(lane_s[j] - o.length[k] / 2), float(lane_s[j] + o.length[k] / 2),
                               float(o.speed[k]))
                      for j, k in enumerate(idx) if lanes[j] >= 0}
        keep = ~adversary
        obstacles = Observed(ids=tuple(i for i, a in zip(ids, adversary) if not a), lane=lanes[keep],
                             lane_s=lane_s[keep], speed=o.speed[idx][keep], length=o.length[idx][keep],
                             width=o.width[idx][keep], x=o.x[idx][keep], y=o.y[idx][keep], yaw=o.yaw[idx][keep],
                             t=snap.t)
        return everyone, obstacles, adversaries
