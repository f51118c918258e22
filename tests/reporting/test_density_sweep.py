"""The density sweep's table on a hand-made runs table."""

import math

import pandas as pd

from occsim.reporting.density_sweep import COLUMNS, density_table


def _run(scenario, planner, scale, progress, goal, t_goal, standstill, collided, replan, observed, status="ok"):
    return {"scenario": scenario, "planner": planner, "param.traffic.density_scale": scale, "status": status,
            "progress_m": progress, "goal_reached": goal, "time_to_goal_s": t_goal, "max_standstill_s": standstill,
            "collided": collided, "replan_ms_median": replan, "observed_max": observed}


def test_cells_group_seeds_and_order_scenarios_planners_and_densities():
    runs = pd.DataFrame([
        _run("b", "naive", 1.0, 50.0, True, 9.0, 0.0, True, float("nan"), 4),
        _run("a", "hybrid", 2.0, 10.0, False, float("nan"), 12.0, False, 30.0, 9),
        _run("a", "hybrid", 0.0, 100.0, True, 10.0, 0.0, False, 10.0, 0),
        _run("a", "hybrid", 0.0, 80.0, True, 12.0, 2.0, False, 14.0, 2),
        _run("a", "baseline", 0.0, 60.0, False, float("nan"), 5.0, False, 20.0, 1),
        _run("a", "hybrid", 0.0, 1.0, False, float("nan"), 0.0, False, 1.0, 0, status="error"),
    ])
    t = density_table(runs)
    assert list(t.columns) == COLUMNS
    assert list(zip(t["scenario"], t["planner"], t["density_scale"])) == [
        ("b", "naive", 1.0), ("a", "hybrid", 0.0), ("a", "hybrid", 2.0), ("a", "baseline", 0.0)]
    cell = t.iloc[1]
    # two ok seeds (the error row left out): means, the goal share, the worst standstill
    assert cell["runs"] == 2 and cell["progress_m"] == 90.0 and cell["goal_rate"] == 1.0
    assert cell["time_to_goal_s"] == 11.0 and cell["max_standstill_s"] == 2.0 and cell["replan_ms_median"] == 12.0
    assert cell["observed_max"] == 1.0 and cell["collisions"] == 0
    assert math.isnan(t.iloc[2]["time_to_goal_s"]) and t.iloc[0]["collisions"] == 1
    assert math.isnan(t.iloc[0]["replan_ms_median"])  # the naive planner has no replanning figure
