"""The d_obs sweep of ``occsim paper``: its experiment file expands to the right grid, and its
table and figure are written from a runs table with the right numbers."""

import math
from pathlib import Path

import pandas as pd
import pytest
from PIL import Image

from occsim.batch.grid import load_experiment, load_scenario_values
from occsim.batch.runner import BatchResult
from occsim.reporting.d_obs_sweep import D_OBS, d_obs_table, write_d_obs_sweep
from occsim.reporting.paper import D_OBS_TOML, readme_text
from occsim.reporting.report import summarise_runs

D_OBS_VALUES = [0.0, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0]


def test_the_sweep_file_expands_to_28_runs_over_d_obs():
    exp = load_experiment(D_OBS_TOML)
    assert exp.name == "d_obs_sweep" and exp.sweep_keys == ("odd.d_obs",)
    assert len(exp.runs) == 28 and len({r.run_id for r in exp.runs}) == 28
    cells = {(r.scenario, r.planner, r.overrides) for r in exp.runs}
    assert cells == {(sc, p, (("odd.d_obs", d),)) for sc in ("overtake_complete", "overtake_abort")
                     for p in ("hybrid", "baseline") for d in D_OBS_VALUES}
    assert {r.seed for r in exp.runs} == {0}
    # the override reaches the scenario's ODD, over the built-in's own d_obs = 0.5
    spec = next(r for r in exp.runs if r.scenario == "overtake_abort" and r.overrides == (("odd.d_obs", 6.0),))
    sc = load_scenario_values(spec.scenario_path, spec.overrides)
    assert sc.odd.d_obs == 6.0 and sc.duration_s == 40.0
    assert load_scenario_values(spec.scenario_path, ()).odd.d_obs == 0.5


def _row(scenario, planner, d_obs, seed=0, status="ok", **fields):
    row = {"run_id": f"{scenario}-{planner}-{d_obs}-{seed}", "status": status, "error": "", "scenario": scenario,
           "variant": "v", "planner": planner, "seed": seed, D_OBS: d_obs, "ticks": 400, "closed_loop_ticks": 0,
           "progress_m": 480.0, "mean_speed_mps": 12.0, "goal_reached": False, "time_to_goal_s": math.nan,
           "collided": False, "plan_ms_median": 1.0, "plan_ms_p95": 2.0, "plan_ms_max": 3.0,
           "overtake_completed": False, "overtake_time_s": math.nan, "min_gap_to_pursuer_m": 30.0}
    row.update(fields)
    return row


def _runs() -> pd.DataFrame:
    return pd.DataFrame([
        _row("overtake_complete", "hybrid", 0.0, overtake_completed=True, overtake_time_s=9.5, min_gap_to_pursuer_m=40.0),
        _row("overtake_complete", "hybrid", 0.0, seed=1, overtake_completed=True, overtake_time_s=10.5,
             min_gap_to_pursuer_m=35.0),
        _row("overtake_complete", "hybrid", 4.0, min_gap_to_pursuer_m=55.0),
        _row("overtake_complete", "baseline", 0.0, min_gap_to_pursuer_m=80.0),
        _row("overtake_complete", "baseline", 4.0, status="error", error="RuntimeError: boom"),
        _row("overtake_abort", "hybrid", 0.0, min_gap_to_pursuer_m=12.5),
        _row("overtake_abort", "hybrid", 4.0, overtake_completed=None, collided=True, min_gap_to_pursuer_m=0.0),
    ])


def test_the_table_groups_by_scenario_planner_and_d_obs():
    table = d_obs_table(_runs())
    assert list(zip(table["scenario"], table["planner"], table["d_obs"])) == [
        ("overtake_complete", "hybrid", 0.0), ("overtake_complete", "hybrid", 4.0),
        ("overtake_complete", "baseline", 0.0), ("overtake_abort", "hybrid", 0.0), ("overtake_abort", "hybrid", 4.0)]
    first = table.iloc[0]
    assert first["runs"] == 2 and first["completed"] == 1.0
    assert first["overtake_time_s"] == pytest.approx(10.0) and first["min_gap_to_pursuer_m"] == 35.0
    assert table.iloc[1]["completed"] == 0.0 and math.isnan(table.iloc[1]["overtake_time_s"])
    assert list(table["collisions"]) == [0, 0, 0, 0, 1]
    assert table.iloc[4]["completed"] == 0.0 and table.iloc[4]["min_gap_to_pursuer_m"] == 0.0


def test_writer_and_readme_section_read_back(tmp_path):
    runs = _runs()
    table, paths = write_d_obs_sweep(runs, tmp_path, tmp_path / "figures")
    assert paths == [tmp_path / "figures" / "sweep_d_obs.png"]
    with Image.open(paths[0]) as im:
        assert im.size[0] > 1000 and im.size[1] > 300        # three panels side by side
    back = pd.read_csv(tmp_path / "d_obs_sweep.csv")
    assert len(back) == 5 and back["runs"].sum() == 6       # the error row is left out
    assert back.loc[0, "overtake_time_s"] == pytest.approx(10.0) and back.loc[3, "min_gap_to_pursuer_m"] == 12.5
    md = (tmp_path / "d_obs_sweep.md").read_text().splitlines()
    assert md[0] == ("| scenario | planner | d_obs | runs | completed | overtake_time_s | min_gap_to_pursuer_m "
                     "| collisions |")
    assert md[2] == "| overtake_complete | hybrid | 0.00 | 2 | 1.00 | 10.00 | 35.00 | 0 |"
    assert md[3] == "| overtake_complete | hybrid | 4.00 | 1 | 0.00 | – | 55.00 | 0 |"
    assert len(md) == 7
    # the paper README: its own section with the table and the figure, not in the density sweep's
    summary = summarise_runs(runs)
    batch = BatchResult(tmp_path, runs, 7, 0, 1, 1.0)
    d_obs_batch = BatchResult(tmp_path / "d_obs_sweep", runs, 7, 0, 1, 1.0)
    from occsim.batch.grid import Experiment
    from occsim.reporting.findings import findings_frame

    text = readme_text(Experiment("p", "d.", (), (), Path("p.toml")), batch, summary, findings_frame(summary),
                       paths, tmp_path, None, None, d_obs_batch, table)
    assert "## The braking bound of observed vehicles (d_obs sweep)" in text
    assert "7 runs in `d_obs_sweep/` (1 errors)" in text
    assert "| overtake_complete | hybrid | 0.00 | 2 | 1.00 | 10.00 | 35.00 | 0 |" in text
    assert "![sweep_d_obs](figures/sweep_d_obs.png)" in text and "## Traffic density sweep" not in text


def test_no_ok_run_writes_an_empty_table_and_no_figure(tmp_path):
    runs = pd.DataFrame([_row("overtake_complete", "hybrid", 0.0, status="error", error="E")])
    table, paths = write_d_obs_sweep(runs, tmp_path, tmp_path / "figures")
    assert len(table) == 0 and paths == [] and not (tmp_path / "figures").exists()
    assert len(pd.read_csv(tmp_path / "d_obs_sweep.csv")) == 0
