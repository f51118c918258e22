"""Safe-planner collisions the campaign found that are not fixed yet, replayed from
``experiments/open_failure_*.toml``, each marked as expected to fail with strict=True: it
fails loudly the day it stops colliding (then it moves to a ``campaign_failure_*.toml``
regression case)."""

from pathlib import Path

import pytest

from occsim.episode.loop import run_episode
from occsim.planning.registry import parse_kind
from occsim.scenarios.loader import load_scenario

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.xfail(strict=True, reason="found by the large campaign at 5f7905c: the hybrid changes into the "
                   "motorway's right lane at 29.4 m/s and hits a background car standing there, hidden until "
                   "then (README, Adversarial campaign); cause not yet found")
def test_hybrid_does_not_hit_the_car_standing_in_the_motorway_lane():
    scenario = load_scenario(str(REPO / "experiments" / "open_failure_highway_merge_traffic__hybrid.toml"), ())
    summary = run_episode(scenario, parse_kind("hybrid"), seed=788076088).summary
    # the replay is the campaign's episode (its pursuer spawned, inside the ODD)
    assert summary["pursuers_spawned"] == 1 and summary["obs_decel_violations"] == 0
    assert not summary["collided"], (summary["collision_with"], summary["first_collision_time_s"])
