"""The paper's qualitative outcomes on the built-in scenarios, with real SUMO (issue 6).

Each (scenario, planner) episode runs once per session and the tests read its summary, the
fields a user reads in ``summary.json``.
"""

import math
from functools import lru_cache

import numpy as np
import pytest

from occsim.episode.loop import run_episode
from occsim.planning.base import PlannerKind
from occsim.reporting.sight_bound import scenario_bound, sight_row
from occsim.scenarios.loader import load_scenario


@lru_cache(maxsize=None)
def episode(scenario: str, planner: str, overrides: tuple[str, ...] = ()):
    return run_episode(load_scenario(scenario, overrides), PlannerKind(planner))


def outcome(scenario: str, planner: str, overrides: tuple[str, ...] = ()) -> dict:
    return episode(scenario, planner, overrides).summary


SAFE = ["hybrid", "baseline"]
SCENARIOS = ["summit", "summit_obstacle", "junction_pass", "junction_yield", "overtake_complete", "overtake_abort"]


@pytest.mark.parametrize("scenario", SCENARIOS)
@pytest.mark.parametrize("planner", SAFE)
def test_safe_planners_never_collide(scenario, planner):
    s = outcome(scenario, planner)
    assert not s["collided"] and s["sumo_collisions"] == 0, s["collision_with"]


def test_summit_hybrid_is_clearly_faster_over_the_crest():
    hybrid, baseline = outcome("summit", "hybrid"), outcome("summit", "baseline")
    assert hybrid["speed_at_crest_mps"] >= baseline["speed_at_crest_mps"] + 3.0
    assert hybrid["progress_m"] > baseline["progress_m"]


@pytest.mark.parametrize("planner", SAFE)
def test_summit_obstacle_both_stop_in_time(planner):
    # the baseline is so slow over the crest that it needs longer than the built-in's 22 s
    s = outcome("summit_obstacle", planner, ("duration_s=32",))
    assert s["min_speed_mps"] < 0.1 and not s["collided"] and not s["goal_reached"]


def test_junction_late_pursuer_baseline_stops_hybrid_passes():
    hybrid, baseline = outcome("junction_pass", "hybrid"), outcome("junction_pass", "baseline")
    assert baseline["stopped_before_junction"] is True and not baseline["goal_reached"]
    assert hybrid["stopped_before_junction"] is False and hybrid["goal_reached"]
    assert hybrid["min_speed_mps"] > 3.0


def test_junction_early_pursuer_hybrid_stops_for_it():
    s = outcome("junction_yield", "hybrid")
    assert s["stopped_before_junction"] is True and s["pursuer_detected_time_s"] >= 0.0  # NaN if never seen


@pytest.mark.xfail(strict=True, reason="the paper's geometry (the late variant's trucks): from its creep stop line, "
                                       "at the junction area's edge where the cross traffic's right turn into the "
                                       "stem begins, the ego sees about 20 m of the near lane past the trucks, and "
                                       "crossing from rest is provable only with about 40 m in view, so it waits")
def test_junction_early_pursuer_hybrid_then_proceeds():
    s = outcome("junction_yield", "hybrid")
    assert s["goal_reached"] and not s["collided"]
    # it went only after the pursuer had passed: later than it would have without yielding
    assert s["time_to_goal_s"] > outcome("junction_pass", "hybrid")["time_to_goal_s"] + 2.0


@pytest.mark.parametrize("scenario", ["overtake_complete", "overtake_abort"])
def test_overtaking_baseline_stays_behind_the_truck(scenario):
    s = outcome(scenario, "baseline")
    assert s["overtake_completed"] is False and math.isnan(s["overtake_time_s"])


def test_overtaking_late_oncoming_hybrid_completes():
    """Under the built-in's [odd] d_obs = 0.5 (the paper's constant-speed truck): it edges out,
    passes and merges back ahead of the truck, every tick verified."""
    s = outcome("overtake_complete", "hybrid")
    assert s["overtake_completed"] is True and s["max_lateral_m"] > 3.0 and not s["collided"]
    assert s["closed_loop_ticks"] == 0 and s["plan_verify_failures"] == 0
    # time to pass: the first tick back in its lane (|l| <= (3.5 m - 1.8 m) / 2) ahead of the truck, which
    # starts 10 m ahead at 12 m/s: its 12 m and the ego's 4.5 m to clear as well, at a closing
    # speed of at most the ego's top speed less 12 m/s; and within the episode
    tr = episode("overtake_complete", "hybrid").trace
    t_pass = s["overtake_time_s"]
    assert 26.5 / (s["max_speed_mps"] - 12.0) < t_pass <= s["sim_time_s"]
    at = tr.index[np.isclose(tr["t"], t_pass)][0]
    # the tick before, it was still out (it cannot be in its lane beside the truck)
    assert abs(tr.loc[at, "l"]) <= 0.85 < abs(tr.loc[at - 1, "l"]) and tr.loc[:at, "l"].abs().max() > 3.0


