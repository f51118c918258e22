"""Plan consistency bookkeeping (episode/consistency.py): what counts as unforeseen since a
plan was made."""

from __future__ import annotations

import math

import numpy as np

from occsim.episode.consistency import SurpriseLog, departed
from occsim.game.observed import Observed


def vehicles(t: float, rows) -> Observed:
    """rows: (id, lane, lane_s, speed)."""
    n = len(rows)
    return Observed(ids=tuple(r[0] for r in rows), lane=np.array([r[1] for r in rows], dtype=np.int64),
                    lane_s=np.array([r[2] for r in rows], float), speed=np.array([r[3] for r in rows], float),
                    length=np.full(n, 4.5), width=np.full(n, 1.8), x=np.array([r[2] for r in rows], float),
                    y=np.zeros(n), yaw=np.zeros(n), t=t)


def test_constant_speed_is_foreseen_and_departures_are_not():
    then = vehicles(1.0, [("truck", 0, 50.0, 12.0)])
    assert not departed(then, vehicles(3.0, [("truck", 0, 74.0, 12.0)]))
    assert not departed(then, vehicles(3.0, [("truck", 0, 74.4, 12.3)]))          # within tolerance
    assert departed(then, vehicles(3.0, [("truck", 0, 73.0, 11.0)]))              # it braked
    assert departed(then, vehicles(3.0, [("truck", 0, 74.0, 12.0)][:0]))          # out of sight
    assert not departed(then, vehicles(3.0, [("truck", 1, 3.0, 12.0)]))           # next lane: speed only
    parked = vehicles(0.0, [("p", -1, 20.0, 0.0)])
    assert not departed(parked, vehicles(5.0, [("p", -1, 20.0, 0.0)]))
    assert departed(parked, vehicles(5.0, [("p", -1, 21.0, 0.0)]))


def test_surprises_since_a_plan():
    log = SurpriseLog()
    a = ("a", 0, 10.0, 0.0)
    for k in range(6):
        t = 0.1 * k
        seen = [a] if k < 4 else [a, ("b", 1, 5.0, 8.0 )]  # b first detected at t = 0.4
        everyone = vehicles(t, seen)
        log.record(t, everyone, vehicles(t, [a]))
    assert not log.surprised(0.0, 0.3)
    assert log.surprised(0.0, 0.4) and log.surprised(0.2, 0.5)
    assert not log.surprised(0.4, 0.5)  # a plan made with b in view knew of it
    assert log.surprised(math.nan, 0.5)      # no plan: asked since the first tick
    assert not log.surprised(math.nan, 0.3)
    assert not SurpriseLog().surprised(math.nan, 0.0)


def test_detections_at_the_start_are_not_surprises_and_losses_are():
    log = SurpriseLog()
    log.record(0.0, vehicles(0.0, [("a", 0, 10.0, 0.0)]), vehicles(0.0, []))
    log.record(0.1, vehicles(0.1, [("a", 0, 10.0, 0.0)]), vehicles(0.1, []))
    assert not log.surprised(0.0, 0.1)
    log.record(0.2, vehicles(0.2, []), vehicles(0.2, []))
    assert log.surprised(0.1, 0.2)
