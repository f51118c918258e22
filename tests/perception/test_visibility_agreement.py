"""The numba kernel and the shapely reference give identical answers."""

from __future__ import annotations

import numpy as np
from shapely.geometry import LineString, Polygon

from occsim.perception.occluders import Occluders
from occsim.perception.reference import reference_lane_visibility, reference_runs, reference_visible_points
from occsim.perception.visibility import LaneSamples, Sensor, lane_visibility, lane_visibility_batch, visible_points


def test_random_scenes_agree_exactly(random_scene):
    """>= 100 random scenes (vehicles, convex and non-convex buildings, hills), >= 10,000
    points: zero disagreements in visibility and occupancy."""
    rng = np.random.default_rng(20210712)
    n_points = n_visible = n_occupied = n_terrain_hidden = 0
    for _ in range(200):
        sc = random_scene(rng, 100)
        vis, occ = visible_points(sc.sensor, sc.occluders, sc.points, sc.terrain, 1.0)
        rvis, rocc = reference_visible_points(sc.sensor, sc.occluders, sc.points, sc.terrain, 1.0)
        assert np.array_equal(vis, rvis), np.flatnonzero(vis != rvis)
        assert np.array_equal(occ, rocc), np.flatnonzero(occ != rocc)
        # sorted points make tight blocks, exercising the block-level culling too
        order = np.lexsort(sc.points[:, :2].T)
        svis, socc = visible_points(sc.sensor, sc.occluders, sc.points[order], sc.terrain, 1.0)
        assert np.array_equal(svis, vis[order]) and np.array_equal(socc, occ[order])
        flat_vis, _ = visible_points(sc.sensor, sc.occluders, sc.points, None, 1.0)
        n_points += len(sc.points)
        n_visible += int(vis.sum())
        n_occupied += int(occ.sum())
        n_terrain_hidden += int((flat_vis & ~vis).sum())
    assert n_points >= 20_000
    # every kind of answer is exercised, not just one
    assert n_visible > 5_000 and n_points - n_visible > 5_000
    assert n_occupied > 600 and n_terrain_hidden > 400


def test_lattice_scenes_agree_on_touching_lines():
    """Dyadic coordinates put many sight lines exactly through corners and along edges: the
    closed-set convention (touching blocks) is the same in both implementations."""
    rng = np.random.default_rng(7)
    n_touch = n_points = 0
    for _ in range(40):
        polys = []
        for _ in range(rng.integers(1, 5)):
            x0, y0 = rng.integers(-16, 16, 2) * 0.5
            w, h = rng.integers(1, 8, 2) * 0.5
            if rng.random() < 0.5:
                polys.append(np.array([[x0, y0], [x0 + w, y0], [x0 + w, y0 + h], [x0, y0 + h]]))
            else:  # an L shape (non-convex)
                polys.append(np.array([[x0, y0], [x0 + 2 * w, y0], [x0 + 2 * w, y0 + h], [x0 + w, y0 + h],
                                       [x0 + w, y0 + 2 * h], [x0, y0 + 2 * h]]))
        occ = Occluders.from_polygons(polys)
        cx, cy = rng.integers(-16, 16, 2) * 0.5
        occ = occ.with_vehicles([cx], [cy], [0.0], [rng.integers(4, 16) * 0.5], [rng.integers(2, 6) * 0.5])
        sensor = Sensor(float(rng.integers(-20, 20) * 0.5), float(rng.integers(-20, 20) * 0.5), 0.0, 1.6, 24.0)
        g = np.arange(-24, 24.01, 0.5)
        xy = np.array(np.meshgrid(g, g)).reshape(2, -1).T
        pts = np.column_stack([xy, np.zeros(len(xy))])
        vis, o = visible_points(sensor, occ, pts)
        rvis, ro = reference_visible_points(sensor, occ, pts)
        assert np.array_equal(vis, rvis) and np.array_equal(o, ro)
        n_points += len(pts)
        shapes = [Polygon(p) for p in occ.polygons()]
        for k in rng.choice(len(pts), 300, replace=False):
            if (pts[k, 0], pts[k, 1]) == (sensor.x, sensor.y):
                continue
            seg = LineString([(sensor.x, sensor.y), tuple(pts[k, :2])])
            hits = [p for p in shapes if seg.intersects(p)]
            if hits and not any(seg.relate_pattern(p, "T********") for p in hits):
                n_touch += 1  # blocked only by touching a boundary
                assert not vis[k]
    assert n_points > 100_000 and n_touch >= 50


def test_lane_intervals_match_reference_runs(overtake_net):
    samples = LaneSamples.from_network(overtake_net, ["E0_0", "-E0_0"])
    rng = np.random.default_rng(3)
    for _ in range(20):
        xs = rng.uniform(100, 1900, 6)
        occ = Occluders.from_vehicles(xs, rng.choice([-1.75, 1.75], 6), rng.normal(0, 0.05, 6), 12.0, 2.5)
        sensor = Sensor(float(rng.uniform(100, 1900)), float(rng.uniform(-3, 3)), 0.0, 1.6, 200.0)
        got = lane_visibility(sensor, occ, samples)
        ref = reference_lane_visibility(sensor, occ, samples)
        assert np.array_equal(got.visible, ref.visible)
        for lane in samples.lane_ids:
            np.testing.assert_array_equal(got.intervals(lane), ref.intervals(lane))
        runs = reference_runs(got.visible, samples.s, samples.offsets)
        assert sum(len(r) for r in runs) == len(got.interval_s)


def test_batch_of_poses_equals_single_calls(junction_net):
    """A planner's batch (children of one node share the predicted occluders) gives exactly
    the single-pose answers, intervals included."""
    samples = LaneSamples.from_network(junction_net, sorted(junction_net.lanes))
    occ = Occluders.from_polygons([np.array([[-60.0, -60], [-10, -60], [-10, -9], [-60, -9]])]).with_vehicles(
        [-26.0, -41.0, 30.0], [-4.25, -4.25, 1.75], [0.0, 0.0, np.pi], [12.0, 12.0, 4.5], [2.5, 2.5, 1.8])
    rng = np.random.default_rng(9)
    poses = np.column_stack([rng.uniform(-3, 6, 25), rng.uniform(-40, -5, 25), np.zeros(25)])
    batch = lane_visibility_batch(poses, occ, samples, None, 1.0, 1.6, 100.0)
    assert len(batch) == 25
    for k, (x, y, z) in enumerate(poses):
        single = lane_visibility(Sensor(x, y, z, 1.6, 100.0), occ, samples)
        assert np.array_equal(batch.visible[k], single.visible) and np.array_equal(batch.occupied[k], single.occupied)
        for lane in samples.lane_ids:
            np.testing.assert_array_equal(batch[k].intervals(lane), single.intervals(lane))


def test_answers_do_not_depend_on_the_binning(random_scene):
    """Bins are only culling: one bin (every polygon a candidate everywhere) to many."""
    rng = np.random.default_rng(13)
    for _ in range(30):
        sc = random_scene(rng, 150)
        base = visible_points(sc.sensor, sc.occluders, sc.points, sc.terrain, 1.0)
        for nbins in (1, 3, 64, 4096):
            got = visible_points(sc.sensor, sc.occluders, sc.points, sc.terrain, 1.0, nbins=nbins)
            assert np.array_equal(got[0], base[0]) and np.array_equal(got[1], base[1])
