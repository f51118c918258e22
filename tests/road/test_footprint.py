import numpy as np
from shapely.geometry import Polygon

from occsim.road.footprint import overlaps, rectangle_corners


def test_separating_axis_overlap_agrees_with_shapely_on_random_rectangles():
    rng = np.random.default_rng(3)
    n = 4000
    a = rectangle_corners(0.0, 0.0, rng.uniform(-np.pi, np.pi), 4.5, 1.8)[0]
    b = rectangle_corners(rng.uniform(-7, 7, n), rng.uniform(-4, 4, n), rng.uniform(-np.pi, np.pi, n),
                          rng.uniform(3, 12, n), rng.uniform(1.5, 2.6, n))
    ours = overlaps(a, b)
    pa = Polygon(a)
    ref = np.array([pa.intersection(Polygon(r)).area > 1e-9 for r in b])
    assert ours.sum() > 500 and (~ours).sum() > 500   # both outcomes are exercised
    assert np.array_equal(ours, ref)


def test_touching_rectangles_do_not_collide_and_a_millimetre_more_does():
    a = rectangle_corners(0.0, 0.0, 0.0, 4.0, 2.0)[0]
    touching = rectangle_corners(np.array([4.0, 3.999]), np.array([0.0, 0.0]), np.zeros(2), np.full(2, 4.0), np.full(2, 2.0))
    assert list(overlaps(a, touching)) == [False, True]
