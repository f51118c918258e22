"""Exact predicates against rational arithmetic; occluder packing; SUMO polygon reading."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest
from shapely.geometry import Point, Polygon

from occsim.perception.kernels.culling import pseudo_angle
from occsim.perception.kernels.boxes import append_boxes
from occsim.perception.kernels.predicates import in_closed_polygon, orient, orient_exact
from occsim.perception.occluders import Occluders, vehicle_corners
from occsim.perception.sumo_polys import read_polygons
from occsim.scenarios.catalogue import networks_dir

NETS = networks_dir()


def exact_sign(ax, ay, bx, by, cx, cy) -> int:
    d = (F(ax) - F(cx)) * (F(by) - F(cy)) - (F(ay) - F(cy)) * (F(bx) - F(cx))
    return (d > 0) - (d < 0)


def test_orientation_is_exact_on_nearly_collinear_points():
    """Points on (or a few ulps off) long lines, where the rounded determinant's sign is
    often wrong: the filtered predicate and its exact fallback both match rationals."""
    rng = np.random.default_rng(1)
    n_zero = n_rescued = 0
    for _ in range(4000):
        a, b = rng.uniform(-1e3, 1e3, 2), rng.uniform(-1e3, 1e3, 2)
        c = a + rng.uniform(-1, 2) * (b - a)
        c = np.nextafter(c, c + rng.choice([-1, 0, 1], 2))
        args = (*a, *b, *c)
        want = exact_sign(*args)
        assert orient(*args) == want and orient_exact(*args) == want
        naive = (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0])
        n_rescued += int(np.sign(naive) != want)
        n_zero += int(want == 0)
    assert n_rescued > 100  # the naive sign is wrong this often: the exact path is exercised
    # exactly collinear dyadic points
    for k in range(-8, 9):
        assert orient(0.0, 0.0, 1.5, 0.75, 1.5 * k, 0.75 * k) == 0


def test_point_in_closed_polygon_matches_shapely_covers():
    rng = np.random.default_rng(2)
    poly = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [1.0, 1.0], [1.0, 3.0], [0.0, 3.0]])  # an L
    shp = Polygon(poly)
    g = np.arange(-1.0, 5.01, 0.25)  # a grid hitting edges and corners exactly
    pts = np.vstack([np.array(np.meshgrid(g, g)).reshape(2, -1).T, rng.uniform(-1, 5, (2000, 2))])
    got = np.array([in_closed_polygon(x, y, poly, 0, len(poly)) for x, y in pts])
    want = np.array([shp.covers(Point(x, y)) for x, y in pts])
    np.testing.assert_array_equal(got, want)
    assert np.count_nonzero([shp.boundary.covers(Point(p)) for p in pts]) > 40


def test_pseudo_angle_is_monotone_in_the_bearing():
    th = np.sort(np.random.default_rng(3).uniform(0, 2 * np.pi, 5000))
    pa = np.array([pseudo_angle(np.cos(t), np.sin(t)) for t in th])
    assert np.all(np.diff(pa) > 0) and pa[0] >= 0 and pa[-1] < 4


def test_vehicle_corners_and_kernel_boxes():
    c = vehicle_corners([10.0], [5.0], [np.pi / 2], [4.0], [2.0])[0]
    np.testing.assert_allclose(c, [[11.0, 3.0], [11.0, 7.0], [9.0, 7.0], [9.0, 3.0]], atol=1e-12)
    rng = np.random.default_rng(4)
    x, y, yaw = rng.uniform(-100, 100, 50), rng.uniform(-100, 100, 50), rng.uniform(-4, 4, 50)
    length, width = rng.uniform(3, 12, 50), rng.uniform(1.5, 2.6, 50)
    e = Occluders.empty()
    xy, off, veh, convex, bbox = append_boxes(e.kernel_arrays(), x, y, yaw, length, width, 1e-3)
    np.testing.assert_allclose(xy.reshape(-1, 4, 2), vehicle_corners(x, y, yaw, length, width), atol=1e-12)
    areas = [Polygon(p).area for p in xy.reshape(-1, 4, 2)]
    np.testing.assert_allclose(areas, length * width, rtol=1e-12)
    assert Polygon(xy[:4]).exterior.is_ccw and convex.all() and veh.all()
    np.testing.assert_array_equal(off, 4 * np.arange(51))


def test_static_polygons_are_normalised_and_validated():
    cw_square = np.array([[0.0, 0.0], [0.0, 2.0], [2.0, 2.0], [2.0, 0.0], [0.0, 0.0]])  # closed, CW
    l_shape = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [1.0, 1.0], [1.0, 3.0], [0.0, 3.0]])
    with_collinear = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    occ = Occluders.from_polygons([cw_square, l_shape, with_collinear]).with_vehicles([10.0], [0.0], [0.3], [4.5], [1.8])
    assert len(occ) == 4 and occ.n_vehicles == 1
    np.testing.assert_array_equal(occ.offsets, [0, 4, 10, 14, 18])
    assert Polygon(occ.polygon(0)).exterior.is_ccw
    np.testing.assert_array_equal(occ.is_convex, [True, False, False, True])
    np.testing.assert_array_equal(occ.is_vehicle, [False, False, False, True])
    np.testing.assert_allclose(occ.bbox[1], [0.0, 0.0, 4.0, 3.0])
    with pytest.raises(ValueError, match="not simple"):
        Occluders.from_polygons([np.array([[0.0, 0.0], [3.0, 2.0], [3.0, 0.0], [0.0, 3.0]])])
    with pytest.raises(ValueError, match="zero area"):
        Occluders.from_polygons([np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]])])
    with pytest.raises(ValueError, match="length and width"):
        Occluders.from_vehicles([0.0], [0.0], [0.0], [0.0], [2.0])


def test_read_junction_buildings():
    polys = read_polygons(NETS / "t_junction" / "t_junction.poly.add.xml")
    assert sorted(polys) == ["building_n", "building_se", "building_sw"]
    np.testing.assert_allclose(polys["building_sw"], [[-70, -70], [-18, -70], [-18, -14], [-70, -14]])
    assert read_polygons(NETS / "t_junction" / "t_junction.poly.add.xml", types=("tree",)) == {}
