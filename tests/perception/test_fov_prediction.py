"""FOV polygon against the kernel, and occluder prediction (the predicted FOV's input)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
import shapely

from occsim.perception.fov import OccluderPredictor, fov_polygon, predicted_occluders
from occsim.perception.occluders import Occluders
from occsim.perception.visibility import LaneSamples, Sensor, lane_visibility, visible_points


def test_fov_polygon_agrees_with_the_kernel_away_from_its_boundary(random_scene):
    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(15):
        sc = random_scene(rng, 300)
        fov = fov_polygon(sc.sensor, sc.occluders, quad_segs=64)
        vis, _ = visible_points(sc.sensor, sc.occluders, sc.points)  # terrain is not in the polygon
        pts = shapely.points(sc.points[:, :2])
        d_edge = shapely.distance(pts, fov.boundary) if not fov.is_empty else np.full(len(pts), np.inf)
        r = np.hypot(sc.points[:, 0] - sc.sensor.x, sc.points[:, 1] - sc.sensor.y)
        # away from the polygon's edges and from the ring between inscribed polygon and circle
        ok = (d_edge > 1e-6) & (np.abs(r - sc.sensor.range) > sc.sensor.range * 1e-3)
        inside = shapely.contains(fov, pts) if not fov.is_empty else np.zeros(len(pts), bool)
        np.testing.assert_array_equal(inside[ok], vis[ok])
        checked += int(ok.sum())
    assert checked > 3000


def test_fov_polygon_limits():
    sensor = Sensor(0.0, 0.0, 0.0, 1.6, 50.0)
    disk = fov_polygon(sensor, Occluders.empty(), quad_segs=64)
    assert disk.area == pytest.approx(np.pi * 50.0 ** 2, rel=1e-3)
    truck = Occluders.from_vehicles([16.0], [0.0], [0.0], [12.0], [2.5])
    fov = fov_polygon(sensor, truck, quad_segs=64)
    # the wedge behind the truck from x = 10 to the range circle: half-angle atan(1/8)
    wedge = np.arctan(1 / 8) * 50.0 ** 2 - 10.0 * 1.25
    assert disk.area - fov.area == pytest.approx(wedge, rel=2e-3)
    assert fov_polygon(Sensor(16.0, 0.0), truck).is_empty  # sensor inside an occluder


@dataclass
class Vehicles:
    x: np.ndarray
    y: np.ndarray
    yaw: np.ndarray
    speed: np.ndarray
    length: np.ndarray
    width: np.ndarray
    lane: tuple
    lane_s: np.ndarray


def vehicles(rows, lanes, lane_s):
    a = np.array(rows, dtype=float)
    return Vehicles(*(a[:, k] for k in range(6)), tuple(lanes), np.asarray(lane_s, dtype=float))


def test_constant_speed_along_lanes_and_headings(overtake_net):
    # a truck on E0_0 at x = 500, a car on -E0_0 (westbound) at x = 900, one off-lane at 45 deg
    v = vehicles([[500.0, -1.75, 0.0, 12.0, 12.0, 2.5], [900.0, 1.75, np.pi, 20.0, 4.5, 1.8],
                  [0.0, 50.0, np.pi / 4, 10.0, 4.5, 1.8]], ["E0_0", "-E0_0", ""], [500.0, 1100.0, 0.0])
    pred = OccluderPredictor.build(overtake_net, Occluders.empty(), v, horizon_s=5.0)
    poses = pred.poses(np.array([0.0, 2.0]))
    np.testing.assert_allclose(poses[0], np.column_stack([v.x, v.y, v.yaw]), atol=1e-9)
    np.testing.assert_allclose(poses[1, 0], [524.0, -1.75, 0.0], atol=1e-9)
    np.testing.assert_allclose(poses[1, 1, :2], [860.0, 1.75], atol=1e-9)
    assert np.cos(poses[1, 1, 2]) == pytest.approx(-1.0)
    np.testing.assert_allclose(poses[1, 2, :2], [20.0 / np.sqrt(2), 50.0 + 20.0 / np.sqrt(2)], atol=1e-9)
    occ = pred.at(2.0)
    assert len(occ) == 3 and occ.n_vehicles == 3
    np.testing.assert_allclose(occ.polygon(0).mean(axis=0), [524.0, -1.75], atol=1e-9)


def test_lane_followers_take_the_straightest_successor(junction_net):
    # eastbound on W2J_0, 5 m before its end at x = -7.5: 1 s and 2 s later at 10 m/s it is
    # 10 m and 20 m on, straight through the junction (not turning right into J2S)
    v = vehicles([[-12.5, -1.75, 0.0, 10.0, 4.5, 1.8]], ["W2J_0"], [187.5])
    poses = OccluderPredictor.build(junction_net, Occluders.empty(), v).poses(np.array([1.0, 2.0]))
    np.testing.assert_allclose(poses[:, 0], [[-2.5, -1.75, 0.0], [7.5, -1.75, 0.0]], atol=1e-9)


def test_predicted_fov_moves_the_shadow(overtake_net):
    """The truck ahead drives on at 12 m/s while the (hypothetical) ego stays: after 2 s its
    own lane is visible 24 m further."""
    samples = LaneSamples.from_network(overtake_net, ["E0_0"])
    v = vehicles([[500.0, -1.75, 0.0, 12.0, 12.0, 2.5]], ["E0_0"], [500.0])
    sensor = Sensor(481.75, -1.75, 0.0, 1.6, 200.0)
    now = lane_visibility(sensor, predicted_occluders(Occluders.empty(), v, 0.0, overtake_net), samples)
    later = lane_visibility(sensor, predicted_occluders(Occluders.empty(), v, 2.0, overtake_net), samples)
    assert now.intervals("E0_0")[-1, 1] == 493.5 and later.intervals("E0_0")[-1, 1] == 517.5