def test_overtaking_with_an_observed_braking_bound_of_zero_runs():
    """d_obs = 0 (the truck never brakes, the sweep's first point) is a valid ODD: the game's
    braking bounds take it without dividing by it."""
    s = outcome("overtake_complete", "hybrid", ("odd.d_obs=0", "duration_s=3"))
    assert s["sim_time_s"] == pytest.approx(3.0) and not s["collided"]


def test_overtaking_under_the_default_observed_braking_bound_the_pass_is_not_provable():
    """With d_obs at its default 4 m/s^2 the truck may slow by 4 m/s^2 for a car hidden ahead of
    it, and no escape from beside it is proven: the hybrid pulls out but does not pass."""
    s = outcome("overtake_complete", "hybrid", ("odd.d_obs=4",))
    assert s["overtake_completed"] is False and not s["collided"] and s["max_lateral_m"] > 3.0
    assert math.isnan(s["overtake_time_s"])


@pytest.mark.parametrize("planner", SAFE)
def test_overtaking_a_car_hidden_ahead_of_the_truck_brakes_and_the_truck_with_it(planner):
    """The cascade: a car hidden 40 m ahead of the truck at its speed brakes (for 6 s from t = 0)
    and the truck behind it brakes too, both within d_obs = 0.5 (the car is admissible: the
    harness holds it to what the truck can follow). Neither safe planner collides, in the
    ODD's world (no vehicle forced past d_obs). The game's shield with the truck braking at
    d_obs is what makes this safe: tests/game/test_shield.py fails when that braking is made
    10 % optimistic."""
    s = outcome("overtake_complete", planner, (
        "duration_s=25", 'pursuer=[{route = ["E0"], lane = "E0_0", pos_m = 170.0, speed_mps = 12.0, '
        'spawn_time_s = 0.0, behaviour = "brake_then_accelerate", trigger_s = 6.0}]'))
    assert s["pursuers_spawned"] == 1 and s["obs_decel_violations"] == 0
    assert not s["collided"] and s["sumo_collisions"] == 0, s["collision_with"]


def test_overtaking_early_oncoming_hybrid_edges_out_and_aborts():
    """It edges out, sees the oncoming car and aborts: back in its lane, behind the truck, when
    the car passes. It may overtake later, once the road ahead is clear (with the truck's
    braking bounded by d_obs it keeps a gap that leaves it room to), never before the car
    has passed."""
    ep = episode("overtake_abort", "hybrid")
    s, tr = ep.summary, ep.trace
    assert s["max_lateral_m"] > 0.5
    assert s["pursuer_detected_time_s"] < 10.0  # seen while edging out (NaN if never)
    edged = tr[tr["l"] > 0.5]["t"]
    assert len(edged) and edged.min() < s["pursuer_detected_time_s"] + 1.0
    passing = tr.loc[tr["gap_to_pursuer_m"].idxmin()]
    assert abs(passing["l"]) < 0.3, passing  # aborted: in its own lane as the car passes
    assert not s["overtake_completed"] or s["overtake_time_s"] > passing["t"] + 5.0


def test_naive_planner_is_caught_colliding():
    """Treating unseen space as empty must fail somewhere the safe planners do not."""
    collided = [sc for sc in ("summit_obstacle", "junction_yield", "overtake_abort") if outcome(sc, "naive")["collided"]]
    assert collided


# ------------------------------------------------------------ plans that hold (issue 19)

def _before_first_sighting(res):
    seen = res.summary["pursuer_detected_time_s"]
    t = res.trace["t"].to_numpy()
    return t < seen - 1e-9 if seen is not None and not math.isnan(seen) else np.ones(len(t), dtype=bool)


@pytest.mark.parametrize("scenario", ["summit", "summit_obstacle"])
def test_summit_hybrid_slows_by_plan_to_the_line_of_sight_bound(scenario):
    """Until the stopped car (if any) is seen, the only occluder is the road's elevation: every
    plan holds (no verification failure, no ClosedLoop), braking stays within 4 m/s^2, and the
    speed profile follows the line-of-sight stopping bound of the network's 3-D lane shape:
    never above it, and its lowest speed over the crest at least 0.85 of the bound's."""
    res = episode(scenario, "hybrid")
    bound = scenario_bound(load_scenario(scenario))
    row = sight_row(res.trace, res.summary, bound, float(bound.speed_mps.max()))
    assert 13.3 < row["bound_lowest_mps"] < 13.6
    assert row["verify_failures_before_seen"] == 0 and row["unforeseen_before_seen"] == 0
    before = _before_first_sighting(res)
    assert (res.trace["mode"].to_numpy()[before] == "open_loop").all()
    assert row["max_decel_mps2"] <= 4.0 + 1e-9
    assert row["max_excess_mps"] <= 1e-6
    assert row["ratio"] >= 0.85, row
    if scenario == "summit_obstacle":
        assert row["until_s"] < 15.0  # the car is seen, past the crest


