"""The line-of-sight stopping bound (perception/sight.py) on the blind summit: its sight
distances against the closed form and against the terrain kernel's own lane visibility, and
the stopping speed against the equation it solves."""

from __future__ import annotations

import numpy as np
import pytest

from occsim.perception.occluders import Occluders
from occsim.perception.sight import sight_bound, sight_distances, stopping_speed
from occsim.perception.terrain import Terrain
from occsim.perception.visibility import LaneSamples, Sensor, lane_visibility

CREST = 329.16
RUN = 79.16
GRADE = 10.0 / RUN
PS = np.array([0.0, 250.0, CREST, 408.32, 658.32])
PZ = np.array([0.0, 0.0, 10.0, 0.0, 0.0])


def closed_form(x_e: float, eye: float = 1.6, target: float = 1.0) -> float:
    """Sight distance from an eye before the crest to the first hidden target on the far
    slope: with L = crest - x_e, a target d past the crest is seen iff
    d (10 - z_eye + GRADE L) < target L."""
    z_eye = float(np.interp(x_e, PS, PZ)) + eye
    L = CREST - x_e
    return L + target * L / (10.0 - z_eye + GRADE * L)


@pytest.mark.parametrize("x_e", [240.0, 260.0, 280.0, 300.0, 315.0, 318.0])
def test_sight_distance_matches_closed_form(x_e):
    d = sight_distances(PS, PZ, np.array([x_e]), sensor_height=1.6, target_height=1.0, range_m=100.0)[0]
    exact = closed_form(x_e)
    assert exact < 100.0
    assert exact - 0.05 - 1e-9 <= d <= exact  # never longer than the truth, within one step


def test_sight_distance_is_the_range_where_nothing_hides():
    d = sight_distances(PS, PZ, np.array([100.0, 325.0, 500.0]), sensor_height=1.6, target_height=1.0,
                        range_m=100.0)
    np.testing.assert_allclose(d, [100.0, 100.0, 100.0])


@pytest.mark.parametrize("x_e", [270.0, 300.0, 316.0])
def test_sight_distance_agrees_with_the_terrain_kernel(summit_net, x_e):
    """An independent computation: the terrain kernel sees every sample of the ego's lane up to
    the sight distance and hides the first one past it (to the samples' spacing)."""
    samples = LaneSamples.from_network(summit_net, ["E0_0"], 0.1)
    sensor = Sensor(x_e, -1.75, float(np.interp(x_e, PS, PZ)), 1.6, 100.0)
    vis = lane_visibility(sensor, Occluders.empty(), samples, Terrain.from_network(summit_net), h_min=1.0)
    x = samples.xyz[:, 0]
    ahead = x > x_e
    first_hidden = float(x[ahead & ~vis.visible].min()) - x_e
    d = sight_distances(PS, PZ, np.array([x_e]), sensor_height=1.6, target_height=1.0, range_m=100.0)[0]
    assert vis.visible[ahead & (x - x_e <= d - 0.1)].all()
    assert d - 0.1 <= first_hidden <= d + 0.05 + 0.1


def test_stopping_speed_solves_the_stopping_equation():
    d = np.array([0.0, 2.0, 2.25, 10.0, 20.3, 100.0])
    v = stopping_speed(d, reaction_s=0.5, decel=8.0, front_m=2.25)
    assert v[0] == 0.0 and v[1] == 0.0 and v[2] == 0.0
    np.testing.assert_allclose(2.25 + v[3:] * 0.5 + v[3:] ** 2 / 16.0, d[3:])


def test_summit_bound_lowest_speed_before_the_crest():
    b = sight_bound(PS, PZ, sensor_height=1.6, target_height=1.0, range_m=100.0, reaction_s=0.5, decel=8.0,
                    front_m=2.25, speed_cap=30.0)
    k = int(np.argmin(b.speed_mps))
    assert 314.0 <= b.s[k] <= 321.0  # a few metres before the crest
    exact = stopping_speed(np.array([closed_form(b.s[k])]), reaction_s=0.5, decel=8.0, front_m=2.25)[0]
    assert exact - 0.05 <= b.speed_mps[k] <= exact
    assert 13.3 < b.speed_mps[k] < 13.6
    assert b.speed_mps.max() == 30.0 and b.at(np.array([100.0]))[0] == 30.0
