"""Benchmarks of the visibility kernel (``occsim bench``): speed and speed-up over the shapely
reference on the built-in scenes, with the answers checked identical.

Scenes (SUMO-free, built from the committed networks):
- overtake: ego 10 m behind a 12 m x 2.5 m truck on E0_0, sensor range 200 m, both lanes;
- junction: the T junction with its corner buildings and two parked 12 m x 2.5 m trucks along
  W2J's curb near the junction, ego on S2J 17.5 m before the stop line, all lanes;
- summit: ego on the blind summit's up-slope, both lanes, road-surface terrain.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from occsim.perception.occluders import Occluders
from occsim.perception.reference import reference_lane_visibility
from occsim.perception.sumo_polys import read_polygons
from occsim.perception.terrain import Terrain
from occsim.perception.visibility import LaneSamples, Sensor, lane_visibility, lane_visibility_batch
from occsim.road.sumo_net import load_network
from occsim.scenarios.catalogue import networks_dir

TRUCK = (12.0, 2.5)  # length, width [m]


@dataclass(frozen=True, eq=False)
class Scene:
    """One visibility call to time.

    Attributes:
        name: scene name used in metric keys.
        sensor: the ego's sensor.
        statics: static occluders.
        vehicles: (N, 5) x, y, yaw, length, width of vehicle occluders [m, rad].
        samples: lane samples of the lanes of interest.
        terrain: road surface (None when flat).
        h_min: target height [m].
    """

    name: str
    sensor: Sensor
    statics: Occluders
    vehicles: np.ndarray
    samples: LaneSamples
    terrain: Terrain | None
    h_min: float = 1.0

    def occluders(self) -> Occluders:
        v = self.vehicles
        return self.statics.with_vehicles(v[:, 0], v[:, 1], v[:, 2], v[:, 3], v[:, 4])


def overtake_scene() -> Scene:
    net = load_network(networks_dir() / "overtake" / "overtake.net.xml")
    truck_x = 500.0
    ego_x = truck_x - TRUCK[0] / 2 - 10.0 - 4.5 / 2
    return Scene("overtake", Sensor(ego_x, -1.75, 0.0, 1.6, 200.0), Occluders.empty(),
                 np.array([[truck_x, -1.75, 0.0, *TRUCK]]),
                 LaneSamples.from_network(net, ["E0_0", "-E0_0"]), None)


def junction_scene() -> Scene:
    net = load_network(networks_dir() / "t_junction" / "t_junction.net.xml")
    buildings = read_polygons(networks_dir() / "t_junction" / "t_junction.poly.add.xml")
    # parked on W2J's curb (right edge y = -3.5), mostly off the lane, fronts 20 m and 35 m
    # before the junction's west edge
    trucks = np.array([[-26.0, -4.25, 0.0, *TRUCK], [-41.0, -4.25, 0.0, *TRUCK]])
    return Scene("junction", Sensor(1.75, -25.0, 0.0, 1.6, 100.0), Occluders.from_polygons(list(buildings.values())),
                 trucks, LaneSamples.from_network(net, sorted(net.lanes)), None)


def summit_scene() -> Scene:
    net = load_network(networks_dir() / "blind_summit" / "blind_summit.net.xml")
    x = 300.0
    z = float(net.lane("E0_0").centre.elevation(x))
    return Scene("summit", Sensor(x, -1.75, z, 1.6, 100.0), Occluders.empty(), np.zeros((0, 5)),
                 LaneSamples.from_network(net, ["E0_0", "-E0_0"]), Terrain.from_network(net))


def _per_call_s(fn, min_time_s: float, min_calls: int) -> float:
    """Median over 5 batches of the mean time per call [s]."""
    fn()
    n = min_calls
    t0 = time.perf_counter()
    fn()
    one = max(time.perf_counter() - t0, 1e-7)
    n = max(min_calls, int(min_time_s / 5 / one))
    batches = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        batches.append((time.perf_counter() - t0) / n)
    return float(np.median(batches))


def bench_scene(scene: Scene, quick: bool = False) -> dict[str, float]:
    """Kernel time per call, points per second, speed-up over the reference, the cost of a
    whole per-tick FOV update (pack vehicles, visibility, visible fraction) and the cost per
    pose of a batch of 16 poses."""
    occ = scene.occluders()
    got = lane_visibility(scene.sensor, occ, scene.samples, scene.terrain, scene.h_min)
    ref = reference_lane_visibility(scene.sensor, occ, scene.samples, scene.terrain, scene.h_min)
    bad = int(np.count_nonzero(got.visible != ref.visible) + np.count_nonzero(got.occupied != ref.occupied))
    if bad:
        raise AssertionError(f"visibility kernel and reference disagree on {bad} samples in scene {scene.name}")
    kernel_s = _per_call_s(lambda: lane_visibility(scene.sensor, occ, scene.samples, scene.terrain, scene.h_min),
                           0.3 if quick else 1.5, 20)
    ref_s = _per_call_s(lambda: reference_lane_visibility(scene.sensor, occ, scene.samples, scene.terrain,
                                                          scene.h_min), 0.3 if quick else 1.5, 1)

    def tick():
        v = scene.vehicles
        o = scene.statics.with_vehicles(v[:, 0], v[:, 1], v[:, 2], v[:, 3], v[:, 4])
        return lane_visibility(scene.sensor, o, scene.samples, scene.terrain, scene.h_min).visible_fraction

    tick_s = _per_call_s(tick, 0.2 if quick else 1.0, 20)
    # 16 poses around the ego sharing the occluders, as a planner node's children would
    rng = np.random.default_rng(0)
    sen = scene.sensor
    poses = np.column_stack([sen.x + rng.uniform(-4, 4, 16), sen.y + rng.uniform(-1, 1, 16), np.full(16, sen.z)])
    batch_s = _per_call_s(lambda: lane_visibility_batch(poses, occ, scene.samples, scene.terrain, scene.h_min,
                                                        sen.height, sen.range), 0.2 if quick else 1.0, 5) / 16
    xy = scene.samples.xyz[:, :2]
    in_range = int(np.count_nonzero(np.hypot(xy[:, 0] - scene.sensor.x, xy[:, 1] - scene.sensor.y)
                                    <= scene.sensor.range))
    n = len(scene.samples)
    k = scene.name
    return {
        f"visibility_points_{k}": n,
        f"visibility_points_in_range_{k}": in_range,
        f"visibility_us_per_call_{k}": kernel_s * 1e6,
        f"visibility_points_per_s_{k}": n / kernel_s,
        f"visibility_reference_ms_per_call_{k}": ref_s * 1e3,
        f"visibility_speedup_vs_reference_{k}": ref_s / kernel_s,
        f"fov_update_us_{k}": tick_s * 1e6,
        f"visibility_us_per_pose_batch16_{k}": batch_s * 1e6,
        f"visible_fraction_{k}": got.visible_fraction,
    }


def bench_visibility(quick: bool = False) -> dict[str, float]:
    """All scenes; the headline numbers are over the overtaking and junction scenes: total
    points per total kernel time, and the smaller of their two speed-ups."""
    out: dict[str, float] = {}
    for make in (overtake_scene, junction_scene, summit_scene):
        out.update(bench_scene(make(), quick))
    heads = ("overtake", "junction")
    points = sum(out[f"visibility_points_{k}"] for k in heads)
    secs = sum(out[f"visibility_us_per_call_{k}"] * 1e-6 for k in heads)
    out["visibility_points_per_s"] = points / secs
    out["visibility_speedup_vs_reference"] = min(out[f"visibility_speedup_vs_reference_{k}"] for k in heads)
    return out
