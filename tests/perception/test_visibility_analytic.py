"""Visibility against closed-form answers: shadow wedges of a truck, range, conventions."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest

from occsim.perception.occluders import Occluders
from occsim.perception.visibility import LaneSamples, Sensor, lane_visibility, visible_points


def segment_hits_box(s, q, box) -> bool:
    """Exact (rational) Liang-Barsky: does the closed segment s-q meet the closed box?"""
    (sx, sy), (qx, qy) = [(F(a), F(b)) for a, b in (s, q)]
    x0, y0, x1, y1 = (F(v) for v in box)
    t0, t1 = F(0), F(1)
    for p, d, lo, hi in ((sx, qx - sx, x0, x1), (sy, qy - sy, y0, y1)):
        if d == 0:
            if not lo <= p <= hi:
                return False
            continue
        a, b = (lo - p) / d, (hi - p) / d
        t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
    return t0 <= t1


def grid(x0, x1, y0, y1, step=0.25):
    xs = np.arange(x0, x1 + 1e-9, step)
    ys = np.arange(y0, y1 + 1e-9, step)
    xy = np.array(np.meshgrid(xs, ys)).reshape(2, -1).T
    return np.column_stack([xy, np.zeros(len(xy))])


TRUCK = Occluders.from_vehicles([16.0], [0.0], [0.0], [12.0], [2.5])  # box [10, 22] x [-1.25, 1.25]
BOX = (10.0, -1.25, 22.0, 1.25)


@pytest.mark.parametrize("offset", [0.0, 5.0e5])
def test_truck_hides_exactly_its_wedge_from_behind(offset):
    """Sensor on the truck's axis: hidden iff x >= 10 and |y| <= x / 8 (the rays through the
    rear corners), boundary rays included; also in UTM-sized coordinates."""
    pts = grid(-5, 60, -10, 10)
    x, y = pts[:, 0].copy(), pts[:, 1].copy()
    pts[:, :2] += offset
    truck = Occluders.from_vehicles([16.0 + offset], [offset], [0.0], [12.0], [2.5])
    vis, occ = visible_points(Sensor(offset, offset, 0.0, 1.6, 100.0), truck, pts)
    hidden = (x >= 10) & (8 * np.abs(y) <= x)
    np.testing.assert_array_equal(vis, ~hidden)
    assert np.count_nonzero(hidden & (8 * np.abs(y) == x)) > 50  # points exactly on the rays
    in_box = (x >= 10) & (x <= 22) & (np.abs(y) <= 1.25)
    np.testing.assert_array_equal(occ, in_box)
    if offset:
        return
    # just off the ray through the corner (10, 1.25): visible; on it: hidden
    eps = 1e-9
    probe = np.array([[40.0, 5.0, 0.0], [40.0, 5.0 + eps, 0.0], [10.0, 1.25, 0.0], [10.0 - eps, 1.25, 0.0]])
    v, _ = visible_points(Sensor(0.0, 0.0), TRUCK, probe)
    np.testing.assert_array_equal(v, [False, True, False, True])


@pytest.mark.parametrize("sensor_xy", [(0.0, 2.5), (3.0, -4.0), (30.0, 6.0), (16.0, -3.0)])
def test_truck_shadow_matches_exact_segment_test(sensor_xy):
    """From the side, diagonally, ahead and beside: the shadow is bounded by the rays through
    the two tangent corners and by the faces turned to the sensor."""
    pts = grid(-20, 60, -15, 15, 0.5)
    vis, _ = visible_points(Sensor(*sensor_xy, 0.0, 1.6, 1000.0), TRUCK, pts)
    expected = np.array([not segment_hits_box(sensor_xy, p[:2], BOX) for p in pts])
    np.testing.assert_array_equal(vis, expected)


def test_overtaking_shadow_on_both_lanes(overtake_net):
    """Ego 10 m behind a truck on E0_0: its own lane is visible up to the truck's rear face,
    the oncoming lane up to where the ray through the truck's rear left corner meets it."""
    samples = LaneSamples.from_network(overtake_net, ["E0_0", "-E0_0"])
    truck = Occluders.from_vehicles([500.0], [-1.75], [0.0], [12.0], [2.5])
    sensor = Sensor(481.75, -1.75, 0.0, 1.6, 200.0)
    vis = lane_visibility(sensor, truck, samples)
    np.testing.assert_array_equal(vis.intervals("E0_0"), [[282.0, 493.5]])
    # ray from (481.75, -1.75) through (494, -0.5) reaches y = 1.75 at x = 481.75 + 3.5 * 12.25 / 1.25
    x_cut = 481.75 + 3.5 * 12.25 / 1.25
    x_last = np.floor(x_cut * 2) / 2
    np.testing.assert_array_equal(vis.intervals("-E0_0"), [[2000.0 - x_last, 2000.0 - 282.0]])
    occ_s = samples.lane_s("E0_0")[vis.occupied_mask("E0_0")]
    np.testing.assert_array_equal(occ_s, np.arange(494.0, 506.01, 0.5))
    assert not vis.any_visible("E0_0", 494.0, 2000.0) and vis.any_visible("-E0_0", 1480.0, 1490.0)
    assert vis.visible_fraction == pytest.approx(np.count_nonzero(vis.visible) / len(samples))
    assert vis.lane_visible_fraction("E0_0") == pytest.approx((493.5 - 282.0) / 0.5 / 4001 + 1 / 4001)


