"""Benchmark of the hidden-set tracker, and the synthetic field-of-view sequences it runs on.

The sequences imitate the built-in scenarios without SUMO or the perception layer: lane
samples every 0.5 m seen from a sensor moving along the ego route, blocked by box occluders
(parked trucks, a lead truck, corner buildings) and by the road's own elevation (blind summit).
The soundness tests replay the same sequences.
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from occsim.hidden.hidden_set import HiddenSet, VisibleIntervals
from occsim.road.lane_graph import LaneGraph, lanes_of_interest
from occsim.odd import ODD
from occsim.road.route import build_route
from occsim.road.sumo_net import load_network
from occsim.scenarios.catalogue import networks_dir


@dataclass(frozen=True, eq=False)
class LaneSamples:
    """Sample points of every lane of a graph, sorted by (lane, s).

    Attributes:
        lane: (n,) lane index. s: (n,) lane arc length [m]. xy: (n, 2) [m]. z: (n,) road elevation [m].
    """

    lane: np.ndarray
    s: np.ndarray
    xy: np.ndarray
    z: np.ndarray

    @staticmethod
    def of(graph: LaneGraph, spacing: float = 0.5) -> "LaneSamples":
        lanes, ss, xys, zs = [], [], [], []
        for i, ln in enumerate(graph.lanes):
            s = ln.centre.resample(spacing)
            lanes.append(np.full(len(s), i))
            ss.append(s)
            xys.append(ln.centre.position(s))
            zs.append(ln.centre.elevation(s))
        return LaneSamples(np.concatenate(lanes), np.concatenate(ss), np.vstack(xys), np.concatenate(zs))


@dataclass(frozen=True)
class SensorPose:
    """Where the ego's sensor is at one tick, and what blocks it.

    Attributes:
        xy: (2,) sensor position [m]. z: sensor height above datum [m]. range_m: [m].
        polygons: occluder outlines, each (k, 2) [m], infinitely tall.
    """

    xy: tuple[float, float]
    z: float
    range_m: float
    polygons: tuple[np.ndarray, ...] = ()


def box(x: float, y: float, yaw: float, length: float, width: float) -> np.ndarray:
    """(4, 2) corners of a centre-based oriented rectangle [m]."""
    c, s = np.cos(yaw), np.sin(yaw)
    local = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [0.5 * length, 0.5 * width]
    return local @ np.array([[c, s], [-s, c]]) + [x, y]


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def visible_mask(samples: LaneSamples, pose: SensorPose, h_min: float = 1.0) -> np.ndarray:
    """(n,) True where the sample (at ``h_min`` above the road) is in line of sight."""
    p = np.asarray(pose.xy, dtype=float)
    q = samples.xy
    d = q - p
    vis = np.hypot(d[:, 0], d[:, 1]) <= pose.range_m
    for poly in pose.polygons:
        for a, b in zip(poly, np.roll(poly, -1, axis=0)):
            e = b - a
            d1 = _cross(e[0], e[1], *(p - a))
            d2 = _cross(e[0], e[1], q[:, 0] - a[0], q[:, 1] - a[1])
            d3 = _cross(d[:, 0], d[:, 1], a[0] - p[0], a[1] - p[1])
            d4 = _cross(d[:, 0], d[:, 1], b[0] - p[0], b[1] - p[1])
            vis &= ~((d1 * d2 < 0) & (d3 * d4 < 0))
    if np.ptp(samples.z) > 1e-6:
        vis &= ~_terrain_blocked(samples, p, pose.z, h_min, np.flatnonzero(vis))
    return vis


def _terrain_blocked(samples: LaneSamples, p, z0, h_min, cand) -> np.ndarray:
    # the road surface itself (every 4th sample) blocks a sightline passing below it
    blocked = np.zeros(len(samples.s), dtype=bool)
    ground = np.column_stack([samples.xy[::4], samples.z[::4]])
    for chunk in np.array_split(cand, max(1, len(cand) // 256)):
        d = samples.xy[chunk] - p
        n2 = np.maximum(np.sum(d * d, axis=1), 1e-12)
        rel = ground[None, :, :2] - p
        u = np.einsum("ijk,ik->ij", rel, d) / n2[:, None]
        lat = np.abs(_cross(d[:, None, 0], d[:, None, 1], rel[..., 0], rel[..., 1])) / np.sqrt(n2)[:, None]
        z_line = z0 + u * (samples.z[chunk, None] + h_min - z0)
        near = (u > 1e-3) & (u < 1 - 1e-3) & (lat < 2.0)
        blocked[chunk] = np.any(near & (ground[None, :, 2] > z_line + 1e-3), axis=1)
    return blocked


def fov_sequence(samples: LaneSamples, poses: list[SensorPose], n_lanes: int,
                 h_min: float = 1.0) -> list[VisibleIntervals]:
    """The visible intervals at each pose."""
    return [VisibleIntervals.from_mask(samples.lane, samples.s, visible_mask(samples, pose, h_min), n_lanes)
            for pose in poses]


@dataclass(frozen=True, eq=False)
class Scene:
    """A lane graph with a synthetic FOV history. Attributes: name, graph, dt [s], visible
    (one VisibleIntervals per tick)."""

    name: str
    graph: LaneGraph
    dt: float
    visible: tuple[VisibleIntervals, ...]


def _ego_poses(route, s0, speed_at, n, dt, lateral, range_m, polygons_at):
    poses, s = [], s0
    for k in range(n):
        xy = route.path.position(s, lateral[k])
        poses.append(SensorPose((float(xy[0]), float(xy[1])), float(route.path.elevation(s)) + 1.6,
                                range_m, polygons_at(k, s)))
        s += speed_at(s) * dt
    return poses


@lru_cache(maxsize=16)
def builtin_scene(name: str, dt: float = 0.1, duration: float = 12.0) -> Scene:
    """``summit`` (ego at 25 m/s towards the crest), ``junction`` (ego slowing and creeping up
    to the T junction past two parked trucks and the corner buildings) or ``overtake`` (ego
    behind a 12 m truck, edging out onto the oncoming lane)."""
    n = int(round(duration / dt)) + 1
    if name == "summit":
        net = load_network(networks_dir() / "blind_summit" / "blind_summit.net.xml")
        route = build_route(net, ["E0"])
        poses = _ego_poses(route, 160.0, lambda s: 25.0, n, dt, np.zeros(n), 100.0, lambda k, s: ())
    elif name == "junction":
        net = load_network(networks_dir() / "t_junction" / "t_junction.net.xml")
        route = build_route(net, ["S2J", "J2W"])
        parked = net.lane("W2J_0").centre
        trucks = tuple(box(*parked.position(s, -1.2), float(parked.heading(s)), 12.0, 2.5) for s in (159.0, 174.0))
        text = (networks_dir() / "t_junction" / "t_junction.poly.add.xml").read_text()
        buildings = tuple(np.array([[float(c) for c in p.split(",")] for p in shape.split()])
                          for shape in re.findall(r'shape="([^"]+)"', text))
        # slow down towards the stop line at s = 92.5 and creep up to it
        speed = lambda s: float(np.clip(8.0 * np.sqrt(max(89.0 - s, 0.0) / 56.5), 0.8, 8.0)) if s < 92.0 else 0.0
        poses = _ego_poses(route, 32.5, speed, n, dt, np.zeros(n), 100.0, lambda k, s: trucks + buildings)
    elif name == "overtake":
        net = load_network(networks_dir() / "overtake" / "overtake.net.xml")
        route = build_route(net, ["E0"])
        lateral = np.minimum(0.4 * dt * np.arange(n), 2.5)

        def truck(k, s):
            ts = 100.0 + 12.0 * k * dt + 2.25 + 10.0 + 6.0
            return (box(*route.path.position(ts, 0.0), float(route.path.heading(ts)), 12.0, 2.5),)
        poses = _ego_poses(route, 100.0, lambda s: 12.0, n, dt, lateral, 200.0, truck)
    else:
        raise ValueError(f"unknown scene {name!r}; expected summit, junction or overtake")
    graph = lanes_of_interest(net, route)
    samples = LaneSamples.of(graph)
    return Scene(name, graph, dt, tuple(fov_sequence(samples, poses, len(graph))))


def _median_us(fn, args: list, repeat: int) -> float:
    per = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for a in args:
            fn(*a)
        per.append((time.perf_counter() - t0) / len(args) * 1e6)
    return float(np.median(per))


def bench(quick: bool = False) -> dict[str, float]:
    """Microseconds per ``HiddenSet.copy`` and per planner-style ``step`` (0.5 s propagate +
    observe of a predicted FOV) on the junction scene, plus the no-observation propagate."""
    scene = builtin_scene("junction", dt=0.5)
    odd = ODD()
    sets = [HiddenSet.initial(scene.graph, scene.visible[0], 0.0, odd)]
    for vis in scene.visible[1:]:
        sets.append(sets[-1].step(scene.dt, vis))
    pairs = [(h, scene.dt, v) for h, v in zip(sets[:-1], scene.visible[1:])]
    repeat = 5 if quick else 25
    inner = 20 if quick else 100
    return {
        "hidden_copy_us": _median_us(lambda h: h.copy(), [(h,) for h in sets] * inner, repeat),
        "hidden_step_us": _median_us(lambda h, dt, v: h.step(dt, v), pairs * inner, repeat),
        "hidden_propagate_us": _median_us(lambda h, dt, v: h.propagate(dt), pairs * inner, repeat),
        "hidden_shadows_mean": float(np.mean([len(h) for h in sets])),
    }


if __name__ == "__main__":
    print(bench())
