"""The episode's time budget adds up: stages never overlap (their sum never exceeds the wall
time), the rest closes the account, the planning stage is the trace's plan_ms, and the
harness's own parts are the ones it measured. No figure here is a performance claim."""

import time

import pytest

from occsim.episode.timing import STAGES, EpisodeTimings, StageClock


def test_laps_chained_from_one_start_add_up_to_the_time_since_it():
    clock = StageClock()
    start = t = time.perf_counter()
    for k in range(200):
        sum(range(200))                       # something to time
        t = clock.lap(STAGES[k % len(STAGES)], t)
    assert all(v >= 0.0 for v in clock.seconds.values())
    assert sum(clock.seconds.values()) == pytest.approx(t - start, abs=1e-9)
    clock.add("planning", 2.5)
    assert clock.seconds["planning"] >= 2.5


def test_the_rest_is_what_the_named_parts_leave_of_the_wall_time():
    stages = {k: 0.01 * (i + 1) for i, k in enumerate(STAGES)}      # 0.55 s in all
    t = EpisodeTimings.from_parts(ticks=50, wall_s=2.0, setup_s=0.8, finish_s=0.05, stages=stages)
    assert t.rest_s == pytest.approx(2.0 - 0.8 - 0.05 - 0.55)
    assert t.loop_s == pytest.approx(1.15)
    per_tick = t.per_tick_ms()
    assert per_tick["planning"] == pytest.approx(stages["planning"] * 1e3 / 50)
    assert sum(v for k, v in per_tick.items() if k != "tick") == pytest.approx(per_tick["tick"])
    assert per_tick["tick"] == pytest.approx(1.15e3 / 50)
    assert t.harness_s == pytest.approx(1.15 - stages["planning"])
    assert set(t.as_dict()) == {"ticks", "wall_s", "setup_s", "finish_s", "rest_s", *(f"{k}_s" for k in STAGES)}


def test_a_real_episode_accounts_for_its_wall_time():
    from occsim.bench.scaling import HOLD_SPEED
    from occsim.episode.loop import run_episode
    from occsim.scenarios.loader import load_scenario

    sc = load_scenario("junction_pass_traffic", ["duration_s=0.6"])
    t0 = time.perf_counter()
    res = run_episode(sc, HOLD_SPEED)
    outside = time.perf_counter() - t0
    t = res.timings
    assert t.ticks == len(res.trace) == 7
    assert t.wall_s == res.summary["wall_s"] <= outside
    parts = t.stage_s()
    assert all(v >= 0.0 for v in parts.values()), parts
    assert min(t.setup_s, t.finish_s) >= 0.0
    # the stages do not overlap: what they leave of the wall time is not negative ...
    assert t.rest_s >= -1e-9
    # ... and stages, setup and finish close the account
    assert t.setup_s + t.finish_s + sum(parts.values()) == pytest.approx(t.wall_s, abs=1e-9)
    # planning is exactly the planner's time in the trace
    assert t.planning_s == pytest.approx(res.trace["plan_ms"].sum() / 1e3, abs=1e-9)
    # six SUMO steps were taken, each read back and sensed
    for stage in ("sumo_step", "snapshot", "actuation", "detection", "fov", "hidden_set", "collision", "trace"):
        assert parts[stage] > 0.0, stage
