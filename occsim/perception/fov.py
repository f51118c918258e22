"""The field of view as a polygon (for figures and the trace) and predicted occluders (for
the predicted field of view of the open-loop planner).

The predicted FOV at a future node is not a separate algorithm: it is ``lane_visibility``
from the node's hypothetical sensor pose with the occluders ``OccluderPredictor.at(t)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, Sequence

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from occsim.perception.occluders import Occluders
from occsim.perception.visibility import Sensor
from occsim.road.lanes import RoadNetwork
from occsim.road.polyline import Polyline, concatenate

_MAX_EDGE_ANGLE = np.radians(30.0)  # shadow pieces subtend at most this, so 1.2 r reaches past r


def fov_polygon(sensor: Sensor, occluders: Occluders, quad_segs: int = 32) -> Polygon:
    """The 2-D field of view: the sensor disk (a polygon inscribed in the range circle,
    ``quad_segs`` segments per quarter) minus every occluder and the shadow behind it.

    Terrain occlusion depends on the target height and is not part of this polygon (draw the
    lane-sample visibility for it). Empty when the sensor is inside an occluder.
    """
    s = np.array([sensor.x, sensor.y], dtype=float)
    disk = Point(s).buffer(sensor.range, quad_segs=quad_segs)
    sensor_pt = Point(s)
    pieces = []
    for poly in occluders.polygons():
        p = Polygon(poly)
        if p.intersects(sensor_pt):
            return Polygon()
        if p.distance(sensor_pt) > sensor.range:
            continue
        pieces.append(p)
        pieces.extend(_edge_shadows(s, poly, sensor.range))
    if not pieces:
        return disk
    out = disk.difference(shapely.union_all(pieces))
    return out if isinstance(out, Polygon) else _main_piece(out)


def _edge_shadows(s: np.ndarray, poly: np.ndarray, r: float) -> list[Polygon]:
    out = []
    for a, b in zip(poly, np.roll(poly, -1, axis=0)):
        ua, ub = a - s, b - s
        ang = abs(np.arctan2(ua[0] * ub[1] - ua[1] * ub[0], ua @ ub))
        if ang < 1e-12:
            continue  # seen edge-on: no area
        n = int(np.ceil(ang / _MAX_EDGE_ANGLE))
        pts = a + np.linspace(0.0, 1.0, n + 1)[:, None] * (b - a)
        for p, q in zip(pts[:-1], pts[1:]):
            far = 1.2 * r + 1.0
            up, uq = p - s, q - s
            fp = s + up * (far / np.hypot(*up))
            fq = s + uq * (far / np.hypot(*uq))
            quad = Polygon([p, q, fq, fp])
            if quad.area > 0:
                out.append(quad if quad.is_valid else quad.buffer(0))
    return out


def _main_piece(geom) -> Polygon:
    """The FOV is star-shaped around the sensor, hence connected; rounding in the overlay
    can still leave slivers, which are dropped."""
    polys = [g for g in getattr(geom, "geoms", [geom]) if isinstance(g, Polygon) and not g.is_empty]
    return max(polys, key=lambda g: g.area) if polys else Polygon()


class VehicleStates(Protocol):
    """What the predictor reads from a snapshot (``occsim.sim.snapshot.VehicleArrays`` fits):
    x, y, yaw, speed, length, width as (N,) arrays [m, rad, m/s], lane as N lane ids ("" when
    off-lane) and lane_s as (N,) arc lengths of the centres along those lanes [m]."""

    x: np.ndarray
    y: np.ndarray
    yaw: np.ndarray
    speed: np.ndarray
    length: np.ndarray
    width: np.ndarray
    lane: Sequence[str]
    lane_s: np.ndarray


@dataclass(frozen=True, eq=False)
class OccluderPredictor:
    """Observed vehicles moved forward at constant speed: along their lane (continuing onto
    the straightest successor lanes, keeping their lateral offset and their heading relative
    to the lane), or straight along their heading when they are off-lane.

    Attributes:
        static: occluders that do not move (buildings), kept in front.
        length, width: (N,) footprints [m]; speed: (N,) [m/s].
        paths: per vehicle, the lane path it follows, or None (straight line).
        s0, l0: (N,) Frenet position of each centre on its path at t = 0 [m].
        yaw0: (N,) heading at t = 0 [rad]; for lane followers, relative to the path.
        xy0: (N, 2) centre at t = 0 [m], minus the path position for lane followers.
    """

    static: Occluders
    length: np.ndarray
    width: np.ndarray
    speed: np.ndarray
    paths: tuple[Polyline | None, ...]
    s0: np.ndarray
    l0: np.ndarray
    yaw0: np.ndarray
    xy0: np.ndarray

    @staticmethod
    def build(net: RoadNetwork | None, static: Occluders, vehicles: VehicleStates,
              horizon_s: float = 10.0) -> "OccluderPredictor":
        """Prepare predictions up to ``horizon_s`` [s] (beyond, paths extend straight)."""
        n = len(vehicles.x)
        paths: list[Polyline | None] = []
        s0, l0 = np.zeros(n), np.zeros(n)
        yaw0 = np.asarray(vehicles.yaw, dtype=float).copy()
        xy0 = np.column_stack([vehicles.x, vehicles.y]).astype(float)
        for i in range(n):
            lane = vehicles.lane[i] if net is not None else ""
            if not lane or lane not in net.lanes:
                paths.append(None)
                continue
            need = float(vehicles.lane_s[i]) + max(float(vehicles.speed[i]), 0.0) * horizon_s + 1.0
            path = _lane_path(net, lane, need)
            s_i, l_i = path.project(xy0[i])
            s0[i], l0[i] = float(vehicles.lane_s[i]), float(l_i)
            yaw0[i] = yaw0[i] - float(path.heading(s0[i]))
            xy0[i] = xy0[i] - path.position(s0[i], l0[i])
            paths.append(path)
        return OccluderPredictor(static=static, length=np.asarray(vehicles.length, dtype=float),
                                 width=np.asarray(vehicles.width, dtype=float),
                                 speed=np.maximum(np.asarray(vehicles.speed, dtype=float), 0.0),
                                 paths=tuple(paths), s0=s0, l0=l0, yaw0=yaw0, xy0=xy0)

    def poses(self, times: np.ndarray) -> np.ndarray:
        """(T, N, 3) predicted x, y, yaw of every vehicle at each time [s] from now."""
        t = np.atleast_1d(np.asarray(times, dtype=float))
        out = np.empty((len(t), len(self.paths), 3))
        for i, path in enumerate(self.paths):
            d = self.speed[i] * t
            if path is None:
                out[:, i, 0] = self.xy0[i, 0] + d * np.cos(self.yaw0[i])
                out[:, i, 1] = self.xy0[i, 1] + d * np.sin(self.yaw0[i])
                out[:, i, 2] = self.yaw0[i]
            else:
                s = self.s0[i] + d
                out[:, i, :2] = path.position(s, np.full_like(s, self.l0[i])) + self.xy0[i]
                out[:, i, 2] = path.heading(s) + self.yaw0[i]
        return out

    def at_times(self, times: Sequence[float]) -> list[Occluders]:
        """Predicted occluders (static + moved vehicles) at each time [s] from now."""
        return [self.static.with_vehicles(p[:, 0], p[:, 1], p[:, 2], self.length, self.width)
                for p in self.poses(np.asarray(times, dtype=float))]

    def at(self, t: float) -> Occluders:
        return self.at_times([t])[0]


def predicted_occluders(static: Occluders, vehicles: VehicleStates, t: float,
                        net: RoadNetwork | None = None) -> Occluders:
    """Occluders ``t`` seconds from now (see :class:`OccluderPredictor`; build one predictor
    per tick and call ``at_times`` when predicting many times)."""
    return OccluderPredictor.build(net, static, vehicles, horizon_s=max(t, 0.0)).at(t)


def _lane_path(net: RoadNetwork, lane_id: str, need: float) -> Polyline:
    """The lane's centreline continued along the straightest successors for ``need`` metres."""
    lanes = [net.lane(lane_id)]
    total = lanes[0].length
    while total < need and lanes[-1].successors and len(lanes) < 64:
        cur = lanes[-1]
        h_end = float(cur.centre.heading(cur.length))
        nxt = min((net.lane(s) for s in cur.successors),
                  key=lambda ln: abs(np.angle(np.exp(1j * (float(ln.centre.heading(0.0)) - h_end)))))
        lanes.append(nxt)
        total += nxt.length
    return lanes[0].centre if len(lanes) == 1 else concatenate([ln.centre for ln in lanes])
