"""``LaneClearing.runs`` (one kernel call: visibility and the runs of visible-or-occupied
samples) against ``runs_reference`` (``lane_visibility``'s masks, runs found in plain
Python), exactly, on random scenes over built-in networks."""

from __future__ import annotations

import numpy as np
import pytest

from occsim.perception.cleared import LaneClearing
from occsim.perception.occluders import Occluders
from occsim.perception.terrain import Terrain
from occsim.perception.visibility import BLOCK_SIZE, LaneSamples, Sensor, lane_visibility



def _building(rng, centre):
    """A simple polygon with vertices at increasing angles round ``centre`` (often
    non-convex)."""
    from shapely.geometry import Polygon

    while True:
        k = int(rng.integers(3, 8))
        ang = np.sort(rng.uniform(0, 2 * np.pi, k))
        poly = centre + rng.uniform(2, 10, k)[:, None] * np.column_stack([np.cos(ang), np.sin(ang)])
        if Polygon(poly).is_valid and Polygon(poly).area > 1.0:
            return poly


def _scene(rng, net, samples):
    """Buildings and vehicles scattered over the network's sample points (some vehicles on
    a lane, one sometimes right over the sensor), and a sensor on or near a lane."""
    pts = samples.xyz
    centre = pts[rng.integers(0, len(pts))]
    polys = [_building(rng, pts[rng.integers(0, len(pts)), :2] + rng.normal(0, 8, 2))
             for _ in range(rng.integers(0, 4))]
    sensor_xy = centre[:2] + rng.normal(0, 2.0, 2)
    if rng.random() < 0.4:
        # a picket fence near the sensor: far lanes seen through its gaps, sample by sample
        ang = rng.uniform(0, 2 * np.pi)
        d = np.array([np.cos(ang), np.sin(ang)])
        foot = sensor_xy + rng.uniform(2, 5) * d
        for j in range(-8, 9):
            c = foot + j * rng.uniform(0.15, 0.3) * np.array([-d[1], d[0]])
            polys.append(c + 0.04 * np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]))
    occ = Occluders.from_polygons(polys) if polys else Occluders.empty()
    nv = int(rng.integers(0, 10))
    at = pts[rng.integers(0, len(pts), nv), :2] + rng.normal(0, 1.0, (nv, 2))
    if nv and rng.random() < 0.15:
        at[0] = sensor_xy + rng.normal(0, 0.5, 2)  # the sensor inside a vehicle: it sees nothing
    occ = occ.with_vehicles(at[:, 0], at[:, 1], rng.uniform(-np.pi, np.pi, nv), rng.uniform(3, 14, nv),
                            rng.uniform(1.6, 2.6, nv), observed=bool(rng.random() < 0.8))
    return float(sensor_xy[0]), float(sensor_xy[1]), float(centre[2]), occ


def test_runs_are_the_reference_runs_bit_for_bit(summit_net, junction_net, overtake_net):
    rng = np.random.default_rng(7)
    lone = crossing = blocked = total = 0
    for which, net, trial in [(w, n, t) for w, n in (("summit", summit_net), ("junction", junction_net),
                                                     ("overtake", overtake_net)) for t in range(40)]:
        lanes = sorted(net.lanes)
        terrain = Terrain.from_network(net) if net.has_elevation else None
        spacing = float(rng.choice([0.5, 1.0, 0.37]))
        samples = LaneSamples.from_network(net, lanes, spacing)
        clearing = LaneClearing.build(samples, terrain, float(rng.uniform(1.0, 2.5)), float(rng.uniform(30, 150)),
                                      float(rng.uniform(0.5, 1.5)), int(rng.choice([64, 256])))
        x, y, z, occ = _scene(rng, net, samples)
        off, lo, hi = clearing.runs(x, y, z, occ)
        ref = clearing.runs_reference(x, y, z, occ)
        for got, want in zip((off, lo, hi), ref):
            assert got.dtype == want.dtype and np.array_equal(got, want), (which, trial)
        assert off.shape == (len(lanes) + 1,) and np.all(lo <= hi)
        total += len(lo)
        lone += int(np.sum(lo == hi))
        # first and last sample of every run: some runs go on from one block of samples into
        # the next (the kernel scans block by block)
        for k in range(len(lanes)):
            sl = samples.lane_slice(lanes[k])
            i_lo = sl.start + np.searchsorted(samples.s[sl], lo[off[k]:off[k + 1]])
            i_hi = sl.start + np.searchsorted(samples.s[sl], hi[off[k]:off[k + 1]])
            crossing += int(np.sum(i_lo // BLOCK_SIZE != i_hi // BLOCK_SIZE))
        vis = lane_visibility(Sensor(x, y, z, clearing.height, clearing.range), occ, samples, terrain, clearing.h_min)
        blocked += not vis.visible.any()
    assert total > 400 and lone > 20 and crossing > 100 and blocked > 3, (total, lone, crossing, blocked)


def test_a_sensor_inside_a_vehicle_clears_only_that_vehicle(junction_net):
    samples = LaneSamples.from_network(junction_net, sorted(junction_net.lanes), 0.5)
    lane = "S2J_0"  # the southern approach, 92.5 m: the truck stands in its middle
    s = samples.lane_s(lane)
    x, y = junction_net.lane(lane).centre.position(float(s[len(s) // 2]))
    yaw = float(junction_net.lane(lane).centre.heading(float(s[len(s) // 2])))
    clearing = LaneClearing.build(samples, None, 1.6, 100.0, 1.0)
    truck = Occluders.from_vehicles([x], [y], [yaw], [12.0], [2.5])
    off, lo, hi = clearing.runs(float(x), float(y), 0.0, truck)
    k = samples.lane_index(lane)
    # one run on the truck's lane: its body, 12 m long, sampled every 0.5 m
    assert list(np.diff(off)) == [1 if j == k else 0 for j in range(len(samples.lane_ids))]
    assert hi[0] - lo[0] == pytest.approx(12.0, abs=0.5) and lo[0] <= s[len(s) // 2] <= hi[0]
    # the same truck not observed: it blocks the view and clears nothing
    ghost = Occluders.from_vehicles([x], [y], [yaw], [12.0], [2.5], observed=False)
    off, lo, hi = clearing.runs(float(x), float(y), 0.0, ghost)
    assert off[-1] == 0 and len(lo) == 0
