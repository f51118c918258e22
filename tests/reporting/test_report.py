"""Grouped summaries checked against hand computation on a small table."""

import math

import numpy as np
import pandas as pd
import pytest

from occsim.reporting.report import markdown_view, summarise_runs, to_markdown, wilson_interval, write_report


def test_wilson_interval_matches_hand_computation():
    z = 1.959963984540054
    # 0 of 10: lower bound 0, upper bound z^2 / (n + z^2)
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(z * z / (10 + z * z), abs=1e-12)
    assert hi == pytest.approx(0.2775328, abs=1e-7)
    # 3 of 10, by the textbook formula written out
    p, n = 0.3, 10
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    assert wilson_interval(3, 10) == pytest.approx((centre - half, centre + half), abs=1e-12)
    assert wilson_interval(3, 10) == pytest.approx((0.1077913, 0.6032219), abs=1e-7)
    # symmetric: k of n and (n - k) of n mirror each other
    lo7, hi7 = wilson_interval(7, 10)
    assert (lo7, hi7) == pytest.approx((1 - wilson_interval(3, 10)[1], 1 - wilson_interval(3, 10)[0]), abs=1e-12)
    assert wilson_interval(10, 10)[1] == pytest.approx(1.0, abs=1e-12)
    assert all(math.isnan(v) for v in wilson_interval(0, 0))


def _row(scenario, planner, seed, progress, collided, goal_t, closed, ticks, p50, p95, pmax, density=None,
         status="ok", error=""):
    row = {"run_id": f"{scenario}{planner}{seed}{density}", "status": status, "error": error,
           "scenario": scenario, "planner": planner, "seed": seed, "param.traffic.density_scale": density}
    if status == "ok":
        row.update(progress_m=progress, mean_speed_mps=progress / 10, collided=collided,
                   goal_reached=not math.isnan(goal_t), time_to_goal_s=goal_t, closed_loop_ticks=closed, ticks=ticks,
                   plan_ms_median=p50, plan_ms_p95=p95, plan_ms_max=pmax, speed_at_crest_mps=float("nan"),
                   stopped_before_junction=None, overtake_completed=None)
    return row


@pytest.fixture
def table():
    nan = float("nan")
    return pd.DataFrame([
        _row("summit", "hybrid", 0, 100.0, False, 9.0, 10, 100, 2.0, 5.0, 9.0, density=1.0),
        _row("summit", "hybrid", 1, 80.0, True, nan, 30, 100, 4.0, 7.0, 8.0, density=1.0),
        _row("summit", "hybrid", 2, 60.0, False, 11.0, 0, 200, 3.0, 6.0, 12.0, density=1.0),
        _row("summit", "hybrid", 0, 50.0, False, nan, 0, 100, 1.0, 2.0, 3.0, density=2.0),
        _row("summit", "baseline", 0, 0, False, nan, 0, 0, 0, 0, 0, density=1.0, status="error",
             error="OccsimInputError: planner 'baseline' is not available yet in this version"),
    ])


def test_group_numbers_match_hand_computation(table):
    s = summarise_runs(table)
    assert list(zip(s["planner"], s["param.traffic.density_scale"])) == [("hybrid", 1.0), ("hybrid", 2.0),
                                                                       ("baseline", 1.0)]
    g = s.iloc[0]
    assert (g["runs"], g["ok"], g["errors"]) == (3, 3, 0)
    assert g["progress_mean_m"] == pytest.approx(80.0) and g["progress_min_m"] == 60.0
    assert g["goal_rate"] == pytest.approx(2 / 3) and g["time_to_goal_mean_s"] == pytest.approx(10.0)
    assert g["collisions"] == 1 and g["collision_rate"] == pytest.approx(1 / 3)
    assert (g["collision_ci_low"], g["collision_ci_high"]) == pytest.approx(wilson_interval(1, 3))
    assert g["closed_loop_share"] == pytest.approx(40 / 400)  # pooled over all ticks
    assert g["plan_ms_p50"] == 3.0 and g["plan_ms_p95_worst"] == 7.0 and g["plan_ms_max"] == 12.0
    other = s.iloc[1]
    assert other["collisions"] == 0 and other["collision_ci_high"] == pytest.approx(wilson_interval(0, 1)[1])
    assert math.isnan(other["time_to_goal_mean_s"]) and other["goal_rate"] == 0.0
    failed = s.iloc[2]
    assert (failed["ok"], failed["errors"]) == (0, 1) and "not available yet" in failed["error"]
    assert failed["collisions"] is pd.NA and math.isnan(failed["progress_mean_m"])


def test_markdown_and_csv_are_written_and_agree(table, tmp_path):
    summary, md = write_report(table, tmp_path)
    lines = md.strip().splitlines()
    assert len(lines) == 2 + len(summary)
    header = [c.strip() for c in lines[0].strip("|").split("|")]
    assert header[:3] == ["scenario", "planner", "traffic.density_scale"]
    assert "collision_rate [95% CI]" in header and "collision_ci_low" not in header
    first = dict(zip(header, (c.strip() for c in lines[2].strip("|").split("|"))))
    lo, hi = wilson_interval(1, 3)
    assert first["collision_rate [95% CI]"] == f"0.33 [{lo:.2f}, {hi:.2f}]"
    assert first["progress_mean_m"] == "80.00" and first["collisions"] == "1"
    assert "speed_at_crest_mps" not in header  # all-empty columns are dropped from the view
    back = pd.read_csv(tmp_path / "summary.csv")
    assert np.allclose(back["progress_mean_m"].iloc[:2], [80.0, 50.0])
    assert (tmp_path / "summary.md").read_text() == md


def test_to_markdown_escapes_pipes_and_marks_missing_values():
    md = to_markdown(pd.DataFrame({"a": ["x|y"], "b": [float("nan")], "c": [1234.5]}))
    assert md.splitlines()[2] == "| x\\|y | – | 1234.5 |"


def test_unswept_parameter_columns_are_not_group_keys(table):
    table["param.duration_s"] = 3.0
    s = summarise_runs(table)
    assert "param.duration_s" not in s.columns and len(s) == 3
    assert "duration_s" not in markdown_view(s).columns


def test_report_command_prints_and_writes_the_summary(table, tmp_path, capsys):
    from occsim.cli import main

    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no runs.parquet in" in err[0]
    table.to_parquet(tmp_path / "runs.parquet", index=False)
    assert main(["report", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert printed.startswith("| scenario | planner | traffic.density_scale |")
    assert (tmp_path / "summary.md").read_text() in printed
    assert len(pd.read_csv(tmp_path / "summary.csv")) == 3


def test_replanning_times_are_reported_when_the_table_has_them(table):
    table["replan_ms_median"] = [10.0, 30.0, 20.0, 5.0, float("nan")]
    table["replan_ms_p95"] = [15.0, 45.0, 25.0, 6.0, float("nan")]
    table["replan_ms_max"] = [16.0, 50.0, 26.0, 7.0, float("nan")]
    s = summarise_runs(table)
    assert "plan_ms_p50" not in s.columns
    assert (s["replan_ms_p50"].iloc[0], s["replan_ms_p95_worst"].iloc[0], s["replan_ms_max"].iloc[0]) == (20.0, 45.0, 50.0)
