"""The freeze metric ``max_standstill_s``."""

import numpy as np
import pytest

from occsim.episode.metrics import max_standstill


def test_the_longest_rest_before_the_goal_counts_not_the_rest_after_it():
    t = np.round(np.arange(0.0, 3.0, 0.1), 10)                  # 30 ticks of 0.1 s
    v = np.full(len(t), 5.0)
    v[3:8] = 0.0                                                # 5 ticks at rest: 0.5 s
    v[10:22] = 0.05                                             # 12 ticks below 0.1 m/s: 1.2 s
    v[25:] = 0.0                                                # at rest after the goal
    before_goal = np.arange(len(t)) < 24
    assert max_standstill(t, v, before_goal) == pytest.approx(1.2)
    assert max_standstill(t, v, np.ones(len(t), dtype=bool)) == pytest.approx(1.2)
    v[25:] = 0.0
    assert max_standstill(t, v, np.arange(len(t)) < 30) == pytest.approx(1.2)   # 5 ticks after 25: 0.5 s
    v[:] = 0.0
    assert max_standstill(t, v, np.ones(len(t), dtype=bool)) == pytest.approx(3.0)
    assert max_standstill(t, np.full(len(t), 1.0), np.ones(len(t), dtype=bool)) == 0.0