def test_range_is_horizontal_and_closed():
    pts = np.array([[10.0, 0.0, 0.0], [6.0, 8.0, 50.0], [10.0 + 1e-9, 0.0, 0.0], [0.0, -10.000001, 0.0]])
    vis, _ = visible_points(Sensor(0.0, 0.0, 0.0, 1.6, 10.0), Occluders.empty(), pts)
    np.testing.assert_array_equal(vis, [True, True, False, False])


def test_points_in_or_on_occluders_and_sensor_inside():
    occ = Occluders.from_polygons([np.array([[30.0, -5], [40, -5], [40, 5], [30, 5]])]).with_vehicles(
        [16.0], [0.0], [0.0], [12.0], [2.5])
    pts = np.array([[16.0, 0.0, 0], [22.0, 0.5, 0], [22.0, 1.25, 0], [35.0, 0.0, 0], [5.0, 3.0, 0]])
    vis, o = visible_points(Sensor(0.0, 0.0), occ, pts)
    np.testing.assert_array_equal(vis, [False, False, False, False, True])
    np.testing.assert_array_equal(o, [True, True, True, False, False])  # buildings hold no vehicle
    # a sensor inside (or on) an occluder sees nothing; the box around it is still occupied
    for sx in (16.0, 10.0):
        vis, o = visible_points(Sensor(sx, 0.0), occ, pts)
        assert not vis.any()
        np.testing.assert_array_equal(o, [True, True, True, False, False])


def test_unobserved_boxes_block_but_clear_nothing():
    occ = Occluders.from_vehicles([16.0], [0.0], [0.0], [12.0], [2.5], observed=False)
    vis, o = visible_points(Sensor(0.0, 0.0), occ, np.array([[16.0, 0.0, 0.0], [30.0, 0.0, 0.0]]))
    assert not vis.any() and not o.any()


def test_lane_without_visible_samples_has_no_intervals(overtake_net):
    samples = LaneSamples.from_network(overtake_net, ["E0_0"], spacing=2.0)
    vis = lane_visibility(Sensor(-500.0, 0.0), Occluders.empty(), samples)
    assert vis.intervals("E0_0").shape == (0, 2) and vis.visible_fraction == 0.0
    # the lane end is a sample even when the spacing does not divide the length
    s = LaneSamples.from_network(overtake_net, ["E0_0"], spacing=0.7).lane_s("E0_0")
    assert s[0] == 0.0 and s[-1] == pytest.approx(2000.0) and np.all(np.diff(s) <= 0.7 + 1e-9)


def test_invalid_arguments_fail_loudly():
    with pytest.raises(ValueError, match="h_min"):
        visible_points(Sensor(0.0, 0.0), Occluders.empty(), np.zeros((1, 3)), h_min=0.0)
    with pytest.raises(ValueError, match="height and range"):
        Sensor(0.0, 0.0, 0.0, 1.6, -1.0)
