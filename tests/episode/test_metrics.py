"""The freeze metric ``max_standstill_s`` and the time to pass ``overtake_time_s``."""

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


def _synthetic_pass():
    """A 12 m truck (centre 30 m ahead of the ego's) at 12 m/s; the ego, 4.5 m long, at 16 m/s
    out in the other lane (l = 3.5 m) until it merges back at 1 m/s sideways from t = 10 s."""
    t = np.round(np.arange(0.0, 20.0, 0.1), 10)
    truck = 30.0 + 12.0 * t
    ego = 16.0 * t
    lat = np.where(t < 10.0, 3.5, np.maximum(3.5 - 1.0 * (t - 10.0), 0.0))
    return t, ego, lat, truck


def test_overtake_time_is_the_first_tick_past_the_truck_and_back_in_lane():
    from occsim.episode.metrics import overtake_time

    t, ego, lat, truck = _synthetic_pass()
    half_free = np.full(len(t), 0.5)                            # (3.5 m lane - 2.5 m ego) / 2
    # rear past the truck's front: 16 t - 2.25 > 30 + 12 t + 6, t > 9.5625 s; back in lane
    # (|l| <= 0.5) from t = 13 s: the later of the two
    assert overtake_time(t, ego, lat, 4.5, half_free, truck[:, None], np.array([12.0])) == pytest.approx(13.0)
    # already in lane: the first tick with the rear past the front (9.6 s)
    flat = np.zeros(len(t))
    assert overtake_time(t, ego, flat, 4.5, half_free, truck[:, None], np.array([12.0])) == pytest.approx(9.6)
    # a wider lane lets the ego count as back in it earlier: |l| <= 1.5 from t = 12 s
    assert overtake_time(t, ego, lat, 4.5, np.full(len(t), 1.5), truck[:, None], np.array([12.0])) == \
        pytest.approx(12.0)


def test_overtake_time_is_nan_when_never_complete_and_counts_every_vehicle_ahead():
    from occsim.episode.metrics import overtake_time

    t, ego, lat, truck = _synthetic_pass()
    half_free = np.full(len(t), 0.5)
    # the ego stays out in the other lane: never complete
    assert np.isnan(overtake_time(t, ego, np.full(len(t), 3.5), 4.5, half_free, truck[:, None], np.array([12.0])))
    # the ego never gets past: behind the truck at its speed
    assert np.isnan(overtake_time(t, 12.0 * t, np.zeros(len(t)), 4.5, half_free, truck[:, None], np.array([12.0])))
    # a second vehicle 20 m further ahead at the same speed: passed 20/4 = 5 s later (14.6 s)
    both = np.stack([truck, truck + 20.0], axis=1)
    assert overtake_time(t, ego, np.zeros(len(t)), 4.5, half_free, both, np.array([12.0, 12.0])) == \
        pytest.approx(14.6)
    # a vehicle off the corridor (NaN) is not passed while it is off it
    gone = truck.copy()
    gone[:150] = np.nan                                          # back on the route from t = 15 s
    assert overtake_time(t, ego, np.zeros(len(t)), 4.5, half_free, gone[:, None], np.array([12.0])) == \
        pytest.approx(15.0)
