"""Slow, obviously-correct visibility with shapely: the reference the kernel must match.

Same definition as ``visibility.py``: within horizontal range, the closed sight segment
meets no occluder polygon (GEOS ``intersects``: boundaries count), and no terrain primitive
has the 3-D sight line at or below its plane at an end of the part of the segment over it.
Every point is judged on its own, with no culling.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from occsim.perception.occluders import Occluders
from occsim.perception.terrain import Terrain
from occsim.perception.visibility import LaneSamples, LaneVisibility, Sensor


def reference_visible_points(sensor: Sensor, occluders: Occluders, xyz: np.ndarray,
                             terrain: Terrain | None = None, h_min: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """(visible, occupied) of (M, 3) road points."""
    pts = np.asarray(xyz, dtype=float).reshape(-1, 3)
    n = len(pts)
    sx, sy = float(sensor.x), float(sensor.y)
    dx, dy = pts[:, 0] - sx, pts[:, 1] - sy
    d2 = dx * dx + dy * dy
    in_range = d2 <= float(sensor.range) * float(sensor.range)
    at_sensor = (dx == 0) & (dy == 0)
    sight = np.empty(n, dtype=object)
    seg_xy = np.stack([np.broadcast_to([sx, sy], (n, 2)), pts[:, :2]], axis=1)
    if np.any(~at_sensor):
        sight[~at_sensor] = shapely.linestrings(seg_xy[~at_sensor])
    if np.any(at_sensor):
        sight[at_sensor] = Point(sx, sy)
    targets = shapely.points(pts[:, :2])

    polys = [Polygon(p) for p in occluders.polygons()]
    blocked = np.zeros(n, dtype=bool)
    occupied = np.zeros(n, dtype=bool)
    for poly, is_vehicle in zip(polys, occluders.is_vehicle):
        blocked |= shapely.intersects(sight, poly)
        if is_vehicle:
            occupied |= in_range & shapely.intersects(targets, poly)
    visible = in_range & ~blocked
    if terrain is not None and not terrain.is_flat:
        # a point right under the sensor is judged by occluders alone (no sight line)
        visible &= ~_terrain_blocked(sensor, pts, sight, visible & ~at_sensor, terrain, h_min)
    return visible, occupied


def _terrain_blocked(sensor: Sensor, pts: np.ndarray, sight: np.ndarray, todo: np.ndarray,
                     terrain: Terrain, h_min: float) -> np.ndarray:
    idx = np.flatnonzero(todo)
    blocked = np.zeros(len(pts), dtype=bool)
    if len(idx) == 0:
        return blocked
    sx, sy, eye = float(sensor.x), float(sensor.y), float(sensor.eye_z)
    dx, dy = pts[idx, 0] - sx, pts[idx, 1] - sy
    d2 = dx * dx + dy * dy
    tz = pts[idx, 2] + h_min
    for k in range(len(terrain)):
        a, b, c, _ = terrain.plane[k]
        part = shapely.intersection(sight[idx], Polygon(terrain.primitive(k)))
        xy, which = shapely.get_coordinates(part, return_index=True)
        if len(which) == 0:
            continue
        # sight-line height minus surface height at each end of the part over the primitive
        with np.errstate(invalid="ignore", divide="ignore"):
            t = np.where(d2[which] > 0, ((xy[:, 0] - sx) * dx[which] + (xy[:, 1] - sy) * dy[which]) / d2[which], 0.0)
        margin = eye + t * (tz[which] - eye) - (a + b * xy[:, 0] + c * xy[:, 1])
        hit = np.zeros(len(idx), dtype=bool)
        np.logical_or.at(hit, which, margin <= 0)
        blocked[idx] |= hit
    return blocked


def reference_runs(visible: np.ndarray, s: np.ndarray, offsets: np.ndarray) -> list[np.ndarray]:
    """Per lane, the (K, 2) [s_i, s_j] of each maximal run of visible samples."""
    out = []
    for k in range(len(offsets) - 1):
        v = np.asarray(visible[offsets[k]:offsets[k + 1]], dtype=np.int8)
        ss = s[offsets[k]:offsets[k + 1]]
        edges = np.diff(np.concatenate([[0], v, [0]]))
        starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
        out.append(np.column_stack([ss[starts], ss[stops]]) if len(starts) else np.zeros((0, 2)))
    return out


def reference_lane_visibility(sensor: Sensor, occluders: Occluders, samples: LaneSamples,
                              terrain: Terrain | None = None, h_min: float = 1.0) -> LaneVisibility:
    visible, occupied = reference_visible_points(sensor, occluders, samples.xyz, terrain, h_min)
    runs = reference_runs(visible, samples.s, samples.offsets)
    sizes = np.array([len(r) for r in runs], dtype=np.int64)
    return LaneVisibility(samples=samples, visible=visible, occupied=occupied,
                          interval_s=np.concatenate(runs) if runs else np.zeros((0, 2)),
                          interval_offsets=np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64))