def test_summit_hybrid_plans_hold_for_the_whole_run():
    s = outcome("summit", "hybrid")
    assert s["closed_loop_ticks"] == 0 and s["plan_verify_failures"] == 0 and s["closed_loop_unforeseen_ticks"] == 0
    assert s["mode_switches"] == 0


def test_summit_obstacle_hybrid_plans_hold_after_the_car_is_seen():
    """Stopped behind the car past the crest, the ego cannot see back over it, and the hidden
    set still carries the lane's 30 m/s close behind it; but every vehicle there has been its
    bound follower since a tick at which it could stop behind the ego (docs/DESIGN.md §1.2,
    duty history), so the stop passes PlanSafe: the hybrid slows and stops by plan, no tick is
    ClosedLoop and no plan is given up (there were 80 of each before the duty history)."""
    s = outcome("summit_obstacle", "hybrid")
    assert s["closed_loop_unforeseen_ticks"] == 0 and s["closed_loop_ticks"] == 0
    assert s["plan_verify_failures"] == 0 and not s["collided"]


@pytest.mark.parametrize("scenario", ["junction_pass", "junction_yield", "overtake_complete", "overtake_abort"])
def test_static_occluders_hybrid_plans_hold_until_a_detection(scenario):
    """Parked trucks, buildings and a truck at constant speed: no plan is given up and no tick
    is ClosedLoop before the pursuer is first seen (and, today, none after it either)."""
    res = episode(scenario, "hybrid")
    before = _before_first_sighting(res)
    assert before.sum() > 10
    assert not res.trace["verify_failed"].to_numpy(dtype=bool)[before].any()
    assert (res.trace["mode"].to_numpy()[before] == "open_loop").all()
    assert res.summary["closed_loop_unforeseen_ticks"] == 0


# ------------------------------------------------------------ traffic (issue 20)

def test_the_hybrid_follows_a_background_leader_at_omega_s_safe_gap():
    """Background traffic in the ego's own lane from the first tick (the overtaking road, no
    truck and no pursuer, the default d_obs = 4): a leader ahead is observed, predicted as an
    interval and followed; at every tick behind it in its lane the bumper gap is at least what
    the ego braking at d_max needs behind the leader braking at d_obs (Ω's safe gap)."""
    from occsim.game.kernels.omega import safe_follow_gap
    from occsim.road.route import build_route
    from occsim.scenarios.network_check import cached_network

    flow = 'traffic.flow=[{route = ["E0"], rate_vph = 0.0, speed_mps = 10.0, density_vpkm = 12.0}]'
    sc = load_scenario("overtake_complete", ["vehicle=[]", "pursuer=[]", flow, "odd.d_obs=4.0",
                                             "duration_s=20", "ego.start_speed_mps=14"])
    res = run_episode(sc, PlannerKind("hybrid"), seed=3, record_scene=True)
    path = build_route(cached_network(sc.net_file), sc.ego.route).path
    scene, trace = res.scene, res.trace.set_index("t")
    s_o, l_o = path.project(np.c_[scene["x"].to_numpy(), scene["y"].to_numpy()])
    scene = scene.assign(s=s_o, l=l_o)
    followed, closest = 0, np.inf
    for t, rows in scene[scene["kind"] == "background"].groupby("t"):
        ego = trace.loc[t]
        if abs(ego["l"]) > 0.3:
            continue
        ahead = rows[(rows["s"] > ego["s"]) & (rows["l"].abs() < 1.0)]
        if not len(ahead):
            continue
        lead = ahead.loc[ahead["s"].idxmin()]
        gap = lead["s"] - lead["length"] / 2 - (ego["s"] + 2.25)
        need = safe_follow_gap(ego["v_lon"], lead["speed"], 8.0, 4.0)
        closest = min(closest, gap - need)
        followed += gap < 40.0
        assert gap >= need - 0.3, (t, gap, need, ego["v_lon"], lead["speed"])
    assert not res.summary["collided"] and res.summary["initial_vehicles"] > 0
    assert followed >= 30, followed  # 3 s or more close behind a leader
    # the plans keep clear of the leader braking at d_obs over their whole horizon, so the
    # hybrid follows well back from Ω's bound (measured: about 23 m beyond it at 10 m/s)
    assert closest < 30.0, closest
