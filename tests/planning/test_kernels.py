"""numba kernels of the planners against their slow references."""

import numpy as np

from occsim.planning import _clearance_kernels as CK
from occsim.road.footprint import overlaps, rectangle_corners


def test_clearance_kernel_agrees_with_the_separating_axis_reference():
    rng = np.random.default_rng(11)
    agree = hits = 0
    for _ in range(3000):
        n = int(rng.integers(0, 4))
        px, py, pyaw = rng.uniform(-8, 8), rng.uniform(-4, 4), rng.uniform(-np.pi, np.pi)
        boxes = rectangle_corners(rng.uniform(-8, 8, n), rng.uniform(-4, 4, n), rng.uniform(-np.pi, np.pi, n),
                                  rng.uniform(3, 12, n), rng.uniform(1.5, 2.6, n)) if n else np.zeros((0, 4, 2))
        ref = bool(overlaps(rectangle_corners(px, py, pyaw, 5.1, 2.4)[0], boxes).any()) if n else False
        got = CK.poses_hit_boxes(np.array([px]), np.array([py]), np.array([pyaw]), 2.55, 1.2,
                                 np.array([0, n], dtype=np.int64), np.ascontiguousarray(boxes))
        agree += got == ref
        hits += ref
    assert agree == 3000 and 300 < hits < 2700
